/**
 * Everything sketch mode builds with, as one object: what {@link MD3Object} and
 * {@link MD3SurfaceObject} take through `sketch-link.ts`, so that the standalone `<md3-viewer>`
 * module can load it (and the subdivision it cuts with) on first use.
 */
import { loadSubdivisionKernel } from '../geometry/subdivide/index.js';
import { SketchCPUMesh } from './sketch-cpu.js';
import {
  createSketchMaterial,
  createSketchUniforms,
  resolveSketchOptions,
  sketchFrequency,
} from './sketch-material.js';
import { createDefaultSketchTexture, createSketchTexture } from './sketch-texture.js';

/** Sketch mode's constructors and functions, as the objects that draw it call them. */
export interface SketchParts {
  readonly SketchCPUMesh: typeof SketchCPUMesh;
  readonly createSketchMaterial: typeof createSketchMaterial;
  readonly createSketchUniforms: typeof createSketchUniforms;
  readonly resolveSketchOptions: typeof resolveSketchOptions;
  readonly sketchFrequency: typeof sketchFrequency;
  readonly createSketchTexture: typeof createSketchTexture;
  readonly createDefaultSketchTexture: typeof createDefaultSketchTexture;
  /** The CPU cut's WebAssembly kernel (see {@link loadSubdivisionKernel}). */
  readonly loadSubdivisionKernel: typeof loadSubdivisionKernel;
}

export const SKETCH_PARTS: SketchParts = Object.freeze({
  SketchCPUMesh,
  createSketchMaterial,
  createSketchUniforms,
  resolveSketchOptions,
  sketchFrequency,
  createSketchTexture,
  createDefaultSketchTexture,
  loadSubdivisionKernel,
});
