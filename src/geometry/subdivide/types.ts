/**
 * The types that the API of `subdivide` (subdivide.ts) and its passes (general.ts, fast.ts,
 * wasm.ts) share: the topology, the output buffers and their scratch, and the WebAssembly
 * kernel as the API calls it. Types only, so that no pass imports its caller.
 *
 * @module
 */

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
  /**
   * How many of `cutEdges` the current update cut (with the kernel: how many cuts it listed
   * in `edgeCuts`).
   */
  cutCount: number;
  /**
   * When two thresholds are equal or a shade is on one: per edge and threshold `k` (at
   * `edge * (maxBuckets - 1) + k - 1`), its cut's vertex. Else, the cut edges by span (the
   * difference of their endpoints' buckets): those of span `g` from `(g - 1) * numEdges` on, up
   * to `spanEnds[g]`.
   */
  edgeCuts: Uint32Array;
  /** The current thresholds, as doubles. */
  thresholds: Float64Array;
  /** Per bucket, the threshold it starts at (-Infinity for bucket 0), to find shades on one. */
  lowerThresholds: Float64Array;
  /**
   * Unless two thresholds are equal or a shade is on one: per cut edge, its cut at threshold `k`
   * is vertex `edgeStart[edge] + k` (other edges' entries are left as they were).
   */
  edgeStart: Int32Array;
  /** Per span, the end of its list in `edgeCuts` (see there). */
  spanEnds: Uint32Array;
  /** Per bucket, the next index slot to write. */
  cursors: Uint32Array;
  /**
   * With the WebAssembly kernel: the memory all these arrays and the output's are views of.
   * Its usual update lists the cuts in `edgeCuts`, one entry each (`edge << 3 | threshold`).
   */
  memory: SubdivisionKernel | null;
}

/** Output of {@link subdivide}, allocated once for the worst case by {@link createSubdivisionBuffers}. */
export interface SubdivisionBuffers {
  readonly maxBuckets: number;
  /**
   * What cuts the usual update (see {@link SubdivisionBufferOptions.engine}): `'wasm'`, the
   * WebAssembly kernel, whose memory the arrays below are views of (never grown, so they stay
   * valid), or `'js'`. Both make the same output, bit for bit.
   */
  readonly engine: SubdivisionEngine;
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

/** What makes the cuts: see {@link SubdivisionBufferOptions.engine}. */
export type SubdivisionEngine = 'wasm' | 'js';

/** Options of {@link createSubdivisionBuffers}. */
export interface SubdivisionBufferOptions {
  /**
   * Also record each output triangle's input triangle in `sources` (for debugging and tests:
   * updates then take the JavaScript passes, which write them).
   */
  sources?: boolean;
  /**
   * `'auto'`: the WebAssembly kernel where it runs (WebAssembly with SIMD, and compiling
   * allowed) and has been loaded (`loadSubdivisionKernel`, which this starts), else JavaScript.
   * `'wasm'` throws where the kernel cannot run or is not loaded yet (await
   * `loadSubdivisionKernel()` first); `'js'` never uses it. The kernel does the usual update, with no two thresholds equal and no shade on one;
   * the others take the JavaScript passes either way.
   */
  engine?: 'auto' | SubdivisionEngine;
}

/** The typed arrays of a set of buffers (the output's and the scratch's), by name. */
export type SubdivisionArrays = Pick<
  SubdivisionBuffers,
  'positions' | 'uvs' | 'shades' | 'indices' | 'bucketCounts'
> &
  Pick<
    SubdivisionScratch,
    | 'vertexBuckets'
    | 'cutEdges'
    | 'edgeCuts'
    | 'thresholds'
    | 'lowerThresholds'
    | 'edgeStart'
    | 'spanEnds'
    | 'cursors'
  >;

/** Lengths of {@link SubdivisionArrays}, in elements. */
export type SubdivisionArraySizes = { [K in keyof SubdivisionArrays]: number };

/**
 * The WebAssembly kernel of a set of buffers (made by wasm.ts's `createSubdivisionMemory`): the
 * memory their arrays are views of, with copies of the topology's arrays, and the passes of the
 * usual update run in it.
 */
export interface SubdivisionKernel {
  /** The arrays of the buffers, as views of the kernel's memory. */
  readonly arrays: SubdivisionArrays;
  /**
   * subdivide.ts's findBuckets in the kernel, on the first `numVerts` of `shades` (copied in
   * unless they are the output's own): writes each vertex's bucket and returns the first vertex
   * whose shade is not finite, else -2 if a shade is on a threshold, else -1, by the
   * `thresholds` (8, padded with +Infinity) already in place. A later {@link cut} takes the
   * shades from where this read them.
   */
  findBuckets(shades: Float32Array): number;
  /** Makes a later {@link cut} take the shades already in the output (written by the caller). */
  useOwnShades(): void;
  /**
   * Makes the cuts and pieces of an update with distinct thresholds and no shade on one, as
   * cutEdgesClean and cutTrianglesClean (fast.ts) do, once the buckets, thresholds and the
   * inputs but the shades are in place, and writes `bucketCounts`; returns the output vertex
   * count. `topology` must have the sizes the memory was laid out for; its arrays are copied in
   * if it is not the one they are.
   */
  cut(topology: SubdivisionTopology): number;
}
