import {
  BufferAttribute,
  Color,
  type ColorRepresentation,
  DoubleSide,
  InstancedBufferAttribute,
  InstancedBufferGeometry,
  IntType,
  Mesh,
  ShaderMaterial,
  type Sphere,
  Vector2,
} from 'three';
import fragmentShader from '../../shaders/outline.frag?raw';
import vertexShader from '../../shaders/outline.vert?raw';
import type { MD3Surface } from '../formats/md3/types.js';
import { creaseEdges, type EdgeList, NO_FACE } from '../geometry/edges.js';
import type { Weld } from '../geometry/weld.js';
import type { FrameUniforms } from './cel-material.js';
import { resolveIncludes } from './shader-chunks.js';

/** `backface`: the founding report's method; `silhouette`: Lake et al.'s edge test. */
export type OutlineMode = 'backface' | 'silhouette';

export interface OutlineOptions {
  mode?: OutlineMode;
  /** Line width in CSS pixels: the same on screen at any resolution and pixel ratio. */
  width?: number;
  color?: ColorRepresentation;
  /** Silhouette mode also outlines edges whose faces meet at more than this (degrees). */
  creaseAngle?: number;
}

export const OUTLINE_DEFAULTS: Required<OutlineOptions> = Object.freeze({
  mode: 'backface',
  width: 3,
  color: 0x000000,
  creaseAngle: 60,
});

/** A unit quad: x along the edge (0 to 1), y across it (-1 to 1). */
const QUAD_CORNERS = new Float32Array([0, -1, 0, 0, 1, 0, 1, -1, 0, 1, 1, 0]);
const QUAD_INDEX = [0, 2, 1, 1, 2, 3];

/**
 * The per-edge instance data: the edge's two vertices and its two faces, counter-clockwise in
 * three.js's winding (the file's (a, b, c) becomes (a, c, b)). Built once at load.
 */
export function outlineInstances(surface: MD3Surface, weld: Weld, edges: EdgeList) {
  const { indices } = surface;
  const ends = new Int32Array(edges.count * 2);
  const faceA = new Int32Array(edges.count * 3);
  const faceB = new Int32Array(edges.count * 3);
  for (let e = 0; e < edges.count; e++) {
    ends[e * 2] = weld.representative[edges.a[e]];
    ends[e * 2 + 1] = weld.representative[edges.b[e]];
    const f = edges.faceA[e] * 3;
    faceA.set([indices[f], indices[f + 2], indices[f + 1]], e * 3);
    const g = edges.faceB[e];
    if (g === NO_FACE) faceB.set([-1, -1, -1], e * 3);
    else faceB.set([indices[g * 3], indices[g * 3 + 2], indices[g * 3 + 1]], e * 3);
  }
  return { ends, faceA, faceB };
}

function intAttribute(array: Int32Array, size: number): InstancedBufferAttribute {
  const attribute = new InstancedBufferAttribute(array, size);
  attribute.gpuType = IntType;
  return attribute;
}

/**
 * The outline of one surface: an instanced quad per edge, drawn before the surface (lower
 * renderOrder) and pushed back a little in depth, so the surface's front faces hide every part
 * of a line but the rim without fighting it for the same depth.
 */
export function createOutline(
  surface: MD3Surface,
  weld: Weld,
  edges: EdgeList,
  frame: FrameUniforms,
  bounds: Sphere,
  options: OutlineOptions = {},
): Mesh<InstancedBufferGeometry, ShaderMaterial> {
  const o = { ...OUTLINE_DEFAULTS, ...options };
  const { ends, faceA, faceB } = outlineInstances(surface, weld, edges);
  const crease = creaseEdges(edges, surface, 0, o.creaseAngle);
  const geometry = new InstancedBufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(QUAD_CORNERS, 3));
  geometry.setIndex(QUAD_INDEX);
  geometry.setAttribute('edgeEnds', intAttribute(ends, 2));
  geometry.setAttribute('faceA', intAttribute(faceA, 3));
  geometry.setAttribute('faceB', intAttribute(faceB, 3));
  geometry.setAttribute('edgeCrease', new InstancedBufferAttribute(Float32Array.from(crease), 1));
  geometry.instanceCount = edges.count;
  geometry.boundingSphere = bounds.clone();

  const material = new ShaderMaterial({
    name: `md3-toon outline (${o.mode})`,
    defines: o.mode === 'silhouette' ? { OUTLINE_SILHOUETTE: '' } : {},
    uniforms: {
      ...frame,
      resolution: { value: new Vector2(1, 1) },
      lineWidth: { value: o.width },
      lineColor: { value: new Color(o.color) },
    },
    vertexShader: resolveIncludes(vertexShader),
    fragmentShader: resolveIncludes(fragmentShader),
    side: DoubleSide,
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
  });
  const mesh = new Mesh(geometry, material);
  mesh.name = `${surface.name} outline`;
  mesh.renderOrder = -1;
  const size = new Vector2();
  mesh.onBeforeRender = (renderer) => {
    renderer.getDrawingBufferSize(size);
    material.uniforms.resolution.value.copy(size);
    material.uniforms.lineWidth.value = o.width * renderer.getPixelRatio();
  };
  return mesh;
}
