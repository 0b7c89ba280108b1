/**
 * The animations of a Quake 3 player: their numbering in code/game/bg_public.h and cgame's
 * animation_t, as animation.cfg (animation-cfg.ts) fills them in.
 */

/**
 * The animation numbers of code/game/bg_public.h, in order: 25 required rows, six Team Arena
 * rows (index 25-30, MAX_ANIMATIONS = 31), then five the game derives itself.
 */
export const ANIMATION_NAMES = [
  'BOTH_DEATH1',
  'BOTH_DEAD1',
  'BOTH_DEATH2',
  'BOTH_DEAD2',
  'BOTH_DEATH3',
  'BOTH_DEAD3',
  'TORSO_GESTURE',
  'TORSO_ATTACK',
  'TORSO_ATTACK2',
  'TORSO_DROP',
  'TORSO_RAISE',
  'TORSO_STAND',
  'TORSO_STAND2',
  'LEGS_WALKCR',
  'LEGS_WALK',
  'LEGS_RUN',
  'LEGS_BACK',
  'LEGS_SWIM',
  'LEGS_JUMP',
  'LEGS_LAND',
  'LEGS_JUMPB',
  'LEGS_LANDB',
  'LEGS_IDLE',
  'LEGS_IDLECR',
  'LEGS_TURN',
  'TORSO_GETFLAG',
  'TORSO_GUARDBASE',
  'TORSO_PATROL',
  'TORSO_FOLLOWME',
  'TORSO_AFFIRMATIVE',
  'TORSO_NEGATIVE',
  'LEGS_BACKCR',
  'LEGS_BACKWALK',
  'FLAG_RUN',
  'FLAG_STAND',
  'FLAG_STAND2RUN',
] as const;

/** One of {@link ANIMATION_NAMES}. */
export type AnimationName = (typeof ANIMATION_NAMES)[number];

/** Index of each animation in {@link ANIMATION_NAMES} and `AnimationConfig.animations`. */
export const ANIMATION_INDEX: Readonly<Record<AnimationName, number>> = Object.freeze(
  Object.fromEntries(ANIMATION_NAMES.map((name, i) => [name, i])) as Record<AnimationName, number>,
);

/** Rows every animation.cfg must have (BOTH_DEATH1 to LEGS_TURN). */
export const REQUIRED_ANIMATIONS = 25;
/** bg_public.h MAX_ANIMATIONS: the rows a file may have, Team Arena's six included. */
export const MAX_ANIMATIONS = 31;

/** One animation, as cgame's animation_t holds it once the file is read. */
export interface Animation {
  readonly name: AnimationName;
  /** First frame in the part's MD3; LEGS_ rows already have the leg skip subtracted. */
  readonly firstFrame: number;
  /** Frame count, never negative: a negative count in the file sets `reversed`. */
  readonly numFrames: number;
  /** Past the end, repeat the last this many frames; 0 holds the last frame. */
  readonly loopFrames: number;
  /** Frames per second, after the engine's "0 means 1". */
  readonly fps: number;
  /** Milliseconds per frame, the engine's integer `(int)(1000 / fps)` in single precision. */
  readonly frameLerp: number;
  readonly reversed: boolean;
  /** Always false from a file (the engine's flipflop assignments are commented out). */
  readonly flipflop: boolean;
  /** 1-based line of the row; undefined for an animation copied or derived by the engine. */
  readonly line: number | undefined;
}
