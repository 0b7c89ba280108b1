import { type DataTexture, ShaderMaterial, type Texture, Vector3 } from 'three';
import fragmentShader from '../../shaders/cel.frag?raw';
import vertexShader from '../../shaders/cel.vert?raw';
import { resolveIncludes } from './shader-chunks.js';

/** Uniforms every material of one surface shares: updating them once animates them all. */
export interface FrameUniforms {
  md3Frames: { value: DataTexture };
  md3NumVerts: { value: number };
  md3FrameA: { value: number };
  md3FrameB: { value: number };
  md3Lerp: { value: number };
}

export function createFrameUniforms(frames: DataTexture, numVerts: number): FrameUniforms {
  return {
    md3Frames: { value: frames },
    md3NumVerts: { value: numVerts },
    md3FrameA: { value: 0 },
    md3FrameB: { value: 0 },
    md3Lerp: { value: 0 },
  };
}

export interface CelMaterialOptions {
  /** The 1D ramp (see createRampTexture), sampled without filtering. */
  ramp: DataTexture;
  /** Multiply the ramp by this texture ("texture x tone"); without it, the flat colour. */
  map?: Texture | null;
  /** Towards the light. */
  lightDirection?: Vector3;
  /** `world`: fixed in the scene; `view`: follows the camera. */
  lightSpace?: 'world' | 'view';
  /** Compute dot(N, L) per fragment instead of per vertex (the report's way). */
  perFragment?: boolean;
}

export const CEL_DEFAULTS = Object.freeze({
  lightSpace: 'world' as const,
  perFragment: false,
});

/**
 * The founding report's cel shading on the GPU-animated surface: ramp coordinate
 * dot(N, L) per vertex, hard tone edges from nearest sampling.
 */
export function createCelMaterial(
  frame: FrameUniforms,
  options: CelMaterialOptions,
): ShaderMaterial {
  const lightSpace = options.lightSpace ?? CEL_DEFAULTS.lightSpace;
  const defines: Record<string, string> = {};
  if (options.map) defines.USE_TEXTURE = '';
  if (lightSpace === 'view') defines.LIGHT_VIEW = '';
  if (options.perFragment ?? CEL_DEFAULTS.perFragment) defines.SHADE_PER_FRAGMENT = '';
  return new ShaderMaterial({
    name: 'md3-toon cel',
    defines,
    uniforms: {
      ...frame,
      ramp: { value: options.ramp },
      map: { value: options.map ?? null },
      lightDirection: {
        value: (options.lightDirection ?? new Vector3(0.4, 0.8, 0.6)).clone().normalize(),
      },
    },
    vertexShader: resolveIncludes(vertexShader),
    fragmentShader: resolveIncludes(fragmentShader),
  });
}
