import { describe, expect, it } from 'vitest';
import type { Polyline } from '../../src/geometry/visible-lines.js';
import { compareMasks, rasterPolylines } from './raster-polylines.js';

function line(points: number[], width: number, closed = false): Polyline {
  return { points, width, color: 0, closed, edges: [] };
}

function covered(mask: Uint8Array, width: number): [number, number][] {
  const out: [number, number][] = [];
  mask.forEach((v, i) => {
    if (v) out.push([i % width, Math.floor(i / width)]);
  });
  return out;
}

const count = (mask: Uint8Array) => mask.reduce((n, v) => n + v, 0);

describe('rasterPolylines', () => {
  it('covers the pixels whose centres lie within half the width, caps included', () => {
    // Width 2 along y = 10: rows 9 and 10 (centres 0.5 away), x 9 to 20 (the caps reach the
    // centres 9.5 and 20.5, 0.71 from the ends).
    const mask = rasterPolylines([line([10, 10, 20, 10], 2)], 32, 32);
    const expected: [number, number][] = [];
    for (let y = 9; y <= 10; y++) for (let x = 9; x <= 20; x++) expected.push([x, y]);
    expect(covered(mask, 32)).toEqual(expected);
  });

  it('covers about the area of the stroke', () => {
    const mask = rasterPolylines([line([20, 30, 120, 90], 6)], 160, 120);
    const area = 6 * Math.hypot(100, 60) + Math.PI * 9;
    expect(Math.abs(count(mask) - area) / area).toBeLessThan(0.02);
  });

  it('rounds the outside of a corner', () => {
    const mask = rasterPolylines([line([10, 10, 30, 10, 30, 30], 6)], 40, 40);
    // (32.5, 8.5) is 2.9 from the corner (30, 10); (32.5, 7.5) is 3.5, so not drawn (a miter would).
    expect(mask[8 * 40 + 32]).toBe(1);
    expect(mask[7 * 40 + 32]).toBe(0);
  });

  it('draws the closing segment of a closed line only', () => {
    const points = [10, 10, 30, 10, 30, 30];
    const mid = 20 * 40 + 20; // (20.5, 20.5), on the segment from (30, 30) back to (10, 10)
    expect(rasterPolylines([line(points, 2)], 40, 40)[mid]).toBe(0);
    expect(rasterPolylines([line(points, 2, true)], 40, 40)[mid]).toBe(1);
  });

  it('draws a repeated point as a dot, and clips at the picture', () => {
    // Centres within 2 of (5, 5): the 4 at 0.71, the 8 at 1.58.
    expect(count(rasterPolylines([line([5, 5, 5, 5], 4)], 16, 16))).toBe(12);
    expect(count(rasterPolylines([line([0, 0, 0, 0], 4)], 16, 16))).toBe(3);
  });
});

describe('compareMasks', () => {
  it('counts the pixels in both, and in each only', () => {
    expect(compareMasks(Uint8Array.of(1, 1, 0, 0, 1), Uint8Array.of(1, 0, 1, 0, 1))).toEqual({
      both: 2,
      onlyA: 1,
      onlyB: 1,
    });
  });
});
