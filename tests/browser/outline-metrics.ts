/**
 * Outline quality, measured on two pictures of the same frame from the same camera: the bare
 * model (outline `none`) and the model outlined (mode and width set, colour #ff00ff), both
 * rendered by `md3toon.snapshot(undefined, undefined, true)` at the canvas's device-pixel size
 * with a transparent background (alpha 0 where nothing is drawn). Pure: no browser, no
 * Playwright, so that the unit tests (tests/utils/outline-metrics.test.ts) run it on synthetic
 * masks.
 *
 * Definitions (all in device pixels; the outline width asked for is W CSS px, so Wd = W *
 * pixelRatio device px):
 *
 * - M, the bare silhouette: the pixels of the bare render with alpha >= 128.
 * - Ink: the pixels not in M with alpha >= 128 in the outlined render.
 * - d(p): the exact Euclidean distance from pixel p's centre to the nearest centre of an M pixel
 *   (Felzenszwalb and Huttenlocher's linear-time transform, {@link edt}); the distance from the
 *   silhouette is s(p) = d(p) - 0.5 (a pixel next to M, d = 1, is half a pixel from its edge).
 * - P1, the outline follows the silhouette everywhere: the boundary pixels of M are the M pixels
 *   with a 4-neighbour outside M, leaving out pixels on the picture's border; one is inked when
 *   one of its 8 neighbours is ink. P1 is the inked fraction (1 when there is no boundary).
 * - P2, the outline stays near the silhouette: the fraction of ink pixels with s > Wd + 1.5
 *   (0 when there is no ink). Spikes past the ends of edges, and lines of inner edges that show
 *   beside the model, count here.
 * - P3, the outline is solid: among the pixels outside M with s <= Wd - 1, the fraction that is
 *   ink. None such when Wd < 1.5 (the nearest outside pixel has s = 0.5): then n = 0 and P3 is
 *   null, not measured.
 * - Also, informational: the number of ink pixels, their mean s, and the 99th percentile of
 *   their s (nearest rank).
 *
 * The thresholds the browser spec holds them to: P1 == 1, P2 <= 0.01, P3 >= 0.95.
 */

/** Alpha at or above this counts as drawn. */
export const ALPHA_DRAWN = 128;

/** Stands for "no M pixel in this row or column" in the transform: far beyond any picture. */
const FAR = 1e20;

/** Where the parabolas rooted at p and q (p < q) of heights g[p] and g[q] cross. */
function intersection(g: Float64Array, p: number, q: number): number {
  return (g[q] + q * q - (g[p] + p * p)) / (2 * (q - p));
}

/**
 * One-dimensional squared distance transform of `f` (n samples, stride `stride` from `offset`)
 * into `out` at the same places: out[q] = min over p of (q - p)^2 + f[p]. The lower envelope of
 * the parabolas rooted at each p, in O(n). `v`, `z` and `g` are scratch of n, n + 1 and n.
 */
function edt1d(
  f: Float64Array,
  offset: number,
  stride: number,
  n: number,
  out: Float64Array,
  v: Int32Array,
  z: Float64Array,
  g: Float64Array,
): void {
  for (let q = 0; q < n; q++) g[q] = f[offset + q * stride];
  let k = 0;
  // Start the envelope at the first finite sample: an infinite parabola is never lowest.
  let first = 0;
  while (first < n && g[first] >= FAR) first++;
  if (first === n) {
    for (let q = 0; q < n; q++) out[offset + q * stride] = FAR;
    return;
  }
  v[0] = first;
  z[0] = -Infinity;
  z[1] = Infinity;
  for (let q = first + 1; q < n; q++) {
    // Samples at FAR (nothing of the set there) are left out: they are never the lowest.
    if (g[q] >= FAR) continue;
    let s = intersection(g, v[k], q);
    // z[0] is -Infinity: this stops at k = 0 at the latest.
    while (s <= z[k]) {
      k--;
      s = intersection(g, v[k], q);
    }
    k++;
    v[k] = q;
    z[k] = s;
    z[k + 1] = Infinity;
  }
  k = 0;
  for (let q = 0; q < n; q++) {
    while (z[k + 1] < q) k++;
    const p = v[k];
    out[offset + q * stride] = (q - p) * (q - p) + g[p];
  }
}

/**
 * The exact Euclidean distance transform of a `w` x `h` mask (row-major, nonzero = in the set):
 * for each pixel, the distance from its centre to the centre of the nearest pixel in the set (0
 * on the set itself, Infinity everywhere when the set is empty). Squared distances are found
 * column by column, then row by row (Felzenszwalb and Huttenlocher, "Distance Transforms of
 * Sampled Functions", 2012), exact in O(w * h).
 */
export function edt(mask: ArrayLike<number | boolean>, w: number, h: number): Float64Array {
  const n = w * h;
  if (mask.length !== n) throw new RangeError(`edt: mask of ${mask.length} for ${w} x ${h}`);
  const f = new Float64Array(n);
  for (let i = 0; i < n; i++) f[i] = mask[i] ? 0 : FAR;
  const longest = Math.max(w, h);
  const v = new Int32Array(longest);
  const z = new Float64Array(longest + 1);
  const g = new Float64Array(longest);
  for (let x = 0; x < w; x++) edt1d(f, x, w, h, f, v, z, g);
  for (let y = 0; y < h; y++) edt1d(f, y * w, 1, w, f, v, z, g);
  for (let i = 0; i < n; i++) f[i] = f[i] >= FAR ? Infinity : Math.sqrt(f[i]);
  return f;
}

/** The mask of pixels with alpha >= {@link ALPHA_DRAWN} in RGBA bytes. */
export function drawnMask(rgba: ArrayLike<number>, w: number, h: number): Uint8Array {
  const mask = new Uint8Array(w * h);
  for (let i = 0; i < w * h; i++) mask[i] = rgba[i * 4 + 3] >= ALPHA_DRAWN ? 1 : 0;
  return mask;
}

export interface OutlineInput {
  /** The bare render's coverage: RGBA bytes (alpha tested) or a 0/1 mask of width * height. */
  bare: ArrayLike<number>;
  /** The outlined render's coverage, the same way. */
  outlined: ArrayLike<number>;
  width: number;
  height: number;
  /** The outline's width in device pixels (CSS width times the pixel ratio). */
  deviceWidth: number;
}

export interface OutlineMetrics {
  /** Fraction of M's boundary pixels with ink among their 8 neighbours (1 with no boundary). */
  p1: number;
  /** Fraction of ink pixels with s > deviceWidth + 1.5 (0 with no ink). */
  p2: number;
  /** Fraction of outside pixels with s <= deviceWidth - 1 that are ink; null when there are none. */
  p3: number | null;
  counts: {
    /** Pixels of M. */
    model: number;
    /** Boundary pixels of M (not on the picture's border). */
    boundary: number;
    /** Of them, those with ink beside them. */
    boundaryInked: number;
    /** Ink pixels. */
    ink: number;
    /** Ink pixels farther than deviceWidth + 1.5 from the silhouette. */
    inkFar: number;
    /** Pixels outside M within deviceWidth - 1 of the silhouette (P3's n). */
    near: number;
    /** Of them, ink. */
    nearInked: number;
  };
  /** Mean s of the ink pixels (NaN with no ink). */
  meanInkDistance: number;
  /** 99th percentile (nearest rank) of the ink pixels' s (NaN with no ink). */
  p99InkDistance: number;
  /** Largest s of an ink pixel (NaN with no ink). */
  maxInkDistance: number;
  /** Up to 20 boundary pixels with no ink beside them, [x, y] (P1's misses). */
  uninked: [number, number][];
  /** Up to 20 ink pixels past deviceWidth + 1.5, [x, y, s] (P2's misses). */
  far: [number, number, number][];
}

const SAMPLES = 20;

/** 0/1 per pixel from either a 0/1 mask (length w * h) or RGBA bytes (length 4 * w * h). */
function coverage(data: ArrayLike<number>, w: number, h: number, what: string): Uint8Array {
  if (data.length === w * h * 4) return drawnMask(data, w, h);
  if (data.length === w * h) {
    const mask = new Uint8Array(w * h);
    for (let i = 0; i < w * h; i++) mask[i] = data[i] ? 1 : 0;
    return mask;
  }
  throw new RangeError(`outlineMetrics: ${what} has ${data.length} values for ${w} x ${h}`);
}

/** Measures P1, P2 and P3 (see the file's header) of an outlined render against the bare one. */
export function outlineMetrics(input: OutlineInput): OutlineMetrics {
  const { width: w, height: h, deviceWidth: wd } = input;
  const model = coverage(input.bare, w, h, 'bare');
  const drawn = coverage(input.outlined, w, h, 'outlined');
  const d = edt(model, w, h);
  const ink = new Uint8Array(w * h);
  const inkS: number[] = [];
  const far: [number, number, number][] = [];
  let modelCount = 0;
  let inkFar = 0;
  let near = 0;
  let nearInked = 0;
  const farLimit = wd + 1.5;
  const nearLimit = wd - 1;
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const i = y * w + x;
      if (model[i]) {
        modelCount++;
        continue;
      }
      const s = d[i] - 0.5;
      const inked = drawn[i] === 1;
      if (inked) {
        ink[i] = 1;
        inkS.push(s);
        if (s > farLimit) {
          inkFar++;
          if (far.length < SAMPLES) far.push([x, y, s]);
        }
      }
      if (s <= nearLimit) {
        near++;
        if (inked) nearInked++;
      }
    }
  }
  let boundary = 0;
  let boundaryInked = 0;
  const uninked: [number, number][] = [];
  for (let y = 1; y < h - 1; y++) {
    for (let x = 1; x < w - 1; x++) {
      const i = y * w + x;
      if (!model[i]) continue;
      if (model[i - 1] && model[i + 1] && model[i - w] && model[i + w]) continue;
      boundary++;
      let inked = false;
      for (let dy = -1; dy <= 1 && !inked; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          if (ink[i + dy * w + dx]) {
            inked = true;
            break;
          }
        }
      }
      if (inked) boundaryInked++;
      else if (uninked.length < SAMPLES) uninked.push([x, y]);
    }
  }
  inkS.sort((a, b) => a - b);
  const inkCount = inkS.length;
  const mean = inkCount > 0 ? inkS.reduce((a, b) => a + b, 0) / inkCount : Number.NaN;
  const p99 = inkCount > 0 ? inkS[Math.max(0, Math.ceil(0.99 * inkCount) - 1)] : Number.NaN;
  return {
    p1: boundary > 0 ? boundaryInked / boundary : 1,
    p2: inkCount > 0 ? inkFar / inkCount : 0,
    p3: near > 0 ? nearInked / near : null,
    counts: {
      model: modelCount,
      boundary,
      boundaryInked,
      ink: inkCount,
      inkFar,
      near,
      nearInked,
    },
    meanInkDistance: mean,
    p99InkDistance: p99,
    maxInkDistance: inkCount > 0 ? inkS[inkCount - 1] : Number.NaN,
    uninked,
    far,
  };
}

/**
 * A picture of the measurement, RGBA bytes, for looking at a failure: M grey, ink magenta, ink
 * past the P2 limit yellow, boundary pixels with no ink beside them red, P3's pixels that are
 * not ink blue, the rest transparent.
 */
export function metricsPicture(input: OutlineInput): Uint8Array {
  const { width: w, height: h, deviceWidth: wd } = input;
  const model = coverage(input.bare, w, h, 'bare');
  const drawn = coverage(input.outlined, w, h, 'outlined');
  const d = edt(model, w, h);
  const out = new Uint8Array(w * h * 4);
  const put = (i: number, r: number, g: number, b: number) => out.set([r, g, b, 255], i * 4);
  for (let i = 0; i < w * h; i++) {
    const s = d[i] - 0.5;
    if (model[i]) put(i, 128, 128, 128);
    else if (drawn[i]) {
      if (s > wd + 1.5) put(i, 255, 255, 0);
      else put(i, 255, 0, 255);
    } else if (s <= wd - 1) put(i, 0, 64, 255);
  }
  for (let y = 1; y < h - 1; y++) {
    for (let x = 1; x < w - 1; x++) {
      const i = y * w + x;
      if (!model[i] || (model[i - 1] && model[i + 1] && model[i - w] && model[i + w])) continue;
      let inked = false;
      for (let dy = -1; dy <= 1; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const j = i + dy * w + dx;
          if (!model[j] && drawn[j]) inked = true;
        }
      }
      if (!inked) put(i, 255, 0, 0);
    }
  }
  return out;
}
