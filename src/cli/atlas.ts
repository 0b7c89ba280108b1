/**
 * Sprite sheets' layout and the JSON atlas written beside a baked animation: pure (no files, no
 * browser), so the layout the page draws and the rectangles the atlas gives are one sum.
 */

/** Columns of a near-square grid of `count` cells. */
export function gridColumns(count: number): number {
  return Math.max(1, Math.ceil(Math.sqrt(count)));
}

/** The `count` yaws (degrees) of views evenly around the model from `start`. */
export function yawsAround(count: number, start: number): number[] {
  return Array.from({ length: count }, (_, k) => start + (360 * k) / count);
}

/** One cell of a baked sheet. */
export interface AtlasFrame {
  /** Row: the index into {@link Atlas.directions}. */
  direction: number;
  /** Column: the frame's index in the animation's samples, 0 first. */
  frame: number;
  /** The cell's rectangle in the image, pixels from its top left. */
  x: number;
  y: number;
  w: number;
  h: number;
  /** Milliseconds from the animation's start. */
  time: number;
}

/** The JSON atlas of a baked sheet (`NAME.json` beside `NAME.png`). */
export interface Atlas {
  /** The sheet's file name, beside the atlas. */
  image: string;
  /** The sheet's size in pixels. */
  width: number;
  height: number;
  cellWidth: number;
  cellHeight: number;
  /** The animation.cfg name baked; null for a model's own frames. */
  animation: string | null;
  /** What the legs and the torso played (players). */
  legs?: string;
  torso?: string;
  /** Frames per second of the animation (animation.cfg; 10 for a model, as the viewer plays it). */
  fps: number;
  /** Milliseconds per source frame (the engine's integer 1000 / fps). */
  frameMs: number;
  /** The source frames the animation spans, and its length in ms. */
  sourceFrames: number;
  duration: number;
  /** animation.cfg's looping frames (0: holds its last frame); absent for a model. */
  loopFrames?: number;
  /** The camera's yaw of each row (degrees: 0 the model's front, 90 its left side). */
  directions: number[];
  /** The camera's pitch (degrees above the horizon), the same for every row. */
  pitch: number;
  /** Cells in row order: every frame of direction 0, then of direction 1, ... */
  frames: AtlasFrame[];
}

/** What a bake is made of: the atlas's own fields, and how many samples to take. */
export interface BakeSpec
  extends Pick<
    Atlas,
    | 'image'
    | 'cellWidth'
    | 'cellHeight'
    | 'animation'
    | 'legs'
    | 'torso'
    | 'fps'
    | 'frameMs'
    | 'sourceFrames'
    | 'loopFrames'
    | 'directions'
    | 'pitch'
  > {
  /** Samples taken over the animation's length. */
  frames: number;
}

/** The sample times (ms) of `frames` samples evenly over `sourceFrames` frames of `frameMs`. */
export function sampleTimes(frames: number, sourceFrames: number, frameMs: number): number[] {
  const duration = sourceFrames * frameMs;
  return Array.from({ length: frames }, (_, j) => (j * duration) / frames);
}

/** The atlas of a bake: rows the directions, columns the frames. */
export function buildAtlas(spec: BakeSpec): Atlas {
  const times = sampleTimes(spec.frames, spec.sourceFrames, spec.frameMs);
  const frames: AtlasFrame[] = [];
  for (const [direction] of spec.directions.entries()) {
    for (const [frame, time] of times.entries()) {
      frames.push({
        direction,
        frame,
        x: frame * spec.cellWidth,
        y: direction * spec.cellHeight,
        w: spec.cellWidth,
        h: spec.cellHeight,
        time,
      });
    }
  }
  return {
    image: spec.image,
    width: spec.frames * spec.cellWidth,
    height: spec.directions.length * spec.cellHeight,
    cellWidth: spec.cellWidth,
    cellHeight: spec.cellHeight,
    animation: spec.animation,
    ...(spec.legs !== undefined ? { legs: spec.legs } : {}),
    ...(spec.torso !== undefined ? { torso: spec.torso } : {}),
    fps: spec.fps,
    frameMs: spec.frameMs,
    sourceFrames: spec.sourceFrames,
    duration: spec.sourceFrames * spec.frameMs,
    ...(spec.loopFrames !== undefined ? { loopFrames: spec.loopFrames } : {}),
    directions: spec.directions,
    pitch: spec.pitch,
    frames,
  };
}
