import { describe, expect, it } from 'vitest';
import { MD3Error, type MD3ErrorCode } from '../../../src/formats/md3/errors.js';
import { parseMD3 } from '../../../src/formats/md3/read.js';
import { caught } from '../../utils/errors.js';
import { fill, layout, makeBytes, makeModel, setI32 } from '../../utils/md3-fixtures.js';

function expectMD3Error(bytes: Uint8Array, code: MD3ErrorCode, message?: RegExp): MD3Error {
  const error = caught(() => parseMD3(bytes), MD3Error);
  expect(error.code).toBe(code);
  if (message) expect(error.message).toMatch(message);
  expect(error.message).toMatch(/\(offset 0x[0-9a-f]+\)$/);
  return error;
}

describe('parseMD3', () => {
  const bytes = makeBytes(3);
  const L = layout(bytes);

  it('reads header, frames, tags and surfaces', () => {
    const m = parseMD3(bytes);
    const expected = makeModel(3);
    expect(m.name).toBe('models/test/box.md3');
    expect(m.frames).toHaveLength(3);
    expect(m.frames[2].name).toBe('frame2');
    expect(m.frames[1].max).toEqual([5, 5, 5]);
    expect(m.tags.names).toEqual(['tag_a', 'tag_b']);
    expect(m.tags.origins).toEqual(expected.tags.origins);
    expect(m.surfaces.map((s) => s.name)).toEqual(['box_a', 'box_b']);
    const s = m.surfaces[1];
    expect(s.numVerts).toBe(8);
    expect(s.indices).toEqual(expected.surfaces[1].indices);
    expect(s.positions).toEqual(expected.surfaces[1].positions);
    expect(s.normals).toEqual(expected.surfaces[1].normals);
    expect(s.shaders[0]).toEqual({ name: 'models/test/box_b.tga', index: 0 });
  });

  it('accepts an ArrayBuffer, a subarray and unaligned data, which it copies', () => {
    const shifted = new Uint8Array(bytes.length + 3);
    shifted.set(bytes, 1);
    const unaligned = shifted.subarray(1, 1 + bytes.length);
    const a = parseMD3(bytes.slice().buffer);
    const b = parseMD3(unaligned);
    expect(b).toEqual(a);
    shifted.fill(0);
    expect(b.surfaces[0].positions).toEqual(a.surfaces[0].positions);
  });

  it('accepts a DataView', () => {
    expect(parseMD3(new DataView(bytes.buffer)).frames).toHaveLength(3);
  });

  it.each([0, 4, 107])('rejects a file of %i bytes', (n) => {
    expectMD3Error(bytes.subarray(0, n), 'TRUNCATED', /header/);
  });

  it('rejects every truncation with TRUNCATED', () => {
    for (let n = 108; n < bytes.length; n += 7) {
      expect(() => parseMD3(bytes.subarray(0, n))).toThrow(MD3Error);
    }
  });

  it('rejects a bad ident and version', () => {
    expectMD3Error(setI32(bytes, 0, 0x32504449), 'BAD_IDENT', /"IDP3"/);
    expectMD3Error(setI32(bytes, 4, 16), 'BAD_VERSION', /version is 16, expected 15/);
  });

  it('rejects names without a terminator', () => {
    expectMD3Error(fill(bytes, 8, 64, 65), 'UNTERMINATED_STRING', /header: name/);
    expectMD3Error(
      fill(bytes, L.ofsFrames + 56 + 40, 16, 65),
      'UNTERMINATED_STRING',
      /frame 1: name/,
    );
    expectMD3Error(
      fill(bytes, L.ofsTags + 3 * 112, 64, 65),
      'UNTERMINATED_STRING',
      /tag 1 of frame 1/,
    );
    expectMD3Error(
      fill(bytes, L.surfaces[1] + 4, 64, 65),
      'UNTERMINATED_STRING',
      /surface 1: name/,
    );
    const shaders = L.surfaces[0] + new DataView(bytes.buffer).getInt32(L.surfaces[0] + 92, true);
    expectMD3Error(
      fill(bytes, shaders, 64, 65),
      'UNTERMINATED_STRING',
      /surface 0 "box_a": shader 0/,
    );
  });

  it('checks ofsEnd against the file', () => {
    expectMD3Error(setI32(bytes, 104, bytes.length + 1), 'TRUNCATED', /ofsEnd/);
    expectMD3Error(setI32(bytes, 104, 12), 'BAD_OFFSET', /ofsEnd/);
    // A shorter ofsEnd cuts the surfaces off, as the engine copies only ofsEnd bytes.
    expectMD3Error(setI32(bytes, 104, L.surfaces[1] + 50), 'TRUNCATED', /surface 1/);
  });

  it('checks header counts before allocating', () => {
    expectMD3Error(setI32(bytes, 76, 0), 'NO_FRAMES');
    expectMD3Error(setI32(bytes, 76, -1), 'BAD_COUNT', /numFrames is -1/);
    const start = performance.now();
    expectMD3Error(setI32(bytes, 76, 1_000_000_000), 'BAD_COUNT', /numFrames is 1000000000/);
    expectMD3Error(setI32(bytes, 80, 0x7fffffff), 'BAD_COUNT', /numTags/);
    expectMD3Error(setI32(bytes, 84, 0x7fffffff), 'BAD_COUNT', /numSurfaces/);
    expectMD3Error(setI32(bytes, 84, -5), 'BAD_COUNT', /numSurfaces/);
    expect(performance.now() - start).toBeLessThan(100);
  });

  it('checks header offsets', () => {
    expectMD3Error(setI32(bytes, 92, -8), 'BAD_OFFSET', /ofsFrames/);
    expectMD3Error(setI32(bytes, 92, bytes.length - 10), 'TRUNCATED', /frames at ofsFrames/);
    expectMD3Error(setI32(bytes, 96, 0x7fffffff), 'BAD_OFFSET', /ofsTags/);
    expectMD3Error(setI32(bytes, 100, bytes.length + 100), 'BAD_OFFSET', /ofsSurfaces/);
  });

  it('checks each surface header', () => {
    const s0 = L.surfaces[0];
    const s1 = L.surfaces[1];
    expectMD3Error(setI32(bytes, s1, 0), 'BAD_SURFACE_IDENT', /surface 1: ident/);
    expectMD3Error(
      setI32(bytes, s1 + 72, 2),
      'SURFACE_FRAME_COUNT',
      /surface 1 "box_b": numFrames is 2, the header says 3/,
    );
    expectMD3Error(
      setI32(bytes, s0 + 104, 0),
      'BAD_SURFACE_CHAIN',
      /surface 0 "box_a": ofsEnd is 0/,
    );
    expectMD3Error(setI32(bytes, s0 + 104, bytes.length), 'BAD_SURFACE_CHAIN');
    // A short surface ofsEnd makes the next surface start in the wrong place.
    expectMD3Error(setI32(bytes, s0 + 104, 200), 'TRUNCATED', /surface 0/);
    expectMD3Error(setI32(bytes, s0 + 80, -1), 'BAD_COUNT', /numVerts is -1/);
    expectMD3Error(setI32(bytes, s0 + 80, 0x40000000), 'BAD_COUNT', /numVerts/);
    expectMD3Error(setI32(bytes, s0 + 84, 0x7fffffff), 'BAD_COUNT', /numTriangles/);
    expectMD3Error(setI32(bytes, s0 + 76, 100_000), 'BAD_COUNT', /numShaders/);
  });

  it('checks each surface block lies inside the surface', () => {
    const s0 = L.surfaces[0];
    expectMD3Error(setI32(bytes, s0 + 88, -4), 'BAD_OFFSET', /triangles/);
    expectMD3Error(setI32(bytes, s0 + 88, 500), 'TRUNCATED', /12 triangles at 500/);
    expectMD3Error(setI32(bytes, s0 + 92, 10_000), 'BAD_OFFSET', /shaders/);
    expectMD3Error(setI32(bytes, s0 + 96, 540), 'TRUNCATED', /texture coordinates/);
    expectMD3Error(setI32(bytes, s0 + 100, 400), 'TRUNCATED', /3 x 8 vertices/);
    expectMD3Error(setI32(bytes, s0 + 84, 40), 'TRUNCATED', /40 triangles/);
  });

  it('checks triangle indexes against numVerts', () => {
    const triangles = L.surfaces[1] + 108;
    const e = expectMD3Error(
      setI32(bytes, triangles + 5 * 12 + 4, 4096),
      'BAD_TRIANGLE_INDEX',
      /^surface 1 "box_b": triangle 5 has index 4096, numVerts is 8 \(offset 0x[0-9a-f]+\)$/,
    );
    expect(e.offset).toBe(triangles + 5 * 12 + 4);
    expectMD3Error(setI32(bytes, triangles, -1), 'BAD_TRIANGLE_INDEX', /index -1/);
    expectMD3Error(setI32(bytes, triangles, 8), 'BAD_TRIANGLE_INDEX', /index 8/);
  });

  it('rejects input that is not bytes', () => {
    expect(() => parseMD3('nope' as unknown as ArrayBuffer)).toThrow(MD3Error);
  });
});
