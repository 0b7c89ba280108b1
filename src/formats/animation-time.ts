/**
 * The frame stepping of ioquake3's CG_RunLerpFrame (code/cgame/cg_players.c): which frames an
 * animation from animation.cfg shows at a moment.
 */

import type { Animation } from './animation.js';

/** Where an animation is at a moment: lerp from `frame` towards `nextFrame` by `t` in [0, 1). */
export interface FramePosition {
  readonly frame: number;
  readonly nextFrame: number;
  readonly t: number;
}

/** The frame CG_RunLerpFrame shows `step` frame times into an animation. */
function frameAtStep(anim: Animation, step: number): number {
  const n = anim.numFrames;
  const total = anim.flipflop ? n * 2 : n;
  let f = step;
  if (f >= total) {
    f -= total;
    // As the engine: the loop offset uses the undoubled count even for flipflop.
    f = anim.loopFrames > 0 ? (f % anim.loopFrames) + n - anim.loopFrames : total - 1;
  }
  if (anim.reversed) return anim.firstFrame + n - 1 - f;
  if (anim.flipflop && f >= n) return anim.firstFrame + n - 1 - (f % n);
  return anim.firstFrame + f;
}

/**
 * Which frames an animation shows `elapsedMs` after it reached its first frame, by the rule of
 * cgame's CG_RunLerpFrame: frame k is shown at k * frameLerp; past the end an animation with
 * loopFrames > 0 repeats its last loopFrames frames, one without holds its last frame (t is then
 * 0); a reversed one plays from its last frame down. Simplified: stateless, so the engine's
 * initial lerp from the previous animation (initialLerp ms before the first frame), its speed
 * scale and its clamping to late client frames are left to the caller. Negative times count as 0.
 * A 0-frame animation gives firstFrame - 1 (or firstFrame reversed), as the engine computes it.
 *
 * @example
 * frameForTime(cfg.byName.LEGS_RUN, 250) // { frame: …, nextFrame: …, t: 0.75 }
 */
export function frameForTime(anim: Animation, elapsedMs: number): FramePosition {
  if (Number.isNaN(elapsedMs) || elapsedMs === Number.POSITIVE_INFINITY) {
    throw new RangeError(`frameForTime: elapsedMs must be finite, got ${elapsedMs}`);
  }
  if (!(anim.frameLerp > 0)) {
    // CG_RunLerpFrame returns without stepping ("shouldn't happen"); a parsed file never has it.
    return { frame: anim.firstFrame, nextFrame: anim.firstFrame, t: 0 };
  }
  const elapsed = Math.max(0, elapsedMs);
  const step = Math.floor(elapsed / anim.frameLerp);
  const frame = frameAtStep(anim, step);
  const nextFrame = frameAtStep(anim, step + 1);
  const t = frame === nextFrame ? 0 : elapsed / anim.frameLerp - step;
  return { frame, nextFrame, t };
}
