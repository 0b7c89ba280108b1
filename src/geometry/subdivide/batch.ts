/**
 * Many surfaces cut in one update: the surfaces of a model (or of several) laid out together,
 * with the WebAssembly kernel, in one memory, and cut by one call into it per update, their
 * inputs written in place. Each surface's output is that of `subdivide` on it alone, bit for bit.
 *
 * @module
 */

import { MAX_BUCKETS } from '../../toon/buckets.js';
import {
  assembleBuffers,
  checkEngine,
  checkMaxBuckets,
  checkThresholds,
  kernelMissing,
  subdivide,
  subdivisionSizes,
  writeThresholds,
} from './subdivide.js';
import type {
  SubdivisionBufferOptions,
  SubdivisionBuffers,
  SubdivisionEngine,
  SubdivisionTopology,
} from './types.js';
import { allocateArrays, createSubdivisionMemories, type SubdivisionBatchMemory } from './wasm.js';

/** Options of {@link createSubdivisionBatch}. */
export type SubdivisionBatchOptions = Pick<SubdivisionBufferOptions, 'engine'>;

export const SUBDIVISION_BATCH_DEFAULTS: Required<SubdivisionBatchOptions> = Object.freeze({
  engine: 'auto',
});

/** Surfaces cut together by {@link subdivideBatch}; made by {@link createSubdivisionBatch}. */
export interface SubdivisionBatch {
  readonly maxBuckets: number;
  /** What cuts the usual update: as {@link SubdivisionBuffers.engine}, for every surface. */
  readonly engine: SubdivisionEngine;
  /** The surfaces' topologies, in the order they were given. */
  readonly topologies: readonly SubdivisionTopology[];
  /**
   * Per surface, its buffers, laid out as `createSubdivisionBuffers` lays them out (and usable
   * with `subdivide` on their own): the caller writes each surface's input vertices into the
   * first `numVerts` entries of its `positions`, `uvs` and `shades`, where an update reads them.
   * With the kernel, the surfaces share their scratch thresholds.
   */
  readonly buffers: readonly SubdivisionBuffers[];
  /** Internal: the kernel's memory, or null for the JavaScript passes. */
  readonly memory: SubdivisionBatchMemory | null;
}

/**
 * Allocates the buffers of every surface in `topologies` for up to `maxBuckets` buckets, as
 * `createSubdivisionBuffers` would one by one, but with the kernel in one memory for them all.
 *
 * @throws Error for `maxBuckets` or `engine` out of range, or engine `'wasm'` where the kernel
 *   is not loaded or cannot run.
 *
 * @example
 * ```ts
 * const batch = createSubdivisionBatch(surfaces.map((s) => s.topology), 4);
 * batch.buffers[0].positions.set(positions0); // ... each surface's inputs, in place
 * subdivideBatch(batch, defaultThresholds(4));
 * ```
 */
export function createSubdivisionBatch(
  topologies: readonly SubdivisionTopology[],
  maxBuckets: number = MAX_BUCKETS,
  options: SubdivisionBatchOptions = {},
): SubdivisionBatch {
  checkMaxBuckets(maxBuckets);
  const { engine } = { ...SUBDIVISION_BATCH_DEFAULTS, ...options };
  checkEngine(engine);
  const entries = topologies.map((topology) => ({
    topology,
    sizes: subdivisionSizes(topology, maxBuckets),
  }));
  const memory =
    engine === 'js' || entries.length === 0 ? null : createSubdivisionMemories(entries);
  if (engine === 'wasm' && memory === null && entries.length > 0) throw kernelMissing();
  const buffers = entries.map(({ topology, sizes }, i) => {
    const kernel = memory?.surfaces[i] ?? null;
    return assembleBuffers(
      topology,
      maxBuckets,
      kernel?.arrays ?? allocateArrays(sizes),
      kernel,
      false,
    );
  });
  return {
    maxBuckets,
    engine: memory === null ? 'js' : 'wasm',
    topologies: topologies.slice(),
    buffers,
    memory,
  };
}

/**
 * `subdivide` of every surface of `batch`, on the inputs in place in its buffers (see
 * {@link SubdivisionBatch.buffers}), with the same `thresholds`: with the kernel, one call into
 * it for them all. Allocates nothing (once optimised).
 *
 * @throws Error when `thresholds` are unsorted, not finite or too many, or a shade is not
 *   finite (naming the surface and vertex). No surface's output has changed then.
 */
export function subdivideBatch(batch: SubdivisionBatch, thresholds: ArrayLike<number>): void {
  checkThresholds(thresholds, batch.maxBuckets);
  const { buffers, topologies, memory } = batch;
  if (buffers.length === 0) return;
  const scratch = buffers[0].scratch;
  const distinct = writeThresholds(thresholds, scratch.thresholds, scratch.lowerThresholds);
  if (memory === null || !distinct) {
    // The JavaScript passes (or the general ones), surface by surface, once every shade is known
    // to be finite, so that none changes if one is not.
    for (let i = 0; i < buffers.length; i++) {
      const shades = buffers[i].shades;
      for (let v = 0, n = topologies[i].numVerts; v < n; v++) {
        if (!(shades[v] - shades[v] === 0)) throw notFinite(i, v, shades[v]);
      }
    }
    for (let i = 0; i < buffers.length; i++) {
      const out = buffers[i];
      subdivide(topologies[i], out.positions, out.uvs, out.shades, thresholds, out);
    }
    return;
  }
  memory.surfaces[0].writeBounds();
  const bad = memory.cutAll();
  if (bad >= 0) {
    const v = memory.surfaces[bad].result;
    throw notFinite(bad, v, buffers[bad].shades[v]);
  }
  for (let i = 0; i < buffers.length; i++) {
    const count = memory.surfaces[i].result;
    const out = buffers[i];
    if (count >= 0) {
      out.vertexCount = count;
      out.scratch.cutCount = count - topologies[i].numVerts;
    } else {
      // A shade on a threshold: the general passes, as subdivide takes them.
      subdivide(topologies[i], out.positions, out.uvs, out.shades, thresholds, out);
    }
  }
}

function notFinite(surface: number, vertex: number, shade: number): Error {
  return new Error(
    `subdivide: surface ${surface}, vertex ${vertex} has shade ${shade}, not finite`,
  );
}
