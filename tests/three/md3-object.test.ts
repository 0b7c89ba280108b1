import { describe, expect, it } from 'vitest';
import { MD3Object } from '../../src/three/md3-object.js';
import { makeModel } from '../utils/md3-fixtures.js';

describe('MD3Object tags', () => {
  it('poses every tag by its own index, even when names repeat', () => {
    const model = makeModel(2);
    // Three tags, the last named like the first: tag 2 sits at a different origin.
    model.tags.names = ['tag_a', 'tag_b', 'tag_a'];
    const origins = new Float32Array(2 * 3 * 3);
    const axes = new Float32Array(2 * 3 * 9);
    for (let i = 0; i < 6; i++) {
      origins.set([i * 10, 0, 0], i * 3);
      axes.set([1, 0, 0, 0, 1, 0, 0, 0, 1], i * 9);
    }
    model.tags.origins = origins;
    model.tags.axes = axes;
    const object = new MD3Object(model, { outline: { mode: 'none' } });
    const tagB = object.tags.get('tag_b')!;
    // Quake X (forward) is three.js Z: tag 1 of frame 0 is at x = 10.
    expect(tagB.matrix.elements[14]).toBeCloseTo(10);
    // The map keeps the first tag_a, as the engine's name lookup does.
    expect(object.tags.get('tag_a')!.matrix.elements[14]).toBeCloseTo(0);
    // Both tag_a objects follow their own tag: 0 and 20.
    const named = object.children.filter((c) => c.name === 'tag_a');
    expect(named.map((c) => Math.round(c.matrix.elements[14]))).toEqual([0, 20]);
    object.setFrame(1, 1, 0);
    expect(tagB.matrix.elements[14]).toBeCloseTo(40);
    object.dispose();
  });
});
