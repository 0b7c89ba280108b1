import { describe, expect, it } from 'vitest';
import { indicesToCCW, positionsToYUp, tagMatrixYUp } from '../../../src/formats/md3/coords.js';

/** Applies a column-major 4x4 matrix to a point. */
function apply(m: Float32Array, p: number[]): number[] {
  return [0, 1, 2].map((r) => m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
}

describe('Quake Z-up to three.js Y-up', () => {
  it('maps forward to +Z, left to +X and up to +Y', () => {
    const out = positionsToYUp(new Float32Array([1, 0, 0, 0, 1, 0, 0, 0, 1]));
    expect(Array.from(out)).toEqual([0, 0, 1, 1, 0, 0, 0, 1, 0]);
  });

  it('reverses the winding of every triangle', () => {
    expect(Array.from(indicesToCCW(new Uint32Array([0, 1, 2, 3, 4, 5])))).toEqual([
      0, 2, 1, 3, 5, 4,
    ]);
  });

  it('converts a tag so that it transforms converted points as the Quake tag does', () => {
    // A tag turned 90 degrees about Quake Z (forward becomes left) and moved up 10.
    const axes = new Float32Array([0, 1, 0, -1, 0, 0, 0, 0, 1]);
    const origins = new Float32Array([2, 3, 10]);
    const m = tagMatrixYUp(origins, axes, 0);
    const quakeLocal = [1, 0, 0];
    // Quake: world = origin + sum(local[i] * axis[i]) = (2, 3, 10) + (0, 1, 0).
    const quakeWorld = [2, 4, 10];
    const toThree = (p: number[]) => Array.from(positionsToYUp(new Float32Array(p)));
    const got = apply(m, toThree(quakeLocal));
    expect(got.map((v) => Math.round(v * 1e6) / 1e6)).toEqual(toThree(quakeWorld));
  });
});
