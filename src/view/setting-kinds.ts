/**
 * The kinds of setting the settings table (settings.ts) is made of: a choice, a number in a
 * range, a colour, a name, a flag..., each with its parser, its `--help` placeholder, the type of
 * the element's property, and the faces that offer it. Pure: no DOM, no three.js.
 */

export type Vec3 = [number, number, number];

/** Where a setting can be given: the page's URL, the element's attributes, the CLI's flags. */
export type Face = 'url' | 'element' | 'cli';

/** Which faces offer a setting. */
export type Faces = 'all' | 'url+cli' | 'url';

export const FACES: Record<Faces, readonly Face[]> = {
  all: ['url', 'element', 'cli'],
  'url+cli': ['url', 'cli'],
  url: ['url'],
};

/**
 * How a change to a setting reaches what is shown: `rebuild` the model's objects, move the
 * `light` (uniforms only), `animation` (play it on the player), `skin` (rebuild, or read the
 * folder again for a skin it has not read), `strokes` (load the images, then rebuild), `view`
 * (redraw only), or `load` (what to load).
 */
/**
 * How a change applies: `content` reads the content again (a budget: what was refused may now
 * load), `load` starts the view afresh.
 */
export type Apply =
  'rebuild' | 'light' | 'animation' | 'skin' | 'strokes' | 'view' | 'load' | 'content';

/** The element property's type: numbers parsed from the attribute, strings as written. */
export type PropertyKind = 'number' | 'string' | 'boolean';

/** The type of an element property of a kind: numbers and strings are null when absent. */
export type PropertyType<P> = P extends 'number'
  ? number | null
  : P extends 'boolean'
    ? boolean
    : string | null;

/** What a parser may look at besides the text: the settings that come before it in the table. */
export interface ParseContext {
  readonly mode: string;
  readonly tones: number;
  readonly buckets: number;
}

/** One setting's declaration. */
export interface Setting<T, F extends Faces = Faces, P extends PropertyKind = PropertyKind> {
  /** The URL parameter, attribute and CLI flag (kebab-case). */
  readonly name: string;
  /** Older URL parameter names, still read (`width` for `outline-width`). */
  readonly urlAliases: readonly string[];
  /** Older CLI flag names, still accepted (`--legs` for `--legs-animation`). */
  readonly flagAliases: readonly string[];
  readonly default: T;
  /** The value for a written one; undefined when it is not valid. */
  parse(text: string, context: ParseContext): T | undefined;
  /** What a valid value looks like (for warnings and `--help`). */
  expected(context: ParseContext): string;
  /** The value written the way {@link parse} reads it. */
  format(value: T): string;
  /** The values a choice takes (empty for other settings), for menus. */
  readonly choices: readonly string[];
  /** The placeholder in `--help`, e.g. `N` or `cel|sketch`. */
  readonly metavar: string;
  /** One line for `--help`, the element's docs and the README. */
  readonly doc: string;
  /** What the README's table says the values are. */
  readonly values: string;
  readonly apply: Apply;
  readonly faces: F;
  readonly property: P;
  /** Kept in the page's hash and storage (false for one-shot settings such as `render`). */
  readonly remembered: boolean;
}

export interface Meta<F extends Faces> {
  name: string;
  doc: string;
  apply?: Apply;
  faces?: F;
  urlAliases?: readonly string[];
  flagAliases?: readonly string[];
  metavar?: string;
  remembered?: boolean;
  /** What the values are, for the README (default: what the parser expects). */
  values?: string;
}

export function setting<T, F extends Faces = 'all', P extends PropertyKind = PropertyKind>(
  meta: Meta<F>,
  spec: {
    default: T;
    parse(text: string, context: ParseContext): T | undefined;
    expected: string | ((context: ParseContext) => string);
    format?: (value: T) => string;
    metavar: string;
    property: P;
    choices?: readonly string[];
  },
): Setting<T, F, P> {
  const expected = spec.expected;
  return {
    name: meta.name,
    urlAliases: meta.urlAliases ?? [],
    flagAliases: meta.flagAliases ?? [],
    default: spec.default,
    parse: spec.parse,
    expected: typeof expected === 'string' ? () => expected : expected,
    format: spec.format ?? ((v) => (Array.isArray(v) ? v.join(',') : String(v))),
    choices: spec.choices ?? [],
    metavar: meta.metavar ?? spec.metavar,
    doc: meta.doc,
    values: meta.values ?? (typeof expected === 'string' ? expected : ''),
    apply: meta.apply ?? 'rebuild',
    faces: meta.faces ?? ('all' as F),
    property: spec.property,
    remembered: meta.remembered ?? true,
  };
}

/** A finite decimal number (no hex, no empty string, no `Infinity`). */
export function parseNumber(text: string): number | undefined {
  const t = text.trim();
  if (!/^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(t)) return undefined;
  const n = Number(t);
  return Number.isFinite(n) ? n : undefined;
}

/** Numbers separated by commas or spaces (`1,2,3`, `1 2 3`). */
export function parseList(text: string): number[] | undefined {
  const parts = text.trim().split(/[\s,]+/);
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

const hex6 = (n: number) => n.toString(16).padStart(6, '0');

function words(choices: readonly string[]): string {
  return choices.length <= 2
    ? choices.join(' or ')
    : `${choices.slice(0, -1).join(', ')} or ${choices[choices.length - 1]}`;
}

export function choice<const V extends readonly string[], F extends Faces = 'all'>(
  choices: V,
  fallback: V[number],
  meta: Meta<F>,
): Setting<V[number], F, 'string'> {
  return setting(meta, {
    default: fallback,
    parse: (text) =>
      (choices as readonly string[]).includes(text.trim()) ? (text.trim() as V[number]) : undefined,
    expected: words(choices),
    metavar: choices.join('|'),
    property: 'string',
    choices,
  });
}

/**
 * Some of `choices`, written with commas (`backface,crease`), each at most once, or `auto`:
 * what something else (a mode) picks.
 */
export function subset<const V extends readonly string[], F extends Faces = 'all'>(
  choices: V,
  meta: Meta<F>,
): Setting<'auto' | readonly V[number][], F, 'string'> {
  return setting(meta, {
    default: 'auto' as 'auto' | readonly V[number][],
    parse: (text) => {
      const t = text.trim();
      if (t === 'auto') return 'auto';
      const parts = t.split(/\s*,\s*/);
      const known = choices as readonly string[];
      if (!parts.every((p) => known.includes(p)) || new Set(parts).size !== parts.length) {
        return undefined;
      }
      // In the table's order: one value, one spelling.
      return known.filter((c) => parts.includes(c)) as V[number][];
    },
    expected: `auto, or some of ${words(choices)} with commas`,
    format: (v) => (v === 'auto' ? 'auto' : v.join(',')),
    metavar: `auto|${choices.join(',')}`,
    property: 'string',
    choices,
  });
}

export interface Range {
  min: number;
  max: number;
  /** `min` itself excluded. */
  aboveMin?: boolean;
  integer?: boolean;
}

export function inRange(range: Range): (text: string) => number | undefined {
  return (text) => {
    const n = parseNumber(text);
    if (n === undefined || n > range.max || (range.integer && !Number.isInteger(n))) {
      return undefined;
    }
    return n > range.min || (n === range.min && !range.aboveMin) ? n : undefined;
  };
}

function rangeText(range: Range, unit = ''): string {
  if (range.integer) return `an integer in ${range.min}..${range.max}`;
  return `a number in ${range.aboveMin ? '(' : '['}${range.min}, ${range.max}]${unit}`;
}

export function numberIn<F extends Faces = 'all'>(
  range: Range,
  fallback: number,
  meta: Meta<F> & { expected?: string },
): Setting<number, F, 'number'> {
  return setting(meta, {
    default: fallback,
    parse: inRange(range),
    expected: meta.expected ?? rangeText(range),
    metavar: 'N',
    property: 'number',
  });
}

/** A number that is undefined unless given (a fixed frame or time). */
export function optionalNumber<F extends Faces>(
  range: Range,
  meta: Meta<F> & { expected: string },
): Setting<number | undefined, F, 'number'> {
  return setting(meta, {
    default: undefined as number | undefined,
    parse: inRange(range),
    expected: meta.expected,
    format: (v) => String(v),
    metavar: 'N',
    property: 'number',
  });
}

export function color<F extends Faces = 'all'>(
  fallback: number,
  meta: Meta<F>,
): Setting<number, F, 'string'> {
  return setting(meta, {
    default: fallback,
    parse: parseHexColor,
    expected: `a hex colour such as ${hex6(fallback === 0 ? 0 : fallback)} or %23ff0`,
    format: hex6,
    metavar: 'RRGGBB',
    property: 'string',
  });
}

/** A name as a Quake 3 folder or skin has it: letters, digits, `.`, `_`, `-`; lower-cased. */
export function name<F extends Faces = 'all'>(
  fallback: string | undefined,
  what: string,
  meta: Meta<F>,
): Setting<string | undefined, F, 'string'> {
  return setting(meta, {
    default: fallback,
    parse: (t) => (/^[\w.-]{1,64}$/.test(t.trim()) ? t.trim().toLowerCase() : undefined),
    expected: what,
    format: (v) => v ?? '',
    metavar: 'NAME',
    property: 'string',
  });
}

export function animation<F extends Faces = 'all'>(
  example: string,
  meta: Meta<F>,
): Setting<string | undefined, F, 'string'> {
  return setting(meta, {
    default: undefined as string | undefined,
    parse: (t) => (/^(BOTH|LEGS|TORSO)_[A-Z0-9]+$/.test(t.trim()) ? t.trim() : undefined),
    expected: `an animation name such as ${example}`,
    format: (v) => v ?? '',
    metavar: 'ANIM',
    property: 'string',
  });
}

export function flag<F extends Faces>(
  fallback: boolean,
  meta: Meta<F>,
): Setting<boolean, F, 'boolean'> {
  return setting(meta, {
    default: fallback,
    // '' is an attribute given bare (`<md3-viewer large-models>`) or `?render` with no value.
    parse: (t) => {
      const v = t.trim();
      return v === '1' || v === '' ? true : v === '0' ? false : undefined;
    },
    expected: '0 or 1',
    format: (v) => (v ? '1' : '0'),
    metavar: '0|1',
    property: 'boolean',
  });
}
