/**
 * Every setting of the table reaches every face that offers it: the page's URL, `<md3-viewer>`'s
 * attribute and property, the CLI's flag (in `--help`, accepted, passed to the page). A setting
 * added to the table without an example here fails the first test, so none is forgotten.
 */
import { describe, expect, expectTypeOf, it } from 'vitest';
import { RENDER_USAGE, settingsQuery } from '../../src/cli/render.js';
import {
  OBSERVED_ATTRIBUTES,
  REFLECTED_PROPERTIES,
  settingsFromAttributes,
} from '../../src/element/attributes.js';
import { MD3ViewerElement } from '../../src/element/md3-viewer.js';
import {
  parseSettings,
  SETTING_DEFAULTS,
  SETTING_KEYS,
  SETTINGS,
  type SettingKey,
  settingOf,
  settingsFor,
} from '../../src/view/settings.js';
import { settingsTable } from '../../src/view/settings-docs.js';

/** A valid value other than the default for each setting, written as a user writes it. */
const EXAMPLES: Record<SettingKey, string> = {
  mode: 'sketch',
  shade: 'fragment',
  tones: '3',
  buckets: '3',
  thresholds: '-0.2,0.4',
  shadingFactor: '0.25',
  sketchMethod: 'gpu',
  mapping: 'uv',
  strokeScale: '2.5',
  blend: '0.2',
  strokes: '/a.png,/b.jpg,/c.tga',
  debug: 'buckets',
  light: '1,-2,0.5',
  lightSpace: 'view',
  outline: 'silhouette',
  outlineWidth: '6',
  outlineColor: 'ff00ff',
  crease: '30',
  outlineEdges: 'silhouette,boundary',
  outlineDepthRatio: '3',
  outlineLengthTaper: '12',
  outlineColorFrom: 'ramp',
  outlineRampFactor: '0.3',
  outlineStyle: 'pencil',
  outlineSeed: '7',
  normals: 'computed',
  color: 'texture',
  frame: '2.5',
  fieldOfView: '30',
  yaw: '-45',
  pitch: '30',
  margin: '0.05',
  background: 'ffffff',
  model: '/pak2.pk3',
  player: 'sergei',
  skin: 'blue',
  legsAnimation: 'LEGS_RUN',
  torsoAnimation: 'TORSO_ATTACK',
  time: '1500',
  lod: 'auto',
  weapon: 'machinegun',
  maxDownload: '512',
  maxInflated: '1024',
  maxTexturePixels: '64',
  maxShaderText: '16',
  maxFile: '64',
  largeModels: '1',
  antialias: '0',
  render: '1',
};

/** The settings the examples need beside them to be valid (thresholds and strokes count buckets). */
const CONTEXT = { mode: 'sketch', buckets: '3' };

function expectedValue(key: SettingKey): unknown {
  const s = settingOf(key);
  const context = { mode: 'sketch', tones: 2, buckets: 3 };
  return s.parse(EXAMPLES[key], context);
}

/** A stand-in for an element: the attribute methods the reflected properties use. */
function fakeElement(): {
  attributes: Map<string, string>;
  getAttribute(n: string): string | null;
  setAttribute(n: string, v: string): void;
  removeAttribute(n: string): void;
  hasAttribute(n: string): boolean;
  toggleAttribute(n: string, on: boolean): void;
} {
  const attributes = new Map<string, string>();
  return {
    attributes,
    getAttribute: (n) => attributes.get(n) ?? null,
    setAttribute: (n, v) => void attributes.set(n, v),
    removeAttribute: (n) => void attributes.delete(n),
    hasAttribute: (n) => attributes.has(n),
    toggleAttribute: (n, on) => void (on ? attributes.set(n, '') : attributes.delete(n)),
  };
}

describe('the settings table', () => {
  it('has an example for every setting, each valid and not the default', () => {
    expect(Object.keys(EXAMPLES).sort()).toEqual([...SETTING_KEYS].sort());
    for (const key of SETTING_KEYS) {
      const value = expectedValue(key);
      expect(value, key).toBeDefined();
      expect(JSON.stringify(value), key).not.toBe(JSON.stringify(SETTING_DEFAULTS[key]));
    }
  });

  it('names each setting as its key in kebab-case, each name and older name once', () => {
    const seen = new Set<string>();
    for (const key of SETTING_KEYS) {
      const s = SETTINGS[key];
      expect(s.name).toBe(key.replace(/[A-Z]/g, (c) => `-${c.toLowerCase()}`));
      for (const n of [s.name, ...s.urlAliases]) {
        expect(seen.has(`url:${n}`), n).toBe(false);
        seen.add(`url:${n}`);
      }
      expect(s.doc.length, key).toBeGreaterThan(5);
    }
  });

  it('offers every drawing setting of the page in the CLI', () => {
    const pageOnly = settingsFor('url').filter((k) => !settingsFor('cli').includes(k));
    // What to load and how the page shows it: the CLI gives these as its arguments.
    expect(pageOnly.sort()).toEqual(['model', 'player', 'render']);
  });
});

describe.each(settingsFor('url'))('URL: %s', (key) => {
  it('is read under its name, and under its older names', () => {
    const s = SETTINGS[key];
    for (const n of [s.name, ...s.urlAliases]) {
      const query = new URLSearchParams({ ...CONTEXT, [n]: EXAMPLES[key] });
      const warnings: string[] = [];
      const settings = parseSettings(query, { warn: (m) => warnings.push(m) });
      expect(warnings).toEqual([]);
      expect(settings[key]).toEqual(expectedValue(key));
    }
  });
});

describe('<md3-viewer> for TypeScript users', () => {
  it('types each setting property from the table (checked by tsc)', () => {
    expectTypeOf<MD3ViewerElement['outlineWidth']>().toEqualTypeOf<number | null>();
    expectTypeOf<MD3ViewerElement['shadingFactor']>().toEqualTypeOf<number | null>();
    expectTypeOf<MD3ViewerElement['legsAnimation']>().toEqualTypeOf<string | null>();
    expectTypeOf<MD3ViewerElement['cameraControls']>().toEqualTypeOf<boolean>();
    expectTypeOf<MD3ViewerElement>().not.toHaveProperty('frame');
    // Settings declared with the general builder are properties too.
    expectTypeOf<MD3ViewerElement['light']>().toEqualTypeOf<string | null>();
    expectTypeOf<MD3ViewerElement['thresholds']>().toEqualTypeOf<string | null>();
    expectTypeOf<MD3ViewerElement['lod']>().toEqualTypeOf<string | null>();
    expectTypeOf<MD3ViewerElement['strokes']>().toEqualTypeOf<string | null>();
    // Every observed attribute is a property too.
    expect(REFLECTED_PROPERTIES.map((p) => p.attribute).sort()).toEqual(
      [...OBSERVED_ATTRIBUTES].sort(),
    );
  });
});

describe.each(settingsFor('element'))('<md3-viewer>: %s', (key) => {
  const name = SETTINGS[key].name;
  it('is an observed attribute that sets the setting', () => {
    expect(OBSERVED_ATTRIBUTES).toContain(name);
    const attributes: Record<string, string> = { mode: 'sketch', buckets: '3' };
    attributes[name] = EXAMPLES[key];
    const warnings: string[] = [];
    const settings = settingsFromAttributes(
      (n) => attributes[n] ?? null,
      (m) => warnings.push(m),
    );
    expect(warnings).toEqual([]);
    expect(settings[key]).toEqual(expectedValue(key));
  });

  it('is a property that reflects the attribute, both ways', () => {
    const descriptor = Object.getOwnPropertyDescriptor(MD3ViewerElement.prototype, key);
    expect(descriptor?.get, `property ${key}`).toBeDefined();
    const element = fakeElement();
    const reflected = REFLECTED_PROPERTIES.find((p) => p.property === key);
    expect(reflected?.attribute).toBe(name);
    if (reflected?.kind === 'boolean') {
      // By presence, as HTML's boolean attributes: present (bare) is the setting's 1.
      expect(settingOf(key).parse('', { mode: 'cel', tones: 2, buckets: 4 })).toBe(true);
      descriptor?.set?.call(element, true);
      expect(element.attributes.get(name)).toBe('');
      expect(descriptor?.get?.call(element)).toBe(true);
      descriptor?.set?.call(element, false);
      expect(element.attributes.has(name)).toBe(false);
      expect(descriptor?.get?.call(element)).toBe(false);
      return;
    }
    const value = reflected?.kind === 'number' ? Number(EXAMPLES[key]) : EXAMPLES[key];
    descriptor?.set?.call(element, value);
    expect(element.attributes.get(name)).toBe(EXAMPLES[key]);
    expect(descriptor?.get?.call(element)).toBe(value);
    element.attributes.set(name, EXAMPLES[key]);
    expect(descriptor?.get?.call(element)).toBe(value);
    descriptor?.set?.call(element, null);
    expect(element.attributes.has(name)).toBe(false);
    expect(descriptor?.get?.call(element)).toBeNull();
  });
});

describe.each(settingsFor('cli'))('CLI: --%s', (key) => {
  const s = SETTINGS[key];
  it('is in --help', () => {
    expect(RENDER_USAGE).toMatch(
      new RegExp(`^  --${s.name} ${s.metavar.replace(/[|.]/g, '\\$&')}`, 'm'),
    );
  });

  it('reaches the page under the setting name, from the flag and its older names', () => {
    for (const flag of [s.name, ...s.flagAliases]) {
      const query = settingsQuery({ mode: 'sketch', buckets: '3', [flag]: EXAMPLES[key] });
      const warnings: string[] = [];
      const settings = parseSettings(query, { warn: (m) => warnings.push(m) });
      expect(warnings).toEqual([]);
      expect(query.get(s.name)).toBe(EXAMPLES[key]);
      expect(settings[key]).toEqual(expectedValue(key));
    }
  });

  it('is a usage error naming the flag for a bad value', () => {
    expect(() => settingsQuery({ [s.name]: '\u0000?' })).toThrow(
      new RegExp(`--${s.name} "\\\\u0000\\?": expected`),
    );
  });
});

describe('the README', () => {
  it('has the table of settings the table makes', async () => {
    const { readFileSync } = await import('node:fs');
    const readme = readFileSync(new URL('../../README.md', import.meta.url), 'utf8');
    expect(readme, 'run npm run docs:settings').toContain(settingsTable());
  });
});
