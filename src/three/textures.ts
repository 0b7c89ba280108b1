import {
  ClampToEdgeWrapping,
  DataTexture,
  LinearFilter,
  LinearMipmapLinearFilter,
  RepeatWrapping,
  RGBAFormat,
  SRGBColorSpace,
  UnsignedByteType,
} from 'three';
import {
  checkImageSize,
  type DecodedImage,
  ImageError,
  type ImageLimits,
  imageDimensions,
  imageKind,
} from '../formats/image.js';
import { decodeTGA } from '../formats/tga.js';

/** Decodes JPG and PNG (the browser's decoders); TGA is decoded by the format library. */
export type ImageDecoder = (
  bytes: Uint8Array,
  kind: 'jpg' | 'png',
  path: string,
) => Promise<DecodedImage>;

/**
 * The browser's own JPG and PNG decoding (createImageBitmap), read back as RGBA bytes through
 * an OffscreenCanvas, rows top to bottom like decodeTGA's. The size is checked from the header
 * first, so a hostile file is refused before the browser allocates for it.
 */
export const browserImageDecoder: ImageDecoder = async (bytes, kind, path) => {
  const blob = new Blob([bytes as Uint8Array<ArrayBuffer>], {
    type: kind === 'png' ? 'image/png' : 'image/jpeg',
  });
  let bitmap: ImageBitmap;
  try {
    bitmap = await createImageBitmap(blob, {
      colorSpaceConversion: 'none',
      premultiplyAlpha: 'none',
    });
  } catch (error) {
    const reason = error instanceof Error ? `: ${error.message}` : '';
    throw new ImageError('BAD_HEADER', `the browser could not decode it${reason}`, {
      file: path,
      label: kind,
      cause: error,
    });
  }
  const { width, height } = bitmap;
  const canvas = new OffscreenCanvas(width, height);
  const context = canvas.getContext('2d', { willReadFrequently: true });
  if (!context) {
    throw new ImageError('BAD_HEADER', 'no 2D canvas to read its pixels', {
      file: path,
      label: kind,
    });
  }
  context.drawImage(bitmap, 0, 0);
  bitmap.close();
  const data = context.getImageData(0, 0, width, height).data;
  return { width, height, data: new Uint8Array(data.buffer, data.byteOffset, data.byteLength) };
};

/**
 * Decodes an image file by its content (PNG and JPG signatures) or extension (TGA), with size
 * limits against hostile files.
 *
 * @throws ImageError naming the file.
 */
export async function decodeImage(
  bytes: Uint8Array,
  path: string,
  decoder: ImageDecoder = browserImageDecoder,
  limits: ImageLimits = {},
): Promise<DecodedImage> {
  const kind = imageKind(path, bytes);
  if (kind === 'tga') return decodeTGA(bytes, path, limits);
  if (kind === undefined) {
    throw new ImageError('UNKNOWN_FORMAT', 'not a TGA, JPG or PNG image', { file: path });
  }
  const size = imageDimensions(bytes, kind, path);
  checkImageSize(size, limits, path, kind);
  return decoder(bytes, kind, path);
}

export interface ImageTextureOptions {
  /** The shader's `clampMap`: clamp to edge instead of repeating. */
  clamp?: boolean;
  name?: string;
}

/**
 * `data` (RGBA rows of `width` texels) with its rows in the other order: top-down rows as WebGL
 * reads them, bottom first, and back. A copy; `data` is not changed.
 */
export function flippedRows(
  data: Uint8Array | Uint8ClampedArray,
  width: number,
  height: number,
): Uint8Array<ArrayBuffer> {
  const row = width * 4;
  const out = new Uint8Array(row * height);
  for (let y = 0; y < height; y++) {
    out.set(data.subarray((height - 1 - y) * row, (height - y) * row), y * row);
  }
  return out;
}

/** {@link flippedRows} in place: `data`'s own rows turned over, no second array. */
export function flipRowsInPlace(data: Uint8Array, width: number, height: number): Uint8Array {
  const row = width * 4;
  const spare = new Uint8Array(row);
  for (let top = 0, bottom = height - 1; top < bottom; top++, bottom--) {
    const a = top * row;
    const b = bottom * row;
    spare.set(data.subarray(a, a + row));
    data.copyWithin(a, b, b + row);
    data.set(spare, b);
  }
  return data;
}

/**
 * A decoded image as a colour texture: sRGB, mipmapped, repeating (the engine's default for
 * `map`). The texture takes `image.data` and turns its rows over in place (top to bottom as
 * decoded, bottom first after), as WebGL reads them: with uv = (s, 1 - t) (stToUV), t = 0 then
 * samples the image's top row, as in the game. Flipped here, not by UNPACK_FLIP_Y_WEBGL at
 * upload, which Chrome does on the page's thread for 4-9 ms a 512 x 512 image (0.05-0.4 ms
 * here; a flipped copy costs 1-3 ms of fresh memory).
 */
export function imageTexture(image: DecodedImage, options: ImageTextureOptions = {}): DataTexture {
  const wrap = options.clamp ? ClampToEdgeWrapping : RepeatWrapping;
  const texture = new DataTexture(
    flipRowsInPlace(image.data, image.width, image.height),
    image.width,
    image.height,
    RGBAFormat,
    UnsignedByteType,
    undefined,
    wrap,
    wrap,
    LinearFilter,
    LinearMipmapLinearFilter,
    1,
    SRGBColorSpace,
  );
  texture.flipY = false;
  texture.generateMipmaps = true;
  texture.unpackAlignment = 1;
  texture.name = options.name ?? '';
  texture.needsUpdate = true;
  return texture;
}
