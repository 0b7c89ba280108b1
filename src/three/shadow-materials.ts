import {
  type DataTexture,
  MeshDepthMaterial,
  MeshDistanceMaterial,
  type WebGLProgramParametersWithUniforms,
} from 'three';
import type { FrameUniforms } from './cel-material.js';
import { resolveIncludes } from './shader-chunks.js';

const ANIMATE = resolveIncludes('#include <md3_frame_fetch>\n#include <md3_animate>\n');

/** A cut vertex's position: the first of its two texels (sketch-cpu.vert). */
const CUT = `uniform highp sampler2D sketchVertices;
vec3 md3CutPosition(int vertex) {
  int i = vertex * 2;
  int width = textureSize(sketchVertices, 0).x;
  return texelFetch(sketchVertices, ivec2(i % width, i / width), 0).xyz;
}
`;

/** The three.js depth or distance shader with its vertex positions from a texture. */
function positioned(
  shader: WebGLProgramParametersWithUniforms,
  uniforms: Record<string, { value: unknown }>,
  pars: string,
  position: string,
): void {
  Object.assign(shader.uniforms, uniforms);
  shader.vertexShader = shader.vertexShader
    .replace('void main() {', `${pars}\nvoid main() {`)
    .replace('#include <begin_vertex>', `vec3 transformed = ${position};`);
}

function shadowMaterials(
  key: string,
  compile: (shader: WebGLProgramParametersWithUniforms) => void,
): ShadowMaterials {
  const depth = new MeshDepthMaterial();
  const distance = new MeshDistanceMaterial();
  for (const material of [depth, distance]) {
    material.name = `md3-toon ${material === depth ? 'depth' : 'distance'} (${key})`;
    material.onBeforeCompile = compile;
    material.customProgramCacheKey = () => `md3-toon ${key}`;
  }
  return { depth, distance };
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
  return shadowMaterials('animated', (shader) =>
    positioned(
      shader,
      frame as unknown as Record<string, { value: unknown }>,
      ANIMATE,
      'md3AnimatedPosition(gl_VertexID)',
    ),
  );
}

/** The same for the CPU-cut sketch mesh, whose vertices are in `vertices` (two texels each). */
export function createCutShadowMaterials(vertices: DataTexture): ShadowMaterials {
  return shadowMaterials('cut', (shader) =>
    positioned(shader, { sketchVertices: { value: vertices } }, CUT, 'md3CutPosition(gl_VertexID)'),
  );
}
