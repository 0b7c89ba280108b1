/**
 * MD3 parse benchmark in plain node (the browser's: bench/parse-browser.ts); the passes are
 * bench/parse-core.ts's.
 */
import { parseMD3 } from '../src/formats/md3/read.js';
import type { MD3Model } from '../src/formats/md3/types.js';
import { PK3Archive } from '../src/formats/pk3.js';
import { packFrames } from '../src/three/frame-texture.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../tests/utils/openarena.js';
import { type NaiveModel, parseNaiveMD3 } from './naive-md3.js';
import { type ParseFigures, runParsePasses } from './parse-core.js';
import { round } from './stats.js';

export interface ParseBenchOptions {
  /** Untimed passes of each reader before timing. */
  warmupPasses?: number;
  /** Timed passes of each reader, interleaved (lazy, gpuReady, eager, naive, lazy, …). */
  passes?: number;
}

export const PARSE_BENCH_DEFAULTS: Required<ParseBenchOptions> = Object.freeze({
  warmupPasses: 3,
  passes: 21,
});

export interface ParseBenchResult extends ParseFigures {
  source: string;
  /** `node v…` or `chromium …`. */
  environment: string;
  /** The glibc allocator variables set (node only): empty in plain node, the figure. */
  allocator?: Record<string, string>;
  /** Whether garbage was collected before each timed pass (node --expose-gc). */
  gcBetweenPasses: boolean;
  verified: { files: number; positions: 'exact'; maxNormalError: number };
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
export function loadParseFiles(): { name: string; bytes: Uint8Array }[] {
  const archive = PK3Archive.open(readOpenArenaPk3());
  return archive
    .list('.md3')
    .sort((a, b) => (a.path < b.path ? -1 : 1))
    .map((e) => ({ name: e.name, bytes: archive.read(e) }));
}

/** Collects garbage when node runs with --expose-gc (npm run bench does). */
const collect = (globalThis as { gc?: () => void }).gc;

/**
 * Parse throughput over every MD3 in the OpenArena player pack in this node process: parseMD3
 * lazy (GPU-ready: validated, frames as the file's int16 records), lazy plus packFrames, eager
 * (every float decoded) and the naive reader, interleaved. Plain `node` is the figure; under
 * `npm run bench` (glibc MALLOC_* tunables, --expose-gc) `allocator` says so, to report apart.
 */
export function runParseBenchmark(options: ParseBenchOptions = {}): ParseBenchResult {
  const { warmupPasses, passes } = { ...PARSE_BENCH_DEFAULTS, ...options };
  const files = loadParseFiles();
  const maxNormalError = verifyReaders(files);
  const figures = runParsePasses(
    files.map((f) => f.bytes),
    warmupPasses,
    passes,
    collect,
  );
  return {
    source: OPENARENA_PK3,
    environment: `node ${process.version}`,
    allocator: allocatorSettings(),
    gcBetweenPasses: collect !== undefined,
    verified: { files: files.length, positions: 'exact', maxNormalError: round(maxNormalError, 6) },
    ...figures,
  };
}

/** The glibc allocator variables set for this process (npm run bench sets them): none is plain. */
export function allocatorSettings(): Record<string, string> {
  const names = ['MALLOC_MMAP_THRESHOLD_', 'MALLOC_TRIM_THRESHOLD_', 'MALLOC_TOP_PAD_'];
  return Object.fromEntries(
    names.flatMap((k) => (process.env[k] === undefined ? [] : [[k, String(process.env[k])]])),
  );
}

/**
 * Fairness first: the naive reader must build what parseMD3 builds from every file, lazy and
 * eager alike, and the frame texture from the records must hold what it holds from the floats.
 * Returns the largest normal difference.
 */
export function verifyReaders(files: readonly { name: string; bytes: Uint8Array }[]): number {
  let worst = 0;
  for (const f of files) {
    const naive = parseNaiveMD3(f.bytes);
    const lazy = parseMD3(f.bytes);
    const packed = lazy.surfaces.map((s) => packFrames(s).data);
    worst = Math.max(worst, compareReaders(f.name, lazy, naive));
    lazy.surfaces.forEach((s, i) => {
      // Floats have been read now: packFrames encodes them instead of copying the records.
      if (!sameArray(packFrames(s).data, packed[i])) {
        throw new Error(`${f.name}: surface ${i}: the frame texture differs from the floats'`);
      }
    });
    worst = Math.max(worst, compareReaders(f.name, parseMD3(f.bytes, { decode: 'eager' }), naive));
  }
  return worst;
}
