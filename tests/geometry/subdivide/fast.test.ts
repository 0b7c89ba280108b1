import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  buildSubdivisionTopology,
  createSubdivisionBuffers,
  MAX_BUCKETS,
  type SubdivisionBuffers,
  subdivide,
} from '../../../src/geometry/subdivide/index.js';
import { FUZZ_SEED } from '../../utils/fuzz.js';
import { fine, type ShadedMesh, soup as shadedSoup } from '../../utils/subdivision-meshes.js';

/**
 * subdivide cuts an update in which no two thresholds are equal and no shade is on one its own
 * quicker way (every cut a new vertex, found by adding, no piece to check for repeats). These
 * tests check that it makes exactly what the general way makes: the same mesh with one more
 * vertex, used by no triangle, whose shade is on a threshold, is cut the general way, and must
 * come out the same but for that vertex (so every cut vertex one number higher).
 */

type Mesh = ShadedMesh;

const FAST_CHECK = { seed: FUZZ_SEED | 0, numRuns: 300 };

function run(mesh: Mesh, thresholds: number[]): SubdivisionBuffers {
  const topology = buildSubdivisionTopology(mesh.indices, mesh.numVerts);
  const out = createSubdivisionBuffers(topology, MAX_BUCKETS, { sources: true });
  subdivide(topology, mesh.positions, mesh.uvs, mesh.shades, thresholds, out);
  return out;
}

/** `mesh` with a vertex added at the end, used by no triangle, of shade `s`. */
function withVertex(mesh: Mesh, s: number): Mesh {
  const grow = (a: Float32Array, n: number) => {
    const b = new Float32Array(a.length + n);
    b.set(a);
    return b;
  };
  const shades = grow(mesh.shades, 1);
  shades[mesh.numVerts] = s;
  return {
    numVerts: mesh.numVerts + 1,
    indices: mesh.indices,
    positions: grow(mesh.positions, 3),
    uvs: grow(mesh.uvs, 2),
    shades,
  };
}

/** Expects `general` (of the mesh with a vertex added) to be `clean` but for that vertex. */
function expectSame(clean: SubdivisionBuffers, general: SubdivisionBuffers, numVerts: number) {
  expect(general.vertexCount).toBe(clean.vertexCount + 1);
  const cuts = clean.vertexCount - numVerts;
  const tail = (a: Float32Array, from: number, n: number) => Array.from(a.subarray(from, from + n));
  expect(tail(general.positions, (numVerts + 1) * 3, cuts * 3)).toEqual(
    tail(clean.positions, numVerts * 3, cuts * 3),
  );
  expect(tail(general.uvs, (numVerts + 1) * 2, cuts * 2)).toEqual(
    tail(clean.uvs, numVerts * 2, cuts * 2),
  );
  expect(tail(general.shades, numVerts + 1, cuts)).toEqual(tail(clean.shades, numVerts, cuts));
  expect(Array.from(general.bucketCounts)).toEqual(Array.from(clean.bucketCounts));
  for (let k = 0; k < MAX_BUCKETS; k++) {
    const n = clean.bucketCounts[k];
    const a = clean.indices.subarray(k * clean.bucketCapacity, k * clean.bucketCapacity + n);
    const b = general.indices.subarray(k * general.bucketCapacity, k * general.bucketCapacity + n);
    expect(Array.from(b)).toEqual(Array.from(a, (v) => (v < numVerts ? v : v + 1)));
    const sa = clean.sources!.subarray((k * clean.bucketCapacity) / 3).subarray(0, n / 3);
    const sb = general.sources!.subarray((k * general.bucketCapacity) / 3).subarray(0, n / 3);
    expect(Array.from(sb)).toEqual(Array.from(sa));
  }
}

/** 1 to 7 distinct thresholds, ascending. */
const distinctThresholds = fc
  .uniqueArray(fine, { minLength: 1, maxLength: MAX_BUCKETS - 1 })
  .map((ts) => [...ts].sort((a, b) => a - b));

/** Triangles over a few shared vertices, possibly non-manifold, some with a repeated corner. */
const soup = shadedSoup({ shade: fine, maxVerts: 10, maxTriangles: 14, repeatedCorners: true });

describe(`subdivide: both ways of cutting agree (FUZZ_SEED=${FUZZ_SEED})`, () => {
  it('cuts an update with distinct thresholds, none on a shade, as the general way does', () => {
    fc.assert(
      fc.property(soup, distinctThresholds, (mesh, ts) => {
        fc.pre(!Array.from(mesh.shades).some((s) => ts.includes(s)));
        expectSame(run(mesh, ts), run(withVertex(mesh, ts[0]), ts), mesh.numVerts);
      }),
      FAST_CHECK,
    );
  });

  it('leaves out a cut triangle with a repeated corner either way, keeping its edge cuts', () => {
    const mesh: Mesh = {
      numVerts: 3,
      indices: new Uint32Array([0, 0, 1, 0, 1, 2]),
      positions: new Float32Array([0, 0, 0, 2, 0, 0, 0, 2, 0]),
      uvs: new Float32Array([0, 0, 1, 0, 0, 1]),
      shades: new Float32Array([0, 1, 0.1]),
    };
    const ts = [0.25, 0.5, 0.75];
    const clean = run(mesh, ts);
    // The second triangle only: 2m - 1 = 7 pieces over 4 buckets.
    expect(Array.from(clean.bucketCounts.subarray(0, 4), (n) => n / 3)).toEqual([2, 2, 2, 1]);
    expect(new Set(Array.from(clean.sources!.subarray(0, 2)))).toEqual(new Set([1]));
    expectSame(clean, run(withVertex(mesh, 0.5), ts), mesh.numVerts);
  });
});
