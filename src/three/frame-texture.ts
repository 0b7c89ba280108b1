import {
  ClampToEdgeWrapping,
  DataTexture,
  NearestFilter,
  NoColorSpace,
  RGBAIntegerFormat,
  ShortType,
} from 'three';
import { MD3_XYZ_SCALE } from '../formats/md3/constants.js';
import { fileRecords } from '../formats/md3/records.js';
import type { MD3Surface, Vec3 } from '../formats/md3/types.js';

/**
 * Every frame of an MD3 surface in one integer texture, for animation in the vertex shader
 * (`shaders/frame-fetch.glsl`): a vertex fetches frame `f` by `texelFetch` and `gl_VertexID`,
 * so a draw costs the same for 1 frame or 1024, unlike three.js morph targets.
 *
 * One RGBA16I texel per vertex per frame holds the file's own `md3XyzNormal_t`: x, y, z as the
 * stored int16 (units of 1/64) and w the lat/lng normal code (its uint16 bits), decoded in the
 * shader. 8 bytes per vertex-frame, exactly the file's, and exact. Rejected: RGBA32F, two texels
 * (position, normal) per vertex-frame = 32 bytes, 4× the file; RGBA16F positions, which are exact
 * only up to ±32 units (11-bit significand over steps of 1/64) while MD3 allows ±512.
 *
 * Addressing (`frameTexel`): texel index `i = frame * numVerts + vertex`, at
 * `(i % width, floor(i / width))`, rows filled left to right: `height = ceil(count / max)` rows of
 * `width = ceil(count / height)` texels, so padding is under one texel a row, or a few more rows
 * that divide `count` exactly and need none (`frameLayout`). `width` is the
 * texture's, read in GLSL with `textureSize`, so only `numVerts` is a uniform.
 */

/** Bytes of one texel: four int16. */
export const FRAME_TEXEL_BYTES = 8;

/** Options of {@link packFrames}. */
export interface PackFramesOptions {
  /**
   * The largest width and height allowed: the renderer's `capabilities.maxTextureSize`.
   * WebGL2 guarantees 2048; 4096 holds the engine's largest surface (1000 vertices × 1024
   * frames = 250 rows) and fits everything MD3 allows (4096 vertices × 1024 frames).
   */
  maxTextureSize?: number;
}

/** Defaults of {@link PackFramesOptions}: 4096, which practically every WebGL2 device offers. */
export const PACK_FRAMES_DEFAULTS: Required<PackFramesOptions> = Object.freeze({
  maxTextureSize: 4096,
});

/** A surface's frames, packed for {@link createFrameTexture}. */
export interface PackedFrames {
  /**
   * `width * height` RGBA16I texels (x, y, z in 1/64 units, normal code bits); padding is 0.
   * May be a view of the parsed file's records (see {@link packFrames}): read it, don't change it.
   */
  data: Int16Array;
  width: number;
  height: number;
  numVerts: number;
  numFrames: number;
}

/**
 * Where the texel of (`frame`, `vertex`) lies: `[i % width, floor(i / width)]` with
 * `i = frame * numVerts + vertex`. The same formula as `md3Texel` in `shaders/frame-fetch.glsl`.
 */
export function frameTexel(
  frame: number,
  vertex: number,
  numVerts: number,
  width: number,
): [number, number] {
  const i = frame * numVerts + vertex;
  return [i % width, Math.floor(i / width)];
}

/**
 * Packs every frame of a surface, one RGBA16I texel per vertex per frame. A parsed surface whose
 * floats nobody took ({@link fileRecords}) is taken from the file's records, decoding nothing
 * (the records themselves when the layout has no padding, else a copy); any other is encoded
 * from `positions` and `packedNormals`.
 *
 * @example
 * const packed = packFrames(surface, { maxTextureSize: renderer.capabilities.maxTextureSize });
 * const texture = createFrameTexture(packed);
 * @throws RangeError when a position is not a multiple of 1/64 within the int16 range (it did not
 * come from an MD3 file), or the frames do not fit in `maxTextureSize` squared.
 */
export function packFrames(surface: MD3Surface, options: PackFramesOptions = {}): PackedFrames {
  const { maxTextureSize } = { ...PACK_FRAMES_DEFAULTS, ...options };
  const { numVerts, numFrames } = surface;
  const count = numVerts * numFrames;
  // A parsed surface's records are the texels already: copied as they are, no float decoded.
  const records = fileRecords(surface);
  if (records !== undefined && records.length !== count * 4) {
    throw new RangeError(
      `packFrames: surface "${surface.name}" holds ${records.length / 4} records for ` +
        `${numVerts} vertices × ${numFrames} frames`,
    );
  }
  const { width, height } = frameLayout(count, maxTextureSize);
  if (height > maxTextureSize) {
    throw new RangeError(
      `packFrames: surface "${surface.name}" needs ${count} texels, more than ` +
        `${maxTextureSize}×${maxTextureSize}`,
    );
  }
  // With no padding the records are the texture's data as they are: nothing copied.
  if (records !== undefined && width * height === count) {
    return { data: records, width, height, numVerts, numFrames };
  }
  const data = new Int16Array(width * height * 4);
  if (records !== undefined) data.set(records);
  else encodeFloats(surface, data);
  return { data, width, height, numVerts, numFrames };
}

/**
 * The texture's size for `count` texels: as few rows as fit, then the narrowest width for them
 * (padding under one texel a row), unless a few more rows (up to twice as many) divide `count`
 * exactly: then no padding at all, and a parsed surface's records are the data themselves.
 */
export function frameLayout(
  count: number,
  maxTextureSize: number,
): { width: number; height: number } {
  const fewest = Math.max(1, Math.ceil(count / maxTextureSize));
  const most = Math.min(maxTextureSize, fewest * 2);
  for (let height = fewest; height <= most; height++) {
    if (count % height === 0) return { width: count / height, height };
  }
  return { width: Math.max(1, Math.ceil(count / fewest)), height: fewest };
}

/** Packs a surface from its float positions and codes (one built or changed by hand). */
function encodeFloats(surface: MD3Surface, data: Int16Array): void {
  const { numVerts, numFrames, positions, packedNormals } = surface;
  const count = numVerts * numFrames;
  if (positions.length !== count * 3 || packedNormals.length !== count) {
    throw new RangeError(
      `packFrames: surface "${surface.name}" holds ${positions.length / 3} positions and ` +
        `${packedNormals.length} normals for ${numVerts} vertices × ${numFrames} frames`,
    );
  }
  for (let i = 0; i < count; i++) {
    for (let c = 0; c < 3; c++) {
      const value = positions[i * 3 + c] / MD3_XYZ_SCALE;
      if (!Number.isInteger(value) || value < -32768 || value > 32767) {
        throw new RangeError(
          `packFrames: surface "${surface.name}" frame ${Math.floor(i / numVerts)} vertex ` +
            `${i % numVerts}: ${positions[i * 3 + c]} is not an int16 multiple of 1/64`,
        );
      }
      data[i * 4 + c] = value;
    }
    data[i * 4 + 3] = packedNormals[i];
  }
}

/** GPU bytes of a packed surface (padding included, no mipmaps). */
export function frameTextureBytes(packed: PackedFrames): number {
  return packed.width * packed.height * FRAME_TEXEL_BYTES;
}

/** The position of (`frame`, `vertex`), in file units, as `md3Position` decodes it. */
export function unpackPosition(packed: PackedFrames, frame: number, vertex: number): Vec3 {
  const o = texelOffset(packed, frame, vertex);
  const { data } = packed;
  return [data[o] * MD3_XYZ_SCALE, data[o + 1] * MD3_XYZ_SCALE, data[o + 2] * MD3_XYZ_SCALE];
}

/** The stored normal code of (`frame`, `vertex`), as `md3Normal` reads it (`w & 0xffff`). */
export function unpackNormalCode(packed: PackedFrames, frame: number, vertex: number): number {
  return packed.data[texelOffset(packed, frame, vertex) + 3] & 0xffff;
}

/**
 * The normal of (`frame`, `vertex`) by `md3Normal`'s formula, in float: the engine's sine table
 * (a step of 1/1023 turn, cos(a) = table[a + 256]) computed with `sin`, so it matches the
 * engine's table to float rounding (GPU `sin` adds its own error, ~1e-6 on desktop GPUs).
 */
export function unpackNormal(packed: PackedFrames, frame: number, vertex: number): Vec3 {
  const code = unpackNormalCode(packed, frame, vertex);
  const lat = (code >> 8) & 0xff;
  const lng = code & 0xff;
  const sinLng = tableSin(lng * 4);
  return [
    Math.fround(tableSin(lat * 4 + 256) * sinLng),
    Math.fround(tableSin(lat * 4) * sinLng),
    tableSin(lng * 4 + 256),
  ];
}

function tableSin(a: number): number {
  return Math.fround(Math.sin(Math.fround((a & 1023) * Math.fround((2 * Math.PI) / 1023))));
}

function texelOffset(packed: PackedFrames, frame: number, vertex: number): number {
  if (frame < 0 || frame >= packed.numFrames || vertex < 0 || vertex >= packed.numVerts) {
    throw new RangeError(
      `frame ${frame} vertex ${vertex} outside ${packed.numFrames} frames × ${packed.numVerts} vertices`,
    );
  }
  const [x, y] = frameTexel(frame, vertex, packed.numVerts, packed.width);
  return (y * packed.width + x) * 4;
}

/**
 * The packed frames as an RGBA16I texture for `uniform highp isampler2D md3Frames` (integer
 * textures cannot be filtered: nearest, no mipmaps; read with `texelFetch` only).
 */
export function createFrameTexture(packed: PackedFrames): DataTexture {
  const texture = new DataTexture(
    packed.data,
    packed.width,
    packed.height,
    RGBAIntegerFormat,
    ShortType,
    undefined,
    ClampToEdgeWrapping,
    ClampToEdgeWrapping,
    NearestFilter,
    NearestFilter,
    1,
    NoColorSpace,
  );
  texture.internalFormat = 'RGBA16I';
  texture.generateMipmaps = false;
  texture.flipY = false;
  texture.unpackAlignment = 1;
  texture.name = 'md3-toon frames';
  texture.needsUpdate = true;
  return texture;
}

/** Elements `[start, start + count)` of a packed texture's data: four int16 a texel. */
export interface DataRange {
  start: number;
  count: number;
}

/**
 * The elements of `packed.data` that hold frame `frame`, one range per texture row it spans
 * (three.js uploads an update range as a single row).
 */
export function frameRanges(packed: PackedFrames, frame: number): DataRange[] {
  const { width, numVerts } = packed;
  const ranges: DataRange[] = [];
  const end = (frame + 1) * numVerts;
  for (let i = frame * numVerts; i < end; ) {
    const rowEnd = Math.min(end, (Math.floor(i / width) + 1) * width);
    ranges.push({ start: i * 4, count: (rowEnd - i) * 4 });
    i = rowEnd;
  }
  return ranges;
}

/**
 * Sends a frame texture's frames to the GPU as they are first shown, not all at once: a still
 * picture of a player uploads the one or two frames it draws of each surface instead of every
 * frame of its animations (its MD3s' 1-4 MB), and an animation its frames as it reaches them.
 * The texture's data keeps every frame; a second renderer, or a context lost and restored, gets
 * them all ({@link FrameUploads.drawnBy}).
 */
export class FrameUploads {
  readonly #sent: Uint8Array;
  readonly #texture: DataTexture;
  readonly #packed: PackedFrames;
  /** The state of the renderer that drew the texture first (its `properties`). */
  #renderer: object | undefined;
  #whole = false;

  /** `texture`: {@link createFrameTexture} of `packed`, not uploaded yet. */
  constructor(texture: DataTexture, packed: PackedFrames) {
    this.#texture = texture;
    this.#packed = packed;
    this.#sent = new Uint8Array(packed.numFrames);
  }

  /**
   * Told each draw's renderer. A second renderer, or the same one after its context was lost and
   * restored (three.js then starts over, with new `properties`), gets every frame from then on:
   * its first upload would take only the frames pending then, not those sent before.
   */
  drawnBy(renderer: { properties?: object }): void {
    if (this.#whole) return;
    const state = renderer.properties ?? renderer;
    if (this.#renderer === undefined) {
      this.#renderer = state;
      return;
    }
    if (state === this.#renderer) return;
    this.#whole = true;
    this.#sent.fill(0);
    for (let frame = 0; frame < this.#sent.length; frame++) this.need(frame);
  }

  /** Makes sure frame `frame` (an integer index) reaches the GPU with the next draw. */
  need(frame: number): void {
    if (!(frame >= 0 && frame < this.#sent.length) || this.#sent[frame]) return;
    const texture = this.#texture as DataTexture & {
      addUpdateRange?: (start: number, count: number) => void;
    };
    // A three.js without partial uploads sends every frame with the first draw.
    if (typeof texture.addUpdateRange !== 'function') return;
    this.#sent[frame] = 1;
    for (const { start, count } of frameRanges(this.#packed, frame)) {
      texture.addUpdateRange(start, count);
    }
    texture.needsUpdate = true;
  }
}
