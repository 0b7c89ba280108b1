import fc from 'fast-check';
import { beforeAll, describe, expect, it } from 'vitest';
import { parseMD3 } from '../../../src/formats/md3/read.js';
import { PK3Archive } from '../../../src/formats/pk3.js';
import {
  buildSubdivisionTopology,
  createSubdivisionBatch,
  createSubdivisionBuffers,
  defaultThresholds,
  loadSubdivisionKernel,
  MAX_BUCKETS,
  type SubdivisionBatch,
  type SubdivisionBuffers,
  type SubdivisionTopology,
  subdivide,
  subdivideBatch,
} from '../../../src/geometry/subdivide/index.js';
import { weldSurface } from '../../../src/geometry/weld.js';
import { FUZZ_SEED } from '../../utils/fuzz.js';
import { readOpenArenaPk3 } from '../../utils/openarena.js';
import { fine, type ShadedMesh, soup } from '../../utils/subdivision-meshes.js';

/**
 * subdivideBatch (many surfaces, one kernel call) against subdivide on each surface alone with
 * the JavaScript engine: the same output per surface, bit for bit, on random sets of meshes and
 * on every OpenArena player surface at once; thresholds equal or shades on them (which the
 * batch leaves to the general passes); a bad shade anywhere changes no surface.
 */

const FAST_CHECK = { seed: FUZZ_SEED | 0, numRuns: 200 };

/** Where two arrays first differ (by Object.is) in `[from, to)`, else -1: quicker than toEqual. */
function firstDifference(a: ArrayLike<number>, b: ArrayLike<number>, from: number, to: number) {
  for (let i = from; i < to; i++) if (!Object.is(a[i], b[i])) return i;
  return -1;
}

function expectSame(a: SubdivisionBuffers, b: SubdivisionBuffers): void {
  expect(a.vertexCount).toBe(b.vertexCount);
  const n = b.vertexCount;
  expect(firstDifference(a.positions, b.positions, 0, n * 3)).toBe(-1);
  expect(firstDifference(a.uvs, b.uvs, 0, n * 2)).toBe(-1);
  expect(firstDifference(a.shades, b.shades, 0, n)).toBe(-1);
  expect(Array.from(a.bucketCounts)).toEqual(Array.from(b.bucketCounts));
  for (let k = 0; k < b.maxBuckets; k++) {
    const start = k * b.bucketCapacity;
    expect(firstDifference(a.indices, b.indices, start, start + b.bucketCounts[k])).toBe(-1);
  }
}

/** Writes each mesh's inputs in place into the batch's buffers. */
function fill(batch: SubdivisionBatch, meshes: readonly ShadedMesh[]): void {
  meshes.forEach((m, i) => {
    const out = batch.buffers[i];
    out.positions.set(m.positions.subarray(0, m.numVerts * 3));
    out.uvs.set(m.uvs.subarray(0, m.numVerts * 2));
    out.shades.set(m.shades.subarray(0, m.numVerts));
  });
}

function expectBatchAgrees(
  meshes: readonly ShadedMesh[],
  thresholds: number[],
  maxBuckets: number,
  engine: 'wasm' | 'js' = 'wasm',
): void {
  const topologies = meshes.map((m) => buildSubdivisionTopology(m.indices, m.numVerts, m.key));
  const batch = createSubdivisionBatch(topologies, maxBuckets, { engine });
  expect(batch.engine).toBe(engine);
  fill(batch, meshes);
  subdivideBatch(batch, thresholds);
  meshes.forEach((m, i) => {
    const js = createSubdivisionBuffers(topologies[i], maxBuckets, { engine: 'js' });
    subdivide(topologies[i], m.positions, m.uvs, m.shades, thresholds, js);
    expectSame(batch.buffers[i], js);
  });
}

const ascending = (values: number[]) => [...values].sort((a, b) => a - b);

beforeAll(async () => {
  expect(await loadSubdivisionKernel()).toBe(true);
});

describe(`subdivideBatch: each surface as subdivide cuts it alone (FUZZ_SEED=${FUZZ_SEED})`, () => {
  const meshes = fc.array(
    soup({ shade: fine, maxVerts: 12, maxTriangles: 20, repeatedCorners: true }),
    { minLength: 1, maxLength: 6 },
  );

  it('on random sets of meshes, with distinct thresholds, some shades on them or not', () => {
    fc.assert(
      fc.property(
        meshes,
        fc.uniqueArray(fine, { minLength: 1, maxLength: MAX_BUCKETS - 1 }),
        (ms, ts) => expectBatchAgrees(ms, ascending(ts), MAX_BUCKETS),
      ),
      FAST_CHECK,
    );
  });

  it('with buffers for fewer buckets, equal thresholds, and with the JavaScript engine', () => {
    fc.assert(
      fc.property(
        meshes,
        fc.integer({ min: 1, max: MAX_BUCKETS }),
        fc.array(fine, { maxLength: MAX_BUCKETS - 1 }),
        fc.constantFrom<'wasm' | 'js'>('wasm', 'js'),
        (ms, maxBuckets, ts, engine) =>
          expectBatchAgrees(ms, ascending(ts.slice(0, maxBuckets - 1)), maxBuckets, engine),
      ),
      FAST_CHECK,
    );
  });

  it('with a shade exactly on a threshold in one surface only', () => {
    const a = quad([0.1, 0.9, 0.5, 0.3]);
    const b = quad([0.2, 0.8, 0.6, 0.1]);
    expectBatchAgrees([a, b, a], [0.25, 0.5, 0.75], 4);
  });

  it('on every OpenArena player surface in one batch, at 4 and 8 buckets, again and again', () => {
    const archive = PK3Archive.open(readOpenArenaPk3());
    const surfaces: {
      topology: SubdivisionTopology;
      positions: Float32Array;
      st: Float32Array;
      normals: Float32Array;
    }[] = [];
    for (const entry of archive.list('.md3')) {
      for (const s of parseMD3(archive.read(entry)).surfaces) {
        const weld = weldSurface(s);
        surfaces.push({
          topology: buildSubdivisionTopology(s.indices, s.numVerts, weld.remap),
          positions: s.positions.slice(0, s.numVerts * 3),
          st: s.st,
          normals: s.normals,
        });
      }
    }
    expect(surfaces.length).toBeGreaterThan(100);
    for (const buckets of [4, 8]) {
      const batch = createSubdivisionBatch(
        surfaces.map((s) => s.topology),
        buckets,
      );
      expect(batch.engine).toBe('wasm');
      // One memory for them all.
      expect(batch.buffers[0].positions.buffer).toBe(batch.buffers.at(-1)?.indices.buffer);
      const js = surfaces.map((s) =>
        createSubdivisionBuffers(s.topology, buckets, { engine: 'js' }),
      );
      surfaces.forEach((s, i) => {
        batch.buffers[i].positions.set(s.positions);
        batch.buffers[i].uvs.set(s.st);
      });
      let cuts = 0;
      for (const [lx, ly, lz] of [
        [0.8, 0, 0.6],
        [-0.48, 0.64, 0.6],
        [0, -0.6, -0.8],
      ]) {
        surfaces.forEach((s, i) => {
          const shades = batch.buffers[i].shades;
          for (let v = 0; v < s.topology.numVerts; v++) {
            const n = s.normals.subarray(v * 3, v * 3 + 3);
            shades[v] = n[0] * lx + n[1] * ly + n[2] * lz;
          }
        });
        const ts = defaultThresholds(buckets);
        subdivideBatch(batch, ts);
        surfaces.forEach((s, i) => {
          const shades = batch.buffers[i].shades.slice(0, s.topology.numVerts);
          subdivide(s.topology, s.positions, s.st, shades, ts, js[i]);
          expectSame(batch.buffers[i], js[i]);
          cuts += js[i].vertexCount - s.topology.numVerts;
        });
      }
      expect(cuts).toBeGreaterThan(10_000);
    }
  });
});

/** A unit quad of two triangles with the given shades. */
function quad(shades: number[]): ShadedMesh {
  return {
    numVerts: 4,
    indices: new Uint32Array([0, 1, 2, 0, 2, 3]),
    positions: new Float32Array([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]),
    uvs: new Float32Array([0, 0, 1, 0, 1, 1, 0, 1]),
    shades: new Float32Array(shades),
  };
}

describe('subdivideBatch: errors', () => {
  it.each(['wasm', 'js'] as const)(
    'throws on a shade that is not finite, naming the surface, and changes no surface (%s)',
    (engine) => {
      const meshes = [quad([0.1, 0.9, 0.4, 0.6]), quad([0.2, 0.7, 0.3, 0.8])];
      const topologies = meshes.map((m) => buildSubdivisionTopology(m.indices, m.numVerts));
      const batch = createSubdivisionBatch(topologies, 4, { engine });
      fill(batch, meshes);
      subdivideBatch(batch, [0.25, 0.5, 0.75]);
      const before = batch.buffers.map((b) => ({
        positions: b.positions.slice(),
        indices: b.indices.slice(),
        counts: b.bucketCounts.slice(),
        vertexCount: b.vertexCount,
      }));
      batch.buffers[1].shades[2] = Number.NaN;
      batch.buffers[0].shades[0] = 0.6;
      expect(() => subdivideBatch(batch, [0.5])).toThrow(
        'subdivide: surface 1, vertex 2 has shade NaN, not finite',
      );
      batch.buffers.forEach((b, i) => {
        expect(b.positions).toEqual(before[i].positions);
        expect(b.indices).toEqual(before[i].indices);
        expect(b.bucketCounts).toEqual(before[i].counts);
        expect(b.vertexCount).toBe(before[i].vertexCount);
      });
    },
  );

  it('checks thresholds and options as subdivide does', () => {
    const t = buildSubdivisionTopology(new Uint32Array([0, 1, 2]), 3);
    const batch = createSubdivisionBatch([t], 2);
    expect(() => subdivideBatch(batch, [0.2, 0.4])).toThrow(
      /3 buckets, but out was made for at most 2/,
    );
    expect(() => subdivideBatch(batch, [Number.NaN])).toThrow(/threshold 0 is NaN/);
    expect(() => createSubdivisionBatch([t], 9)).toThrow(/maxBuckets must be/);
    expect(() => createSubdivisionBatch([t], 2, { engine: 'gpu' as unknown as 'js' })).toThrow(
      /engine must be/,
    );
  });

  it('takes no surfaces', () => {
    const batch = createSubdivisionBatch([], 4);
    expect(batch.buffers).toHaveLength(0);
    subdivideBatch(batch, [0.5]);
  });
});
