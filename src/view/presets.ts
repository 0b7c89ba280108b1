/**
 * Named looks: groups of settings from the table (settings.ts), declared once here. A preset is
 * a base: `preset=thumbnail` on the page's URL, `--preset thumbnail` in the CLI, then any
 * setting given explicitly overrides it. Pure (no DOM, no three.js).
 */
import type { Settings } from './settings.js';

/** One preset: what it is for, and the settings it sets. */
export interface Preset {
  /** One line for `--help` and the README. */
  readonly doc: string;
  readonly settings: Readonly<Partial<Settings>>;
}

/**
 * Every preset by name. `report` is the founding report's flat look; `thumbnail` reads at
 * 128 px: the texture's colour times the tone, three tones, a light background (or
 * `--transparent`), a thinner outline that does not swallow a small picture's details.
 */
export const PRESETS = {
  report: {
    doc: "the founding report's flat look: cel, each surface's average texture colour, 2 tones, dot(N, L) per vertex, even thresholds, shading factor 0.5, a 3 px black back-face outline",
    settings: {
      mode: 'cel',
      shade: 'vertex',
      color: 'flat',
      tones: 2,
      thresholds: undefined,
      shadingFactor: 0.5,
      outline: 'backface',
      outlineWidth: 3,
      outlineColor: 0x000000,
    },
  },
  thumbnail: {
    doc: 'reads at 128 px: cel, the texture colour times the tone, 3 tones, a 1.5 px outline, a light background (--transparent: none)',
    settings: {
      mode: 'cel',
      shade: 'vertex',
      color: 'texture',
      tones: 3,
      thresholds: undefined,
      shadingFactor: 0.6,
      outline: 'backface',
      outlineWidth: 1.5,
      outlineColor: 0x000000,
      background: 0xeeeeee,
    },
  },
} as const satisfies Record<string, Preset>;

export type PresetName = keyof typeof PRESETS;

/** The presets' names, in table order. */
export const PRESET_NAMES = Object.keys(PRESETS) as PresetName[];

/** Whether `name` is a preset's name. */
export function isPresetName(name: string): name is PresetName {
  return Object.hasOwn(PRESETS, name);
}

/** What a valid preset name looks like (for warnings and usage errors). */
export const PRESET_EXPECTED = `a preset: ${PRESET_NAMES.join(' or ')}`;

/** A preset's settings (a fresh copy), or undefined for a name that is no preset. */
export function presetSettings(name: string): Partial<Settings> | undefined {
  const trimmed = name.trim();
  return isPresetName(trimmed) ? { ...PRESETS[trimmed].settings } : undefined;
}
