import {
  BufferAttribute,
  BufferGeometry,
  type Camera,
  Color,
  ColorManagement,
  type ColorRepresentation,
  DoubleSide,
  IntType,
  Mesh,
  type Object3D,
  type Scene,
  ShaderMaterial,
  type Sphere,
  Vector2,
  Vector3,
  Vector4,
  type WebGLRenderer,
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

/**
 * The classes of edges an outline can ink:
 * - `backface`: every edge of a back-facing triangle (the founding report; front faces then hide
 *   all but the rim);
 * - `silhouette`: an edge between a front-facing and a back-facing triangle;
 * - `crease`: an edge whose triangles meet at more than the crease angle, one of them in front;
 * - `boundary`: an edge with one triangle, the border of an open surface (a wing, a cape), when
 *   its triangle faces the camera or the surface is drawn from both sides.
 */
export type EdgeClass = 'backface' | 'silhouette' | 'crease' | 'boundary';

export const EDGE_CLASSES: readonly EdgeClass[] = ['backface', 'silhouette', 'crease', 'boundary'];

/** The classes each mode inks unless told otherwise. */
export const MODE_EDGES: Readonly<Record<OutlineMode, readonly EdgeClass[]>> = Object.freeze({
  backface: ['backface', 'boundary'],
  silhouette: ['silhouette', 'crease', 'boundary'],
});

/** `ink`: an even antialiased line; `pencil`: seeded strokes along each edge (sketch mode). */
export type OutlineStyle = 'ink' | 'pencil';

export interface OutlineOptions {
  mode?: OutlineMode;
  /** The edge classes inked (default: the mode's, {@link MODE_EDGES}). */
  edges?: readonly EdgeClass[];
  /** Line width in CSS pixels outside the silhouette: the same at any resolution and ratio. */
  width?: number;
  color?: ColorRepresentation;
  /** Silhouette mode also outlines edges whose faces meet at more than this (degrees). */
  creaseAngle?: number;
  /** The surface is drawn from both sides (`cull none`): its border shows from behind too. */
  doubleSided?: boolean;
  /**
   * Width at the near side of the model over width at its far side (1: even). The model's
   * depth is {@link OutlineMesh.depthBounds}'s, in view space, each frame.
   */
  depthRatio?: number;
  /** Edges shorter on screen than this many CSS pixels are drawn thinner (0: off). */
  lengthTaper?: number;
  style?: OutlineStyle;
  /** Seed of the pencil's strokes, wobble and overshoot. */
  seed?: number;
}

export const OUTLINE_DEFAULTS = Object.freeze({
  mode: 'backface' as OutlineMode,
  width: 3,
  color: 0x000000 as ColorRepresentation,
  creaseAngle: 60,
  doubleSided: false,
  depthRatio: 1,
  lengthTaper: 0,
  style: 'ink' as OutlineStyle,
  seed: 1,
});

/** The `edgeClasses` bit of each class, as outline.vert reads them. */
export function edgeClassBits(classes: readonly EdgeClass[]): number {
  let bits = 0;
  for (const c of classes) bits |= 1 << EDGE_CLASSES.indexOf(c);
  return bits;
}

/** Where the model is, for the depth falloff: a sphere in `object`'s space. */
export interface DepthBounds {
  object: Object3D;
  sphere: Sphere;
}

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

/** The pencil's stroke texture repeats this many times per model unit. */
const PENCIL_SCALE = 0.6;
/** The pencil's lines run on past each end by up to this many line widths. */
const PENCIL_OVERSHOOT = 1.5;

/**
 * The outline of one surface: a capsule per edge, drawn after the surfaces with the depth test
 * and pushed back a little in depth, so the surface's front faces hide every part of a line but
 * the rim without fighting it for the same depth; blended, so its antialiased border lies on
 * whatever is behind it.
 */
export class OutlineMesh extends Mesh<BufferGeometry, ShaderMaterial> {
  readonly surface: MD3Surface;
  readonly weld: Weld;
  readonly edges: EdgeList;
  readonly options: Readonly<Required<Omit<OutlineOptions, 'edges'>>> & {
    edges: readonly EdgeClass[];
  };
  /** The whole model's bounds, for the depth falloff (default: this surface's own). */
  depthBounds: DepthBounds;
  /** The line's colour (linear, three.js's working space); drawn converted to the output's. */
  readonly color: Color;

  constructor(
    surface: MD3Surface,
    weld: Weld,
    edges: EdgeList,
    frame: FrameUniforms,
    bounds: Sphere,
    options: OutlineOptions = {},
  ) {
    const o = { ...OUTLINE_DEFAULTS, ...options };
    const classes = options.edges ?? MODE_EDGES[o.mode];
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

    const pencil = o.style === 'pencil';
    const material = new ShaderMaterial({
      name: `md3-toon outline (${classes.join(', ')})`,
      defines: pencil ? { OUTLINE_PENCIL: '' } : {},
      uniforms: {
        ...frame,
        viewport: { value: new Vector4(0, 0, 1, 1) },
        lineWidth: { value: o.width },
        lineColor: { value: new Color(o.color) },
        edgeClasses: { value: edgeClassBits(classes) },
        doubleSided: { value: o.doubleSided },
        depthRange: { value: new Vector2(0, 1) },
        depthRatio: { value: o.depthRatio },
        lengthTaper: { value: o.lengthTaper },
        overshoot: { value: pencil ? PENCIL_OVERSHOOT : 0 },
        seed: { value: o.seed },
        pencilScale: { value: PENCIL_SCALE },
        idBase: { value: 0 },
      },
      vertexShader: resolveIncludes(vertexShader),
      fragmentShader: resolveIncludes(fragmentShader),
      side: DoubleSide,
      transparent: true,
      depthWrite: false,
      polygonOffset: true,
      polygonOffsetFactor: 1,
      polygonOffsetUnits: 1,
    });
    super(geometry, material);
    this.surface = surface;
    this.weld = weld;
    this.edges = edges;
    this.options = Object.freeze({ ...o, edges: classes });
    this.depthBounds = { object: this, sphere: bounds.clone() };
    this.color = new Color(o.color);
    this.name = `${surface.name} outline`;
    // After the surfaces, transparent ones included: the line's border blends over them.
    this.renderOrder = 1;
    // Its quads are no surface: never in a shadow map, whatever a traverse sets.
    for (const flag of ['castShadow', 'receiveShadow'] as const) {
      Object.defineProperty(this, flag, { get: () => false, set: () => {} });
    }
  }

  override onBeforeRender = (renderer: WebGLRenderer, _scene: Scene, camera: Camera) => {
    const u = this.material.uniforms;
    const ratio = renderer.getPixelRatio();
    // The viewport drawn into, in device pixels: the whole canvas, a render target, or one
    // element's corner of the shared canvas.
    renderer.getCurrentViewport(u.viewport.value as Vector4);
    u.lineWidth.value = this.options.width * ratio;
    // The colour as three.js's colorspace_fragment would write it, once here instead of per
    // pixel: to the canvas in its output space, to a render target in the working space.
    const target = renderer.getRenderTarget();
    const xr = (target as { isXRRenderTarget?: boolean } | null)?.isXRRenderTarget === true;
    const space =
      target === null
        ? renderer.outputColorSpace
        : xr
          ? target.texture.colorSpace
          : ColorManagement.workingColorSpace;
    ColorManagement.workingToColorSpace((u.lineColor.value as Color).copy(this.color), space);
    u.lengthTaper.value = this.options.lengthTaper * ratio;
    if (this.options.depthRatio !== 1) {
      depthRange(this.depthBounds, camera, u.depthRange.value as Vector2);
    }
  };
}

const _centre = new Vector3();

/**
 * The view depths (distances along the view axis) of the near and far sides of `bounds` from
 * `camera`, as the depth falloff runs over them; its object's world matrix as last updated.
 */
export function depthRange(bounds: DepthBounds, camera: Camera, out = new Vector2()): Vector2 {
  const { object, sphere } = bounds;
  const centre = _centre.copy(sphere.center).applyMatrix4(object.matrixWorld);
  centre.applyMatrix4(camera.matrixWorldInverse);
  const radius = sphere.radius * object.matrixWorld.getMaxScaleOnAxis();
  return out.set(-centre.z - radius, -centre.z + radius);
}

/** The outline of one surface: `new OutlineMesh(...)` ({@link OutlineMesh}). */
export function createOutline(
  surface: MD3Surface,
  weld: Weld,
  edges: EdgeList,
  frame: FrameUniforms,
  bounds: Sphere,
  options: OutlineOptions = {},
): OutlineMesh {
  return new OutlineMesh(surface, weld, edges, frame, bounds, options);
}
