/** A 3-vector as a plain tuple (used for per-frame values; per-vertex data is in typed arrays). */
export type Vec3 = [number, number, number];

/** One animation frame's bounds, as the file stores them (file coordinates: Z up). */
export interface MD3Frame {
  min: Vec3;
  max: Vec3;
  localOrigin: Vec3;
  radius: number;
  name: string;
}

/**
 * The tags of every frame. Tags are frame-major: tag `t` of frame `f` is at index
 * `f * names.length + t`; its origin at `3 * index`, its axis (three row vectors: forward, left,
 * up) at `9 * index`.
 */
export interface MD3Tags {
  names: string[];
  origins: Float32Array;
  axes: Float32Array;
}

export interface MD3Shader {
  /** A path without (or with the wrong) extension, as stored: backslashes are common. */
  name: string;
  /** Runtime-only in the engine; kept for byte-exact round trips. */
  index: number;
  /**
   * The raw 64-byte field, kept only when it holds bytes after the NUL terminator (exporters
   * leave garbage there), so that writing the model back reproduces the file.
   */
  nameField?: Uint8Array;
}

export interface MD3Surface {
  name: string;
  flags: number;
  numFrames: number;
  numVerts: number;
  shaders: MD3Shader[];
  /** Triangle vertex indexes, three per triangle, in the file's clockwise winding. */
  indices: Uint32Array;
  /** Texture coordinates, two per vertex, shared by all frames; t = 0 is the top of the image. */
  st: Float32Array;
  /**
   * Positions of every frame, frame-major: `3 * (frame * numVerts + vertex)`, file units. On a
   * parsed surface this (like `normals` and `packedNormals`) is an accessor that decodes the
   * file's int16 records on first read and caches the array; assigning replaces it.
   */
  positions: Float32Array;
  /**
   * Normals of every frame, laid out as `positions`, decoded as the engine does: its sine table
   * leaves them within 0.4% of unit length, so renormalise where that matters.
   */
  normals: Float32Array;
  /** The stored lat/lng normal codes, one per vertex per frame. */
  packedNormals: Uint16Array;
}

/** A parsed MD3 file. Everything is in file coordinates (Z up, clockwise front faces). */
export interface MD3Model {
  name: string;
  flags: number;
  /** Unused by the engine; kept for round trips. */
  numSkins: number;
  frames: MD3Frame[];
  tags: MD3Tags;
  surfaces: MD3Surface[];
}
