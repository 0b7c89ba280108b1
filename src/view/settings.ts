/**
 * The page's settings from its URL query, e.g. `?tones=3&outline=silhouette&width=6&frame=2.5`.
 * Pure (no DOM, no three.js): every value is validated, and one that is missing takes its
 * default; one that is invalid takes its default too, with a warning, so a bad URL never breaks
 * the page.
 */

export type Vec3 = [number, number, number];

export interface AppParams {
  /**
   * `cel`: the ramp; `sketch`: pencil strokes; `plain`: the textures unshaded; `normals`: the
   * normals as colours (a debug view).
   */
  mode: 'cel' | 'sketch' | 'plain' | 'normals';
  /** Cel: dot(N, L) per `vertex` (the report's way) or per `fragment`. */
  shade: 'vertex' | 'fragment';
  /** Number of cel tones, 2..8. */
  tones: number;
  /**
   * Cel: `tones - 1` strictly ascending values in [0, 1]; sketch: `buckets - 1` in [-1, 1].
   * Undefined: evenly spaced.
   */
  thresholds: number[] | undefined;
  /** Number of sketch textures, 2..8. */
  buckets: number;
  /** Sketch: `cpu` cuts triangles at bucket boundaries, `gpu` picks per pixel. */
  sketch: 'cpu' | 'gpu';
  /** Sketch texture coordinates. */
  mapping: 'uv' | 'screen' | 'object';
  /** Sketch stroke size, (0, 16]. */
  strokeScale: number;
  /** Sketch: blend band between neighbouring tones, in units of dot(N, L), [0, 1]. */
  blend: number;
  /** Sketch: your own stroke images, one per bucket (darkest first), paths on this site. */
  strokes: string[] | undefined;
  /** Sketch: `buckets` draws each bucket in a flat colour (its boundaries alone). */
  debug: 'none' | 'buckets';
  /** Each darker tone is the previous times this, in linear light, in [0, 1]. */
  shading: number;
  /** Towards the light (not normalised; not all zero). */
  light: Vec3;
  lightSpace: 'world' | 'view';
  outline: 'backface' | 'silhouette' | 'none';
  /** Outline width in CSS pixels, (0, 64]. */
  width: number;
  /** Outline colour, 0xrrggbb. */
  outlineColor: number;
  /** Silhouette mode's crease angle in degrees, [0, 180]. */
  crease: number;
  normals: 'file' | 'computed';
  color: 'flat' | 'texture';
  /** A fixed frame (e.g. 2.5) for the lower and upper parts; undefined: animated. */
  frame: number | undefined;
  /** Background colour, 0xrrggbb. */
  background: number;
  /**
   * What to show instead of the sample, a path on this site: one `.md3` (drawn in a neutral
   * colour: a bare model names no textures the page could find), a `.pk3`, or a folder ending
   * in `/` whose URL answers with a JSON list of its files (a player folder).
   */
  model: string | undefined;
  /** With a .pk3 or folder `model`: the player to show (default: the first by name). */
  player: string | undefined;
  /** Player skin variant (default `default`). */
  skin: string;
  /** Player animations for the legs and the torso (defaults LEGS_IDLE, TORSO_STAND). */
  legs: string | undefined;
  torso: string | undefined;
  /** A fixed animation time in ms for players (default: animated). */
  time: number | undefined;
  /** Player LOD: 0, 1, 2 or auto. */
  lod: number | 'auto';
  /** Picture only, no status line (md3-toon render). */
  render: boolean;
  /** Multisampled edges (`antialias=0`: one sample a pixel, e.g. to compare renderings). */
  antialias: boolean;
}

export const APP_DEFAULTS: Readonly<AppParams> = Object.freeze({
  mode: 'cel' as const,
  shade: 'vertex' as const,
  tones: 2,
  thresholds: undefined,
  buckets: 4,
  sketch: 'cpu' as const,
  mapping: 'screen' as const,
  strokeScale: 1,
  blend: 0,
  strokes: undefined,
  debug: 'none' as const,
  shading: 0.5,
  light: [0.4, 0.8, 0.6] as Vec3,
  lightSpace: 'world' as const,
  outline: 'backface' as const,
  width: 3,
  outlineColor: 0x000000,
  crease: 60,
  normals: 'file' as const,
  color: 'flat' as const,
  frame: undefined,
  background: 0x20242c,
  model: undefined,
  player: undefined,
  skin: 'default',
  legs: undefined,
  torso: undefined,
  time: undefined,
  lod: 0,
  render: false,
  antialias: true,
});

export const PARAM_NAMES = [
  'mode',
  'shade',
  'tones',
  'thresholds',
  'buckets',
  'sketch',
  'mapping',
  'strokeScale',
  'blend',
  'strokes',
  'debug',
  'shading',
  'light',
  'lightSpace',
  'outline',
  'width',
  'outlineColor',
  'crease',
  'normals',
  'color',
  'frame',
  'background',
  'model',
  'player',
  'skin',
  'legs',
  'torso',
  'time',
  'lod',
  'render',
  'antialias',
] as const;

export type ParamName = (typeof PARAM_NAMES)[number];

export const MAX_OUTLINE_WIDTH = 64;

/** A finite decimal number (no hex, no empty string, no `Infinity`). */
function parseNumber(text: string): number | undefined {
  const t = text.trim();
  if (!/^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(t)) return undefined;
  const n = Number(t);
  return Number.isFinite(n) ? n : undefined;
}

function parseList(text: string): number[] | undefined {
  const parts = text.split(',');
  const values = parts.map(parseNumber);
  return values.every((v) => v !== undefined) ? (values as number[]) : undefined;
}

/** `rgb`, `rrggbb`, with or without `#` (write `%23` in a URL) or `0x`. */
export function parseHexColor(text: string): number | undefined {
  const m = /^(?:#|0x)?([0-9a-f]{3}|[0-9a-f]{6})$/i.exec(text.trim());
  if (!m) return undefined;
  const hex = m[1].length === 3 ? [...m[1]].map((c) => c + c).join('') : m[1];
  return Number.parseInt(hex, 16);
}

function oneOf<T extends string>(choices: readonly T[]) {
  return (text: string): T | undefined =>
    (choices as readonly string[]).includes(text.trim()) ? (text.trim() as T) : undefined;
}

function inRange(min: number, max: number, integer = false) {
  return (text: string): number | undefined => {
    const n = parseNumber(text);
    if (n === undefined || n < min || n > max || (integer && !Number.isInteger(n)))
      return undefined;
    return n;
  };
}

export type Warn = (message: string) => void;

/**
 * Parses a query string (`?a=1&b=2`, with or without `?`) or URLSearchParams. Unknown names are
 * ignored with a warning; so is a value that does not parse or is out of range.
 */
export function parseParams(
  query: string | URLSearchParams,
  warn: Warn = (m) => console.warn(m),
  label: (name: ParamName) => string = (name) => name,
): AppParams {
  const search = typeof query === 'string' ? new URLSearchParams(query) : query;
  const params: AppParams = { ...APP_DEFAULTS, light: [...APP_DEFAULTS.light] };
  const names = new Set<string>(PARAM_NAMES);
  for (const name of new Set(search.keys())) {
    if (!names.has(name)) warn(`md3-toon: unknown parameter "${name}" ignored`);
  }

  /** The last value given for `name`, parsed; undefined (with a warning) if it does not parse. */
  function read<T>(
    name: ParamName,
    parse: (text: string) => T | undefined,
    expected: string,
  ): T | undefined {
    const all = search.getAll(name);
    if (all.length === 0) return undefined;
    const text = all[all.length - 1];
    const value = parse(text);
    if (value === undefined) {
      warn(`md3-toon: ${label(name)}=${JSON.stringify(text)} ignored: expected ${expected}`);
    }
    return value;
  }

  params.mode =
    read(
      'mode',
      oneOf(['cel', 'sketch', 'plain', 'normals'] as const),
      'cel, sketch, plain or normals',
    ) ?? params.mode;
  params.shade =
    read('shade', oneOf(['vertex', 'fragment'] as const), 'vertex or fragment') ?? params.shade;
  params.tones = read('tones', inRange(2, 8, true), 'an integer in 2..8') ?? params.tones;
  params.buckets = read('buckets', inRange(2, 8, true), 'an integer in 2..8') ?? params.buckets;
  const sketch = params.mode === 'sketch';
  const count = (sketch ? params.buckets : params.tones) - 1;
  const low = sketch ? -1 : 0;
  const thresholds = read(
    'thresholds',
    (t) => {
      const list = parseList(t);
      if (!list || list.length !== count) return undefined;
      for (let i = 0; i < list.length; i++) {
        if (list[i] < low || list[i] > 1 || (i > 0 && list[i] <= list[i - 1])) return undefined;
      }
      return list;
    },
    `${count} strictly ascending numbers in [${low}, 1] (one fewer than ${sketch ? 'buckets' : 'tones'})`,
  );
  if (thresholds) params.thresholds = thresholds;
  params.sketch = read('sketch', oneOf(['cpu', 'gpu'] as const), 'cpu or gpu') ?? params.sketch;
  params.mapping =
    read('mapping', oneOf(['uv', 'screen', 'object'] as const), 'uv, screen or object') ??
    params.mapping;
  params.strokeScale =
    read(
      'strokeScale',
      (t) => {
        const n = parseNumber(t);
        return n !== undefined && n > 0 && n <= 16 ? n : undefined;
      },
      'a number in (0, 16]',
    ) ?? params.strokeScale;
  params.blend = read('blend', inRange(0, 1), 'a number in [0, 1]') ?? params.blend;
  params.strokes =
    read(
      'strokes',
      (t) => {
        const list = t.split(',').map((p) => p.trim());
        const ok = list.every((p) => /^\/(?!\/)[^\\]*\.(png|jpe?g|tga)$/i.test(p));
        return ok && list.length === params.buckets ? list : undefined;
      },
      `${params.buckets} image paths on this site (.png, .jpg or .tga), darkest first, one per bucket`,
    ) ?? params.strokes;
  params.debug =
    read('debug', oneOf(['none', 'buckets'] as const), 'none or buckets') ?? params.debug;
  params.shading = read('shading', inRange(0, 1), 'a number in [0, 1]') ?? params.shading;
  params.light =
    read(
      'light',
      (t) => {
        const v = parseList(t);
        return v && v.length === 3 && v.some((c) => c !== 0) ? (v as Vec3) : undefined;
      },
      'x,y,z, not all zero',
    ) ?? params.light;
  params.lightSpace =
    read('lightSpace', oneOf(['world', 'view'] as const), 'world or view') ?? params.lightSpace;
  params.outline =
    read(
      'outline',
      oneOf(['backface', 'silhouette', 'none'] as const),
      'backface, silhouette or none',
    ) ?? params.outline;
  params.width =
    read(
      'width',
      (t) => {
        const n = parseNumber(t);
        return n !== undefined && n > 0 && n <= MAX_OUTLINE_WIDTH ? n : undefined;
      },
      `a number in (0, ${MAX_OUTLINE_WIDTH}] (CSS pixels)`,
    ) ?? params.width;
  params.outlineColor =
    read('outlineColor', parseHexColor, 'a hex colour such as 000000 or %23ff0') ??
    params.outlineColor;
  params.crease = read('crease', inRange(0, 180), 'degrees in [0, 180]') ?? params.crease;
  params.normals =
    read('normals', oneOf(['file', 'computed'] as const), 'file or computed') ?? params.normals;
  params.color =
    read('color', oneOf(['flat', 'texture'] as const), 'flat or texture') ?? params.color;
  params.frame =
    read('frame', inRange(0, Number.MAX_SAFE_INTEGER), 'a frame number >= 0, such as 2.5') ??
    params.frame;
  params.background =
    read('background', parseHexColor, 'a hex colour such as 20242c') ?? params.background;
  // Same-site paths only: the page never fetches from another origin because of its URL.
  params.model =
    read(
      'model',
      (t) => (/^\/(?!\/)[^\\]*(\.md3|\.pk3|\/)$/i.test(t) ? t : undefined),
      'a path on this site ending in .md3, .pk3 or /',
    ) ?? params.model;
  const name = (t: string) =>
    /^[\w.-]{1,64}$/.test(t.trim()) ? t.trim().toLowerCase() : undefined;
  params.player = read('player', name, 'a player folder name') ?? params.player;
  params.skin = read('skin', name, 'a skin variant name') ?? params.skin;
  const animation = (t: string) =>
    /^(BOTH|LEGS|TORSO)_[A-Z0-9]+$/.test(t.trim()) ? t.trim() : undefined;
  params.legs = read('legs', animation, 'an animation name such as LEGS_RUN') ?? params.legs;
  params.torso = read('torso', animation, 'an animation name such as TORSO_ATTACK') ?? params.torso;
  params.time =
    read('time', inRange(0, Number.MAX_SAFE_INTEGER), 'milliseconds >= 0') ?? params.time;
  params.lod =
    read(
      'lod',
      (t) => (t.trim() === 'auto' ? 'auto' : inRange(0, 2, true)(t)),
      '0, 1, 2 or auto',
    ) ?? params.lod;
  params.render = read('render', oneOf(['0', '1'] as const), '0 or 1') === '1';
  params.antialias = read('antialias', oneOf(['0', '1'] as const), '0 or 1') !== '0';
  return params;
}

/**
 * The settings that differ from the defaults as a query string (no `?`), the inverse of
 * parseParams: `parseParams(serializeParams(p))` gives `p` back. The page keeps it in its URL hash
 * and in localStorage, so that a link reproduces the view and a visit resumes the last one.
 */
export function serializeParams(params: AppParams): string {
  const out = new URLSearchParams();
  const hex = (n: number) => n.toString(16).padStart(6, '0');
  for (const name of PARAM_NAMES) {
    if (name === 'render') continue;
    const value = params[name];
    const fallback = APP_DEFAULTS[name];
    if (JSON.stringify(value) === JSON.stringify(fallback) || value === undefined) continue;
    let text: string;
    if (name === 'outlineColor' || name === 'background') text = hex(value as number);
    else if (typeof value === 'boolean') text = value ? '1' : '0';
    else if (Array.isArray(value)) text = value.join(',');
    else text = String(value);
    out.set(name, text);
  }
  return out.toString();
}
