import { performance } from 'node:perf_hooks';
import { parseMD3 } from '../src/formats/md3/read.js';
import type { MD3Model } from '../src/formats/md3/types.js';
import { PK3Archive } from '../src/formats/pk3.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../tests/utils/openarena.js';
import { type NaiveModel, parseNaiveMD3 } from './naive-md3.js';
import { median, round, summarize } from './stats.js';

export interface ParseBenchOptions {
  /** Untimed passes of each reader before timing. */
  warmupPasses?: number;
  /** Timed passes of each reader, interleaved (parseMD3, naive, parseMD3, …). */
  passes?: number;
}

export const PARSE_BENCH_DEFAULTS: Required<ParseBenchOptions> = Object.freeze({
  warmupPasses: 3,
  passes: 21,
});

/** What the issue asks of parseMD3: throughput and speed-up over the naive reader. */
export const PARSE_TARGETS = Object.freeze({ mbPerSec: 500, ratio: 4 });

/** Megabytes are 10^6 bytes. */
export interface Throughput {
  medianMBps: number;
  minMBps: number;
  maxMBps: number;
  medianMs: number;
  /** (max - min) / median: how noisy the machine was. */
  spread: number;
  samplesMBps: number[];
}

export interface ParseBenchResult {
  source: string;
  files: number;
  bytesPerPass: number;
  warmupPasses: number;
  passes: number;
  /** Whether garbage was collected before each timed pass (node --expose-gc). */
  gcBetweenPasses: boolean;
  verified: { files: number; positions: 'exact'; maxNormalError: number };
  parseMD3: Throughput;
  naive: Throughput;
  /** parseMD3's median MB/s over the naive reader's. */
  ratio: number;
  targets: typeof PARSE_TARGETS;
  pass: { mbPerSec: boolean; ratio: boolean };
}

/**
 * The engine's sine table steps 1/1023 of a turn, not 1/1024 (see normals.ts), so at the table's
 * far end its angle is off by up to 1/1024 turn: normals can differ from Math.sin/cos by up to
 * 2π/1024 ≈ 0.00614 (measured on this pack: 0.00608), more than a round 0.005.
 */
const NORMAL_TOLERANCE = (2 * Math.PI) / 1024 + 1e-6;

function sameArray(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (!Object.is(a[i], b[i])) return false;
  return true;
}

function maxDifference(a: Float32Array, b: Float32Array): number {
  if (a.length !== b.length) return Number.POSITIVE_INFINITY;
  let max = 0;
  for (let i = 0; i < a.length; i++) max = Math.max(max, Math.abs(a[i] - b[i]));
  return max;
}

/**
 * Throws unless the naive reader builds what parseMD3 builds: everything exactly, but normals
 * within {@link NORMAL_TOLERANCE}. Returns the largest normal difference.
 */
export function compareReaders(label: string, model: MD3Model, naive: NaiveModel): number {
  const fail = (what: string) => {
    throw new Error(`${label}: the naive reader differs from parseMD3 in ${what}`);
  };
  if (naive.name !== model.name) fail('the name');
  if (JSON.stringify(naive.frames) !== JSON.stringify(model.frames)) fail('the frames');
  if (naive.tagNames.join('\n') !== model.tags.names.join('\n')) fail('the tag names');
  if (!sameArray(naive.tagOrigins, model.tags.origins)) fail('the tag origins');
  if (!sameArray(naive.tagAxes, model.tags.axes)) fail('the tag axes');
  if (naive.surfaces.length !== model.surfaces.length) fail('the number of surfaces');
  let worst = 0;
  model.surfaces.forEach((s, i) => {
    const n = naive.surfaces[i];
    const where = `surface ${i} "${s.name}"`;
    if (n.name !== s.name || n.numVerts !== s.numVerts) fail(`${where}: name or numVerts`);
    if (n.shaders.join('\n') !== s.shaders.map((sh) => sh.name).join('\n'))
      fail(`${where}: shaders`);
    if (!sameArray(n.indices, s.indices)) fail(`${where}: triangles`);
    if (!sameArray(n.st, s.st)) fail(`${where}: st`);
    if (!sameArray(n.positions, s.positions)) fail(`${where}: positions`);
    const d = maxDifference(n.normals, s.normals);
    if (!(d <= NORMAL_TOLERANCE)) fail(`${where}: normals (by ${d})`);
    worst = Math.max(worst, d);
  });
  return worst;
}

/** Every .md3 of the OpenArena pack, inflated once, in path order. */
function loadFiles(): { name: string; bytes: Uint8Array }[] {
  const archive = PK3Archive.open(readOpenArenaPk3());
  return archive
    .list('.md3')
    .sort((a, b) => (a.path < b.path ? -1 : 1))
    .map((e) => ({ name: e.name, bytes: archive.read(e) }));
}

/** Defeats dead-code elimination: every parse's result feeds it. */
let sink = 0;

/** Collects garbage when node runs with --expose-gc (npm run bench does). */
const collect = (globalThis as { gc?: () => void }).gc;

/**
 * One timed pass. The previous pass's garbage is collected first, outside the timing, so that
 * neither reader pays for the other's allocations.
 */
function pass(files: readonly Uint8Array[], read: (b: Uint8Array) => { surfaces: unknown[] }) {
  collect?.();
  const start = performance.now();
  for (const bytes of files) sink += read(bytes).surfaces.length;
  return performance.now() - start;
}

function throughput(ms: readonly number[], bytes: number): Throughput {
  const mbps = ms.map((t) => bytes / 1e6 / (t / 1000));
  const { median: med, min, max } = summarize(mbps);
  return {
    medianMBps: round(med, 1),
    minMBps: round(min, 1),
    maxMBps: round(max, 1),
    medianMs: round(median(ms), 2),
    spread: round((max - min) / med, 3),
    samplesMBps: mbps.map((v) => round(v, 1)),
  };
}

/**
 * Parse throughput over every MD3 in the OpenArena player pack, parseMD3 (which always
 * validates) against {@link parseNaiveMD3}, with all frames decoded by both.
 */
export function runParseBenchmark(options: ParseBenchOptions = {}): ParseBenchResult {
  const { warmupPasses, passes } = { ...PARSE_BENCH_DEFAULTS, ...options };
  const files = loadFiles();
  const buffers = files.map((f) => f.bytes);
  const bytesPerPass = buffers.reduce((n, b) => n + b.length, 0);

  // Fairness first: both readers must build the same model from every file.
  let maxNormalError = 0;
  for (const f of files) {
    const d = compareReaders(f.name, parseMD3(f.bytes), parseNaiveMD3(f.bytes));
    maxNormalError = Math.max(maxNormalError, d);
  }

  for (let i = 0; i < warmupPasses; i++) {
    pass(buffers, parseMD3);
    pass(buffers, parseNaiveMD3);
  }
  const ours: number[] = [];
  const naive: number[] = [];
  // Interleaved, so that both share whatever else the machine is doing.
  for (let i = 0; i < passes; i++) {
    ours.push(pass(buffers, parseMD3));
    naive.push(pass(buffers, parseNaiveMD3));
  }
  if (sink < 0) console.error(sink);

  const a = throughput(ours, bytesPerPass);
  const b = throughput(naive, bytesPerPass);
  const ratio = round(a.medianMBps / b.medianMBps, 2);
  return {
    source: OPENARENA_PK3,
    files: files.length,
    bytesPerPass,
    warmupPasses,
    passes,
    gcBetweenPasses: collect !== undefined,
    verified: { files: files.length, positions: 'exact', maxNormalError: round(maxNormalError, 6) },
    parseMD3: a,
    naive: b,
    ratio,
    targets: PARSE_TARGETS,
    pass: { mbPerSec: a.medianMBps >= PARSE_TARGETS.mbPerSec, ratio: ratio >= PARSE_TARGETS.ratio },
  };
}
