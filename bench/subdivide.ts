/**
 * Subdivision benchmark: {@link subdivide} (the sketch mode's per-update cut into shading
 * buckets) on (a) every surface of every MD3 in the OpenArena player pack, frame 0, and (b) a
 * synthetic bumpy UV sphere of 100,000 triangles, at 4 and 8 buckets, with the light moving
 * every repetition: all surfaces of a case in one {@link subdivideBatch} (the figure: one
 * kernel call per update, inputs written in place, as sketch mode writes them), then surface by
 * surface with the default engine (the WebAssembly kernel where it runs, inputs copied in) and
 * with the JavaScript engine, whose outputs are checked to be the same, and against a naive polygon
 * clipper that allocates arrays per triangle, all in the same run; and with the bytes each update
 * allocates measured (run node with --expose-gc, as npm run bench does).
 *
 *   node --expose-gc --import tsx -e "import('./bench/subdivide.ts')
 *     .then((m) => m.runSubdivideBench()).then((r) => console.log(JSON.stringify(r, null, 1)))"
 */

import { performance } from 'node:perf_hooks';
import { GCProfiler } from 'node:v8';
import { parseMD3 } from '../src/formats/md3/read.js';
import { PK3Archive } from '../src/formats/pk3.js';
import {
  bucketOf,
  buildSubdivisionTopology,
  createSubdivisionBatch,
  createSubdivisionBuffers,
  defaultThresholds,
  loadSubdivisionKernel,
  type SubdivisionBatch,
  type SubdivisionBuffers,
  type SubdivisionEngine,
  type SubdivisionTopology,
  subdivide,
  subdivideBatch,
} from '../src/geometry/subdivide/index.js';
import { weldSurface } from '../src/geometry/weld.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../tests/utils/openarena.js';
import { median, round, summarize } from './stats.js';

export interface SubdivideBenchOptions {
  /** Fewer repetitions (a smoke run): 3 warm-up, 3 timed, 1 of the naive clipper. */
  quick?: boolean;
}

interface SubdivideBenchSettings {
  /** Untimed updates before timing, at least. */
  warmup: number;
  /** And untimed for at least this long (ms), per engine and case. */
  warmupMs: number;
  /** Timed updates of subdivide, each with its own light. */
  repetitions: number;
  /** Timed updates of the naive clipper (with the lights of subdivide's first ones). */
  naiveRepetitions: number;
  /** Updates in each allocation measurement. */
  allocationUpdates: number;
}

/**
 * 20 warm-up updates and a second: with 5 updates, the first case (the players at 4 buckets)
 * measured 12-19 M/s; with 20 and no time, the WebAssembly kernel of one run on a busy machine
 * was still V8's first compile (Liftoff) through the first case, at 19.6 M/s instead of 31-33,
 * and went over to the optimised one (TurboFan) 5 updates into the second.
 */
export const SUBDIVIDE_BENCH_DEFAULTS: Readonly<SubdivideBenchSettings> = Object.freeze({
  warmup: 20,
  warmupMs: 1000,
  repetitions: 21,
  naiveRepetitions: 15,
  allocationUpdates: 200,
});

const QUICK: Readonly<SubdivideBenchSettings> = Object.freeze({
  warmup: 3,
  warmupMs: 0,
  repetitions: 3,
  naiveRepetitions: 1,
  allocationUpdates: 10,
});

/** What the issue asks: input triangles per second, and nothing allocated per update. */
export const SUBDIVIDE_TARGETS = Object.freeze({ trianglesPerSec: 40e6, bytesPerUpdate: 0 });

/** Rates are in millions of input triangles per second. */
export interface SubdivideThroughput {
  medianMTrisPerSec: number;
  minMTrisPerSec: number;
  maxMTrisPerSec: number;
  medianMs: number;
  /** (max - min) / median: how noisy the machine was. */
  spread: number;
  samplesMTrisPerSec: number[];
}

export interface SubdivideAllocations {
  updates: number;
  /**
   * Heap bytes allocated per update: heap growth over `updates` updates (plus what GCs freed, if
   * any ran) less that of the same measurement with no update, the least of `tries` tries (the
   * first can catch V8 still installing optimised code). Null without --expose-gc.
   */
  bytesPerUpdate: number | null;
  /** Whether a garbage collection ran during the measurement that gave `bytesPerUpdate`. */
  gcRan: boolean;
  /** Bytes per update of each try. */
  tries: number[];
}

export interface SubdivideCase {
  mesh: 'openarena-players' | 'bumpy-sphere-100k';
  buckets: number;
  surfaces: number;
  inputTriangles: number;
  inputVertices: number;
  /** Means over the timed repetitions. */
  outputTriangles: number;
  outputVertices: number;
  /** What cut the usual updates (the default engine here). */
  engine: SubdivisionEngine;
  /** subdivideBatch: every surface of the case in one call, inputs in place. */
  subdivide: SubdivideThroughput;
  /** subdivide surface by surface with the default engine, inputs copied in. */
  perSurface: SubdivideThroughput;
  /** subdivide with the JavaScript engine (the fallback where WebAssembly is missing). */
  javascript: SubdivideThroughput;
  naive: SubdivideThroughput;
  /** subdivide's median rate over the naive clipper's. */
  ratio: number;
  /** subdivide's median rate over the JavaScript engine's. */
  engineRatio: number;
  /** subdivide's median rate over that of the same engine surface by surface. */
  batchRatio: number;
  allocations: {
    subdivide: SubdivideAllocations;
    perSurface: SubdivideAllocations;
    naive: SubdivideAllocations;
  };
  /** Both made the same triangles per bucket, with the same area, for the first light. */
  verified: { triangles: number; naiveTriangles: number; maxBucketAreaError: number };
  pass: { trianglesPerSec: boolean; zeroAllocation: boolean };
}

export interface SubdivideBenchResult {
  source: string;
  warmup: number;
  warmupMs: number;
  repetitions: number;
  naiveRepetitions: number;
  /**
   * Whether node ran with --expose-gc: then garbage is collected before each of the naive
   * clipper's timed passes, and allocations are measured.
   */
  gcExposed: boolean;
  cases: SubdivideCase[];
  targets: typeof SUBDIVIDE_TARGETS;
  pass: { trianglesPerSec: boolean; zeroAllocation: boolean };
  totalSeconds: number;
}

/** One surface's inputs and its buffers. */
interface Surface {
  topology: SubdivisionTopology;
  /** Buffers of the JavaScript engine, to time it in the same run. */
  js: SubdivisionBuffers;
  positions: Float32Array;
  uvs: Float32Array;
  normals: Float32Array;
  /** The input shades: a view of the batch's own, where it reads them. */
  shades: Float32Array;
  /** Buffers of the default engine, surface by surface. */
  out: SubdivisionBuffers;
  /** This surface's buffers in the batch. */
  batched: SubdivisionBuffers;
}

/** A mesh's surfaces, without buffers yet. */
type MeshInput = Omit<Surface, 'shades' | 'out' | 'js' | 'batched'>;

/** Every surface of every MD3 of the pack, frame 0, shaded with its welded normals. */
function loadPlayers(): MeshInput[] {
  const archive = PK3Archive.open(readOpenArenaPk3());
  const entries = archive.list('.md3').sort((a, b) => (a.path < b.path ? -1 : 1));
  const surfaces: MeshInput[] = [];
  for (const entry of entries) {
    for (const s of parseMD3(archive.read(entry)).surfaces) {
      const weld = weldSurface(s);
      const normals = new Float32Array(s.numVerts * 3);
      for (let v = 0; v < s.numVerts; v++) {
        const r = weld.representative[weld.remap[v]];
        normals.set(s.normals.subarray(r * 3, r * 3 + 3), v * 3);
      }
      surfaces.push({
        topology: buildSubdivisionTopology(s.indices, s.numVerts, weld.remap),
        positions: s.positions.slice(0, s.numVerts * 3),
        uvs: s.st.slice(),
        normals,
      });
    }
  }
  return surfaces;
}

/** Rings and segments of the sphere: 2 * 250 * 200 = 100,000 triangles. */
const SPHERE_SEGMENTS = 250;
const SPHERE_RINGS = 200;

/**
 * A UV sphere with bumps (12 by 9 of them, 8% of the radius), its seam welded, normals by area
 * weighted face normals: deterministic, and with shading that varies as on a character.
 */
function bumpySphere(): MeshInput {
  const nu = SPHERE_SEGMENTS;
  const nv = SPHERE_RINGS;
  const numVerts = (nu + 1) * (nv + 1);
  const positions = new Float32Array(numVerts * 3);
  const uvs = new Float32Array(numVerts * 2);
  const key = new Uint32Array(numVerts);
  for (let j = 0, v = 0; j <= nv; j++) {
    for (let i = 0; i <= nu; i++, v++) {
      const theta = (i / nu) * 2 * Math.PI;
      const phi = (j / nv) * Math.PI;
      const r = 1 + 0.08 * Math.sin(12 * theta) * Math.sin(9 * phi);
      positions[v * 3] = r * Math.sin(phi) * Math.cos(theta);
      positions[v * 3 + 1] = r * Math.sin(phi) * Math.sin(theta);
      positions[v * 3 + 2] = r * Math.cos(phi);
      uvs[v * 2] = i / nu;
      uvs[v * 2 + 1] = j / nv;
      key[v] = i === nu ? v - nu : v;
    }
  }
  const indices = new Uint32Array(nu * nv * 6);
  for (let j = 0, n = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) {
      const a = j * (nu + 1) + i;
      const c = a + nu + 1;
      indices.set([a, c, a + 1, a + 1, c, c + 1], n);
      n += 6;
    }
  }
  const sums = new Float64Array(numVerts * 3);
  for (let t = 0; t < indices.length; t += 3) {
    const [a, b, c] = [indices[t] * 3, indices[t + 1] * 3, indices[t + 2] * 3];
    const u = [0, 1, 2].map((k) => positions[b + k] - positions[a + k]);
    const w = [0, 1, 2].map((k) => positions[c + k] - positions[a + k]);
    const n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
    for (const corner of [indices[t], indices[t + 1], indices[t + 2]]) {
      for (let k = 0; k < 3; k++) sums[key[corner] * 3 + k] += n[k];
    }
  }
  const normals = new Float32Array(numVerts * 3);
  for (let v = 0; v < numVerts; v++) {
    const r = key[v] * 3;
    const length = Math.hypot(sums[r], sums[r + 1], sums[r + 2]) || 1;
    for (let k = 0; k < 3; k++) normals[v * 3 + k] = sums[r + k] / length;
  }
  return { topology: buildSubdivisionTopology(indices, numVerts, key), positions, uvs, normals };
}

/**
 * `shades = dot(normal, light)` for repetition `r`'s light: a direction 35 degrees above the
 * horizon turning by 0.7 radians a repetition. Numbers in, nothing allocated once optimised.
 */
function shade(surface: Surface, r: number): void {
  const lx = 0.8 * Math.cos(0.7 * r);
  const ly = 0.8 * Math.sin(0.7 * r);
  const lz = 0.6;
  const { normals, shades } = surface;
  for (let v = 0, n = shades.length; v < n; v++) {
    shades[v] = normals[v * 3] * lx + normals[v * 3 + 1] * ly + normals[v * 3 + 2] * lz;
  }
}

function updateAll(surfaces: Surface[], thresholds: number[], engine: 'out' | 'js'): void {
  for (let i = 0; i < surfaces.length; i++) {
    const s = surfaces[i];
    subdivide(s.topology, s.positions, s.uvs, s.shades, thresholds, s[engine]);
  }
}

/** The naive clipper's output: triangles per bucket as flat arrays, three vertices each. */
interface NaiveBucket {
  positions: number[];
  uvs: number[];
  shades: number[];
}

interface NaiveVertex {
  p: number[];
  uv: number[];
  s: number;
}

/**
 * The baseline: clips each triangle against each band [t_k, t_(k+1)] with Sutherland-Hodgman
 * over arrays of vertex objects, and fans each piece into per-bucket arrays. Same triangles as
 * subdivide (checked), unindexed, allocating as it goes.
 */
function naiveSubdivide(surface: Surface, thresholds: number[]): NaiveBucket[] {
  const { topology, positions, uvs, shades } = surface;
  const bounds = [Number.NEGATIVE_INFINITY, ...thresholds, Number.POSITIVE_INFINITY];
  const out: NaiveBucket[] = bounds.slice(1).map(() => ({ positions: [], uvs: [], shades: [] }));
  const vertex = (i: number): NaiveVertex => ({
    p: [positions[i * 3], positions[i * 3 + 1], positions[i * 3 + 2]],
    uv: [uvs[i * 2], uvs[i * 2 + 1]],
    s: shades[i],
  });
  const clip = (poly: NaiveVertex[], t: number, keepAbove: boolean): NaiveVertex[] => {
    if (!Number.isFinite(t)) return poly;
    const inside = (v: NaiveVertex) => (keepAbove ? v.s >= t : v.s <= t);
    const result: NaiveVertex[] = [];
    poly.forEach((p, j) => {
      const q = poly[(j + 1) % poly.length];
      if (inside(p)) result.push(p);
      if (inside(p) !== inside(q)) {
        const l = (t - p.s) / (q.s - p.s);
        // A cut at an endpoint is that vertex, as in subdivide, and is dropped as a repeat.
        if (l === 0 || l === 1) {
          result.push(l === 0 ? p : q);
        } else {
          result.push({
            p: p.p.map((x, k) => x * (1 - l) + q.p[k] * l),
            uv: p.uv.map((x, k) => x * (1 - l) + q.uv[k] * l),
            s: t,
          });
        }
      }
    });
    return result;
  };
  for (let t = 0; t < topology.numTriangles; t++) {
    const poly = [0, 1, 2].map((j) => vertex(topology.indices[t * 3 + j]));
    const ks = poly.map((v) => bucketOf(v.s, thresholds));
    for (let k = Math.min(...ks); k <= Math.max(...ks); k++) {
      const piece = clip(clip(poly, bounds[k], true), bounds[k + 1], false).filter(
        (v, j, all) => v !== all[(j + 1) % all.length],
      );
      for (let j = 1; j + 1 < piece.length; j++) {
        for (const v of [piece[0], piece[j], piece[j + 1]]) {
          out[k].positions.push(...v.p);
          out[k].uvs.push(...v.uv);
          out[k].shades.push(v.s);
        }
      }
    }
  }
  return out;
}

/** Whether two engines' outputs are the same, bit for bit. */
function sameOutput(a: SubdivisionBuffers, b: SubdivisionBuffers): boolean {
  const same = (x: ArrayLike<number>, y: ArrayLike<number>, from: number, to: number) => {
    for (let i = from; i < to; i++) if (!Object.is(x[i], y[i])) return false;
    return true;
  };
  const n = a.vertexCount;
  if (n !== b.vertexCount || !same(a.bucketCounts, b.bucketCounts, 0, a.maxBuckets)) return false;
  if (!same(a.positions, b.positions, 0, n * 3) || !same(a.uvs, b.uvs, 0, n * 2)) return false;
  for (let k = 0; k < a.maxBuckets; k++) {
    const start = k * a.bucketCapacity;
    if (!same(a.indices, b.indices, start, start + a.bucketCounts[k])) return false;
  }
  return same(a.shades, b.shades, 0, n);
}

function triangleArea(p: ArrayLike<number>, a: number, b: number, c: number): number {
  const u = [0, 1, 2].map((k) => p[b + k] - p[a + k]);
  const w = [0, 1, 2].map((k) => p[c + k] - p[a + k]);
  return (
    Math.hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]) / 2
  );
}

/**
 * Throws unless subdivide and the naive clipper make as many triangles, covering the same area,
 * in every bucket.
 */
function verify(
  surfaces: Surface[],
  batch: SubdivisionBatch,
  thresholds: number[],
): SubdivideCase['verified'] {
  const buckets = thresholds.length + 1;
  const ours = new Float64Array(buckets);
  const theirs = new Float64Array(buckets);
  let triangles = 0;
  let naiveTriangles = 0;
  for (const s of surfaces) shade(s, 0);
  subdivideBatch(batch, thresholds);
  for (const s of surfaces) {
    subdivide(s.topology, s.positions, s.uvs, s.shades, thresholds, s.out);
    subdivide(s.topology, s.positions, s.uvs, s.shades, thresholds, s.js);
    const out = s.batched;
    if (!sameOutput(s.out, s.js)) throw new Error('bench: the two engines made different output');
    if (!sameOutput(out, s.js)) throw new Error('bench: the batch made different output');
    for (let k = 0; k < buckets; k++) {
      const start = k * out.bucketCapacity;
      for (let j = start; j < start + out.bucketCounts[k]; j += 3) {
        const [a, b, c] = [out.indices[j] * 3, out.indices[j + 1] * 3, out.indices[j + 2] * 3];
        ours[k] += triangleArea(out.positions, a, b, c);
      }
      triangles += out.bucketCounts[k] / 3;
    }
    naiveSubdivide(s, thresholds).forEach((bucket, k) => {
      for (let j = 0; j < bucket.positions.length; j += 9) {
        theirs[k] += triangleArea(bucket.positions, j, j + 3, j + 6);
      }
      naiveTriangles += bucket.shades.length / 3;
    });
  }
  const total = ours.reduce((a, b) => a + b, 0);
  let maxBucketAreaError = 0;
  for (let k = 0; k < buckets; k++) {
    maxBucketAreaError = Math.max(maxBucketAreaError, Math.abs(ours[k] - theirs[k]) / total);
  }
  if (!(maxBucketAreaError < 1e-5) || triangles !== naiveTriangles) {
    throw new Error(
      `bench: subdivide made ${triangles} triangles, the naive clipper ${naiveTriangles}, ` +
        `their areas differ by ${maxBucketAreaError}`,
    );
  }
  return { triangles, naiveTriangles, maxBucketAreaError: round(maxBucketAreaError, 9) };
}

/** Collects garbage when node runs with --expose-gc (npm run bench does). */
const collect = (globalThis as { gc?: () => void }).gc;

/** Keeps the naive clipper's output alive, so that it is not optimised away. */
let sink = 0;

/**
 * Heap bytes allocated by `updates` calls of `update`: heap growth, plus whatever GCs (if any
 * ran) freed on the way, from node:v8's GCProfiler.
 */
function allocated(updates: number, update: (r: number) => void): { bytes: number; gcs: number } {
  collect?.();
  const profiler = new GCProfiler();
  profiler.start();
  const before = process.memoryUsage().heapUsed;
  for (let r = 0; r < updates; r++) update(r);
  const after = process.memoryUsage().heapUsed;
  const { statistics } = profiler.stop();
  let freed = 0;
  for (const gc of statistics) {
    freed += gc.beforeGC.heapStatistics.usedHeapSize - gc.afterGC.heapStatistics.usedHeapSize;
  }
  return { bytes: after - before + freed, gcs: statistics.length };
}

const ALLOCATION_TRIES = 3;

/** Untimed passes over a measurement's updates before it, to warm every path they take. */
const ALLOCATION_WARM_PASSES = 3;

/**
 * Bytes per update, net of the measurement's own (see {@link SubdivideAllocations}), once every
 * update of the measurement has run {@link ALLOCATION_WARM_PASSES} times: a rare path (on the
 * sphere at 8 buckets, one light of the 200 puts a shade exactly on a threshold) otherwise runs
 * its first times in V8's interpreter, which boxes numbers (3 MB for that one update), and that
 * is V8 compiling, not what an update allocates.
 */
function measureAllocations(
  updates: number,
  update: (r: number) => void,
  warmPasses = ALLOCATION_WARM_PASSES,
): SubdivideAllocations {
  for (let pass = 0; pass < warmPasses; pass++) for (let r = 0; r < updates; r++) update(r);
  const tries: number[] = [];
  let best = { perUpdate: Number.POSITIVE_INFINITY, gcRan: false };
  for (let i = 0; i < ALLOCATION_TRIES; i++) {
    const overhead = allocated(0, update).bytes;
    const { bytes, gcs } = allocated(updates, update);
    const perUpdate = Math.max(0, bytes - overhead) / updates;
    tries.push(round(perUpdate, 1));
    if (perUpdate < best.perUpdate) best = { perUpdate, gcRan: gcs > 0 };
  }
  return {
    updates,
    bytesPerUpdate: collect ? round(best.perUpdate, 1) : null,
    gcRan: best.gcRan,
    tries,
  };
}

function throughput(ms: readonly number[], triangles: number): SubdivideThroughput {
  const rates = ms.map((t) => triangles / 1e6 / (t / 1000));
  const { median: med, min, max } = summarize(rates);
  return {
    medianMTrisPerSec: round(med, 2),
    minMTrisPerSec: round(min, 2),
    maxMTrisPerSec: round(max, 2),
    medianMs: round(median(ms), 3),
    spread: round((max - min) / med, 3),
    samplesMTrisPerSec: rates.map((v) => round(v, 2)),
  };
}

/** Untimed updates: `settings.warmup` of them, and more until `settings.warmupMs` have passed. */
function warm(settings: Readonly<SubdivideBenchSettings>, update: (r: number) => void): void {
  const start = performance.now();
  for (let r = 1; r <= settings.warmup || performance.now() - start < settings.warmupMs; r++) {
    update(r);
  }
}

function runCase(
  mesh: SubdivideCase['mesh'],
  inputs: MeshInput[],
  buckets: number,
  settings: Readonly<SubdivideBenchSettings>,
): SubdivideCase {
  const batch = createSubdivisionBatch(
    inputs.map((s) => s.topology),
    buckets,
  );
  const surfaces: Surface[] = inputs.map((s, i) => {
    const batched = batch.buffers[i];
    // The static inputs in place once, as sketch mode writes them (the uvs once, the positions
    // of each frame where the cut reads them).
    batched.positions.set(s.positions);
    batched.uvs.set(s.uvs);
    return {
      ...s,
      shades: batched.shades.subarray(0, s.topology.numVerts),
      out: createSubdivisionBuffers(s.topology, buckets),
      js: createSubdivisionBuffers(s.topology, buckets, { engine: 'js' }),
      batched,
    };
  });
  const thresholds = defaultThresholds(buckets);
  const inputTriangles = surfaces.reduce((n, s) => n + s.topology.numTriangles, 0);
  const verified = verify(surfaces, batch, thresholds);

  const timeOurs = (r: number, engine: 'batch' | 'out' | 'js' = 'batch') => {
    for (const s of surfaces) shade(s, r);
    const start = performance.now();
    if (engine === 'batch') subdivideBatch(batch, thresholds);
    else updateAll(surfaces, thresholds, engine);
    return performance.now() - start;
  };
  const timeNaive = (r: number) => {
    for (const s of surfaces) shade(s, r);
    collect?.();
    const start = performance.now();
    for (const s of surfaces) sink += naiveSubdivide(s, thresholds).length;
    return performance.now() - start;
  };
  // subdivide's updates in a row, as frames follow each other (with no GC between them: it makes
  // no garbage, and a collection only evicts its buffers from the caches), then the naive
  // clipper's: between them, its hundreds of megabytes of garbage would leave subdivide's buffers
  // out of the caches too (which cost it a third on the players when they were interleaved).
  warm(settings, (r) => timeOurs(r));
  const ours: number[] = [];
  let outputTriangles = 0;
  let outputVertices = 0;
  for (let r = 1; r <= settings.repetitions; r++) {
    ours.push(timeOurs(r));
    for (const s of surfaces) {
      outputVertices += s.batched.vertexCount;
      for (let k = 0; k < buckets; k++) outputTriangles += s.batched.bucketCounts[k] / 3;
    }
  }
  // Its allocations next, before the JavaScript engine runs: once that has run too, V8 made
  // new code for the functions both go through during the measurement (a few hundred bytes an
  // update, then less each try), which is not what an update allocates.
  const ourAllocations = measureAllocations(settings.allocationUpdates, (u) => {
    for (let i = 0; i < surfaces.length; i++) shade(surfaces[i], u);
    subdivideBatch(batch, thresholds);
  });
  // The same engine surface by surface, the same way.
  warm(settings, (r) => timeOurs(r, 'out'));
  const perSurface: number[] = [];
  for (let r = 1; r <= settings.repetitions; r++) perSurface.push(timeOurs(r, 'out'));
  const perSurfaceAllocations = measureAllocations(settings.allocationUpdates, (u) => {
    for (let i = 0; i < surfaces.length; i++) shade(surfaces[i], u);
    updateAll(surfaces, thresholds, 'out');
  });
  // The JavaScript engine the same way, after (it uses buffers of its own).
  warm(settings, (r) => timeOurs(r, 'js'));
  const javascript: number[] = [];
  for (let r = 1; r <= settings.repetitions; r++) javascript.push(timeOurs(r, 'js'));
  timeNaive(0);
  const naive: number[] = [];
  for (let r = 1; r <= settings.naiveRepetitions; r++) naive.push(timeNaive(r));

  const allocations = {
    subdivide: ourAllocations,
    perSurface: perSurfaceAllocations,
    naive: measureAllocations(
      1,
      (u) => {
        for (const s of surfaces) {
          shade(s, u);
          sink += naiveSubdivide(s, thresholds).length;
        }
      },
      0,
    ),
  };
  const a = throughput(ours, inputTriangles);
  const j = throughput(javascript, inputTriangles);
  const p = throughput(perSurface, inputTriangles);
  const b = throughput(naive, inputTriangles);
  return {
    mesh,
    buckets,
    surfaces: surfaces.length,
    inputTriangles,
    inputVertices: surfaces.reduce((n, s) => n + s.topology.numVerts, 0),
    outputTriangles: Math.round(outputTriangles / settings.repetitions),
    outputVertices: Math.round(outputVertices / settings.repetitions),
    engine: batch.engine,
    subdivide: a,
    perSurface: p,
    javascript: j,
    naive: b,
    ratio: round(a.medianMTrisPerSec / b.medianMTrisPerSec, 1),
    engineRatio: round(a.medianMTrisPerSec / j.medianMTrisPerSec, 2),
    batchRatio: round(a.medianMTrisPerSec / p.medianMTrisPerSec, 2),
    allocations,
    verified,
    pass: {
      trianglesPerSec: a.medianMTrisPerSec * 1e6 >= SUBDIVIDE_TARGETS.trianglesPerSec,
      zeroAllocation:
        allocations.subdivide.bytesPerUpdate !== null &&
        allocations.subdivide.bytesPerUpdate <= SUBDIVIDE_TARGETS.bytesPerUpdate,
    },
  };
}

/**
 * Subdivision throughput at 4 and 8 buckets on the OpenArena players and a 100k-triangle
 * sphere, against the naive clipper, with allocations per update.
 */
export async function runSubdivideBench(
  options: SubdivideBenchOptions = {},
): Promise<SubdivideBenchResult> {
  const started = performance.now();
  const settings = options.quick ? QUICK : SUBDIVIDE_BENCH_DEFAULTS;
  // The default engine is the kernel once it has loaded.
  await loadSubdivisionKernel();
  const players = loadPlayers();
  const sphere = [bumpySphere()];
  const cases: SubdivideCase[] = [];
  for (const buckets of [4, 8]) {
    cases.push(runCase('openarena-players', players, buckets, settings));
    cases.push(runCase('bumpy-sphere-100k', sphere, buckets, settings));
  }
  if (sink < 0) console.error(sink);
  return {
    source: OPENARENA_PK3,
    warmup: settings.warmup,
    warmupMs: settings.warmupMs,
    repetitions: settings.repetitions,
    naiveRepetitions: settings.naiveRepetitions,
    gcExposed: collect !== undefined,
    cases,
    targets: SUBDIVIDE_TARGETS,
    pass: {
      trianglesPerSec: cases.every((c) => c.pass.trianglesPerSec),
      zeroAllocation: cases.every((c) => c.pass.zeroAllocation),
    },
    totalSeconds: round((performance.now() - started) / 1000, 1),
  };
}
