import { Color, type DataArrayTexture, type DataTexture, ShaderMaterial, Vector3 } from 'three';
import fragmentShader from '../../shaders/sketch.frag?raw';
import gpuVertexShader from '../../shaders/sketch.vert?raw';
import cpuVertexShader from '../../shaders/sketch-cpu.vert?raw';
import { defaultThresholds, MAX_BUCKETS } from '../toon/buckets.js';
import type { CelMaterialOptions, FrameUniforms } from './cel-material.js';
import { applySceneOptions, type SceneOptions, sceneUniforms } from './scene-link.js';
import { resolveIncludes } from './shader-chunks.js';

/** `cpu`: the founding report's exact subdivision; `gpu`: the bucket picked per pixel. */
export type SketchMethod = 'cpu' | 'gpu';
/** Stroke texture coordinates: the model's uvs, the viewport (Lake et al.), or model space. */
export type SketchMapping = 'uv' | 'screen' | 'object';

export interface SketchOptions {
  /** Number of stroke textures, 2..8; bucket 0 is the darkest. */
  buckets?: number;
  /** `buckets - 1` ascending values of s = dot(N, L); default `j / buckets`. */
  thresholds?: readonly number[];
  method?: SketchMethod;
  mapping?: SketchMapping;
  /** Stroke size: 2 draws strokes twice as large. */
  scale?: number;
  /**
   * Width, in units of s, of a band around each boundary across which neighbouring tones
   * blend (tonal-art-map style, no popping in animation); 0: hard boundaries as the report.
   */
  blend?: number;
  /** Stroke textures, one layer per bucket (see createSketchTexture); default: generated. */
  strokes?: DataArrayTexture;
  /** Draw each bucket in a flat colour of its own instead of strokes (checks, tuning). */
  debugBuckets?: boolean;
}

export const SKETCH_DEFAULTS = Object.freeze({
  buckets: 4,
  method: 'cpu' as SketchMethod,
  mapping: 'screen' as SketchMapping,
  scale: 1,
  blend: 0,
  debugBuckets: false,
});

/**
 * Stroke density at scale 1: four tiles per uv unit (an MD3 skin is one atlas for the whole
 * part), one texel per CSS pixel in screen mapping, one tile per 32 game units (about half a
 * player's height) in object mapping.
 */
const UV_REPEATS = 4;
const OBJECT_TILE = 32;

/** The options with their defaults, validated. */
export function resolveSketchOptions(options: SketchOptions = {}) {
  const buckets =
    options.buckets ??
    (options.thresholds ? options.thresholds.length + 1 : SKETCH_DEFAULTS.buckets);
  if (!Number.isInteger(buckets) || buckets < 2 || buckets > MAX_BUCKETS) {
    throw new Error(
      `md3-toon sketch: buckets must be an integer in 2..${MAX_BUCKETS}, got ${buckets}`,
    );
  }
  const thresholds = options.thresholds ? [...options.thresholds] : defaultThresholds(buckets);
  if (thresholds.length !== buckets - 1) {
    throw new Error(
      `md3-toon sketch: ${buckets} buckets need ${buckets - 1} thresholds, got ${thresholds.length}`,
    );
  }
  for (let i = 0; i < thresholds.length; i++) {
    if (!Number.isFinite(thresholds[i]) || (i > 0 && thresholds[i] <= thresholds[i - 1])) {
      throw new Error(
        `md3-toon sketch: thresholds must be finite and strictly ascending, got ${thresholds.join(', ')}`,
      );
    }
  }
  const scale = options.scale ?? SKETCH_DEFAULTS.scale;
  if (!(scale > 0) || !Number.isFinite(scale)) {
    throw new Error(`md3-toon sketch: scale must be a positive number, got ${scale}`);
  }
  const blend = options.blend ?? SKETCH_DEFAULTS.blend;
  if (!(blend >= 0) || !Number.isFinite(blend)) {
    throw new Error(`md3-toon sketch: blend must be a number >= 0, got ${blend}`);
  }
  return {
    buckets,
    thresholds,
    method: options.method ?? SKETCH_DEFAULTS.method,
    mapping: options.mapping ?? SKETCH_DEFAULTS.mapping,
    scale,
    blend,
    debugBuckets: options.debugBuckets ?? SKETCH_DEFAULTS.debugBuckets,
  };
}

export type ResolvedSketchOptions = ReturnType<typeof resolveSketchOptions>;

/** Uniforms the sketch materials of one surface share (the CPU variant has one per bucket). */
export interface SketchUniforms {
  sketchStrokes: { value: DataArrayTexture };
  sketchBuckets: { value: number };
  sketchThresholds: { value: number[] };
  sketchFrequency: { value: number };
  sketchBlend: { value: number };
  lightDirection: { value: Vector3 };
  /** The scene light's colour times intensity (white by default): multiplies the strokes. */
  lightColor: { value: Color };
}

export function createSketchUniforms(
  strokes: DataArrayTexture,
  sketch: ResolvedSketchOptions,
  lightDirection: Vector3 = new Vector3(0.4, 0.8, 0.6),
): SketchUniforms {
  const thresholds = new Array<number>(MAX_BUCKETS - 1).fill(Number.POSITIVE_INFINITY);
  sketch.thresholds.forEach((t: number, i: number) => {
    thresholds[i] = t;
  });
  return {
    sketchStrokes: { value: strokes },
    sketchBuckets: { value: sketch.buckets },
    sketchThresholds: { value: thresholds },
    sketchFrequency: { value: sketchFrequency(sketch, strokes.image.width, 1) },
    sketchBlend: { value: sketch.blend },
    lightDirection: { value: lightDirection.clone().normalize() },
    lightColor: { value: new Color(1, 1, 1) },
  };
}

/** Texture coordinates per mapping unit (per device pixel for screen mapping). */
export function sketchFrequency(
  sketch: Pick<ResolvedSketchOptions, 'mapping' | 'scale'>,
  textureSize: number,
  pixelRatio: number,
): number {
  switch (sketch.mapping) {
    case 'screen':
      return 1 / (textureSize * sketch.scale * pixelRatio);
    case 'object':
      return 1 / (OBJECT_TILE * sketch.scale);
    default:
      return UV_REPEATS / sketch.scale;
  }
}

export interface SketchMaterialOptions {
  sketch: ResolvedSketchOptions;
  lightSpace?: CelMaterialOptions['lightSpace'];
  /** CPU variant: the cut mesh's vertex texture, and the bucket this material draws. */
  cpu?: { vertices: DataTexture; bucket: number };
  /** The user's scene: fog, tone mapping, receiving shadows (see SceneOptions). */
  scene?: Pick<SceneOptions, 'fog' | 'toneMapped' | 'receiveShadow'>;
}

/**
 * A sketch material: the GPU variant animates the surface from its frame texture like the cel
 * material; the CPU variant draws one bucket of the cut mesh.
 */
export function createSketchMaterial(
  frame: FrameUniforms,
  uniforms: SketchUniforms,
  options: SketchMaterialOptions,
): ShaderMaterial {
  const defines: Record<string, string> = {};
  if (options.lightSpace === 'view') defines.LIGHT_VIEW = '';
  if (options.sketch.mapping === 'screen') defines.SKETCH_MAP_SCREEN = '';
  if (options.sketch.mapping === 'object') defines.SKETCH_MAP_OBJECT = '';
  if (options.sketch.blend > 0) defines.SKETCH_BLEND = '';
  if (options.sketch.debugBuckets) defines.SKETCH_DEBUG_BUCKETS = '';
  const cpu = options.cpu;
  if (cpu) defines.SKETCH_CPU = '';
  const material = new ShaderMaterial({
    name: cpu ? `md3-toon sketch (cpu, bucket ${cpu.bucket})` : 'md3-toon sketch (gpu)',
    defines,
    uniforms: cpu
      ? {
          ...sceneUniforms(options.scene),
          ...uniforms,
          sketchVertices: { value: cpu.vertices },
          sketchBucket: { value: cpu.bucket },
        }
      : { ...sceneUniforms(options.scene), ...frame, ...uniforms },
    vertexShader: resolveIncludes(cpu ? cpuVertexShader : gpuVertexShader),
    fragmentShader: resolveIncludes(fragmentShader),
  });
  applySceneOptions(material, options.scene);
  return material;
}
