import {
  type AnimationAction,
  AnimationClip,
  InterpolateLinear,
  LoopOnce,
  LoopRepeat,
  NumberKeyframeTrack,
} from 'three';
import type { Animation, AnimationConfig } from '../formats/animation-cfg.js';
import type { PlayerPart } from '../formats/catalogue.js';

/**
 * How a clip repeats, as animation.cfg's loop column says: `repeat` (loopFrames === numFrames)
 * loops whole; `once` (loopFrames 0) plays once and holds its last frame; `intro`
 * (0 < loopFrames < numFrames) plays once, then the `${name}_loop` clip repeats.
 */
export type ClipLoop = 'repeat' | 'once' | 'intro';

/** What {@link createAnimationClips} puts in each clip's `userData`. */
export interface ClipInfo {
  /** The animation.cfg animation the clip plays. */
  readonly animation: Animation;
  readonly loop: ClipLoop;
  /** For `intro` clips: the name of the clip to repeat after this one. */
  readonly loopClip?: string;
}

/** Suffix of the clip holding the repeated tail of a partly looping animation. */
export const LOOP_CLIP_SUFFIX = '_loop';

/** Which animations each part plays, by prefix (bg_public.h's naming; FLAG_ is the CTF flag's). */
const PART_PREFIXES: Readonly<Record<PlayerPart, readonly string[]>> = {
  lower: ['BOTH_', 'LEGS_'],
  upper: ['BOTH_', 'TORSO_'],
  head: [],
};

/** The frame CG_RunLerpFrame shows `step` frames into `anim`, for steps inside the animation. */
function frameAtStep(anim: Animation, step: number): number {
  return anim.reversed ? anim.firstFrame + anim.numFrames - 1 - step : anim.firstFrame + step;
}

/**
 * A clip stepping `anim` through its steps `from` to `to - 1`, one per 1/fps second, blending
 * linearly between them; it lasts (to - from) / fps, the last frame held for the final 1/fps.
 */
function stepClip(
  name: string,
  anim: Animation,
  from: number,
  to: number,
  last: number,
  info: ClipInfo,
): AnimationClip {
  const count = Math.max(1, to - from);
  const times = new Float32Array(count);
  const values = new Float32Array(count);
  for (let i = 0; i < count; i++) {
    times[i] = i / anim.fps;
    // A 0-frame row shows firstFrame - 1 in the engine (frameForTime does the same).
    const frame = to > from ? frameAtStep(anim, from + i) : anim.firstFrame - 1;
    values[i] = Math.min(Math.max(0, frame), last);
  }
  const track = new NumberKeyframeTrack('.frame', times, values, InterpolateLinear);
  const clip = new AnimationClip(name, count / anim.fps, [track]);
  clip.userData = { ...info };
  return clip;
}

/**
 * One three.js {@link AnimationClip} per animation of `cfg` that `part` plays: BOTH_ and LEGS_
 * for `lower`, BOTH_ and TORSO_ for `upper`, none for `head` (the engine never animates it).
 * Each clip has one linear `NumberKeyframeTrack('.frame')`, driving `MD3Object.frame` from
 * firstFrame to firstFrame + numFrames - 1 at `fps` (backwards for a reversed row), is named as
 * the animation and lasts numFrames / fps. Frames are clamped to 0..numFrames - 1 of the model.
 * Timing uses the exact 1/fps, not the engine's whole-millisecond frameLerp (≤ 1 ms a frame).
 *
 * Looping (`clip.userData` is a {@link ClipInfo}; {@link applyClipLoop} sets an action up):
 * - loopFrames === numFrames: play with `LoopRepeat`.
 * - loopFrames === 0: `LoopOnce` with `clampWhenFinished`, holding the last frame as the engine.
 * - 0 < loopFrames < numFrames: the engine plays the whole animation once, then repeats its last
 *   loopFrames frames, which one clip cannot say. The clip named as the animation is that first
 *   pass (play it `LoopOnce`); an extra clip `${name}_loop` is the tail, to play `LoopRepeat`
 *   when the mixer's `finished` event fires.
 *
 * One difference from the engine stays: it blends the last looped frame into the first, while a
 * single `.frame` number can only blend neighbouring frames, so the wrap is a cut (the last frame
 * is held for its 1/fps instead). For the engine's exact frames use `frameForTime` and
 * `MD3Object.setFrame`.
 *
 * @param numFrames - frames in the part's MD3 (`MD3Object.numFrames`)
 *
 * @example
 * const mixer = new AnimationMixer(lower);
 * const clips = createAnimationClips(cfg, 'lower', lower.numFrames);
 * const walk = AnimationClip.findByName(clips, 'LEGS_WALK');
 * applyClipLoop(mixer.clipAction(walk)).play();
 * // each frame: mixer.update(deltaSeconds)
 */
export function createAnimationClips(
  cfg: AnimationConfig,
  part: PlayerPart,
  numFrames: number,
): AnimationClip[] {
  const prefixes = PART_PREFIXES[part];
  const last = Math.max(0, numFrames - 1);
  const clips: AnimationClip[] = [];
  for (const anim of cfg.animations) {
    if (!prefixes.some((p) => anim.name.startsWith(p))) continue;
    const n = anim.numFrames;
    if (anim.loopFrames > 0 && anim.loopFrames < n) {
      const loopClip = anim.name + LOOP_CLIP_SUFFIX;
      clips.push(
        stepClip(anim.name, anim, 0, n, last, { animation: anim, loop: 'intro', loopClip }),
      );
      clips.push(
        stepClip(loopClip, anim, n - anim.loopFrames, n, last, { animation: anim, loop: 'repeat' }),
      );
    } else {
      const loop: ClipLoop = anim.loopFrames > 0 ? 'repeat' : 'once';
      clips.push(stepClip(anim.name, anim, 0, n, last, { animation: anim, loop }));
    }
  }
  return clips;
}

/** The {@link ClipInfo} of a clip made by {@link createAnimationClips}, or undefined. */
export function clipInfo(clip: AnimationClip): ClipInfo | undefined {
  const { animation, loop } = clip.userData;
  if (typeof animation !== 'object' || animation === null) return undefined;
  if (loop !== 'repeat' && loop !== 'once' && loop !== 'intro') return undefined;
  return clip.userData as unknown as ClipInfo;
}

/**
 * Sets an action's loop mode from its clip's {@link ClipInfo}: `LoopRepeat` for `repeat` clips,
 * `LoopOnce` holding the last frame for `once` and `intro` clips. Returns the action.
 */
export function applyClipLoop(action: AnimationAction): AnimationAction {
  const loop = clipInfo(action.getClip())?.loop ?? 'repeat';
  if (loop === 'repeat') {
    action.setLoop(LoopRepeat, Number.POSITIVE_INFINITY);
    action.clampWhenFinished = false;
  } else {
    action.setLoop(LoopOnce, 1);
    action.clampWhenFinished = true;
  }
  return action;
}

/** The clips of a player's three parts, as {@link playerClips} returns them. */
export interface PlayerClips {
  readonly lower: AnimationClip[];
  readonly upper: AnimationClip[];
  readonly head: AnimationClip[];
}

/**
 * {@link createAnimationClips} for the lower and upper MD3 of a player (the head gets none).
 *
 * @example
 * const clips = playerClips(cfg, { lower, upper }); // MD3Objects
 */
export function playerClips(
  cfg: AnimationConfig,
  parts: {
    readonly lower: { readonly numFrames: number };
    readonly upper: { readonly numFrames: number };
  },
): PlayerClips {
  return {
    lower: createAnimationClips(cfg, 'lower', parts.lower.numFrames),
    upper: createAnimationClips(cfg, 'upper', parts.upper.numFrames),
    head: [],
  };
}
