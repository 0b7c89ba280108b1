import { describe, expect, it } from 'vitest';
import {
  OBSERVED_ATTRIBUTES,
  parseAnimationName,
  parseAutoRotateDelay,
  parseBackground,
  parseCameraOrbit,
  parseCameraTarget,
  parseFieldOfView,
  parseLength,
  parseLoading,
  parseOrbitLimit,
  parseReveal,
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
    expect(parseLoading('auto')).toBe('eager');
    expect(warnings).toHaveLength(2);
    expect(parseLoading('soon', (m) => warnings.push(m))).toBe('eager');
    expect(warnings[2]).toMatch(/loading="soon" ignored/);
  });

  it('reveal: auto unless manual, a warning for anything else', () => {
    const warnings: string[] = [];
    const warn = (m: string) => warnings.push(m);
    expect(parseReveal(null, warn)).toBe('auto');
    expect(parseReveal('manual', warn)).toBe('manual');
    expect(parseReveal('Manual', warn)).toBe('manual');
    expect(parseReveal('auto', warn)).toBe('auto');
    expect(warnings).toEqual([]);
    expect(parseReveal('interaction', warn)).toBe('auto');
    expect(warnings).toHaveLength(1);
  });

  it('animation-name: a part for each name, BOTH_ on both, else warns and names none', () => {
    const warnings: string[] = [];
    const warn = (m: string) => warnings.push(m);
    expect(parseAnimationName(null, warn)).toEqual({ legs: undefined, torso: undefined });
    expect(parseAnimationName('TORSO_ATTACK', warn)).toEqual({
      legs: undefined,
      torso: 'TORSO_ATTACK',
    });
    expect(parseAnimationName('LEGS_RUN, TORSO_GESTURE', warn)).toEqual({
      legs: 'LEGS_RUN',
      torso: 'TORSO_GESTURE',
    });
    expect(parseAnimationName('BOTH_DEATH1', warn)).toEqual({
      legs: 'BOTH_DEATH1',
      torso: 'BOTH_DEATH1',
    });
    expect(warnings).toEqual([]);
    expect(parseAnimationName('run', warn)).toEqual({ legs: undefined, torso: undefined });
    expect(parseAnimationName('LEGS_RUN LEGS_WALK TORSO_STAND', warn).legs).toBeUndefined();
    expect(warnings).toHaveLength(2);
    expect(warnings[0]).toMatch(/animation-name="run" ignored/);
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

describe("model-viewer's camera-target, limits and auto-rotate-delay", () => {
  it('reads lengths in m, cm, mm or bare model units', () => {
    expect(parseLength('1.5m')).toBe(1.5);
    expect(parseLength('20cm')).toBeCloseTo(0.2, 12);
    expect(parseLength('-5mm')).toBeCloseTo(-0.005, 12);
    expect(parseLength('12')).toBe(12);
    expect(parseLength('12px')).toBeUndefined();
  });

  it('reads camera-target per axis, auto for the model centre', () => {
    const warnings: string[] = [];
    const warn = (m: string) => warnings.push(m);
    expect(parseCameraTarget(null, warn)).toEqual({ x: undefined, y: undefined, z: undefined });
    expect(parseCameraTarget('auto', warn)).toEqual({ x: undefined, y: undefined, z: undefined });
    expect(parseCameraTarget('10m auto -50cm', warn)).toEqual({ x: 10, y: undefined, z: -0.5 });
    expect(parseCameraTarget('1 2', warn)).toEqual({ x: 1, y: 2, z: undefined });
    expect(warnings).toEqual([]);
    expect(parseCameraTarget('left', warn)).toEqual({ x: undefined, y: undefined, z: undefined });
    expect(parseCameraTarget('1 2 3 4', warn).x).toBeUndefined();
    expect(warnings).toHaveLength(2);
    expect(warnings[0]).toMatch(/camera-target="left" ignored/);
  });

  it('reads min/max-camera-orbit terms: angles, % of the framing or lengths, auto', () => {
    const warnings: string[] = [];
    const warn = (m: string) => warnings.push(m);
    expect(parseOrbitLimit('max-camera-orbit', 'auto', warn)).toEqual({
      theta: undefined,
      phi: undefined,
      radius: undefined,
    });
    const max = parseOrbitLimit('max-camera-orbit', '30deg auto 150%', warn);
    expect(max.theta).toBeCloseTo(30 * DEG, 12);
    expect(max.phi).toBeUndefined();
    expect(max.radius).toEqual({ value: 150, unit: 'percent' });
    const min = parseOrbitLimit('min-camera-orbit', '-1rad 10 40cm', warn);
    expect(min.theta).toBe(-1);
    expect(min.phi).toBeCloseTo(10 * DEG, 12);
    expect(min.radius?.value).toBeCloseTo(0.4, 12);
    expect(parseOrbitLimit('min-camera-orbit', 'auto 45deg', warn).phi).toBeCloseTo(45 * DEG, 12);
    expect(warnings).toEqual([]);
    expect(parseOrbitLimit('min-camera-orbit', 'Infinity', warn).theta).toBeUndefined();
    expect(parseOrbitLimit('max-camera-orbit', '0 0 -1m', warn).radius).toBeUndefined();
    expect(warnings).toHaveLength(2);
    expect(warnings[1]).toMatch(/^md3-toon: max-camera-orbit="0 0 -1m" ignored/);
  });

  it('reads auto-rotate-delay in ms, 3000 by default as model-viewer', () => {
    const warnings: string[] = [];
    const warn = (m: string) => warnings.push(m);
    expect(parseAutoRotateDelay(null, warn)).toBe(3000);
    expect(parseAutoRotateDelay('0', warn)).toBe(0);
    expect(parseAutoRotateDelay('250', warn)).toBe(250);
    expect(warnings).toEqual([]);
    expect(parseAutoRotateDelay('-5', warn)).toBe(3000);
    expect(parseAutoRotateDelay('soon', warn)).toBe(3000);
    expect(warnings).toHaveLength(2);
  });
});
