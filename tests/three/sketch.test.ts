import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { PerspectiveCamera, Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import { positionsToYUp } from '../../src/formats/md3/coords.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { MD3Object } from '../../src/three/md3-object.js';
import { resolveSketchOptions, sketchFrequency } from '../../src/three/sketch-material.js';

const UPPER = fileURLToPath(
  new URL('../../public/models/players/toonbot/upper.md3', import.meta.url),
);

function sketched(method: 'cpu' | 'gpu' = 'cpu', buckets = 4) {
  const model = parseMD3(new Uint8Array(readFileSync(UPPER)));
  const object = new MD3Object(model, { style: 'sketch', sketch: { method, buckets } });
  object.updateMatrixWorld(true);
  return object;
}

describe('sketch options', () => {
  it('defaults to 4 buckets at j / 4, the CPU method and screen mapping', () => {
    expect(resolveSketchOptions()).toMatchObject({
      buckets: 4,
      thresholds: [0.25, 0.5, 0.75],
      method: 'cpu',
      mapping: 'screen',
      scale: 1,
      blend: 0,
    });
    expect(resolveSketchOptions({ thresholds: [-0.2, 0.4] }).buckets).toBe(3);
  });

  it.each([
    [{ buckets: 1 }, /buckets must be an integer in 2\.\.8/],
    [{ buckets: 9 }, /buckets must be an integer in 2\.\.8/],
    [{ buckets: 3, thresholds: [0.5] }, /3 buckets need 2 thresholds, got 1/],
    [{ thresholds: [0.5, 0.5] }, /strictly ascending/],
    [{ thresholds: [0.1, Number.NaN] }, /strictly ascending/],
    [{ scale: 0 }, /scale must be a positive number/],
    [{ blend: -1 }, /blend must be a number >= 0/],
  ])('rejects %o', (options, message) => {
    expect(() => resolveSketchOptions(options)).toThrow(message);
  });

  it('sizes strokes per mapping: screen strokes in CSS pixels at any pixel ratio', () => {
    const screen = { mapping: 'screen' as const, scale: 1 };
    expect(sketchFrequency(screen, 256, 1)).toBe(1 / 256);
    expect(sketchFrequency(screen, 256, 2)).toBe(1 / 512);
    expect(sketchFrequency({ mapping: 'uv', scale: 2 }, 256, 1)).toBe(2);
    expect(sketchFrequency({ mapping: 'object', scale: 1 }, 256, 1)).toBe(1 / 32);
  });
});

describe('MD3Object in sketch mode', () => {
  it('builds the CPU mesh with one draw group per bucket, and switches methods', () => {
    const object = sketched('cpu');
    const surface = object.surfaces[0];
    const cpu = surface.sketchCPU!;
    expect(cpu.visible).toBe(true);
    expect(surface.cel.visible).toBe(false);
    expect(cpu.geometry.groups).toHaveLength(4);
    expect(cpu.material).toHaveLength(4);
    object.sketchMethod = 'gpu';
    expect(cpu.visible).toBe(false);
    expect(surface.cel.visible).toBe(true);
    expect(surface.cel.material.name).toBe('md3-toon sketch (gpu)');
    object.dispose();
  });

  it('cuts for the current frame, in three.js axes, and only when something changed', () => {
    const object = sketched('cpu');
    const surface = object.surfaces[0];
    const cpu = surface.sketchCPU!;
    const camera = new PerspectiveCamera();
    object.setFrame(1, 2, 0.25);
    expect(cpu.update(camera)).toBe(true);
    expect(cpu.update(camera)).toBe(false);
    // The input vertices are frame 1 blended a quarter towards frame 2, turned Y up.
    const s = surface.surface;
    const n = s.numVerts * 3;
    const a = positionsToYUp(s.positions.slice(n, 2 * n));
    const b = positionsToYUp(s.positions.slice(2 * n, 3 * n));
    for (let i = 0; i < n; i++) {
      expect(cpu.buffers.positions[i]).toBeCloseTo(a[i] * 0.75 + b[i] * 0.25, 4);
    }
    // Every output triangle's s lies in its bucket.
    const thresholds = [Number.NEGATIVE_INFINITY, 0.25, 0.5, 0.75, Number.POSITIVE_INFINITY];
    const { indices, shades, bucketCounts, bucketCapacity } = cpu.buffers;
    let triangles = 0;
    for (let k = 0; k < 4; k++) {
      for (let i = k * bucketCapacity; i < k * bucketCapacity + bucketCounts[k]; i++) {
        const v = shades[indices[i]];
        expect(v).toBeGreaterThanOrEqual(thresholds[k] - 1e-5);
        expect(v).toBeLessThanOrEqual(thresholds[k + 1] + 1e-5);
      }
      expect(cpu.geometry.groups[k].count).toBe(bucketCounts[k]);
      triangles += bucketCounts[k] / 3;
    }
    // Some triangles were cut: more out than in.
    expect(triangles).toBeGreaterThan(s.indices.length / 3);

    // A new light, frame or threshold each redo the cut; the buffers stay the same objects.
    const before = cpu.buffers.indices;
    surface.sketchUniforms!.lightDirection.value = new Vector3(-1, 0.2, 0.1);
    expect(cpu.update(camera)).toBe(true);
    object.setFrame(3, 3, 0);
    expect(cpu.update(camera)).toBe(true);
    surface.sketchUniforms!.sketchThresholds.value[0] = 0.1;
    expect(cpu.update(camera)).toBe(true);
    expect(cpu.update(camera)).toBe(false);
    object.rotation.y = 1;
    object.updateMatrixWorld(true);
    expect(cpu.update(camera)).toBe(true);
    expect(cpu.buffers.indices).toBe(before);
    expect(cpu.updates).toBe(5);
    object.dispose();
  });

  it('shades with a light that follows the camera when asked', () => {
    const model = parseMD3(new Uint8Array(readFileSync(UPPER)));
    const object = new MD3Object(model, {
      style: 'sketch',
      sketch: { method: 'cpu' },
      light: { lightSpace: 'view' },
    });
    object.updateMatrixWorld(true);
    const cpu = object.surfaces[0].sketchCPU!;
    const camera = new PerspectiveCamera();
    camera.position.set(0, 0, 100);
    camera.updateMatrixWorld(true);
    expect(cpu.update(camera)).toBe(true);
    const first = Float32Array.from(cpu.buffers.shades.subarray(0, 50));
    expect(cpu.update(camera)).toBe(false);
    // Orbiting the camera moves a view-space light with it: a new cut, new shades.
    camera.position.set(100, 0, 0);
    camera.lookAt(0, 0, 0);
    camera.updateMatrixWorld(true);
    expect(cpu.update(camera)).toBe(true);
    expect(Array.from(cpu.buffers.shades.subarray(0, 50))).not.toEqual(Array.from(first));
    object.dispose();
  });

  it('refuses a stroke texture with fewer layers than buckets', () => {
    const model = parseMD3(new Uint8Array(readFileSync(UPPER)));
    const small = new MD3Object(model, { style: 'sketch', sketch: { buckets: 2 } });
    const strokes = small.surfaces[0].sketchUniforms!.sketchStrokes.value;
    expect(
      () => new MD3Object(model, { style: 'sketch', sketch: { buckets: 5, strokes } }),
    ).toThrow(/5 buckets but 2 stroke textures/);
    small.dispose();
  });
});
