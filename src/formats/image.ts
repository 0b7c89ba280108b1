/**
 * Image files as Quake 3 content holds them: which format a file is, how large it says it is, and
 * the size limits that keep a hostile file from exhausting memory. TGA pixels are decoded in
 * tga.ts; JPEG and PNG pixels are left to the browser, so only their headers are read here.
 */
import { crc32 } from './crc32.js';
import {
  MD3ToonError,
  type MD3ToonErrorCategory,
  type MD3ToonErrorOptions,
  offsetSuffix,
} from './error.js';

/** The image formats this project reads: TGA decoded here, JPEG and PNG by the browser. */
export type ImageKind = 'tga' | 'jpg' | 'png';

/**
 * File extensions the engine's image lookup tries that this project can show, in the engine's
 * order (renderergl1's `imageLoaders`); pcx, bmp and pvr are left out.
 */
export const SUPPORTED_IMAGE_EXTENSIONS = ['tga', 'jpg', 'jpeg', 'png'] as const;

/** Stable codes of {@link ImageError}: match on these, not on messages. */
export type ImageErrorCode =
  /** The data ends before the header or the pixels it declares. */
  | 'TRUNCATED'
  /** The format cannot be told: no PNG or JPEG signature and no .tga extension. */
  | 'UNKNOWN_FORMAT'
  /** A PNG or JPEG file without its signature. */
  | 'BAD_SIGNATURE'
  /** A PNG IHDR chunk or a JPEG marker segment that is malformed. */
  | 'BAD_HEADER'
  /** A JPEG with no frame header (SOF) before its scan or its end. */
  | 'NO_FRAME'
  /** A TGA image type the engine refuses (colour-mapped, RLE grey, ...). */
  | 'UNSUPPORTED_TYPE'
  /** A TGA with a colour map, which the engine refuses whatever its image type. */
  | 'COLOR_MAP'
  /** A TGA pixel depth the engine refuses for the image type. */
  | 'UNSUPPORTED_PIXEL_SIZE'
  /** A width or height of zero. */
  | 'BAD_SIZE'
  /** A width, height or pixel count over the {@link ImageLimits}. */
  | 'TOO_LARGE'
  /** A TGA run-length packet that runs past the image's last pixel. */
  | 'RLE_OVERRUN';

/** What an {@link ImageError} is made with. */
export interface ImageErrorOptions extends MD3ToonErrorOptions {
  /** What to call the image in the message: "tga", "png", "jpg" (default "image"). */
  readonly label?: string;
}

/**
 * The one error the image readers throw, whatever the input. `file` is the path the caller gave
 * (undefined when none); `offset` is the byte offset of the structure at fault (-1 where none
 * applies); `detail` is the message without its file prefix.
 *
 * @example
 * try { decodeTGA(bytes, 'models/players/sarge/band.tga') }
 * catch (e) { if (e instanceof ImageError && e.code === 'TRUNCATED') console.log(e.offset) }
 * // e.message: 'tga "models/players/sarge/band.tga": 512 pixels of 24 bits from offset 0x12
 * //             need 1536 bytes, the file has 1000 after the header (offset 0x12)'
 */
export class ImageError extends MD3ToonError<ImageErrorCode> {
  /** Each code's category. */
  static readonly categories: Readonly<Record<ImageErrorCode, MD3ToonErrorCategory>> =
    Object.freeze({
      TRUNCATED: 'parse',
      UNKNOWN_FORMAT: 'unsupported',
      BAD_SIGNATURE: 'parse',
      BAD_HEADER: 'parse',
      NO_FRAME: 'parse',
      UNSUPPORTED_TYPE: 'unsupported',
      COLOR_MAP: 'unsupported',
      UNSUPPORTED_PIXEL_SIZE: 'unsupported',
      BAD_SIZE: 'parse',
      TOO_LARGE: 'limit',
      RLE_OVERRUN: 'parse',
    });

  override readonly name = 'ImageError';

  /** `message` is what is wrong, kept as `detail`; the label and file go before it. */
  constructor(code: ImageErrorCode, message: string, options: ImageErrorOptions = {}) {
    const file = options.file === undefined ? '' : ` "${options.file}"`;
    super(
      code,
      ImageError.categories[code],
      `${options.label ?? 'image'}${file}: ${message}${offsetSuffix(options.offset ?? -1)}`,
      message,
      options,
    );
  }
}

/** Size limits applied before any pixel memory is allocated. */
export interface ImageLimits {
  /** Widest image accepted, in pixels. */
  maxWidth?: number;
  /** Tallest image accepted, in pixels. */
  maxHeight?: number;
  /** Most pixels (width × height) accepted. */
  maxPixels?: number;
}

/** Defaults of {@link ImageLimits}: 8192 wide, 8192 tall, 16 Mi pixels (64 MiB of RGBA). */
export const IMAGE_LIMIT_DEFAULTS: Required<ImageLimits> = Object.freeze({
  maxWidth: 8192,
  maxHeight: 8192,
  maxPixels: 16 * 1024 * 1024,
});

/** Width and height in pixels, as a header declares them. */
export interface ImageSize {
  readonly width: number;
  readonly height: number;
}

/**
 * Pixels decoded to RGBA8, four bytes per pixel, rows top to bottom: `data[0..4 * width)` is the
 * top row of the picture (the row the engine samples at texture t = 0), as in a browser's
 * ImageData and as WebGL takes it with UNPACK_FLIP_Y false.
 */
export interface DecodedImage {
  readonly width: number;
  readonly height: number;
  /** `4 * width * height` bytes: R, G, B, A per pixel, rows top to bottom. */
  readonly data: Uint8Array;
}

/**
 * The limits with defaults filled in. Throws RangeError (a caller's mistake, not the file's) for
 * a limit that is not a non-negative number.
 */
export function resolveImageLimits(limits: ImageLimits = {}): Required<ImageLimits> {
  const resolved = { ...IMAGE_LIMIT_DEFAULTS };
  for (const key of Object.keys(IMAGE_LIMIT_DEFAULTS) as (keyof ImageLimits)[]) {
    const value = limits[key];
    if (value === undefined) continue;
    if (typeof value !== 'number' || Number.isNaN(value) || value < 0) {
      throw new RangeError(`image: option ${key} must be a non-negative number, got ${value}`);
    }
    resolved[key] = value;
  }
  return resolved;
}

/**
 * Throws {@link ImageError} `BAD_SIZE` for a zero width or height and `TOO_LARGE` for a size over
 * the limits; the check every reader makes before allocating pixels.
 *
 * @example
 * checkImageSize(imageDimensions(bytes, 'png'), { maxPixels: 4096 * 4096 }, 'icon.png');
 */
export function checkImageSize(
  size: ImageSize,
  limits: ImageLimits = {},
  file?: string,
  label = 'image',
): void {
  const { maxWidth, maxHeight, maxPixels } = resolveImageLimits(limits);
  const { width, height } = size;
  const where = { file, label };
  if (width === 0 || height === 0) {
    throw new ImageError('BAD_SIZE', `declares a size of ${width}×${height}`, where);
  }
  if (width > maxWidth || height > maxHeight) {
    throw new ImageError(
      'TOO_LARGE',
      `${width}×${height} is over the limit of ${maxWidth}×${maxHeight}`,
      where,
    );
  }
  if (width * height > maxPixels) {
    throw new ImageError(
      'TOO_LARGE',
      `${width}×${height} is ${width * height} pixels, over the maxPixels limit of ${maxPixels}`,
      where,
    );
  }
}

const PNG_SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a] as const;
/** "IHDR" as a big-endian uint32. */
const PNG_IHDR = 0x49484452;
const PNG_IHDR_LENGTH = 13;
/** Signature 8, chunk length 4, type 4, IHDR data 13, CRC 4. */
const PNG_HEADER_END = 33;

const JPEG_MARKER = 0xff;
const JPEG_SOI = 0xd8;
const JPEG_EOI = 0xd9;
const JPEG_SOS = 0xda;
const JPEG_TEM = 0x01;
const JPEG_RST0 = 0xd0;
const JPEG_RST7 = 0xd7;
/** SOF0..SOF15 are 0xC0..0xCF, except DHT (C4), JPG (C8) and DAC (CC), which share the range. */
const JPEG_SOF_FIRST = 0xc0;
const JPEG_SOF_LAST = 0xcf;
const JPEG_NOT_SOF = new Set([0xc4, 0xc8, 0xcc]);
/** Length 2, precision 1, height 2, width 2, component count 1. */
const JPEG_SOF_MIN_LENGTH = 8;

/** The TGA header's size and the offsets imageDimensions needs (tga.ts reads the rest). */
export const TGA_HEADER_SIZE = 18;
const TGA_WIDTH = 12;
const TGA_HEIGHT = 14;

/**
 * The format an image's first bytes say it is: 'png' for the PNG signature, 'jpg' for a JPEG
 * start-of-image marker followed by another marker, undefined otherwise. TGA has no signature.
 *
 * @example
 * sniffImage(bytes) // 'png'
 */
export function sniffImage(bytes: Uint8Array): 'jpg' | 'png' | undefined {
  if (bytes.length >= PNG_SIGNATURE.length && PNG_SIGNATURE.every((b, i) => bytes[i] === b)) {
    return 'png';
  }
  if (bytes.length >= 3 && bytes[0] === JPEG_MARKER && bytes[1] === JPEG_SOI) {
    return bytes[2] === JPEG_MARKER ? 'jpg' : undefined;
  }
  return undefined;
}

/**
 * The format of an image file: its signature when it has one (PNG, JPEG), else 'tga' for a path
 * ending in ".tga" (any case), else undefined. The engine picks a loader by extension alone, so a
 * PNG named ".jpg" fails there; browsers go by content, and so does this, so that such a file
 * still shows. Neither signature can start a valid TGA (its second byte, the colour-map type,
 * would be 0x50 or 0xD8).
 *
 * @example
 * imageKind('models/players/sarge/band.tga', bytes) // 'tga'
 * imageKind('icon.jpg', pngBytes)                   // 'png'
 */
export function imageKind(path: string, bytes?: Uint8Array): ImageKind | undefined {
  const sniffed = bytes === undefined ? undefined : sniffImage(bytes);
  if (sniffed !== undefined) return sniffed;
  if (path.toLowerCase().endsWith('.tga')) return 'tga';
  if (bytes === undefined) {
    const lower = path.toLowerCase();
    if (lower.endsWith('.png')) return 'png';
    if (lower.endsWith('.jpg') || lower.endsWith('.jpeg')) return 'jpg';
  }
  return undefined;
}

/**
 * The width and height an image's header declares, without decoding pixels: the TGA header's
 * size fields (readTGAHeader in tga.ts checks the rest), the PNG IHDR chunk (its CRC checked) or
 * the JPEG frame header (SOF0..SOF15). Only the structure up to that header is checked; the
 * browser finds any fault in the pixel data. Apply the limits with {@link checkImageSize}.
 *
 * @param kind - as {@link imageKind} gives; undefined throws `UNKNOWN_FORMAT`
 * @throws {@link ImageError} for a missing signature, a truncated or malformed header
 *
 * @example
 * const kind = imageKind(path, bytes);
 * const { width, height } = imageDimensions(bytes, kind, path);
 */
export function imageDimensions(
  bytes: Uint8Array,
  kind: ImageKind | undefined,
  file?: string,
): ImageSize {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  switch (kind) {
    case 'tga':
      if (bytes.length < TGA_HEADER_SIZE) {
        throw new ImageError(
          'TRUNCATED',
          `${bytes.length} bytes, shorter than the ${TGA_HEADER_SIZE}-byte header`,
          { file, label: 'tga', offset: 0 },
        );
      }
      return { width: view.getUint16(TGA_WIDTH, true), height: view.getUint16(TGA_HEIGHT, true) };
    case 'png':
      return pngDimensions(bytes, view, file);
    case 'jpg':
      return jpegDimensions(bytes, view, file);
    default:
      throw new ImageError(
        'UNKNOWN_FORMAT',
        'no PNG or JPEG signature and no .tga extension: cannot tell the format',
        { file },
      );
  }
}

function pngDimensions(bytes: Uint8Array, view: DataView, file: string | undefined): ImageSize {
  const where = (offset: number) => ({ file, label: 'png', offset });
  if (sniffImage(bytes) !== 'png') {
    throw new ImageError('BAD_SIGNATURE', 'no PNG signature', where(0));
  }
  if (bytes.length < PNG_HEADER_END) {
    throw new ImageError(
      'TRUNCATED',
      `${bytes.length} bytes, shorter than the signature and IHDR chunk (${PNG_HEADER_END})`,
      where(PNG_SIGNATURE.length),
    );
  }
  const length = view.getUint32(8, false);
  const type = view.getUint32(12, false);
  if (type !== PNG_IHDR || length !== PNG_IHDR_LENGTH) {
    throw new ImageError(
      'BAD_HEADER',
      `the first chunk must be a ${PNG_IHDR_LENGTH}-byte IHDR, found type 0x${type.toString(16)} of ${length} bytes`,
      where(8),
    );
  }
  const crc = crc32(bytes.subarray(12, 29));
  const stored = view.getUint32(29, false);
  if (crc !== stored) {
    throw new ImageError(
      'BAD_HEADER',
      `IHDR CRC-32 is 0x${crc.toString(16)}, the chunk says 0x${stored.toString(16)}`,
      where(29),
    );
  }
  const width = view.getUint32(16, false);
  const height = view.getUint32(20, false);
  // PNG caps both at 2^31 - 1; a larger value is a corrupt header, not just a large image.
  if (width > 0x7fffffff || height > 0x7fffffff) {
    throw new ImageError('BAD_HEADER', `IHDR declares ${width}×${height}`, where(16));
  }
  return { width, height };
}

function jpegDimensions(bytes: Uint8Array, view: DataView, file: string | undefined): ImageSize {
  const where = (offset: number) => ({ file, label: 'jpg', offset });
  if (bytes.length < 2 || bytes[0] !== JPEG_MARKER || bytes[1] !== JPEG_SOI) {
    throw new ImageError('BAD_SIGNATURE', 'no JPEG start-of-image marker', where(0));
  }
  let pos = 2;
  for (;;) {
    if (pos >= bytes.length) {
      throw new ImageError('TRUNCATED', 'ends before a frame header (SOF)', where(pos));
    }
    if (bytes[pos] !== JPEG_MARKER) {
      throw new ImageError(
        'BAD_HEADER',
        `expected a marker, found byte 0x${bytes[pos].toString(16)}`,
        where(pos),
      );
    }
    const at = pos;
    // Any number of 0xFF fill bytes may precede a marker code.
    while (pos < bytes.length && bytes[pos] === JPEG_MARKER) pos++;
    if (pos >= bytes.length) {
      throw new ImageError('TRUNCATED', 'ends inside a marker', where(at));
    }
    const marker = bytes[pos++];
    if (marker === JPEG_TEM || (marker >= JPEG_RST0 && marker <= JPEG_RST7)) continue;
    if (marker === JPEG_SOI || marker === JPEG_EOI || marker === JPEG_SOS) {
      throw new ImageError(
        'NO_FRAME',
        `marker 0x${marker.toString(16)} before any frame header (SOF)`,
        where(at),
      );
    }
    if (pos + 2 > bytes.length) {
      throw new ImageError('TRUNCATED', 'ends inside a segment length', where(pos));
    }
    const length = view.getUint16(pos, false);
    if (length < 2 || pos + length > bytes.length) {
      const code = length < 2 ? 'BAD_HEADER' : 'TRUNCATED';
      throw new ImageError(
        code,
        `segment 0x${marker.toString(16)} declares ${length} bytes, ${bytes.length - pos} remain`,
        where(pos),
      );
    }
    if (marker >= JPEG_SOF_FIRST && marker <= JPEG_SOF_LAST && !JPEG_NOT_SOF.has(marker)) {
      if (length < JPEG_SOF_MIN_LENGTH) {
        throw new ImageError('BAD_HEADER', `frame header of ${length} bytes`, where(pos));
      }
      const height = view.getUint16(pos + 3, false);
      const width = view.getUint16(pos + 5, false);
      // Height 0 defers it to a DNL marker after the first scan, which browsers' decoders refuse.
      return { width, height };
    }
    pos += length;
  }
}
