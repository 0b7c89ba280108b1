/**
 * The statistics the benchmarks report of their samples, in one place: the median, the range,
 * and the rounding of what goes into the JSON. Pure, for the Node benchmarks and the pages alike.
 */

/** The median, least and greatest of a set of samples. */
export interface Summary {
  median: number;
  min: number;
  max: number;
}

/** The middle of `sorted` (ascending): the mean of the two middle values for an even count. */
function middle(sorted: readonly number[]): number {
  const mid = sorted.length >> 1;
  return sorted.length % 2 === 1 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
}

function ascending(values: readonly number[]): number[] {
  return [...values].sort((a, b) => a - b);
}

/** The median of `values`: the mean of the two middle ones for an even count. */
export function median(values: readonly number[]): number {
  return middle(ascending(values));
}

/**
 * The median, least and greatest of `values` (at least one), each rounded to `digits` decimals
 * when given.
 *
 * @example
 * ```ts
 * summarize([3, 1, 2, 10]); // { median: 2.5, min: 1, max: 10 }
 * ```
 */
export function summarize(values: readonly number[], digits?: number): Summary {
  const sorted = ascending(values);
  const s = { median: middle(sorted), min: sorted[0], max: sorted[sorted.length - 1] };
  if (digits === undefined) return s;
  return { median: round(s.median, digits), min: round(s.min, digits), max: round(s.max, digits) };
}

/** `v` rounded to `digits` decimals, as the benchmarks' JSON holds it. */
export function round(v: number, digits: number): number {
  return Math.round(v * 10 ** digits) / 10 ** digits;
}
