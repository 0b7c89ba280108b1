import {
  BufferAttribute,
  BufferGeometry,
  type Camera,
  DataTexture,
  FloatType,
  Matrix3,
  Matrix4,
  Mesh,
  NearestFilter,
  type Object3D,
  RGBAFormat,
  type ShaderMaterial,
  type Sphere,
  type WebGLRenderer,
} from 'three';
import { indicesToCCW, stToUV } from '../formats/md3/coords.js';
import { normalTables } from '../formats/md3/normals.js';
import type { MD3Surface } from '../formats/md3/types.js';
import {
  buildSubdivisionTopology,
  createSubdivisionBuffers,
  type SubdivisionBuffers,
  type SubdivisionTopology,
  subdivide,
} from '../geometry/subdivide/index.js';
import type { Weld } from '../geometry/weld.js';
import type { FrameUniforms } from './cel-material.js';
import type { SceneOptions } from './scene-link.js';
import { createCutShadowMaterials, type ShadowMaterials } from './shadow-materials.js';
import {
  createSketchMaterial,
  type ResolvedSketchOptions,
  type SketchUniforms,
  sketchFrequency,
} from './sketch-material.js';

/**
 * The CPU cut's WebAssembly kernel, a module of its own loaded on first use: a {@link SketchCPUMesh}
 * made before it has loaded cuts in JavaScript (the same output, slower), so await this before
 * building sketch-mode objects (the page and `<md3-viewer>` do).
 */
export { loadSubdivisionKernel } from '../geometry/subdivide/index.js';

/** Texels a row of the vertex texture: two per vertex (x, y, z, s and u, v). */
const VERTEX_TEXTURE_WIDTH = 2048;
/** Values remembered to tell whether the cut must be redone: frame a, b, t, G (9), L (3), thresholds. */
const KEY_LENGTH = 3 + 9 + 3 + 7 + 1;

/**
 * The founding report's sketch rendering: every triangle of the surface cut on the CPU where
 * the shading value crosses a bucket boundary (see src/geometry/subdivide/), each bucket drawn with its
 * own stroke texture (one draw group per bucket). The cut is redone, into buffers allocated once,
 * just before the surface is drawn whenever the frame, the light, the object's or (for a
 * view-space light) the camera's orientation, or the thresholds have changed.
 */
export class SketchCPUMesh extends Mesh<BufferGeometry, ShaderMaterial[]> {
  readonly topology: SubdivisionTopology;
  readonly buffers: SubdivisionBuffers;
  /** How many times the cut has been made (tests and benchmarks). */
  updates = 0;
  readonly #surface: MD3Surface;
  readonly #remap: Uint32Array;
  readonly #representative: Uint32Array;
  readonly #frame: FrameUniforms;
  readonly #uniforms: SketchUniforms;
  readonly #lightSpace: 'world' | 'view';
  readonly #repShade: Float64Array;
  readonly #texels: Float32Array;
  readonly #vertices: DataTexture;
  readonly #key = new Float64Array(KEY_LENGTH).fill(Number.NaN);
  readonly #next = new Float64Array(KEY_LENGTH);
  readonly #thresholds: Float64Array;
  readonly #sketch: ResolvedSketchOptions;
  readonly #normalMatrix = new Matrix3();
  readonly #modelView = new Matrix4();
  readonly #shadow: ShadowMaterials;

  /**
   * @param surface the surface whose `packedNormals` the GPU also reads (computed normals
   * included), so both variants shade with the same normals.
   */
  constructor(
    surface: MD3Surface,
    weld: Weld,
    frame: FrameUniforms,
    uniforms: SketchUniforms,
    sketch: ResolvedSketchOptions,
    lightSpace: 'world' | 'view',
    bounds: Sphere,
    scene?: Pick<SceneOptions, 'fog' | 'toneMapped' | 'receiveShadow'>,
  ) {
    // three.js winding, as the GPU variant's geometry: cut triangles keep their input's.
    const topology = buildSubdivisionTopology(
      indicesToCCW(surface.indices),
      surface.numVerts,
      weld.remap,
    );
    const buffers = createSubdivisionBuffers(topology, sketch.buckets);
    const rows = Math.max(1, Math.ceil((buffers.vertexCapacity * 2) / VERTEX_TEXTURE_WIDTH));
    const texels = new Float32Array(rows * VERTEX_TEXTURE_WIDTH * 4);
    const vertices = new DataTexture(texels, VERTEX_TEXTURE_WIDTH, rows, RGBAFormat, FloatType);
    vertices.minFilter = NearestFilter;
    vertices.magFilter = NearestFilter;
    vertices.generateMipmaps = false;
    vertices.flipY = false;
    vertices.name = `md3-toon sketch vertices (${surface.name})`;

    const geometry = new BufferGeometry();
    geometry.setIndex(new BufferAttribute(buffers.indices, 1));
    for (let k = 0; k < sketch.buckets; k++) geometry.addGroup(k * buffers.bucketCapacity, 0, k);
    geometry.boundingSphere = bounds.clone();
    geometry.name = `${surface.name} sketch`;
    const materials = [];
    for (let k = 0; k < sketch.buckets; k++) {
      materials.push(
        createSketchMaterial(frame, uniforms, {
          sketch,
          lightSpace,
          cpu: { vertices, bucket: k },
          ...(scene ? { scene } : {}),
        }),
      );
    }
    super(geometry, materials);
    this.name = `${surface.name} sketch`;
    this.topology = topology;
    this.buffers = buffers;
    this.#surface = surface;
    this.#remap = weld.remap;
    this.#representative = weld.representative;
    this.#frame = frame;
    this.#uniforms = uniforms;
    this.#lightSpace = lightSpace;
    this.#repShade = new Float64Array(weld.count);
    this.#thresholds = new Float64Array(sketch.buckets - 1);
    this.#sketch = sketch;
    this.#texels = texels;
    this.#vertices = vertices;
    // The uvs never change: written once where subdivide() reads them in place.
    buffers.uvs.set(stToUV(surface.st));
    const shadow = createCutShadowMaterials(vertices);
    this.customDepthMaterial = shadow.depth;
    this.customDistanceMaterial = shadow.distance;
    this.#shadow = shadow;
  }

  /** Shadow maps are drawn before the picture: the cut is made for them first. */
  override onBeforeShadow(_renderer: WebGLRenderer, _object: Object3D, camera: Camera): void {
    this.update(camera);
  }

  override onBeforeRender(renderer: WebGLRenderer, _scene: Object3D, camera: Camera): void {
    const u = this.#uniforms;
    u.sketchFrequency.value = sketchFrequency(
      this.#sketch,
      u.sketchStrokes.value.image.width,
      renderer.getPixelRatio(),
    );
    this.update(camera);
  }

  /**
   * Cuts the surface for the current frame, light and thresholds if any of them changed since
   * the last cut. Called by three.js before each bucket's draw; only the first does the work.
   *
   * @returns whether the cut was made.
   */
  update(camera: Camera): boolean {
    const g = this.#normalMatrix;
    if (this.#lightSpace === 'view') {
      this.#modelView.multiplyMatrices(camera.matrixWorldInverse, this.matrixWorld);
      g.getNormalMatrix(this.#modelView);
    } else {
      g.setFromMatrix4(this.matrixWorld);
    }
    const u = this.#uniforms;
    const light = u.lightDirection.value;
    const key = this.#next;
    key[0] = this.#frame.md3FrameA.value;
    key[1] = this.#frame.md3FrameB.value;
    key[2] = this.#frame.md3Lerp.value;
    for (let i = 0; i < 9; i++) key[3 + i] = g.elements[i];
    key[12] = light.x;
    key[13] = light.y;
    key[14] = light.z;
    const thresholds = u.sketchThresholds.value;
    for (let i = 0; i < 7; i++) key[15 + i] = thresholds[i] ?? Number.POSITIVE_INFINITY;
    key[22] = u.sketchBuckets.value;
    let same = true;
    for (let i = 0; i < KEY_LENGTH; i++) {
      if (key[i] !== this.#key[i]) {
        same = false;
        break;
      }
    }
    if (same) return false;
    this.#key.set(key);
    this.#cut();
    return true;
  }

  #cut(): void {
    const surface = this.#surface;
    const { numVerts } = surface;
    const out = this.buffers;
    const a = Math.min(this.#frame.md3FrameA.value, surface.numFrames - 1);
    const b = Math.min(this.#frame.md3FrameB.value, surface.numFrames - 1);
    const t = this.#frame.md3Lerp.value;
    const s = 1 - t;

    // Positions between the two frames, as md3AnimatedPosition: mix(a, b, t), then Y up.
    const p = surface.positions;
    const pos = out.positions;
    const oa = a * numVerts * 3;
    const ob = b * numVerts * 3;
    for (let v = 0, i = 0; v < numVerts; v++, i += 3) {
      const x = p[oa + i] * s + p[ob + i] * t;
      const y = p[oa + i + 1] * s + p[ob + i + 1] * t;
      const z = p[oa + i + 2] * s + p[ob + i + 2] * t;
      pos[i] = y;
      pos[i + 1] = z;
      pos[i + 2] = x;
    }

    // s of each welded vertex from its representative's normal, as sketch.vert: the engine's
    // decode, mix, renormalise, Y up, then the object's (or view's) normal matrix.
    const { sin, cos } = normalTables();
    const codes = surface.packedNormals;
    const e = this.#normalMatrix.elements;
    const light = this.#uniforms.lightDirection.value;
    const ll = Math.hypot(light.x, light.y, light.z) || 1;
    const lx = light.x / ll;
    const ly = light.y / ll;
    const lz = light.z / ll;
    const rep = this.#representative;
    const repShade = this.#repShade;
    for (let w = 0; w < rep.length; w++) {
      const ca = codes[a * numVerts + rep[w]];
      const cb = codes[b * numVerts + rep[w]];
      const sa = sin[ca & 0xff];
      const sb = sin[cb & 0xff];
      const la = ca >> 8;
      const lb = cb >> 8;
      // Quake axes, each frame's normal rounded to float as the GPU holds it.
      let qx = Math.fround(cos[la] * sa) * s + Math.fround(cos[lb] * sb) * t;
      let qy = Math.fround(sin[la] * sa) * s + Math.fround(sin[lb] * sb) * t;
      let qz = cos[ca & 0xff] * s + cos[cb & 0xff] * t;
      const ql = Math.hypot(qx, qy, qz) || 1;
      qx /= ql;
      qy /= ql;
      qz /= ql;
      // Y up: three = (q.y, q.z, q.x); then n = G * that (column-major elements).
      const nx = e[0] * qy + e[3] * qz + e[6] * qx;
      const ny = e[1] * qy + e[4] * qz + e[7] * qx;
      const nz = e[2] * qy + e[5] * qz + e[8] * qx;
      const nl = Math.hypot(nx, ny, nz) || 1;
      repShade[w] = (nx * lx + ny * ly + nz * lz) / nl;
    }
    const shades = out.shades;
    const remap = this.#remap;
    for (let v = 0; v < numVerts; v++) shades[v] = repShade[remap[v]];

    const u = this.#uniforms;
    const thresholds = this.#thresholds;
    for (let i = 0; i < thresholds.length; i++) thresholds[i] = u.sketchThresholds.value[i];
    subdivide(this.topology, pos, out.uvs, shades, thresholds, out);
    this.updates++;

    // Vertices to the texture: x, y, z, s | u, v, -, -.
    const texels = this.#texels;
    const uvs = out.uvs;
    const n = out.vertexCount;
    for (let v = 0; v < n; v++) {
      const o = v * 8;
      texels[o] = pos[v * 3];
      texels[o + 1] = pos[v * 3 + 1];
      texels[o + 2] = pos[v * 3 + 2];
      texels[o + 3] = shades[v];
      texels[o + 4] = uvs[v * 2];
      texels[o + 5] = uvs[v * 2 + 1];
    }
    const texture = this.#vertices;
    texture.clearUpdateRanges();
    const rowFloats = VERTEX_TEXTURE_WIDTH * 4;
    const rows = Math.ceil((n * 8) / rowFloats);
    for (let r = 0; r < rows; r++) texture.addUpdateRange(r * rowFloats, rowFloats);
    texture.needsUpdate = true;

    const index = this.geometry.index!;
    index.clearUpdateRanges();
    const groups = this.geometry.groups;
    for (let k = 0; k < groups.length; k++) {
      groups[k].count = out.bucketCounts[k];
      if (out.bucketCounts[k] > 0) index.addUpdateRange(groups[k].start, out.bucketCounts[k]);
    }
    index.needsUpdate = true;
  }

  override dispose(): void {
    this.geometry.dispose();
    for (const m of this.material) m.dispose();
    this.#vertices.dispose();
    this.#shadow.depth.dispose();
    this.#shadow.distance.dispose();
  }
}
