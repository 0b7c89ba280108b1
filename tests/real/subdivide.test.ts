import { describe, expect, it } from 'vitest';
import { parseMD3 } from '../../src/formats/md3/read.js';
import type { MD3Surface } from '../../src/formats/md3/types.js';
import { openPK3 } from '../../src/formats/pk3.js';
import {
  bucketOf,
  buildSubdivisionTopology,
  createSubdivisionBuffers,
  defaultThresholds,
  MAX_BUCKETS,
  type SubdivisionBuffers,
  type SubdivisionTopology,
  subdivide,
} from '../../src/geometry/subdivide/index.js';
import { weldSurface } from '../../src/geometry/weld.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

/** Light directions (file coordinates, Z up), normalised below. */
const LIGHTS = [
  [0.3, 0.5, 0.8],
  [-0.7, 0.2, 0.3],
  [0.1, -0.9, -0.4],
].map((l) => l.map((x) => x / Math.hypot(l[0], l[1], l[2])));
const BUCKETS = [3, 5, 8];

interface Prepared {
  name: string;
  surface: MD3Surface;
  topology: SubdivisionTopology;
  positions: Float32Array;
  /** Frame 0 normals of each vertex's welded representative. */
  normals: Float32Array;
  out: SubdivisionBuffers;
}

function prepare(name: string, surface: MD3Surface): Prepared {
  const weld = weldSurface(surface);
  const normals = new Float32Array(surface.numVerts * 3);
  for (let v = 0; v < surface.numVerts; v++) {
    const r = weld.representative[weld.remap[v]];
    normals.set(surface.normals.subarray(r * 3, r * 3 + 3), v * 3);
  }
  const topology = buildSubdivisionTopology(surface.indices, surface.numVerts, weld.remap);
  return {
    name,
    surface,
    topology,
    positions: surface.positions.slice(0, surface.numVerts * 3),
    normals,
    out: createSubdivisionBuffers(topology, MAX_BUCKETS, { sources: true }),
  };
}

/**
 * Ids by exact position and shade (=== on each float, so -0 and 0 agree). Position alone is not
 * enough: some players have vertices that meet in frame 0 only (weldSurface keeps them apart,
 * as they part in later frames), shaded by different normals, so the cuts on their edges rightly
 * differ; with the shade, they are told apart, while seam copies (one normal) still weld.
 */
class Weld {
  readonly #ids = new Map<string, number>();

  id(out: SubdivisionBuffers, v: number): number {
    const p = out.positions;
    const key = `${p[v * 3]},${p[v * 3 + 1]},${p[v * 3 + 2]},${out.shades[v]}`;
    let id = this.#ids.get(key);
    if (id === undefined) {
      id = this.#ids.size;
      this.#ids.set(key, id);
    }
    return id;
  }

  find(p: ArrayLike<number>, s: number): number | undefined {
    return this.#ids.get(`${p[0]},${p[1]},${p[2]},${s}`);
  }
}

/** Welded ids per surface stay below this (checked), so that pairs make exact number keys. */
const MAX_IDS = 1 << 16;
const pair = (a: number, b: number) => Math.min(a, b) * MAX_IDS + Math.max(a, b);

/**
 * The welded vertices along edge (p, q) of a triangle, from p to q: its corners and the cut
 * points the documented rule puts on it (the edge's canonical orientation, lambda = (t - s_from)
 * / (s_to - s_from), an endpoint where t equals its shade), found by exact position.
 */
function chain(
  prepared: Prepared,
  p: number,
  q: number,
  edge: number,
  thresholds: number[],
  weld: Weld,
  failures: string[],
): number[] {
  const { topology, out } = prepared;
  const from = topology.edgeFrom[edge];
  const to = topology.edgeTo[edge];
  const sFrom = out.shades[from];
  const sTo = out.shades[to];
  const lo = Math.min(bucketOf(sFrom, thresholds), bucketOf(sTo, thresholds));
  const hi = Math.max(bucketOf(sFrom, thresholds), bucketOf(sTo, thresholds));
  const ids = [weld.id(out, p)];
  const ks = [];
  for (let k = lo + 1; k <= hi; k++) ks.push(k);
  // Walking from p: up the thresholds if p is the lower end.
  if (out.shades[p] > out.shades[q]) ks.reverse();
  for (const k of ks) {
    const l = (thresholds[k - 1] - sFrom) / (sTo - sFrom);
    const point = [0, 1, 2].map((c) =>
      Math.fround(out.positions[from * 3 + c] * (1 - l) + out.positions[to * 3 + c] * l),
    );
    const id = weld.find(point, Math.fround(thresholds[k - 1]));
    if (id === undefined) failures.push(`${prepared.name}: no output vertex at the cut ${point}`);
    else ids.push(id);
  }
  ids.push(weld.id(out, q));
  return ids.filter((id, i) => i === 0 || id !== ids[i - 1]);
}

function area(p: ArrayLike<number>, a: number, b: number, c: number): number {
  const u = [0, 1, 2].map((k) => p[b * 3 + k] - p[a * 3 + k]);
  const w = [0, 1, 2].map((k) => p[c * 3 + k] - p[a * 3 + k]);
  return (
    Math.hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]) / 2
  );
}

/**
 * Subdivides and checks that the output has no cracks or T-junctions: with vertices welded (see
 * {@link Weld}), every output edge inside its source triangle is used by exactly 2 output
 * triangles, and every piece of a source edge exactly as often as the (welded) source edge.
 * Returns what it saw.
 */
function checkSurface(
  prepared: Prepared,
  light: number[],
  thresholds: number[],
  failures: string[],
) {
  const { topology, out, normals } = prepared;
  const shades = new Float32Array(topology.numVerts);
  for (let v = 0; v < topology.numVerts; v++) {
    shades[v] =
      normals[v * 3] * light[0] + normals[v * 3 + 1] * light[1] + normals[v * 3 + 2] * light[2];
  }
  subdivide(topology, prepared.positions, prepared.surface.st, shades, thresholds, out);

  const weld = new Weld();
  const welded = new Uint32Array(out.vertexCount);
  for (let v = 0; v < out.vertexCount; v++) welded[v] = weld.id(out, v);
  expect(out.vertexCount).toBeLessThan(MAX_IDS);

  // Source edges by welded ends, how often triangles use them, and the vertices along each.
  // Triangles with two corners in one place (a few LODs have them) have no area, and neither do
  // their pieces, whose edges double back on themselves: they are left out of the edge counts.
  const sourceUses = new Map<number, number>();
  const chains: number[][][] = [];
  const degenerate = new Uint8Array(topology.numTriangles);
  let sourceArea = 0;
  for (let t = 0; t < topology.numTriangles; t++) {
    const corners = [0, 1, 2].map((j) => topology.indices[t * 3 + j]);
    sourceArea += area(out.positions, corners[0], corners[1], corners[2]);
    const w = corners.map((v) => welded[v]);
    degenerate[t] = +(w[0] === w[1] || w[1] === w[2] || w[2] === w[0]);
    chains.push(
      [0, 1, 2].map((j) => {
        const p = corners[j];
        const q = corners[(j + 1) % 3];
        if (!degenerate[t]) {
          const k = pair(welded[p], welded[q]);
          sourceUses.set(k, (sourceUses.get(k) ?? 0) + 1);
        }
        return chain(prepared, p, q, topology.triEdges[t * 3 + j], thresholds, weld, failures);
      }),
    );
  }

  const boundaryUses = new Map<number, number>();
  const insideUses = new Map<number, number>();
  let outputArea = 0;
  let triangles = 0;
  let skipped = 0;
  for (let k = 0; k < out.maxBuckets; k++) {
    const start = k * out.bucketCapacity;
    for (let j = start; j < start + out.bucketCounts[k]; j += 3) {
      const t = out.sources![j / 3];
      const v = [out.indices[j], out.indices[j + 1], out.indices[j + 2]];
      outputArea += area(out.positions, v[0], v[1], v[2]);
      triangles++;
      if (degenerate[t]) {
        skipped++;
        continue;
      }
      for (let c = 0; c < 3; c++) {
        const p = welded[v[c]];
        const q = welded[v[(c + 1) % 3]];
        if (p === q) continue;
        // On a side of the source: consecutive along it, or a T-junction.
        const side = chains[t].find((ids) => ids.includes(p) && ids.includes(q));
        if (side === undefined) {
          const key = t * MAX_IDS * MAX_IDS + pair(p, q);
          insideUses.set(key, (insideUses.get(key) ?? 0) + 1);
          continue;
        }
        const at = side.indexOf(p);
        if (side[at + 1] !== q && side[at - 1] !== q) {
          failures.push(`${prepared.name} triangle ${t}: an edge skips a vertex of its side`);
        }
        const key = pair(p, q);
        boundaryUses.set(key, (boundaryUses.get(key) ?? 0) + 1);
      }
    }
  }

  for (const [key, uses] of insideUses) {
    const t = Math.floor(key / MAX_IDS / MAX_IDS);
    if (uses !== 2) failures.push(`${prepared.name} triangle ${t}: an inner edge used ${uses}x`);
  }
  let pieces = 0;
  for (let t = 0; t < topology.numTriangles; t++) {
    if (degenerate[t]) continue;
    for (const ids of chains[t]) {
      if (ids[0] === ids[ids.length - 1]) continue;
      const expected = sourceUses.get(pair(ids[0], ids[ids.length - 1]));
      for (let i = 0; i + 1 < ids.length; i++) {
        const uses = boundaryUses.get(pair(ids[i], ids[i + 1]));
        if (uses !== expected) {
          failures.push(
            `${prepared.name} triangle ${t}: a piece of a side used ${uses}x, the side ${expected}x`,
          );
        }
        pieces++;
      }
    }
  }
  if (!(Math.abs(outputArea - sourceArea) <= 1e-5 * sourceArea)) {
    failures.push(`${prepared.name}: area ${outputArea}, not ${sourceArea}`);
  }
  return { triangles, skipped, cuts: out.vertexCount - topology.numVerts, pieces };
}

describe('subdivide on every surface of the OpenArena player pack', () => {
  const archive = openPK3(readOpenArenaPk3());
  const surfaces = archive
    .list('.md3')
    .flatMap((e) =>
      parseMD3(archive.read(e)).surfaces.map((s) => prepare(`${e.path} ${s.name}`, s)),
    );

  it.each(BUCKETS)('is crack-free and keeps the area, in %i buckets, at 3 lights', (buckets) => {
    const thresholds = defaultThresholds(buckets);
    let inputTriangles = 0;
    let outputTriangles = 0;
    let cuts = 0;
    let skipped = 0;
    const failures: string[] = [];
    for (const light of LIGHTS) {
      for (const prepared of surfaces) {
        const seen = checkSurface(prepared, light, thresholds, failures);
        inputTriangles += prepared.topology.numTriangles;
        outputTriangles += seen.triangles;
        cuts += seen.cuts;
        skipped += seen.skipped;
      }
    }
    expect(failures.slice(0, 10)).toEqual([]);
    // Pieces of zero-area triangles, left out of the edge counts: a handful.
    expect(skipped).toBeLessThan(outputTriangles / 1000);
    expect(surfaces).toHaveLength(108);
    // The check means something: most triangles are cut at 8 buckets, many even at 3.
    expect(cuts).toBeGreaterThan(inputTriangles / 4);
    expect(outputTriangles).toBeGreaterThan(inputTriangles * (1 + buckets / 10));
  });
});
