/**
 * Chaining the visible pieces of edges ({@link visibleSpans}) into polylines to stroke, in the
 * conventions of `visible-lines.ts` (device px, y down, the positive side on the left of an edge).
 */

import type { ScreenEdge, Side, VisibleSpan } from './visible-lines.js';

/** A line to stroke with round joins and caps. */
export interface Polyline {
  /** x0, y0, x1, y1, ...: device px, y down; at least two points (a dot repeats its point). */
  points: number[];
  /** Stroke width, device px. */
  width: number;
  /** Colour, 0xrrggbb. */
  color: number;
  /** The last point joins the first (which is not repeated). */
  closed: boolean;
  /** The edges chained into the line, in order (an edge may appear once per visible piece). */
  edges: number[];
}

export interface ChainOptions {
  /** Largest relative difference of width between two edges that join, `|a - b| <= tol * max(a, b)`. */
  widthTolerance?: number;
  /**
   * Longest offset of a corner of a one-sided line, in half stroke widths: sharper corners get
   * two points, one on each segment's parallel, instead of a miter point.
   */
  miterLimit?: number;
}

export const CHAIN_DEFAULTS: Required<ChainOptions> = Object.freeze({
  widthTolerance: 0.1,
  miterLimit: 2,
});

/** Vertices with more piece ends than this join none of them (pairing costs degree²). */
const MAX_JOIN_DEGREE = 64;

/** Points closer than this (device px) are one point. */
const SAME_POINT = 1e-6;

/**
 * Chains `spans` (pieces of `edges`, as {@link visibleSpans} gives them) into polylines.
 *
 * Two pieces join at a vertex (a chain key) that both reach (`t0 === 0` at `k0`, or `t1 === 1` at
 * `k1`) when their edges have the same colour, widths within `widthTolerance`, and the same side
 * once oriented along the chain (a piece walked from end 1 to end 0 has its side negated). Where
 * more than two pieces meet, pairs join from the straightest on (the smallest turn; ties by input
 * order) and the ends left over start chains of their own, so a T junction gives the straight
 * line and the stem. An end inside an edge (a cut where the edge goes out of sight) ends its
 * chain. A chain that comes back to its start is `closed`.
 *
 * The geometry is such that stroking the polyline with round joins and caps covers the visible
 * band beside the edges:
 * - side 0 (ink on both sides, -width <= s <= width): the edges' centre line, stroke width
 *   2 × width;
 * - side ±1 (ink on one side, 0 <= ±s <= width): the centre line moved width / 2 to that side,
 *   stroke width = width. Each corner moves along the mean of its two segments' normals by
 *   (width / 2) / cos(turn / 2), which keeps both segments parallel to the edges; a corner that
 *   would move further than `miterLimit` × width / 2 becomes two points, one on each parallel.
 * The width is the chain's edges' mean, weighted by length. Widths that differ within the
 * tolerance may drift along a long chain, since each join compares two neighbours only.
 *
 * Each span is in exactly one polyline, so fewer polylines than visible edges means edges were
 * joined. O(spans), vertex degrees being small.
 *
 * @example
 * ```ts
 * const lines = chainSpans(visibleSpans(ids, w, h, edges), edges);
 * ```
 */
export function chainSpans(
  spans: readonly VisibleSpan[],
  edges: readonly ScreenEdge[],
  options: ChainOptions = {},
): Polyline[] {
  const widthTolerance = options.widthTolerance ?? CHAIN_DEFAULTS.widthTolerance;
  const miterLimit = options.miterLimit ?? CHAIN_DEFAULTS.miterLimit;
  const m = spans.length;

  // Piece ends: 2 i is the t0 end of spans[i], 2 i + 1 its t1 end. Dense ids for the keys they reach.
  const vertexOf = new Int32Array(2 * m).fill(-1);
  const keyIds = new Map<number, number>();
  for (let i = 0; i < m; i++) {
    const { edge, t0, t1 } = spans[i];
    if (!(edge >= 0 && edge < edges.length)) {
      throw new RangeError(`chainSpans: span ${i} is of edge ${edge}, of ${edges.length} edges`);
    }
    if (t0 === 0) vertexOf[2 * i] = keyId(keyIds, edges[edge].k0);
    if (t1 === 1) vertexOf[2 * i + 1] = keyId(keyIds, edges[edge].k1);
  }

  // The ends at each vertex, by counting sort.
  const numVertices = keyIds.size;
  const start = new Uint32Array(numVertices + 1);
  for (let h = 0; h < 2 * m; h++) if (vertexOf[h] >= 0) start[vertexOf[h] + 1]++;
  for (let v = 0; v < numVertices; v++) start[v + 1] += start[v];
  const cursor = start.slice(0, numVertices);
  const ends = new Uint32Array(start[numVertices]);
  for (let h = 0; h < 2 * m; h++) if (vertexOf[h] >= 0) ends[cursor[vertexOf[h]]++] = h;

  const partner = new Int32Array(2 * m).fill(-1);
  const joins = new JoinTest(spans, edges, widthTolerance);
  for (let v = 0; v < numVertices; v++) {
    const degree = start[v + 1] - start[v];
    if (degree >= 2 && degree <= MAX_JOIN_DEGREE) {
      pairEnds(ends.subarray(start[v], start[v + 1]), joins, partner);
    }
  }

  // Walk the chains: open ones from their lowest-numbered free end, then the loops left over.
  const lines: Polyline[] = [];
  const visited = new Uint8Array(m);
  for (let i = 0; i < m; i++) {
    if (visited[i]) continue;
    if (partner[2 * i] < 0) lines.push(walk(2 * i));
    else if (partner[2 * i + 1] < 0) lines.push(walk(2 * i + 1));
  }
  for (let i = 0; i < m; i++) if (!visited[i]) lines.push(walk(2 * i));
  return lines;

  /** The chain entered at piece end `first`, walked until it ends or comes back. */
  function walk(first: number): Polyline {
    const centre: number[] = [];
    const chained: number[] = [];
    const side = traversedSide(spans, first);
    let sumWidth = 0;
    let sumLength = 0;
    let entry = first;
    let closed = false;
    for (;;) {
      const i = entry >> 1;
      visited[i] = 1;
      chained.push(spans[i].edge);
      const edge = edges[spans[i].edge];
      const ta = entry & 1 ? spans[i].t1 : spans[i].t0;
      const tb = entry & 1 ? spans[i].t0 : spans[i].t1;
      if (centre.length === 0) centre.push(...pointAt(edge, ta));
      centre.push(...pointAt(edge, tb));
      const l = Math.abs(tb - ta) * Math.hypot(edge.x1 - edge.x0, edge.y1 - edge.y0);
      sumWidth += edge.width * l;
      sumLength += l;
      const next = partner[entry ^ 1];
      if (next < 0) break;
      if (visited[next >> 1]) {
        closed = next === first;
        break;
      }
      entry = next;
    }
    if (closed) centre.length -= 2;
    const meanWidth = sumLength > 0 ? sumWidth / sumLength : edges[spans[first >> 1].edge].width;
    const points = withoutRepeats(centre, closed);
    const isLoop = closed && points.length >= 6;
    const isDot = points.length === 2;
    if (isDot) points.push(points[0], points[1]);
    return {
      points:
        side === 0 || isDot
          ? points
          : offsetLine(points, isLoop, (side * meanWidth) / 2, miterLimit),
      width: side === 0 ? 2 * meanWidth : meanWidth,
      color: edges[spans[first >> 1].edge].color & 0xffffff,
      closed: isLoop,
      edges: chained,
    };
  }
}

/** Which pieces may join: colour, width and side. */
class JoinTest {
  constructor(
    private readonly spans: readonly VisibleSpan[],
    private readonly edges: readonly ScreenEdge[],
    private readonly widthTolerance: number,
  ) {}

  /** Whether a chain may arrive through piece end `h` and leave through end `k` at their vertex. */
  joins(h: number, k: number): boolean {
    if (h >> 1 === k >> 1) return false;
    const a = this.edges[this.spans[h >> 1].edge];
    const b = this.edges[this.spans[k >> 1].edge];
    if ((a.color & 0xffffff) !== (b.color & 0xffffff)) return false;
    if (Math.abs(a.width - b.width) > this.widthTolerance * Math.max(a.width, b.width)) {
      return false;
    }
    // Arriving through h walks that piece towards h; leaving through k walks it away from k.
    return -traversedSide(this.spans, h) === traversedSide(this.spans, k);
  }

  /** The unit direction from the vertex of piece end `h` into its edge (0, 0 for a point). */
  direction(h: number): [number, number] {
    const edge = this.edges[this.spans[h >> 1].edge];
    const sign = h & 1 ? -1 : 1;
    const dx = edge.x1 - edge.x0;
    const dy = edge.y1 - edge.y0;
    const l = Math.hypot(dx, dy);
    return l > 0 ? [(sign * dx) / l, (sign * dy) / l] : [0, 0];
  }
}

/** The side of the piece of end `h` walked away from `h`. */
function traversedSide(spans: readonly VisibleSpan[], h: number): Side {
  const side = spans[h >> 1].side;
  return h & 1 ? ((-side || 0) as Side) : side;
}

/**
 * Pairs the piece ends meeting at one vertex, the straightest pair first: the most opposite
 * directions into their edges. Ties go to the lower end numbers.
 */
function pairEnds(at: Uint32Array, joins: JoinTest, partner: Int32Array): void {
  if (at.length === 2) {
    if (joins.joins(at[0], at[1])) {
      partner[at[0]] = at[1];
      partner[at[1]] = at[0];
    }
    return;
  }
  const dirs = Array.from(at, (h) => joins.direction(h));
  const pairs: [dot: number, i: number, j: number][] = [];
  for (let i = 0; i < at.length; i++) {
    for (let j = i + 1; j < at.length; j++) {
      if (!joins.joins(at[i], at[j])) continue;
      pairs.push([dirs[i][0] * dirs[j][0] + dirs[i][1] * dirs[j][1], i, j]);
    }
  }
  pairs.sort((p, q) => p[0] - q[0] || p[1] - q[1] || p[2] - q[2]);
  for (const [, i, j] of pairs) {
    if (partner[at[i]] >= 0 || partner[at[j]] >= 0) continue;
    partner[at[i]] = at[j];
    partner[at[j]] = at[i];
  }
}

function keyId(ids: Map<number, number>, key: number): number {
  let id = ids.get(key);
  if (id === undefined) {
    id = ids.size;
    ids.set(key, id);
  }
  return id;
}

function pointAt(edge: ScreenEdge, t: number): [number, number] {
  if (t === 0) return [edge.x0, edge.y0];
  if (t === 1) return [edge.x1, edge.y1];
  return [edge.x0 + (edge.x1 - edge.x0) * t, edge.y0 + (edge.y1 - edge.y0) * t];
}

/** `points` without a point equal to the one before (and, when closed, a last equal to the first). */
function withoutRepeats(points: readonly number[], closed: boolean): number[] {
  const out: number[] = [];
  for (let i = 0; i < points.length; i += 2) {
    const n = out.length;
    if (n > 0 && samePoint(out[n - 2], out[n - 1], points[i], points[i + 1])) continue;
    out.push(points[i], points[i + 1]);
  }
  while (closed && out.length > 2 && samePoint(out[0], out[1], out[out.length - 2], out.at(-1)!)) {
    out.length -= 2;
  }
  return out;
}

function samePoint(ax: number, ay: number, bx: number, by: number): boolean {
  return Math.abs(ax - bx) <= SAME_POINT && Math.abs(ay - by) <= SAME_POINT;
}

/**
 * `points` (distinct neighbours, at least two) moved `distance` along the normal (dy, -dx) of
 * their segments, corners along the mean normal so that the segments stay parallel (see
 * {@link chainSpans}).
 */
function offsetLine(
  points: readonly number[],
  closed: boolean,
  distance: number,
  miterLimit: number,
): number[] {
  const n = points.length / 2;
  const segments = closed ? n : n - 1;
  // Unit normals of segment k, from point k to point k + 1 (mod n).
  const nx = new Float64Array(segments);
  const ny = new Float64Array(segments);
  for (let k = 0; k < segments; k++) {
    const j = (k + 1) % n;
    const dx = points[2 * j] - points[2 * k];
    const dy = points[2 * j + 1] - points[2 * k + 1];
    const l = Math.hypot(dx, dy);
    nx[k] = dy / l;
    ny[k] = -dx / l;
  }
  const out: number[] = [];
  const minCos = 1 / Math.max(1, miterLimit);
  for (let i = 0; i < n; i++) {
    const px = points[2 * i];
    const py = points[2 * i + 1];
    const before = i > 0 ? i - 1 : closed ? segments - 1 : -1;
    const after = i < segments ? i : -1;
    if (before < 0 || after < 0) {
      const k = before < 0 ? after : before;
      out.push(px + distance * nx[k], py + distance * ny[k]);
      continue;
    }
    const mx = nx[before] + nx[after];
    const my = ny[before] + ny[after];
    // |n1 + n2| = 2 cos(turn / 2); the miter point lies distance / cos(turn / 2) along their mean.
    const cosHalf = Math.hypot(mx, my) / 2;
    if (cosHalf >= minCos) {
      const scale = distance / (2 * cosHalf * cosHalf);
      out.push(px + mx * scale, py + my * scale);
    } else {
      out.push(px + distance * nx[before], py + distance * ny[before]);
      out.push(px + distance * nx[after], py + distance * ny[after]);
    }
  }
  return out;
}
