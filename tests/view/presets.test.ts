/**
 * Presets: named groups of the table's settings, a base that the settings given override, on the
 * page's URL and in the CLI (its --help lists them with their flags).
 */
import { describe, expect, it } from 'vitest';
import { RENDER_USAGE, settingsQuery } from '../../src/cli/render.js';
import { PRESET_NAMES, PRESETS, presetSettings } from '../../src/view/presets.js';
import { presetValues } from '../../src/view/presets-docs.js';
import {
  parseSettings,
  readSettings,
  SETTING_DEFAULTS,
  SETTINGS,
  type SettingKey,
  settingOf,
} from '../../src/view/settings.js';

function parse(query: string) {
  const warnings: string[] = [];
  const params = parseSettings(query, { warn: (m) => warnings.push(m) });
  return { params, warnings };
}

describe('presets', () => {
  it('declares only settings of the table, each valid as its own parser reads it', () => {
    for (const name of PRESET_NAMES) {
      for (const [key, value] of Object.entries(PRESETS[name].settings)) {
        expect(Object.keys(SETTINGS), `${name}.${key}`).toContain(key);
        if (value === undefined) continue;
        const s = settingOf(key as SettingKey);
        expect(s.parse(s.format(value), SETTING_DEFAULTS), `${name}.${key}`).toEqual(value);
      }
    }
  });

  it('report is the founding report: flat colour, 2 tones, 0.5, a 3 px back-face outline', () => {
    const { params, warnings } = parse('preset=report&tones=5');
    expect(warnings).toEqual([]);
    // A base: the tones given override it, the rest is the report's.
    expect(params).toMatchObject({
      mode: 'cel',
      color: 'flat',
      tones: 5,
      shadingFactor: 0.5,
      outline: 'backface',
      outlineWidth: 3,
    });
  });

  it('thumbnail: texture colour times the tone, a light background, settings given override', () => {
    const base = parse('preset=thumbnail').params;
    expect(base).toMatchObject({ ...PRESETS.thumbnail.settings, color: 'texture' });
    expect(base.background).not.toBe(SETTING_DEFAULTS.background);
    const over = parse('preset=thumbnail&background=transparent&outline-width=4').params;
    expect(over).toMatchObject({ color: 'texture', background: 'transparent', outlineWidth: 4 });
  });

  it('checks the values given against the preset (thresholds against its tones)', () => {
    // thumbnail has 3 tones: two thresholds are right, one is not.
    expect(parse('preset=thumbnail&thresholds=0.3,0.6').params.thresholds).toEqual([0.3, 0.6]);
    const { params, warnings } = parse('preset=thumbnail&thresholds=0.5');
    expect(params.thresholds).toBeUndefined();
    expect(warnings.join('\n')).toContain('thresholds=');
  });

  it('warns about an unknown preset, naming the presets, and keeps the defaults', () => {
    const { params, warnings } = parse('preset=glossy&tones=4');
    expect(warnings).toHaveLength(1);
    expect(warnings[0]).toMatch(/preset="glossy" ignored: expected a preset: report or thumbnail/);
    expect(params).toEqual({ ...SETTING_DEFAULTS, tones: 4 });
    expect(presetSettings('glossy')).toBeUndefined();
    // Not a prototype's key either.
    expect(presetSettings('toString')).toBeUndefined();
  });

  it('is not read from the element (its attributes are observed one by one)', () => {
    const got = readSettings((n) => (n === 'preset' ? 'thumbnail' : null), { face: 'element' });
    expect(got.color).toBe(SETTING_DEFAULTS.color);
  });

  it('goes from the CLI to the page as preset=, with the flags given after it', () => {
    const query = settingsQuery({ preset: 'thumbnail', 'outline-width': '2' });
    expect(query.toString()).toBe('preset=thumbnail&outline-width=2');
    // A flag's value is checked against the preset's tones, as the page will read it.
    expect(() => settingsQuery({ preset: 'thumbnail', thresholds: '0.5' })).toThrow(
      /--thresholds "0.5": expected 2 strictly ascending numbers/,
    );
  });

  it('lists every preset in --help with the flags it stands for', () => {
    for (const name of PRESET_NAMES) {
      const flags = presetValues(name).map(([flag, value]) => `--${flag} ${value}`);
      const help = RENDER_USAGE.replace(/\s+/g, ' ');
      expect(help).toContain(` ${name} `);
      for (const f of flags) expect(help).toContain(f);
    }
    expect(presetValues('thumbnail')).toContainEqual(['color', 'texture']);
  });
});
