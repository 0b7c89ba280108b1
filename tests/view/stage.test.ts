import { describe, expect, it } from 'vitest';
import { defaultSettings } from '../../src/view/settings.js';
import { Stage } from '../../src/view/stage.js';
import { makeModel } from '../utils/md3-fixtures.js';

describe('Stage.rebuild', () => {
  it('restyles what is shown in place for a new mode; builds again for a new outline', async () => {
    const stage = new Stage(defaultSettings());
    await stage.show({ kind: 'model', model: makeModel(2), label: 'box' }, false);
    const shown = stage.shown!.objects[0];
    expect(shown.style).toBe('cel');
    stage.params.mode = 'sketch';
    await stage.rebuild();
    expect(stage.shown!.objects[0]).toBe(shown);
    expect(shown.style).toBe('sketch');
    expect(shown.surfaces[0].sketchMethod).toBe(stage.params.sketchMethod);
    stage.params.mode = 'cel';
    stage.params.tones = 3;
    await stage.rebuild();
    expect(stage.shown!.objects[0]).toBe(shown);
    expect(shown.style).toBe('cel');
    stage.params.outline = 'silhouette';
    await stage.rebuild();
    expect(stage.shown!.objects[0]).not.toBe(shown);
    stage.dispose();
  });
});

describe('Stage.afterDraw', () => {
  it('frees a replaced build only after the next draw, so its programs serve the new one', async () => {
    const stage = new Stage(defaultSettings());
    await stage.show({ kind: 'model', model: makeModel(2), label: 'a' }, false);
    const first = stage.shown!.objects[0];
    const disposed: string[] = [];
    first.traverse((o) => {
      const material = (o as { material?: { addEventListener(t: 'dispose', f: () => void): void } })
        .material;
      material?.addEventListener('dispose', () => disposed.push(o.name));
    });
    await stage.show({ kind: 'model', model: makeModel(3), label: 'b' }, false);
    expect(stage.shown!.objects[0]).not.toBe(first);
    // Replaced, out of the scene, but its materials (and with them three.js's programs) kept.
    expect(stage.scene.getObjectById(first.id)).toBeUndefined();
    expect(disposed).toEqual([]);
    stage.afterDraw();
    expect(disposed.length).toBeGreaterThan(0);
    const count = disposed.length;
    stage.afterDraw();
    expect(disposed.length).toBe(count);
    stage.dispose();
  });
});
