import {
  BufferAttribute,
  BufferGeometry,
  Mesh,
  Object3D,
  type ShaderMaterial,
  Sphere,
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
import { buildRamp, type RampOptions, type RGB } from '../toon/ramp.js';
import {
  type CelMaterialOptions,
  createCelMaterial,
  createFrameUniforms,
  type FrameUniforms,
} from './cel-material.js';
import { createFrameTexture, packFrames } from './frame-texture.js';
import { createOutline, type OutlineMode, type OutlineOptions } from './outline.js';
import { createRampTexture } from './ramp-texture.js';

/** What a surface is coloured with: its texture's average colour, and the texture itself. */
export interface SurfaceLook {
  color: RGB;
  map?: Texture | null;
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
  outline?: (Omit<OutlineOptions, 'mode'> & { mode?: OutlineMode | 'none' }) | undefined;
  /**
   * `file`: the normals stored in the file; `computed`: area-weighted face normals of every
   * frame over welded vertices (the founding report's way; smooth across UV seams).
   */
  normals?: 'file' | 'computed';
}

export const MD3_OBJECT_DEFAULTS = Object.freeze({
  fallbackColor: [1, 0, 1] as RGB,
  colorMode: 'flat' as const,
  normals: 'file' as const,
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

/** One surface: its cel mesh and outline, animated together by shared uniforms. */
export class MD3SurfaceObject extends Object3D {
  readonly surface: MD3Surface;
  readonly frame: FrameUniforms;
  readonly cel: Mesh<BufferGeometry, ShaderMaterial>;
  readonly outline: Mesh | undefined;
  readonly #owned: { dispose(): void }[] = [];

  constructor(surface: MD3Surface, options: MD3ObjectOptions) {
    super();
    this.name = surface.name;
    this.surface = surface;
    const computed = (options.normals ?? MD3_OBJECT_DEFAULTS.normals) === 'computed';
    const mode = options.outline?.mode ?? 'backface';
    const outlined = mode !== 'none' && surface.indices.length > 0;
    // Welding is only needed for computed normals and the outline's edge list.
    const weld = computed || outlined ? weldSurface(surface) : undefined;
    const packed = packFrames(computed && weld ? withComputedNormals(surface, weld) : surface);
    const frames = createFrameTexture(packed);
    this.frame = createFrameUniforms(frames, surface.numVerts);
    const look = options.look?.(surface);
    const color = look?.color ?? options.fallbackColor ?? MD3_OBJECT_DEFAULTS.fallbackColor;
    const textured =
      (options.colorMode ?? MD3_OBJECT_DEFAULTS.colorMode) === 'texture' && look?.map;
    const ramp = createRampTexture(
      buildRamp(textured ? [1, 1, 1] : color, options.ramp),
      options.ramp?.size ?? 256,
    );
    const geometry = surfaceGeometry(surface);
    const material = createCelMaterial(this.frame, {
      ramp,
      map: textured ? look.map : null,
      ...options.light,
    });
    this.cel = new Mesh(geometry, material);
    this.cel.name = surface.name;
    this.add(this.cel);
    this.#owned.push(frames, ramp, geometry, material);

    if (outlined && weld) {
      const edges = buildEdges(surface, weld);
      const outline = createOutline(surface, weld, edges, this.frame, geometry.boundingSphere!, {
        ...options.outline,
        mode,
      });
      // Its quad's corners are not the surface: bound it by the surface for culling and boxes.
      geometry.computeBoundingBox();
      outline.geometry.boundingBox = geometry.boundingBox!.clone();
      this.outline = outline;
      this.add(outline);
      this.#owned.push(outline.geometry, outline.material);
    }
  }

  /** Shows frame `a` blended towards `b` by `t`: three uniforms, no buffer uploads. */
  setFrames(a: number, b: number, t: number): void {
    this.frame.md3FrameA.value = a;
    this.frame.md3FrameB.value = b;
    this.frame.md3Lerp.value = t;
  }

  override dispose(): void {
    for (const o of this.#owned) o.dispose();
  }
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

  constructor(model: MD3Model, options: MD3ObjectOptions = {}) {
    super();
    this.name = model.name;
    this.model = model;
    this.surfaces = model.surfaces.map((s) => new MD3SurfaceObject(s, options));
    for (const s of this.surfaces) this.add(s);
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

  #frame = 0;

  /**
   * The frame as one number: `2.25` shows frame 2 blended a quarter of the way to frame 3.
   * A plain property, so three.js's AnimationMixer can drive it (track name `.frame`).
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
    for (const s of this.surfaces) s.setFrames(fa, fb, t);
    for (let i = 0; i < this.#tagObjects.length; i++) {
      const tag = this.#tagObjects[i];
      lerpTag(this.model.tags, i, fa, fb, t, this.#tag);
      tagMatrixYUp(this.#tag.origin, this.#tag.axis, 0, this.#matrix);
      tag.matrix.fromArray(this.#matrix);
      tag.matrixWorldNeedsUpdate = true;
    }
  }

  override dispose(): void {
    for (const s of this.surfaces) s.dispose();
  }
}
