/**
 * `<md3-viewer>`'s animation clock, with model-viewer's names: `currentTime` and `duration` in
 * seconds, `play({ repetitions })`, and `finished` when a play that ends reaches its end.
 *
 * A player has two timelines, the legs' and the torso's (cgame's legsAnim and torsoAnim); the
 * element starts both together, so one clock serves both: `currentTime` is the time since they
 * started, `duration` the longer one's first pass. A play ends where every animation named
 * (by `animation-name`, else legs-animation and torso-animation) that does not loop has reached
 * its end, or, for `repetitions` passes, where the last named one has done them (an animation
 * that loops repeats its last loopFrames frames, as the engine does). A model with frames loops
 * at 10 frames a second as the stage plays it.
 */
import { ANIMATION_NAMES, type Animation, type AnimationName } from '../formats/animation.js';
import { messageOf } from '../formats/error.js';
import { DEFAULT_LEGS, DEFAULT_TORSO } from '../three/player.js';
import type { Stage } from '../view/stage.js';

/** model-viewer's `play()` options. */
export interface PlayOptions {
  /** Passes to play, then `finished` and a hold on the last frame (default: as the animation). */
  repetitions?: number;
}

/** The milliseconds a stage's model animation (not a player) shows each frame. */
const MODEL_FRAME_MS = 100;

/** The milliseconds after its start when `anim` has played `passes` passes. */
function endOf(anim: Animation, passes: number): number {
  const first = anim.numFrames * (anim.flipflop ? 2 : 1) * anim.frameLerp;
  if (passes === Number.POSITIVE_INFINITY) return anim.loopFrames > 0 ? passes : first;
  return first + Math.max(0, passes - 1) * anim.loopFrames * anim.frameLerp;
}

export class ElementAnimation {
  readonly #stage: Stage;
  /** Stage time (ms) at which the animations shown began. */
  #start = 0;
  /** Stage time (ms) of the end of this play (Infinity: it does not end). */
  #end = Number.POSITIVE_INFINITY;
  #finished = false;

  constructor(stage: Stage) {
    this.#stage = stage;
  }

  /** Whether this play reached its end (the clock is held there). */
  get finished(): boolean {
    return this.#finished;
  }

  /**
   * Starts the legs and the torso animations (`legs`, `torso`; undefined: the player's default)
   * together at the stage's time; this play ends where the ones given end (see the file's doc).
   */
  restart(
    legs: string | undefined,
    torso: string | undefined,
    options: PlayOptions = {},
    warn: (message: string) => void = (m) => console.warn(m),
  ): void {
    const stage = this.#stage;
    this.#finished = false;
    const repetitions = options.repetitions ?? Number.POSITIVE_INFINITY;
    const player = stage.shown?.player;
    if (!player) {
      const frames = stage.shown?.objects[0]?.numFrames ?? 1;
      stage.time = 0;
      this.#start = 0;
      this.#end =
        repetitions === Number.POSITIVE_INFINITY || frames < 2
          ? Number.POSITIVE_INFINITY
          : repetitions * (frames - 1) * MODEL_FRAME_MS;
      return;
    }
    this.#start = stage.time;
    const named: Animation[] = [];
    const defaults: Animation[] = [];
    const cfg = player.animationConfig;
    for (const [name, fallback] of [
      [legs, DEFAULT_LEGS],
      [torso, DEFAULT_TORSO],
    ] as const) {
      const which = (name ?? fallback) as AnimationName;
      try {
        player.play(which, this.#start);
      } catch (error) {
        warn(`md3-toon: ${which} ignored: ${messageOf(error)}`);
        player.play(fallback, this.#start);
        continue;
      }
      const anim = cfg?.byName[which];
      if (anim) (name === undefined ? defaults : named).push(anim);
    }
    // Nothing named: the defaults count for a finite play({ repetitions }).
    const ends = (named.length > 0 ? named : defaults).map((a) => endOf(a, repetitions));
    this.#end = ends.length === 0 ? Number.POSITIVE_INFINITY : Math.max(...ends);
  }

  /** Seconds since the animations started (the clock is the stage's, times its speed). */
  get currentTime(): number {
    return Math.max(0, this.#stage.time - this.#start) / 1000;
  }

  set currentTime(seconds: number) {
    if (!Number.isFinite(seconds)) return;
    this.#stage.time = this.#start + Math.max(0, seconds) * 1000;
    this.#finished = false;
  }

  /** Seconds of the longer animation's first pass (a model's frames at 10 a second); 0: none. */
  get duration(): number {
    const shown = this.#stage.shown;
    const player = shown?.player;
    if (!player) {
      const frames = shown?.objects[0]?.numFrames ?? 1;
      return ((frames - 1) * MODEL_FRAME_MS) / 1000;
    }
    const cfg = player.animationConfig;
    if (!cfg) return 0;
    const passes = [player.legsAnimation, player.torsoAnimation]
      .filter((n) => ANIMATION_NAMES.includes(n))
      .map((n) => cfg.byName[n])
      .filter((a): a is Animation => a !== undefined)
      .map((a) => endOf(a, 1));
    return passes.length ? Math.max(...passes) / 1000 : 0;
  }

  /**
   * After the stage moved its clock: whether this play just reached its end (the clock is then
   * put back on the end, so the last frame is what shows).
   */
  tick(): boolean {
    if (this.#finished || this.#stage.time - this.#start < this.#end) return false;
    this.#finished = true;
    this.#stage.time = this.#start + this.#end;
    return true;
  }
}
