/**
 * How sketch mode's code reaches the objects that draw it: imported with them (sketch-link.ts,
 * the bundler entries), or on first use (sketch-link-lazy.ts, which the standalone md3-viewer.js
 * is built with in its place). Here every module takes the lazy one, as in the standalone, and
 * each test imports them afresh (nothing loaded yet).
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeEach, describe, expect, it, vi } from 'vitest';
import { makeModel } from '../utils/md3-fixtures.js';

const UPPER = fileURLToPath(
  new URL('../../public/models/players/toonbot/upper.md3', import.meta.url),
);

/** Fresh modules, where sketch-link.js is the lazy one. */
function freshModules(): void {
  vi.resetModules();
  vi.doMock('../../src/three/sketch-link.js', () => import('../../src/three/sketch-link-lazy.js'));
}

beforeEach(freshModules);

describe('sketch mode loaded on first use', () => {
  it('has the same exports as the link it stands in for', async () => {
    const real = await vi.importActual<typeof import('../../src/three/sketch-link.js')>(
      '../../src/three/sketch-link.js',
    );
    const lazy = await import('../../src/three/sketch-link-lazy.js');
    const { SKETCH_PARTS } = await import('../../src/three/sketch-parts.js');
    expect(Object.keys(lazy).sort()).toEqual(Object.keys(real).sort());
    expect(real.sketchParts()).toBe(SKETCH_PARTS);
    expect(await real.loadSketch()).toBe(SKETCH_PARTS);
  });

  it('builds sketch-mode objects once loadSketch() has resolved, and cel ones before', async () => {
    const { MD3Object } = await import('../../src/three/md3-object.js');
    const { parseMD3 } = await import('../../src/formats/md3/read.js');
    const { loadSketch } = await import('../../src/three/sketch-link.js');
    const { SKETCH_PARTS } = await import('../../src/three/sketch-parts.js');
    const model = parseMD3(new Uint8Array(readFileSync(UPPER)));
    const cel = new MD3Object(model);
    expect(cel.style).toBe('cel');
    expect(() => new MD3Object(model, { style: 'sketch' })).toThrow(
      'md3-toon sketch: not loaded yet (await loadSketch() before building)',
    );
    expect(() => cel.setStyle('sketch')).toThrow(/not loaded yet/);
    const [first, second] = await Promise.all([loadSketch(), loadSketch()]);
    expect(first).toBe(SKETCH_PARTS);
    expect(second).toBe(first);
    const sketched = new MD3Object(model, { style: 'sketch', sketch: { method: 'cpu' } });
    expect(sketched.style).toBe('sketch');
    expect(sketched.surfaces.every((s) => s.sketchCPU !== undefined)).toBe(true);
    cel.setStyle('sketch');
    expect(cel.style).toBe('sketch');
    expect(cel.surfaces[0].sketchUniforms).toBeDefined();
  });

  it('is loaded by the stage before it builds or restyles in sketch mode', async () => {
    const { Stage } = await import('../../src/view/stage.js');
    const { defaultSettings } = await import('../../src/view/settings.js');
    const { sketchParts } = await import('../../src/three/sketch-link.js');
    const source = { kind: 'model', model: makeModel(2), label: 'box' } as const;
    const stage = new Stage(defaultSettings());
    await stage.show(source, false);
    expect(() => sketchParts()).toThrow(/not loaded yet/);
    stage.params.mode = 'sketch';
    await stage.rebuild();
    expect(stage.shown!.objects[0].style).toBe('sketch');
    stage.dispose();
    freshModules();
    const fresh = await import('../../src/view/stage.js');
    const link = await import('../../src/three/sketch-link.js');
    expect(() => link.sketchParts()).toThrow(/not loaded yet/);
    const sketchStage = new fresh.Stage({ ...defaultSettings(), mode: 'sketch' });
    await sketchStage.show(source, false);
    expect(sketchStage.shown!.objects[0].style).toBe('sketch');
    sketchStage.dispose();
  });
});
