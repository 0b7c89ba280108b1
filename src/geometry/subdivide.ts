/**
 * Triangle subdivision for sketch rendering: a shading value `s` per vertex (`dot(normal, light)`)
 * picks one of a few buckets, each drawn with its own stroke texture, and every triangle whose
 * corners fall in different buckets is cut along the lines where the interpolated `s` crosses
 * each threshold, so that each output triangle lies in one bucket. It runs again whenever the
 * light, the frame or a threshold changes, so it writes into buffers allocated once and
 * allocates nothing per update.
 */

/** The most buckets (stroke textures) one subdivision can output. */
export const MAX_BUCKETS = 8;

/**
 * Index slots a bucket's region holds per input triangle. A triangle's piece of one bucket lies
 * between two parallel lines: a convex polygon of at most 5 vertices, so at most 3 triangles.
 */
const INDICES_PER_TRIANGLE = 9;

/** The triangles and edges of a mesh, static per mesh: build it once. */
export interface SubdivisionTopology {
  numVerts: number;
  numTriangles: number;
  /** Three per triangle, in the input winding (which the output keeps). */
  indices: Uint32Array;
  numEdges: number;
  /** Three per triangle: the edge ids of `(i0, i1)`, `(i1, i2)` and `(i2, i0)`. */
  triEdges: Uint32Array;
  /** Per edge, its canonical first vertex: cut points are interpolated from it. */
  edgeFrom: Uint32Array;
  /** Per edge, its canonical second vertex. */
  edgeTo: Uint32Array;
}

/**
 * State that {@link subdivide} keeps between updates. Internal: read it only to debug.
 */
export interface SubdivisionScratch {
  /** Per input vertex, its bucket in the current update. */
  vertexBuckets: Uint8Array;
  /** The edges cut in the current update (the first `cutCount`), in edge order. */
  cutEdges: Uint32Array;
  /** How many of `cutEdges` the current update cut. */
  cutCount: number;
  /** Per edge and threshold `k` (at `edge * (maxBuckets - 1) + k - 1`), its cut's vertex. */
  edgeCuts: Uint32Array;
  /** The current thresholds, as doubles. */
  thresholds: Float64Array;
  /** Per bucket, the next index slot to write. */
  cursors: Uint32Array;
}

/** Output of {@link subdivide}, allocated once for the worst case by {@link createSubdivisionBuffers}. */
export interface SubdivisionBuffers {
  readonly maxBuckets: number;
  /** Output vertices there is room for: `numVerts + numEdges * (maxBuckets - 1)`. */
  readonly vertexCapacity: number;
  /** Three per output vertex; entries `0 .. numVerts - 1` are the input vertices. */
  positions: Float32Array;
  /** Two per output vertex. */
  uvs: Float32Array;
  /** One per output vertex: the shading value `s`. */
  shades: Float32Array;
  /** Output vertices written by the last {@link subdivide}: the inputs, then the cuts. */
  vertexCount: number;
  /** Index slots per bucket region: `9 * numTriangles`. */
  readonly bucketCapacity: number;
  /** `maxBuckets` regions of triangle indices; bucket `k`'s start at `k * bucketCapacity`. */
  indices: Uint32Array;
  /** Indices written to each bucket's region by the last {@link subdivide}. */
  bucketCounts: Uint32Array;
  /**
   * When requested, the input triangle of each output triangle, in regions laid out as
   * `indices` but with one entry per triangle (bucket `k`'s start at `k * bucketCapacity / 3`).
   */
  sources: Uint32Array | null;
  /** Internal state. */
  readonly scratch: SubdivisionScratch;
}

/** Options of {@link createSubdivisionBuffers}. */
export interface SubdivisionBufferOptions {
  /** Also record each output triangle's input triangle in `sources`. */
  sources?: boolean;
}

export const SUBDIVISION_BUFFER_DEFAULTS: Required<SubdivisionBufferOptions> = Object.freeze({
  sources: false,
});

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

/**
 * Builds the edges of a triangle mesh for {@link subdivide}. Edges are unordered pairs of the
 * original vertex indices, so two triangles share an edge (and its cut points) exactly when they
 * share both vertices.
 *
 * Each edge is oriented from the vertex with the smaller `key`, ties broken by the smaller
 * index. Pass welded ids as `key` so that two edges duplicated at a UV seam (different indices,
 * equal positions) are oriented alike and so get bit-identical cut points; without `key` the
 * vertex indices are used.
 *
 * @example
 * ```ts
 * const weld = weldSurface(surface);
 * const topology = buildSubdivisionTopology(surface.indices, surface.numVerts, weld.remap);
 * ```
 */
export function buildSubdivisionTopology(
  indices: Uint32Array,
  numVerts: number,
  key?: Uint32Array,
): SubdivisionTopology {
  if (!Number.isInteger(numVerts) || numVerts < 0) {
    throw new Error(`subdivide: numVerts must be a whole number, not ${numVerts}`);
  }
  if (indices.length % 3 !== 0) {
    throw new Error(`subdivide: ${indices.length} indices are not whole triangles`);
  }
  if (key !== undefined && key.length < numVerts) {
    throw new Error(`subdivide: key has ${key.length} entries for ${numVerts} vertices`);
  }
  const numTriangles = indices.length / 3;
  for (let i = 0; i < indices.length; i++) {
    if (indices[i] >= numVerts) {
      throw new Error(
        `subdivide: triangle ${Math.floor(i / 3)} uses vertex ${indices[i]} of ${numVerts}`,
      );
    }
  }

  // Edges by their lower vertex: a singly linked list per vertex, through `next`.
  const maxEdges = indices.length;
  const head = new Int32Array(numVerts).fill(-1);
  const next = new Int32Array(maxEdges);
  const low = new Uint32Array(maxEdges);
  const high = new Uint32Array(maxEdges);
  const triEdges = new Uint32Array(indices.length);
  let numEdges = 0;
  for (let i = 0; i < indices.length; i++) {
    const p = indices[i];
    const q = indices[i % 3 === 2 ? i - 2 : i + 1];
    const a = Math.min(p, q);
    const b = Math.max(p, q);
    let e = head[a];
    while (e >= 0 && high[e] !== b) e = next[e];
    if (e < 0) {
      e = numEdges++;
      low[e] = a;
      high[e] = b;
      next[e] = head[a];
      head[a] = e;
    }
    triEdges[i] = e;
  }

  const edgeFrom = new Uint32Array(numEdges);
  const edgeTo = new Uint32Array(numEdges);
  for (let e = 0; e < numEdges; e++) {
    const a = low[e];
    const b = high[e];
    const swap = key !== undefined && key[b] < key[a];
    edgeFrom[e] = swap ? b : a;
    edgeTo[e] = swap ? a : b;
  }
  return {
    numVerts,
    numTriangles,
    indices: indices.slice(),
    numEdges,
    triEdges,
    edgeFrom,
    edgeTo,
  };
}

/**
 * Allocates the output of {@link subdivide} for `topology` and up to `maxBuckets` buckets, for
 * the worst case, so that updates allocate nothing: room for a cut at every threshold on every
 * edge, and for 3 triangles per input triangle in every bucket.
 *
 * @example
 * ```ts
 * const out = createSubdivisionBuffers(topology, 4);
 * subdivide(topology, positions, uvs, shades, defaultThresholds(4), out);
 * ```
 */
export function createSubdivisionBuffers(
  topology: SubdivisionTopology,
  maxBuckets: number = MAX_BUCKETS,
  options: SubdivisionBufferOptions = {},
): SubdivisionBuffers {
  if (!Number.isInteger(maxBuckets) || maxBuckets < 1 || maxBuckets > MAX_BUCKETS) {
    throw new Error(
      `subdivide: maxBuckets must be a whole number from 1 to ${MAX_BUCKETS}, not ${maxBuckets}`,
    );
  }
  const { sources } = { ...SUBDIVISION_BUFFER_DEFAULTS, ...options };
  const { numVerts, numTriangles, numEdges } = topology;
  const vertexCapacity = numVerts + numEdges * (maxBuckets - 1);
  const bucketCapacity = INDICES_PER_TRIANGLE * numTriangles;
  return {
    maxBuckets,
    vertexCapacity,
    positions: new Float32Array(vertexCapacity * 3),
    uvs: new Float32Array(vertexCapacity * 2),
    shades: new Float32Array(vertexCapacity),
    vertexCount: 0,
    bucketCapacity,
    indices: new Uint32Array(maxBuckets * bucketCapacity),
    bucketCounts: new Uint32Array(maxBuckets),
    sources: sources ? new Uint32Array((maxBuckets * bucketCapacity) / 3) : null,
    scratch: {
      vertexBuckets: new Uint8Array(numVerts),
      cutEdges: new Uint32Array(numEdges),
      cutCount: 0,
      edgeCuts: new Uint32Array(numEdges * Math.max(1, maxBuckets - 1)),
      thresholds: new Float64Array(MAX_BUCKETS),
      cursors: new Uint32Array(maxBuckets),
    },
  };
}

/**
 * Cuts every triangle of `topology` whose corners fall in different buckets where the shading
 * value crosses each threshold, and sorts the pieces into per-bucket index regions of `out`.
 *
 * `positions` (3 per input vertex), `uvs` (2) and `shades` (1) are the input vertices; when
 * they are the very arrays of `out` (the caller wrote the inputs in place) they are not copied.
 * `thresholds` are ascending (equal neighbours make an empty bucket) and number at most
 * `out.maxBuckets - 1`; bucket `k` covers `[t_k, t_(k+1))`, see {@link bucketOf}.
 *
 * Output vertices `0 .. numVerts - 1` are the inputs, cut vertices follow up to
 * `out.vertexCount`. A cut is made once per edge and threshold and shared by the edge's
 * triangles, interpolated along the edge's canonical orientation with
 * `lambda = (t - s_from) / (s_to - s_from)`; a threshold equal to an endpoint's `s` reuses
 * that vertex, so a vertex exactly on a threshold makes no zero-area triangles. Each piece is a
 * convex polygon, triangulated as a fan in the input winding.
 *
 * Allocates nothing (once optimised): O(triangles + vertices) per call.
 *
 * @throws Error when the arrays are too short for the topology, `out` was made for another
 *   topology, `thresholds` are unsorted or too many, or a shade is not finite. `out` is
 *   unchanged then.
 *
 * @example
 * ```ts
 * const out = createSubdivisionBuffers(topology, 4);
 * subdivide(topology, positions, uvs, shades, defaultThresholds(4), out);
 * for (let k = 0; k < 4; k++) draw(out.indices, k * out.bucketCapacity, out.bucketCounts[k]);
 * ```
 */
export function subdivide(
  topology: SubdivisionTopology,
  positions: Float32Array,
  uvs: Float32Array,
  shades: ArrayLike<number>,
  thresholds: ArrayLike<number>,
  out: SubdivisionBuffers,
): void {
  checkArguments(topology, positions, uvs, shades, thresholds, out);
  const { numVerts } = topology;
  const scratch = out.scratch;
  const th = scratch.thresholds;
  for (let k = 0; k < MAX_BUCKETS; k++) {
    th[k] = k < thresholds.length ? thresholds[k] : Number.POSITIVE_INFINITY;
  }
  // Buckets first, so that a bad shade throws before `out` changes; from float32 values, so
  // that they agree with the cuts made from the stored shades.
  const bad =
    shades instanceof Float32Array
      ? findBuckets(shades, th, scratch.vertexBuckets, numVerts)
      : findBucketsOf(shades, th, scratch.vertexBuckets, numVerts);
  if (bad >= 0) throw new Error(`subdivide: vertex ${bad} has shade ${shades[bad]}, not finite`);

  if (positions !== out.positions) copy(positions, out.positions, numVerts * 3);
  if (uvs !== out.uvs) copy(uvs, out.uvs, numVerts * 2);
  if (shades !== out.shades) {
    if (shades instanceof Float32Array) copy(shades, out.shades, numVerts);
    else for (let v = 0; v < numVerts; v++) out.shades[v] = shades[v];
  }

  const cursors = scratch.cursors;
  for (let k = 0; k < out.maxBuckets; k++) cursors[k] = k * out.bucketCapacity;

  out.vertexCount = cutEdges(topology, out);
  cutTriangles(topology, out);
  for (let k = 0; k < out.maxBuckets; k++) {
    out.bucketCounts[k] = cursors[k] - k * out.bucketCapacity;
  }
}

function checkArguments(
  topology: SubdivisionTopology,
  positions: Float32Array,
  uvs: Float32Array,
  shades: ArrayLike<number>,
  thresholds: ArrayLike<number>,
  out: SubdivisionBuffers,
): void {
  const { numVerts, numTriangles, numEdges } = topology;
  if (
    out.vertexCapacity !== numVerts + numEdges * (out.maxBuckets - 1) ||
    out.bucketCapacity !== INDICES_PER_TRIANGLE * numTriangles ||
    out.scratch.vertexBuckets.length !== numVerts ||
    out.scratch.cutEdges.length !== numEdges
  ) {
    throw new Error('subdivide: out was made by createSubdivisionBuffers for another topology');
  }
  if (positions.length < numVerts * 3) {
    throw new Error(`subdivide: ${positions.length} positions for ${numVerts} vertices (3 each)`);
  }
  if (uvs.length < numVerts * 2) {
    throw new Error(`subdivide: ${uvs.length} uvs for ${numVerts} vertices (2 each)`);
  }
  if (shades.length < numVerts) {
    throw new Error(`subdivide: ${shades.length} shades for ${numVerts} vertices`);
  }
  if (thresholds.length > out.maxBuckets - 1) {
    throw new Error(
      `subdivide: ${thresholds.length + 1} buckets, but out was made for at most ${out.maxBuckets}`,
    );
  }
  for (let k = 0; k < thresholds.length; k++) {
    const t = thresholds[k];
    if (!(t - t === 0)) throw new Error(`subdivide: threshold ${k} is ${t}, not finite`);
    if (k > 0 && !(thresholds[k - 1] <= t)) {
      throw new Error(`subdivide: thresholds must ascend, but ${thresholds[k - 1]} > ${t}`);
    }
  }
}

/** Copies the first `count` values of `from` (a memcpy when that is all of it). */
function copy(from: Float32Array, to: Float32Array, count: number): void {
  if (from.length === count) to.set(from);
  else for (let i = 0; i < count; i++) to[i] = from[i];
}

/**
 * Writes the bucket of each of the first `count` shades; returns the first vertex whose shade
 * is not finite, or -1. `thresholds` is padded to {@link MAX_BUCKETS} (8) entries with
 * +Infinity (so its last entry always is) and binary-searched in three steps without branches: `+(a <= b)` compiles to a
 * flag, where a loop or `? 1 : 0` branches, and mispredictions took 8-10 ns a vertex, 4.5 ns
 * without (random shades, this 2-core machine).
 */
function findBuckets(
  shades: Float32Array,
  thresholds: Float64Array,
  buckets: Uint8Array,
  count: number,
): number {
  for (let v = 0; v < count; v++) {
    const s = shades[v];
    // False for NaN and for both infinities.
    if (!(s - s === 0)) return v;
    let k = +(thresholds[3] <= s) << 2;
    k += +(thresholds[k + 1] <= s) << 1;
    k += +(thresholds[k] <= s);
    buckets[v] = k;
  }
  return -1;
}

/** {@link findBuckets} for shades in any array, rounded to float32 as they will be stored. */
function findBucketsOf(
  shades: ArrayLike<number>,
  thresholds: Float64Array,
  buckets: Uint8Array,
  count: number,
): number {
  for (let v = 0; v < count; v++) {
    const s = Math.fround(shades[v]);
    if (!(s - s === 0)) return v;
    let k = +(thresholds[3] <= s) << 2;
    k += +(thresholds[k + 1] <= s) << 1;
    k += +(thresholds[k] <= s);
    buckets[v] = k;
  }
  return -1;
}

/**
 * Makes every cut: lists the edges whose endpoints are in different buckets, then cuts each at
 * every threshold between them, in edge order, numbering the new vertices from `numVerts` on.
 * Returns the output vertex count.
 *
 * Listing all edges first, without a branch, measured 8-13% faster on the OpenArena players than
 * cutting each edge when its first triangle needs it (with a per-edge stamp), whose checks went
 * either way at random: nothing needs clearing between updates either way.
 */
function cutEdges(topology: SubdivisionTopology, out: SubdivisionBuffers): number {
  const { numVerts, numEdges, edgeFrom, edgeTo } = topology;
  const { positions, uvs, shades, scratch } = out;
  const { vertexBuckets, cutEdges: list, edgeCuts, thresholds } = scratch;
  const stride = out.maxBuckets - 1;
  let count = 0;
  for (let e = 0; e < numEdges; e++) {
    list[count] = e;
    count += +(vertexBuckets[edgeFrom[e]] !== vertexBuckets[edgeTo[e]]);
  }

  let vertexCount = numVerts;
  for (let q = 0; q < count; q++) {
    const e = list[q];
    const from = edgeFrom[e];
    const to = edgeTo[e];
    const kFrom = vertexBuckets[from];
    const kTo = vertexBuckets[to];
    const sFrom = shades[from];
    const sTo = shades[to];
    const ds = sTo - sFrom;
    const up = kFrom < kTo ? to : from;
    const sUp = kFrom < kTo ? sTo : sFrom;
    const pf = from * 3;
    const pt = to * 3;
    const xf = positions[pf];
    const yf = positions[pf + 1];
    const zf = positions[pf + 2];
    const xt = positions[pt];
    const yt = positions[pt + 1];
    const zt = positions[pt + 2];
    const uf = uvs[from * 2];
    const vf = uvs[from * 2 + 1];
    const ut = uvs[to * 2];
    const vt = uvs[to * 2 + 1];
    const base = e * stride - 1;
    let previous = up;
    let tPrevious = Number.NaN;
    for (let k = Math.min(kFrom, kTo) + 1, hi = Math.max(kFrom, kTo); k <= hi; k++) {
      const t = thresholds[k - 1];
      let v = previous;
      if (t === sUp) {
        v = up;
      } else if (t !== tPrevious) {
        v = vertexCount++;
        const l = (t - sFrom) / ds;
        const m = 1 - l;
        positions[v * 3] = xf * m + xt * l;
        positions[v * 3 + 1] = yf * m + yt * l;
        positions[v * 3 + 2] = zf * m + zt * l;
        uvs[v * 2] = uf * m + ut * l;
        uvs[v * 2 + 1] = vf * m + vt * l;
        shades[v] = t;
      }
      edgeCuts[base + k] = v;
      previous = v;
      tPrevious = t;
    }
  }
  scratch.cutCount = count;
  return vertexCount;
}

/** Sorts each triangle, or its pieces, into the bucket regions of `out`. */
function cutTriangles(topology: SubdivisionTopology, out: SubdivisionBuffers): void {
  const { numTriangles, indices, triEdges } = topology;
  const { sources, scratch } = out;
  const outIndices = out.indices;
  const { vertexBuckets, edgeCuts, cursors } = scratch;
  const stride = out.maxBuckets - 1;

  for (let t = 0, i = 0; t < numTriangles; t++, i += 3) {
    const i0 = indices[i];
    const i1 = indices[i + 1];
    const i2 = indices[i + 2];
    const b0 = vertexBuckets[i0];
    const b1 = vertexBuckets[i1];
    const b2 = vertexBuckets[i2];
    if (b0 === b1 && b1 === b2) {
      const c = cursors[b0];
      outIndices[c] = i0;
      outIndices[c + 1] = i1;
      outIndices[c + 2] = i2;
      cursors[b0] = c + 3;
      if (sources !== null) sources[c / 3] = t;
      continue;
    }

    const e0 = triEdges[i];
    const e1 = triEdges[i + 1];
    const e2 = triEdges[i + 2];
    // Rotated (keeping the winding) so that corner a is in the lowest bucket.
    let a = i0;
    let b = i1;
    let c = i2;
    let ka = b0;
    let kb = b1;
    let kc = b2;
    let ab = e0;
    let bc = e1;
    let ca = e2;
    if (b1 < b0 && b1 <= b2) {
      a = i1;
      b = i2;
      c = i0;
      ka = b1;
      kb = b2;
      kc = b0;
      ab = e1;
      bc = e2;
      ca = e0;
    } else if (b2 < b0 && b2 < b1) {
      a = i2;
      b = i0;
      c = i1;
      ka = b2;
      kb = b0;
      kc = b1;
      ab = e2;
      bc = e0;
      ca = e1;
    }
    // The boundary rises from a to the top corner and falls back: through b then c when
    // kb <= kc, else through b, then down through c. The other corner, x, is in one piece.
    // Edge ab's cut at threshold j is edgeCuts[ab + j] from here on, and so on.
    ab = ab * stride - 1;
    bc = bc * stride - 1;
    ca = ca * stride - 1;
    const rising = kb <= kc;
    const top = rising ? c : b;
    const x = rising ? b : c;
    const kx = rising ? kb : kc;
    const hi = rising ? kc : kb;
    // Piece k is the convex polygon [al, x?, au, du, x?, dl], fanned from al: al/au its lower and
    // upper cuts on the rising side, du/dl on the falling side (a alone at the bottom, the top
    // corner alone at the top), x on its side if x is in bucket k.
    let al = a;
    let dl = a;
    for (let k = ka; k <= hi; k++) {
      const start = cursors[k];
      let at = start;
      if (k < hi) {
        // The cut at threshold k + 1 is on edge ab up to bucket kb, then on bc; falling side
        // likewise on ca up to kc, then on bc.
        const au = edgeCuts[(k < kb ? ab : bc) + k + 1];
        const du = edgeCuts[(k < kc ? ca : bc) + k + 1];
        if (k === kx) {
          if (rising) {
            at = emit(outIndices, at, al, x, au);
            at = emit(outIndices, at, al, au, du);
          } else {
            at = emit(outIndices, at, al, au, du);
            at = emit(outIndices, at, al, du, x);
          }
          if (k !== ka) at = emit(outIndices, at, al, rising ? du : x, dl);
        } else {
          at = emit(outIndices, at, al, au, du);
          if (k !== ka) at = emit(outIndices, at, al, du, dl);
        }
        al = au;
        dl = du;
      } else if (k === kx) {
        // x shares the top bucket (so the boundary was rising, kb = kc).
        at = emit(outIndices, at, al, x, top);
        at = emit(outIndices, at, al, top, dl);
      } else {
        at = emit(outIndices, at, al, top, dl);
      }
      cursors[k] = at;
      if (sources !== null) {
        for (let j = start; j < at; j += 3) sources[j / 3] = t;
      }
    }
  }
}

/**
 * Writes triangle (p, q, r) at `at`; returns the next slot. Skips it if two of its corners are
 * one vertex: a cut that is a corner (a threshold equal to its shade) or another cut (equal
 * thresholds) repeats a vertex of its piece, and the fan of the piece without the repeat is the
 * fan with the triangles that have it left out.
 */
function emit(indices: Uint32Array, at: number, p: number, q: number, r: number): number {
  indices[at] = p;
  indices[at + 1] = q;
  indices[at + 2] = r;
  return p === q || q === r || r === p ? at : at + 3;
}
