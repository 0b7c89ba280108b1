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
  /** The animation stopped where it is (auto-rotation goes on, as in model-viewer). */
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
  /** `auto` or `eager` (default: load at once) or `lazy` (load once near the viewport). */
  loading: { name: 'loading', property: 'string' },
  /** Image URL shown until the model is drawn (and, with `reveal="manual"`, dismissed). */
  poster: { name: 'poster', property: 'string' },
  /** `auto` (default): the poster goes once the model is drawn; `manual`: on dismissPoster(). */
  reveal: { name: 'reveal', property: 'string' },
  /** The orbit centre, `X Y Z` in model units (`m`, `cm`, `mm`), each may be `auto`. */
  cameraTarget: { name: 'camera-target', property: 'string' },
  /** The camera's lower limits, `theta phi radius` as camera-orbit (auto: -∞ 22.5deg, inside none). */
  minCameraOrbit: { name: 'min-camera-orbit', property: 'string' },
  /** The camera's upper limits, `theta phi radius` as camera-orbit (auto: ∞ 157.5deg 100%). */
  maxCameraOrbit: { name: 'max-camera-orbit', property: 'string' },
  /** Milliseconds without interaction before auto-rotation starts or resumes (3000). */
  autoRotateDelay: { name: 'auto-rotate-delay', property: 'number' },
  /**
   * The animations to play, e.g. `BOTH_DEATH1` or `LEGS_RUN TORSO_ATTACK`: each on its part,
   * over legs-animation and torso-animation.
   */
  animationName: { name: 'animation-name', property: 'string' },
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

/**
 * `loading`: `auto` (the default) and `eager` load at once, `lazy` once the element is near the
 * viewport. (model-viewer's `auto` waits like `lazy`; here it keeps loading at once, as before.)
 */
export function parseLoading(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): 'eager' | 'lazy' {
  const v = text?.trim().toLowerCase() ?? 'auto';
  if (v === 'lazy') return 'lazy';
  if (v !== 'auto' && v !== 'eager' && v !== '') {
    warn(`md3-toon: loading=${JSON.stringify(text)} ignored: expected auto, eager or lazy`);
  }
  return 'eager';
}

/** `reveal`: `auto` (the default: the poster goes once the model is drawn) or `manual`. */
export function parseReveal(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): 'auto' | 'manual' {
  const v = text?.trim().toLowerCase() ?? 'auto';
  if (v === 'manual') return 'manual';
  if (v !== 'auto' && v !== '') {
    warn(`md3-toon: reveal=${JSON.stringify(text)} ignored: expected auto or manual`);
  }
  return 'auto';
}

/** A length as model-viewer writes one: `1.5m`, `20cm`, `5mm` or a bare number (model units). */
export function parseLength(text: string): number | undefined {
  const m = /^([+-]?(?:\d+\.?\d*|\.\d+))(m|cm|mm)?$/.exec(text.trim());
  if (!m) return undefined;
  return Number(m[1]) * (m[2] === 'cm' ? 0.01 : m[2] === 'mm' ? 0.001 : 1);
}

/** `camera-target`: the orbit centre per axis (world axes, Y up); undefined: the model's centre. */
export interface CameraTarget {
  x: number | undefined;
  y: number | undefined;
  z: number | undefined;
}

/**
 * `camera-target="X Y Z"`, each a length (`m`, `cm`, `mm`, bare: model units) or `auto` (that
 * axis of the bounding box's centre); `auto` or absent for all three. Warns and gives all-auto
 * for anything else.
 */
export function parseCameraTarget(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): CameraTarget {
  const none: CameraTarget = { x: undefined, y: undefined, z: undefined };
  if (text === null || text.trim() === '' || text.trim() === 'auto') return none;
  const parts = text.trim().split(/\s+/);
  const values = parts.map((p) => (p === 'auto' ? undefined : (parseLength(p) ?? null)));
  if (parts.length > 3 || values.includes(null)) {
    warn(
      `md3-toon: camera-target=${JSON.stringify(text)} ignored: expected "X Y Z" lengths or auto, such as "0m 20m auto"`,
    );
    return none;
  }
  const [x, y, z] = values as (number | undefined)[];
  return { x, y, z };
}

/**
 * `min-camera-orbit` / `max-camera-orbit`: `theta phi radius` as camera-orbit writes them, each
 * `auto` (undefined here: the default limit) or missing.
 */
export interface OrbitLimit {
  theta: number | undefined;
  phi: number | undefined;
  radius: { value: number; unit: 'percent' | 'units' } | undefined;
}

/** The radius of an orbit: `120%` of the framing distance, or a length. */
function parseRadius(text: string): OrbitLimit['radius'] | null {
  const percent = /^(\d+\.?\d*|\.\d+)%$/.exec(text);
  if (percent) return { value: Number(percent[1]), unit: 'percent' };
  const length = parseLength(text);
  return length === undefined || length < 0 ? null : { value: length, unit: 'units' };
}

export function parseOrbitLimit(
  name: 'min-camera-orbit' | 'max-camera-orbit',
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): OrbitLimit {
  const none: OrbitLimit = { theta: undefined, phi: undefined, radius: undefined };
  if (text === null || text.trim() === '' || text.trim() === 'auto') return none;
  const parts = text.trim().split(/\s+/);
  const angle = (t: string | undefined) =>
    t === undefined || t === 'auto' ? undefined : (parseAngle(t) ?? null);
  const theta = angle(parts[0]);
  const phi = angle(parts[1]);
  const radius = parts[2] === undefined || parts[2] === 'auto' ? undefined : parseRadius(parts[2]);
  if (parts.length > 3 || theta === null || phi === null || radius === null) {
    warn(
      `md3-toon: ${name}=${JSON.stringify(text)} ignored: expected "theta phi radius", each an angle, a length or % of the framing, or auto, such as "-90deg 45deg 50%"`,
    );
    return none;
  }
  return { theta, phi, radius };
}

/** model-viewer's default `auto-rotate-delay`, ms. */
export const AUTO_ROTATE_DELAY = 3000;

/** `auto-rotate-delay`: milliseconds, 0 or more (3000 when absent or invalid, with a warning). */
export function parseAutoRotateDelay(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): number {
  if (text === null || text.trim() === '') return AUTO_ROTATE_DELAY;
  const n = Number(text.trim());
  if (!Number.isFinite(n) || n < 0) {
    warn(
      `md3-toon: auto-rotate-delay=${JSON.stringify(text)} ignored: expected milliseconds, 0 or more`,
    );
    return AUTO_ROTATE_DELAY;
  }
  return n;
}

/** What `animation-name` asks of each part (undefined: that part's own setting). */
export interface AnimationParts {
  legs: string | undefined;
  torso: string | undefined;
}

/**
 * `animation-name`: one or two animation.cfg names, space or comma separated: `LEGS_*` on the
 * legs, `TORSO_*` on the torso, `BOTH_*` on both (a later name wins for its part). Warns and
 * gives neither for anything else; whether the player has them is checked when played.
 */
export function parseAnimationName(
  text: string | null,
  warn: Warn = (m) => console.warn(m),
): AnimationParts {
  const parts: AnimationParts = { legs: undefined, torso: undefined };
  if (text === null || text.trim() === '') return parts;
  const names = text.trim().split(/[\s,]+/);
  if (names.length > 2 || names.some((n) => !/^(BOTH|LEGS|TORSO)_[A-Z0-9]+$/.test(n))) {
    warn(
      `md3-toon: animation-name=${JSON.stringify(text)} ignored: expected one or two animation names such as "LEGS_RUN TORSO_ATTACK"`,
    );
    return parts;
  }
  for (const name of names) {
    if (!name.startsWith('TORSO_')) parts.legs = name;
    if (!name.startsWith('LEGS_')) parts.torso = name;
  }
  return parts;
}
