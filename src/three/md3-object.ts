import { type DataArrayTexture, Object3D, Sphere, Vector3 } from 'three';
import { tagMatrixYUp } from '../formats/md3/coords.js';
import type { MD3Model } from '../formats/md3/types.js';
import { lerpTag, type TagOrientation } from '../geometry/tags.js';
import {
  MD3_OBJECT_DEFAULTS,
  type MD3ObjectOptions,
  type MD3StyleOptions,
  MD3SurfaceObject,
  type SurfaceSketch,
} from './md3-surface.js';
import type { DepthBounds } from './outline.js';
import { sketchParts } from './sketch-link.js';
import type { SketchMethod } from './sketch-material.js';

export {
  MD3_OBJECT_DEFAULTS,
  type MD3ObjectOptions,
  type MD3OutlineOptions,
  type MD3StyleOptions,
  MD3SurfaceObject,
  type SurfaceLook,
} from './md3-surface.js';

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
  /** The generated stroke texture, when the sketch options gave none. */
  #strokes: DataArrayTexture | undefined;
  /** What {@link own} was given: disposed with the object. */
  readonly #owned: { dispose(): void }[] = [];
  #options: MD3ObjectOptions;

  constructor(model: MD3Model, options: MD3ObjectOptions = {}) {
    super();
    this.name = model.name;
    this.model = model;
    this.#options = options;
    const sketch = this.#sketchOf(options);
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

  /** The sketch options resolved and their stroke texture (generated when none is given). */
  #sketchOf(options: MD3ObjectOptions): SurfaceSketch | undefined {
    if ((options.style ?? MD3_OBJECT_DEFAULTS.style) !== 'sketch') return undefined;
    const { resolveSketchOptions, createDefaultSketchTexture } = sketchParts();
    const resolved = resolveSketchOptions(options.sketch);
    let strokes = options.sketch?.strokes;
    if (!strokes) {
      if (!this.#strokes || this.#strokes.image.depth < resolved.buckets) {
        this.#strokes?.dispose();
        this.#strokes = createDefaultSketchTexture({ buckets: resolved.buckets });
      }
      strokes = this.#strokes;
    }
    if (strokes.image.depth < resolved.buckets) {
      throw new Error(
        `md3-toon sketch: ${resolved.buckets} buckets but ${strokes.image.depth} stroke textures`,
      );
    }
    return { options: resolved, strokes };
  }

  /** `cel` or `sketch`, as last built. */
  get style(): 'cel' | 'sketch' {
    return this.#options.style ?? MD3_OBJECT_DEFAULTS.style;
  }

  /**
   * Switches to another style, and other material options, without reloading: each surface's
   * materials are rebuilt from what is loaded (frame textures, geometry and outlines are kept)
   * and the old ones disposed. Options not given keep their values; `normals`, `outline` and
   * `look` stay as built.
   *
   * @example
   * object.setStyle('sketch', { sketch: { buckets: 3, method: 'gpu' } });
   */
  setStyle(style: 'cel' | 'sketch', options: MD3StyleOptions = {}): void {
    const next: MD3ObjectOptions = { ...this.#options, ...options, style };
    const sketch = this.#sketchOf(next);
    this.#options = next;
    const { ramp, colorMode, light, debugNormals, scene } = next;
    const styleOptions: MD3StyleOptions = {
      ...(ramp ? { ramp } : {}),
      ...(colorMode ? { colorMode } : {}),
      ...(light ? { light } : {}),
      debugNormals: debugNormals ?? false,
      ...(next.sketch ? { sketch: next.sketch } : {}),
      ...(scene ? { scene } : {}),
    };
    for (const s of this.surfaces) s.setStyle(styleOptions, sketch);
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
    this.#strokes?.dispose();
    for (const o of this.#owned) o.dispose();
  }
}
