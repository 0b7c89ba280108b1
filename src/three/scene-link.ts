/**
 * How an MD3 object takes part in the user's own three.js scene: the light of one of its
 * DirectionalLights, its fog, the renderer's tone mapping, and its shadows. Every option is off
 * by default, and a default object draws exactly as it does outside any scene.
 */
import {
  type Camera,
  type Color,
  type DirectionalLight,
  type Object3D,
  type ShaderMaterial,
  UniformsLib,
  UniformsUtils,
  Vector3,
} from 'three';

/** The options of {@link SceneOptions}, as MD3ObjectOptions' `scene`. */
export interface SceneOptions {
  /**
   * Where the light comes from. `own`: the object's `light.lightDirection`, white. `scene`: the
   * first DirectionalLight found in the scene being drawn; or the DirectionalLight given. A
   * scene light's direction is read before each draw (its world position minus its target's,
   * in the material's light space), and its colour times its intensity multiplies every tone
   * (linear, before tone mapping: white at intensity 1 changes nothing). Without a
   * DirectionalLight in the scene, the object's own light is used.
   */
  light?: 'own' | 'scene' | DirectionalLight;
  /** Draw through the scene's `fog` (three.js Fog or FogExp2), as three.js materials do. */
  fog?: boolean;
  /** Apply the renderer's `toneMapping` (the output colour space always applies). */
  toneMapped?: boolean;
  /**
   * Cast shadows (sets `castShadow` on the surfaces; the outline never casts one). The shadow
   * has the animated shape whether this is set here or by the user on each surface's mesh.
   */
  castShadow?: boolean;
  /**
   * Receive the scene's shadows (`receiveShadow` on the surfaces, and materials built with the
   * shadow map chunks): a fragment in a shadow is drawn in the darkest tone (bucket 0 in
   * sketch style).
   */
  receiveShadow?: boolean;
}

export const SCENE_DEFAULTS: Readonly<Required<SceneOptions>> = Object.freeze({
  light: 'own',
  fog: false,
  toneMapped: false,
  castShadow: false,
  receiveShadow: false,
});

/** The uniforms every toon material has for the scene's light. */
export interface SceneLightUniforms {
  lightDirection: { value: Vector3 };
  lightColor: { value: Color };
}

/**
 * The defines and uniforms a toon material needs for `options`: fog uniforms, the lights'
 * uniforms (shadow maps) when receiving shadows. Merged into the material's own.
 */
export function sceneUniforms(options: SceneOptions = {}): Record<string, { value: unknown }> {
  const libs = [];
  if (options.fog) libs.push(UniformsLib.fog);
  if (options.receiveShadow) libs.push(UniformsLib.lights);
  return libs.length ? UniformsUtils.merge(libs) : {};
}

/** Sets the material's scene flags (fog, tone mapping, lights); call once, after creating it. */
export function applySceneOptions(material: ShaderMaterial, options: SceneOptions = {}): void {
  material.fog = options.fog ?? SCENE_DEFAULTS.fog;
  material.toneMapped = options.toneMapped ?? SCENE_DEFAULTS.toneMapped;
  if (options.receiveShadow) {
    material.lights = true;
    material.defines.MD3_RECEIVE_SHADOW = '';
  }
}

/** The first DirectionalLight under `root`, depth first as `traverse` visits. */
export function findDirectionalLight(root: Object3D): DirectionalLight | undefined {
  let found: DirectionalLight | undefined;
  root.traverse((o) => {
    // three.js's own flag, not instanceof: a cel app that never makes a light bundles none.
    if (!found && (o as Partial<DirectionalLight>).isDirectionalLight === true) {
      found = o as DirectionalLight;
    }
  });
  return found;
}

function rootOf(object: Object3D): Object3D {
  let o = object;
  while (o.parent) o = o.parent;
  return o;
}

const _from = new Vector3();
const _to = new Vector3();

/**
 * Reads a scene's DirectionalLight into a material's light uniforms before each draw. With
 * `scene`, the light found is kept until it leaves the scene drawn, then looked for again.
 */
export class SceneLight {
  readonly which: 'scene' | DirectionalLight;
  #found: DirectionalLight | undefined;

  constructor(which: 'scene' | DirectionalLight) {
    this.which = which;
  }

  /** The light that `scene` gives, if any. */
  lightOf(scene: Object3D): DirectionalLight | undefined {
    if (this.which !== 'scene') return this.which;
    if (!this.#found || rootOf(this.#found) !== scene) this.#found = findDirectionalLight(scene);
    return this.#found;
  }

  /**
   * Writes the light's direction (towards it, unit length, in world space or, for `view`, in
   * `camera`'s view space) and colour times intensity into `uniforms`.
   *
   * @returns whether the scene had a light (the uniforms are left alone when it has none).
   */
  read(
    scene: Object3D,
    camera: Camera,
    space: 'world' | 'view',
    uniforms: SceneLightUniforms,
  ): boolean {
    const light = this.lightOf(scene);
    if (!light) return false;
    _from.setFromMatrixPosition(light.matrixWorld);
    _to.setFromMatrixPosition(light.target.matrixWorld);
    const direction = _from.sub(_to);
    if (direction.lengthSq() === 0) return false;
    if (space === 'view') direction.transformDirection(camera.matrixWorldInverse);
    else direction.normalize();
    // Set only on a change: the CPU sketch cut is redone when the direction changes.
    if (!uniforms.lightDirection.value.equals(direction))
      uniforms.lightDirection.value.copy(direction);
    uniforms.lightColor.value.copy(light.color).multiplyScalar(light.intensity);
    return true;
  }
}
