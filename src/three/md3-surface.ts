/** One surface of an MD3 model as three.js objects, and the options MD3Object builds them with. */
import {
  BufferAttribute,
  BufferGeometry,
  type Camera,
  Color,
  type DataArrayTexture,
  IntType,
  Mesh,
  Object3D,
  type ShaderMaterial,
  Sphere,
  SRGBColorSpace,
  type Texture,
  Vector3,
  type WebGLRenderer,
} from 'three';
import { MD3_XYZ_SCALE } from '../formats/md3/constants.js';
import { indicesToCCW, positionsToYUp, stToUV } from '../formats/md3/coords.js';
import { encodeNormal } from '../formats/md3/normals.js';
import { decodePositions, fileRecords } from '../formats/md3/records.js';
import type { MD3Surface } from '../formats/md3/types.js';
import { buildEdges } from '../geometry/edges.js';
import { computeNormals } from '../geometry/normals.js';
import { type Weld, weldSurface } from '../geometry/weld.js';
import { buildRamp, darkestTone, type RampOptions, type RGB } from '../toon/ramp.js';
import {
  type CelMaterialOptions,
  createCelMaterial,
  createFrameUniforms,
  type FrameUniforms,
} from './cel-material.js';
import { createFrameTexture, FrameUploads, packFrames } from './frame-texture.js';
import { OutlineMesh, type OutlineMode, type OutlineOptions } from './outline.js';
import { createRampTexture } from './ramp-texture.js';
import {
  SCENE_DEFAULTS,
  SceneLight,
  type SceneLightUniforms,
  type SceneOptions,
} from './scene-link.js';
import { createShadowMaterials } from './shadow-materials.js';
import type { SketchCPUMesh } from './sketch-cpu.js';
import { sketchParts } from './sketch-link.js';
import type {
  ResolvedSketchOptions,
  SketchMethod,
  SketchOptions,
  SketchUniforms,
} from './sketch-material.js';

/** What a surface is coloured with: its texture's average colour, and the texture itself. */
export interface SurfaceLook {
  color: RGB;
  map?: Texture | null;
  /** The image file the texture came from (diagnostics, the viewer's information). */
  image?: string;
  /**
   * From the surface's shader script: `alphaTest` (alphaFunc) discards fragments by the
   * texture's alpha, `blend` (blendFunc) draws blended with no outline; default opaque.
   */
  transparency?: 'opaque' | 'alphaTest' | 'blend';
  /** alphaFunc: GT0, LT128 or GE128 (default GE128). */
  alphaFunc?: 'GT0' | 'LT128' | 'GE128';
  alphaTest?: number;
  /** blendFunc of the shader's first stage, as GL factor names. */
  blendFunc?: readonly [string, string];
  /** `cull none` (or twosided): both sides drawn. */
  doubleSided?: boolean;
}

export interface MD3ObjectOptions {
  /** The look of each surface (by name as in the file); a missing one gets `fallbackColor`. */
  look?: (surface: MD3Surface) => SurfaceLook | undefined;
  /** A clear colour for surfaces without a texture: not black. */
  fallbackColor?: RGB;
  ramp?: RampOptions;
  /** `flat`: the report's single average colour; `texture`: the texture times the tone. */
  colorMode?: 'flat' | 'texture';
  light?: Pick<CelMaterialOptions, 'lightDirection' | 'lightSpace' | 'perFragment'>;
  outline?: MD3OutlineOptions | undefined;
  /**
   * `file`: the normals stored in the file; `computed`: area-weighted face normals of every
   * frame over welded vertices (the founding report's way; smooth across UV seams).
   */
  normals?: 'file' | 'computed';
  /** `cel`: the ramp; `sketch`: pencil strokes picked by the same dot product. */
  style?: 'cel' | 'sketch';
  /** Cel style: draw the normals as colours instead (a debug view). */
  debugNormals?: boolean;
  sketch?: SketchOptions;
  /** How the object takes part in the user's scene: its light, fog, tone mapping, shadows. */
  scene?: SceneOptions;
}

/** The outline of each surface; `doubleSided` comes from the surface's look. */
export interface MD3OutlineOptions extends Omit<OutlineOptions, 'mode' | 'doubleSided'> {
  mode?: OutlineMode | 'none';
  /**
   * `color`: every line in `color`; `ramp`: each surface's line in the darkest tone of its own
   * ramp times `rampFactor` (0 black, 1 the darkest tone itself).
   */
  colorFrom?: 'color' | 'ramp';
  rampFactor?: number;
}

export const MD3_OBJECT_DEFAULTS = Object.freeze({
  fallbackColor: [1, 0, 1] as RGB,
  colorMode: 'flat' as const,
  normals: 'file' as const,
  style: 'cel' as const,
});

/**
 * The surface with its normal codes replaced by computed normals, encoded as the file's
 * lat/lng codes (1/256 turn steps, the format's own precision) for the frame texture.
 */
function withComputedNormals(surface: MD3Surface, weld: Weld): MD3Surface {
  const normals = computeNormals(surface, weld);
  const packedNormals = new Uint16Array(surface.packedNormals.length);
  for (let i = 0; i < packedNormals.length; i++) {
    packedNormals[i] = encodeNormal(normals[i * 3], normals[i * 3 + 1], normals[i * 3 + 2]);
  }
  return { ...surface, normals, packedNormals };
}

/** What a surface needs to be sketched: the resolved options and the shared stroke texture. */
export interface SurfaceSketch {
  options: ResolvedSketchOptions;
  strokes: DataArrayTexture;
}

/** The options {@link MD3Object.setStyle} rebuilds materials from; the rest stay as built. */
export type MD3StyleOptions = Pick<
  MD3ObjectOptions,
  'ramp' | 'colorMode' | 'light' | 'debugNormals' | 'sketch' | 'scene'
>;

/**
 * One surface: its GPU-animated mesh (cel or sketch material), in sketch mode the CPU-cut mesh
 * too, and the outline, animated together by shared uniforms.
 */
export class MD3SurfaceObject extends Object3D {
  readonly surface: MD3Surface;
  readonly frame: FrameUniforms;
  /**
   * The surface animated on the GPU: cel-shaded, or sketched per pixel. Its material changes
   * with {@link setStyle}; its depth and distance materials draw the animated shape into
   * shadow maps.
   */
  readonly cel: Mesh<BufferGeometry, ShaderMaterial>;
  outline: OutlineMesh | undefined;
  /** What the surface is drawn with (texture, colour, shader), as options.look gave it. */
  readonly look: SurfaceLook | undefined;
  /** Sketch mode: the uniforms of its materials (thresholds, light, stroke texture). */
  sketchUniforms: SketchUniforms | undefined;
  readonly #owned: { dispose(): void }[] = [];
  /** What the current style made: its material and ramp. */
  #styled: { dispose(): void }[] = [];
  #options: MD3ObjectOptions;
  #sketch: SurfaceSketch | undefined;
  #sketchCPU: SketchCPUMesh | undefined;
  #sketchMethod: SketchMethod = 'gpu';
  #weld: Weld | undefined;
  readonly #shaded: MD3Surface;
  #lightSpace: 'world' | 'view' = 'world';
  #sceneLight: SceneLight | undefined;
  /** The uniforms the scene's light is read into: the cel material's, or the sketch's. */
  #lightUniforms: SceneLightUniforms | undefined;

  /** The frames sent to the GPU so far. */
  readonly #uploads: FrameUploads;

  constructor(surface: MD3Surface, options: MD3ObjectOptions, sketch?: SurfaceSketch) {
    super();
    this.name = surface.name;
    this.surface = surface;
    this.#options = options;
    this.look = options.look?.(surface);
    const computed = (options.normals ?? MD3_OBJECT_DEFAULTS.normals) === 'computed';
    // Welding is needed for computed normals, the outline's edge list and the sketch's cut.
    const weld = computed || this.#outlined(sketch) || sketch ? weldSurface(surface) : undefined;
    this.#weld = weld;
    this.#shaded = computed && weld ? withComputedNormals(surface, weld) : surface;
    const packed = packFrames(this.#shaded);
    const frames = createFrameTexture(packed);
    this.#uploads = new FrameUploads(frames, packed);
    this.#uploads.need(0);
    this.frame = createFrameUniforms(frames, surface.numVerts);
    const geometry = surfaceGeometry(surface);
    this.#owned.push(frames, geometry);
    this.cel = new Mesh(geometry, this.#material(options, sketch, geometry));
    this.cel.name = surface.name;
    const shadow = createShadowMaterials(this.frame);
    this.cel.customDepthMaterial = shadow.depth;
    this.cel.customDistanceMaterial = shadow.distance;
    this.#owned.push(shadow.depth, shadow.distance);
    this.cel.castShadow = options.scene?.castShadow ?? SCENE_DEFAULTS.castShadow;
    this.cel.receiveShadow = options.scene?.receiveShadow ?? SCENE_DEFAULTS.receiveShadow;
    this.cel.onBeforeRender = (renderer, scene, camera) =>
      this.#beforeRender(renderer, scene, camera);
    this.add(this.cel);
    if (sketch) this.sketchMethod = sketch.options.method;
    this.#updateOutline();
  }

  /** Whether the surface is outlined with these options (a blended cel surface is not). */
  #outlined(sketch: SurfaceSketch | undefined): boolean {
    const mode = this.#options.outline?.mode ?? 'backface';
    const blended = this.look?.transparency === 'blend' && !sketch;
    return mode !== 'none' && this.surface.indices.length > 0 && !blended;
  }

  #welded(): Weld {
    this.#weld ??= weldSurface(this.surface);
    return this.#weld;
  }

  /** The surface's flat colour: the texture's average, or a clear one when it has none. */
  #flatColor(): RGB {
    return this.look?.color ?? this.#options.fallbackColor ?? MD3_OBJECT_DEFAULTS.fallbackColor;
  }

  /** The material of a style (sketch when `sketch` is given), and what it owns. */
  #material(
    options: MD3ObjectOptions,
    sketch: SurfaceSketch | undefined,
    geometry: BufferGeometry,
  ): ShaderMaterial {
    const scene = options.scene;
    const which = scene?.light ?? SCENE_DEFAULTS.light;
    this.#sceneLight = which === 'own' ? undefined : new SceneLight(which);
    this.#lightSpace = options.light?.lightSpace ?? 'world';
    const sceneMaterial = scene ? { scene } : {};
    let material: ShaderMaterial;
    if (sketch) {
      const { createSketchUniforms, createSketchMaterial } = sketchParts();
      this.sketchUniforms = createSketchUniforms(
        sketch.strokes,
        sketch.options,
        options.light?.lightDirection,
      );
      if (!geometry.getAttribute('md3Rep')) {
        geometry.setAttribute('md3Rep', representativeAttribute(this.#welded()));
      }
      material = createSketchMaterial(this.frame, this.sketchUniforms, {
        sketch: sketch.options,
        lightSpace: this.#lightSpace,
        ...sceneMaterial,
      });
      this.#lightUniforms = this.sketchUniforms;
      this.#styled = [material];
    } else {
      this.sketchUniforms = undefined;
      const look = this.look;
      const textured =
        (options.colorMode ?? MD3_OBJECT_DEFAULTS.colorMode) === 'texture' && look?.map;
      const ramp = createRampTexture(
        buildRamp(textured ? [1, 1, 1] : this.#flatColor(), options.ramp),
        options.ramp?.size ?? 256,
      );
      material = createCelMaterial(this.frame, {
        ramp,
        map: textured ? look.map : null,
        ...options.light,
        ...(look ? { look } : {}),
        ...(options.debugNormals ? { debugNormals: true } : {}),
        ...sceneMaterial,
      });
      this.#lightUniforms = material.uniforms as unknown as SceneLightUniforms;
      this.#styled = [material, ramp];
    }
    this.#sketch = sketch;
    return material;
  }

  /** The scene's light into the uniforms, and the stroke size for the renderer's pixels. */
  #beforeRender(renderer: WebGLRenderer, scene: Object3D, camera: Camera): void {
    this.#uploads.drawnBy(renderer);
    if (this.#sceneLight && this.#lightUniforms) {
      this.#sceneLight.read(scene, camera, this.#lightSpace, this.#lightUniforms);
    }
    const sketch = this.#sketch;
    if (sketch && this.sketchUniforms) {
      this.sketchUniforms.sketchFrequency.value = sketchParts().sketchFrequency(
        sketch.options,
        sketch.strokes.image.width,
        renderer.getPixelRatio(),
      );
    }
  }

  /** The outline made when the style wants one and has none, hidden when it wants none. */
  #updateOutline(): void {
    const wanted = this.#outlined(this.#sketch);
    const o = this.#options.outline;
    const mode = o?.mode ?? 'backface';
    if (wanted && mode !== 'none' && !this.outline) {
      const surface = this.surface;
      const weld = this.#welded();
      const edges = buildEdges(surface, weld);
      const geometry = this.cel.geometry;
      const outline = new OutlineMesh(surface, weld, edges, this.frame, geometry.boundingSphere!, {
        ...o,
        mode,
        doubleSided: this.look?.doubleSided ?? false,
        ...(o?.colorFrom === 'ramp' ? { color: this.#rampLineColor() } : {}),
      });
      // It reads the frames too, drawn with the surface or alone (sketch's CPU cut hides it).
      const draw = outline.onBeforeRender;
      outline.onBeforeRender = (renderer, scene, camera) => {
        this.#uploads.drawnBy(renderer);
        draw(renderer, scene, camera);
      };
      // Its quad's corners are not the surface: bound it by the surface for culling and boxes.
      geometry.computeBoundingBox();
      outline.geometry.boundingBox = geometry.boundingBox!.clone();
      this.outline = outline;
      this.add(outline);
      this.#owned.push(outline.geometry, outline.material);
    } else if (this.outline && o?.colorFrom === 'ramp') {
      this.outline.color.copy(this.#rampLineColor());
    }
    if (this.outline) this.outline.visible = wanted;
  }

  /** The line colour `colorFrom: 'ramp'` gives: the darkest tone of the surface's ramp. */
  #rampLineColor(): Color {
    const o = this.#options.outline;
    return new Color().setRGB(
      ...darkestTone(this.#flatColor(), this.#options.ramp, o?.rampFactor ?? 0.5),
      SRGBColorSpace,
    );
  }

  /** `sketch` or `cel`, as last built. */
  get style(): 'cel' | 'sketch' {
    return this.#sketch ? 'sketch' : 'cel';
  }

  /**
   * Rebuilds the surface's materials for another style or look (see {@link MD3Object.setStyle}),
   * keeping its frame texture, geometry and outline; the old materials are disposed.
   */
  setStyle(options: MD3StyleOptions, sketch?: SurfaceSketch): void {
    this.#options = { ...this.#options, ...options };
    for (const o of this.#styled) o.dispose();
    if (this.#sketchCPU) {
      this.#sketchCPU.removeFromParent();
      this.#sketchCPU.dispose();
      this.#sketchCPU = undefined;
    }
    this.cel.material = this.#material(this.#options, sketch, this.cel.geometry);
    this.cel.visible = true;
    if (options.scene) {
      this.cel.castShadow = options.scene.castShadow ?? SCENE_DEFAULTS.castShadow;
      this.cel.receiveShadow = options.scene.receiveShadow ?? SCENE_DEFAULTS.receiveShadow;
    }
    this.#sketchMethod = 'gpu';
    if (sketch) this.sketchMethod = sketch.options.method;
    this.#updateOutline();
  }

  /** Sketch mode: `cpu` draws the exactly cut mesh, `gpu` picks buckets per pixel. */
  get sketchMethod(): SketchMethod | undefined {
    return this.#sketch ? this.#sketchMethod : undefined;
  }

  set sketchMethod(method: SketchMethod | undefined) {
    const sketch = this.#sketch;
    if (!sketch || method === undefined) return;
    if (method === 'cpu' && !this.#sketchCPU && this.surface.indices.length > 0) {
      const scene = this.#options.scene;
      const cpu = new (sketchParts().SketchCPUMesh)(
        this.#shaded,
        this.#welded(),
        this.frame,
        this.sketchUniforms!,
        sketch.options,
        this.#lightSpace,
        this.cel.geometry.boundingSphere!,
        scene,
      );
      if (!this.cel.geometry.boundingBox) this.cel.geometry.computeBoundingBox();
      cpu.geometry.boundingBox = this.cel.geometry.boundingBox!.clone();
      cpu.castShadow = this.cel.castShadow;
      cpu.receiveShadow = this.cel.receiveShadow;
      // The scene's light is read before the cut (the GPU mesh, hidden, reads none).
      const cut = cpu.onBeforeRender.bind(cpu);
      cpu.onBeforeRender = (renderer: WebGLRenderer, scene: Object3D, camera: Camera) => {
        this.#beforeRender(renderer, scene, camera);
        cut(renderer, scene, camera);
      };
      this.#sketchCPU = cpu;
      this.add(cpu);
    }
    this.#sketchMethod = method;
    this.cel.visible = method === 'gpu';
    if (this.#sketchCPU) this.#sketchCPU.visible = method === 'cpu';
  }

  /** The CPU-cut sketch mesh, once the CPU method has been chosen. */
  get sketchCPU(): SketchCPUMesh | undefined {
    return this.#sketchCPU;
  }

  /**
   * Shows frame `a` blended towards `b` by `t`: three uniforms, and each frame's texels sent
   * with the next draw the first time it is shown ({@link FrameUploads}).
   */
  setFrames(a: number, b: number, t: number): void {
    this.#uploads.need(a);
    this.#uploads.need(b);
    this.frame.md3FrameA.value = a;
    this.frame.md3FrameB.value = b;
    this.frame.md3Lerp.value = t;
  }

  override dispose(): void {
    for (const o of this.#owned) o.dispose();
    for (const o of this.#styled) o.dispose();
    this.#sketchCPU?.dispose();
  }
}

/** Per vertex, the vertex whose normal shades it in sketch mode: its welded representative. */
function representativeAttribute(weld: Weld): BufferAttribute {
  const rep = new Int32Array(weld.remap.length);
  for (let v = 0; v < rep.length; v++) rep[v] = weld.representative[weld.remap[v]];
  const attribute = new BufferAttribute(rep, 1);
  attribute.gpuType = IntType;
  return attribute;
}

/**
 * The largest distance from the origin of any vertex in any frame. From the records: the int16
 * length times 1/64 (a power of two, so exactly the floats' length). The largest squared length
 * is found first and one square root taken: Math.hypot for each vertex took 4 ms a player here
 * (every frame of three parts); an int16 square sum is exact in a double.
 */
function frameRadius(surface: MD3Surface, records: Int16Array | undefined): number {
  let most = 0;
  if (records === undefined) {
    const p = surface.positions;
    for (let i = 0; i < p.length; i += 3) {
      const r = p[i] * p[i] + p[i + 1] * p[i + 1] + p[i + 2] * p[i + 2];
      if (r > most) most = r;
    }
    return Math.sqrt(most);
  }
  for (let i = 0; i < records.length; i += 4) {
    const x = records[i];
    const y = records[i + 1];
    const z = records[i + 2];
    const r = x * x + y * y + z * z;
    if (r > most) most = r;
  }
  return Math.sqrt(most) * MD3_XYZ_SCALE;
}

/**
 * Geometry of a GPU-animated surface: the index in three.js winding and the uv (v = 1 - t); positions are
 * fetched from the frame texture by gl_VertexID. A frame-0 position attribute is kept for
 * three.js (draw counts, raycasting), and the bounding sphere covers every frame.
 */
function surfaceGeometry(surface: MD3Surface): BufferGeometry {
  const geometry = new BufferGeometry();
  // A parsed surface's file records give frame 0 and the radius; its floats stay undecoded.
  const records = fileRecords(surface);
  const first =
    records === undefined
      ? surface.positions.subarray(0, surface.numVerts * 3)
      : decodePositions(records.subarray(0, surface.numVerts * 4));
  geometry.setAttribute('position', new BufferAttribute(positionsToYUp(first), 3));
  geometry.setAttribute('uv', new BufferAttribute(stToUV(surface.st), 2));
  geometry.setIndex(new BufferAttribute(indicesToCCW(surface.indices), 1));
  geometry.boundingSphere = new Sphere(new Vector3(), frameRadius(surface, records));
  geometry.name = surface.name;
  return geometry;
}
