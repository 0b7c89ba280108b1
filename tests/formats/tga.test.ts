import { describe, expect, it } from 'vitest';
import { ImageError, type ImageErrorCode } from '../../src/formats/image.js';
import { decodeTGA, readTGAHeader, TGA_DEFAULTS, TGA_TOP_DOWN } from '../../src/formats/tga.js';
import { caught } from '../utils/errors.js';
import { FUZZ_SEED, prng } from '../utils/fuzz.js';

interface TGAFixture {
  type: number;
  bits: number;
  width: number;
  height: number;
  /** Pixel bytes exactly as stored (BGR or BGRA, bottom row first), or RLE packets. */
  body: number[];
  descriptor?: number;
  id?: number[];
  colorMapType?: number;
  trailer?: number[];
}

/** An 18-byte header, an optional image ID, the body and an optional trailer. */
function tga(f: TGAFixture): Uint8Array {
  const id = f.id ?? [];
  const header = [
    id.length,
    f.colorMapType ?? 0,
    f.type,
    0,
    0,
    0,
    0,
    0,
    0,
    0,
    0,
    0,
    f.width & 0xff,
    f.width >> 8,
    f.height & 0xff,
    f.height >> 8,
    f.bits,
    f.descriptor ?? 0,
  ];
  return new Uint8Array([...header, ...id, ...f.body, ...(f.trailer ?? [])]);
}

/** RGBA rows top to bottom, as decodeTGA returns them. */
const rgba = (...pixels: [number, number, number, number][]): number[] => pixels.flat();

const RED: [number, number, number, number] = [255, 0, 0, 255];
const GREEN: [number, number, number, number] = [0, 255, 0, 255];
const BLUE: [number, number, number, number] = [0, 0, 255, 255];
const WHITE: [number, number, number, number] = [255, 255, 255, 255];
/** Stored BGR of the colours above. */
const bgr = ([r, g, b]: [number, number, number, number]): number[] => [b, g, r];
const bgra = ([r, g, b]: [number, number, number, number], a: number): number[] => [b, g, r, a];

// A 2×2 picture: top row red, green; bottom row blue, white. Stored bottom row first.
const PICTURE = rgba(RED, GREEN, BLUE, WHITE);
const STORED_24 = [...bgr(BLUE), ...bgr(WHITE), ...bgr(RED), ...bgr(GREEN)];

function codeOf(bytes: Uint8Array, options = {}): ImageErrorCode {
  return caught(() => decodeTGA(bytes, 'x.tga', options), ImageError).code;
}

describe('decodeTGA', () => {
  it('reads 24-bit true colour bottom-up into RGBA rows top to bottom', () => {
    const img = decodeTGA(tga({ type: 2, bits: 24, width: 2, height: 2, body: STORED_24 }));
    expect([img.width, img.height]).toEqual([2, 2]);
    expect([...img.data]).toEqual(PICTURE);
    expect(img.header.topDown).toBe(false);
  });

  it('keeps 32-bit alpha', () => {
    const body = [...bgra(BLUE, 10), ...bgra(WHITE, 20), ...bgra(RED, 30), ...bgra(GREEN, 40)];
    const img = decodeTGA(tga({ type: 2, bits: 32, width: 2, height: 2, body, descriptor: 8 }));
    expect([...img.data]).toEqual([255, 0, 0, 30, 0, 255, 0, 40, 0, 0, 255, 10, 255, 255, 255, 20]);
  });

  it('ignores the top-down bit, as the engine does, and reports it', () => {
    const plain = decodeTGA(tga({ type: 2, bits: 24, width: 2, height: 2, body: STORED_24 }));
    for (const descriptor of [TGA_TOP_DOWN, TGA_TOP_DOWN | 0x10 | 8]) {
      const bytes = tga({ type: 2, bits: 24, width: 2, height: 2, body: STORED_24, descriptor });
      const img = decodeTGA(bytes);
      expect(img.header.topDown).toBe(true);
      expect(img.data).toEqual(plain.data);
    }
    const rle = tga({
      type: 10,
      bits: 24,
      width: 2,
      height: 2,
      body: [0x03, ...STORED_24],
      descriptor: TGA_TOP_DOWN,
    });
    expect([...decodeTGA(rle).data]).toEqual(PICTURE);
  });

  it('reads 8-bit grey (type 3) with alpha 255', () => {
    const img = decodeTGA(tga({ type: 3, bits: 8, width: 3, height: 1, body: [0, 128, 255] }));
    expect([...img.data]).toEqual([0, 0, 0, 255, 128, 128, 128, 255, 255, 255, 255, 255]);
  });

  it('reads type 3 at 24 bits as colour, as the engine does', () => {
    const img = decodeTGA(tga({ type: 3, bits: 24, width: 2, height: 2, body: STORED_24 }));
    expect([...img.data]).toEqual(PICTURE);
  });

  it('skips the image ID and ignores a trailer', () => {
    const bytes = tga({
      type: 2,
      bits: 24,
      width: 2,
      height: 2,
      body: STORED_24,
      id: [1, 2, 3, 4, 5],
      trailer: [...'TRUEVISION-XFILE.\0'].map((c) => c.charCodeAt(0)),
    });
    expect([...decodeTGA(bytes).data]).toEqual(PICTURE);
  });

  it('reads 24-bit run-length packets, runs and raw, across rows', () => {
    // 3×2: bottom row blue, blue, blue; top row blue, red, green. One run of 4 blues spans rows.
    const body = [0x83, ...bgr(BLUE), 0x01, ...bgr(RED), ...bgr(GREEN)];
    const img = decodeTGA(tga({ type: 10, bits: 24, width: 3, height: 2, body }));
    expect([...img.data]).toEqual(rgba(BLUE, RED, GREEN, BLUE, BLUE, BLUE));
  });

  it('reads 32-bit run-length packets with their alpha', () => {
    const body = [0x81, ...bgra(RED, 7), 0x01, ...bgra(GREEN, 8), ...bgra(BLUE, 9)];
    const img = decodeTGA(tga({ type: 10, bits: 32, width: 2, height: 2, body }));
    // Stored order: red, red (bottom row), green, blue (top row).
    expect([...img.data]).toEqual([0, 255, 0, 8, 0, 0, 255, 9, 255, 0, 0, 7, 255, 0, 0, 7]);
  });

  it('decodes run-length and raw encodings of one picture identically', () => {
    const rand = prng(FUZZ_SEED);
    const width = 13;
    const height = 7;
    const pixels = Array.from({ length: width * height }, () =>
      rand() < 0.5 ? [1, 2, 3, 4] : [Math.floor(rand() * 256), 9, 8, Math.floor(rand() * 256)],
    );
    const raw = decodeTGA(tga({ type: 2, bits: 32, width, height, body: pixels.flat() }));
    const body: number[] = [];
    for (let i = 0; i < pixels.length; ) {
      let n = 1;
      while (i + n < pixels.length && n < 128 && pixels[i + n].join() === pixels[i].join()) n++;
      if (n > 1) body.push(0x80 | (n - 1), ...pixels[i]);
      else body.push(0, ...pixels[i]);
      i += n;
    }
    const rle = decodeTGA(tga({ type: 10, bits: 32, width, height, body }));
    expect(rle.data, `seed ${FUZZ_SEED}`).toEqual(raw.data);
  });

  it('refuses the types and depths the engine refuses', () => {
    const body = STORED_24;
    expect(codeOf(tga({ type: 1, bits: 8, width: 2, height: 2, body }))).toBe('UNSUPPORTED_TYPE');
    expect(codeOf(tga({ type: 9, bits: 8, width: 2, height: 2, body }))).toBe('UNSUPPORTED_TYPE');
    expect(codeOf(tga({ type: 11, bits: 8, width: 2, height: 2, body }))).toBe('UNSUPPORTED_TYPE');
    expect(codeOf(tga({ type: 0, bits: 24, width: 2, height: 2, body }))).toBe('UNSUPPORTED_TYPE');
    expect(codeOf(tga({ type: 2, bits: 24, width: 2, height: 2, body, colorMapType: 1 }))).toBe(
      'COLOR_MAP',
    );
    for (const [type, bits] of [
      [2, 16],
      [2, 8],
      [10, 8],
      [10, 16],
      [3, 16],
    ]) {
      expect(codeOf(tga({ type, bits, width: 2, height: 2, body })), `${type}/${bits}`).toBe(
        'UNSUPPORTED_PIXEL_SIZE',
      );
    }
    const e = caught(() => decodeTGA(tga({ type: 9, bits: 8, width: 1, height: 1, body })), Error);
    expect(e.message).toMatch(/colour-mapped/);
  });

  it('refuses a zero size and sizes over the limits before allocating', () => {
    expect(codeOf(tga({ type: 2, bits: 24, width: 0, height: 2, body: [] }))).toBe('BAD_SIZE');
    expect(codeOf(tga({ type: 2, bits: 24, width: 2, height: 0, body: [] }))).toBe('BAD_SIZE');
    const huge = tga({ type: 2, bits: 32, width: 65535, height: 65535, body: [] });
    expect(codeOf(huge)).toBe('TOO_LARGE');
    // 8192 × 4096 passes the per-side limit but not the 16 Mi pixel limit.
    expect(codeOf(tga({ type: 10, bits: 32, width: 8192, height: 4096, body: [] }))).toBe(
      'TOO_LARGE',
    );
    expect(TGA_DEFAULTS).toEqual({ maxWidth: 8192, maxHeight: 8192, maxPixels: 16 * 1024 * 1024 });
    const small = tga({ type: 2, bits: 24, width: 2, height: 2, body: STORED_24 });
    expect(codeOf(small, { maxWidth: 1 })).toBe('TOO_LARGE');
    expect(codeOf(small, { maxPixels: 3 })).toBe('TOO_LARGE');
    expect(decodeTGA(small, 'x.tga', { maxPixels: 4 }).width).toBe(2);
    expect(() => decodeTGA(small, 'x.tga', { maxWidth: -1 })).toThrow(RangeError);
  });

  it('refuses truncated files, naming the file and offset', () => {
    const full = tga({ type: 2, bits: 24, width: 2, height: 2, body: STORED_24 });
    expect(codeOf(full.subarray(0, 17))).toBe('TRUNCATED');
    const short = caught(() => decodeTGA(full.subarray(0, full.length - 1), 'a/b.tga'), ImageError);
    expect(short.code).toBe('TRUNCATED');
    expect(short.file).toBe('a/b.tga');
    expect(short.offset).toBe(18);
    expect(short.message).toMatch(/^tga "a\/b\.tga": /);
    const id = tga({ type: 2, bits: 24, width: 1, height: 1, body: [], id: [] });
    id[0] = 200;
    expect(codeOf(id)).toBe('TRUNCATED');
  });

  it('refuses truncated and overrunning run-length data', () => {
    const rle = (body: number[]) => tga({ type: 10, bits: 24, width: 2, height: 2, body });
    expect(codeOf(rle([0x81, ...bgr(RED)]))).toBe('TRUNCATED'); // ends after 2 of 4 pixels
    expect(codeOf(rle([0x83, 1, 2]))).toBe('TRUNCATED'); // run pixel cut short
    expect(codeOf(rle([0x03, ...bgr(RED), ...bgr(RED)]))).toBe('TRUNCATED'); // raw packet cut short
    const over = caught(() => decodeTGA(rle([0x81, 1, 2, 3, 0x82, 4, 5, 6])), ImageError);
    expect(over.code).toBe('RLE_OVERRUN');
    expect(over.offset).toBe(22);
    expect(codeOf(rle([0x04, ...Array(15).fill(0)]))).toBe('RLE_OVERRUN');
    expect(codeOf(rle([0xff, 1, 2, 3]))).toBe('RLE_OVERRUN');
  });

  it('throws only ImageError on mutated and truncated files', () => {
    const rand = prng(FUZZ_SEED);
    const seeds = [
      tga({ type: 2, bits: 24, width: 2, height: 2, body: STORED_24 }),
      tga({ type: 10, bits: 32, width: 3, height: 2, body: [0x85, 1, 2, 3, 4] }),
      tga({ type: 3, bits: 8, width: 4, height: 1, body: [1, 2, 3, 4] }),
    ];
    let decoded = 0;
    for (let i = 0; i < 3000; i++) {
      const bytes = seeds[i % seeds.length].slice(0, 1 + Math.floor(rand() * 40));
      for (let k = Math.floor(rand() * 3); k > 0; k--) {
        bytes[Math.floor(rand() * bytes.length)] = Math.floor(rand() * 256);
      }
      try {
        const img = decodeTGA(bytes, 'fuzz.tga', { maxPixels: 1 << 16 });
        if (img.data.length !== img.width * img.height * 4) throw new Error('bad length');
        decoded++;
      } catch (e) {
        if (!(e instanceof ImageError)) expect(e, `seed ${FUZZ_SEED} case ${i}`).toBe(undefined);
      }
    }
    expect(decoded).toBeGreaterThan(0);
  });
});

describe('readTGAHeader', () => {
  it('reads the fields the engine looks at', () => {
    const bytes = tga({ type: 10, bits: 32, width: 300, height: 2, body: [], descriptor: 0x28 });
    expect(readTGAHeader(bytes)).toEqual({
      idLength: 0,
      colorMapType: 0,
      imageType: 10,
      width: 300,
      height: 2,
      pixelSize: 32,
      descriptor: 0x28,
      topDown: true,
    });
  });
});
