import {
  BufferAttribute,
  BufferGeometry,
  Color,
  type ColorRepresentation,
  DoubleSide,
  IntType,
  Mesh,
  ShaderMaterial,
  type Sphere,
  Vector2,
  Vector4,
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
 * The per-edge instance data, built once at load: the edge's vertices a and b, the third vertex
 * c of its first face and d of its second (-1 on a boundary), and for each face whether it runs
 * a -> b -> c (b -> a -> d) counter-clockwise in three.js's winding (+1) or the other way (-1).
 * The file's (i, j, k) is counter-clockwise as (i, k, j).
 */
export function outlineInstances(surface: MD3Surface, weld: Weld, edges: EdgeList) {
  const { indices } = surface;
  const { remap, representative } = weld;
  const vertices = new Int32Array(edges.count * 4);
  const winding = new Float32Array(edges.count * 2);
  /** The face's vertex opposite the edge, and its winding sign relative to (from, to). */
  const opposite = (face: number, from: number, to: number): [number, number] => {
    const ccw = [indices[face * 3], indices[face * 3 + 2], indices[face * 3 + 1]];
    for (let k = 0; k < 3; k++) {
      const p = remap[ccw[k]];
      const q = remap[ccw[(k + 1) % 3]];
      if (p === from && q === to) return [ccw[(k + 2) % 3], 1];
      if (p === to && q === from) return [ccw[(k + 2) % 3], -1];
    }
    return [ccw[0], 1];
  };
  for (let e = 0; e < edges.count; e++) {
    const a = edges.a[e];
    const b = edges.b[e];
    const [c, sa] = opposite(edges.faceA[e], a, b);
    vertices[e * 4] = representative[a];
    vertices[e * 4 + 1] = representative[b];
    vertices[e * 4 + 2] = c;
    winding[e * 2] = sa;
    if (edges.faceB[e] === NO_FACE) {
      vertices[e * 4 + 3] = -1;
      winding[e * 2 + 1] = 1;
    } else {
      const [d, sb] = opposite(edges.faceB[e], b, a);
      vertices[e * 4 + 3] = d;
      winding[e * 2 + 1] = sb;
    }
  }
  return { vertices, winding };
}

/**
 * Repeats each edge's data on the four corners of its quad. A plain (not instanced) draw: in
 * SwiftShader an instanced draw of a few thousand quads was measured about 3x slower than the
 * surface itself, and on GPUs one plain draw costs the same.
 */
function perCorner(array: Int32Array | Float32Array, size: number, count: number) {
  const out = new (array.constructor as Int32ArrayConstructor | Float32ArrayConstructor)(
    count * 4 * size,
  );
  for (let e = 0; e < count; e++) {
    for (let k = 0; k < 4; k++) {
      for (let c = 0; c < size; c++) out[(e * 4 + k) * size + c] = array[e * size + c];
    }
  }
  const attribute = new BufferAttribute(out, size);
  if (out instanceof Int32Array) attribute.gpuType = IntType;
  return attribute;
}

/**
 * The outline of one surface: a quad per edge, drawn before the surface (lower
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
): Mesh<BufferGeometry, ShaderMaterial> {
  const o = { ...OUTLINE_DEFAULTS, ...options };
  const { vertices, winding } = outlineInstances(surface, weld, edges);
  const crease = creaseEdges(edges, surface, 0, o.creaseAngle);
  const geometry = new BufferGeometry();
  const corners = new Float32Array(edges.count * 12);
  const index = new Uint32Array(edges.count * 6);
  for (let e = 0; e < edges.count; e++) {
    corners.set(QUAD_CORNERS, e * 12);
    for (let k = 0; k < 6; k++) index[e * 6 + k] = e * 4 + QUAD_INDEX[k];
  }
  geometry.setAttribute('position', new BufferAttribute(corners, 3));
  geometry.setIndex(new BufferAttribute(index, 1));
  geometry.setAttribute('edgeVertices', perCorner(vertices, 4, edges.count));
  geometry.setAttribute('edgeWinding', perCorner(winding, 2, edges.count));
  geometry.setAttribute('edgeCrease', perCorner(Float32Array.from(crease), 1, edges.count));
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
  const viewport = new Vector4();
  mesh.onBeforeRender = (renderer) => {
    // The viewport drawn into, in device pixels: the whole canvas, a render target, or one
    // element's corner of the shared canvas.
    renderer.getCurrentViewport(viewport);
    material.uniforms.resolution.value.set(viewport.z, viewport.w);
    material.uniforms.lineWidth.value = o.width * renderer.getPixelRatio();
  };
  return mesh;
}
