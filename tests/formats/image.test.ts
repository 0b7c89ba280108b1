import { PNG } from 'pngjs';
import { describe, expect, it } from 'vitest';
import {
  checkImageSize,
  IMAGE_LIMIT_DEFAULTS,
  ImageError,
  type ImageErrorCode,
  imageDimensions,
  imageKind,
  sniffImage,
} from '../../src/formats/image.js';
import { caught } from '../utils/errors.js';

function png(width: number, height: number): Uint8Array {
  const image = new PNG({ width, height });
  return new Uint8Array(PNG.sync.write(image));
}

const be16 = (n: number): number[] => [n >> 8, n & 0xff];
/** A marker segment: FF, marker, big-endian length (counting itself), payload. */
const segment = (marker: number, payload: number[]): number[] => [
  0xff,
  marker,
  ...be16(payload.length + 2),
  ...payload,
];
const APP0 = segment(0xe0, [0x4a, 0x46, 0x49, 0x46, 0, 1, 1, 0, 0, 1, 0, 1, 0, 0]);
const DQT = segment(0xdb, [0, ...Array(64).fill(1)]);
const sof = (marker: number, width: number, height: number): number[] =>
  segment(marker, [8, ...be16(height), ...be16(width), 3, 1, 0x22, 0, 2, 0x11, 1, 3, 0x11, 1]);
const SOS = segment(0xda, [3, 1, 0, 2, 0x11, 3, 0x11, 0, 63, 0]);

function jpeg(...parts: number[][]): Uint8Array {
  return new Uint8Array([0xff, 0xd8, ...parts.flat(), 0x12, 0x34, 0xff, 0xd9]);
}

function codeOf(bytes: Uint8Array, kind: 'jpg' | 'png' | 'tga' | undefined): ImageErrorCode {
  return caught(() => imageDimensions(bytes, kind, 'x'), ImageError).code;
}

describe('sniffImage and imageKind', () => {
  const aPng = png(3, 2);
  const aJpeg = jpeg(APP0, sof(0xc0, 5, 4), SOS);
  const aTga = new Uint8Array([0, 0, 2, ...Array(15).fill(0)]);

  it('tells PNG and JPEG by their signatures, TGA by its extension', () => {
    expect(sniffImage(aPng)).toBe('png');
    expect(sniffImage(aJpeg)).toBe('jpg');
    expect(sniffImage(aTga)).toBeUndefined();
    expect(sniffImage(new Uint8Array([0xff, 0xd8]))).toBeUndefined();
    expect(imageKind('a/B.TGA', aTga)).toBe('tga');
    expect(imageKind('a/b.jpg', aJpeg)).toBe('jpg');
    expect(imageKind('a/b.png', aPng)).toBe('png');
    expect(imageKind('a/b.dat', aTga)).toBeUndefined();
    expect(imageKind('a/b.jpg', aTga)).toBeUndefined();
  });

  it('trusts content over a wrong extension, and the extension when no bytes are given', () => {
    expect(imageKind('a/b.tga', aPng)).toBe('png');
    expect(imageKind('a/b.jpg', aPng)).toBe('png');
    expect(imageKind('a/b.JPEG')).toBe('jpg');
    expect(imageKind('a/b.png')).toBe('png');
    expect(imageKind('a/b.tga')).toBe('tga');
    expect(imageKind('a/b')).toBeUndefined();
  });
});

describe('imageDimensions', () => {
  it('reads a PNG IHDR', () => {
    expect(imageDimensions(png(300, 7), 'png')).toEqual({ width: 300, height: 7 });
  });

  it('refuses a PNG with a bad signature, first chunk or IHDR CRC', () => {
    const good = png(4, 4);
    expect(codeOf(good.subarray(0, 20), 'png')).toBe('TRUNCATED');
    const sig = good.slice();
    sig[1] = 0;
    expect(codeOf(sig, 'png')).toBe('BAD_SIGNATURE');
    const type = good.slice();
    type[12] = 0x69;
    expect(codeOf(type, 'png')).toBe('BAD_HEADER');
    const crc = good.slice();
    crc[17] ^= 1;
    const e = caught(() => imageDimensions(crc, 'png', 'icon.png'), ImageError);
    expect([e.code, e.file, e.offset]).toEqual(['BAD_HEADER', 'icon.png', 29]);
  });

  it('finds the JPEG frame header past other segments and fill bytes', () => {
    expect(imageDimensions(jpeg(APP0, sof(0xc0, 640, 480), SOS), 'jpg')).toEqual({
      width: 640,
      height: 480,
    });
    const progressive = jpeg(APP0, [0xff, 0xff], DQT, sof(0xc2, 17, 9), SOS);
    expect(imageDimensions(progressive, 'jpg')).toEqual({ width: 17, height: 9 });
    // DHT (C4) sits in the SOF range but is no frame header.
    const dht = segment(0xc4, [0, ...Array(16).fill(0)]);
    expect(imageDimensions(jpeg(dht, sof(0xc1, 2, 3), SOS), 'jpg')).toEqual({
      width: 2,
      height: 3,
    });
  });

  it('refuses a JPEG without signature, frame header or with a broken segment', () => {
    expect(codeOf(new Uint8Array([0xff, 0xd9]), 'jpg')).toBe('BAD_SIGNATURE');
    expect(codeOf(jpeg(APP0, SOS), 'jpg')).toBe('NO_FRAME');
    expect(codeOf(new Uint8Array([0xff, 0xd8, ...APP0]), 'jpg')).toBe('TRUNCATED');
    expect(codeOf(new Uint8Array([0xff, 0xd8, ...APP0.slice(0, 8)]), 'jpg')).toBe('TRUNCATED');
    expect(codeOf(new Uint8Array([0xff, 0xd8, 0xff, 0xe0, 0, 1]), 'jpg')).toBe('BAD_HEADER');
    expect(codeOf(new Uint8Array([0xff, 0xd8, 0x00]), 'jpg')).toBe('BAD_HEADER');
    expect(codeOf(jpeg(segment(0xc0, [8, 0, 1])), 'jpg')).toBe('BAD_HEADER');
  });

  it('reads a TGA header, and needs a kind', () => {
    const header = [0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x2c, 0x01, 0x40, 0x00, 24, 0];
    expect(imageDimensions(new Uint8Array(header), 'tga')).toEqual({ width: 300, height: 64 });
    expect(codeOf(new Uint8Array(header.slice(0, 10)), 'tga')).toBe('TRUNCATED');
    expect(codeOf(new Uint8Array(header), undefined)).toBe('UNKNOWN_FORMAT');
  });
});

describe('checkImageSize', () => {
  it('applies the limits', () => {
    expect(IMAGE_LIMIT_DEFAULTS).toEqual({
      maxWidth: 8192,
      maxHeight: 8192,
      maxPixels: 16 * 1024 * 1024,
    });
    expect(() => checkImageSize({ width: 4096, height: 4096 })).not.toThrow();
    const code = (w: number, h: number, limits = {}) =>
      caught(() => checkImageSize({ width: w, height: h }, limits, 'f.png'), ImageError).code;
    expect(code(8193, 1)).toBe('TOO_LARGE');
    expect(code(1, 8193)).toBe('TOO_LARGE');
    expect(code(8192, 2049)).toBe('TOO_LARGE');
    expect(code(0, 1)).toBe('BAD_SIZE');
    expect(code(10, 10, { maxPixels: 99 })).toBe('TOO_LARGE');
    expect(() => checkImageSize({ width: 1, height: 1 }, { maxPixels: Number.NaN })).toThrow(
      RangeError,
    );
  });
});
