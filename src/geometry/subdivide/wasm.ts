/**
 * The WebAssembly kernel of `subdivide` (src/wasm/subdivide.ts): its memory, laid out once per
 * set of buffers for the worst case and never grown, so that the output arrays of
 * `createSubdivisionBuffers` can be views of it that stay valid; and the call of its passes.
 * The kernel's bytes are a module of their own (wasm.generated.ts), imported on first use by
 * {@link loadSubdivisionKernel} and compiled asynchronously, so that a bundle carries them in a
 * chunk that only sketch mode fetches. Until it has loaded, and where WebAssembly (with SIMD) is
 * missing or refused, {@link createSubdivisionMemory} returns null and subdivide runs its
 * JavaScript passes, which make the same output.
 *
 * @module
 */

import type {
  SubdivisionArraySizes,
  SubdivisionArrays,
  SubdivisionKernel,
  SubdivisionTopology,
} from './types.js';

/** The kernel's exports (see src/wasm/subdivide.ts): each takes the parameter block's offset. */
interface KernelExports {
  findBuckets(block: number): number;
  cut(block: number): number;
  cutAll(list: number, count: number): number;
}

/** The parameter block's slots, in the kernel's order (its `Param`). */
const PARAMS = [
  'numVerts',
  'numEdges',
  'numTriangles',
  'maxBuckets',
  'bucketCapacity',
  'edgeFrom',
  'edgeTo',
  'topologyIndices',
  'triEdges',
  'vertexBuckets',
  'edgeCuts',
  'edgeStart',
  'thresholds',
  'positions',
  'uvs',
  'shades',
  'shadeSource',
  'indices',
  'cursors',
  'bucketCounts',
  'bounds',
  'result',
] as const;

const SHADE_SOURCE = PARAMS.indexOf('shadeSource');
const RESULT = PARAMS.indexOf('result');

type TypedArrayClass =
  | Float32ArrayConstructor
  | Float64ArrayConstructor
  | Uint32ArrayConstructor
  | Int32ArrayConstructor
  | Uint8ArrayConstructor;

const ARRAY_TYPES: { [K in keyof SubdivisionArrays]: TypedArrayClass } = {
  positions: Float32Array,
  uvs: Float32Array,
  shades: Float32Array,
  indices: Uint32Array,
  vertexBuckets: Uint8Array,
  cutEdges: Uint32Array,
  edgeCuts: Uint32Array,
  thresholds: Float64Array,
  lowerThresholds: Float64Array,
  edgeStart: Int32Array,
  spanEnds: Uint32Array,
  cursors: Uint32Array,
  bucketCounts: Uint32Array,
};

const ARRAY_KEYS = Object.keys(ARRAY_TYPES) as (keyof SubdivisionArrays)[];

/** The arrays, each made by `make` from its name. */
function makeArrays(
  make: <K extends keyof SubdivisionArrays>(key: K) => SubdivisionArrays[K],
): SubdivisionArrays {
  return Object.fromEntries(ARRAY_KEYS.map((key) => [key, make(key)])) as SubdivisionArrays;
}

/** The arrays of a set of buffers in ordinary memory, for the JavaScript passes. */
export function allocateArrays(sizes: SubdivisionArraySizes): SubdivisionArrays {
  return makeArrays((key) => new ARRAY_TYPES[key](sizes[key]) as SubdivisionArrays[typeof key]);
}

/** Thresholds the kernel compares with (the 8th, +Infinity, it needs not). */
const MAX_THRESHOLDS = 7;
/** Float32 bounds: 8 least-not-below, then 8 equal-or-NaN. */
const BOUNDS = 16;

const FLOAT = new Float32Array(1);
const BITS = new Int32Array(FLOAT.buffer);

/** The least float32 above float32 `f` (finite). */
function nextFloat32(f: number): number {
  if (f === 0) return 2 ** -149;
  FLOAT[0] = f;
  BITS[0] += f > 0 ? 1 : -1;
  return FLOAT[0];
}

/** WebAssembly pages are 64 KiB; 32-bit memory has at most 65,536 of them. */
const PAGE = 65536;
const MAX_PAGES = 65536;

/** The compiled kernel: undefined until {@link loadSubdivisionKernel} has settled, null where it cannot run. */
let compiled: WebAssembly.Module | null | undefined;
let loading: Promise<boolean> | undefined;

/**
 * Loads the kernel, once: imports its bytes (a chunk of their own in a bundle) and compiles
 * them asynchronously. Resolves whether it can run here: false with no WebAssembly, no SIMD
 * (the module does not validate), compiling refused (a Content-Security-Policy without
 * 'wasm-unsafe-eval') or its bytes not to be had; it never rejects. Buffers made after it has
 * resolved true use the kernel (engine `'auto'` or `'wasm'`); `'auto'` buffers made before
 * cut in JavaScript, bit for bit the same.
 *
 * @example
 * ```ts
 * if (await loadSubdivisionKernel()) out = createSubdivisionBuffers(topology, 4, { engine: 'wasm' });
 * ```
 */
export function loadSubdivisionKernel(): Promise<boolean> {
  loading ??= compileKernel().then((module) => {
    compiled = module;
    return module !== null;
  });
  return loading;
}

async function compileKernel(): Promise<WebAssembly.Module | null> {
  if (typeof WebAssembly === 'undefined') return null;
  try {
    const { SUBDIVIDE_WASM_BASE64 } = await import('./wasm.generated.js');
    const text = atob(SUBDIVIDE_WASM_BASE64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    return WebAssembly.validate(bytes) ? await WebAssembly.compile(bytes) : null;
  } catch {
    return null;
  }
}

/**
 * Whether subdivide can use its WebAssembly kernel now: true once {@link loadSubdivisionKernel}
 * has resolved true, false before and where it cannot run.
 */
export function subdivisionWasmAvailable(): boolean {
  return compiled != null;
}

/**
 * Whether the kernel has been loaded (or found unable to run): false until
 * {@link loadSubdivisionKernel} has settled. Starts loading it when not.
 */
export function subdivisionKernelSettled(): boolean {
  if (compiled === undefined) void loadSubdivisionKernel();
  return compiled !== undefined;
}

/** Byte offsets of the kernel's own arrays in its memory. */
interface KernelLayout {
  block: number;
  indices: number;
  triEdges: number;
  edgeFrom: number;
  edgeTo: number;
  /** Float32 shades passed in (not in place), to be checked before anything of the output changes. */
  shadeInput: number;
  /** Float32 bounds of the thresholds, for the kernel's findBuckets (see there). */
  bounds: number;
  arrays: { [K in keyof SubdivisionArrays]: number };
}

/**
 * A set of buffers in a WebAssembly memory of their own, with the kernel that cuts them: the
 * arrays of {@link SubdivisionArrays} as views of it, and copies of the topology's arrays. Its
 * methods are documented at {@link SubdivisionKernel}.
 */
export class SubdivisionMemory implements SubdivisionKernel {
  readonly arrays: SubdivisionArrays;
  readonly #kernel: KernelExports;
  readonly #layout: KernelLayout;
  readonly #memory: WebAssembly.Memory;
  readonly #block: Int32Array;
  readonly #shadeInput: Float32Array;
  readonly #bounds: Float32Array;
  /** The topology whose arrays are in the memory. */
  #topology: SubdivisionTopology;

  constructor(
    kernel: KernelExports,
    memory: WebAssembly.Memory,
    layout: KernelLayout,
    sizes: SubdivisionArraySizes,
    topology: SubdivisionTopology,
  ) {
    this.#kernel = kernel;
    this.#memory = memory;
    this.#layout = layout;
    const buffer = memory.buffer;
    this.arrays = makeArrays(
      (key) =>
        new ARRAY_TYPES[key](
          buffer,
          layout.arrays[key],
          sizes[key],
        ) as SubdivisionArrays[typeof key],
    );
    this.#shadeInput = new Float32Array(buffer, layout.shadeInput, topology.numVerts);
    this.#block = new Int32Array(buffer, layout.block, PARAMS.length);
    this.#bounds = new Float32Array(buffer, layout.bounds, BOUNDS);
    const values: { [K in (typeof PARAMS)[number]]: number } = {
      numVerts: topology.numVerts,
      numEdges: topology.numEdges,
      numTriangles: topology.numTriangles,
      maxBuckets: sizes.cursors,
      bucketCapacity: sizes.indices / sizes.cursors,
      edgeFrom: layout.edgeFrom,
      edgeTo: layout.edgeTo,
      topologyIndices: layout.indices,
      triEdges: layout.triEdges,
      shadeSource: layout.arrays.shades,
      bounds: layout.bounds,
      result: -1,
      ...layout.arrays,
    };
    PARAMS.forEach((name, i) => {
      this.#block[i] = values[name];
    });
    this.#topology = topology;
    this.#copyTopology(topology);
  }

  findBuckets(shades: Float32Array): number {
    this.writeBounds();
    const own = shades === this.arrays.shades;
    if (!own) {
      const input = this.#shadeInput;
      // A memcpy when that is all of it; else element by element (subarray would allocate).
      if (shades.length === input.length) input.set(shades);
      else for (let v = 0; v < input.length; v++) input[v] = shades[v];
    }
    this.#block[SHADE_SOURCE] = own ? this.#layout.arrays.shades : this.#layout.shadeInput;
    return this.#kernel.findBuckets(this.#layout.block);
  }

  useOwnShades(): void {
    this.#block[SHADE_SOURCE] = this.#layout.arrays.shades;
  }

  /** Writes the kernel's float32 bounds (see src/wasm/subdivide.ts) from `arrays.thresholds`. */
  writeBounds(): void {
    const thresholds = this.arrays.thresholds;
    const bounds = this.#bounds;
    for (let k = 0; k < MAX_THRESHOLDS; k++) {
      const t = thresholds[k];
      const f = Math.fround(t);
      bounds[k] = f < t ? nextFloat32(f) : f;
      bounds[k + 8] = f === t ? f : Number.NaN;
    }
  }

  /**
   * What the last {@link SubdivisionBatchMemory.cutAll} left in this surface's block: its output
   * vertex count if it was cut, -2 if a shade is on a threshold (not cut), else the vertex whose
   * shade is not finite.
   */
  get result(): number {
    return this.#block[RESULT];
  }

  /** Byte offset of the parameter block, for {@link SubdivisionBatchMemory}'s list. */
  get blockOffset(): number {
    return this.#layout.block;
  }

  cut(topology: SubdivisionTopology): number {
    if (topology !== this.#topology) {
      this.#copyTopology(topology);
      this.#topology = topology;
    }
    return this.#kernel.cut(this.#layout.block);
  }

  #copyTopology(topology: SubdivisionTopology): void {
    const buffer = this.#memory.buffer;
    const at = this.#layout;
    const n = topology.numTriangles * 3;
    new Uint32Array(buffer, at.indices, n).set(topology.indices.subarray(0, n));
    new Uint32Array(buffer, at.triEdges, n).set(topology.triEdges.subarray(0, n));
    new Uint32Array(buffer, at.edgeFrom, topology.numEdges).set(topology.edgeFrom);
    new Uint32Array(buffer, at.edgeTo, topology.numEdges).set(topology.edgeTo);
  }
}

/** A surface to lay out: its topology and the lengths of its arrays. */
export interface SubdivisionMemoryEntry {
  topology: SubdivisionTopology;
  sizes: SubdivisionArraySizes;
}

/**
 * The surfaces of a batch in one memory and one instance (see {@link createSubdivisionMemories}),
 * with the call that cuts them all.
 */
export class SubdivisionBatchMemory {
  /** Per surface, its arrays and kernel, as {@link createSubdivisionMemory} makes them. */
  readonly surfaces: readonly SubdivisionMemory[];
  readonly #kernel: KernelExports;
  readonly #list: number;

  constructor(kernel: KernelExports, list: number, surfaces: readonly SubdivisionMemory[]) {
    this.#kernel = kernel;
    this.#list = list;
    this.surfaces = surfaces;
  }

  /**
   * Finds the buckets of every surface (from the shades in place in each one's output, and the
   * thresholds and bounds, which the surfaces share, already written by the first surface's
   * {@link SubdivisionMemory.writeBounds}), then cuts every surface with no shade on a threshold.
   * Returns the first surface with a shade that is not finite (then nothing was cut), else -1;
   * each surface's {@link SubdivisionMemory.result} says what was done to it.
   */
  cutAll(): number {
    return this.#kernel.cutAll(this.#list, this.surfaces.length);
  }
}

/**
 * Lays out a memory for `sizes` and `topology` and starts the kernel in it; null where the
 * kernel is not loaded yet (this starts loading it), cannot run (see
 * {@link loadSubdivisionKernel}), or the memory would pass 4 GiB or cannot be had.
 * The kernel writes eight cut entries from the last edge's place on, so `sizes.edgeCuts` must
 * have room for every cut and 8 more.
 */
export function createSubdivisionMemory(
  topology: SubdivisionTopology,
  sizes: SubdivisionArraySizes,
): SubdivisionMemory | null {
  return createSubdivisionMemories([{ topology, sizes }])?.surfaces[0] ?? null;
}

/**
 * {@link createSubdivisionMemory} for many surfaces in one memory and one instance, so that
 * {@link SubdivisionBatchMemory.cutAll} cuts them all in one call. The surfaces share their
 * `thresholds`, `lowerThresholds` and the kernel's bounds (the same views): an update writes
 * them all before it reads them. Null as there; null too for no surfaces.
 */
export function createSubdivisionMemories(
  entries: readonly SubdivisionMemoryEntry[],
): SubdivisionBatchMemory | null {
  const module = compiled;
  if (module == null) {
    if (module === undefined) void loadSubdivisionKernel();
    return null;
  }
  if (entries.length === 0) return null;
  let bytes = 0;
  const place = (length: number, size: number) => {
    const offset = bytes;
    // 16-byte aligned, for the kernel's 128-bit loads and stores.
    bytes += Math.ceil((length * size) / 16) * 16;
    return offset;
  };
  const list = place(entries.length, 4);
  const shared = {
    thresholds: place(entries[0].sizes.thresholds, 8),
    lowerThresholds: place(entries[0].sizes.lowerThresholds, 8),
    bounds: place(BOUNDS, 4),
  };
  const layouts = entries.map(({ topology, sizes }): KernelLayout => {
    const block = place(PARAMS.length, 4);
    const indices = place(topology.numTriangles * 3, 4);
    const triEdges = place(topology.numTriangles * 3, 4);
    const edgeFrom = place(topology.numEdges, 4);
    const edgeTo = place(topology.numEdges, 4);
    const shadeInput = place(topology.numVerts, 4);
    const arrays = Object.fromEntries(
      ARRAY_KEYS.map((key) => [
        key,
        key === 'thresholds' || key === 'lowerThresholds'
          ? shared[key]
          : place(sizes[key], ARRAY_TYPES[key].BYTES_PER_ELEMENT),
      ]),
    ) as KernelLayout['arrays'];
    return {
      block,
      indices,
      triEdges,
      edgeFrom,
      edgeTo,
      shadeInput,
      bounds: shared.bounds,
      arrays,
    };
  });
  const pages = Math.max(1, Math.ceil(bytes / PAGE));
  if (pages > MAX_PAGES) return null;
  try {
    const memory = new WebAssembly.Memory({ initial: pages, maximum: pages });
    const instance = new WebAssembly.Instance(module, { env: { memory } });
    const kernel = instance.exports as unknown as KernelExports;
    const surfaces = entries.map(
      ({ topology, sizes }, i) =>
        new SubdivisionMemory(kernel, memory, layouts[i], sizes, topology),
    );
    const blocks = new Int32Array(memory.buffer, list, entries.length);
    surfaces.forEach((surface, i) => {
      blocks[i] = surface.blockOffset;
    });
    return new SubdivisionBatchMemory(kernel, list, surfaces);
  } catch {
    // Out of memory for it (or instantiation refused): the JavaScript passes need none of it.
    return null;
  }
}
