import {
  MeshDepthMaterial,
  MeshDistanceMaterial,
  type WebGLProgramParametersWithUniforms,
} from 'three';
import type { FrameUniforms } from './cel-material.js';
import { resolveIncludes } from './shader-chunks.js';

const ANIMATE = resolveIncludes('#include <md3_frame_fetch>\n#include <md3_animate>\n');

/** The three.js depth or distance shader with the vertex taken from the frame texture. */
function animated(shader: WebGLProgramParametersWithUniforms, frame: FrameUniforms): void {
  Object.assign(shader.uniforms, frame);
  shader.vertexShader = shader.vertexShader
    .replace('void main() {', `${ANIMATE}\nvoid main() {`)
    .replace('#include <begin_vertex>', 'vec3 transformed = md3AnimatedPosition(gl_VertexID);');
}

/** The materials a GPU-animated surface is drawn with into shadow maps. */
export interface ShadowMaterials {
  /** `customDepthMaterial`: directional and spot lights. */
  depth: MeshDepthMaterial;
  /** `customDistanceMaterial`: point lights. */
  distance: MeshDistanceMaterial;
}

/**
 * Shadow map materials that run the same frame fetch as the surface's own material (sharing
 * its frame uniforms), so that its shadow has the animated shape, not the frame-0 position
 * attribute's. Set them as the mesh's `customDepthMaterial` and `customDistanceMaterial`.
 */
export function createShadowMaterials(frame: FrameUniforms): ShadowMaterials {
  const depth = new MeshDepthMaterial();
  const distance = new MeshDistanceMaterial();
  for (const material of [depth, distance]) {
    material.name = `md3-toon ${material === depth ? 'depth' : 'distance'}`;
    material.onBeforeCompile = (shader) => animated(shader, frame);
    material.customProgramCacheKey = () => 'md3-toon animated';
  }
  return { depth, distance };
}
