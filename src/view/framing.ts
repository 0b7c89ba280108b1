/**
 * Where the camera goes to frame a model: the view direction from a yaw and a pitch, and the
 * distance at which a box fits the picture with a margin. Pure maths over three.js vectors (no
 * scene, no renderer), shared by the page, the element and the CLI through {@link Stage.frame}.
 *
 * Angles: the model faces three.js +Z (see formats/md3/coords.ts). Yaw is the camera's bearing
 * around the up axis (+Y) in degrees: 0 in front of the model, 90 at its left side (+X: the
 * model is seen turned 90 degrees to its right), 180 behind it. Pitch is the camera's height
 * above the horizon in degrees.
 */
import { type Box3, Vector3 } from 'three';
import { DEFAULT_PITCH, DEFAULT_VIEW, DEFAULT_YAW } from './view-angles.js';

export { DEFAULT_PITCH, DEFAULT_YAW } from './view-angles.js';

/**
 * The direction the view has always been framed from (towards the camera): kept bit for bit
 * when neither yaw nor pitch is given, so that default pictures do not change.
 */
const DEFAULT_DIRECTION: Readonly<Vector3> = new Vector3(...DEFAULT_VIEW).normalize();

const DEG = Math.PI / 180;

/** A view's angles in degrees; a missing one is the default view's. */
export interface ViewAngles {
  yaw?: number | undefined;
  pitch?: number | undefined;
}

/**
 * The unit vector from the target towards the camera for `angles`: the default view's own
 * vector when neither is given.
 */
export function viewDirection(angles: ViewAngles = {}): Vector3 {
  if (angles.yaw === undefined && angles.pitch === undefined) return DEFAULT_DIRECTION.clone();
  const yaw = (angles.yaw ?? DEFAULT_YAW) * DEG;
  const pitch = (angles.pitch ?? DEFAULT_PITCH) * DEG;
  return new Vector3(
    Math.sin(yaw) * Math.cos(pitch),
    Math.sin(pitch),
    Math.cos(yaw) * Math.cos(pitch),
  );
}

/** A perspective camera's shape: vertical field of view in degrees, width over height. */
export interface Lens {
  fov: number;
  aspect: number;
}

/**
 * The distance from the box's centre, along `direction`, at which a camera looking at the
 * centre (up +Y) sees every corner of `box` inside the picture less `margin` on each side
 * (a fraction of the picture's width and height, [0, 0.5)). The tightest corner lands on the
 * margin exactly; the others inside it.
 */
export function fitDistance(box: Box3, direction: Vector3, lens: Lens, margin: number): number {
  const center = box.getCenter(new Vector3());
  const back = direction.clone().normalize();
  // Up +Y, as the camera's lookAt takes it (pitch is kept off the poles by the settings).
  const right = new Vector3(0, 1, 0).cross(back).normalize();
  const up = back.clone().cross(right);
  const fill = Math.max(1e-6, 1 - 2 * margin);
  const tanV = Math.tan((lens.fov * DEG) / 2) * fill;
  const tanH = tanV * lens.aspect;
  let distance = 0;
  const corner = new Vector3();
  for (let i = 0; i < 8; i++) {
    corner.set(
      i & 1 ? box.max.x : box.min.x,
      i & 2 ? box.max.y : box.min.y,
      i & 4 ? box.max.z : box.min.z,
    );
    corner.sub(center);
    const z = corner.dot(back);
    // In front of the camera at depth (d - z): |x| <= (d - z) tanH, |y| <= (d - z) tanV.
    distance = Math.max(
      distance,
      z + Math.abs(corner.dot(right)) / tanH,
      z + Math.abs(corner.dot(up)) / tanV,
    );
  }
  return distance;
}

/**
 * The legacy framing's distance: 1.6 times the box's diagonal (more in a portrait view),
 * whatever the direction. Pictures without a margin keep it.
 */
export function defaultDistance(box: Box3, aspect: number): number {
  return box.getSize(new Vector3()).length() * Math.max(1, 1 / aspect) * 1.6;
}
