/**
 * The visible parts of the outline's edges, for vector export (as Blender Freestyle's SVG
 * exporter writes its strokes): the outline's ID pass holds, in each pixel, the number of the edge
 * whose line is visible there; {@link visibleSpans} turns that picture into pieces of edges,
 * {@link chainSpans} joins the pieces into polylines and {@link polylinesToSVG} writes them.
 *
 * Conventions, shared by the three steps:
 * - Coordinates are device pixels, y down: (0, 0) is the top-left corner of the picture and pixel
 *   (x, y) covers [x, x + 1] × [y, y + 1], its centre at (x + 0.5, y + 0.5).
 * - Along an edge, t runs from 0 at end 0 (x0, y0) to 1 at end 1 (x1, y1).
 * - The positive side of an edge is the viewer's left when walking on screen from end 0 to end 1:
 *   the side of the normal (dy, -dx) / length, so above an edge that runs to the right. The signed
 *   distance s of a point is its distance to the edge's line, positive on that side.
 * - An edge's line is a capsule of radius `width` around it, so its ink is the band
 *   -width <= s <= width, of which the ID pass shows the visible part.
 */

export { CHAIN_DEFAULTS, type ChainOptions, chainSpans, type Polyline } from './polylines.js';
export { polylinesToSVG, type SVGOptions } from './svg.js';

/** Which side of its edge a span's visible ink lies on: +1 positive only, -1 negative only, 0 both. */
export type Side = -1 | 0 | 1;

/** One outline edge projected to the picture. */
export interface ScreenEdge {
  /** End 0, device px, y down. */
  x0: number;
  y0: number;
  /** End 1, device px, y down. */
  x1: number;
  y1: number;
  /** Chain keys: the welded vertex ids of the ends, unique per model (e.g. surface offset + welded index). */
  k0: number;
  k1: number;
  /** Capsule radius in device px, so the visible line's width on each side of the edge. */
  width: number;
  /** Colour, 0xrrggbb. */
  color: number;
}

/** A visible piece of one edge. */
export interface VisibleSpan {
  /** Index of the edge in the edge list: its id in the ID pass minus one. */
  edge: number;
  /** Where the piece starts and ends along the edge, `0 <= t0 <= t1 <= 1`; exactly 0 or 1 where it reaches that end. */
  t0: number;
  t1: number;
  /** The side of the edge its visible pixels lie on. */
  side: Side;
}

export interface VisibleSpanOptions {
  /** The rows of the ID picture run bottom-up, as WebGL's `readPixels` returns them. */
  flipY?: boolean;
  /** Hidden stretches shorter than this (device px along the edge) are closed. */
  gap?: number;
  /** Pieces shorter than this (device px) that reach neither end of their edge are dropped. */
  minLength?: number;
  /** The share of a piece's pixels off the edge's line that must lie on one side for side ±1. */
  sideRatio?: number;
}

export const VISIBLE_SPAN_DEFAULTS: Required<VisibleSpanOptions> = Object.freeze({
  flipY: true,
  gap: 1.5,
  minLength: 0,
  sideRatio: 0.9,
});

/** Pixels closer than this (device px) to the edge's line count for neither side. */
const SIDE_DEAD_ZONE = 0.5;

/** Edges shorter than this (device px) have no direction: t is 0 on them. */
const MIN_LENGTH = 1e-9;

/**
 * The visible pieces of `edges` in the ID picture `ids` (`width` × `height` RGBA8 pixels, 4 bytes
 * each, as `readPixels` gives them; the id of a pixel is `r | g << 8 | b << 16`, 0 for no edge and
 * `e + 1` for `edges[e]`; alpha is ignored).
 *
 * Each pixel's centre is projected onto its edge: its place t along the edge (clamped to [0, 1])
 * and its signed distance s (see the file's conventions). The pixels of an edge fill buckets one
 * device pixel long along it, runs of filled buckets become pieces, and runs closer than `gap`
 * merge. A piece's ends are the edges of its end buckets, so within a pixel of its visible
 * pixels' extent; a piece that starts or ends within `gap + width` of an end of its edge is taken
 * to reach that end, since the line drawn next at that vertex may have taken those pixels (the
 * capsules overlap there) and a round cap covers that stretch anyway. An edge shorter than a
 * pixel gives one whole piece when any of its pixels is visible.
 *
 * A piece's side counts its pixels at least half a pixel off the line and between the ends (the
 * round caps lie on both sides): +1 when a share of at least `sideRatio` is on the positive side,
 * -1 on the negative side, else 0. A silhouette edge, whose inner half the surface hides, gets
 * ±1; an edge visible on both sides, 0. An edge shorter than a pixel has no side to tell: 0.
 *
 * Pieces come out by edge, then along it. O(pixels + edges + the summed lengths, in device px,
 * between the first and last visible pixel of each edge).
 *
 * @throws RangeError when `ids` is smaller than the picture, or a pixel's id names no edge (the
 * ID pass and `edges` disagree, or the picture was not cleared to 0).
 *
 * @example
 * ```ts
 * gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, ids);
 * const spans = visibleSpans(ids, w, h, edges);
 * const svg = polylinesToSVG(chainSpans(spans, edges), { width: w, height: h });
 * ```
 */
export function visibleSpans(
  ids: Uint8Array | Uint8ClampedArray,
  width: number,
  height: number,
  edges: readonly ScreenEdge[],
  options: VisibleSpanOptions = {},
): VisibleSpan[] {
  const flipY = options.flipY ?? VISIBLE_SPAN_DEFAULTS.flipY;
  const gap = options.gap ?? VISIBLE_SPAN_DEFAULTS.gap;
  const minLength = options.minLength ?? VISIBLE_SPAN_DEFAULTS.minLength;
  const sideRatio = options.sideRatio ?? VISIBLE_SPAN_DEFAULTS.sideRatio;
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 0 || height < 0) {
    throw new RangeError(
      `visibleSpans: the picture must be whole pixels, not ${width} × ${height}`,
    );
  }
  if (ids.length < width * height * 4) {
    throw new RangeError(
      `visibleSpans: ids holds ${ids.length} bytes, a ${width} × ${height} RGBA picture ${width * height * 4}`,
    );
  }

  // Each edge as an origin, a unit direction and a length.
  const n = edges.length;
  const ox = new Float64Array(n);
  const oy = new Float64Array(n);
  const ux = new Float64Array(n);
  const uy = new Float64Array(n);
  const length = new Float64Array(n);
  const lastBucket = new Int32Array(n);
  for (let e = 0; e < n; e++) {
    const { x0, y0, x1, y1 } = edges[e];
    const dx = x1 - x0;
    const dy = y1 - y0;
    const l = Math.hypot(dx, dy);
    ox[e] = x0;
    oy[e] = y0;
    if (l >= MIN_LENGTH) {
      ux[e] = dx / l;
      uy[e] = dy / l;
      length[e] = l;
    }
    lastBucket[e] = Math.max(0, Math.ceil(length[e]) - 1);
  }

  // Pass 1: the range of buckets each edge's pixels fall in.
  const low = new Int32Array(n).fill(0x7fffffff);
  const high = new Int32Array(n).fill(-1);
  forEachEdgePixel(ids, width, height, flipY, n, (e, px, py) => {
    const b = bucketOf(along(e, px, py), lastBucket[e]);
    if (b < low[e]) low[e] = b;
    if (b > high[e]) high[e] = b;
  });

  // Pass 2: pixels per bucket, and per side, buckets of edge e from offset[e].
  const offset = new Uint32Array(n + 1);
  for (let e = 0; e < n; e++) offset[e + 1] = offset[e] + (high[e] >= 0 ? high[e] - low[e] + 1 : 0);
  const hits = new Uint32Array(offset[n]);
  const positive = new Uint32Array(offset[n]);
  const negative = new Uint32Array(offset[n]);
  forEachEdgePixel(ids, width, height, flipY, n, (e, px, py) => {
    const a = along(e, px, py);
    const i = offset[e] + bucketOf(a, lastBucket[e]) - low[e];
    hits[i]++;
    if (a <= 0 || a >= length[e]) return;
    const s = (px - ox[e]) * uy[e] - (py - oy[e]) * ux[e];
    if (s >= SIDE_DEAD_ZONE) positive[i]++;
    else if (s <= -SIDE_DEAD_ZONE) negative[i]++;
  });

  // Pass 3: runs of filled buckets, merged across short gaps, snapped to the ends.
  const spans: VisibleSpan[] = [];
  const runs: number[] = [];
  for (let e = 0; e < n; e++) {
    if (high[e] < 0) continue;
    const l = length[e];
    const reach = gap + Math.max(0, edges[e].width);
    const base = offset[e];
    const count = high[e] - low[e] + 1;
    runs.length = 0;
    let start = -1;
    let end = -1;
    let pos = 0;
    let neg = 0;
    for (let b = 0; b < count; b++) {
      if (hits[base + b] === 0) continue;
      if (start >= 0 && b - end - 1 >= gap) {
        runs.push(start, end, pos, neg);
        start = -1;
      }
      if (start < 0) {
        start = b;
        pos = 0;
        neg = 0;
      }
      end = b;
      pos += positive[base + b];
      neg += negative[base + b];
    }
    runs.push(start, end, pos, neg);

    const last = runs.length - 4;
    for (let r = 0; r <= last; r += 4) {
      let a = low[e] + runs[r];
      let b = Math.min(low[e] + runs[r + 1] + 1, l);
      const reachesStart = r === 0 && a < reach;
      const reachesEnd = r === last && l - b < reach;
      if (!reachesStart && !reachesEnd && b - a < minLength) continue;
      if (reachesStart) a = 0;
      if (reachesEnd) b = l;
      spans.push({
        edge: e,
        t0: reachesStart ? 0 : a / l,
        t1: reachesEnd ? 1 : b / l,
        side: l < 1 ? 0 : sideOf(runs[r + 2], runs[r + 3], sideRatio),
      });
    }
  }
  return spans;

  function along(e: number, px: number, py: number): number {
    const a = (px - ox[e]) * ux[e] + (py - oy[e]) * uy[e];
    return a < 0 ? 0 : Math.min(a, length[e]);
  }
}

/** Calls `visit(e, x, y)` with the centre, y down, of each pixel of `ids` that holds edge e. */
function forEachEdgePixel(
  ids: Uint8Array | Uint8ClampedArray,
  width: number,
  height: number,
  flipY: boolean,
  numEdges: number,
  visit: (e: number, x: number, y: number) => void,
): void {
  for (let row = 0; row < height; row++) {
    const y = (flipY ? height - 1 - row : row) + 0.5;
    for (let x = 0, i = row * width * 4; x < width; x++, i += 4) {
      const id = ids[i] | (ids[i + 1] << 8) | (ids[i + 2] << 16);
      if (id === 0) continue;
      if (id > numEdges) {
        throw new RangeError(
          `visibleSpans: pixel (${x}, ${y - 0.5}) holds edge id ${id}, of ${numEdges} edges`,
        );
      }
      visit(id - 1, x + 0.5, y);
    }
  }
}

/** The bucket, one device pixel long, of a place `a` px along an edge. */
function bucketOf(a: number, last: number): number {
  return Math.min(Math.floor(a), last);
}

function sideOf(positive: number, negative: number, ratio: number): Side {
  const total = positive + negative;
  if (total === 0) return 0;
  if (positive >= ratio * total) return 1;
  if (negative >= ratio * total) return -1;
  return 0;
}

/**
 * The ID picture with every inked pixel given to the nearest of the edges seen in it (by the
 * distance from the pixel's centre to the segment), instead of to whichever line was drawn there
 * last. Where lines meet at a vertex of the rim, an edge running into the model would
 * otherwise own pixels of the rim with its round end, and its piece would be stroked on both
 * sides of it, over the hidden inner side. Ties go to the lower edge number. Same layout as
 * `ids` (RGBA, rows as `flipY` says); O(pixels × edges near each pixel).
 */
export function nearestEdgeIds(
  ids: Uint8Array | Uint8ClampedArray,
  width: number,
  height: number,
  edges: readonly ScreenEdge[],
  options: Pick<VisibleSpanOptions, 'flipY'> = {},
): Uint8Array {
  const flipY = options.flipY ?? VISIBLE_SPAN_DEFAULTS.flipY;
  const n = edges.length;
  const seen = new Uint8Array(n);
  let reach = 1;
  for (let i = 0; i < width * height; i++) {
    const id = ids[i * 4] | (ids[i * 4 + 1] << 8) | (ids[i * 4 + 2] << 16);
    if (id > 0 && id <= n) {
      seen[id - 1] = 1;
      reach = Math.max(reach, edges[id - 1].width + 1);
    }
  }
  // A grid of cells `reach` wide; each seen edge in every cell its box (grown by reach) meets.
  const cell = Math.max(2, Math.ceil(reach));
  const columns = Math.ceil(width / cell) + 1;
  const rows = Math.ceil(height / cell) + 1;
  const lists: number[][] = Array.from({ length: columns * rows }, () => []);
  const clampCell = (v: number, count: number) => Math.min(count - 1, Math.max(0, v));
  for (let e = 0; e < n; e++) {
    if (!seen[e]) continue;
    const { x0, y0, x1, y1 } = edges[e];
    const cx0 = clampCell(Math.floor((Math.min(x0, x1) - reach) / cell), columns);
    const cx1 = clampCell(Math.floor((Math.max(x0, x1) + reach) / cell), columns);
    const cy0 = clampCell(Math.floor((Math.min(y0, y1) - reach) / cell), rows);
    const cy1 = clampCell(Math.floor((Math.max(y0, y1) + reach) / cell), rows);
    for (let cy = cy0; cy <= cy1; cy++) {
      for (let cx = cx0; cx <= cx1; cx++) lists[cy * columns + cx].push(e);
    }
  }
  const out = new Uint8Array(ids.length);
  for (let row = 0; row < height; row++) {
    const y = flipY ? height - 1 - row : row;
    const py = y + 0.5;
    for (let x = 0; x < width; x++) {
      const i = (row * width + x) * 4;
      const id = ids[i] | (ids[i + 1] << 8) | (ids[i + 2] << 16);
      if (id === 0) continue;
      const px = x + 0.5;
      let best = id - 1;
      let bestDistance = Number.POSITIVE_INFINITY;
      const list =
        lists[
          clampCell(Math.floor(y / cell), rows) * columns + clampCell(Math.floor(x / cell), columns)
        ];
      for (const e of list) {
        const d = distanceTo(edges[e], px, py);
        if (
          d >= 0 &&
          d <= edges[e].width + 0.5 &&
          (d < bestDistance - 1e-9 || (Math.abs(d - bestDistance) <= 1e-9 && e < best))
        ) {
          best = e;
          bestDistance = d;
        }
      }
      const v = best + 1;
      out[i] = v & 255;
      out[i + 1] = (v >> 8) & 255;
      out[i + 2] = (v >> 16) & 255;
      out[i + 3] = 255;
    }
  }
  return out;
}

/** The distance from (px, py) to the edge's segment. */
function distanceTo(edge: ScreenEdge, px: number, py: number): number {
  const { x0, y0, x1, y1 } = edge;
  const dx = x1 - x0;
  const dy = y1 - y0;
  const ll = dx * dx + dy * dy;
  const t = ll > 0 ? Math.min(1, Math.max(0, ((px - x0) * dx + (py - y0) * dy) / ll)) : 0;
  return Math.hypot(px - x0 - t * dx, py - y0 - t * dy);
}
