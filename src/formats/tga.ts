/**
 * A TGA decoder that reads what ioquake3's R_LoadTGA (code/renderercommon/tr_image_tga.c)
 * reads, the way it reads it; where the engine silently drops data, this throws instead.
 */
import {
  checkImageSize,
  type DecodedImage,
  ImageError,
  type ImageErrorCode,
  type ImageLimits,
  resolveImageLimits,
  TGA_HEADER_SIZE,
} from './image.js';

export type { DecodedImage } from './image.js';

/** TGA image types (header byte 2). */
export const TGA_TYPE = Object.freeze({
  COLOR_MAPPED: 1,
  TRUE_COLOR: 2,
  GREY: 3,
  RLE_COLOR_MAPPED: 9,
  RLE_TRUE_COLOR: 10,
  RLE_GREY: 11,
});

/** Image descriptor (header byte 17) bit 5: rows stored top-down. The engine ignores it. */
export const TGA_TOP_DOWN = 0x20;

/** Header field offsets. */
const HEADER = {
  idLength: 0,
  colorMapType: 1,
  imageType: 2,
  width: 12,
  height: 14,
  pixelSize: 16,
  descriptor: 17,
} as const;

/** The header fields the engine looks at. */
export interface TGAHeader {
  /** Bytes of image ID between the header and the pixels. */
  readonly idLength: number;
  /** 0: no colour map; anything else is refused. */
  readonly colorMapType: number;
  /** One of {@link TGA_TYPE}: 2, 3 and 10 are read. */
  readonly imageType: number;
  readonly width: number;
  readonly height: number;
  /** Bits per pixel: 24 or 32, or 8 for grey. */
  readonly pixelSize: number;
  /** The image descriptor byte (alpha bits, origin bits). */
  readonly descriptor: number;
  /**
   * Descriptor bit 5: the file says its rows are stored top-down. The engine ignores this and
   * prints a warning ("TGA file header declares top-down image, ignoring"), so the picture shows
   * upside down in the game; {@link decodeTGA} ignores it too. Show a warning when it is set.
   */
  readonly topDown: boolean;
}

/** Size limits of {@link decodeTGA}, checked before the pixel buffer is allocated. */
export interface TGAOptions extends ImageLimits {}

/** Defaults of {@link TGAOptions}: those of IMAGE_LIMIT_DEFAULTS (8192 × 8192, 16 Mi pixels). */
export const TGA_DEFAULTS: Required<TGAOptions> = Object.freeze(resolveImageLimits());

/** A decoded TGA: {@link DecodedImage} plus the header it came from. */
export interface TGAImage extends DecodedImage {
  readonly header: TGAHeader;
}

/**
 * Reads and checks the 18-byte header as the engine does, in its order: the length, the image
 * type (2, 3 or 10), the colour-map type (0), the pixel size (24 or 32; grey may also be 8), a
 * non-zero size, then the image ID's length. Limits are not applied here.
 *
 * @throws {@link ImageError} `TRUNCATED`, `UNSUPPORTED_TYPE`, `COLOR_MAP`,
 *   `UNSUPPORTED_PIXEL_SIZE` or `BAD_SIZE`
 *
 * @example
 * readTGAHeader(bytes).topDown // true: the engine will show this one upside down
 */
export function readTGAHeader(bytes: Uint8Array, file?: string): TGAHeader {
  const fail = (code: ImageErrorCode, detail: string, offset: number): ImageError =>
    new ImageError(code, detail, { file, offset, label: 'tga' });
  if (bytes.length < TGA_HEADER_SIZE) {
    throw fail(
      'TRUNCATED',
      `${bytes.length} bytes, shorter than the ${TGA_HEADER_SIZE}-byte header`,
      0,
    );
  }
  const u16 = (at: number) => bytes[at] | (bytes[at + 1] << 8);
  const header: TGAHeader = {
    idLength: bytes[HEADER.idLength],
    colorMapType: bytes[HEADER.colorMapType],
    imageType: bytes[HEADER.imageType],
    width: u16(HEADER.width),
    height: u16(HEADER.height),
    pixelSize: bytes[HEADER.pixelSize],
    descriptor: bytes[HEADER.descriptor],
    topDown: (bytes[HEADER.descriptor] & TGA_TOP_DOWN) !== 0,
  };
  const { imageType, pixelSize } = header;
  if (
    imageType !== TGA_TYPE.TRUE_COLOR &&
    imageType !== TGA_TYPE.GREY &&
    imageType !== TGA_TYPE.RLE_TRUE_COLOR
  ) {
    const what =
      imageType === TGA_TYPE.COLOR_MAPPED || imageType === TGA_TYPE.RLE_COLOR_MAPPED
        ? ' (colour-mapped)'
        : imageType === TGA_TYPE.RLE_GREY
          ? ' (run-length grey)'
          : '';
    throw fail(
      'UNSUPPORTED_TYPE',
      `image type ${imageType}${what}: the engine reads only types 2 (true colour), 3 (grey) and 10 (run-length true colour)`,
      HEADER.imageType,
    );
  }
  if (header.colorMapType !== 0) {
    throw fail(
      'COLOR_MAP',
      `colour-map type ${header.colorMapType}: the engine refuses any colour map`,
      HEADER.colorMapType,
    );
  }
  const grey = imageType === TGA_TYPE.GREY;
  if (pixelSize !== 24 && pixelSize !== 32 && !(grey && pixelSize === 8)) {
    throw fail(
      'UNSUPPORTED_PIXEL_SIZE',
      `${pixelSize} bits per pixel: the engine reads 24 or 32${grey ? ', or 8 for grey' : ''}`,
      HEADER.pixelSize,
    );
  }
  if (header.width === 0 || header.height === 0) {
    throw fail('BAD_SIZE', `declares a size of ${header.width}×${header.height}`, HEADER.width);
  }
  if (TGA_HEADER_SIZE + header.idLength > bytes.length) {
    throw fail(
      'TRUNCATED',
      `the ${header.idLength}-byte image ID runs past the end of the file`,
      TGA_HEADER_SIZE,
    );
  }
  return header;
}

/**
 * Decodes a TGA file to RGBA8 as the engine does.
 *
 * Supported: type 2 (true colour) and 10 (run-length true colour) at 24 or 32 bits, and type 3
 * (grey) at 8 bits (24 and 32 read as colour, as the engine does). Refused, as by the engine:
 * colour-mapped types 1 and 9, run-length grey type 11, any colour map, other pixel sizes.
 * 24-bit pixels get alpha 255; 32-bit alpha is kept (the renderer decides whether to use it).
 *
 * Row order: the stored rows are always read bottom-up, whatever descriptor bit 5 says (the
 * engine's flip for that bit is `#if 0`-ed out), so `header.topDown` files come out as the game
 * shows them: upside down. Run-length packets may run across rows, as the engine allows.
 *
 * The result's `data` holds rows top to bottom: its first `4 * width` bytes are the top row of
 * the picture, the one the engine uploads first and samples at t = 0. That is the order of a
 * browser-decoded image (ImageData, or an image uploaded with UNPACK_FLIP_Y false), so a TGA and
 * a JPEG/PNG of the same picture need the same texture settings.
 *
 * Stricter than the engine: a file shorter than its pixels, or a run-length packet that runs
 * past the last pixel (which the engine silently drops) throws; the size limits are checked
 * before any allocation.
 *
 * @param file - path used in error messages
 * @throws {@link ImageError} for any malformed or unsupported input, never RangeError (except
 *   for an invalid option)
 *
 * @example
 * const { width, height, data } = decodeTGA(await vfs.read(path), path);
 * new ImageData(new Uint8ClampedArray(data.buffer), width, height);
 */
export function decodeTGA(bytes: Uint8Array, file?: string, options: TGAOptions = {}): TGAImage {
  const header = readTGAHeader(bytes, file);
  const { width, height, pixelSize } = header;
  checkImageSize({ width, height }, options, file, 'tga');
  const data = new Uint8Array(width * height * 4);
  const start = TGA_HEADER_SIZE + header.idLength;
  if (header.imageType === TGA_TYPE.RLE_TRUE_COLOR) {
    decodeRLE(bytes, start, data, width, height, pixelSize, file);
  } else {
    const needed = width * height * (pixelSize >> 3);
    if (start + needed > bytes.length) {
      throw new ImageError(
        'TRUNCATED',
        `${width * height} pixels of ${pixelSize} bits need ${needed} bytes, the file has ${bytes.length - start} after the header`,
        { file, offset: start, label: 'tga' },
      );
    }
    decodeRaw(bytes, start, data, width, height, pixelSize);
  }
  return { width, height, data, header };
}

function decodeRaw(
  src: Uint8Array,
  p: number,
  out: Uint8Array,
  width: number,
  height: number,
  pixelSize: number,
): void {
  const stride = width * 4;
  for (let row = height - 1; row >= 0; row--) {
    let o = row * stride;
    const end = o + stride;
    if (pixelSize === 8) {
      for (; o < end; o += 4) {
        const v = src[p++];
        out[o] = v;
        out[o + 1] = v;
        out[o + 2] = v;
        out[o + 3] = 255;
      }
    } else if (pixelSize === 24) {
      for (; o < end; o += 4, p += 3) {
        out[o] = src[p + 2];
        out[o + 1] = src[p + 1];
        out[o + 2] = src[p];
        out[o + 3] = 255;
      }
    } else {
      for (; o < end; o += 4, p += 4) {
        out[o] = src[p + 2];
        out[o + 1] = src[p + 1];
        out[o + 2] = src[p];
        out[o + 3] = src[p + 3];
      }
    }
  }
}

function decodeRLE(
  src: Uint8Array,
  p: number,
  out: Uint8Array,
  width: number,
  height: number,
  pixelSize: number,
  file: string | undefined,
): void {
  const bpp = pixelSize >> 3;
  const alpha = bpp === 4;
  const total = width * height;
  const fail = (code: ImageErrorCode, detail: string, offset: number): ImageError =>
    new ImageError(code, detail, { file, offset, label: 'tga' });
  let done = 0;
  let row = height - 1;
  let column = 0;
  let o = row * width * 4;
  while (done < total) {
    if (p >= src.length) {
      throw fail('TRUNCATED', `ends after ${done} of ${total} pixels`, p);
    }
    const packetAt = p;
    const packet = src[p++];
    const count = (packet & 0x7f) + 1;
    if (count > total - done) {
      throw fail(
        'RLE_OVERRUN',
        `a packet of ${count} pixels starts at pixel ${done} of ${total}, running past the end of the image`,
        packetAt,
      );
    }
    const run = (packet & 0x80) !== 0;
    const bytesNeeded = run ? bpp : bpp * count;
    if (p + bytesNeeded > src.length) {
      throw fail(
        'TRUNCATED',
        `a ${run ? 'run' : 'raw'} packet of ${count} pixels needs ${bytesNeeded} bytes, ${src.length - p} remain`,
        packetAt,
      );
    }
    for (let j = 0; j < count; j++) {
      const q = run ? p : p + j * bpp;
      out[o] = src[q + 2];
      out[o + 1] = src[q + 1];
      out[o + 2] = src[q];
      out[o + 3] = alpha ? src[q + 3] : 255;
      o += 4;
      if (++column === width) {
        column = 0;
        row--;
        o = row * width * 4;
      }
    }
    p += bytesNeeded;
    done += count;
  }
}
