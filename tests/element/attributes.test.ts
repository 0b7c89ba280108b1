import { describe, expect, it } from 'vitest';
import {
  OBSERVED_ATTRIBUTES,
  parseBackground,
  parseCameraOrbit,
  parseFieldOfView,
  parseLoading,
  parseRotationPerSecond,
  parseSpeed,
  settingsFromAttributes,
} from '../../src/element/attributes.js';
import { SETTING_DEFAULTS as APP_DEFAULTS } from '../../src/view/settings.js';

const attrs = (map: Record<string, string>) => (name: string) => map[name] ?? null;
const DEG = Math.PI / 180;

describe('settingsFromAttributes', () => {
  it('gives the page defaults for no attributes', () => {
    const warnings: string[] = [];
    const s = settingsFromAttributes(
      () => null,
      (m) => warnings.push(m),
    );
    expect(s).toEqual({ ...APP_DEFAULTS, light: [...APP_DEFAULTS.light] });
    expect(warnings).toEqual([]);
  });

  it('maps each attribute to its setting, lists with spaces or commas', () => {
    const s = settingsFromAttributes(
      attrs({
        mode: 'sketch',
        buckets: '5',
        thresholds: '-0.5 0  0.25,0.5',
        'shading-factor': '0.3',
        'outline-width': '2.5',
        'outline-color': '#ff8000',
        outline: 'silhouette',
        light: '1 2 3',
        'legs-animation': 'LEGS_RUN',
        'torso-animation': 'TORSO_ATTACK',
        skin: 'Blue',
        'sketch-method': 'gpu',
        mapping: 'uv',
        'stroke-scale': '2',
      }),
      () => {
        throw new Error('no warning expected');
      },
    );
    expect(s).toMatchObject({
      mode: 'sketch',
      buckets: 5,
      thresholds: [-0.5, 0, 0.25, 0.5],
      shadingFactor: 0.3,
      outlineWidth: 2.5,
      outlineColor: 0xff8000,
      outline: 'silhouette',
      light: [1, 2, 3],
      legsAnimation: 'LEGS_RUN',
      torsoAnimation: 'TORSO_ATTACK',
      skin: 'blue',
      sketchMethod: 'gpu',
      mapping: 'uv',
      strokeScale: 2,
    });
  });

  it('keeps the default for a bad value, warning with the attribute name', () => {
    const warnings: string[] = [];
    const s = settingsFromAttributes(
      attrs({ 'outline-width': 'wide', tones: '9', thresholds: '0.5 0.2', 'shading-factor': '-1' }),
      (m) => warnings.push(m),
    );
    expect(s.outlineWidth).toBe(APP_DEFAULTS.outlineWidth);
    expect(s.tones).toBe(APP_DEFAULTS.tones);
    expect(s.thresholds).toBeUndefined();
    expect(s.shadingFactor).toBe(APP_DEFAULTS.shadingFactor);
    expect(warnings).toHaveLength(4);
    expect(warnings[0]).toContain('tones="9" ignored');
    expect(warnings.some((w) => w.includes('outline-width="wide" ignored'))).toBe(true);
    expect(warnings.some((w) => w.includes('shading-factor="-1" ignored'))).toBe(true);
    expect(warnings.some((w) => w.includes('thresholds="0.5 0.2" ignored'))).toBe(true);
  });

  it('observes every attribute the element documents', () => {
    for (const name of [
      'src',
      'skin',
      'mode',
      'tones',
      'thresholds',
      'shading-factor',
      'buckets',
      'outline',
      'outline-width',
      'outline-color',
      'light',
      'legs-animation',
      'torso-animation',
      'animation-speed',
      'paused',
      'auto-rotate',
      'camera-controls',
      'camera-orbit',
      'background',
      'alt',
      'loading',
    ]) {
      expect(OBSERVED_ATTRIBUTES).toContain(name);
    }
  });
});

describe('element attribute values', () => {
  it('background: hex or transparent', () => {
    const warnings: string[] = [];
    const warn = (m: string) => warnings.push(m);
    expect(parseBackground(null, warn)).toBeUndefined();
    expect(parseBackground('transparent', warn)).toBeUndefined();
    expect(parseBackground('#fff', warn)).toBe(0xffffff);
    expect(parseBackground('20242c', warn)).toBe(0x20242c);
    expect(warnings).toEqual([]);
    expect(parseBackground('blue', warn)).toBeUndefined();
    expect(warnings[0]).toContain('background="blue" ignored');
  });

  it('camera-orbit: angles in deg or rad, radius in % or units, auto parts', () => {
    const o = parseCameraOrbit('30deg 75deg 120%');
    expect(o.azimuth).toBeCloseTo(30 * DEG, 12);
    expect(o.polar).toBeCloseTo(75 * DEG, 12);
    expect(o.radius).toEqual({ value: 120, unit: 'percent' });
    expect(parseCameraOrbit('1rad auto 50m')).toEqual({
      azimuth: 1,
      polar: undefined,
      radius: { value: 50, unit: 'units' },
    });
    expect(parseCameraOrbit('-45')).toMatchObject({ azimuth: -45 * DEG, polar: undefined });
    expect(parseCameraOrbit('auto')).toEqual({
      azimuth: undefined,
      polar: undefined,
      radius: undefined,
    });
    const warnings: string[] = [];
    for (const bad of ['30deg 75deg 0%', 'left', '1 2 3 4', '30deg 75deg -5']) {
      expect(parseCameraOrbit(bad, (m) => warnings.push(m)).azimuth).toBeUndefined();
    }
    expect(warnings).toHaveLength(4);
  });

  it('animation-speed and loading', () => {
    const warnings: string[] = [];
    expect(parseSpeed(null)).toBe(1);
    expect(parseSpeed('0.5')).toBe(0.5);
    expect(parseSpeed('fast', (m) => warnings.push(m))).toBe(1);
    expect(parseSpeed('-1', (m) => warnings.push(m))).toBe(1);
    expect(warnings).toHaveLength(2);
    expect(parseLoading('lazy')).toBe('lazy');
    expect(parseLoading('LAZY')).toBe('lazy');
    expect(parseLoading(null)).toBe('eager');
    expect(parseLoading('soon')).toBe('eager');
  });
});

describe("model-viewer's camera attributes", () => {
  it('reads field-of-view as an angle in (0, 180) degrees, else warns and keeps the default', () => {
    const warnings: string[] = [];
    const warn = (m: string) => warnings.push(m);
    expect(parseFieldOfView('30deg', warn)).toBe(30);
    expect(parseFieldOfView('45', warn)).toBe(45);
    expect(parseFieldOfView('0.5rad', warn)).toBeCloseTo(28.6479, 3);
    expect(parseFieldOfView('auto', warn)).toBeUndefined();
    expect(parseFieldOfView(null, warn)).toBeUndefined();
    expect(warnings).toEqual([]);
    for (const bad of ['0deg', '180deg', 'wide', '-10deg']) {
      expect(parseFieldOfView(bad, warn), bad).toBeUndefined();
    }
    expect(warnings).toHaveLength(4);
    expect(warnings[2]).toMatch(/field-of-view="wide" ignored/);
  });

  it('reads rotation-per-second in degrees a second (12 by default)', () => {
    const warnings: string[] = [];
    const warn = (m: string) => warnings.push(m);
    expect(parseRotationPerSecond(null, warn)).toBe(12);
    expect(parseRotationPerSecond('90deg', warn)).toBeCloseTo(90, 9);
    expect(parseRotationPerSecond('-30', warn)).toBeCloseTo(-30, 9);
    expect(parseRotationPerSecond(`${Math.PI}rad`, warn)).toBeCloseTo(180, 9);
    expect(warnings).toEqual([]);
    expect(parseRotationPerSecond('fast', warn)).toBe(12);
    expect(parseRotationPerSecond('2000deg', warn)).toBe(12);
    expect(warnings).toHaveLength(2);
  });
});
