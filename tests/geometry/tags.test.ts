import { describe, expect, it } from 'vitest';
import { tagMatrixYUp } from '../../src/formats/md3/coords.js';
import type { MD3Tags } from '../../src/formats/md3/types.js';
import { lerpTag, tagFrameCount, tagIndex, tagMatrix4 } from '../../src/geometry/tags.js';

/** Two tags over two frames; tag_b turns 90 degrees about Z (forward becomes left). */
function tags(): MD3Tags {
  const identity = [1, 0, 0, 0, 1, 0, 0, 0, 1];
  const turned = [0, 1, 0, -1, 0, 0, 0, 0, 1];
  return {
    names: ['tag_a', 'tag_b', 'tag_a'],
    origins: new Float32Array([0, 0, 0, 1, 2, 3, 9, 9, 9, 0, 0, 0, 5, 6, 7, 9, 9, 9]),
    axes: new Float32Array([
      ...identity,
      ...identity,
      ...identity,
      ...identity,
      ...turned,
      ...identity,
    ]),
  };
}

function rowLength(axis: Float32Array, row: number): number {
  return Math.hypot(axis[row * 3], axis[row * 3 + 1], axis[row * 3 + 2]);
}

describe('tagIndex', () => {
  it('finds the first tag of that name, case and all, or -1', () => {
    const t = tags();
    expect(tagIndex(t, 'tag_a')).toBe(0);
    expect(tagIndex(t, 'tag_b')).toBe(1);
    expect(tagIndex(t, 'TAG_A')).toBe(-1);
    expect(tagFrameCount(t)).toBe(2);
  });
});

describe('lerpTag', () => {
  it('gives the frames exactly at t = 0 and t = 1', () => {
    const t = tags();
    const a = lerpTag(t, 1, 0, 1, 0);
    expect(Array.from(a.origin)).toEqual([1, 2, 3]);
    expect(Array.from(a.axis)).toEqual(Array.from(t.axes.subarray(9, 18)));
    const b = lerpTag(t, 1, 0, 1, 1);
    expect(Array.from(b.origin)).toEqual([5, 6, 7]);
    expect(Array.from(b.axis)).toEqual(Array.from(t.axes.subarray(36, 45)));
  });

  it('interpolates the origin linearly and renormalises each axis row', () => {
    const r = lerpTag(tags(), 1, 0, 1, 0.5);
    expect(Array.from(r.origin)).toEqual([3, 4, 5]);
    for (let row = 0; row < 3; row++) expect(rowLength(r.axis, row)).toBeCloseTo(1, 6);
    // Halfway between forward (1, 0, 0) and (0, 1, 0): the 45 degree direction.
    expect(r.axis[0]).toBeCloseTo(Math.SQRT1_2, 6);
    expect(r.axis[1]).toBeCloseTo(Math.SQRT1_2, 6);
  });

  it('reuses `out`', () => {
    const out = { origin: new Float32Array(3), axis: new Float32Array(9) };
    expect(lerpTag(tags(), 0, 0, 1, 0.25, out)).toBe(out);
  });

  it('leaves a zero row zero, as VectorNormalize does', () => {
    const t = tags();
    t.axes.fill(0, 9, 12);
    expect(Array.from(lerpTag(t, 1, 0, 0, 0).axis.subarray(0, 3))).toEqual([0, 0, 0]);
  });

  it('throws a RangeError for a frame or tag that does not exist', () => {
    const t = tags();
    expect(() => lerpTag(t, 0, 0, 2, 0.5)).toThrow(RangeError);
    expect(() => lerpTag(t, 0, -1, 0, 0.5)).toThrow(/frame -1 of tag "tag_a"/);
    expect(() => lerpTag(t, 0, 0.5, 1, 0.5)).toThrow(RangeError);
    expect(() => lerpTag(t, 3, 0, 1, 0.5)).toThrow(/tag 3 does not exist/);
    expect(() => lerpTag(t, -1, 0, 1, 0.5)).toThrow(RangeError);
  });
});

describe('tagMatrix4', () => {
  it('puts the axis rows in the basis columns and the origin in the translation', () => {
    const r = lerpTag(tags(), 1, 1, 1, 0);
    const m = tagMatrix4(r.origin, r.axis);
    expect(Array.from(m)).toEqual([0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1]);
    // Local forward (1, 0, 0) lands at origin + forward row.
    const p = [0, 1, 2].map((row) => m[row] + m[12 + row]);
    expect(p).toEqual([5, 7, 7]);
  });

  it('is tagMatrixYUp before the change of axes', () => {
    const r = lerpTag(tags(), 1, 0, 1, 0.3);
    const file = tagMatrix4(r.origin, r.axis);
    const three = tagMatrixYUp(r.origin, r.axis, 0);
    // three = P file P^-1 with three axis i = Quake axis FROM[i].
    const from = [1, 2, 0];
    for (let col = 0; col < 3; col++) {
      for (let row = 0; row < 3; row++) {
        expect(three[col * 4 + row]).toBe(file[from[col] * 4 + from[row]]);
      }
      expect(three[12 + col]).toBe(file[12 + from[col]]);
    }
  });
});
