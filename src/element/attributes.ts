/**
 * `<md3-viewer>`'s attributes, read with the page's own parser (src/view/settings.ts): the same
 * names mean the same values and the same checks on the page and on the element. Pure: no DOM.
 */
import {
  type AppParams,
  type ParamName,
  parseHexColor,
  parseParams,
  type Warn,
} from '../view/settings.js';

/** Attributes that are drawing settings: each is one of the page's parameters. */
export const SETTING_ATTRIBUTES = {
  mode: 'mode',
  tones: 'tones',
  thresholds: 'thresholds',
  'shading-factor': 'shading',
  buckets: 'buckets',
  'sketch-method': 'sketch',
  mapping: 'mapping',
  'stroke-scale': 'strokeScale',
  blend: 'blend',
  shade: 'shade',
  color: 'color',
  normals: 'normals',
  outline: 'outline',
  'outline-width': 'width',
  'outline-color': 'outlineColor',
  crease: 'crease',
  light: 'light',
  'light-space': 'lightSpace',
  skin: 'skin',
  lod: 'lod',
  'legs-animation': 'legs',
  'torso-animation': 'torso',
} as const satisfies Record<string, ParamName>;

export type SettingAttribute = keyof typeof SETTING_ATTRIBUTES;

/** Every attribute the element observes. */
export const OBSERVED_ATTRIBUTES = [
  'src',
  ...(Object.keys(SETTING_ATTRIBUTES) as SettingAttribute[]),
  'animation-speed',
  'paused',
  'auto-rotate',
  'camera-controls',
  'camera-orbit',
  'background',
  'alt',
  'loading',
] as const;

export type ObservedAttribute = (typeof OBSERVED_ATTRIBUTES)[number];

const PARAM_TO_ATTRIBUTE = new Map<string, string>(
  Object.entries(SETTING_ATTRIBUTES).map(([attribute, param]) => [param, attribute]),
);

/** Lists may be written with spaces (`light="1 2 3"`) or commas, as on the page. */
function list(text: string): string {
  return text
    .trim()
    .split(/[\s,]+/)
    .join(',');
}

/**
 * The drawing settings for the element's attributes (`get(name)` gives an attribute's value or
 * null). A value that does not parse keeps its default, with a warning naming the attribute.
 * Differs from the page's defaults in one way: the background is transparent unless given.
 */
export function settingsFromAttributes(
  get: (name: string) => string | null,
  warn: Warn = (m) => console.warn(m),
): AppParams {
  const search = new URLSearchParams();
  for (const [attribute, param] of Object.entries(SETTING_ATTRIBUTES)) {
    const value = get(attribute);
    if (value === null) continue;
    search.set(param, attribute === 'light' || attribute === 'thresholds' ? list(value) : value);
  }
  return parseParams(search, warn, (name) => PARAM_TO_ATTRIBUTE.get(name) ?? name);
}

/**
 * `background`: a hex colour (`#20242c`, `fff`), or `transparent` (the default: the page shows
 * through). Undefined for transparent; warns and gives transparent for anything else.
 */
export function parseBackground(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): number | undefined {
  if (text === null || text.trim() === '' || text.trim().toLowerCase() === 'transparent') {
    return undefined;
  }
  const color = parseHexColor(text);
  if (color === undefined) {
    warn(
      `md3-toon: background=${JSON.stringify(text)} ignored: expected a hex colour or transparent`,
    );
  }
  return color;
}

/** `animation-speed`: a number in [0, 16] (1: as authored). */
export function parseSpeed(text: string | null, warn: Warn = (m) => console.warn(m)): number {
  if (text === null) return 1;
  const n = Number(text.trim());
  if (text.trim() === '' || !Number.isFinite(n) || n < 0 || n > 16) {
    warn(`md3-toon: animation-speed=${JSON.stringify(text)} ignored: expected a number in [0, 16]`);
    return 1;
  }
  return n;
}

/**
 * Where the camera sits, around the model's centre: `camera-orbit="azimuth polar radius"`
 * (as model-viewer writes it). Angles in `deg` or `rad` (a bare number is degrees); the
 * radius in `%` of the framing distance, or in model units (`m` or a bare number). Any part may
 * be `auto` (the framing's own). Azimuth 0 looks at the model's front, polar 90deg from level.
 */
export interface CameraOrbit {
  /** Radians, or undefined for the framing's. */
  azimuth: number | undefined;
  polar: number | undefined;
  radius: { value: number; unit: 'percent' | 'units' } | undefined;
}

export function parseCameraOrbit(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): CameraOrbit {
  const none: CameraOrbit = { azimuth: undefined, polar: undefined, radius: undefined };
  if (text === null || text.trim() === '' || text.trim() === 'auto') return none;
  const parts = text.trim().split(/\s+/);
  const bad = () => {
    warn(
      `md3-toon: camera-orbit=${JSON.stringify(text)} ignored: expected "azimuth polar radius", such as "30deg 75deg 120%"`,
    );
    return none;
  };
  if (parts.length > 3) return bad();
  const angle = (t: string | undefined): number | undefined | null => {
    if (t === undefined || t === 'auto') return undefined;
    const m = /^([+-]?(?:\d+\.?\d*|\.\d+))(deg|rad)?$/.exec(t);
    if (!m) return null;
    const n = Number(m[1]);
    return m[2] === 'rad' ? n : (n * Math.PI) / 180;
  };
  const azimuth = angle(parts[0]);
  const polar = angle(parts[1]);
  if (azimuth === null || polar === null) return bad();
  let radius: CameraOrbit['radius'];
  if (parts[2] !== undefined && parts[2] !== 'auto') {
    const m = /^(\d+\.?\d*|\.\d+)(%|m)?$/.exec(parts[2]);
    if (!m || Number(m[1]) <= 0) return bad();
    radius = { value: Number(m[1]), unit: m[2] === '%' ? 'percent' : 'units' };
  }
  return { azimuth, polar, radius };
}

/** `loading`: `eager` (default) or `lazy` (fetch only near the viewport). */
export function parseLoading(text: string | null): 'eager' | 'lazy' {
  return text?.trim().toLowerCase() === 'lazy' ? 'lazy' : 'eager';
}
