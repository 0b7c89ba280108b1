import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import type { ModelSummary } from '../../src/cli/inspect.js';
import { HEADER, SURFACE } from '../../src/formats/md3/constants.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';

/**
 * The real command, as a user runs it: `bin/md3-toon.js` loads dist/, so `npm run build:lib`
 * (tsc -p tsconfig.lib.json) must have run first; the test command does.
 */
const BIN = fileURLToPath(new URL('../../bin/md3-toon.js', import.meta.url));

function cli(...args: string[]) {
  const r = spawnSync(process.execPath, [BIN, ...args], {
    encoding: 'utf8',
    maxBuffer: 256 * 1024 * 1024,
  });
  if (r.error) throw r.error;
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

interface RawCounts {
  frames: number;
  tags: number;
  surfaces: { shaders: number; vertices: number; triangles: number; frames: number }[];
}

/** The header counts, read field by field without the library's parser. */
function rawCounts(bytes: Uint8Array): RawCounts {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const i32 = (offset: number) => view.getInt32(offset, true);
  const surfaces: RawCounts['surfaces'] = [];
  let at = i32(HEADER.ofsSurfaces);
  for (let i = 0; i < i32(HEADER.numSurfaces); i++) {
    surfaces.push({
      shaders: i32(at + SURFACE.numShaders),
      vertices: i32(at + SURFACE.numVerts),
      triangles: i32(at + SURFACE.numTriangles),
      frames: i32(at + SURFACE.numFrames),
    });
    at += i32(at + SURFACE.ofsEnd);
  }
  return { frames: i32(HEADER.numFrames), tags: i32(HEADER.numTags), surfaces };
}

const temp = mkdtempSync(join(tmpdir(), 'md3-toon-real-cli-'));
afterAll(() => {
  rmSync(temp, { recursive: true, force: true });
});

describe('md3-toon inspect on the OpenArena player pack', () => {
  const archive = PK3Archive.open(readOpenArenaPk3());
  const entries = archive.list('.md3').sort((a, b) => (a.path < b.path ? -1 : 1));

  it('prints one JSON line per model, with the counts the headers hold', () => {
    const r = cli('inspect', OPENARENA_PK3, '--json');
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const lines = r.stdout.trimEnd().split('\n');
    expect(lines).toHaveLength(60);
    expect(entries).toHaveLength(60);
    lines.forEach((line, i) => {
      const doc = JSON.parse(line) as ModelSummary;
      const entry = entries[i];
      expect(doc.file).toBe(`${OPENARENA_PK3}:${entry.name}`);
      const raw = rawCounts(archive.read(entry));
      expect(
        {
          frames: doc.frames,
          tags: doc.tags.length,
          surfaces: doc.surfaces.map((s) => ({
            shaders: s.shaders.length,
            vertices: s.vertices,
            triangles: s.triangles,
            frames: s.frames,
          })),
        },
        entry.name,
      ).toEqual(raw);
      expect(doc.bounds.min).toHaveLength(3);
      expect(Array.isArray(doc.diagnostics)).toBe(true);
    });
  });

  it('reports a truncated real model in one stderr line, exit 1', () => {
    const entry = entries.find((e) => e.path.endsWith('/lower.md3'));
    expect(entry).toBeDefined();
    const bytes = archive.read(entry!);
    const file = join(temp, 'lower.md3');
    writeFileSync(file, bytes.subarray(0, Math.floor(bytes.length / 2)));
    const r = cli('inspect', file, '--json');
    expect(r.code).toBe(1);
    expect(r.stdout).toBe('');
    const lines = r.stderr.trimEnd().split('\n');
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/^md3-toon: .*lower\.md3: .*\(offset 0x[0-9a-f]+\)$/);
  });
});

describe('md3-toon inspect on players', () => {
  it('summarises a player of the pack and the same player from a folder', () => {
    const r = cli('inspect', '--json', `${OPENARENA_PK3}:models/players/sergei`);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const doc = JSON.parse(r.stdout);
    expect(doc).toMatchObject({ kind: 'player', name: 'sergei', lodLevels: [1, 2] });
    expect(doc.skins.map((s: { name: string }) => s.name)).toEqual(['default', 'blue', 'red']);
    expect(doc.parts.upper.tags).toEqual(['tag_weapon', 'tag_torso', 'tag_head']);
    expect(doc.animations.length).toBeGreaterThanOrEqual(25);

    // The player's folder, extracted: the same parts, skins and animations.
    const archive = PK3Archive.open(readOpenArenaPk3());
    const root = join(temp, 'content');
    for (const entry of archive.list()) {
      if (!entry.path.startsWith('models/players/sergei/') || entry.isDirectory) continue;
      const file = join(root, ...entry.path.split('/'));
      mkdirSync(dirname(file), { recursive: true });
      writeFileSync(file, archive.read(entry));
    }
    const folder = cli('inspect', '--json', join(root, 'models', 'players', 'sergei'));
    expect(folder.stderr).toBe('');
    const fromFolder = JSON.parse(folder.stdout);
    // The same but where the files came from: the pack, or the folder.
    expect({ ...fromFolder, file: '', sources: {} }).toEqual({ ...doc, file: '', sources: {} });
    expect(Object.keys(fromFolder.sources)).toEqual(Object.keys(doc.sources));
    expect(new Set(Object.values(doc.sources))).toEqual(new Set([OPENARENA_PK3]));
    const folderPath = join(root, 'models', 'players', 'sergei');
    expect(new Set(Object.values(fromFolder.sources))).toEqual(new Set([folderPath]));
  });

  it('names the players there are when the one asked for is missing', () => {
    const r = cli('inspect', `${OPENARENA_PK3}:models/players/sarge`);
    expect(r.code).toBe(1);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/no player "sarge" .*there are assassin, beret/);
  });
});
