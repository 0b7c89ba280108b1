/**
 * The presets (presets.ts) written for people: each as the settings it stands for, spelled as
 * the CLI's flags and the page's URL parameters are.
 */
import { PRESET_NAMES, PRESETS, type PresetName } from './presets.js';
import { type SettingKey, settingOf } from './settings.js';
import { wrap } from './settings-docs.js';

/**
 * A preset's settings as `name value` pairs in the preset's order (`color texture`, ...), those
 * it leaves at their defaults out.
 */
export function presetValues(name: PresetName): [string, string][] {
  const pairs: [string, string][] = [];
  for (const [key, value] of Object.entries(PRESETS[name].settings)) {
    // Undefined: the setting's own default (even thresholds), which no flag spells.
    if (value === undefined) continue;
    const s = settingOf(key as SettingKey);
    pairs.push([s.name, s.format(value)]);
  }
  return pairs;
}

/**
 * `--help` lines for the presets: the name, its doc, then the flags it stands for, wrapped to
 * `width` columns.
 */
export function presetsHelp(indent = '  ', column = 32, width = 100): string {
  const lines: string[] = [];
  for (const name of PRESET_NAMES) {
    const flags = presetValues(name)
      .map(([flag, value]) => `--${flag} ${value}`)
      .join(' ');
    const text = `${PRESETS[name].doc}: ${flags}`;
    lines.push(...wrap(text, `${indent}${name}`.padEnd(column - 1), column, width));
  }
  return `${lines.join('\n')}\n`;
}
