/**
 * `sketch-link.ts` as the standalone `md3-viewer.js` is built (vite.lib.config.ts puts this
 * module in its place): sketch mode's code (its materials, the CPU cut, the stroke textures,
 * about 11 kB gzipped) is a chunk of its own, imported the first time sketch mode is asked for,
 * so that a page showing a cel model does not load it. {@link loadSketch} must have resolved
 * before a sketch-mode object is built: the stage awaits it.
 */
import type { SketchParts } from './sketch-parts.js';

let parts: SketchParts | undefined;
let loading: Promise<SketchParts> | undefined;

/**
 * Sketch mode's code, once loaded.
 * @throws when {@link loadSketch} has not resolved yet
 */
export function sketchParts(): SketchParts {
  if (!parts) {
    throw new Error('md3-toon sketch: not loaded yet (await loadSketch() before building)');
  }
  return parts;
}

/**
 * Sketch mode's code, imported on the first call, with the CPU cut's WebAssembly kernel; a
 * failed import is tried again at the next call.
 */
export function loadSketch(): Promise<SketchParts> {
  loading ??= import('./sketch-parts.js').then(
    async ({ SKETCH_PARTS }) => {
      await SKETCH_PARTS.loadSubdivisionKernel();
      parts = SKETCH_PARTS;
      return parts;
    },
    (error: unknown) => {
      loading = undefined;
      throw error;
    },
  );
  return loading;
}
