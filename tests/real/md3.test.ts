import { describe, expect, it } from 'vitest';
import { indicesToCCW, positionsToYUp } from '../../src/formats/md3/coords.js';
import { diagnoseLODs } from '../../src/formats/md3/diagnostics.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import type { MD3Model } from '../../src/formats/md3/types.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

/** What the file's own header fields say, read independently of the parser. */
function rawCounts(bytes: Uint8Array) {
  const v = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const i32 = (o: number) => v.getInt32(o, true);
  const surfaces: { numVerts: number; numTriangles: number; numShaders: number }[] = [];
  let at = i32(100);
  for (let s = 0; s < i32(84); s++) {
    surfaces.push({ numShaders: i32(at + 76), numVerts: i32(at + 80), numTriangles: i32(at + 84) });
    at += i32(at + 104);
  }
  return { numFrames: i32(76), numTags: i32(80), surfaces, end: at, ofsEnd: i32(104) };
}

/** Fraction of triangles whose winding normal (after conversion) agrees with the vertex normals. */
function windingAgreement(model: MD3Model): { agree: number; total: number } {
  let agree = 0;
  let total = 0;
  for (const s of model.surfaces) {
    const p = positionsToYUp(s.positions.subarray(0, s.numVerts * 3));
    const n = positionsToYUp(s.normals.subarray(0, s.numVerts * 3));
    const idx = indicesToCCW(s.indices);
    for (let t = 0; t < idx.length; t += 3) {
      const [a, b, c] = [idx[t] * 3, idx[t + 1] * 3, idx[t + 2] * 3];
      const u = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
      const w = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
      const face = [
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
      ];
      if (face[0] === 0 && face[1] === 0 && face[2] === 0) continue;
      const sum = [0, 1, 2].map((k) => n[a + k] + n[b + k] + n[c + k]);
      total++;
      if (face[0] * sum[0] + face[1] * sum[1] + face[2] * sum[2] > 0) agree++;
    }
  }
  return { agree, total };
}

describe('every MD3 in the OpenArena player pack', () => {
  const archive = PK3Archive.open(readOpenArenaPk3());
  const entries = archive.list('.md3');
  const files = entries.map((e) => ({ path: e.path, bytes: archive.read(e) }));

  it('has the 60 models of 12 players', () => {
    expect(files).toHaveLength(60);
    const players = new Set(files.map((f) => f.path.split('/')[2]));
    expect(players.size).toBe(12);
  });

  // Paths only in it.each: Vitest formats its arguments, which is slow for megabytes of bytes.
  it.each(files.map((f) => f.path))('%s parses, counts match, round trip is byte-exact', (path) => {
    const bytes = files.find((f) => f.path === path)!.bytes;
    const model = parseMD3(bytes);
    const raw = rawCounts(bytes);
    expect(model.frames).toHaveLength(raw.numFrames);
    expect(model.tags.names).toHaveLength(raw.numTags);
    expect(
      model.surfaces.map((s) => ({
        numShaders: s.shaders.length,
        numVerts: s.numVerts,
        numTriangles: s.indices.length / 3,
      })),
    ).toEqual(raw.surfaces);
    expect(raw.end).toBe(raw.ofsEnd);
    for (const s of model.surfaces) {
      expect(s.positions).toHaveLength(raw.numFrames * s.numVerts * 3);
      expect(s.normals).toHaveLength(raw.numFrames * s.numVerts * 3);
    }
    // Identical bytes, so parseMD3(writeMD3(m)) is m too (deep equality is checked on fixtures,
    // and is slow on megabytes of typed arrays).
    const written = writeMD3(model);
    expect(Buffer.from(written).equals(Buffer.from(bytes))).toBe(true);
  });

  it('winds its triangles so that converted face normals agree with the stored normals', () => {
    let agree = 0;
    let total = 0;
    for (const f of files) {
      const r = windingAgreement(parseMD3(f.bytes));
      // Every model on its own, and the whole pack. assassin, beret and skelebot store normals
      // that disagree with their own geometry on 17-33% of triangles (seen: 0.67 to 0.83); the
      // rest agree on 94-100%. Flipped winding would give at most 0.33 on all of them.
      expect(r.agree / r.total, f.path).toBeGreaterThan(0.6);
      agree += r.agree;
      total += r.total;
    }
    expect(agree / total).toBeGreaterThan(0.95);
  });

  it('has LODs whose frame counts differ from the base model, reported by diagnoseLODs', () => {
    const byPath = new Map(files.map((f) => [f.path, parseMD3(f.bytes)]));
    let mismatches = 0;
    for (const [path, base] of byPath) {
      if (/_\d\.md3$/.test(path)) continue;
      const lods = [1, 2]
        .map((i) => byPath.get(path.replace(/\.md3$/, `_${i}.md3`)))
        .filter((m) => m !== undefined);
      mismatches += diagnoseLODs(base, lods).filter((d) => d.code === 'LOD_FRAME_COUNT').length;
    }
    expect(mismatches).toBeGreaterThan(0);
  });
});
