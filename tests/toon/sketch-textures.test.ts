import { createHash } from 'node:crypto';
import { describe, expect, it } from 'vitest';
import {
  generateSketchTextures,
  meanLuminance,
  packSketchLayers,
  resampleSketchImage,
  SKETCH_TEXTURE_DEFAULTS,
  type SketchImage,
  type SketchTextureOptions,
} from '../../src/toon/sketch-textures.js';

const SEEDS = [1, 2, 99, 2024, -7];

function sha256(images: readonly SketchImage[]): string {
  const hash = createHash('sha256');
  for (const image of images) hash.update(image.data);
  return hash.digest('hex');
}

/** Rec. 709 luma of each texel, 0..255. */
function luma(image: SketchImage): Float64Array {
  const { data } = image;
  const out = new Float64Array(data.length / 4);
  for (let i = 0; i < out.length; i++) {
    out[i] = 0.2126 * data[i * 4] + 0.7152 * data[i * 4 + 1] + 0.0722 * data[i * 4 + 2];
  }
  return out;
}

/** Mean absolute luma difference between columns `a` and `b` (or rows, when `rows`). */
function lineDifference(l: Float64Array, size: number, a: number, b: number, rows: boolean) {
  let sum = 0;
  for (let i = 0; i < size; i++) {
    sum += rows
      ? Math.abs(l[a * size + i] - l[b * size + i])
      : Math.abs(l[i * size + a] - l[i * size + b]);
  }
  return sum / size;
}

/** The luma difference across the wrap seam, and the mean one between neighbouring lines. */
function seamAndInterior(l: Float64Array, size: number, rows: boolean) {
  let interior = 0;
  for (let i = 0; i + 1 < size; i++) interior += lineDifference(l, size, i, i + 1, rows);
  return { seam: lineDifference(l, size, size - 1, 0, rows), interior: interior / (size - 1) };
}

/**
 * Autocorrelation of the luma at a shift of `size / 16` texels, for directions 0°, 5°, … 175°
 * (counter-clockwise from +x, y up): strokes correlate along their length, so a hatched image
 * peaks at its stroke direction and a cross-hatched one at two.
 */
function directionalCorrelation(image: SketchImage): number[] {
  const size = image.width;
  const l = luma(image);
  const mean = l.reduce((a, b) => a + b, 0) / l.length;
  let variance = 0;
  for (let i = 0; i < l.length; i++) {
    l[i] -= mean;
    variance += l[i] * l[i];
  }
  const r = size / 16;
  const out: number[] = [];
  for (let deg = 0; deg < 180; deg += 5) {
    const sx = Math.round(r * Math.cos((deg * Math.PI) / 180));
    const sy = Math.round(-r * Math.sin((deg * Math.PI) / 180));
    let c = 0;
    for (let y = 0; y < size; y++) {
      const row = (((y + sy) % size) + size) % size;
      for (let x = 0; x < size; x++) {
        c += l[y * size + x] * l[row * size + ((((x + sx) % size) + size) % size)];
      }
    }
    out.push(c / variance);
  }
  return out;
}

/** The strongest direction, and the strongest at least 40° from it, with their correlations. */
function twoStrongestDirections(image: SketchImage) {
  const profile = directionalCorrelation(image);
  const first = profile.indexOf(Math.max(...profile));
  let second = -1;
  profile.forEach((c, i) => {
    const apart = Math.min(Math.abs(i - first), profile.length - Math.abs(i - first));
    if (apart >= 8 && (second < 0 || c > profile[second])) second = i;
  });
  const apart = Math.min(Math.abs(second - first), profile.length - Math.abs(second - first)) * 5;
  return { ratio: profile[second] / profile[first], apart };
}

describe('SKETCH_TEXTURE_DEFAULTS', () => {
  it('is four 256² textures, seed 1, graphite on warm paper, frozen', () => {
    expect(SKETCH_TEXTURE_DEFAULTS).toEqual({
      buckets: 4,
      size: 256,
      seed: 1,
      paper: [247, 243, 232],
      ink: [52, 52, 58],
    });
    expect(Object.isFrozen(SKETCH_TEXTURE_DEFAULTS)).toBe(true);
    expect(Object.isFrozen(SKETCH_TEXTURE_DEFAULTS.paper)).toBe(true);
  });

  it('are what no options give', () => {
    const images = generateSketchTextures();
    expect(images).toHaveLength(4);
    expect(sha256(images)).toBe(sha256(generateSketchTextures({ ...SKETCH_TEXTURE_DEFAULTS })));
    for (const image of images) {
      expect(image.width).toBe(256);
      expect(image.height).toBe(256);
      expect(image.data).toBeInstanceOf(Uint8Array);
      expect(image.data.length).toBe(256 * 256 * 4);
      for (let i = 3; i < image.data.length; i += 4) if (image.data[i] !== 255) throw i;
    }
  });
});

describe('generateSketchTextures', () => {
  it('gives the same bytes for the same options, other bytes for another seed', () => {
    const options = { buckets: 5, size: 64, seed: 42 };
    const hash = sha256(generateSketchTextures(options));
    expect(sha256(generateSketchTextures(options))).toBe(hash);
    const others = new Set(
      SEEDS.map((seed) => sha256(generateSketchTextures({ ...options, seed }))),
    );
    expect(others.size).toBe(SEEDS.length);
    expect(others.has(hash)).toBe(false);
  });

  it('has not changed its bytes (update the hash only for an intended change)', () => {
    const images = generateSketchTextures({ buckets: 3, size: 32, seed: 7 });
    expect(sha256(images)).toBe('b7858b35278f7fda640d02dafa675c2f0a2b4c79ea56e50a1dd4e9240de1934e');
    expect([...images[0].data.subarray(0, 8)]).toEqual([92, 92, 94, 255, 108, 107, 108, 255]);
  });

  it('uses the paper and ink colours: bare paper is the paper, and no texel is past the ink', () => {
    const paper: [number, number, number] = [255, 250, 200];
    const ink: [number, number, number] = [20, 40, 90];
    const [dark, light] = generateSketchTextures({ buckets: 2, size: 64, paper, ink });
    expect([...light.data.subarray(0, 4)]).toEqual([...paper, 255]);
    for (const image of [dark, light]) {
      for (let i = 0; i < image.data.length; i += 4) {
        for (let c = 0; c < 3; c++) {
          const v = image.data[i + c];
          if (v > Math.max(paper[c], ink[c]) || v < Math.min(paper[c], ink[c])) throw i + c;
        }
      }
    }
  });

  it('tiles: across the wrap seam a texture changes no more than between neighbouring lines', () => {
    for (const seed of SEEDS.slice(0, 3)) {
      generateSketchTextures({ buckets: 8, seed }).forEach((image, k) => {
        const l = luma(image);
        for (const rows of [false, true]) {
          const { seam, interior } = seamAndInterior(l, 256, rows);
          const where = `seed ${seed}, bucket ${k}, ${rows ? 'rows' : 'columns'}`;
          expect(seam / interior, where).toBeLessThan(1.5);
        }
      });
    }
  });

  it('tiles at small sizes too, where one line is a noisy sample: summed over buckets and seeds', () => {
    for (const size of [16, 32, 64]) {
      let seams = 0;
      let interiors = 0;
      for (const seed of SEEDS) {
        for (const image of generateSketchTextures({ buckets: 8, size, seed })) {
          for (const rows of [false, true]) {
            const { seam, interior } = seamAndInterior(luma(image), size, rows);
            seams += seam;
            interiors += interior;
          }
        }
      }
      expect(seams / interiors, `size ${size}`).toBeLessThan(1.15);
    }
  });

  it('would see a seam: a window cut from a larger texture fails the tiling check', () => {
    const [big] = generateSketchTextures({ buckets: 4, size: 512 });
    const l = luma(big);
    const window = new Float64Array(256 * 256);
    for (let y = 0; y < 256; y++) {
      for (let x = 0; x < 256; x++) window[y * 256 + x] = l[(y + 37) * 512 + x + 91];
    }
    const { seam, interior } = seamAndInterior(window, 256, false);
    expect(seam / interior).toBeGreaterThan(1.5);
  });

  it('darkens strictly from bucket N-1 to bucket 0, at least 0.04 a step, for N = 2..8', () => {
    for (let buckets = 2; buckets <= 8; buckets++) {
      for (const seed of SEEDS) {
        for (const size of [16, 64, 256]) {
          if (size === 256 && seed !== 1) continue;
          const l = generateSketchTextures({ buckets, size, seed }).map(meanLuminance);
          for (let k = 0; k + 1 < buckets; k++) {
            expect(
              l[k + 1] - l[k],
              `N ${buckets}, seed ${seed}, size ${size}, step ${k}`,
            ).toBeGreaterThanOrEqual(0.04);
          }
        }
      }
    }
  });

  it('keeps the lightest bucket nearly paper and makes the darkest mostly ink', () => {
    for (const buckets of [2, 4, 8]) {
      const images = generateSketchTextures({ buckets, size: 128 });
      const lightest = images[buckets - 1];
      const paperLuma = meanLuminance({
        width: 1,
        height: 1,
        data: new Uint8Array([...SKETCH_TEXTURE_DEFAULTS.paper, 255]),
      });
      expect(meanLuminance(lightest)).toBeGreaterThan(paperLuma - 0.04);
      let bare = 0;
      for (let i = 0; i < lightest.data.length; i += 4) {
        if (lightest.data[i + 1] === SKETCH_TEXTURE_DEFAULTS.paper[1]) bare++;
      }
      expect(bare / (lightest.data.length / 4)).toBeGreaterThan(0.8);
      expect(meanLuminance(images[0])).toBeLessThan(0.45);
    }
  });

  it('nests the tones: no texel of a darker bucket is lighter than in the next lighter one', () => {
    for (const buckets of [2, 5, 8]) {
      for (const seed of SEEDS.slice(0, 2)) {
        const images = generateSketchTextures({ buckets, size: 64, seed });
        for (let k = 0; k + 1 < buckets; k++) {
          const darker = images[k].data;
          const lighter = images[k + 1].data;
          for (let i = 0; i < darker.length; i++) {
            if (darker[i] > lighter[i]) {
              throw new Error(`N ${buckets}, seed ${seed}: bucket ${k} byte ${i} is lighter`);
            }
          }
        }
      }
    }
  });

  it.each([2, 4, 5, 8])(
    'cross-hatches the darkest (and from 5 on the second darkest) bucket, N = %i',
    (buckets) => {
      for (const seed of SEEDS.slice(0, 2)) {
        generateSketchTextures({ buckets, seed }).forEach((image, k) => {
          const { ratio, apart } = twoStrongestDirections(image);
          const where = `seed ${seed}, bucket ${k}`;
          if (k === 0 || (k === 1 && buckets >= 5)) {
            expect(ratio, where).toBeGreaterThan(0.35);
            expect(apart, where).toBeGreaterThanOrEqual(60);
          } else {
            expect(ratio, where).toBeLessThan(0.2);
          }
        });
      }
    },
  );

  it.each<[SketchTextureOptions, RegExp]>([
    [{ buckets: 1 }, /buckets must be an integer in 2\.\.8, got 1/],
    [{ buckets: 9 }, /buckets must be an integer in 2\.\.8, got 9/],
    [{ buckets: 2.5 }, /buckets must be an integer/],
    [{ buckets: Number.NaN }, /buckets must be an integer in 2\.\.8, got NaN/],
    [{ size: 8 }, /size must be a power of two in 16\.\.1024, got 8/],
    [{ size: 2048 }, /size must be a power of two in 16\.\.1024, got 2048/],
    [{ size: 100 }, /size must be a power of two in 16\.\.1024, got 100/],
    [{ size: 16.5 }, /size must be a power of two/],
    [{ seed: 1.5 }, /seed must be an integer, got 1.5/],
    [{ seed: Number.POSITIVE_INFINITY }, /seed must be an integer/],
    [{ paper: [256, 0, 0] }, /paper\[0\] = 256 is outside 0\.\.255/],
    [{ ink: [0, -1, 0] }, /ink\[1\] = -1 is outside 0\.\.255/],
    [{ ink: [0, 0, Number.NaN] }, /ink\[2\] = NaN is outside 0\.\.255/],
    [{ paper: [1, 2] as unknown as [number, number, number] }, /paper must be three numbers/],
  ])('rejects %j', (options, message) => {
    expect(() => generateSketchTextures(options)).toThrow(RangeError);
    expect(() => generateSketchTextures(options)).toThrow(message);
  });
});

describe('resampleSketchImage', () => {
  it('enlarges bilinearly with wrap-around', () => {
    // 2x2: black, white / white, black. Texel (0, 0) of 16² samples at (-0.4375, -0.4375).
    const image: SketchImage = {
      width: 2,
      height: 2,
      data: new Uint8Array([0, 0, 0, 255, 200, 100, 50, 255, 200, 100, 50, 255, 0, 0, 0, 255]),
    };
    const big = resampleSketchImage(image, 16);
    expect(big.width).toBe(16);
    expect(big.height).toBe(16);
    expect(big.data.length).toBe(16 * 16 * 4);
    // Weight of the far (wrapped) texel is 0.4375 on each axis.
    const w = 0.4375;
    const white = w * (1 - w) * 2;
    expect([...big.data.subarray(0, 4)]).toEqual([
      Math.round(200 * white),
      Math.round(100 * white),
      Math.round(50 * white),
      255,
    ]);
    // Texel (4, 4) samples (0.0625, 0.0625): mostly the black texel (0, 0).
    const at = (4 * 16 + 4) * 4;
    const near = 0.0625 * (1 - 0.0625) * 2;
    expect(big.data[at]).toBe(Math.round(200 * near));
  });

  it('shrinks by averaging areas, and keeps a uniform image uniform', () => {
    const size = 32;
    const data = new Uint8Array(size * size * 4);
    for (let y = 0; y < size; y++) {
      for (let x = 0; x < size; x++)
        data.set([(x % 2) * 200, y % 2 ? 100 : 0, 7, 255], (y * size + x) * 4);
    }
    const small = resampleSketchImage({ width: size, height: size, data }, 16);
    for (let i = 0; i < small.data.length; i += 4) {
      expect([...small.data.subarray(i, i + 4)]).toEqual([100, 50, 7, 255]);
    }
    const thirds = resampleSketchImage({ width: size, height: size, data }, 12);
    for (let i = 0; i < thirds.data.length; i += 4) expect(thirds.data[i + 2]).toBe(7);
  });

  it('stretches a non-square image to a square, and copies one already that size', () => {
    const data = new Uint8ClampedArray(4 * 2 * 4).fill(90);
    const square = resampleSketchImage({ width: 4, height: 2, data }, 8);
    expect(square.data.length).toBe(8 * 8 * 4);
    expect(square.data.every((v) => v === 90)).toBe(true);
    const same = { width: 2, height: 2, data: new Uint8Array(16).fill(3) };
    const copy = resampleSketchImage(same, 2);
    expect(copy.data).toEqual(same.data);
    expect(copy.data).not.toBe(same.data);
  });

  it('keeps generated textures tileable and their tone', () => {
    const [image] = generateSketchTextures({ buckets: 2, size: 64 });
    for (const size of [32, 100]) {
      const resized = resampleSketchImage(image, size);
      expect(meanLuminance(resized)).toBeCloseTo(meanLuminance(image), 2);
    }
  });

  it('rejects a malformed image or size', () => {
    const image = { width: 2, height: 2, data: new Uint8Array(16) };
    expect(() => resampleSketchImage({ ...image, data: new Uint8Array(12) }, 4)).toThrow(
      /resampleSketchImage: 12 bytes given for a 2x2 RGBA image \(want 16\)/,
    );
    expect(() => resampleSketchImage({ ...image, width: 0 }, 4)).toThrow(/image size 0x2/);
    expect(() => resampleSketchImage(image, 0)).toThrow(
      /size must be an integer in 1\.\.4096, got 0/,
    );
    expect(() => resampleSketchImage(image, 4.5)).toThrow(/got 4.5/);
    expect(() => resampleSketchImage(image, 5000)).toThrow(RangeError);
    const wrong = { ...image, data: [0, 0, 0, 0] as unknown as Uint8Array };
    expect(() => resampleSketchImage(wrong, 4)).toThrow(TypeError);
  });
});

describe('packSketchLayers', () => {
  it('puts layer after layer, rows top to bottom, resampling images of another size', () => {
    const images = generateSketchTextures({ buckets: 3, size: 32 });
    const odd: SketchImage = { width: 16, height: 8, data: new Uint8Array(16 * 8 * 4).fill(128) };
    const packed = packSketchLayers([...images, odd], 32);
    const layer = 32 * 32 * 4;
    expect(packed).toBeInstanceOf(Uint8Array);
    expect(packed.length).toBe(layer * 4);
    images.forEach((image, k) => {
      expect(packed.subarray(k * layer, (k + 1) * layer)).toEqual(image.data);
    });
    expect(packed.subarray(3 * layer)).toEqual(resampleSketchImage(odd, 32).data);
    // Texel (x 5, y 3) of layer 1.
    const at = layer + (3 * 32 + 5) * 4;
    expect([...packed.subarray(at, at + 4)]).toEqual([
      ...images[1].data.subarray((3 * 32 + 5) * 4, (3 * 32 + 5) * 4 + 4),
    ]);
  });

  it('resamples every layer to a smaller size', () => {
    const images = generateSketchTextures({ buckets: 2, size: 64 });
    const packed = packSketchLayers(images, 16);
    expect(packed.length).toBe(16 * 16 * 4 * 2);
    expect(packed.subarray(16 * 16 * 4)).toEqual(resampleSketchImage(images[1], 16).data);
  });

  it('rejects no images, a bad size or a malformed image, naming it', () => {
    expect(() => packSketchLayers([], 16)).toThrow(/packSketchLayers: no images given/);
    const good = { width: 1, height: 1, data: new Uint8Array(4) };
    expect(() => packSketchLayers([good], -1)).toThrow(/size must be an integer/);
    const bad = { width: 2, height: 1, data: new Uint8Array(4) };
    expect(() => packSketchLayers([good, bad], 4)).toThrow(
      /packSketchLayers: images\[1\]: 4 bytes/,
    );
  });
});

describe('meanLuminance', () => {
  it('weighs the sRGB bytes by Rec. 709 and ignores alpha', () => {
    const image = (rgba: number[]) => ({ width: 1, height: 1, data: new Uint8Array(rgba) });
    expect(meanLuminance(image([255, 255, 255, 0]))).toBeCloseTo(1, 12);
    expect(meanLuminance(image([0, 0, 0, 255]))).toBe(0);
    expect(meanLuminance(image([255, 0, 0, 255]))).toBeCloseTo(0.2126, 12);
    expect(meanLuminance(image([0, 255, 0, 255]))).toBeCloseTo(0.7152, 12);
    expect(meanLuminance(image([0, 0, 255, 255]))).toBeCloseTo(0.0722, 12);
    const two = { width: 2, height: 1, data: new Uint8Array([255, 255, 255, 255, 0, 0, 0, 255]) };
    expect(meanLuminance(two)).toBeCloseTo(0.5, 12);
  });

  it('rejects a malformed image', () => {
    expect(() => meanLuminance({ width: 3, height: 1, data: new Uint8Array(8) })).toThrow(
      /meanLuminance: 8 bytes given for a 3x1/,
    );
  });
});
