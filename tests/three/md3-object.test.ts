import { Color, SRGBColorSpace } from 'three';
import { describe, expect, it } from 'vitest';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { fileRecords } from '../../src/formats/md3/records.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { MD3Object } from '../../src/three/md3-object.js';
import { edgeClassBits, MODE_EDGES } from '../../src/three/outline.js';
import { darkestTone } from '../../src/toon/ramp.js';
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

describe('MD3Object outlines', () => {
  const outlines = (object: MD3Object) =>
    object.surfaces.map((s) => s.outline).filter((o) => o !== undefined);

  it('inks the classes of the mode, or those asked for, as edgeClasses bits', () => {
    const model = makeModel(2);
    const backface = new MD3Object(model, { outline: { mode: 'backface' } });
    const silhouette = new MD3Object(model, { outline: { mode: 'silhouette' } });
    const chosen = new MD3Object(model, { outline: { mode: 'backface', edges: ['crease'] } });
    const bits = (o: MD3Object) => outlines(o).map((m) => m.material.uniforms.edgeClasses.value);
    expect(outlines(backface).length).toBe(model.surfaces.length);
    expect(outlines(backface)[0].options.edges).toEqual(MODE_EDGES.backface);
    expect(bits(backface)[0]).toBe(edgeClassBits(['backface', 'boundary']));
    expect(bits(backface)[0]).toBe(1 | 8);
    expect(bits(silhouette)[0]).toBe(2 | 4 | 8);
    expect(bits(chosen)[0]).toBe(4);
    for (const o of [backface, silhouette, chosen]) o.dispose();
  });

  it('draws pencil lines with their own shader code, ink lines without it', () => {
    const model = makeModel(2);
    const ink = new MD3Object(model, {});
    const pencil = new MD3Object(model, { outline: { style: 'pencil', seed: 9 } });
    expect(outlines(ink)[0].material.defines).toEqual({});
    expect(outlines(pencil)[0].material.defines).toEqual({ OUTLINE_PENCIL: '' });
    expect(outlines(pencil)[0].material.uniforms.seed.value).toBe(9);
    expect(outlines(pencil)[0].material.uniforms.overshoot.value).toBeGreaterThan(0);
    expect(outlines(ink)[0].material.uniforms.overshoot.value).toBe(0);
    ink.dispose();
    pencil.dispose();
  });

  it("colours each surface's line from its ramp: the darkest tone times the factor", () => {
    const model = makeModel(2);
    const red: [number, number, number] = [0.8, 0.2, 0.1];
    const object = new MD3Object(model, {
      look: () => ({ color: red }),
      ramp: { tones: 2, shadingFactor: 0.5 },
      outline: { colorFrom: 'ramp', rampFactor: 0.5 },
    });
    const expected = new Color().setRGB(
      ...darkestTone(red, { tones: 2, shadingFactor: 0.5 }, 0.5),
      SRGBColorSpace,
    );
    const line = outlines(object)[0].color;
    expect(line.r).toBeCloseTo(expected.r, 6);
    expect(line.g).toBeCloseTo(expected.g, 6);
    expect(line.b).toBeCloseTo(expected.b, 6);
    // Darker than the lit colour, and not black.
    expect(line.getHex()).not.toBe(0);
    expect(line.r).toBeLessThan(new Color().setRGB(...red, SRGBColorSpace).r);
    object.dispose();
  });

  it('runs the depth falloff over the whole model, every surface on one bounds', () => {
    const model = makeModel(2);
    const object = new MD3Object(model, { outline: { depthRatio: 3 } });
    const bounds = outlines(object).map((o) => o.depthBounds);
    expect(bounds[0].object).toBe(object);
    for (const b of bounds) expect(b).toBe(bounds[0]);
    expect(bounds[0].sphere.radius).toBeGreaterThan(0);
    object.dispose();
  });
});

describe('MD3Object.setStyle', () => {
  it('switches cel and sketch in place: same geometry, frame texture and outline, old materials disposed', () => {
    const object = new MD3Object(makeModel(2));
    const surface = object.surfaces[0];
    const { geometry } = surface.cel;
    const frames = surface.frame.md3Frames.value;
    const outline = surface.outline;
    const cel = surface.cel.material;
    let disposed = 0;
    cel.addEventListener('dispose', () => disposed++);
    object.setStyle('sketch', { sketch: { method: 'cpu', buckets: 3 } });
    expect(object.style).toBe('sketch');
    expect(surface.style).toBe('sketch');
    expect(disposed).toBe(1);
    expect(surface.cel.geometry).toBe(geometry);
    expect(surface.frame.md3Frames.value).toBe(frames);
    expect(surface.outline).toBe(outline);
    expect(surface.sketchMethod).toBe('cpu');
    expect(surface.sketchCPU!.material).toHaveLength(3);
    expect(surface.cel.visible).toBe(false);
    const cpu = surface.sketchCPU!;
    object.setStyle('cel', { ramp: { tones: 3 } });
    expect(surface.cel.material.name).toBe('md3-toon cel');
    expect(surface.sketchCPU).toBeUndefined();
    expect(cpu.parent).toBeNull();
    expect(surface.cel.visible).toBe(true);
    expect(surface.sketchUniforms).toBeUndefined();
    // The ramp asked for: three tones.
    const ramp = surface.cel.material.uniforms.ramp.value as { image: { data: Uint8Array } };
    const data = ramp.image.data;
    const tones = new Set<number>();
    for (let i = 0; i < data.length; i += 4) tones.add(data[i]);
    expect(tones.size).toBe(3);
  });
});

describe('MD3Object of a parsed file', () => {
  it('builds cel and outline from the file records, decoding no floats', () => {
    const bytes = writeMD3(makeModel(3));
    const model = parseMD3(bytes);
    const object = new MD3Object(model, {});
    expect(outlinesOf(object)).toHaveLength(model.surfaces.length);
    for (const s of model.surfaces) expect(fileRecords(s)).toBeDefined();
    const reference = new MD3Object(makeModel(3), {});
    const radius = (o: MD3Object) => o.surfaces.map((s) => s.cel.geometry.boundingSphere?.radius);
    expect(radius(object)).toEqual(radius(reference));
    const first = (o: MD3Object) => o.surfaces.map((s) => s.cel.geometry.attributes.position.array);
    expect(first(object)).toEqual(first(reference));
    object.dispose();
    reference.dispose();
  });
});

function outlinesOf(object: MD3Object) {
  return object.surfaces.map((s) => s.outline).filter((o) => o !== undefined);
}
