import { describe, expect, it } from 'vitest';
import { parseMD3 } from '../../../src/formats/md3/read.js';
import {
  decodeCodes,
  decodeNormals,
  decodePositions,
  fileRecords,
} from '../../../src/formats/md3/records.js';
import { writeMD3 } from '../../../src/formats/md3/write.js';
import { PK3Archive } from '../../../src/formats/pk3.js';
import { packFrames } from '../../../src/three/frame-texture.js';
import { makeBytes, makeModel } from '../../utils/md3-fixtures.js';
import { readOpenArenaPk3 } from '../../utils/openarena.js';

describe('parseMD3 keeps the file records and decodes floats on demand', () => {
  const bytes = makeBytes(3);
  const expected = makeModel(3);

  it('decodes positions, normals and codes on first read, as the eager parse does', () => {
    const lazy = parseMD3(bytes);
    const eager = parseMD3(bytes, { decode: 'eager' });
    lazy.surfaces.forEach((s, i) => {
      const records = fileRecords(s);
      expect(records).toHaveLength(s.numFrames * s.numVerts * 4);
      expect(s.positions).toEqual(expected.surfaces[i].positions);
      expect(s.positions).toBe(s.positions); // cached
      expect(s.positions).toEqual(eager.surfaces[i].positions);
      expect(s.normals).toEqual(eager.surfaces[i].normals);
      expect(s.packedNormals).toEqual(eager.surfaces[i].packedNormals);
      expect(s.packedNormals).toEqual(expected.surfaces[i].packedNormals);
    });
    expect(lazy).toEqual(eager);
  });

  it('gives the records up once positions or codes are handed out or assigned', () => {
    const [a, b, c] = [parseMD3(bytes), parseMD3(bytes), parseMD3(bytes)];
    void a.surfaces[0].normals;
    expect(fileRecords(a.surfaces[0])).toBeDefined();
    void a.surfaces[0].positions;
    expect(fileRecords(a.surfaces[0])).toBeUndefined();
    expect(fileRecords(a.surfaces[1])).toBeDefined();
    void b.surfaces[0].packedNormals;
    expect(fileRecords(b.surfaces[0])).toBeUndefined();
    c.surfaces[0].positions = new Float32Array(
      c.surfaces[0].numFrames * c.surfaces[0].numVerts * 3,
    );
    expect(fileRecords(c.surfaces[0])).toBeUndefined();
    expect(c.surfaces[0].positions.every((v) => v === 0)).toBe(true);
  });

  it('writes the records back byte for byte, and changed floats as changed', () => {
    expect(writeMD3(parseMD3(bytes))).toEqual(bytes);
    const m = parseMD3(bytes);
    m.surfaces[1].positions[0] = 7.5;
    const again = parseMD3(writeMD3(m));
    expect(again.surfaces[1].positions[0]).toBe(7.5);
    expect(again.surfaces[1].positions.subarray(1)).toEqual(m.surfaces[1].positions.subarray(1));
  });

  it('views the input by default, copies it with copy: true or when unaligned', () => {
    const input = bytes.slice();
    const shared = parseMD3(input);
    const copied = parseMD3(input, { copy: true });
    const shifted = new Uint8Array(input.length + 1);
    shifted.set(input, 1);
    const unaligned = parseMD3(shifted.subarray(1));
    for (const s of shared.surfaces) {
      expect(s.indices.buffer).toBe(input.buffer);
      expect(s.st.buffer).toBe(input.buffer);
      expect(fileRecords(s)?.buffer).toBe(input.buffer);
    }
    for (const m of [copied, unaligned]) {
      const buffers = new Set(
        m.surfaces.flatMap((s) => [s.indices.buffer, fileRecords(s)?.buffer]),
      );
      // One block for the whole model, not the input.
      expect(buffers.size).toBe(1);
      expect(buffers.has(input.buffer)).toBe(false);
      expect(m).toEqual(shared);
    }
    input.fill(0);
    expect(copied.surfaces[0].positions).toEqual(expected.surfaces[0].positions);
  });

  it('stays a plain object: structuredClone and spreading carry the decoded arrays', () => {
    const m = parseMD3(bytes);
    const clone = structuredClone(m);
    expect(Object.getOwnPropertyDescriptor(clone.surfaces[0], 'positions')?.value).toBeInstanceOf(
      Float32Array,
    );
    expect(clone).toEqual(parseMD3(bytes, { decode: 'eager' }));
    const spread = { ...parseMD3(bytes).surfaces[1] };
    expect(spread.positions).toEqual(expected.surfaces[1].positions);
    expect(fileRecords(spread)).toBeUndefined();
  });

  it('decodes records of the int16 extremes and every code bit', () => {
    const records = new Int16Array([-32768, 32767, 0, -1, 64, -64, 1, 0x1234]);
    expect(decodePositions(records)).toEqual(
      new Float32Array([-512, 32767 / 64, 0, 1, -1, 1 / 64]),
    );
    expect(decodeCodes(records)).toEqual(new Uint16Array([0xffff, 0x1234]));
    expect(decodeNormals(records)).toHaveLength(6);
  });
});

describe('packFrames from the records', () => {
  const archive = PK3Archive.open(readOpenArenaPk3());
  const path = 'models/players/sergei/upper.md3';
  const file = archive.read(archive.list('.md3').find((e) => e.path === path) ?? path);

  it('builds the same texture from the records as from the floats, decoding nothing', () => {
    const model = parseMD3(file);
    let views = 0;
    for (const s of model.surfaces) {
      const fast = packFrames(s);
      expect(fileRecords(s)).toBeDefined();
      if (fast.data.buffer === file.buffer) views++;
      expect(fast.width * fast.height).toBeGreaterThanOrEqual(s.numFrames * s.numVerts);
      void s.positions;
      const slow = packFrames(s);
      expect(slow.width).toBe(fast.width);
      expect(slow.height).toBe(fast.height);
      expect(slow.data).toEqual(fast.data);
    }
    // Where the layout has no padding the texture's data is the file's own bytes.
    expect(views).toBeGreaterThan(0);
  });
});
