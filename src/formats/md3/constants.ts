/**
 * MD3 format constants, as declared in ioquake3's `code/qcommon/qfiles.h` and used by the
 * renderer (`renderergl1/tr_model.c`, `tr_surface.c`).
 */

/** "IDP3" read as a little-endian int32. */
export const MD3_IDENT = 0x33504449;
/** The only version the engine loads. */
export const MD3_VERSION = 15;
/** Positions are stored as int16 in units of 1/64. */
export const MD3_XYZ_SCALE = 1 / 64;

export const MD3_HEADER_SIZE = 108;
export const MD3_FRAME_SIZE = 56;
export const MD3_TAG_SIZE = 112;
export const MD3_SURFACE_HEADER_SIZE = 108;
export const MD3_SHADER_SIZE = 68;
export const MD3_TRIANGLE_SIZE = 12;
export const MD3_ST_SIZE = 8;
export const MD3_XYZ_NORMAL_SIZE = 8;

/** Fixed, NUL-padded string fields: MAX_QPATH bytes, frame names 16. */
export { MAX_QPATH } from '../q3.js';
export const MD3_FRAME_NAME_SIZE = 16;

/** qfiles.h maxima. */
export const MD3_MAX_LODS = 3;
export const MD3_MAX_TRIANGLES = 8192;
export const MD3_MAX_VERTS = 4096;
export const MD3_MAX_SHADERS = 256;
export const MD3_MAX_FRAMES = 1024;
export const MD3_MAX_SURFACES = 32;
export const MD3_MAX_TAGS = 16;

/**
 * What the renderer really accepts: R_LoadMD3 refuses a surface with SHADER_MAX_VERTEXES (1000)
 * or more vertices, or with SHADER_MAX_INDEXES / 3 (2000) or more triangles.
 */
export const ENGINE_MAX_SURFACE_VERTS = 1000;
export const ENGINE_MAX_SURFACE_TRIANGLES = 2000;

/** Header field offsets. */
export const HEADER = {
  ident: 0,
  version: 4,
  name: 8,
  flags: 72,
  numFrames: 76,
  numTags: 80,
  numSurfaces: 84,
  numSkins: 88,
  ofsFrames: 92,
  ofsTags: 96,
  ofsSurfaces: 100,
  ofsEnd: 104,
} as const;

/** Surface header field offsets, relative to the surface's start. */
export const SURFACE = {
  ident: 0,
  name: 4,
  flags: 68,
  numFrames: 72,
  numShaders: 76,
  numVerts: 80,
  numTriangles: 84,
  ofsTriangles: 88,
  ofsShaders: 92,
  ofsSt: 96,
  ofsXyzNormals: 100,
  ofsEnd: 104,
} as const;

/** Frame field offsets, relative to the frame's start. */
export const FRAME = { min: 0, max: 12, localOrigin: 24, radius: 36, name: 40 } as const;

/** Tag field offsets, relative to the tag's start. */
export const TAG = { name: 0, origin: 64, axis: 76 } as const;
