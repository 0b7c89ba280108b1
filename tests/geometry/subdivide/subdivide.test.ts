import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  bucketOf,
  buildSubdivisionTopology,
  createSubdivisionBuffers,
  defaultThresholds,
  MAX_BUCKETS,
  type SubdivisionBuffers,
  type SubdivisionTopology,
  subdivide,
} from '../../../src/geometry/subdivide/index.js';
import { caught } from '../../utils/errors.js';
import { FUZZ_SEED } from '../../utils/fuzz.js';
import { fine, type ShadedMesh, soup as shadedSoup } from '../../utils/subdivision-meshes.js';

type Mesh = ShadedMesh;

const FAST_CHECK = { seed: FUZZ_SEED | 0, numRuns: 300 };

function run(mesh: Mesh, thresholds: number[], maxBuckets = MAX_BUCKETS) {
  const topology = buildSubdivisionTopology(mesh.indices, mesh.numVerts, mesh.key);
  const out = createSubdivisionBuffers(topology, maxBuckets, { sources: true });
  subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, thresholds, out);
  return { topology, out };
}

/** Every output triangle: its bucket, its source and its three vertices. */
function outputTriangles(out: SubdivisionBuffers) {
  const tris: { bucket: number; source: number; v: [number, number, number] }[] = [];
  for (let k = 0; k < out.maxBuckets; k++) {
    const start = k * out.bucketCapacity;
    for (let j = start; j < start + out.bucketCounts[k]; j += 3) {
      const v: [number, number, number] = [out.indices[j], out.indices[j + 1], out.indices[j + 2]];
      tris.push({ bucket: k, source: out.sources![j / 3], v });
    }
  }
  return tris;
}

/** Twice the area vector of triangle (p, q, r) of `positions`. */
function cross(positions: Float32Array, p: number, q: number, r: number): number[] {
  const u = [0, 1, 2].map((k) => positions[q * 3 + k] - positions[p * 3 + k]);
  const w = [0, 1, 2].map((k) => positions[r * 3 + k] - positions[p * 3 + k]);
  return [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
}

const length = (v: number[]) => Math.hypot(v[0], v[1], v[2]);
const dot = (a: number[], b: number[]) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/** Cuts the expected compact output makes: distinct thresholds strictly inside each edge. */
function expectedCuts(topology: SubdivisionTopology, shades: Float32Array, thresholds: number[]) {
  const distinct = [...new Set(thresholds)];
  let n = 0;
  for (let e = 0; e < topology.numEdges; e++) {
    const a = shades[topology.edgeFrom[e]];
    const b = shades[topology.edgeTo[e]];
    n += distinct.filter((t) => Math.min(a, b) < t && t < Math.max(a, b)).length;
  }
  return n;
}

/** The invariants every subdivision must meet. */
function checkInvariants(mesh: Mesh, thresholds: number[], topology: SubdivisionTopology) {
  const out = createSubdivisionBuffers(topology, MAX_BUCKETS, { sources: true });
  subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, thresholds, out);
  const { positions, shades } = out;
  const n = thresholds.length + 1;
  expect(Array.from(positions.subarray(0, mesh.numVerts * 3))).toEqual(Array.from(mesh.positions));
  expect(Array.from(shades.subarray(0, mesh.numVerts))).toEqual(Array.from(mesh.shades));
  expect(out.vertexCount).toBe(mesh.numVerts + expectedCuts(topology, mesh.shades, thresholds));
  for (let k = n; k < MAX_BUCKETS; k++) expect(out.bucketCounts[k]).toBe(0);

  const tris = outputTriangles(out);
  const areas = new Float64Array(topology.numTriangles);
  const counts = new Uint32Array(topology.numTriangles);
  const sourceNormals: number[][] = [];
  let bound = 0;
  const span: [number, number][] = [];
  for (let t = 0; t < topology.numTriangles; t++) {
    const [i0, i1, i2] = topology.indices.subarray(t * 3, t * 3 + 3);
    sourceNormals.push(cross(mesh.positions, i0, i1, i2));
    const ks = [i0, i1, i2].map((i) => bucketOf(mesh.shades[i], thresholds));
    span.push([Math.min(...ks), Math.max(...ks)]);
    bound += 2 * (Math.max(...ks) - Math.min(...ks) + 1) - 1;
  }
  expect(tris.length).toBeLessThanOrEqual(bound);
  expect(tris.length).toBeLessThanOrEqual(topology.numTriangles * (2 * n - 1));

  const low = [Number.NEGATIVE_INFINITY, ...thresholds];
  const high = [...thresholds, Number.POSITIVE_INFINITY];
  for (const { bucket, source, v } of tris) {
    expect(new Set(v).size, 'a triangle repeats a vertex').toBe(3);
    for (const i of v) {
      expect(i).toBeLessThan(out.vertexCount);
      expect(shades[i]).toBeGreaterThanOrEqual(low[bucket] - 1e-5);
      expect(shades[i]).toBeLessThanOrEqual(high[bucket] + 1e-5);
    }
    expect(bucket).toBeGreaterThanOrEqual(span[source][0]);
    expect(bucket).toBeLessThanOrEqual(span[source][1]);
    const normal = cross(positions, v[0], v[1], v[2]);
    const reference = sourceNormals[source];
    // Same way round, unless the piece is too thin for its normal to mean anything.
    if (length(normal) > 1e-6 * length(reference)) {
      expect(dot(normal, reference)).toBeGreaterThan(0);
    }
    areas[source] += length(normal) / 2;
    counts[source]++;
  }
  let total = 0;
  let totalOut = 0;
  let totalTolerance = 0;
  for (let t = 0; t < topology.numTriangles; t++) {
    const [lo, hi] = span[t];
    expect(counts[t]).toBeLessThanOrEqual(2 * (hi - lo + 1) - 1);
    const area = length(sourceNormals[t]) / 2;
    const [i0, i1, i2] = topology.indices.subarray(t * 3, t * 3 + 3);
    const scale = Math.max(
      ...[
        [i0, i1],
        [i1, i2],
        [i2, i0],
      ].map(([p, q]) => length([0, 1, 2].map((k) => positions[p * 3 + k] - positions[q * 3 + k]))),
    );
    const tolerance = 1e-5 * area + 1e-6 * scale * scale;
    expect(Math.abs(areas[t] - area)).toBeLessThanOrEqual(tolerance);
    total += area;
    totalOut += areas[t];
    // The whole's error is at most the sum of its triangles' (float32 cut vertices: a thin
    // triangle's error scales with its longest edge, not its area).
    totalTolerance += tolerance;
  }
  expect(Math.abs(totalOut - total)).toBeLessThanOrEqual(totalTolerance + 1e-9);
  return out;
}

/**
 * Checks that the output (its vertices welded by exact position when `weld`) is a disk like the
 * input grid:
 * each edge used once (on the boundary) or twice in opposite directions, and V - E + F = 1. A
 * crack or a T-junction would open a hole (V - E + F = 0).
 */
function expectDisk(out: SubdivisionBuffers, weld: boolean) {
  const ids = new Map<string, number>();
  const welded: number[] = [];
  for (let v = 0; v < out.vertexCount; v++) {
    const k = weld ? Array.from(out.positions.subarray(v * 3, v * 3 + 3)).join(',') : `${v}`;
    if (!ids.has(k)) ids.set(k, ids.size);
    welded.push(ids.get(k)!);
  }
  const edges = new Map<string, number>();
  const used = new Set<number>();
  let faces = 0;
  for (const { v } of outputTriangles(out)) {
    const w = v.map((i) => welded[i]);
    expect(new Set(w).size).toBe(3);
    faces++;
    for (let j = 0; j < 3; j++) {
      const p = w[j];
      const q = w[(j + 1) % 3];
      used.add(p);
      const k = `${Math.min(p, q)}-${Math.max(p, q)}`;
      edges.set(k, (edges.get(k) ?? 0) + (p < q ? 1 : 1000));
    }
  }
  for (const [k, uses] of edges) expect([1, 1000, 1001], `edge ${k}`).toContain(uses);
  expect(used.size - edges.size + faces).toBe(1);
}

/** Values that are exact in float32 and often equal a threshold from the same set. */
const coarse = fc.integer({ min: -10, max: 10 }).map((i) => i / 8);
const shade = fc.oneof(coarse, fine);
const thresholdList = (values: fc.Arbitrary<number>) =>
  fc
    .array(values, { minLength: 1, maxLength: MAX_BUCKETS - 1 })
    .map((ts) => [...ts].sort((a, b) => a - b));
const thresholds = fc.oneof(thresholdList(coarse), thresholdList(fine), thresholdList(shade));

/** Triangles over a few shared vertices, possibly non-manifold. */
const soup = shadedSoup({ shade, maxVerts: 10, maxTriangles: 12, repeatedCorners: false });

/** A (nx x ny)-cell height field with random diagonals: a disk. */
function grid(nx: number, ny: number, heights: number[], shades: number[], flips: boolean[]): Mesh {
  const numVerts = (nx + 1) * (ny + 1);
  const positions = new Float32Array(numVerts * 3);
  const uvs = new Float32Array(numVerts * 2);
  for (let y = 0, v = 0; y <= ny; y++) {
    for (let x = 0; x <= nx; x++, v++) {
      positions.set([x, y, heights[v]], v * 3);
      uvs.set([x / nx, y / ny], v * 2);
    }
  }
  const indices: number[] = [];
  for (let y = 0; y < ny; y++) {
    for (let x = 0; x < nx; x++) {
      const a = y * (nx + 1) + x;
      const b = a + 1;
      const c = a + nx + 1;
      const d = c + 1;
      if (flips[y * nx + x]) indices.push(a, b, d, a, d, c);
      else indices.push(a, b, c, b, d, c);
    }
  }
  return {
    numVerts,
    indices: new Uint32Array(indices),
    positions,
    uvs,
    shades: new Float32Array(shades),
  };
}

const grids = (values: fc.Arbitrary<number>) =>
  fc.tuple(fc.integer({ min: 1, max: 5 }), fc.integer({ min: 1, max: 5 })).chain(([nx, ny]) => {
    const nv = (nx + 1) * (ny + 1);
    return fc
      .record({
        heights: fc.array(coarse, { minLength: nv, maxLength: nv }),
        shades: fc.array(values, { minLength: nv, maxLength: nv }),
        flips: fc.array(fc.boolean(), { minLength: nx * ny, maxLength: nx * ny }),
      })
      .map((r) => ({ mesh: grid(nx, ny, r.heights, r.shades, r.flips), nx, ny }));
  });

/**
 * Splits column `column` of a grid as an exporter does at a UV seam: its vertices get copies,
 * numbered backwards so that index order and welded order disagree, used by the cells on its
 * right.
 */
function splitColumn(mesh: Mesh, nx: number, ny: number, column: number): Mesh {
  const copies: number[] = [];
  for (let y = ny; y >= 0; y--) copies.push(y * (nx + 1) + column);
  const numVerts = mesh.numVerts + copies.length;
  const positions = new Float32Array(numVerts * 3);
  const uvs = new Float32Array(numVerts * 2);
  const shades = new Float32Array(numVerts);
  const key = new Uint32Array(numVerts);
  positions.set(mesh.positions);
  uvs.set(mesh.uvs);
  shades.set(mesh.shades);
  for (let v = 0; v < mesh.numVerts; v++) key[v] = v;
  copies.forEach((v, i) => {
    const to = mesh.numVerts + i;
    positions.set(mesh.positions.subarray(v * 3, v * 3 + 3), to * 3);
    uvs.set([mesh.uvs[v * 2] + 1, mesh.uvs[v * 2 + 1]], to * 2);
    shades[to] = mesh.shades[v];
    key[to] = v;
  });
  const indices = mesh.indices.slice();
  for (let t = 0; t < indices.length / 3; t++) {
    // Cells right of the column: every corner at x >= column, one beyond it.
    const xs = [0, 1, 2].map((k) => mesh.positions[indices[t * 3 + k] * 3]);
    if (Math.min(...xs) !== column || Math.max(...xs) !== column + 1) continue;
    for (let k = 0; k < 3; k++) {
      const at = copies.indexOf(indices[t * 3 + k]);
      if (at >= 0) indices[t * 3 + k] = mesh.numVerts + at;
    }
  }
  return { numVerts, indices, positions, uvs, shades, key };
}

describe('buildSubdivisionTopology', () => {
  it('shares an edge between the two triangles of a quad, oriented by key', () => {
    const indices = new Uint32Array([0, 1, 2, 2, 1, 3]);
    const plain = buildSubdivisionTopology(indices, 4);
    expect(plain.numEdges).toBe(5);
    expect(plain.triEdges[1]).toBe(plain.triEdges[3]);
    const e = plain.triEdges[1];
    expect([plain.edgeFrom[e], plain.edgeTo[e]]).toEqual([1, 2]);
    const keyed = buildSubdivisionTopology(indices, 4, new Uint32Array([0, 9, 5, 1]));
    expect([keyed.edgeFrom[e], keyed.edgeTo[e]]).toEqual([2, 1]);
    // Equal keys: the smaller index first.
    const tied = buildSubdivisionTopology(indices, 4, new Uint32Array([0, 5, 5, 1]));
    expect([tied.edgeFrom[e], tied.edgeTo[e]]).toEqual([1, 2]);
  });

  it('rejects indices out of range, partial triangles and a short key', () => {
    const bad = [
      () => buildSubdivisionTopology(new Uint32Array([0, 1, 3]), 3),
      () => buildSubdivisionTopology(new Uint32Array([0, 1]), 3),
      () => buildSubdivisionTopology(new Uint32Array([0, 1, 2]), 3, new Uint32Array(2)),
      () => buildSubdivisionTopology(new Uint32Array([0, 1, 2]), -1),
    ];
    for (const fn of bad) expect(caught(fn, Error)).not.toBeInstanceOf(RangeError);
  });
});

describe('subdivide: worked examples', () => {
  // A right triangle in the z = 0 plane, with s rising along x and y.
  const triangle = (shades: number[]): Mesh => ({
    numVerts: 3,
    indices: new Uint32Array([0, 1, 2]),
    positions: new Float32Array([0, 0, 0, 2, 0, 0, 0, 2, 0]),
    uvs: new Float32Array([0, 0, 1, 0, 0, 1]),
    shades: new Float32Array(shades),
  });
  const bucket = (out: SubdivisionBuffers, k: number) =>
    Array.from(
      out.indices.subarray(k * out.bucketCapacity, k * out.bucketCapacity + out.bucketCounts[k]),
    );
  const vertex = (out: SubdivisionBuffers, v: number) => ({
    p: Array.from(out.positions.subarray(v * 3, v * 3 + 3)),
    uv: Array.from(out.uvs.subarray(v * 2, v * 2 + 2)),
    s: out.shades[v],
  });

  it('s = 0, 0.5, 1 at threshold 0.25: a corner triangle and a quad', () => {
    const { out } = run(triangle([0, 0.5, 1]), [0.25], 2);
    expect(out.vertexCount).toBe(5);
    // Edge 0-1 at lambda 0.25 / 0.5, edge 0-2 (from 0) at 0.25 / 1.
    expect(vertex(out, 3)).toEqual({ p: [1, 0, 0], uv: [0.5, 0], s: 0.25 });
    expect(vertex(out, 4)).toEqual({ p: [0, 0.5, 0], uv: [0, 0.25], s: 0.25 });
    expect(bucket(out, 0)).toEqual([0, 3, 4]);
    expect(bucket(out, 1)).toEqual([3, 1, 2, 3, 2, 4]);
    expect(Array.from(out.sources!.subarray(0, 1))).toEqual([0]);
  });

  it('reuses a corner that sits exactly on a threshold instead of cutting there', () => {
    const { out } = run(triangle([0, 0.5, 1]), [0.5], 2);
    expect(out.vertexCount).toBe(4);
    expect(vertex(out, 3).p).toEqual([0, 1, 0]);
    expect(bucket(out, 0)).toEqual([0, 1, 3]);
    expect(bucket(out, 1)).toEqual([1, 2, 3]);
  });

  it('gives a triangle with an edge on a threshold whole to the lower bucket', () => {
    const { out } = run(triangle([0.5, 0.5, 0]), [0.5], 2);
    expect(out.vertexCount).toBe(3);
    expect(bucket(out, 0)).toEqual([2, 0, 1]);
    expect(bucket(out, 1)).toEqual([]);
  });

  it('cuts s = 0, 1, 0 into 7 = 2m - 1 triangles over 4 buckets', () => {
    const { out } = run(triangle([0, 1, 0]), [0.25, 0.5, 0.75], 4);
    expect(out.vertexCount).toBe(9);
    expect([0, 1, 2, 3].map((k) => out.bucketCounts[k] / 3)).toEqual([2, 2, 2, 1]);
    // Along edge 0-1 (s = 2x / 2) the cuts are at x = 0.5, 1, 1.5.
    const xs = [3, 4, 5].map((v) => vertex(out, v).p);
    expect(xs).toEqual([
      [0.5, 0, 0],
      [1, 0, 0],
      [1.5, 0, 0],
    ]);
  });

  it('makes an empty bucket of equal thresholds, with one cut shared by both', () => {
    const { out } = run(triangle([0, 1, 0]), [0.5, 0.5], 3);
    expect(out.vertexCount).toBe(5);
    expect([0, 1, 2].map((k) => out.bucketCounts[k] / 3)).toEqual([2, 0, 1]);
  });

  it('copies a triangle in one bucket as it is, into that bucket', () => {
    const { out } = run(triangle([0.3, 0.4, 0.45]), [0.25, 0.5], 3);
    expect(out.vertexCount).toBe(3);
    expect(bucket(out, 1)).toEqual([0, 1, 2]);
    expect(out.bucketCounts[0] + out.bucketCounts[2]).toBe(0);
  });
});

describe(`subdivide: properties (FUZZ_SEED=${FUZZ_SEED})`, () => {
  it('preserves area and winding, keeps each piece in its band, bounds the count', () => {
    fc.assert(
      fc.property(soup, thresholds, (mesh, ts) => {
        checkInvariants(mesh, ts, buildSubdivisionTopology(mesh.indices, mesh.numVerts));
      }),
      FAST_CHECK,
    );
  });

  it('shares the cuts of shared edges: a grid stays a disk, with no cracks', () => {
    fc.assert(
      fc.property(grids(shade), thresholds, ({ mesh }, ts) => {
        const out = checkInvariants(
          mesh,
          ts,
          buildSubdivisionTopology(mesh.indices, mesh.numVerts),
        );
        // By index: both triangles of an edge use the very same cut vertices.
        expectDisk(out, false);
      }),
      FAST_CHECK,
    );
  });

  it('cuts seam-duplicated edges at bit-identical points when keyed by welded ids', () => {
    fc.assert(
      fc.property(grids(fine), thresholds, fc.nat(), ({ mesh, nx, ny }, ts, at) => {
        const split = splitColumn(mesh, nx, ny, at % (nx + 1));
        const topology = buildSubdivisionTopology(split.indices, split.numVerts, split.key);
        // A seam copy of an edge runs the same way as the edge, so its cuts are computed alike.
        for (let e = 0; e < topology.numEdges; e++) {
          const [from, to] = [topology.edgeFrom[e], topology.edgeTo[e]];
          expect(
            split.key![from] < split.key![to] || (split.key![from] === split.key![to] && from < to),
          ).toBe(true);
        }
        expectDisk(checkInvariants(split, ts, topology), true);
      }),
      FAST_CHECK,
    );
  });

  it('makes no zero-area triangles when vertices sit exactly on thresholds', () => {
    fc.assert(
      fc.property(grids(coarse), thresholdList(coarse), ({ mesh }, ts) => {
        const { out } = run(mesh, ts);
        for (const { source, v } of outputTriangles(out)) {
          const [i0, i1, i2] = mesh.indices.subarray(source * 3, source * 3 + 3);
          const whole = length(cross(mesh.positions, i0, i1, i2));
          expect(length(cross(out.positions, v[0], v[1], v[2]))).toBeGreaterThan(1e-4 * whole);
        }
      }),
      FAST_CHECK,
    );
  });

  it('reuses its buffers: same arrays, and the same output as fresh buffers', () => {
    fc.assert(
      fc.property(grids(shade), thresholds, thresholds, ({ mesh }, first, second) => {
        const topology = buildSubdivisionTopology(mesh.indices, mesh.numVerts);
        const out = createSubdivisionBuffers(topology, MAX_BUCKETS, { sources: true });
        const arrays = [out.positions, out.uvs, out.shades, out.indices, out.bucketCounts];
        subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, first, out);
        const shifted = mesh.shades.map((s) => s * 0.75);
        subdivide(topology, mesh.positions, mesh.uvs, shifted, second, out);
        expect([out.positions, out.uvs, out.shades, out.indices, out.bucketCounts]).toEqual(arrays);
        arrays.forEach((a, i) => {
          expect(a).toBe([out.positions, out.uvs, out.shades, out.indices, out.bucketCounts][i]);
        });
        const fresh = createSubdivisionBuffers(topology, MAX_BUCKETS, { sources: true });
        subdivide(topology, mesh.positions, mesh.uvs, shifted, second, fresh);
        expect(out.vertexCount).toBe(fresh.vertexCount);
        expect(Array.from(out.bucketCounts)).toEqual(Array.from(fresh.bucketCounts));
        expect(outputTriangles(out)).toEqual(outputTriangles(fresh));
        const used = fresh.vertexCount;
        expect(out.positions.subarray(0, used * 3)).toEqual(fresh.positions.subarray(0, used * 3));
        expect(out.uvs.subarray(0, used * 2)).toEqual(fresh.uvs.subarray(0, used * 2));
        expect(out.shades.subarray(0, used)).toEqual(fresh.shades.subarray(0, used));
      }),
      { ...FAST_CHECK, numRuns: 100 },
    );
  });
});

describe('subdivide: inputs and errors', () => {
  const mesh = grid(
    2,
    2,
    Array(9).fill(0),
    [0, 0.3, 0.6, 0.9, 0.2, 0.5, 0.8, 0.1, 0.4],
    [false, true, false, true],
  );
  const topology = buildSubdivisionTopology(mesh.indices, mesh.numVerts);

  it('reads inputs written in place into its own arrays, and leaves sources off by default', () => {
    const reference = createSubdivisionBuffers(topology, 4);
    expect(reference.sources).toBeNull();
    subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, defaultThresholds(4), reference);
    const out = createSubdivisionBuffers(topology, 4);
    out.positions.set(mesh.positions);
    out.uvs.set(mesh.uvs);
    out.shades.set(mesh.shades);
    subdivide(topology, out.positions, out.uvs, out.shades, defaultThresholds(4), out);
    expect(out.vertexCount).toBe(reference.vertexCount);
    expect(out.indices).toEqual(reference.indices);
    expect(out.positions).toEqual(reference.positions);
    // Plain arrays of shades and thresholds work too.
    subdivide(topology, mesh.positions, mesh.uvs, Array.from(mesh.shades), [0.25, 0.5, 0.75], out);
    expect(out.indices).toEqual(reference.indices);
  });

  it('throws a plain Error, saying what is wrong, on bad arguments', () => {
    const out = createSubdivisionBuffers(topology, 4);
    const ok = defaultThresholds(4);
    const other = createSubdivisionBuffers(buildSubdivisionTopology(new Uint32Array([0, 1, 2]), 3));
    const cases: [() => void, RegExp][] = [
      [
        () => subdivide(topology, mesh.positions.subarray(3), mesh.uvs, mesh.shades, ok, out),
        /positions/,
      ],
      [
        () => subdivide(topology, mesh.positions, mesh.uvs.subarray(2), mesh.shades, ok, out),
        /uvs/,
      ],
      [
        () => subdivide(topology, mesh.positions, mesh.uvs, mesh.shades.subarray(1), ok, out),
        /shades/,
      ],
      [
        () => subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, [0.5, 0.25], out),
        /ascend/,
      ],
      [
        () => subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, [Number.NaN], out),
        /finite/,
      ],
      [
        () => subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, defaultThresholds(5), out),
        /buckets/,
      ],
      [
        () =>
          subdivide(
            topology,
            mesh.positions,
            mesh.uvs,
            [Number.NaN, ...mesh.shades.subarray(1)],
            ok,
            out,
          ),
        /vertex 0/,
      ],
      [
        () => subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, ok, other),
        /another topology/,
      ],
      [() => createSubdivisionBuffers(topology, 9), /maxBuckets/],
      [() => createSubdivisionBuffers(topology, 0), /maxBuckets/],
    ];
    for (const [fn, message] of cases) {
      const error = caught(fn, Error);
      expect(error).not.toBeInstanceOf(RangeError);
      expect(error.message).toMatch(/^subdivide: /);
      expect(error.message).toMatch(message);
    }
    // A call that threw changed nothing.
    expect(out.vertexCount).toBe(0);
  });
});
