/**
 * How the objects that draw sketch mode reach its code ({@link SketchParts}): here imported
 * with them, so that `new MD3Object(model, { style: 'sketch' })` works as soon as it is
 * imported. The standalone `md3-viewer.js` is built with `sketch-link-lazy.ts` in this module's
 * place (vite.lib.config.ts), which loads them on first use; the stage awaits
 * {@link loadSketch} before it builds in sketch mode, in either build.
 */
import { SKETCH_PARTS, type SketchParts } from './sketch-parts.js';

/** Sketch mode's code. */
export function sketchParts(): SketchParts {
  return SKETCH_PARTS;
}

/** Sketch mode's code, once the CPU cut's WebAssembly kernel has loaded (or failed to). */
export async function loadSketch(): Promise<SketchParts> {
  await SKETCH_PARTS.loadSubdivisionKernel();
  return SKETCH_PARTS;
}
