/**
 * The buckets of sketch rendering: a shading value `s = dot(N, L)` per vertex or pixel falls in
 * one of a few buckets, split by ascending thresholds, each drawn with its own stroke texture.
 * The subdivision (src/geometry/subdivide/), the sketch material (src/three/sketch-material.ts)
 * and the stroke textures (sketch-textures.ts) take their limits and defaults from here.
 *
 * Pure: no three.js.
 */

/**
 * The most buckets (stroke textures) one subdivision or sketch can have. The subdivision's
 * bucket search is written for 8: three branchless binary steps (findBuckets of
 * src/geometry/subdivide/subdivide.ts), and a threshold in 3 bits in its WebAssembly kernel.
 */
export const MAX_BUCKETS = 8;

/**
 * The bucket of shading value `s`: how many of the ascending `thresholds` are at most `s`, so
 * that bucket `k` covers `[t_k, t_(k+1))` and a value exactly on a threshold is in the upper
 * bucket. NaN is in bucket 0.
 *
 * @example
 * ```ts
 * bucketOf(0.5, [0.25, 0.5, 0.75]); // 2
 * ```
 */
export function bucketOf(s: number, thresholds: ArrayLike<number>): number {
  let k = 0;
  while (k < thresholds.length && thresholds[k] <= s) k++;
  return k;
}

/**
 * Evenly spaced thresholds for `buckets` buckets of `s` in [0, 1]: `j / buckets` for
 * `j = 1 .. buckets - 1`. Everything below the first, back faces included, is bucket 0.
 *
 * @example
 * ```ts
 * defaultThresholds(4); // [0.25, 0.5, 0.75]
 * ```
 */
export function defaultThresholds(buckets: number): number[] {
  if (!Number.isInteger(buckets) || buckets < 1 || buckets > MAX_BUCKETS) {
    throw new Error(
      `subdivide: buckets must be a whole number from 1 to ${MAX_BUCKETS}, not ${buckets}`,
    );
  }
  const out: number[] = [];
  for (let j = 1; j < buckets; j++) out.push(j / buckets);
  return out;
}
