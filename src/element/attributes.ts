/**
 * `<md3-viewer>`'s attributes: the drawing settings of src/view/settings.ts (the same names,
 * values and checks as the page's URL and the CLI's flags), and the element's own. Pure: no DOM.
 */
import {
  type PropertyKind,
  type PropertyType,
  parseHexColor,
  readSettings,
  SETTINGS,
  type SettingKey,
  type Settings,
  settingsFor,
  type Warn,
} from '../view/settings.js';

/** The element's drawing settings, in table order. */
export const ELEMENT_SETTINGS: readonly SettingKey[] = settingsFor('element');

/** Each drawing setting's key by its attribute name. */
export const SETTING_BY_ATTRIBUTE: ReadonlyMap<string, SettingKey> = new Map(
  ELEMENT_SETTINGS.map((key) => [SETTINGS[key].name, key]),
);

/**
 * The element's own attributes, which are not drawing settings, and their properties' types.
 * The doc comment of each is the one TypeScript shows for the property.
 */
export const VIEW_ATTRIBUTES = {
  /** `.md3`, player folder URL ending in `/`, `.pk3`, or `pk3-url#path/in/archive`. */
  src: { name: 'src', property: 'string' },
  /** Animation speed, [0, 16] (1). */
  animationSpeed: { name: 'animation-speed', property: 'number' },
  /** Animation and auto-rotation stopped. */
  paused: { name: 'paused', property: 'boolean' },
  /** The camera turns around the model. */
  autoRotate: { name: 'auto-rotate', property: 'boolean' },
  /** Drag to orbit, wheel to zoom, keys when focused. */
  cameraControls: { name: 'camera-controls', property: 'boolean' },
  /** `azimuth polar radius`, e.g. `30deg 75deg 120%` (auto). */
  cameraOrbit: { name: 'camera-orbit', property: 'string' },
  /** The camera's vertical field of view, e.g. `30deg` (40deg, as the page's). */
  fieldOfView: { name: 'field-of-view', property: 'string' },
  /** Auto-rotation speed, e.g. `90deg` a second (12deg: 30 s a turn). */
  rotationPerSecond: { name: 'rotation-per-second', property: 'string' },
  /** With camera-controls: no zooming (wheel, pinch, `+`/`-`). */
  disableZoom: { name: 'disable-zoom', property: 'boolean' },
  /** With camera-controls: no panning (right-drag). */
  disablePan: { name: 'disable-pan', property: 'boolean' },
  /** Hex colour or `transparent` (default). */
  background: { name: 'background', property: 'string' },
  /** The accessible label (role img). */
  alt: { name: 'alt', property: 'string' },
  /** `eager` (default) or `lazy`. */
  loading: { name: 'loading', property: 'string' },
} as const satisfies Record<string, { name: string; property: PropertyKind }>;

/** The element's properties for its own attributes. */
export type ViewProperties = {
  -readonly [K in keyof typeof VIEW_ATTRIBUTES]: PropertyType<
    (typeof VIEW_ATTRIBUTES)[K]['property']
  >;
};

/** Every attribute the element observes. */
export const OBSERVED_ATTRIBUTES: readonly string[] = [
  ...Object.values(VIEW_ATTRIBUTES).map((a) => a.name),
  ...ELEMENT_SETTINGS.map((key) => SETTINGS[key].name),
];

/** Every property that reflects an attribute: its attribute and its type. */
export const REFLECTED_PROPERTIES: readonly {
  property: string;
  attribute: string;
  kind: PropertyKind;
}[] = [
  ...Object.entries(VIEW_ATTRIBUTES).map(([property, a]) => ({
    property,
    attribute: a.name,
    kind: a.property as PropertyKind,
  })),
  ...ELEMENT_SETTINGS.map((key) => ({
    property: key,
    attribute: SETTINGS[key].name,
    kind: SETTINGS[key].property as PropertyKind,
  })),
];

/**
 * The drawing settings for the element's attributes (`get(name)` gives an attribute's value or
 * null). A value that does not parse keeps its default, with a warning naming the attribute.
 */
export function settingsFromAttributes(
  get: (name: string) => string | null,
  warn: Warn = (m) => console.warn(m),
): Settings {
  return readSettings(get, { face: 'element', warn });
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

/** An angle as model-viewer writes one: `30deg`, `0.5rad` or a bare number of degrees; radians. */
export function parseAngle(text: string): number | undefined {
  const m = /^([+-]?(?:\d+\.?\d*|\.\d+))(deg|rad)?$/.exec(text.trim());
  if (!m) return undefined;
  const n = Number(m[1]);
  return m[2] === 'rad' ? n : (n * Math.PI) / 180;
}

/**
 * `field-of-view`: an angle in (0, 180) degrees, or `auto`/absent (undefined: the default).
 * Anything else warns and gives undefined.
 */
export function parseFieldOfView(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): number | undefined {
  if (text === null || text.trim() === '' || text.trim() === 'auto') return undefined;
  const m = /^(\d+\.?\d*|\.\d+)(deg|rad)?$/.exec(text.trim());
  // Degrees as written (no round trip through radians): 30deg is 30.
  const degrees = !m ? Number.NaN : m[2] === 'rad' ? (Number(m[1]) * 180) / Math.PI : Number(m[1]);
  if (!(degrees > 0 && degrees < 180)) {
    warn(
      `md3-toon: field-of-view=${JSON.stringify(text)} ignored: expected an angle in (0, 180) degrees, such as "30deg"`,
    );
    return undefined;
  }
  return degrees;
}

/** `rotation-per-second`: degrees a second (12 when absent or invalid, with a warning). */
export function parseRotationPerSecond(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): number {
  if (text === null || text.trim() === '' || text.trim() === 'auto') return 12;
  const radians = parseAngle(text);
  if (radians === undefined || Math.abs(radians) > 8 * Math.PI) {
    warn(
      `md3-toon: rotation-per-second=${JSON.stringify(text)} ignored: expected an angle a second up to 1440deg, such as "30deg"`,
    );
    return 12;
  }
  return (radians * 180) / Math.PI;
}

/** `loading`: `eager` (default) or `lazy` (fetch only near the viewport). */
export function parseLoading(text: string | null): 'eager' | 'lazy' {
  return text?.trim().toLowerCase() === 'lazy' ? 'lazy' : 'eager';
}
