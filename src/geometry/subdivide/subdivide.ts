/**
 * Triangle subdivision for sketch rendering: a shading value `s` per vertex (`dot(normal, light)`)
 * picks one of a few buckets, each drawn with its own stroke texture, and every triangle whose
 * corners fall in different buckets is cut along the lines where the interpolated `s` crosses
 * each threshold, so that each output triangle lies in one bucket. It runs again whenever the
 * light, the frame or a threshold changes, so it writes into buffers allocated once and
 * allocates nothing per update.
 */

import { MAX_BUCKETS } from '../../toon/buckets.js';
import { cutEdgesClean, cutTrianglesClean } from './fast.js';
import { cutEdges, cutTriangles } from './general.js';
import type {
  SubdivisionArraySizes,
  SubdivisionArrays,
  SubdivisionBufferOptions,
  SubdivisionBuffers,
  SubdivisionKernel,
  SubdivisionTopology,
} from './types.js';
import { allocateArrays, createSubdivisionMemory, subdivisionKernelSettled } from './wasm.js';

/**
 * Index slots a bucket's region holds per input triangle. A triangle's piece of one bucket lies
 * between two parallel lines: a convex polygon of at most 5 vertices, so at most 3 triangles.
 */
const INDICES_PER_TRIANGLE = 9;

export const SUBDIVISION_BUFFER_DEFAULTS: Required<SubdivisionBufferOptions> = Object.freeze({
  sources: false,
  engine: 'auto',
});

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
  checkMaxBuckets(maxBuckets);
  const { sources, engine } = { ...SUBDIVISION_BUFFER_DEFAULTS, ...options };
  checkEngine(engine);
  const sizes = subdivisionSizes(topology, maxBuckets);
  const memory = engine === 'js' ? null : createSubdivisionMemory(topology, sizes);
  if (engine === 'wasm' && memory === null) throw kernelMissing();
  return assembleBuffers(
    topology,
    maxBuckets,
    memory?.arrays ?? allocateArrays(sizes),
    memory,
    sources,
  );
}

/** Throws unless `maxBuckets` is a whole number from 1 to {@link MAX_BUCKETS}. */
export function checkMaxBuckets(maxBuckets: number): void {
  if (!Number.isInteger(maxBuckets) || maxBuckets < 1 || maxBuckets > MAX_BUCKETS) {
    throw new Error(
      `subdivide: maxBuckets must be a whole number from 1 to ${MAX_BUCKETS}, not ${maxBuckets}`,
    );
  }
}

/** Throws unless `engine` is one of the options' values. */
export function checkEngine(engine: unknown): void {
  if (engine !== 'auto' && engine !== 'wasm' && engine !== 'js') {
    throw new Error(`subdivide: engine must be 'auto', 'wasm' or 'js', not ${String(engine)}`);
  }
}

/** The error of engine `'wasm'` where the kernel did not start. */
export function kernelMissing(): Error {
  if (!subdivisionKernelSettled()) {
    return new Error(
      "subdivide: the WebAssembly kernel is not loaded yet: await loadSubdivisionKernel() before engine 'wasm'",
    );
  }
  return new Error(
    'subdivide: the WebAssembly kernel cannot run here (no WebAssembly with SIMD, compiling ' +
      "refused, or too little memory); use engine 'auto' or 'js'",
  );
}

/** The lengths of the arrays of a set of buffers for `topology` and `maxBuckets`. */
export function subdivisionSizes(
  topology: SubdivisionTopology,
  maxBuckets: number,
): SubdivisionArraySizes {
  const { numVerts, numTriangles, numEdges } = topology;
  const vertexCapacity = numVerts + numEdges * (maxBuckets - 1);
  return {
    positions: vertexCapacity * 3,
    uvs: vertexCapacity * 2,
    shades: vertexCapacity,
    indices: maxBuckets * INDICES_PER_TRIANGLE * numTriangles,
    vertexBuckets: numVerts,
    cutEdges: numEdges,
    // One entry per cut, and 8 more: the kernel writes 8 from the last edge's place.
    edgeCuts: numEdges * Math.max(1, maxBuckets - 1) + 8,
    thresholds: MAX_BUCKETS,
    lowerThresholds: MAX_BUCKETS,
    edgeStart: numEdges,
    spanEnds: MAX_BUCKETS,
    cursors: maxBuckets,
    bucketCounts: maxBuckets,
  };
}

/** The buffers of `topology` over `arrays` (and `memory`, their kernel, if any). */
export function assembleBuffers(
  topology: SubdivisionTopology,
  maxBuckets: number,
  arrays: SubdivisionArrays,
  memory: SubdivisionKernel | null,
  sources: boolean,
): SubdivisionBuffers {
  const bucketCapacity = INDICES_PER_TRIANGLE * topology.numTriangles;
  return {
    maxBuckets,
    engine: memory === null ? 'js' : 'wasm',
    vertexCapacity: topology.numVerts + topology.numEdges * (maxBuckets - 1),
    positions: arrays.positions,
    uvs: arrays.uvs,
    shades: arrays.shades,
    vertexCount: 0,
    bucketCapacity,
    indices: arrays.indices,
    bucketCounts: arrays.bucketCounts,
    sources: sources ? new Uint32Array(maxBuckets * topology.numTriangles * 3) : null,
    scratch: {
      vertexBuckets: arrays.vertexBuckets,
      cutEdges: arrays.cutEdges,
      cutCount: 0,
      edgeCuts: arrays.edgeCuts,
      thresholds: arrays.thresholds,
      lowerThresholds: arrays.lowerThresholds,
      edgeStart: arrays.edgeStart,
      spanEnds: arrays.spanEnds,
      cursors: arrays.cursors,
      memory,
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
 * `out.maxBuckets - 1`; bucket `k` covers `[t_k, t_(k+1))`, see `bucketOf`
 * (src/toon/buckets.ts).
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
  const lower = scratch.lowerThresholds;
  const distinct = writeThresholds(thresholds, th, lower);
  // Buckets first, so that a bad shade throws before `out` changes; from float32 values, so
  // that they agree with the cuts made from the stored shades.
  const memory = scratch.memory;
  let bad: number;
  if (memory !== null && shades instanceof Float32Array) {
    bad = memory.findBuckets(shades);
  } else {
    bad =
      shades instanceof Float32Array
        ? findBuckets(shades, th, lower, scratch.vertexBuckets, numVerts)
        : findBucketsOf(shades, th, lower, scratch.vertexBuckets, numVerts);
  }
  if (bad >= 0) throw new Error(`subdivide: vertex ${bad} has shade ${shades[bad]}, not finite`);

  if (positions !== out.positions) copy(positions, out.positions, numVerts * 3);
  if (uvs !== out.uvs) copy(uvs, out.uvs, numVerts * 2);

  // The usual update, in which every cut is a new vertex (no threshold equal to another or to
  // a shade), by the kernel, which copies the shades and counts the buckets itself.
  const clean = distinct && bad === OFF_THRESHOLDS;
  if (clean && memory !== null && out.sources === null) {
    if (!(shades instanceof Float32Array)) {
      copyShades(shades, out.shades, numVerts);
      memory.useOwnShades();
    }
    out.vertexCount = memory.cut(topology);
    scratch.cutCount = out.vertexCount - numVerts;
    return;
  }

  if (shades !== out.shades) copyShades(shades, out.shades, numVerts);
  const cursors = scratch.cursors;
  for (let k = 0; k < out.maxBuckets; k++) cursors[k] = k * out.bucketCapacity;
  if (clean) {
    out.vertexCount = cutEdgesClean(topology, out);
    cutTrianglesClean(topology, out);
  } else {
    out.vertexCount = cutEdges(topology, out);
    cutTriangles(topology, out);
  }
  for (let k = 0; k < out.maxBuckets; k++) {
    out.bucketCounts[k] = cursors[k] - k * out.bucketCapacity;
  }
}

function copyShades(from: ArrayLike<number>, to: Float32Array, count: number): void {
  if (from instanceof Float32Array) copy(from, to, count);
  else for (let v = 0; v < count; v++) to[v] = from[v];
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
  checkThresholds(thresholds, out.maxBuckets);
}

/** Throws unless `thresholds` ascend, are finite, and make at most `maxBuckets` buckets. */
export function checkThresholds(thresholds: ArrayLike<number>, maxBuckets: number): void {
  if (thresholds.length > maxBuckets - 1) {
    throw new Error(
      `subdivide: ${thresholds.length + 1} buckets, but out was made for at most ${maxBuckets}`,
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

/**
 * Writes `thresholds` padded with +Infinity to {@link MAX_BUCKETS} into `th`, and each bucket's
 * lower one into `lower`; returns whether no two are equal.
 */
export function writeThresholds(
  thresholds: ArrayLike<number>,
  th: Float64Array,
  lower: Float64Array,
): boolean {
  let distinct = true;
  for (let k = 0; k < MAX_BUCKETS; k++) {
    th[k] = k < thresholds.length ? thresholds[k] : Number.POSITIVE_INFINITY;
    lower[k] = k === 0 ? Number.NEGATIVE_INFINITY : th[k - 1];
    if (k > 0 && k < thresholds.length && th[k - 1] === th[k]) distinct = false;
  }
  return distinct;
}

/** Copies the first `count` values of `from` (a memcpy when that is all of it). */
function copy(from: Float32Array, to: Float32Array, count: number): void {
  if (from.length === count) to.set(from);
  else for (let i = 0; i < count; i++) to[i] = from[i];
}

/** What {@link findBuckets} returns when every shade is finite and none is on a threshold. */
const OFF_THRESHOLDS = -1;
/** What {@link findBuckets} returns when every shade is finite and some are on a threshold. */
const ON_THRESHOLD = -2;

/**
 * Writes the bucket of each of the first `count` shades; returns the first vertex whose shade
 * is not finite, else {@link ON_THRESHOLD} if a shade equals a threshold (its bucket's lower
 * one, in `lower`), else {@link OFF_THRESHOLDS}. `thresholds` is padded to {@link MAX_BUCKETS}
 * (8) entries with +Infinity (so its last entry always is) and binary-searched in three steps
 * without branches: `+(a <= b)` compiles to a flag, where a loop or `? 1 : 0` branches, and
 * mispredictions took 8-10 ns a vertex, 4.5 ns without (random shades, this 2-core machine).
 * Four vertices a step, as a loop checks its arrays again each step.
 */
function findBuckets(
  shades: Float32Array,
  thresholds: Float64Array,
  lower: Float64Array,
  buckets: Uint8Array,
  count: number,
): number {
  let on = 0;
  let v = 0;
  for (; v + 4 <= count; v += 4) {
    const s0 = shades[v];
    const s1 = shades[v + 1];
    const s2 = shades[v + 2];
    const s3 = shades[v + 3];
    // False for NaN and for both infinities (the loop below finds which).
    if (!(s0 - s0 + (s1 - s1) + (s2 - s2) + (s3 - s3) === 0)) break;
    let k0 = +(thresholds[3] <= s0) << 2;
    let k1 = +(thresholds[3] <= s1) << 2;
    let k2 = +(thresholds[3] <= s2) << 2;
    let k3 = +(thresholds[3] <= s3) << 2;
    k0 += +(thresholds[k0 + 1] <= s0) << 1;
    k1 += +(thresholds[k1 + 1] <= s1) << 1;
    k2 += +(thresholds[k2 + 1] <= s2) << 1;
    k3 += +(thresholds[k3 + 1] <= s3) << 1;
    k0 += +(thresholds[k0] <= s0);
    k1 += +(thresholds[k1] <= s1);
    k2 += +(thresholds[k2] <= s2);
    k3 += +(thresholds[k3] <= s3);
    buckets[v] = k0;
    buckets[v + 1] = k1;
    buckets[v + 2] = k2;
    buckets[v + 3] = k3;
    on |= +(lower[k0] === s0) | +(lower[k1] === s1) | +(lower[k2] === s2) | +(lower[k3] === s3);
  }
  for (; v < count; v++) {
    const s = shades[v];
    // False for NaN and for both infinities.
    if (!(s - s === 0)) return v;
    let k = +(thresholds[3] <= s) << 2;
    k += +(thresholds[k + 1] <= s) << 1;
    k += +(thresholds[k] <= s);
    buckets[v] = k;
    on |= +(lower[k] === s);
  }
  return on === 0 ? OFF_THRESHOLDS : ON_THRESHOLD;
}

/** {@link findBuckets} for shades in any array, rounded to float32 as they will be stored. */
function findBucketsOf(
  shades: ArrayLike<number>,
  thresholds: Float64Array,
  lower: Float64Array,
  buckets: Uint8Array,
  count: number,
): number {
  let on = 0;
  for (let v = 0; v < count; v++) {
    const s = Math.fround(shades[v]);
    if (!(s - s === 0)) return v;
    let k = +(thresholds[3] <= s) << 2;
    k += +(thresholds[k + 1] <= s) << 1;
    k += +(thresholds[k] <= s);
    buckets[v] = k;
    on |= +(lower[k] === s);
  }
  return on === 0 ? OFF_THRESHOLDS : ON_THRESHOLD;
}
