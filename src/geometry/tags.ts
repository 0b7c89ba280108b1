import type { MD3Tags } from '../formats/md3/types.js';

/** A tag between two frames: as the engine's `orientation_t`, in file coordinates. */
export interface TagOrientation {
  /** x, y, z. */
  origin: Float32Array;
  /** Three row vectors (forward, left, up), 3 floats each. */
  axis: Float32Array;
}

const f32 = Math.fround;

/** Number of frames the tags cover (0 for a model without tags). */
export function tagFrameCount(tags: MD3Tags): number {
  const numTags = tags.names.length;
  return numTags === 0 ? 0 : Math.floor(tags.origins.length / (3 * numTags));
}

/**
 * The index of the tag called `name`, or -1: the first tag whose name is equal, case and all, as
 * the engine's `R_GetTag` compares with `strcmp`.
 */
export function tagIndex(tags: MD3Tags, name: string): number {
  return tags.names.indexOf(name);
}

/**
 * Tag `tagIndex` between `frameA` (t = 0) and `frameB` (t = 1), as ioquake3's `R_LerpTag`
 * (renderergl1 tr_model.c) computes it: origin and each axis row interpolated linearly as
 * `a * (1 - t) + b * t`, then each row normalised with `VectorNormalize` (a zero row stays zero).
 * The arithmetic is rounded to float step by step as the C source does, so the result matches the
 * engine's to the bit. Rows are renormalised even at t = 0 and 1, so they equal the stored rows
 * exactly when those are unit length.
 *
 * Frames and the tag index must be in range: unlike the engine, which silently clamps a frame
 * past the end ("it is possible to have a bad frame while changing models"), a bad frame here is
 * the caller's mistake and throws a RangeError. Callers that want the engine's clamp apply
 * `Math.min(frame, tagFrameCount(tags) - 1)` themselves.
 *
 * The result feeds {@link tagMatrix4} (file axes) or `tagMatrixYUp(origin, axis, 0)` (three.js
 * axes) directly.
 *
 * @example
 * ```ts
 * const torso = lerpTag(lower.tags, tagIndex(lower.tags, 'tag_torso'), 10, 11, 0.25);
 * ```
 */
export function lerpTag(
  tags: MD3Tags,
  tagIndex: number,
  frameA: number,
  frameB: number,
  t: number,
  out: TagOrientation = { origin: new Float32Array(3), axis: new Float32Array(9) },
): TagOrientation {
  const numTags = tags.names.length;
  const numFrames = tagFrameCount(tags);
  if (!Number.isInteger(tagIndex) || tagIndex < 0 || tagIndex >= numTags) {
    throw new RangeError(`lerpTag: tag ${tagIndex} does not exist (the model has ${numTags})`);
  }
  checkTagFrame(tags, tagIndex, frameA, numFrames);
  checkTagFrame(tags, tagIndex, frameB, numFrames);
  const front = f32(t);
  const back = f32(1 - front);
  const a = frameA * numTags + tagIndex;
  const b = frameB * numTags + tagIndex;
  const { origins, axes } = tags;
  const { origin, axis } = out;
  for (let i = 0; i < 3; i++) {
    origin[i] = f32(f32(origins[a * 3 + i] * back) + f32(origins[b * 3 + i] * front));
  }
  for (let i = 0; i < 9; i++) {
    axis[i] = f32(f32(axes[a * 9 + i] * back) + f32(axes[b * 9 + i] * front));
  }
  for (let row = 0; row < 9; row += 3) normalizeRow(axis, row);
  return out;
}

function checkTagFrame(tags: MD3Tags, tag: number, frame: number, numFrames: number): void {
  if (!Number.isInteger(frame) || frame < 0 || frame >= numFrames) {
    throw new RangeError(
      `lerpTag: frame ${frame} of tag "${tags.names[tag]}" does not exist ` +
        `(the tags have ${numFrames} frames)`,
    );
  }
}

/** q_math.c `VectorNormalize`: `ilength = 1 / (float)sqrt(length)`, all in float. */
function normalizeRow(v: Float32Array, o: number): void {
  const x = v[o];
  const y = v[o + 1];
  const z = v[o + 2];
  const length = f32(f32(f32(x * x) + f32(y * y)) + f32(z * z));
  if (length === 0) return;
  const ilength = f32(1 / f32(Math.sqrt(length)));
  v[o] = x * ilength;
  v[o + 1] = y * ilength;
  v[o + 2] = z * ilength;
}

/**
 * A tag as a column-major 4x4 matrix in FILE coordinates (Z up): the axis rows become the basis
 * columns and the origin the translation, so that `parent point = M * child point`, and a child
 * placed on a tag is at `parent world * M * child local` (cg_players.c `CG_PositionRotatedEntityOnTag`).
 *
 * `tagMatrixYUp` (formats/md3/coords.ts) is the same matrix conjugated into three.js axes,
 * `P * M * P^-1` with P the Z-up to Y-up rotation; since the meshes are converted with P too, a
 * chain of either kind gives the same picture: `P (M1 M2 v) = (P M1 P^-1)(P M2 P^-1)(P v)`.
 */
export function tagMatrix4(
  origin: ArrayLike<number>,
  axis: ArrayLike<number>,
  out: Float32Array = new Float32Array(16),
): Float32Array {
  for (let col = 0; col < 3; col++) {
    out[col * 4] = axis[col * 3];
    out[col * 4 + 1] = axis[col * 3 + 1];
    out[col * 4 + 2] = axis[col * 3 + 2];
    out[col * 4 + 3] = 0;
  }
  out[12] = origin[0];
  out[13] = origin[1];
  out[14] = origin[2];
  out[15] = 1;
  return out;
}
