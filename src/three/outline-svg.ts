/**
 * The outline as vector lines: the visible part of every inked edge, for the current view and
 * frame, chained into polylines and written as SVG (what Blender's Freestyle SVG exporter gives).
 *
 * Which parts of which edges are visible is not guessed on the CPU: the outline pass itself is
 * drawn again, with the same geometry and the same depth test against the surfaces, each edge
 * writing its number instead of its colour (the ID pass). Every pixel of that picture belongs to
 * one edge; its position along the edge gives the visible spans, so hidden parts are left out
 * exactly as on screen.
 */
import {
  type Camera,
  Color,
  type Material,
  Matrix4,
  Mesh,
  NoBlending,
  type Object3D,
  type Scene,
  Vector3,
  type WebGLRenderer,
  WebGLRenderTarget,
} from 'three';
import {
  chainSpans,
  nearestEdgeIds,
  type Polyline,
  polylinesToSVG,
  type ScreenEdge,
  visibleSpans,
} from '../geometry/visible-lines.js';
import { depthRange, OutlineMesh } from './outline.js';
import { pictureSize, withAspect } from './snapshot.js';

export interface OutlinePassOptions {
  /** Size in device pixels (default: the renderer's drawing buffer). */
  width?: number;
  height?: number;
}

/** What {@link renderOutlinePass} draws: the outline's colours, or each edge's number. */
export type OutlinePassKind = 'lines' | 'ids';

/** The visible outline meshes of `root`, in traversal order. */
export function outlineMeshes(root: Object3D): OutlineMesh[] {
  const found: OutlineMesh[] = [];
  root.traverseVisible((o) => {
    if (o instanceof OutlineMesh) found.push(o);
  });
  return found;
}

/**
 * Draws the outline alone into an offscreen `width` x `height` target and reads it back (RGBA
 * bytes, rows bottom to top as WebGL gives them): the surfaces write depth only, so lines are
 * hidden where the model hides them, and the background is transparent. `lines` draws the lines
 * as on screen (antialiased coverage in alpha); `ids` writes edge `e` of the `k`-th outline mesh
 * as the 24-bit number `base(k) + e + 1` (RGB, no blending, no antialiasing), `base(k)` the edge
 * count of the meshes before it in {@link outlineMeshes} order.
 */
export function renderOutlinePass(
  renderer: WebGLRenderer,
  scene: Scene,
  camera: Camera,
  kind: OutlinePassKind,
  options: OutlinePassOptions = {},
): { pixels: Uint8Array; width: number; height: number; meshes: OutlineMesh[] } {
  const canvas = renderer.domElement;
  const [w, h] = pictureSize(
    options.width ?? canvas.width,
    options.height ?? canvas.height,
    'outline',
  );
  const meshes = outlineMeshes(scene);
  const target = new WebGLRenderTarget(w, h);
  const background = scene.background;
  const previousTarget = renderer.getRenderTarget();
  const clearColor = renderer.getClearColor(new Color());
  const clearAlpha = renderer.getClearAlpha();
  const hidden: Material[] = [];
  const restore: (() => void)[] = [];
  try {
    scene.background = null;
    // Every other material writes depth only.
    scene.traverse((o) => {
      if (!(o instanceof Mesh) || o instanceof OutlineMesh) return;
      for (const m of Array.isArray(o.material) ? o.material : [o.material]) {
        if (m.colorWrite) {
          m.colorWrite = false;
          hidden.push(m);
        }
      }
    });
    if (kind === 'ids') {
      let base = 0;
      for (const mesh of meshes) {
        const { material } = mesh;
        const u = material.uniforms;
        const overshoot = u.overshoot.value as number;
        const blending = material.blending;
        const defines = material.defines;
        material.defines = { ...defines, OUTLINE_ID: '' };
        material.needsUpdate = true;
        u.idBase.value = base;
        u.overshoot.value = 0;
        material.blending = NoBlending;
        base += mesh.edges.count;
        restore.push(() => {
          material.defines = defines;
          material.needsUpdate = true;
          u.overshoot.value = overshoot;
          material.blending = blending;
        });
      }
      if (base >= 0xffffff) throw new RangeError(`outline: ${base} edges are more than 2^24 - 1`);
    }
    renderer.setRenderTarget(target);
    renderer.setClearColor(0x000000, 0);
    renderer.clear();
    withAspect(camera, w / h, () => renderer.render(scene, camera));
    const pixels = new Uint8Array(w * h * 4);
    renderer.readRenderTargetPixels(target, 0, 0, w, h, pixels);
    return { pixels, width: w, height: h, meshes };
  } finally {
    for (const m of hidden) m.colorWrite = true;
    for (const r of restore) r();
    renderer.setRenderTarget(previousTarget);
    renderer.setClearColor(clearColor, clearAlpha);
    scene.background = background;
    target.dispose();
  }
}

const _a = new Vector3();
const _modelView = new Matrix4();
const _b = new Vector3();

/** A vertex of the surface at the frame its uniforms show, in three.js axes (Y up). */
function animated(mesh: OutlineMesh, vertex: number, out: Vector3): Vector3 {
  const u = mesh.material.uniforms;
  const { positions, numVerts } = mesh.surface;
  const fa = (u.md3FrameA.value as number) * numVerts * 3 + vertex * 3;
  const fb = (u.md3FrameB.value as number) * numVerts * 3 + vertex * 3;
  const t = u.md3Lerp.value as number;
  const x = positions[fa] + (positions[fb] - positions[fa]) * t;
  const y = positions[fa + 1] + (positions[fb + 1] - positions[fa + 1]) * t;
  const z = positions[fa + 2] + (positions[fb + 2] - positions[fa + 2]) * t;
  // Quake (X forward, Y left, Z up) to three.js: (y, z, x), as md3ToYUp.
  return out.set(y, z, x);
}

/**
 * Every edge of `meshes` projected to device pixels (y down) for `camera` at a `width` x
 * `height` picture, numbered as the ID pass numbers them; ends keyed by welded vertex, unique
 * across meshes, so that edges chain where they meet.
 */
export function screenEdges(
  meshes: readonly OutlineMesh[],
  camera: Camera,
  width: number,
  height: number,
  pixelRatio: number,
): ScreenEdge[] {
  const out: ScreenEdge[] = [];
  let keyBase = 0;
  camera.updateMatrixWorld();
  for (const mesh of meshes) {
    mesh.updateWorldMatrix(true, false);
    const { edges, weld, options } = mesh;
    const color = mesh.color.getHex();
    const lineWidth = options.width * pixelRatio;
    _modelView.multiplyMatrices(camera.matrixWorldInverse, mesh.matrixWorld);
    // The depth falloff's range, as OutlineMesh.onBeforeRender finds it.
    let near = 0;
    let far = 1;
    if (options.depthRatio !== 1) {
      mesh.depthBounds.object.updateWorldMatrix(true, false);
      const range = depthRange(mesh.depthBounds, camera);
      near = range.x;
      far = range.y;
    }
    const falloff = (depth: number) =>
      options.depthRatio === 1
        ? 1
        : 1 +
          (1 / options.depthRatio - 1) *
            Math.min(1, Math.max(0, (depth - near) / Math.max(far - near, 1e-6)));
    for (let e = 0; e < edges.count; e++) {
      const ka = weld.representative[edges.a[e]];
      const kb = weld.representative[edges.b[e]];
      animated(mesh, ka, _a).applyMatrix4(_modelView);
      animated(mesh, kb, _b).applyMatrix4(_modelView);
      const depthWidth = (falloff(-_a.z) + falloff(-_b.z)) / 2;
      _a.applyMatrix4(camera.projectionMatrix);
      _b.applyMatrix4(camera.projectionMatrix);
      const x0 = ((_a.x + 1) / 2) * width;
      const y0 = ((1 - _a.y) / 2) * height;
      const x1 = ((_b.x + 1) / 2) * width;
      const y1 = ((1 - _b.y) / 2) * height;
      const taper = options.lengthTaper * pixelRatio;
      const lengthWidth =
        taper > 0 ? Math.min(1, Math.max(0.25, Math.hypot(x1 - x0, y1 - y0) / taper)) : 1;
      out.push({
        x0,
        y0,
        x1,
        y1,
        k0: keyBase + edges.a[e],
        k1: keyBase + edges.b[e],
        width: lineWidth * depthWidth * lengthWidth,
        color,
      });
    }
    keyBase += weld.count;
  }
  return out;
}

export interface OutlineSVGOptions extends OutlinePassOptions {
  /** Device pixels per CSS pixel (default the renderer's): the SVG is sized in CSS pixels. */
  pixelRatio?: number;
  /** A background rectangle (0xrrggbb); none by default. */
  background?: number;
  title?: string;
}

export interface OutlineSVG {
  svg: string;
  lines: Polyline[];
  /** Edges with a visible pixel, and the paths they were chained into. */
  visibleEdges: number;
  width: number;
  height: number;
}

/**
 * The visible outline of `scene` from `camera` as an SVG document: see the module's comment.
 * Pencil lines are written as even lines (their strokes are a texture, not geometry).
 */
export function outlineSVG(
  renderer: WebGLRenderer,
  scene: Scene,
  camera: Camera,
  options: OutlineSVGOptions = {},
): OutlineSVG {
  const pass = renderOutlinePass(renderer, scene, camera, 'ids', options);
  const { width, height } = pass;
  const ratio = options.pixelRatio ?? renderer.getPixelRatio();
  const edges = withAspect(camera, width / height, () =>
    screenEdges(pass.meshes, camera, width, height, ratio),
  );
  const ids = nearestEdgeIds(pass.pixels, width, height, edges);
  const spans = visibleSpans(ids, width, height, edges, { sideRatio: 0.6 }).filter((span) => {
    // An edge that runs into the model from the rim shows only its round end there, on both
    // sides of it, over pixels its neighbours ink too: stroked, it would ink the hidden side.
    const e = edges[span.edge];
    const length = Math.hypot(e.x1 - e.x0, e.y1 - e.y0) * (span.t1 - span.t0);
    const whole = span.t0 === 0 && span.t1 === 1;
    return whole || span.side !== 0 || length > e.width;
  });
  const lines = chainSpans(spans, edges);
  const svg = polylinesToSVG(lines, {
    width,
    height,
    pixelRatio: ratio,
    ...(options.background === undefined ? {} : { background: options.background }),
    ...(options.title === undefined ? {} : { title: options.title }),
  });
  return { svg, lines, visibleEdges: new Set(spans.map((s) => s.edge)).size, width, height };
}
