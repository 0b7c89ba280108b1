import { describe, expect, it } from 'vitest';
import { MD3Error } from '../../../src/formats/md3/errors.js';
import { parseMD3 } from '../../../src/formats/md3/read.js';
import type { MD3Model } from '../../../src/formats/md3/types.js';
import { writeMD3 } from '../../../src/formats/md3/write.js';
import { makeModel } from '../../utils/md3-fixtures.js';

function expectInvalid(edit: (m: MD3Model) => void, message: RegExp): void {
  const m = makeModel(2);
  edit(m);
  expect(() => writeMD3(m)).toThrow(MD3Error);
  expect(() => writeMD3(m)).toThrow(message);
}

describe('writeMD3', () => {
  it('round-trips: parseMD3(writeMD3(m)) equals m, and writing again gives the same bytes', () => {
    const m = makeModel(4);
    const bytes = writeMD3(m);
    const back = parseMD3(bytes);
    expect(back).toEqual(m);
    expect(writeMD3(back)).toEqual(bytes);
  });

  it('keeps a shader name field with bytes after its terminator', () => {
    const m = makeModel(1);
    const field = new Uint8Array(64);
    field.set([...'a.tga'].map((c) => c.charCodeAt(0)));
    field[40] = 0x55;
    m.surfaces[0].shaders[0] = { name: 'a.tga', index: 3, nameField: field };
    const back = parseMD3(writeMD3(m));
    expect(back.surfaces[0].shaders[0]).toEqual({ name: 'a.tga', index: 3, nameField: field });
  });

  it('writes the name, not a stale field, when the name changed', () => {
    const m = makeModel(1);
    const field = new Uint8Array(64).fill(0x41);
    field[10] = 0;
    m.surfaces[0].shaders[0] = { name: 'b.tga', index: 0, nameField: field };
    expect(parseMD3(writeMD3(m)).surfaces[0].shaders[0]).toEqual({ name: 'b.tga', index: 0 });
  });

  it('rejects inconsistent models with INVALID_MODEL', () => {
    expectInvalid((m) => {
      m.frames = [];
    }, /no frames/);
    expectInvalid((m) => {
      m.name = 'x'.repeat(64);
    }, /longer than 63/);
    expectInvalid((m) => {
      m.surfaces[1].indices[4] = 8;
    }, /surface 1 "box_b": triangle 1 has index 8, numVerts is 8/);
    expectInvalid((m) => {
      m.surfaces[0].positions[5] = 600;
    }, /vertex 1 of frame 0 is outside the int16 range/);
    expectInvalid((m) => {
      m.surfaces[0].numFrames = 3;
    }, /numFrames is 3/);
    expectInvalid((m) => {
      m.tags.axes = new Float32Array(3);
    }, /tags.axes/);
    expectInvalid((m) => {
      m.surfaces[0].st = new Float32Array(2);
    }, /st has 2 floats/);
    expectInvalid((m) => {
      m.surfaces[0].packedNormals = new Uint16Array(1);
    }, /packedNormals/);
    expectInvalid((m) => {
      m.frames[0].name = 'é€';
    }, /character 8364/);
  });
});
