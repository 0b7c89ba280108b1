/**
 * The default view's angles, without three.js (the CLI reports them in its atlases): the view
 * has always been framed from the direction (0.35, 0.15, 1), a three-quarter view of the front.
 * See framing.ts for what yaw and pitch mean.
 */

/** The default view's direction towards the camera, not normalised (x, y, z; three.js axes). */
export const DEFAULT_VIEW: readonly [number, number, number] = [0.35, 0.15, 1];

/** The default view's yaw in degrees, about 19.29 (towards the model's left of its front). */
export const DEFAULT_YAW = (Math.atan2(DEFAULT_VIEW[0], DEFAULT_VIEW[2]) * 180) / Math.PI;

/** The default view's pitch in degrees, about 8.06 above the horizon. */
export const DEFAULT_PITCH =
  (Math.asin(DEFAULT_VIEW[1] / Math.hypot(...DEFAULT_VIEW)) * 180) / Math.PI;
