/**
 * The default pencil textures of sketch mode, drawn in code: a tonal art map after Praun, Hoppe,
 * Webb and Finkelstein, "Real-Time Hatching" (SIGGRAPH 2001). Bucket `N - 1` is nearly bare paper;
 * each darker bucket holds every stroke of the lighter ones plus more, added until its mean ink
 * reaches its target, so neighbouring tones blend without strokes popping; the darkest (and, from
 * five buckets on, the second darkest) adds a crossing direction.
 *
 * Pure: no DOM, no three.js. Deterministic: the strokes come from a seeded mulberry32 and are
 * placed and shaded with `+ - * /` and `Math.sqrt` only, which IEEE 754 rounds exactly on every
 * engine, never `Math.sin`, `Math.exp` or `**`, whose last bit may differ; so the same options give
 * the same bytes everywhere. Tileable: strokes wrap around both edges.
 */

import { MAX_BUCKETS } from './buckets.js';

/** An RGBA8 image, rows top to bottom, 4 bytes a texel. */
export interface SketchImage {
  width: number;
  height: number;
  data: Uint8Array | Uint8ClampedArray;
}

/** Options of {@link generateSketchTextures}. */
export interface SketchTextureOptions {
  /** Number of textures (tones), an integer in 2..8. Bucket 0 is the darkest. */
  buckets?: number;
  /** Width and height in texels, a power of two in 16..1024. Strokes scale with it. */
  size?: number;
  /** Any integer (taken modulo 2³²); the same seed and options give the same bytes. */
  seed?: number;
  /** The paper's sRGB colour, each channel in 0..255. */
  paper?: [number, number, number];
  /**
   * The graphite's sRGB colour, each channel in 0..255: a texel fully covered by strokes. The
   * buckets' mean luminances are spaced in proportion to the paper-to-ink contrast.
   */
  ink?: [number, number, number];
}

/** Defaults of {@link SketchTextureOptions}: four 256² textures of graphite on warm paper. */
export const SKETCH_TEXTURE_DEFAULTS: Required<SketchTextureOptions> = Object.freeze({
  buckets: 4,
  size: 256,
  seed: 1,
  paper: Object.freeze([247, 243, 232]) as [number, number, number],
  ink: Object.freeze([52, 52, 58]) as [number, number, number],
});

const MIN_BUCKETS = 2;
const MIN_SIZE = 16;
const MAX_SIZE = 1024;
const MAX_RESAMPLE_SIZE = 4096;

/** Mean ink coverage of the lightest and the darkest bucket; the others are evenly between. */
const LIGHTEST_INK = 0.035;
const DARKEST_INK = 0.8;
/** Stroke directions (unnormalised, y down): hatching rising to the right, and its crossing. */
const HATCH: readonly [number, number] = [1, -0.7];
const CROSS: readonly [number, number] = [0.75, 1];
/** Candidates tried per stroke; the one over the least ink wins (Praun et al.'s "best fit"). */
const CANDIDATES = 6;

/** Rec. 709 luma weights. */
const LUMA_R = 0.2126;
const LUMA_G = 0.7152;
const LUMA_B = 0.0722;

/** A pencil stroke, in texels; its start may lie outside the tile, it wraps around. */
interface Stroke {
  x0: number;
  y0: number;
  /** Unit direction. */
  dx: number;
  dy: number;
  length: number;
  halfWidth: number;
  /** Peak opacity in 0..1. */
  pressure: number;
  /** Sideways offset of the stroke's middle, in texels (a slight arc). */
  bend: number;
}

/** The tile being drawn on: ink coverage per texel, and the paper's tooth. */
interface Sheet {
  size: number;
  ink: Float64Array;
  grain: Float64Array;
  /** Sum of `ink`. */
  total: number;
}

/** Seeded mulberry32: uniform numbers in [0, 1), 32 bits each, exact on any engine. */
function mulberry32(seed: number): () => number {
  let state = seed >>> 0;
  return () => {
    state = (state + 0x6d2b79f5) | 0;
    let t = Math.imul(state ^ (state >>> 15), 1 | state);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** An integer hash of a lattice point (lowbias32 by Chris Wellons), in [0, 1). */
function hash2(x: number, y: number, seed: number): number {
  let h = (Math.imul(x, 0x27d4eb2d) ^ Math.imul(y, 0x165667b1) ^ seed) >>> 0;
  h ^= h >>> 16;
  h = Math.imul(h, 0x7feb352d);
  h ^= h >>> 15;
  h = Math.imul(h, 0x846ca68b);
  h ^= h >>> 16;
  return (h >>> 0) / 4294967296;
}

function smoothstep(x: number): number {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * (3 - 2 * x);
}

/**
 * How much graphite the paper takes at each texel, in 0.55..1: value noise on a 4-texel lattice
 * (the tooth) plus per-texel noise (the sparkle of a soft pencil). Periodic in the tile.
 */
function paperGrain(size: number, seed: number): Float64Array {
  const cell = 4;
  const cells = size / cell;
  const lattice = Float64Array.from({ length: cells * cells }, (_, n) =>
    hash2(n % cells, Math.floor(n / cells), seed ^ 0x5bd1e995),
  );
  const grain = new Float64Array(size * size);
  for (let y = 0; y < size; y++) {
    const fy = (y + 0.5) / cell - 0.5;
    const j0 = Math.floor(fy);
    const ty = smoothstep(fy - j0);
    const r0 = ((j0 + cells) % cells) * cells;
    const r1 = ((j0 + 1 + cells) % cells) * cells;
    for (let x = 0; x < size; x++) {
      const fx = (x + 0.5) / cell - 0.5;
      const i0 = Math.floor(fx);
      const tx = smoothstep(fx - i0);
      const c0 = (i0 + cells) % cells;
      const c1 = (i0 + 1 + cells) % cells;
      const top = lattice[r0 + c0] + (lattice[r0 + c1] - lattice[r0 + c0]) * tx;
      const bottom = lattice[r1 + c0] + (lattice[r1 + c1] - lattice[r1 + c0]) * tx;
      const tooth = top + (bottom - top) * ty;
      grain[y * size + x] = 0.55 + 0.3 * tooth + 0.15 * hash2(x, y, seed ^ 0x2545f491);
    }
  }
  return grain;
}

/**
 * Mean bare paper (1 - ink) under the stroke's centreline, sampled every two texels: how much
 * the stroke would darken where it is needed.
 */
function bareness(sheet: Sheet, stroke: Stroke): number {
  const mask = sheet.size - 1;
  const samples = Math.max(4, Math.floor(stroke.length / 2));
  let bare = 0;
  for (let n = 0; n < samples; n++) {
    const s = (n + 0.5) / samples;
    const along = s * stroke.length;
    const side = stroke.bend * 4 * s * (1 - s);
    const x = Math.floor(stroke.x0 + stroke.dx * along - stroke.dy * side) & mask;
    const y = Math.floor(stroke.y0 + stroke.dy * along + stroke.dx * side) & mask;
    bare += 1 - sheet.ink[y * sheet.size + x];
  }
  return bare / samples;
}

/**
 * Lays the stroke over the sheet, wrapping around its edges; returns the ink it added. A texel's
 * ink goes from `t` to `t + a (1 - t)`, `a` its coverage, so ink only ever grows: a darker
 * bucket is nowhere lighter than the one it was drawn over.
 */
function drawStroke(sheet: Sheet, stroke: Stroke): number {
  const { size, ink, grain } = sheet;
  const mask = size - 1;
  const { x0, y0, dx, dy, length, halfWidth, pressure, bend } = stroke;
  // A pencil edge is soft: coverage falls off over a texel or a third of the width.
  const soft = Math.max(0.5, halfWidth * 0.35);
  const reach = halfWidth + soft + Math.abs(bend) + 1;
  const x1 = x0 + dx * length;
  const y1 = y0 + dy * length;
  const xMin = Math.floor(Math.min(x0, x1) - reach);
  const xMax = Math.ceil(Math.max(x0, x1) + reach);
  const yMin = Math.floor(Math.min(y0, y1) - reach);
  const yMax = Math.ceil(Math.max(y0, y1) + reach);
  // Per row, only the span where the stroke's band (|v| <= reach + |bend| before the arc, u in
  // -reach..length + reach) crosses it; the tests inside still decide, so this changes no byte.
  const band = reach + Math.abs(bend) + 1;
  let added = 0;
  for (let y = yMin; y <= yMax; y++) {
    const ry = y + 0.5 - y0;
    const row = (y & mask) * size;
    let from = xMin;
    let to = xMax;
    if (dx > 1e-3 || dx < -1e-3) {
      const a = (-reach - 1 - ry * dy) / dx - 0.5;
      const b = (length + reach + 1 - ry * dy) / dx - 0.5;
      from = Math.max(from, Math.floor(x0 + Math.min(a, b)) - 1);
      to = Math.min(to, Math.ceil(x0 + Math.max(a, b)) + 1);
    }
    if (dy > 1e-3 || dy < -1e-3) {
      const a = (ry * dx - band) / dy - 0.5;
      const b = (ry * dx + band) / dy - 0.5;
      from = Math.max(from, Math.floor(x0 + Math.min(a, b)) - 1);
      to = Math.min(to, Math.ceil(x0 + Math.max(a, b)) + 1);
    }
    for (let x = from; x <= to; x++) {
      const rx = x + 0.5 - x0;
      const u = rx * dx + ry * dy;
      if (u < -reach || u > length + reach) continue;
      const s = u <= 0 ? 0 : u >= length ? 1 : u / length;
      const v = -rx * dy + ry * dx - bend * 4 * s * (1 - s);
      if (v > reach || v < -reach) continue;
      let d = v < 0 ? -v : v;
      if (u < 0) d = Math.sqrt(u * u + v * v);
      else if (u > length) d = Math.sqrt((u - length) * (u - length) + v * v);
      // The pencil lands firmly, then lifts off thinner and fainter.
      const width = halfWidth * (1 - 0.45 * smoothstep((s - 0.6) / 0.4));
      const edge = 1 - smoothstep((d - width + soft) / (2 * soft));
      if (edge <= 0) continue;
      const press = (0.6 + 0.4 * smoothstep(s / 0.12)) * (1 - 0.85 * smoothstep((s - 0.55) / 0.45));
      const i = row + (x & mask);
      const a = edge * press * pressure * grain[i];
      const delta = a * (1 - ink[i]);
      ink[i] += delta;
      added += delta;
    }
  }
  sheet.total += added;
  return added;
}

/** A random stroke along `direction`, jittered by a few degrees. */
function randomStroke(
  random: () => number,
  size: number,
  direction: readonly [number, number],
  darkness: number,
): Stroke {
  const [bx, by] = direction;
  const jitter = (random() - 0.5) * 0.16;
  // Rotating by a small angle without trigonometry: add a sideways component, renormalise.
  const jx = bx - by * jitter;
  const jy = by + bx * jitter;
  const norm = Math.sqrt(jx * jx + jy * jy);
  const dx = jx / norm;
  const dy = jy / norm;
  const length = size * (0.3 + 0.25 * random());
  const cx = random() * size;
  const cy = random() * size;
  const halfWidth = Math.max(0.55, size * 0.0048 * (0.8 + 0.45 * random()));
  // Darker tones are drawn pressing harder, as an artist would.
  const pressure = 0.5 + 0.25 * darkness + 0.2 * random();
  const bend = (random() - 0.5) * 0.04 * length;
  const x0 = cx - (dx * length) / 2;
  const y0 = cy - (dy * length) / 2;
  return { x0, y0, dx, dy, length, halfWidth, pressure, bend };
}

function sheetToImage(sheet: Sheet, paper: readonly number[], ink: readonly number[]): SketchImage {
  const { size } = sheet;
  const coverage = sheet.ink;
  const [r, g, b] = paper;
  const dr = ink[0] - r;
  const dg = ink[1] - g;
  const db = ink[2] - b;
  const data = new Uint8Array(size * size * 4);
  for (let i = 0, o = 0; i < coverage.length; i++, o += 4) {
    const t = coverage[i];
    // The store truncates, so + 0.5 rounds the value (>= 0) as Math.round would.
    data[o] = r + dr * t + 0.5;
    data[o + 1] = g + dg * t + 0.5;
    data[o + 2] = b + db * t + 0.5;
    data[o + 3] = 255;
  }
  return { width: size, height: size, data };
}

function checkColor(name: string, color: readonly number[]): void {
  if (!Array.isArray(color) || color.length !== 3) {
    throw new RangeError(`generateSketchTextures: ${name} must be three numbers in 0..255`);
  }
  color.forEach((c, i) => {
    if (!(c >= 0 && c <= 255)) {
      throw new RangeError(`generateSketchTextures: ${name}[${i}] = ${c} is outside 0..255`);
    }
  });
}

function resolveOptions(options: SketchTextureOptions): Required<SketchTextureOptions> {
  const { buckets, size, seed, paper, ink } = { ...SKETCH_TEXTURE_DEFAULTS, ...options };
  if (!Number.isInteger(buckets) || buckets < MIN_BUCKETS || buckets > MAX_BUCKETS) {
    throw new RangeError(
      `generateSketchTextures: buckets must be an integer in ${MIN_BUCKETS}..${MAX_BUCKETS}, got ${buckets}`,
    );
  }
  if (!Number.isInteger(size) || size < MIN_SIZE || size > MAX_SIZE || (size & (size - 1)) !== 0) {
    throw new RangeError(
      `generateSketchTextures: size must be a power of two in ${MIN_SIZE}..${MAX_SIZE}, got ${size}`,
    );
  }
  if (!Number.isSafeInteger(seed)) {
    throw new RangeError(`generateSketchTextures: seed must be an integer, got ${seed}`);
  }
  checkColor('paper', paper);
  checkColor('ink', ink);
  return { buckets, size, seed, paper: [...paper], ink: [...ink] };
}

/**
 * Pencil hatching textures, one per shading bucket, index 0 the darkest: RGBA8, `size`², opaque,
 * sRGB, tileable, nested (each darker one holds the lighter one's strokes) and with mean
 * luminances evenly spaced from near paper down to 80% ink.
 *
 * @example
 * const images = generateSketchTextures({ buckets: 6, seed: 42 });
 * images[0]; // cross-hatched, darkest
 * images[5]; // a few light strokes on paper
 * @throws RangeError naming the bad option.
 */
export function generateSketchTextures(options: SketchTextureOptions = {}): SketchImage[] {
  const { buckets, size, seed, paper, ink } = resolveOptions(options);
  const random = mulberry32(seed);
  const texels = size * size;
  const sheet: Sheet = {
    size,
    ink: new Float64Array(texels),
    grain: paperGrain(size, seed >>> 0),
    total: 0,
  };
  const images: SketchImage[] = new Array(buckets);
  let hatched = 0;
  let crossed = 0;
  // Each stroke adds at least a few texels' worth of ink, so this bound is never reached; it
  // only stops a runaway loop.
  const maxStrokes = 100_000;
  let strokes = 0;
  for (let k = buckets - 1; k >= 0; k--) {
    const darkness = (buckets - 1 - k) / (buckets - 1);
    const target = (LIGHTEST_INK + (DARKEST_INK - LIGHTEST_INK) * darkness) * texels;
    // The crossing direction's share of the ink: none in the lighter buckets.
    const crossShare = k === 0 ? 1 : k === 1 && buckets >= 5 ? 0.45 : 0;
    while (sheet.total < target && strokes < maxStrokes) {
      const cross = crossed < crossShare * hatched;
      const direction = cross ? CROSS : HATCH;
      let best = randomStroke(random, size, direction, darkness);
      let bestBare = bareness(sheet, best);
      for (let c = 1; c < CANDIDATES; c++) {
        const candidate = randomStroke(random, size, direction, darkness);
        const bare = bareness(sheet, candidate);
        if (bare > bestBare) {
          best = candidate;
          bestBare = bare;
        }
      }
      const added = drawStroke(sheet, best);
      if (cross) crossed += added;
      else hatched += added;
      strokes++;
    }
    images[k] = sheetToImage(sheet, paper, ink);
  }
  return images;
}

function checkImage(where: string, image: SketchImage): void {
  const { width, height, data } = image;
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1) {
    throw new RangeError(`${where}: image size ${width}x${height} must be positive integers`);
  }
  if (!(data instanceof Uint8Array || data instanceof Uint8ClampedArray)) {
    throw new TypeError(`${where}: image data must be a Uint8Array or Uint8ClampedArray`);
  }
  if (data.length !== width * height * 4) {
    throw new RangeError(
      `${where}: ${data.length} bytes given for a ${width}x${height} RGBA image (want ${width * height * 4})`,
    );
  }
}

function checkSize(where: string, size: number): void {
  if (!Number.isInteger(size) || size < 1 || size > MAX_RESAMPLE_SIZE) {
    throw new RangeError(
      `${where}: size must be an integer in 1..${MAX_RESAMPLE_SIZE}, got ${size}`,
    );
  }
}

/**
 * Resamples `count` lines of `from` values (4 channels each) to `to` values, periodically:
 * bilinear when enlarging, an exact box filter (area average) when shrinking, so that thin
 * strokes keep their share of the tone instead of falling between samples.
 */
function resampleAxis(
  src: Float64Array,
  from: number,
  to: number,
  count: number,
  along: number,
  across: number,
): Float64Array {
  const dst = new Float64Array(to * count * 4);
  // Lines are rows when `along` is one texel (4 values), columns otherwise.
  const rows = along === 4;
  const dstAlong = rows ? 4 : count * 4;
  const dstAcross = rows ? to * 4 : 4;
  const scale = from / to;
  for (let line = 0; line < count; line++) {
    for (let o = 0; o < to; o++) {
      const out = line * dstAcross + o * dstAlong;
      if (scale <= 1) {
        const f = (o + 0.5) * scale - 0.5;
        const i0 = Math.floor(f);
        const w = f - i0;
        const a = line * across + (((i0 % from) + from) % from) * along;
        const b = line * across + ((i0 + 1) % from) * along;
        for (let c = 0; c < 4; c++) dst[out + c] = src[a + c] * (1 - w) + src[b + c] * w;
      } else {
        const start = o * scale;
        const end = start + scale;
        for (let i = Math.floor(start); i < end; i++) {
          const w = Math.min(end, i + 1) - Math.max(start, i);
          const at = line * across + (i % from) * along;
          for (let c = 0; c < 4; c++) dst[out + c] += src[at + c] * w;
        }
        for (let c = 0; c < 4; c++) dst[out + c] /= scale;
      }
    }
  }
  return dst;
}

/**
 * The image resampled to `size` × `size`, treating it as tiling: bilinear with wrap-around when
 * enlarging, area-averaged when shrinking; per axis, so non-square images stretch to square.
 * An image already that size comes back as a copy.
 *
 * @example
 * const layer = resampleSketchImage({ width: 512, height: 512, data: rgba }, 256);
 * @throws RangeError for a bad size or a data length that is not `4 * width * height`.
 */
export function resampleSketchImage(image: SketchImage, size: number): SketchImage {
  checkImage('resampleSketchImage', image);
  checkSize('resampleSketchImage', size);
  const { width, height, data } = image;
  if (width === size && height === size) return { width, height, data: new Uint8Array(data) };
  const wide = resampleAxis(Float64Array.from(data), width, size, height, 4, width * 4);
  const square = resampleAxis(wide, height, size, size, size * 4, 4);
  const out = new Uint8Array(size * size * 4);
  for (let i = 0; i < out.length; i++) out[i] = Math.round(square[i]);
  return { width: size, height: size, data: out };
}

/**
 * The images as the layers of one `size` × `size` RGBA8 texture array (e.g. a three.js
 * `DataArrayTexture` of depth `images.length`): layer after layer, rows top to bottom, images of
 * another size resampled with {@link resampleSketchImage}.
 *
 * @example
 * const bytes = packSketchLayers(generateSketchTextures(), 256); // 4 × 256 × 256 × 4 bytes
 * @throws RangeError for no images, a bad size or a malformed image.
 */
export function packSketchLayers(images: readonly SketchImage[], size: number): Uint8Array {
  if (images.length === 0) throw new RangeError('packSketchLayers: no images given');
  checkSize('packSketchLayers', size);
  const layer = size * size * 4;
  const out = new Uint8Array(layer * images.length);
  images.forEach((image, i) => {
    checkImage(`packSketchLayers: images[${i}]`, image);
    const fitted =
      image.width === size && image.height === size ? image : resampleSketchImage(image, size);
    out.set(fitted.data, i * layer);
  });
  return out;
}

/**
 * Mean luminance in 0..1: Rec. 709 weights (0.2126 R + 0.7152 G + 0.0722 B) applied to the sRGB
 * bytes / 255 as they are, not linearised; alpha ignored. A measure of tone for comparing
 * buckets, not a photometric one.
 *
 * @example
 * meanLuminance(generateSketchTextures()[0]); // about 0.36: the darkest default bucket
 * @throws RangeError for a malformed image.
 */
export function meanLuminance(image: SketchImage): number {
  checkImage('meanLuminance', image);
  const { data } = image;
  let sum = 0;
  for (let i = 0; i < data.length; i += 4) {
    sum += LUMA_R * data[i] + LUMA_G * data[i + 1] + LUMA_B * data[i + 2];
  }
  return sum / 255 / (data.length / 4);
}
