import { describe, expect, it } from 'vitest';
import { type SuiteResults, suiteChecks, suiteFigures } from '../../bench/figures.js';
import { syntheticModel } from '../../bench/synthetic-md3.js';
import { markdownTable } from '../../bench/table.js';

type Scale = NonNullable<SuiteResults['scale']>;
const stats = (median: number) => ({ median, min: median, max: median });
const mode = (jsMs: number, coveredPixels = 5000) => ({
  wallMs: stats(10),
  jsMs: stats(jsMs),
  drawCalls: 32,
  triangles: 1000,
  coveredPixels,
});
function size(triangles: number, jsMs: number, coveredPixels = 5000): Scale['sizes'][number] {
  return {
    triangles,
    vertices: triangles,
    surfaces: 32,
    frames: 10,
    fileBytes: triangles * 60,
    parseMs: stats(1),
    buildMs: stats(triangles / 100),
    firstFrameMs: stats(5),
    loadMs: stats(6 + triangles / 100),
    modes: { cel: mode(jsMs, coveredPixels), celOutline: mode(jsMs), sketchGPU: mode(jsMs) },
  };
}
function scale(small: Scale['sizes'][number], large: Scale['sizes'][number]): Scale {
  const jsGrowth = Object.fromEntries(
    Object.keys(small.modes).map((k) => [
      k,
      large.modes[k].jsMs.median / small.modes[k].jsMs.median,
    ]),
  );
  return {
    browser: 'chromium',
    webgl: { renderer: 'SwiftShader', version: 'WebGL 2.0' },
    canvas: { width: 640, height: 480 },
    warmupFrames: 1,
    frames: 2,
    loads: 1,
    surfaces: 32,
    sizes: [small, large],
    slopeMsPerKTriangles: {},
    jsGrowth,
    targets: { jsGrowth: 1.5 },
    pass: { jsGrowth: Object.values(jsGrowth).every((g) => g <= 1.5) },
    totalSeconds: 1,
  };
}

describe('the benchmark table', () => {
  it('holds each figure with its same-run baseline, ratio and whether its target holds', () => {
    const flat = suiteFigures({ scale: scale(size(1000, 1), size(10000, 1.2)) });
    const growth = flat.filter((f) => f.figure.includes('JS ms per frame'));
    expect(growth.map((f) => f.met)).toEqual([true, true, true]);
    expect(growth[0]).toMatchObject({ value: '1.2 ms', baseline: '1 ms', ratio: '1.2x' });
    const grown = suiteFigures({ scale: scale(size(1000, 1), size(10000, 3)) });
    expect(grown.filter((f) => f.met === false)).toHaveLength(3);
    const table = markdownTable(grown);
    expect(table.split('\n')[0]).toBe(
      '| benchmark | figure | value | same-run baseline | ratio | target | met |',
    );
    expect(table).toContain('| **no** |');
  });

  it('escapes a pipe in a cell', () => {
    expect(markdownTable([{ bench: 'a|b', figure: 'f', value: '1' }])).toContain(
      '| a\\|b | f | 1 |',
    );
  });

  it('fails a benchmark that drew nothing, whatever its timings', () => {
    expect(suiteChecks({ scale: scale(size(1000, 1), size(10000, 1)) })).toEqual([]);
    expect(suiteChecks({ scale: scale(size(1000, 1), size(10000, 1, 0)) })).toEqual([
      'scale 10000 cel: drew 0 pixels',
    ]);
  });
});

describe('the scale benchmark synthetic models', () => {
  it('holds the triangles asked for within the format limits, in the surfaces asked for', () => {
    for (const [triangles, surfaces] of [
      [1_000, 32],
      [250_000, 32],
      [10_000, undefined],
    ] as const) {
      const m = syntheticModel(triangles, 3, surfaces);
      const count = m.surfaces.reduce((n, s) => n + s.indices.length / 3, 0);
      expect(Math.abs(count - triangles) / triangles).toBeLessThan(0.05);
      if (surfaces) expect(m.surfaces).toHaveLength(surfaces);
      for (const s of m.surfaces) {
        expect(s.numVerts).toBeLessThanOrEqual(4096);
        expect(s.indices.length / 3).toBeLessThanOrEqual(8192);
      }
    }
    expect(() => syntheticModel(300_000)).toThrow(/more than 32 surfaces/);
  });
});
