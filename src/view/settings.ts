/**
 * Every drawing setting, declared once. Each entry of {@link SETTINGS} gives the setting's name
 * (the same on every face: the URL parameter `?outline-width=6`, the `<md3-viewer>` attribute
 * `outline-width="6"`, the CLI flag `--outline-width 6`; the property and the {@link Settings}
 * field are its camelCase, `outlineWidth`), older names still read, its parser and range, its
 * default, its line of documentation, how a change applies, and which faces offer it. The
 * settings type, the defaults, the URL parser and serialiser, the element's attributes and
 * properties, the CLI's flags and `--help`, and the README's table are all derived from it.
 *
 * Pure (no DOM, no three.js). A value that is missing takes its default; one that is invalid
 * takes its default too, with a warning, so a bad URL or attribute never breaks the view.
 */

import { BUDGET_DEFAULTS, type BudgetLimits } from '../formats/budget.js';
import { weaponPath } from '../formats/weapon.js';
import { PRESET_EXPECTED, presetSettings } from './presets.js';
import {
  animation,
  choice,
  color,
  FACES,
  type Face,
  type Faces,
  flag,
  inRange,
  name,
  numberIn,
  optionalNumber,
  type PropertyKind,
  type PropertyType,
  parseHexColor,
  parseList,
  type Setting,
  setting,
  subset,
  type Vec3,
} from './setting-kinds.js';

export {
  type Apply,
  type Face,
  type Faces,
  type ParseContext,
  type PropertyKind,
  type PropertyType,
  parseHexColor,
  type Setting,
  type Vec3,
} from './setting-kinds.js';

export const MAX_OUTLINE_WIDTH = 64;

const MiB = 1024 * 1024;

/**
 * A path on this site: starts with one `/`, no backslash, no control character, and
 * still on this site once the URL parser has normalised it (which drops tabs and newlines, so
 * `/\t/host/x` would otherwise reach `//host/x`, another origin).
 */
function isSitePath(text: string): boolean {
  if (!/^\/(?!\/)[^\\]*$/.test(text)) return false;
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (c < 0x20 || c === 0x7f) return false;
  }
  const base = 'https://site.invalid';
  try {
    return new URL(text, `${base}/`).origin === base;
  } catch {
    return false;
  }
}

/**
 * A `weapon` value as the model's path in the content: `NAME` (letters, digits, `_`, `-`) is
 * Quake 3's `models/weapons2/NAME/NAME.md3`; a path ending in `.md3` (relative, `/` or `\`,
 * no `..`) is taken as it is, lower-cased as the content's paths are.
 */
export function parseWeapon(text: string): string | undefined {
  const t = text.trim().toLowerCase().replace(/\\/g, '/');
  if (/^[a-z0-9_-]{1,64}$/.test(t)) return weaponPath(t);
  if (!/^[a-z0-9_.-]+(\/[a-z0-9_.-]+)*\.md3$/.test(t) || t.length > 256) return undefined;
  return t.split('/').some((part) => part === '..' || part === '.') ? undefined : t;
}

/**
 * The settings, in the order they are read (a parser may look at the ones before it). The doc
 * comment of each entry is the one TypeScript shows for {@link Settings} and the element's
 * property of the same name.
 */
export const SETTINGS = {
  /**
   * `cel`: the ramp; `sketch`: pencil strokes; `plain`: the textures unshaded; `normals`: the
   * normals as colours (a debug view).
   */
  mode: choice(['cel', 'sketch', 'plain', 'normals'] as const, 'cel', {
    name: 'mode',
    doc: 'cel shading, pencil sketch, the textures unshaded, or the normals as colours',
  }),
  /** Cel: dot(N, L) per `vertex` (the report's way) or per `fragment`. */
  shade: choice(['vertex', 'fragment'] as const, 'vertex', {
    name: 'shade',
    doc: 'cel: dot(N, L) per vertex (the report) or per fragment',
  }),
  /** Number of cel tones, 2..8. */
  tones: numberIn({ min: 2, max: 8, integer: true }, 2, {
    name: 'tones',
    doc: 'cel: number of tones',
  }),
  /** Number of sketch textures, 2..8. */
  buckets: numberIn({ min: 2, max: 8, integer: true }, 4, {
    name: 'buckets',
    doc: 'sketch: number of stroke textures',
  }),
  /**
   * Cel: `tones - 1` strictly ascending values in [0, 1]; sketch: `buckets - 1` in [-1, 1].
   * Undefined: evenly spaced.
   */
  thresholds: setting(
    {
      name: 'thresholds',
      doc: 'cel: tones-1 ascending values of clamp(dot(N, L), 0, 1); sketch: buckets-1 of dot(N, L) in [-1, 1] (default: even)',
      metavar: 'a,b,...',
      values: 'cel: tones - 1 ascending numbers in [0, 1]; sketch: buckets - 1 in [-1, 1]',
    },
    {
      default: undefined as number[] | undefined,
      parse: (t, c) => {
        const sketch = c.mode === 'sketch';
        const count = (sketch ? c.buckets : c.tones) - 1;
        const low = sketch ? -1 : 0;
        const list = parseList(t);
        if (!list || list.length !== count) return undefined;
        for (let i = 0; i < list.length; i++) {
          if (list[i] < low || list[i] > 1 || (i > 0 && list[i] <= list[i - 1])) return undefined;
        }
        return list;
      },
      expected: (c) => {
        const sketch = c.mode === 'sketch';
        const count = (sketch ? c.buckets : c.tones) - 1;
        return `${count} strictly ascending numbers in [${sketch ? -1 : 0}, 1] (one fewer than ${sketch ? 'buckets' : 'tones'})`;
      },
      format: (v) => (v ?? []).join(','),
      metavar: 'a,b,...',
      property: 'string',
    },
  ),
  /** Each darker tone is the previous times this, in linear light, in [0, 1]. */
  shadingFactor: numberIn({ min: 0, max: 1 }, 0.5, {
    name: 'shading-factor',
    urlAliases: ['shading'],
    doc: 'cel: each darker tone is the colour times this, in linear light',
  }),
  /** Sketch: `cpu` cuts triangles at bucket boundaries, `gpu` picks per pixel. */
  sketchMethod: choice(['cpu', 'gpu'] as const, 'cpu', {
    name: 'sketch-method',
    urlAliases: ['sketch'],
    flagAliases: ['sketch'],
    doc: 'sketch: exact triangle subdivision on the CPU, or per pixel on the GPU',
  }),
  /** Sketch texture coordinates. */
  mapping: choice(['screen', 'uv', 'object'] as const, 'screen', {
    name: 'mapping',
    doc: 'sketch: stroke texture coordinates',
  }),
  /** Sketch stroke size, (0, 16]. */
  strokeScale: numberIn({ min: 0, max: 16, aboveMin: true }, 1, {
    name: 'stroke-scale',
    urlAliases: ['strokeScale'],
    doc: 'sketch: stroke size',
  }),
  /** Sketch: blend band between neighbouring tones, in units of dot(N, L), [0, 1]. */
  blend: numberIn({ min: 0, max: 1 }, 0, {
    name: 'blend',
    doc: 'sketch: blend band between tones, in units of dot(N, L) (0: hard)',
  }),
  /**
   * Sketch: your own stroke images, one per bucket (darkest first). On the page, paths on its
   * site; in the CLI, image files.
   */
  strokes: setting(
    {
      name: 'strokes',
      apply: 'strokes',
      doc: 'sketch: your own stroke images (.png, .jpg, .tga), darkest first, one per bucket',
      metavar: 'a.png,b.png,...',
      values: 'buckets image paths: on the page, on its site; in the CLI, files',
    },
    {
      default: undefined as string[] | undefined,
      parse: (t, c) => {
        const list = t.trim().split(/[\s,]+/);
        const ok = list.every((p) => isSitePath(p) && /\.(png|jpe?g|tga)$/i.test(p));
        return ok && list.length === c.buckets ? list : undefined;
      },
      expected: (c) =>
        `${c.buckets} image paths on this site (.png, .jpg or .tga), darkest first, one per bucket`,
      format: (v) => (v ?? []).join(','),
      metavar: 'a.png,b.png,...',
      property: 'string',
    },
  ),
  /** Sketch: `buckets` draws each bucket in a flat colour (its boundaries alone). */
  debug: choice(['none', 'buckets'] as const, 'none', {
    name: 'debug',
    doc: 'sketch: buckets draws each bucket in a flat colour',
  }),
  /** Towards the light (not normalised; not all zero). */
  light: setting(
    { name: 'light', apply: 'light', doc: 'towards the light, world axes (Y up), not all zero' },
    {
      default: [0.4, 0.8, 0.6] as Vec3,
      parse: (t) => {
        const v = parseList(t);
        return v && v.length === 3 && v.some((c) => c !== 0) ? (v as Vec3) : undefined;
      },
      expected: 'x,y,z, not all zero',
      metavar: 'x,y,z',
      property: 'string',
    },
  ),
  /** `world`: the light stays put; `view`: it follows the camera. */
  lightSpace: choice(['world', 'view'] as const, 'world', {
    name: 'light-space',
    urlAliases: ['lightSpace'],
    doc: 'the light stays in the world, or follows the camera (view)',
  }),
  /** Which edges are inked. */
  outline: choice(['backface', 'silhouette', 'none'] as const, 'backface', {
    name: 'outline',
    doc: "outline: the report's back faces, silhouette and crease edges, or none",
  }),
  /** Outline width in CSS pixels, (0, 64]. */
  outlineWidth: numberIn({ min: 0, max: MAX_OUTLINE_WIDTH, aboveMin: true }, 3, {
    name: 'outline-width',
    urlAliases: ['width'],
    expected: `a number in (0, ${MAX_OUTLINE_WIDTH}] (CSS pixels)`,
    doc: 'outline width',
  }),
  /** Outline colour, 0xrrggbb. */
  outlineColor: color(0x000000, {
    name: 'outline-color',
    urlAliases: ['outlineColor'],
    doc: 'outline colour',
  }),
  /** Silhouette mode's crease angle in degrees, [0, 180]. */
  crease: numberIn({ min: 0, max: 180 }, 60, {
    name: 'crease',
    expected: 'degrees in [0, 180]',
    doc: 'silhouette outline: an edge whose faces turn more than this is inked',
  }),
  /** The edge classes inked; `auto`: the outline mode's. */
  outlineEdges: subset(['backface', 'silhouette', 'crease', 'boundary'] as const, {
    name: 'outline-edges',
    doc: 'edge classes inked: auto (backface: backface,boundary; silhouette: silhouette,crease,boundary) or a list',
  }),
  /** Width at the model's near side over its far side: 1 is even. */
  outlineDepthRatio: numberIn({ min: 1, max: 16 }, 1, {
    name: 'outline-depth-ratio',
    expected: 'a number in [1, 16] (near width / far width)',
    doc: 'outline: width at the near side of the model over the far side (1: even)',
  }),
  /** Edges shorter on screen than this (CSS px) are thinner; 0: off. */
  outlineLengthTaper: numberIn({ min: 0, max: 512 }, 0, {
    name: 'outline-length-taper',
    expected: 'a number in [0, 512] (CSS pixels)',
    doc: 'outline: edges shorter on screen than this many pixels are thinner, as inked (0: off)',
  }),
  /** One colour, or each surface's darkest ramp tone times `outline-ramp-factor`. */
  outlineColorFrom: choice(['color', 'ramp'] as const, 'color', {
    name: 'outline-color-from',
    doc: "outline: outline-color, or each surface's darkest tone times outline-ramp-factor",
  }),
  /** With `outline-color-from=ramp`: 0 black, 1 the darkest tone itself. */
  outlineRampFactor: numberIn({ min: 0, max: 1 }, 0.5, {
    name: 'outline-ramp-factor',
    doc: 'outline colour from the ramp: the darkest tone times this (0 black, 1 the tone)',
  }),
  /** `ink`: even antialiased lines; `pencil`: seeded strokes that stay on the model. */
  outlineStyle: choice(['ink', 'pencil'] as const, 'ink', {
    name: 'outline-style',
    doc: 'outline: even ink, or pencil strokes with wobble and overshoot (for sketch mode)',
  }),
  /** Seed of the pencil outline's strokes. */
  outlineSeed: numberIn({ min: 0, max: 65535, integer: true }, 1, {
    name: 'outline-seed',
    doc: "pencil outline: the strokes' seed",
  }),
  /** The file's normals or normals computed from the triangles. */
  normals: choice(['file', 'computed'] as const, 'file', {
    name: 'normals',
    doc: "the file's normals, or computed from the triangles",
  }),
  /** Cel: `flat` (the texture's average colour, the report's way) or `texture` times the tone. */
  color: choice(['flat', 'texture'] as const, 'flat', {
    name: 'color',
    doc: "cel: the texture's average colour (the report), or the texture times the tone",
  }),
  /** A fixed frame (e.g. 2.5) for a model; undefined: animated. */
  frame: optionalNumber(
    { min: 0, max: Number.MAX_SAFE_INTEGER },
    {
      name: 'frame',
      faces: 'url+cli',
      expected: 'a frame number >= 0, such as 2.5',
      doc: "a fixed frame of a model, or of a player's legs and torso; fractions blend towards the next (default: animated; CLI 0 for a model)",
    },
  ),
  /** Vertical field of view of the camera, in degrees. */
  fieldOfView: numberIn({ min: 1, max: 179 }, 40, {
    name: 'field-of-view',
    flagAliases: ['fov'],
    faces: 'url+cli',
    apply: 'view',
    expected: 'degrees from 1 to 179, such as 30',
    doc: "the camera's vertical field of view in degrees (<md3-viewer> has model-viewer's field-of-view attribute: 30deg, auto)",
  }),
  /**
   * The camera's bearing around the model's up axis in degrees: 0 in front of it, 90 at its
   * left side, 180 behind. Undefined: the usual three-quarter view (about 19.3).
   */
  yaw: optionalNumber(
    { min: -3600, max: 3600 },
    {
      name: 'yaw',
      faces: 'url+cli',
      apply: 'view',
      expected: 'degrees in [-3600, 3600], such as 45 (0: the front, 90: the left side)',
      doc: "the camera's bearing around the model in degrees: 0 its front, 90 its left side, 180 its back (default: about 19.3, three-quarter)",
    },
  ),
  /** The camera's height above the horizon in degrees, [-89, 89]. Undefined: about 8.1. */
  pitch: optionalNumber(
    { min: -89, max: 89 },
    {
      name: 'pitch',
      faces: 'url+cli',
      apply: 'view',
      expected: 'degrees in [-89, 89], such as 30',
      doc: 'the camera in degrees above the horizon (default: about 8.1)',
    },
  ),
  /**
   * The share of the picture's width and height left free on each side of the model's
   * bounding box, [0, 0.45]. Undefined: the usual framing (1.6 times the box's diagonal away).
   */
  margin: optionalNumber(
    { min: 0, max: 0.45 },
    {
      name: 'margin',
      faces: 'url+cli',
      apply: 'view',
      expected: 'a share of the picture in [0, 0.45], such as 0.05',
      doc: "fit the model's bounding box to the picture less this share on each side (default: the usual, looser framing)",
    },
  ),
  /** Background colour, 0xrrggbb, or `transparent` (alpha 0 where nothing is drawn). */
  background: setting(
    {
      name: 'background',
      faces: 'url+cli',
      apply: 'view',
      doc: 'background colour, or transparent (a PNG with alpha 0 where nothing is drawn; CLI --transparent)',
    },
    {
      default: 0x20242c as number | 'transparent',
      parse: (t) => (t.trim().toLowerCase() === 'transparent' ? 'transparent' : parseHexColor(t)),
      expected: 'a hex colour such as 20242c or %23ff0, or transparent',
      format: (v) => (v === 'transparent' ? v : v.toString(16).padStart(6, '0')),
      metavar: 'RRGGBB|transparent',
      property: 'string',
    },
  ),
  /**
   * What to show instead of the sample, a path on this site: one `.md3`, a `.pk3`, or a folder
   * ending in `/` (a player folder).
   */
  model: setting(
    {
      name: 'model',
      faces: 'url',
      apply: 'load',
      doc: 'what to show, a path on this site: a .md3, a .pk3 or a player folder ending in /',
    },
    {
      default: undefined as string | undefined,
      parse: (t) => (isSitePath(t) && /(\.md3|\.pk3|\/)$/i.test(t) ? t : undefined),
      expected: 'a path on this site ending in .md3, .pk3 or /',
      format: (v) => v ?? '',
      metavar: 'PATH',
      property: 'string',
    },
  ),
  /** With a .pk3 or folder `model`: the player to show (default: the first by name). */
  player: name(undefined, 'a player folder name', {
    name: 'player',
    faces: 'url',
    apply: 'load',
    doc: 'with a .pk3 model: the player to show (default: the first)',
  }),
  /** Player skin variant. */
  skin: name('default', 'a skin variant name', {
    name: 'skin',
    apply: 'skin',
    doc: 'player: skin variant',
  }) as Setting<string, 'all', 'string'>,
  /** The legs' animation (default: the player's LEGS_IDLE). */
  legsAnimation: animation('LEGS_RUN', {
    name: 'legs-animation',
    urlAliases: ['legs'],
    flagAliases: ['legs'],
    apply: 'animation',
    doc: "player: the legs' animation (default LEGS_IDLE)",
  }),
  /** The torso's animation (default: the player's TORSO_STAND). */
  torsoAnimation: animation('TORSO_ATTACK', {
    name: 'torso-animation',
    urlAliases: ['torso'],
    flagAliases: ['torso'],
    apply: 'animation',
    doc: "player: the torso's animation (default TORSO_STAND)",
  }),
  /** A fixed animation time in ms for players (default: animated). */
  time: optionalNumber(
    { min: 0, max: Number.MAX_SAFE_INTEGER },
    {
      name: 'time',
      faces: 'url+cli',
      metavar: 'MS',
      expected: 'milliseconds >= 0',
      doc: 'player: a fixed animation time in ms (default: animated; CLI 0)',
    },
  ),
  /** Player level of detail: 0, 1, 2 or auto. */
  lod: setting(
    { name: 'lod', doc: 'player: level of detail' },
    {
      default: 0 as number | 'auto',
      parse: (t) => (t.trim() === 'auto' ? 'auto' : inRange({ min: 0, max: 2, integer: true })(t)),
      expected: '0, 1, 2 or auto',
      metavar: '0|1|2|auto',
      property: 'string',
    },
  ),
  /**
   * Player: a weapon on the torso's `tag_weapon`, as the game holds it (its `NAME_barrel.md3`
   * on its `tag_barrel` when the content has one): a model of the content, or a short name
   * `NAME` for `models/weapons2/NAME/NAME.md3`.
   */
  weapon: setting(
    {
      name: 'weapon',
      doc: 'player: a weapon in the hand (on tag_weapon): NAME for models/weapons2/NAME/NAME.md3, or a .md3 path of the content',
      metavar: 'NAME|PATH',
    },
    {
      default: undefined as string | undefined,
      parse: parseWeapon,
      expected: 'a weapon name such as machinegun, or a .md3 path of the content',
      format: (v) => v ?? '',
      metavar: 'NAME|PATH',
      property: 'string',
    },
  ),
  /** Bytes one content may download (by ranges: each load), in MiB (1..65536; 256). */
  maxDownload: numberIn({ min: 1, max: 65536 }, BUDGET_DEFAULTS.download / MiB, {
    name: 'max-download',
    apply: 'content',
    remembered: false,
    expected: 'MiB in [1, 65536]',
    doc: 'budget: MiB one content may download (a .pk3, a folder, its images); read by ranges, MiB each model or player shown may fetch',
  }),
  /** Bytes one model or player shown may inflate, in MiB, failed reads counted (1..65536; 256). */
  maxInflated: numberIn({ min: 1, max: 65536 }, BUDGET_DEFAULTS.inflated / MiB, {
    name: 'max-inflated',
    apply: 'content',
    remembered: false,
    expected: 'MiB in [1, 65536]',
    doc: 'budget: MiB each model or player shown may inflate from the archives, failed reads counted',
  }),
  /** Texture pixels one content may hold at once, in Mi pixels (1..4096; 32). */
  maxTexturePixels: numberIn({ min: 1, max: 4096 }, BUDGET_DEFAULTS.texturePixels / MiB, {
    name: 'max-texture-pixels',
    apply: 'content',
    remembered: false,
    expected: 'Mi pixels in [1, 4096]',
    doc: 'budget: Mi pixels of textures one content may hold at once (each 4 bytes, again on the GPU); ones nothing shows are let go of first',
  }),
  /** Shader script text one content may read, in Mi characters (1..1024; 8). */
  maxShaderText: numberIn({ min: 1, max: 1024 }, BUDGET_DEFAULTS.shaderText / MiB, {
    name: 'max-shader-text',
    apply: 'content',
    remembered: false,
    expected: 'Mi characters in [1, 1024]',
    doc: 'budget: Mi characters of shader scripts one content may read',
  }),
  /** Bytes of any one file of the content, in MiB (1..2047; 32). */
  maxFile: numberIn({ min: 1, max: 2047 }, BUDGET_DEFAULTS.file / MiB, {
    name: 'max-file',
    apply: 'content',
    remembered: false,
    expected: 'MiB in [1, 2047]',
    doc: 'budget: MiB of any one file of the content (a model, an image, a script)',
  }),
  /** Read MD3 files past the format's maxima (1024 frames, 32 surfaces, 4096 vertices, 8192 triangles). */
  largeModels: flag(BUDGET_DEFAULTS.largeModels, {
    name: 'large-models',
    faces: 'all',
    apply: 'content',
    remembered: false,
    doc: "read MD3 files past the format's maxima (1024 frames, 32 surfaces, 4096 vertices, 8192 triangles); refused by default",
  }),
  /** Multisampled edges (`0`: one sample a pixel, e.g. to compare renderings). */
  antialias: flag(true, {
    name: 'antialias',
    faces: 'url+cli',
    apply: 'load',
    doc: 'multisampled edges (0: one sample a pixel)',
  }),
  /** The picture alone, no status line (what `md3-toon render` asks the page for). */
  render: flag(false, {
    name: 'render',
    faces: 'url',
    apply: 'load',
    remembered: false,
    doc: 'the picture alone, no panel or status line',
  }),
} as const;

export type SettingKey = keyof typeof SETTINGS;

/**
 * The URL parameter and CLI flag naming a preset (presets.ts): its settings are the base the
 * settings given override. Not a setting itself: nothing is drawn differently by its name.
 */
export const PRESET_PARAMETER = 'preset';

type ValueOf<S> = S extends Setting<infer T, Faces, PropertyKind> ? T : never;

/** Every setting's value, keyed by its camelCase name. */
export type Settings = { -readonly [K in SettingKey]: ValueOf<(typeof SETTINGS)[K]> };

/** The keys in table order. */
export const SETTING_KEYS = Object.keys(SETTINGS) as SettingKey[];

/** Each setting's declaration, whatever its value type (for code that loops over the table). */
export function settingOf(key: SettingKey): Setting<unknown> {
  return SETTINGS[key] as unknown as Setting<unknown>;
}

/** The keys a face offers, in table order. */
export function settingsFor(face: Face): SettingKey[] {
  return SETTING_KEYS.filter((k) => FACES[SETTINGS[k].faces].includes(face));
}

export const SETTING_DEFAULTS: Readonly<Settings> = Object.freeze(
  Object.fromEntries(SETTING_KEYS.map((k) => [k, SETTINGS[k].default])) as Settings,
);

/** A fresh copy of the defaults (nothing shared with {@link SETTING_DEFAULTS}). */
export function defaultSettings(overrides: Partial<Settings> = {}): Settings {
  return structuredClone({ ...SETTING_DEFAULTS, ...overrides }) as Settings;
}

/** The keys whose elements are settings of the element (`<md3-viewer>` attributes). */
type ElementKey = {
  [K in SettingKey]: (typeof SETTINGS)[K]['faces'] extends 'all' ? K : never;
}[SettingKey];

/**
 * The element's properties for its settings: each reflects the attribute of the setting's name
 * (numbers parsed, null when absent; strings as written).
 */
export type SettingProperties = {
  -readonly [K in ElementKey]: PropertyType<(typeof SETTINGS)[K]['property']>;
};

/** A value that did not parse: the setting, the name it was given under, and the text. */
export interface InvalidSetting {
  key: SettingKey;
  /** The name as given (a legacy alias, or the setting's name). */
  given: string;
  text: string;
  /** What a valid value looks like. */
  expected: string;
}

export type Warn = (message: string, invalid?: InvalidSetting) => void;

export interface ReadOptions {
  /** Which face's settings to read (default `url`). */
  face?: Face;
  /** Told of every unknown name and invalid value (default: console.warn). */
  warn?: Warn;
  /** Defaults other than the table's (the element's transparent background, the sample's). */
  defaults?: Partial<Settings>;
}

/**
 * Reads settings by name with `get` (the last value given; legacy aliases where the name itself
 * is absent). Missing and invalid values take their defaults; an invalid one warns. On the URL
 * and CLI faces, `get('preset')` names a preset (presets.ts) whose settings replace the
 * defaults; an unknown one warns.
 */
export function readSettings(
  get: (name: string) => string | null | undefined,
  options: ReadOptions = {},
): Settings {
  const warn = options.warn ?? ((m) => console.warn(m));
  const face = options.face ?? 'url';
  // A preset (the page's preset=, the CLI's --preset) is the base the values given override.
  const presetText = face === 'element' ? undefined : get(PRESET_PARAMETER);
  let preset: Partial<Settings> | undefined;
  if (presetText !== null && presetText !== undefined) {
    preset = presetSettings(presetText);
    if (!preset) {
      warn(
        `md3-toon: ${PRESET_PARAMETER}=${JSON.stringify(presetText)} ignored: expected ${PRESET_EXPECTED}`,
      );
    }
  }
  const settings = defaultSettings({ ...options.defaults, ...preset });
  const out = settings as Record<SettingKey, unknown>;
  for (const key of settingsFor(face)) {
    const s = settingOf(key);
    const names = face === 'cli' ? [s.name, ...s.flagAliases] : [s.name, ...s.urlAliases];
    let given: string | undefined;
    let text: string | undefined;
    for (const n of names) {
      const v = get(n);
      if (v !== null && v !== undefined) {
        given = n;
        text = v;
        break;
      }
    }
    if (text === undefined || given === undefined) continue;
    const value = s.parse(text, settings);
    if (value === undefined) {
      const expected = s.expected(settings);
      warn(`md3-toon: ${given}=${JSON.stringify(text)} ignored: expected ${expected}`, {
        key,
        given,
        text,
        expected,
      });
    } else {
      out[key] = value;
    }
  }
  return settings;
}

/** Every name the URL reads (settings and their aliases). */
export const URL_NAMES: ReadonlySet<string> = new Set([
  ...settingsFor('url').flatMap((k) => [SETTINGS[k].name, ...SETTINGS[k].urlAliases]),
  PRESET_PARAMETER,
]);

/**
 * The page's settings from a query string (`?a=1&b=2`, with or without `?`) or URLSearchParams.
 * Unknown names are ignored with a warning; so is a value that does not parse or is out of range.
 */
export function parseSettings(
  query: string | URLSearchParams,
  options: Omit<ReadOptions, 'face'> = {},
): Settings {
  const search = typeof query === 'string' ? new URLSearchParams(query) : query;
  const warn = options.warn ?? ((m) => console.warn(m));
  for (const n of new Set(search.keys())) {
    if (!URL_NAMES.has(n)) warn(`md3-toon: unknown parameter "${n}" ignored`);
  }
  return readSettings(
    (n) => {
      const all = search.getAll(n);
      return all.length > 0 ? all[all.length - 1] : undefined;
    },
    { ...options, face: 'url', warn },
  );
}

/**
 * The settings that differ from `defaults` as a query string (no `?`), under their names: the
 * inverse of {@link parseSettings}. The page keeps it in its URL hash and in localStorage, so
 * that a link reproduces the view and a visit resumes the last one.
 */
export function serializeSettings(
  settings: Readonly<Settings>,
  defaults: Readonly<Settings> = SETTING_DEFAULTS,
): string {
  const out = new URLSearchParams();
  for (const key of settingsFor('url')) {
    const s = settingOf(key);
    const value = settings[key];
    if (!s.remembered || value === undefined) continue;
    if (JSON.stringify(value) === JSON.stringify(defaults[key])) continue;
    out.set(s.name, s.format(value));
  }
  return out.toString();
}

/** The content budget the settings give (`max-download` and the others), for {@link ContentBudget}. */
export function budgetOf(settings: Readonly<Settings>): BudgetLimits {
  return {
    download: settings.maxDownload * MiB,
    inflated: settings.maxInflated * MiB,
    texturePixels: settings.maxTexturePixels * MiB,
    shaderText: settings.maxShaderText * MiB,
    file: settings.maxFile * MiB,
    largeModels: settings.largeModels,
  };
}
