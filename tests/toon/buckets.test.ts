import { describe, expect, it } from 'vitest';
import * as subdivision from '../../src/geometry/subdivide/index.js';
import { bucketOf, defaultThresholds, MAX_BUCKETS } from '../../src/toon/buckets.js';
import { caught } from '../utils/errors.js';

describe('bucketOf and defaultThresholds', () => {
  it('puts a value exactly on a threshold in the upper bucket', () => {
    expect(bucketOf(-5, [0.25, 0.5, 0.75])).toBe(0);
    expect(bucketOf(0.25, [0.25, 0.5, 0.75])).toBe(1);
    expect(bucketOf(0.6, [0.25, 0.5, 0.75])).toBe(2);
    expect(bucketOf(1, [0.25, 0.5, 0.75])).toBe(3);
    expect(bucketOf(Number.NaN, [0.5])).toBe(0);
  });

  it('spaces thresholds evenly over [0, 1]', () => {
    expect(defaultThresholds(4)).toEqual([0.25, 0.5, 0.75]);
    expect(defaultThresholds(2)).toEqual([0.5]);
    expect(defaultThresholds(1)).toEqual([]);
    expect(defaultThresholds(8)).toHaveLength(7);
    for (const bad of [0, 9, 2.5, Number.NaN]) {
      expect(caught(() => defaultThresholds(bad), Error).message).toMatch(/buckets/);
    }
  });

  it('are the ones the subdivision exports', () => {
    expect(subdivision.MAX_BUCKETS).toBe(MAX_BUCKETS);
    expect(subdivision.bucketOf).toBe(bucketOf);
    expect(subdivision.defaultThresholds).toBe(defaultThresholds);
  });
});
