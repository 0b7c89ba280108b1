import {
  BufferAttribute,
  BufferGeometry,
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
} from 'three';
import { indicesToCCW, positionsToYUp, stToUV, tagMatrixYUp } from '../formats/md3/coords.js';
import { encodeNormal } from '../formats/md3/normals.js';
import type { MD3Model, MD3Surface } from '../formats/md3/types.js';
import { buildEdges } from '../geometry/edges.js';
import { computeNormals } from '../geometry/normals.js';
import { lerpTag, type TagOrientation } from '../geometry/tags.js';
import { type Weld, weldSurface } from '../geometry/weld.js';
import { buildRamp, darkestTone, type RampOptions, type RGB } from '../toon/ramp.js';
import {
  type CelMaterialOptions,
  createCelMaterial,
  createFrameUniforms,
  type FrameUniforms,
} from './cel-material.js';
import { createFrameTexture, packFrames } from './frame-texture.js';
import { type DepthBounds, OutlineMesh, type OutlineMode, type OutlineOptions } from './outline.js';
import { createRampTexture } from './ramp-texture.js';
import { SketchCPUMesh } from './sketch-cpu.js';
import {
  createSketchMaterial,
  createSketchUniforms,
  type ResolvedSketchOptions,
  resolveSketchOptions,
  type SketchMethod,
  type SketchOptions,
  type SketchUniforms,
  sketchFrequency,
} from './sketch-material.js';
import { createDefaultSketchTexture } from './sketch-texture.js';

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
interface SurfaceSketch {
  options: ResolvedSketchOptions;
  strokes: DataArrayTexture;
}

/**
 * One surface: its GPU-animated mesh (cel or sketch material), in sketch mode the CPU-cut mesh
 * too, and the outline, animated together by shared uniforms.
 */
export class MD3SurfaceObject extends Object3D {
  readonly surface: MD3Surface;
  readonly frame: FrameUniforms;
  /** The surface animated on the GPU: cel-shaded, or sketched per pixel. */
  readonly cel: Mesh<BufferGeometry, ShaderMaterial>;
  readonly outline: OutlineMesh | undefined;
  /** What the surface is drawn with (texture, colour, shader), as options.look gave it. */
  readonly look: SurfaceLook | undefined;
  /** Sketch mode: the uniforms of its materials (thresholds, light, stroke texture). */
  readonly sketchUniforms: SketchUniforms | undefined;
  readonly #owned: { dispose(): void }[] = [];
  readonly #sketch: SurfaceSketch | undefined;
  #sketchCPU: SketchCPUMesh | undefined;
  #sketchMethod: SketchMethod = 'gpu';
  #weld: Weld | undefined;
  #shaded: MD3Surface;
  #lightSpace: 'world' | 'view';

  constructor(surface: MD3Surface, options: MD3ObjectOptions, sketch?: SurfaceSketch) {
    super();
    this.name = surface.name;
    this.surface = surface;
    this.#sketch = sketch;
    this.#lightSpace = options.light?.lightSpace ?? 'world';
    this.look = options.look?.(surface);
    // The surface's flat colour: the texture's average, or a clear one when it has none.
    const flatColor =
      this.look?.color ?? options.fallbackColor ?? MD3_OBJECT_DEFAULTS.fallbackColor;
    const computed = (options.normals ?? MD3_OBJECT_DEFAULTS.normals) === 'computed';
    const mode = options.outline?.mode ?? 'backface';
    const blended = this.look?.transparency === 'blend' && !sketch;
    const outlined = mode !== 'none' && surface.indices.length > 0 && !blended;
    // Welding is needed for computed normals, the outline's edge list and the sketch's cut.
    const weld = computed || outlined || sketch ? weldSurface(surface) : undefined;
    this.#weld = weld;
    this.#shaded = computed && weld ? withComputedNormals(surface, weld) : surface;
    const packed = packFrames(this.#shaded);
    const frames = createFrameTexture(packed);
    this.frame = createFrameUniforms(frames, surface.numVerts);
    const geometry = surfaceGeometry(surface);
    this.#owned.push(frames, geometry);
    let material: ShaderMaterial;
    if (sketch && weld) {
      this.sketchUniforms = createSketchUniforms(
        sketch.strokes,
        sketch.options,
        options.light?.lightDirection,
      );
      geometry.setAttribute('md3Rep', representativeAttribute(weld));
      material = createSketchMaterial(this.frame, this.sketchUniforms, {
        sketch: sketch.options,
        lightSpace: this.#lightSpace,
      });
    } else {
      const look = this.look;
      const textured =
        (options.colorMode ?? MD3_OBJECT_DEFAULTS.colorMode) === 'texture' && look?.map;
      const ramp = createRampTexture(
        buildRamp(textured ? [1, 1, 1] : flatColor, options.ramp),
        options.ramp?.size ?? 256,
      );
      material = createCelMaterial(this.frame, {
        ramp,
        map: textured ? look.map : null,
        ...options.light,
        ...(look ? { look } : {}),
        ...(options.debugNormals ? { debugNormals: true } : {}),
      });
      this.#owned.push(ramp);
    }
    this.cel = new Mesh(geometry, material);
    this.cel.name = surface.name;
    this.add(this.cel);
    this.#owned.push(material);
    if (sketch) {
      const uniforms = this.sketchUniforms!;
      const size = sketch.strokes.image.width;
      this.cel.onBeforeRender = (renderer) => {
        uniforms.sketchFrequency.value = sketchFrequency(
          sketch.options,
          size,
          renderer.getPixelRatio(),
        );
      };
      this.sketchMethod = sketch.options.method;
    }

    if (outlined && weld) {
      const edges = buildEdges(surface, weld);
      const o = options.outline;
      const outline = new OutlineMesh(surface, weld, edges, this.frame, geometry.boundingSphere!, {
        ...o,
        mode,
        doubleSided: this.look?.doubleSided ?? false,
        ...(o?.colorFrom === 'ramp'
          ? {
              color: new Color().setRGB(
                ...darkestTone(flatColor, options.ramp, o.rampFactor ?? 0.5),
                SRGBColorSpace,
              ),
            }
          : {}),
      });
      // Its quad's corners are not the surface: bound it by the surface for culling and boxes.
      geometry.computeBoundingBox();
      outline.geometry.boundingBox = geometry.boundingBox!.clone();
      this.outline = outline;
      this.add(outline);
      this.#owned.push(outline.geometry, outline.material);
    }
  }

  /** Sketch mode: `cpu` draws the exactly cut mesh, `gpu` picks buckets per pixel. */
  get sketchMethod(): SketchMethod | undefined {
    return this.#sketch ? this.#sketchMethod : undefined;
  }

  set sketchMethod(method: SketchMethod | undefined) {
    const sketch = this.#sketch;
    if (!sketch || !this.#weld || method === undefined) return;
    if (method === 'cpu' && !this.#sketchCPU && this.surface.indices.length > 0) {
      this.#sketchCPU = new SketchCPUMesh(
        this.#shaded,
        this.#weld,
        this.frame,
        this.sketchUniforms!,
        sketch.options,
        this.#lightSpace,
        this.cel.geometry.boundingSphere!,
      );
      if (!this.cel.geometry.boundingBox) this.cel.geometry.computeBoundingBox();
      this.#sketchCPU.geometry.boundingBox = this.cel.geometry.boundingBox!.clone();
      this.add(this.#sketchCPU);
    }
    this.#sketchMethod = method;
    this.cel.visible = method === 'gpu';
    if (this.#sketchCPU) this.#sketchCPU.visible = method === 'cpu';
  }

  /** The CPU-cut sketch mesh, once the CPU method has been chosen. */
  get sketchCPU(): SketchCPUMesh | undefined {
    return this.#sketchCPU;
  }

  /** Shows frame `a` blended towards `b` by `t`: three uniforms, no buffer uploads. */
  setFrames(a: number, b: number, t: number): void {
    this.frame.md3FrameA.value = a;
    this.frame.md3FrameB.value = b;
    this.frame.md3Lerp.value = t;
  }

  override dispose(): void {
    for (const o of this.#owned) o.dispose();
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
 * Geometry of a GPU-animated surface: the index in three.js winding and the uv (v = 1 - t); positions are
 * fetched from the frame texture by gl_VertexID. A frame-0 position attribute is kept for
 * three.js (draw counts, raycasting), and the bounding sphere covers every frame.
 */
function surfaceGeometry(surface: MD3Surface): BufferGeometry {
  const geometry = new BufferGeometry();
  const n = surface.numVerts * 3;
  geometry.setAttribute(
    'position',
    new BufferAttribute(positionsToYUp(surface.positions.subarray(0, n)), 3),
  );
  geometry.setAttribute('uv', new BufferAttribute(stToUV(surface.st), 2));
  geometry.setIndex(new BufferAttribute(indicesToCCW(surface.indices), 1));
  let radius = 0;
  const p = surface.positions;
  for (let i = 0; i < p.length; i += 3)
    radius = Math.max(radius, Math.hypot(p[i], p[i + 1], p[i + 2]));
  geometry.boundingSphere = new Sphere(new Vector3(), radius);
  geometry.name = surface.name;
  return geometry;
}

/**
 * An MD3 model as an Object3D: one {@link MD3SurfaceObject} per surface and one Object3D per
 * tag (named after it) that follows the animation, for attaching other parts.
 */
export class MD3Object extends Object3D {
  readonly model: MD3Model;
  readonly surfaces: MD3SurfaceObject[];
  readonly tags: Map<string, Object3D> = new Map();
  /** One per tag of the file, in its order (names may repeat; `tags` keeps the first). */
  readonly #tagObjects: Object3D[] = [];
  readonly #tag: TagOrientation = { origin: new Float32Array(3), axis: new Float32Array(9) };
  readonly #matrix = new Float32Array(16);
  readonly #owned: { dispose(): void }[] = [];

  constructor(model: MD3Model, options: MD3ObjectOptions = {}) {
    super();
    this.name = model.name;
    this.model = model;
    let sketch: SurfaceSketch | undefined;
    if ((options.style ?? MD3_OBJECT_DEFAULTS.style) === 'sketch') {
      const resolved = resolveSketchOptions(options.sketch);
      let strokes = options.sketch?.strokes;
      if (!strokes) {
        strokes = createDefaultSketchTexture({ buckets: resolved.buckets });
        this.#owned.push(strokes);
      }
      if (strokes.image.depth < resolved.buckets) {
        throw new Error(
          `md3-toon sketch: ${resolved.buckets} buckets but ${strokes.image.depth} stroke textures`,
        );
      }
      sketch = { options: resolved, strokes };
    }
    this.surfaces = model.surfaces.map((s) => new MD3SurfaceObject(s, options, sketch));
    for (const s of this.surfaces) this.add(s);
    const radius = Math.max(0, ...this.surfaces.map((s) => s.cel.geometry.boundingSphere!.radius));
    this.setOutlineDepthBounds({ object: this, sphere: new Sphere(new Vector3(), radius) });
    model.tags.names.forEach((name) => {
      const tag = new Object3D();
      tag.name = name;
      tag.matrixAutoUpdate = false;
      // The first tag of a name wins, as the engine's lookup; every tag is still posed.
      if (!this.tags.has(name)) this.tags.set(name, tag);
      this.#tagObjects.push(tag);
      this.add(tag);
    });
    this.setFrame(0, 0, 0);
  }

  get numFrames(): number {
    return this.model.frames.length;
  }

  /** The bounds the outline's depth falloff runs over (default: this model's, every frame). */
  setOutlineDepthBounds(bounds: DepthBounds): void {
    for (const s of this.surfaces) if (s.outline) s.outline.depthBounds = bounds;
  }

  #frame = 0;

  /**
   * The frame as one number: `2.25` shows frame 2 blended a quarter of the way to frame 3.
   * A plain property, so three.js's AnimationMixer can drive it (track name `.frame`). After
   * `setFrame(a, b, t)` it reads `a + t`.
   */
  get frame(): number {
    return this.#frame;
  }

  set frame(value: number) {
    this.#frame = value;
    const a = Math.floor(value);
    this.setFrame(a, Math.min(a + 1, this.model.frames.length - 1), value - a);
  }

  /** Frame `a` blended towards `b` by `t` in [0, 1]; frames are clamped to the model's. */
  setFrame(a: number, b: number, t: number): void {
    const last = this.model.frames.length - 1;
    const fa = Math.min(Math.max(0, Math.floor(a)), last);
    const fb = Math.min(Math.max(0, Math.floor(b)), last);
    this.#frame = fa + t;
    for (const s of this.surfaces) s.setFrames(fa, fb, t);
    for (let i = 0; i < this.#tagObjects.length; i++) {
      const tag = this.#tagObjects[i];
      lerpTag(this.model.tags, i, fa, fb, t, this.#tag);
      tagMatrixYUp(this.#tag.origin, this.#tag.axis, 0, this.#matrix);
      tag.matrix.fromArray(this.#matrix);
      tag.matrixWorldNeedsUpdate = true;
    }
  }

  /** Sketch mode: switches every surface between the CPU cut and per-pixel buckets. */
  set sketchMethod(method: SketchMethod) {
    for (const s of this.surfaces) s.sketchMethod = method;
  }

  get sketchMethod(): SketchMethod | undefined {
    return this.surfaces[0]?.sketchMethod;
  }

  /** Disposes `resource` with this object (the textures a loader made for it, say). */
  own(resource: { dispose(): void }): void {
    this.#owned.push(resource);
  }

  override dispose(): void {
    for (const s of this.surfaces) s.dispose();
    for (const o of this.#owned) o.dispose();
  }
}
