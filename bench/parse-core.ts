/**
 * The parse benchmark's passes and figures, pure: Node (bench/parse.ts) and the page
 * (bench/parse-page.ts) time the same readers the same way.
 *
 * Readers, each over every MD3 of the pack, interleaved pass by pass:
 * - `lazy`: parseMD3 as users call it: validated, the frames kept as the file's int16 records
 *   (GPU-ready: the frame texture copies them as they are), views of the file, no float decoded;
 * - `lazyCopy`: the same with `copy: true`: the records copied into one block a model;
 * - `gpuReady`: `lazy` plus packFrames of every surface (the texture's texels, in memory);
 * - `eager`: parseMD3 with `decode: 'eager'`: every position and normal decoded as floats;
 * - `floatFloor`: `lazy` plus, for each surface, a fresh Float32Array of the size of `eager`'s
 *   positions and normals, filled (memset): what eager's memory alone costs, no decoding;
 * - `naive`: bench/naive-md3.ts, every position and normal as floats, nothing validated.
 */
import { parseMD3 } from '../src/formats/md3/read.js';
import { packFrames } from '../src/three/frame-texture.js';
import { parseNaiveMD3 } from './naive-md3.js';
import { median, round, summarize } from './stats.js';

/** The readers timed, in the order each pass runs them. */
export const PARSE_READERS = [
  'lazy',
  'lazyCopy',
  'gpuReady',
  'eager',
  'floatFloor',
  'naive',
] as const;
export type ParseReader = (typeof PARSE_READERS)[number];

/**
 * What the issue asks (issue 19, item 1): file to GPU-ready at 1 GB/s or more, and eager float
 * decode at 4x the naive reader or more, in the browser and in plain node.
 */
export const PARSE_TARGETS = Object.freeze({ lazyMBps: 1000, eagerOverNaive: 4 });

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

/** Figures of one environment (node, or the page). */
export interface ParseFigures {
  files: number;
  bytesPerPass: number;
  warmupPasses: number;
  passes: number;
  readers: Record<ParseReader, Throughput>;
  /** Median MB/s over the naive reader's median MB/s. */
  overNaive: Record<Exclude<ParseReader, 'naive'>, number>;
  targets: typeof PARSE_TARGETS;
  pass: { lazyMBps: boolean; eagerOverNaive: boolean };
}

/** Defeats dead-code elimination: every parse's result feeds it. */
let sink = 0;

const READ: Record<ParseReader, (bytes: Uint8Array) => number> = {
  lazy: (bytes) => parseMD3(bytes).surfaces.length,
  lazyCopy: (bytes) => parseMD3(bytes, { copy: true }).surfaces.length,
  gpuReady: (bytes) => {
    let n = 0;
    for (const s of parseMD3(bytes).surfaces) n += packFrames(s).width;
    return n;
  },
  eager: (bytes) => parseMD3(bytes, { decode: 'eager' }).surfaces.length,
  floatFloor: (bytes) => {
    let n = 0;
    for (const s of parseMD3(bytes).surfaces) {
      const floats = new Float32Array(s.numFrames * s.numVerts * 6).fill(1);
      n += floats[floats.length >> 1];
    }
    return n;
  },
  naive: (bytes) => parseNaiveMD3(bytes).surfaces.length,
};

function pass(files: readonly Uint8Array[], reader: ParseReader, collect?: () => void): number {
  collect?.();
  const read = READ[reader];
  const start = performance.now();
  for (const bytes of files) sink += read(bytes);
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
 * Times every reader over `files`: `warmupPasses` untimed, then `passes` timed, interleaved so
 * that all share whatever else the machine is doing. `collect` (a GC, where exposed) runs
 * before each pass, outside the timing.
 */
export function runParsePasses(
  files: readonly Uint8Array[],
  warmupPasses: number,
  passes: number,
  collect?: () => void,
): ParseFigures {
  const bytesPerPass = files.reduce((n, b) => n + b.length, 0);
  for (let i = 0; i < warmupPasses; i++) for (const r of PARSE_READERS) pass(files, r, collect);
  const ms = Object.fromEntries(PARSE_READERS.map((r) => [r, [] as number[]])) as Record<
    ParseReader,
    number[]
  >;
  for (let i = 0; i < passes; i++) {
    for (const r of PARSE_READERS) ms[r].push(pass(files, r, collect));
  }
  if (sink < 0) console.error(sink);
  const readers = Object.fromEntries(
    PARSE_READERS.map((r) => [r, throughput(ms[r], bytesPerPass)]),
  ) as Record<ParseReader, Throughput>;
  const naive = readers.naive.medianMBps;
  const overNaive = {
    lazy: round(readers.lazy.medianMBps / naive, 2),
    lazyCopy: round(readers.lazyCopy.medianMBps / naive, 2),
    gpuReady: round(readers.gpuReady.medianMBps / naive, 2),
    eager: round(readers.eager.medianMBps / naive, 2),
    floatFloor: round(readers.floatFloor.medianMBps / naive, 2),
  };
  return {
    files: files.length,
    bytesPerPass,
    warmupPasses,
    passes,
    readers,
    overNaive,
    targets: PARSE_TARGETS,
    pass: {
      lazyMBps: readers.lazy.medianMBps >= PARSE_TARGETS.lazyMBps,
      eagerOverNaive: overNaive.eager >= PARSE_TARGETS.eagerOverNaive,
    },
  };
}
