import { NearestFilter, SRGBColorSpace } from 'three';
import { describe, expect, it } from 'vitest';
import { createRampTexture, updateRampTexture } from '../../src/three/ramp-texture.js';
import {
  AVERAGE_COLOR_DEFAULTS,
  averageColor,
  buildRamp,
  darkestTone,
  linearToSrgb,
  RAMP_DEFAULTS,
  type RampOptions,
  rampTexel,
  rampTone,
  resolveRampOptions,
  srgbToLinear,
  toneColor,
} from '../../src/toon/ramp.js';

const HALF_LIGHT = linearToSrgb(0.5);

/** Texel `i` of RGBA8 ramp texels. */
function texel(texels: Uint8Array, i: number): number[] {
  return [...texels.subarray(i * 4, i * 4 + 4)];
}

describe('sRGB transfer', () => {
  it('round-trips every byte and encodes half the light as ~0.735', () => {
    for (let b = 0; b < 256; b++)
      expect(linearToSrgb(srgbToLinear(b / 255))).toBeCloseTo(b / 255, 12);
    expect(HALF_LIGHT).toBeCloseTo(0.7354, 4);
  });
});

describe('averageColor', () => {
  it('averages in linear light: black and white give sRGB ~0.735, not 0.5', () => {
    const rgba = new Uint8Array([0, 0, 0, 255, 255, 255, 255, 255]);
    for (const c of averageColor(rgba, 2, 1)) expect(c).toBeCloseTo(HALF_LIGHT, 12);
  });

  it('weighs texels by alpha, so transparent texels do not darken the colour', () => {
    // 2x2: opaque red, opaque blue, transparent green, transparent black.
    const rgba = new Uint8Array([255, 0, 0, 255, 0, 0, 255, 255, 0, 255, 0, 0, 0, 0, 0, 0]);
    const [r, g, b] = averageColor(rgba, 2, 2);
    expect(r).toBeCloseTo(HALF_LIGHT, 12);
    expect(g).toBe(0);
    expect(b).toBeCloseTo(HALF_LIGHT, 12);
  });

  it('weighs partial alpha proportionally', () => {
    // Black at alpha 1 and white at alpha 1/3: linear (1/3) / (4/3) = 0.25.
    const rgba = new Uint8Array([0, 0, 0, 255, 255, 255, 255, 85]);
    expect(averageColor(rgba, 1, 2)[0]).toBeCloseTo(linearToSrgb(0.25), 12);
  });

  it('ignores alpha when asked (Quake implicit shaders are opaque)', () => {
    const rgba = new Uint8Array([255, 0, 0, 255, 0, 0, 255, 255, 0, 255, 0, 0, 255, 255, 255, 0]);
    for (const c of averageColor(rgba, 2, 2, { ignoreAlpha: true })) {
      expect(c).toBeCloseTo(HALF_LIGHT, 12);
    }
  });

  it('returns a uniform image its own colour', () => {
    const rgba = new Uint8Array(16 * 4);
    for (let i = 0; i < rgba.length; i += 4) rgba.set([200, 100, 7, 255], i);
    const color = averageColor(rgba, 4, 4);
    [200, 100, 7].forEach((byte, i) => {
      expect(color[i]).toBeCloseTo(byte / 255, 12);
    });
  });

  it('gives the documented fallback for a fully transparent image', () => {
    const rgba = new Uint8ClampedArray([10, 20, 30, 0, 40, 50, 60, 0]);
    expect(averageColor(rgba, 2, 1)).toEqual([1, 1, 1]);
    expect(AVERAGE_COLOR_DEFAULTS.transparentFallback).toEqual([1, 1, 1]);
    expect(averageColor(rgba, 2, 1, { transparentFallback: [0.5, 0.25, 0] })).toEqual([
      0.5, 0.25, 0,
    ]);
  });

  it('rejects an empty image or a wrong byte count', () => {
    expect(() => averageColor(new Uint8Array(0), 0, 0)).toThrow(RangeError);
    expect(() => averageColor(new Uint8Array(12), 2, 2)).toThrow(/12 bytes given for a 2x2/);
  });
});

describe('resolveRampOptions', () => {
  it('defaults to two tones switching at 0.5, factor 0.5, 256 texels', () => {
    expect(resolveRampOptions()).toEqual(RAMP_DEFAULTS);
    expect(RAMP_DEFAULTS).toEqual({ tones: 2, thresholds: [0.5], shadingFactor: 0.5, size: 256 });
  });

  it('spaces omitted thresholds evenly', () => {
    expect(resolveRampOptions({ tones: 4 }).thresholds).toEqual([0.25, 0.5, 0.75]);
  });

  it.each<[RampOptions, RegExp]>([
    [{ tones: 1 }, /tones must be an integer in 2\.\.8, got 1/],
    [{ tones: 9 }, /tones must be an integer in 2\.\.8, got 9/],
    [{ tones: 2.5 }, /tones must be an integer/],
    [{ tones: 3, thresholds: [0.5] }, /3 tones need 2 thresholds, got 1/],
    [{ thresholds: [0.2, 0.4] }, /2 tones need 1 thresholds, got 2/],
    [{ tones: 3, thresholds: [0.6, 0.4] }, /strictly ascending.*thresholds\[1\] = 0.4 follows 0.6/],
    [{ tones: 3, thresholds: [0.5, 0.5] }, /strictly ascending/],
    [{ thresholds: [1.5] }, /thresholds\[0\] = 1.5 is outside \[0, 1\]/],
    [{ thresholds: [Number.NaN] }, /thresholds\[0\] = NaN/],
    [{ shadingFactor: 1.5 }, /shadingFactor must be in \[0, 1\]/],
    [{ shadingFactor: -0.1 }, /shadingFactor/],
    [{ size: 1 }, /size must be an integer in 2\.\.4096, got 1/],
    [{ size: 5000 }, /size must be an integer/],
    [{ size: 16.5 }, /size must be an integer/],
  ])('rejects %j', (options, message) => {
    expect(() => resolveRampOptions(options)).toThrow(RangeError);
    expect(() => resolveRampOptions(options)).toThrow(message);
    expect(() => buildRamp([1, 1, 1], options)).toThrow(message);
  });
});

describe('buildRamp', () => {
  const color: [number, number, number] = [200 / 255, 120 / 255, 40 / 255];

  it('holds the colour as the lit tone and the colour times the factor in linear light past 0.5', () => {
    const texels = buildRamp(color);
    expect(texels.length).toBe(256 * 4);
    const dark = toneColor(color, 1, 0.5).map((c) => Math.round(c * 255));
    for (let i = 0; i < 256; i++) {
      expect(texel(texels, i)).toEqual(i < 128 ? [...dark, 255] : [200, 120, 40, 255]);
    }
    const linear = color.map(srgbToLinear);
    toneColor(color, 1, 0.5).forEach((c, i) => {
      expect(srgbToLinear(c)).toBeCloseTo(linear[i] * 0.5, 12);
    });
  });

  it('darkens tone k by factor ** k', () => {
    const options = { tones: 3, thresholds: [0.3, 0.7], shadingFactor: 0.5, size: 10 };
    const texels = buildRamp([1, 1, 1], options);
    const byte = (k: number) => Math.round(linearToSrgb(0.5 ** k) * 255);
    const expected = [2, 2, 2, 1, 1, 1, 1, 0, 0, 0].map((k) => [byte(k), byte(k), byte(k), 255]);
    expect(Array.from({ length: 10 }, (_, i) => texel(texels, i))).toEqual(expected);
  });

  it('is all black past the first threshold with factor 0, and flat with factor 1', () => {
    const black = buildRamp(color, { shadingFactor: 0, size: 4 });
    expect(texel(black, 0)).toEqual([0, 0, 0, 255]);
    expect(texel(black, 3)).toEqual([200, 120, 40, 255]);
    const flat = buildRamp(color, { shadingFactor: 1, size: 4 });
    for (let i = 0; i < 4; i++) expect(texel(flat, i)).toEqual([200, 120, 40, 255]);
  });

  it('rejects a colour outside [0, 1]', () => {
    expect(() => buildRamp([1.2, 0, 0])).toThrow(/color\[0\] = 1.2 is outside \[0, 1\]/);
  });
});

describe('rampTone', () => {
  it('switches at the threshold, the threshold itself on the lit side', () => {
    expect(rampTone(0.5)).toBe(0);
    expect(rampTone(0.5 - 1e-9)).toBe(1);
    expect(rampTone(1)).toBe(0);
    expect(rampTone(0)).toBe(1);
  });

  it('clamps like a clamp-to-edge lookup', () => {
    expect(rampTone(-1)).toBe(1);
    expect(rampTone(2)).toBe(0);
    expect(rampTone(Number.NaN)).toBe(1);
    expect(rampTexel(1, 256)).toBe(255);
    expect(rampTexel(-0.2, 256)).toBe(0);
  });

  it('puts every boundary at its threshold when thresholds are texel edges', () => {
    const options = { tones: 5, thresholds: [0.125, 0.25, 0.5, 0.75], size: 64 };
    options.thresholds.forEach((t, i) => {
      expect(rampTone(t, options)).toBe(3 - i);
      expect(rampTone(t - 1e-6, options)).toBe(4 - i);
    });
  });

  it('moves a threshold to the nearest texel edge, as the nearest lookup does', () => {
    const options = { thresholds: [0.33], size: 10 };
    expect(rampTone(0.3, options)).toBe(0);
    expect(rampTone(0.2999, options)).toBe(1);
  });

  it('agrees with the texels a nearest lookup reads, everywhere', () => {
    const options = { tones: 4, thresholds: [0.1, 0.37, 0.81], shadingFactor: 0.6, size: 37 };
    const color: [number, number, number] = [0.9, 0.5, 0.2];
    const texels = buildRamp(color, options);
    const tones = Array.from({ length: 4 }, (_, k) => [
      ...toneColor(color, k, 0.6).map((c) => Math.round(c * 255)),
      255,
    ]);
    for (let n = 0; n <= 1000; n++) {
      const u = n / 1000;
      expect(texel(texels, rampTexel(u, 37))).toEqual(tones[rampTone(u, options)]);
    }
  });
});

describe('createRampTexture', () => {
  it('makes a nearest-filtered, clamped sRGB RGBA8 texture with no mipmaps', () => {
    const texels = buildRamp([0.5, 0.5, 0.5]);
    const texture = createRampTexture(texels, 256);
    expect(texture.image.width).toBe(256);
    expect(texture.image.height).toBe(1);
    expect(texture.image.data).toEqual(texels);
    expect(texture.image.data).not.toBe(texels);
    expect(texture.magFilter).toBe(NearestFilter);
    expect(texture.minFilter).toBe(NearestFilter);
    expect(texture.generateMipmaps).toBe(false);
    expect(texture.colorSpace).toBe(SRGBColorSpace);
    expect(() => createRampTexture(texels, 128)).toThrow(RangeError);
  });

  it('marks the texture for upload only when the texels change', () => {
    const texture = createRampTexture(buildRamp([0.5, 0.5, 0.5]), 256);
    const version = texture.version;
    expect(updateRampTexture(texture, buildRamp([0.5, 0.5, 0.5]))).toBe(false);
    expect(texture.version).toBe(version);
    const red = buildRamp([1, 0, 0]);
    expect(updateRampTexture(texture, red)).toBe(true);
    expect(texture.version).toBe(version + 1);
    expect(texture.image.data).toEqual(red);
    expect(() => updateRampTexture(texture, buildRamp([1, 0, 0], { size: 8 }))).toThrow(RangeError);
  });
});

describe('darkestTone', () => {
  it("is the ramp's darkest tone times the factor in linear light", () => {
    const color: [number, number, number] = [0.8, 0.4, 0.2];
    const options = { tones: 3, shadingFactor: 0.5 };
    const dark = toneColor(color, 2, 0.5);
    expect(darkestTone(color, options, 1)).toEqual(dark);
    const half = darkestTone(color, options, 0.5);
    for (const [i, c] of half.entries()) {
      expect(srgbToLinear(c)).toBeCloseTo(srgbToLinear(dark[i]) * 0.5, 9);
    }
    expect(darkestTone(color, options, 0)).toEqual([0, 0, 0]);
  });

  it('refuses a factor outside [0, 1]', () => {
    expect(() => darkestTone([1, 1, 1], {}, 1.5)).toThrow(/factor 1.5/);
    expect(() => darkestTone([1, 1, 1], {}, Number.NaN)).toThrow(RangeError);
  });
});
