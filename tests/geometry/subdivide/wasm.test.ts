import fc from 'fast-check';
import { afterEach, beforeAll, describe, expect, it, vi } from 'vitest';
import { parseMD3 } from '../../../src/formats/md3/read.js';
import { PK3Archive } from '../../../src/formats/pk3.js';
import {
  buildSubdivisionTopology,
  createSubdivisionBuffers,
  defaultThresholds,
  loadSubdivisionKernel,
  MAX_BUCKETS,
  type SubdivisionBuffers,
  type SubdivisionTopology,
  subdivide,
  subdivisionWasmAvailable,
} from '../../../src/geometry/subdivide/index.js';
import { weldSurface } from '../../../src/geometry/weld.js';
import { FUZZ_SEED } from '../../utils/fuzz.js';
import { readOpenArenaPk3 } from '../../utils/openarena.js';
import { fine, soup as shadedSoup } from '../../utils/subdivision-meshes.js';

/**
 * subdivide's WebAssembly kernel (src/wasm/subdivide.ts) against its JavaScript passes: the
 * same input through buffers of each engine must give the same output, bit for bit (vertices,
 * per-bucket indices and counts), on random meshes and thresholds and on every OpenArena player
 * surface, in the usual update the kernel cuts and in the others, where it only finds buckets.
 */

interface Mesh {
  numVerts: number;
  indices: Uint32Array;
  positions: Float32Array;
  uvs: Float32Array;
  shades: ArrayLike<number>;
}

const FAST_CHECK = { seed: FUZZ_SEED | 0, numRuns: 400 };

function cut(
  topology: SubdivisionTopology,
  mesh: Mesh,
  thresholds: number[],
  engine: 'wasm' | 'js',
  maxBuckets = MAX_BUCKETS,
): SubdivisionBuffers {
  const out = createSubdivisionBuffers(topology, maxBuckets, { engine });
  expect(out.engine).toBe(engine);
  subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, thresholds, out);
  return out;
}

/** Expects both engines' outputs to be the same, array for array. */
function expectSame(wasm: SubdivisionBuffers, js: SubdivisionBuffers): void {
  expect(wasm.vertexCount).toBe(js.vertexCount);
  const n = js.vertexCount;
  expect(wasm.positions.subarray(0, n * 3)).toEqual(js.positions.subarray(0, n * 3));
  expect(wasm.uvs.subarray(0, n * 2)).toEqual(js.uvs.subarray(0, n * 2));
  expect(wasm.shades.subarray(0, n)).toEqual(js.shades.subarray(0, n));
  expect(Array.from(wasm.bucketCounts)).toEqual(Array.from(js.bucketCounts));
  for (let k = 0; k < js.maxBuckets; k++) {
    const start = k * js.bucketCapacity;
    const count = js.bucketCounts[k];
    expect(wasm.indices.subarray(start, start + count)).toEqual(
      js.indices.subarray(start, start + count),
    );
  }
}

function expectEnginesAgree(mesh: Mesh, thresholds: number[], maxBuckets = MAX_BUCKETS): void {
  const topology = buildSubdivisionTopology(mesh.indices, mesh.numVerts);
  expectSame(
    cut(topology, mesh, thresholds, 'wasm', maxBuckets),
    cut(topology, mesh, thresholds, 'js', maxBuckets),
  );
}

/** Any double in [-1.3, 1.3], most of them not float32 values. */
const anyDouble = fc.double({ min: -1.3, max: 1.3, noNaN: true });

const ascending = (values: number[]) => [...values].sort((a, b) => a - b);

/** Triangles over a few shared vertices, possibly non-manifold, some with a repeated corner. */
const soup = (shade: fc.Arbitrary<number>) =>
  shadedSoup({ shade, maxVerts: 12, maxTriangles: 20, repeatedCorners: true });

beforeAll(async () => {
  expect(await loadSubdivisionKernel()).toBe(true);
});

describe(`subdivide: the WebAssembly kernel and the JavaScript agree (FUZZ_SEED=${FUZZ_SEED})`, () => {
  it('runs here, so that these tests compare two engines', () => {
    expect(subdivisionWasmAvailable()).toBe(true);
  });

  it('on random meshes, with 1 to 7 distinct thresholds, shades on them or not', () => {
    fc.assert(
      fc.property(
        soup(fine),
        fc.uniqueArray(fine, { minLength: 1, maxLength: MAX_BUCKETS - 1 }),
        (mesh, ts) => expectEnginesAgree(mesh, ascending(ts)),
      ),
      FAST_CHECK,
    );
  });

  it('with thresholds that are not float32 values and shades a few ulps around them', () => {
    const near = fc
      .tuple(anyDouble, fc.integer({ min: -2, max: 2 }))
      .map(([t, ulps]) => {
        const f = new Float32Array([t]);
        const bits = new Int32Array(f.buffer);
        bits[0] += ulps;
        return { t, s: f[0] };
      })
      // Stepping down from +0 gives a NaN pattern: not what this test is about.
      .filter(({ s }) => Number.isFinite(s));
    fc.assert(
      fc.property(soup(fine), fc.array(near, { minLength: 1, maxLength: 7 }), (mesh, pairs) => {
        const ts = ascending([...new Set(pairs.map((p) => p.t))]);
        const shades = new Float32Array(mesh.shades);
        pairs.forEach((p, i) => {
          shades[i % mesh.numVerts] = p.s;
        });
        expectEnginesAgree({ ...mesh, shades }, ts);
      }),
      FAST_CHECK,
    );
  });

  it('with buffers for fewer buckets than 8, and equal thresholds', () => {
    fc.assert(
      fc.property(
        soup(fine),
        fc.integer({ min: 1, max: MAX_BUCKETS }),
        fc.array(fine, { maxLength: MAX_BUCKETS - 1 }),
        (mesh, maxBuckets, ts) => {
          expectEnginesAgree(mesh, ascending(ts.slice(0, maxBuckets - 1)), maxBuckets);
        },
      ),
      FAST_CHECK,
    );
  });

  it('with shades in a plain array (not float32), rounded alike', () => {
    fc.assert(
      fc.property(
        soup(anyDouble),
        fc.uniqueArray(fine, { minLength: 1, maxLength: 7 }),
        (m, ts) => {
          expectEnginesAgree(
            { ...m, shades: Array.from(m.shades, (s) => s + 1e-9) },
            ascending(ts),
          );
        },
      ),
      FAST_CHECK,
    );
  });

  it('on every OpenArena player surface, at 2 to 8 buckets and several lights', () => {
    const archive = PK3Archive.open(readOpenArenaPk3());
    const lights = [
      [0.8, 0, 0.6],
      [-0.48, 0.64, 0.6],
      [0, -0.6, -0.8],
    ];
    let surfaces = 0;
    let cuts = 0;
    for (const entry of archive.list('.md3')) {
      for (const s of parseMD3(archive.read(entry)).surfaces) {
        const weld = weldSurface(s);
        const topology = buildSubdivisionTopology(s.indices, s.numVerts, weld.remap);
        const positions = s.positions.slice(0, s.numVerts * 3);
        const wasm = createSubdivisionBuffers(topology, MAX_BUCKETS, { engine: 'wasm' });
        const js = createSubdivisionBuffers(topology, MAX_BUCKETS, { engine: 'js' });
        for (const [lx, ly, lz] of lights) {
          const shades = new Float32Array(s.numVerts);
          for (let v = 0; v < s.numVerts; v++) {
            const n = s.normals.subarray(v * 3, v * 3 + 3);
            shades[v] = n[0] * lx + n[1] * ly + n[2] * lz;
          }
          for (let buckets = 2; buckets <= MAX_BUCKETS; buckets += 3) {
            const ts = defaultThresholds(buckets);
            subdivide(topology, positions, s.st, shades, ts, wasm);
            subdivide(topology, positions, s.st, shades, ts, js);
            expectSame(wasm, js);
            cuts += wasm.vertexCount - s.numVerts;
          }
        }
        surfaces++;
      }
    }
    expect(surfaces).toBeGreaterThan(100);
    expect(cuts).toBeGreaterThan(100_000);
  });
});

describe('subdivide: the WebAssembly kernel in use', () => {
  const mesh: Mesh = {
    numVerts: 4,
    indices: new Uint32Array([0, 1, 2, 0, 2, 3]),
    positions: new Float32Array([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]),
    uvs: new Float32Array([0, 0, 1, 0, 1, 1, 0, 1]),
    shades: new Float32Array([0.05, 0.95, 0.4, 0.6]),
  };
  const topology = buildSubdivisionTopology(mesh.indices, mesh.numVerts);

  it("is the default engine, and the output arrays are views of one memory's buffer", () => {
    const out = createSubdivisionBuffers(topology, 4);
    expect(out.engine).toBe('wasm');
    expect(out.positions.buffer).toBe(out.indices.buffer);
    expect(out.positions.buffer).toBeInstanceOf(ArrayBuffer);
    subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, [0.25, 0.5, 0.75], out);
    expect(out.vertexCount).toBeGreaterThan(mesh.numVerts);
    // The views stay valid: the memory never grows.
    expect(out.positions.length).toBe(out.vertexCapacity * 3);
  });

  it('rejects an unknown engine', () => {
    expect(() =>
      createSubdivisionBuffers(topology, 4, { engine: 'gpu' as unknown as 'js' }),
    ).toThrow(/engine must be 'auto', 'wasm' or 'js', not gpu/);
  });

  it('throws on a shade that is not finite and leaves the output as it was', () => {
    const out = createSubdivisionBuffers(topology, 4, { engine: 'wasm' });
    subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, [0.25, 0.5, 0.75], out);
    const before = {
      positions: out.positions.slice(),
      shades: out.shades.slice(),
      indices: out.indices.slice(),
      counts: out.bucketCounts.slice(),
      vertexCount: out.vertexCount,
    };
    for (const bad of [Number.NaN, Number.POSITIVE_INFINITY, Number.NEGATIVE_INFINITY]) {
      const shades = new Float32Array([0.1, 0.2, bad, 0.3]);
      const moved = mesh.positions.map((x) => x + 5);
      expect(() => subdivide(topology, moved, mesh.uvs, shades, [0.5], out)).toThrow(
        `subdivide: vertex 2 has shade ${bad}, not finite`,
      );
      expect(out.positions).toEqual(before.positions);
      expect(out.shades).toEqual(before.shades);
      expect(out.indices).toEqual(before.indices);
      expect(out.bucketCounts).toEqual(before.counts);
      expect(out.vertexCount).toBe(before.vertexCount);
    }
  });

  it('finds a bad shade among the last ones (past the last whole step of four)', () => {
    const big = { ...mesh, numVerts: 7, shades: new Float32Array([0, 0, 0, 0, 0, 0, Number.NaN]) };
    const t = buildSubdivisionTopology(new Uint32Array([4, 5, 6]), 7);
    const out = createSubdivisionBuffers(t, 2, { engine: 'wasm' });
    const positions = new Float32Array(21);
    const uvs = new Float32Array(14);
    expect(() => subdivide(t, positions, uvs, big.shades, [0.5], out)).toThrow(/vertex 6/);
  });

  it('cuts in place when the caller writes its inputs into the output arrays', () => {
    const js = cut(topology, mesh, [0.3, 0.7], 'js');
    const out = createSubdivisionBuffers(topology, MAX_BUCKETS, { engine: 'wasm' });
    out.positions.set(mesh.positions);
    out.uvs.set(mesh.uvs);
    out.shades.set(mesh.shades as Float32Array);
    subdivide(topology, out.positions, out.uvs, out.shades, [0.3, 0.7], out);
    expectSame(out, js);
  });

  it('copies in a topology of the same sizes that is not the one it was made for', () => {
    const other = buildSubdivisionTopology(new Uint32Array([0, 3, 2, 0, 1, 3]), 4);
    expect(other.numEdges).toBe(topology.numEdges);
    const out = createSubdivisionBuffers(topology, MAX_BUCKETS, { engine: 'wasm' });
    subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, [0.3, 0.7], out);
    subdivide(other, mesh.positions, mesh.uvs, mesh.shades, [0.3, 0.7], out);
    expectSame(out, cut(other, mesh, [0.3, 0.7], 'js'));
    subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, [0.3, 0.7], out);
    expectSame(out, cut(topology, mesh, [0.3, 0.7], 'js'));
  });
});

describe('subdivide before its kernel is loaded', () => {
  afterEach(() => {
    vi.resetModules();
  });

  it("cuts in JavaScript with engine 'auto', refuses 'wasm', and uses the kernel once loaded", async () => {
    vi.resetModules();
    const fresh = await import('../../../src/geometry/subdivide/index.js');
    const topology = fresh.buildSubdivisionTopology(new Uint32Array([0, 1, 2]), 3);
    expect(fresh.subdivisionWasmAvailable()).toBe(false);
    expect(() => fresh.createSubdivisionBuffers(topology, 4, { engine: 'wasm' })).toThrow(
      /not loaded yet: await loadSubdivisionKernel\(\)/,
    );
    const before = fresh.createSubdivisionBuffers(topology, 4);
    expect(before.engine).toBe('js');
    const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]);
    const uvs = new Float32Array(6);
    const shades = new Float32Array([0.1, 0.6, 0.9]);
    fresh.subdivide(topology, positions, uvs, shades, [0.5], before);
    // Making 'auto' buffers started the load: the same promise, once.
    const loading = fresh.loadSubdivisionKernel();
    expect(fresh.loadSubdivisionKernel()).toBe(loading);
    expect(await loading).toBe(true);
    const after = fresh.createSubdivisionBuffers(topology, 4);
    expect(after.engine).toBe('wasm');
    expect(fresh.createSubdivisionBuffers(topology, 4, { engine: 'wasm' }).engine).toBe('wasm');
    fresh.subdivide(topology, positions, uvs, shades, [0.5], after);
    expectSame(after, before);
  });
});

describe('subdivide where compiling is refused', () => {
  afterEach(() => {
    vi.unstubAllGlobals();
    vi.resetModules();
  });

  it("cuts in JavaScript when WebAssembly.compile rejects (a CSP without 'wasm-unsafe-eval')", async () => {
    vi.resetModules();
    const refused = Object.create(WebAssembly) as typeof WebAssembly;
    refused.compile = () => Promise.reject(new WebAssembly.CompileError('refused by CSP'));
    vi.stubGlobal('WebAssembly', refused);
    const fresh = await import('../../../src/geometry/subdivide/index.js');
    expect(await fresh.loadSubdivisionKernel()).toBe(false);
    const topology = fresh.buildSubdivisionTopology(new Uint32Array([0, 1, 2]), 3);
    expect(fresh.createSubdivisionBuffers(topology, 4).engine).toBe('js');
    expect(() => fresh.createSubdivisionBuffers(topology, 4, { engine: 'wasm' })).toThrow(
      /the WebAssembly kernel cannot run here/,
    );
  });
});

describe('subdivide without WebAssembly', () => {
  afterEach(() => {
    vi.unstubAllGlobals();
    vi.resetModules();
  });

  it('falls back to the JavaScript engine, and refuses engine "wasm" with a clear error', async () => {
    vi.resetModules();
    vi.stubGlobal('WebAssembly', undefined);
    const fresh = await import('../../../src/geometry/subdivide/index.js');
    expect(await fresh.loadSubdivisionKernel()).toBe(false);
    expect(fresh.subdivisionWasmAvailable()).toBe(false);
    const topology = fresh.buildSubdivisionTopology(new Uint32Array([0, 1, 2]), 3);
    const out = fresh.createSubdivisionBuffers(topology, 4);
    expect(out.engine).toBe('js');
    const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]);
    const uvs = new Float32Array(6);
    fresh.subdivide(topology, positions, uvs, new Float32Array([0.1, 0.6, 0.9]), [0.5], out);
    expect(out.vertexCount).toBe(5);
    expect(() => fresh.createSubdivisionBuffers(topology, 4, { engine: 'wasm' })).toThrow(
      /the WebAssembly kernel cannot run here/,
    );
  });
});
