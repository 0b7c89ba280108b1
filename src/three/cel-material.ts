import {
  AdditiveBlending,
  type Blending,
  type BlendingDstFactor,
  type BlendingSrcFactor,
  Color,
  CustomBlending,
  type DataTexture,
  DoubleSide,
  DstAlphaFactor,
  DstColorFactor,
  MultiplyBlending,
  NormalBlending,
  OneFactor,
  OneMinusDstAlphaFactor,
  OneMinusDstColorFactor,
  OneMinusSrcAlphaFactor,
  OneMinusSrcColorFactor,
  ShaderMaterial,
  SrcAlphaFactor,
  SrcColorFactor,
  type Texture,
  Vector3,
  ZeroFactor,
} from 'three';
import fragmentShader from '../../shaders/cel.frag?raw';
import vertexShader from '../../shaders/cel.vert?raw';
import { applySceneOptions, type SceneOptions, sceneUniforms } from './scene-link.js';
import { resolveIncludes } from './shader-chunks.js';

/** Uniforms every material of one surface shares: updating them once animates them all. */
export interface FrameUniforms {
  md3Frames: { value: DataTexture };
  md3NumVerts: { value: number };
  md3FrameA: { value: number };
  md3FrameB: { value: number };
  md3Lerp: { value: number };
}

export function createFrameUniforms(frames: DataTexture, numVerts: number): FrameUniforms {
  return {
    md3Frames: { value: frames },
    md3NumVerts: { value: numVerts },
    md3FrameA: { value: 0 },
    md3FrameB: { value: 0 },
    md3Lerp: { value: 0 },
  };
}

export interface CelMaterialOptions {
  /** The 1D ramp (see createRampTexture), sampled without filtering. */
  ramp: DataTexture;
  /** Multiply the ramp by this texture ("texture x tone"); without it, the flat colour. */
  map?: Texture | null;
  /** Towards the light. */
  lightDirection?: Vector3;
  /** `world`: fixed in the scene; `view`: follows the camera. */
  lightSpace?: 'world' | 'view';
  /** Compute dot(N, L) per fragment instead of per vertex (the report's way). */
  perFragment?: boolean;
  /** Draw the (per-fragment) normal as a colour: n * 0.5 + 0.5, a debug view. */
  debugNormals?: boolean;
  /** The surface's shader: alpha test, blending, two-sidedness (see SurfaceLook). */
  look?: {
    map?: Texture | null;
    transparency?: 'opaque' | 'alphaTest' | 'blend';
    alphaFunc?: 'GT0' | 'LT128' | 'GE128';
    blendFunc?: readonly [string, string];
    doubleSided?: boolean;
  };
  /** The user's scene: fog, tone mapping, receiving shadows (the light is read by the object). */
  scene?: Pick<SceneOptions, 'fog' | 'toneMapped' | 'receiveShadow'>;
}

const GL_FACTORS: Record<string, BlendingSrcFactor | BlendingDstFactor> = {
  GL_ONE: OneFactor,
  GL_ZERO: ZeroFactor,
  GL_SRC_COLOR: SrcColorFactor,
  GL_ONE_MINUS_SRC_COLOR: OneMinusSrcColorFactor,
  GL_DST_COLOR: DstColorFactor,
  GL_ONE_MINUS_DST_COLOR: OneMinusDstColorFactor,
  GL_SRC_ALPHA: SrcAlphaFactor,
  GL_ONE_MINUS_SRC_ALPHA: OneMinusSrcAlphaFactor,
  GL_DST_ALPHA: DstAlphaFactor,
  GL_ONE_MINUS_DST_ALPHA: OneMinusDstAlphaFactor,
};

/** alphaFunc as the engine tests it: the fragment is kept when the test passes. */
const ALPHA_FUNC = { GT0: 0, LT128: 1, GE128: 2 } as const;
/** The `alphaFunc` uniform of a surface without an alpha test. */
const NO_ALPHA_TEST = -1;

/** three.js blending for a shader's blendFunc (GL factor names). */
function blendingOf(material: ShaderMaterial, func: readonly [string, string]): void {
  const [src, dst] = func.map((f) => f.toUpperCase());
  let blending: Blending = CustomBlending;
  if (src === 'GL_ONE' && dst === 'GL_ONE') blending = AdditiveBlending;
  else if (src === 'GL_SRC_ALPHA' && dst === 'GL_ONE_MINUS_SRC_ALPHA') blending = NormalBlending;
  else if (src === 'GL_DST_COLOR' && dst === 'GL_ZERO') blending = MultiplyBlending;
  material.blending = blending;
  if (blending === CustomBlending) {
    material.blendSrc = (GL_FACTORS[src] as BlendingSrcFactor) ?? OneFactor;
    material.blendDst = (GL_FACTORS[dst] as BlendingDstFactor) ?? ZeroFactor;
  }
  // MultiplyBlending in three.js expects premultiplied alpha; the engine's filter does not.
  if (blending === MultiplyBlending) material.premultipliedAlpha = true;
}

export const CEL_DEFAULTS = Object.freeze({
  lightSpace: 'world' as const,
  perFragment: false,
});

/**
 * The founding report's cel shading on the GPU-animated surface: ramp coordinate
 * dot(N, L) per vertex, hard tone edges from nearest sampling.
 */
export function createCelMaterial(
  frame: FrameUniforms,
  options: CelMaterialOptions,
): ShaderMaterial {
  const lightSpace = options.lightSpace ?? CEL_DEFAULTS.lightSpace;
  const defines: Record<string, string> = {};
  if (options.map) defines.USE_TEXTURE = '';
  if (lightSpace === 'view') defines.LIGHT_VIEW = '';
  if (options.perFragment ?? CEL_DEFAULTS.perFragment) defines.SHADE_PER_FRAGMENT = '';
  if (options.debugNormals) {
    defines.SHADE_PER_FRAGMENT = '';
    defines.DEBUG_NORMALS = '';
  }
  const look = options.look;
  const alphaMap = look?.map ?? null;
  const alphaTested = look?.transparency === 'alphaTest' && alphaMap;
  const blended = look?.transparency === 'blend' && alphaMap;
  // The alpha test is a uniform, not a define: alpha-tested and opaque surfaces share one
  // program (a player's hair is the one alpha-tested surface: a program of its own cost a
  // ~65 ms compile of the first frame's ~200 on SwiftShader).
  if (blended) defines.ALPHA_FROM_MAP = '';
  const material = new ShaderMaterial({
    name: 'md3-toon cel',
    defines,
    uniforms: {
      ...sceneUniforms(options.scene),
      ...frame,
      ramp: { value: options.ramp },
      map: { value: options.map ?? null },
      // Only where the alpha is read: a texture bound is a texture uploaded (and its mipmaps
      // made), which a flat-coloured opaque surface never samples.
      alphaMap: { value: alphaTested || blended ? alphaMap : null },
      alphaFunc: { value: alphaTested ? ALPHA_FUNC[look?.alphaFunc ?? 'GE128'] : NO_ALPHA_TEST },
      lightDirection: {
        value: (options.lightDirection ?? new Vector3(0.4, 0.8, 0.6)).clone().normalize(),
      },
      lightColor: { value: new Color(1, 1, 1) },
    },
    vertexShader: resolveIncludes(vertexShader),
    fragmentShader: resolveIncludes(fragmentShader),
  });
  applySceneOptions(material, options.scene);
  if (look?.doubleSided) material.side = DoubleSide;
  if (blended) {
    material.transparent = true;
    material.depthWrite = false;
    blendingOf(material, look.blendFunc ?? ['GL_SRC_ALPHA', 'GL_ONE_MINUS_SRC_ALPHA']);
  }
  return material;
}
