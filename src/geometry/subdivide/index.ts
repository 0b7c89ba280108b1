/**
 * Triangle subdivision for sketch rendering, cut where the shading value crosses each bucket
 * threshold (see subdivide.ts), with the buckets of src/toon/buckets.ts. Its files:
 * subdivide.ts, the API; batch.ts, many surfaces cut in one call; types.ts, the types it and its passes share; general.ts, the passes of
 * any update; fast.ts, those of the usual update, bit-identical to the general ones; wasm.ts,
 * the WebAssembly kernel of the usual update (built from src/wasm/subdivide.ts into
 * wasm.generated.ts by scripts/build-wasm.ts, imported when first asked for).
 *
 * @module
 */

export { bucketOf, defaultThresholds, MAX_BUCKETS } from '../../toon/buckets.js';
export type { SubdivisionBatch, SubdivisionBatchOptions } from './batch.js';
export { createSubdivisionBatch, SUBDIVISION_BATCH_DEFAULTS, subdivideBatch } from './batch.js';
export {
  buildSubdivisionTopology,
  createSubdivisionBuffers,
  SUBDIVISION_BUFFER_DEFAULTS,
  subdivide,
} from './subdivide.js';
export type {
  SubdivisionBufferOptions,
  SubdivisionBuffers,
  SubdivisionEngine,
  SubdivisionScratch,
  SubdivisionTopology,
} from './types.js';
export { loadSubdivisionKernel, subdivisionWasmAvailable } from './wasm.js';
