/**
 * The cel-shading ramp of the founding report (after Lake et al., NPAR 2000): each texture is
 * averaged to one colour, and a 1D texture holds that colour as the lit tone and darker tones of
 * it past thresholds. The shader samples it, without filtering, at the texture coordinate
 * `u = clamp(dot(N, L), 0, 1)`.
 *
 * Pure: no three.js, so the CPU reference ({@link rampTone}) and the texture ({@link buildRamp})
 * can be tested in Node and agree with the GPU lookup texel for texel.
 *
 * Colours are sRGB-encoded in 0..1 (as texture bytes / 255 are); averaging and darkening happen
 * in linear light, because light adds and scales linearly: a black-and-white checkerboard seen
 * from afar is sRGB 0.735, not 0.5.
 */

/** An sRGB-encoded colour, each channel in 0..1. */
export type RGB = [number, number, number];

/** Options of {@link averageColor}. */
export interface AverageColorOptions {
  /**
   * Weigh every texel equally, whatever its alpha. Quake 3's implicit shaders (a model texture
   * with no .shader script) draw opaque: the engine ignores TGA alpha unless a script blends or
   * alpha-tests, so pass `true` for those.
   */
  ignoreAlpha?: boolean;
  /**
   * The colour of an image whose texels all have alpha 0 (when `ignoreAlpha` is false): such an
   * image has no visible colour to average, and its colour channels are often zeroed by
   * exporters, which would make every model using it black.
   */
  transparentFallback?: RGB;
}

/** Defaults of {@link AverageColorOptions}: alpha-weighted; a fully transparent image is white. */
export const AVERAGE_COLOR_DEFAULTS: Required<AverageColorOptions> = Object.freeze({
  ignoreAlpha: false,
  transparentFallback: Object.freeze([1, 1, 1]) as RGB,
});

/** Options of {@link buildRamp} and {@link rampTone}. */
export interface RampOptions {
  /** Number of tones, an integer in 2..8. Tone 0 is lit (the colour); higher tones are darker. */
  tones?: number;
  /**
   * `tones - 1` strictly ascending values in [0, 1], in the ramp's texture-coordinate space
   * `u = clamp(dot(N, L), 0, 1)` (Lake et al.'s `max(0, L·n)`; surfaces facing away share the
   * darkest tone). A coordinate at or above a threshold is on its lit side: `u >= thresholds[i]`
   * for all `i >= k` gives tone `k` = the number of thresholds above `u`. With nearest sampling a
   * threshold takes effect at the nearest texel edge (exact for multiples of `1 / size`).
   * When omitted, they are evenly spaced, `i / tones` for i = 1..tones-1, which is Lake et al.'s
   * default switch at 0.5 for two tones.
   */
  thresholds?: readonly number[];
  /**
   * Tone `k` is the colour times `shadingFactor ** k`, in linear light, in [0, 1]. The default
   * 0.5 (half the light) is sRGB × ~0.73; the founding report scaled sRGB bytes directly, which
   * `shadingFactor ≈ 0.5 ** 2.2 ≈ 0.22` reproduces.
   */
  shadingFactor?: number;
  /** Width of the ramp in texels, an integer in 2..4096. */
  size?: number;
}

/** Defaults of {@link RampOptions}: two tones switching at 0.5, half the light, 256 texels. */
export const RAMP_DEFAULTS: Required<RampOptions> = Object.freeze({
  tones: 2,
  thresholds: Object.freeze([0.5]),
  shadingFactor: 0.5,
  size: 256,
});

export const RAMP_MIN_TONES = 2;
export const RAMP_MAX_TONES = 8;
export const RAMP_MAX_SIZE = 4096;

/** sRGB byte → linear light, per IEC 61966-2-1. */
const SRGB_BYTE_TO_LINEAR = Float64Array.from({ length: 256 }, (_, b) => srgbToLinear(b / 255));

/** sRGB-encoded value in 0..1 → linear light (IEC 61966-2-1). */
export function srgbToLinear(c: number): number {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}

/** Linear light in 0..1 → sRGB-encoded value (IEC 61966-2-1). */
export function linearToSrgb(c: number): number {
  return c <= 0.0031308 ? c * 12.92 : 1.055 * c ** (1 / 2.4) - 0.055;
}

/**
 * The average colour of an RGBA8 image, sRGB-encoded in 0..1, averaged in linear light and
 * weighted by alpha (a transparent texel adds nothing, so it cannot darken the result).
 *
 * @example
 * averageColor(new Uint8Array([0, 0, 0, 255, 255, 255, 255, 255]), 2, 1); // [0.735, 0.735, 0.735]
 * @throws RangeError when the image is empty or `rgba` is not `4 * width * height` bytes.
 */
export function averageColor(
  rgba: Uint8Array | Uint8ClampedArray,
  width: number,
  height: number,
  options: AverageColorOptions = {},
): RGB {
  const { ignoreAlpha, transparentFallback } = { ...AVERAGE_COLOR_DEFAULTS, ...options };
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1) {
    throw new RangeError(`averageColor: image size ${width}x${height} must be positive integers`);
  }
  const count = width * height;
  if (rgba.length !== count * 4) {
    throw new RangeError(
      `averageColor: ${rgba.length} bytes given for a ${width}x${height} RGBA image (want ${count * 4})`,
    );
  }
  let r = 0;
  let g = 0;
  let b = 0;
  let weight = 0;
  for (let i = 0; i < rgba.length; i += 4) {
    const w = ignoreAlpha ? 1 : rgba[i + 3] / 255;
    r += SRGB_BYTE_TO_LINEAR[rgba[i]] * w;
    g += SRGB_BYTE_TO_LINEAR[rgba[i + 1]] * w;
    b += SRGB_BYTE_TO_LINEAR[rgba[i + 2]] * w;
    weight += w;
  }
  if (weight === 0) return [transparentFallback[0], transparentFallback[1], transparentFallback[2]];
  return [linearToSrgb(r / weight), linearToSrgb(g / weight), linearToSrgb(b / weight)];
}

/**
 * Options filled with their defaults and checked.
 *
 * @throws RangeError naming the bad option.
 */
export function resolveRampOptions(options: RampOptions = {}): Required<RampOptions> {
  const tones = options.tones ?? RAMP_DEFAULTS.tones;
  const shadingFactor = options.shadingFactor ?? RAMP_DEFAULTS.shadingFactor;
  const size = options.size ?? RAMP_DEFAULTS.size;
  if (!Number.isInteger(tones) || tones < RAMP_MIN_TONES || tones > RAMP_MAX_TONES) {
    throw new RangeError(
      `ramp: tones must be an integer in ${RAMP_MIN_TONES}..${RAMP_MAX_TONES}, got ${tones}`,
    );
  }
  const thresholds =
    options.thresholds ?? Array.from({ length: tones - 1 }, (_, i) => (i + 1) / tones);
  if (thresholds.length !== tones - 1) {
    throw new RangeError(
      `ramp: ${tones} tones need ${tones - 1} thresholds, got ${thresholds.length}`,
    );
  }
  thresholds.forEach((t, i) => {
    if (!(t >= 0 && t <= 1)) {
      throw new RangeError(`ramp: thresholds[${i}] = ${t} is outside [0, 1]`);
    }
    if (i > 0 && !(t > thresholds[i - 1])) {
      throw new RangeError(
        `ramp: thresholds must be strictly ascending, but thresholds[${i}] = ${t} follows ${thresholds[i - 1]}`,
      );
    }
  });
  if (!(shadingFactor >= 0 && shadingFactor <= 1)) {
    throw new RangeError(`ramp: shadingFactor must be in [0, 1], got ${shadingFactor}`);
  }
  if (!Number.isInteger(size) || size < 2 || size > RAMP_MAX_SIZE) {
    throw new RangeError(`ramp: size must be an integer in 2..${RAMP_MAX_SIZE}, got ${size}`);
  }
  return { tones, thresholds: [...thresholds], shadingFactor, size };
}

/**
 * The texel a nearest-filtered, clamp-to-edge lookup reads at texture coordinate `u`:
 * `clamp(floor(u * size), 0, size - 1)`. NaN reads texel 0.
 */
export function rampTexel(u: number, size: number): number {
  const i = Math.floor(u * size);
  return Number.isNaN(i) ? 0 : Math.min(size - 1, Math.max(0, i));
}

/** Tone of an exact coordinate: the number of thresholds above it (0 = lit). */
function toneAt(u: number, thresholds: readonly number[]): number {
  let tone = 0;
  for (const t of thresholds) if (u < t) tone++;
  return tone;
}

/**
 * The tone index (0 = lit, `tones - 1` darkest) that the shader's nearest lookup of the ramp
 * returns at texture coordinate `u`: the tone of the centre of texel {@link rampTexel}.
 *
 * @example
 * rampTone(0.6); // 0 (lit)
 * rampTone(0.4); // 1 (shadow)
 */
export function rampTone(u: number, options: RampOptions = {}): number {
  const { thresholds, size } = resolveRampOptions(options);
  return toneAt((rampTexel(u, size) + 0.5) / size, thresholds);
}

/** Tone `k` of `color`: the colour times `shadingFactor ** k` in linear light, sRGB-encoded. */
export function toneColor(color: RGB, tone: number, shadingFactor: number): RGB {
  if (tone === 0) return [color[0], color[1], color[2]];
  const scale = shadingFactor ** tone;
  return [
    linearToSrgb(srgbToLinear(color[0]) * scale),
    linearToSrgb(srgbToLinear(color[1]) * scale),
    linearToSrgb(srgbToLinear(color[2]) * scale),
  ];
}

/**
 * A line colour from `color`'s ramp: its darkest tone times `factor` in linear light
 * (0 black, 1 the darkest tone itself), sRGB-encoded: an outline that belongs to its surface.
 *
 * @example
 * darkestTone([0.8, 0.2, 0.2], { tones: 2, shadingFactor: 0.5 }, 0.5);
 * @throws RangeError for bad options or a factor outside [0, 1].
 */
export function darkestTone(color: RGB, options: RampOptions = {}, factor = 1): RGB {
  if (!(factor >= 0 && factor <= 1)) {
    throw new RangeError(`ramp: line factor ${factor} is outside [0, 1]`);
  }
  const { tones, shadingFactor } = resolveRampOptions(options);
  const dark = toneColor(color, tones - 1, shadingFactor);
  return [
    linearToSrgb(srgbToLinear(dark[0]) * factor),
    linearToSrgb(srgbToLinear(dark[1]) * factor),
    linearToSrgb(srgbToLinear(dark[2]) * factor),
  ];
}

/**
 * The ramp as RGBA8 texels, sRGB-encoded, alpha 255: `size` texels, texel `i` covering
 * coordinates [i / size, (i + 1) / size) and holding the tone of its centre (i + 0.5) / size.
 * Upload it with an sRGB colour space and nearest filtering.
 *
 * @example
 * const texels = buildRamp(averageColor(rgba, w, h, { ignoreAlpha: true }), { tones: 3 });
 * @throws RangeError for bad options or a colour channel outside [0, 1].
 */
export function buildRamp(color: RGB, options: RampOptions = {}): Uint8Array {
  const { tones, thresholds, shadingFactor, size } = resolveRampOptions(options);
  color.forEach((c, i) => {
    if (!(c >= 0 && c <= 1)) {
      throw new RangeError(`ramp: color[${i}] = ${c} is outside [0, 1]`);
    }
  });
  const bytes: number[][] = [];
  for (let k = 0; k < tones; k++) {
    bytes.push([...toneColor(color, k, shadingFactor).map((c) => Math.round(c * 255)), 255]);
  }
  const texels = new Uint8Array(size * 4);
  for (let i = 0; i < size; i++) {
    texels.set(bytes[toneAt((i + 0.5) / size, thresholds)], i * 4);
  }
  return texels;
}
