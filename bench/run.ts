/**
 * Runs every benchmark and prints one JSON document to stdout: MD3 parsing, sketch subdivision,
 * rendering (cel against three.js's way, sketch CPU against GPU), loading a player from a pk3
 * (lazy against inflating everything first), and `<md3-viewer>` elements on one shared context
 * against a three.js renderer per view.
 *
 *   npm run bench                     # print
 *   npm run bench -- --save           # and write bench/results/<date>.json (git-ignored)
 *   npm run bench -- --only render,element   # just these (parse, parse-browser, subdivide, render, content, element)
 *   node --import tsx bench/run.ts --only parse,parse-browser   # the parse figures as users run: plain node, no MALLOC_*
 *   npm run bench -- --passes 30 --warmup 5
 *   npm run bench -- --render-frames 30 --render-warmup 5
 *   npm run bench -- --element-frames 30 --element-warmup 5
 *   npm run bench -- --only hostile --hostile-runs 5   # issue 14's hostile content (npm run build first)
 *   npm run bench -- --only thumbnails   # 12 player thumbnails: one render --all against 12 renders (npm run build first)
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { arch, cpus, loadavg, platform } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { runParseBenchmark } from './parse.js';

function count(value: string | undefined, name: string): number | undefined {
  if (value === undefined) return undefined;
  if (!/^[0-9]+$/.test(value)) throw new Error(`bench: --${name} wants a whole number`);
  return Number(value);
}

const { values } = parseArgs({
  options: {
    save: { type: 'boolean' },
    passes: { type: 'string' },
    warmup: { type: 'string' },
    'render-frames': { type: 'string' },
    'render-warmup': { type: 'string' },
    'element-frames': { type: 'string' },
    'element-warmup': { type: 'string' },
    'hostile-runs': { type: 'string' },
    only: { type: 'string' },
  },
});
const passes = count(values.passes, 'passes');
const warmupPasses = count(values.warmup, 'warmup');
const renderFrames = count(values['render-frames'], 'render-frames');
const renderWarmup = count(values['render-warmup'], 'render-warmup');
const elementFrames = count(values['element-frames'], 'element-frames');
const elementWarmup = count(values['element-warmup'], 'element-warmup');
const hostileRuns = count(values['hostile-runs'], 'hostile-runs');

const BENCHMARKS = [
  'parse',
  'parse-browser',
  'subdivide',
  'render',
  'content',
  'element',
  'hostile',
  'thumbnails',
] as const;
type BenchmarkName = (typeof BENCHMARKS)[number];
/** The benchmarks to run: `--only a,b`, or all. */
const only = new Set<BenchmarkName>(
  values.only === undefined
    ? BENCHMARKS
    : values.only.split(',').map((name) => {
        const trimmed = name.trim();
        if (!(BENCHMARKS as readonly string[]).includes(trimmed)) {
          throw new Error(`bench: --only takes names from ${BENCHMARKS.join(', ')}, not ${name}`);
        }
        return trimmed as BenchmarkName;
      }),
);

const date = new Date().toISOString();
const cpu = cpus();
const machine = {
  platform: platform(),
  arch: arch(),
  cpus: cpu.length,
  cpuModel: cpu[0]?.model ?? 'unknown',
  /** 1-minute load average before and after: other work on the machine shows up here. */
  loadBefore: Math.round(loadavg()[0] * 100) / 100,
  loadAfter: 0,
};

/** What ran (a benchmark left out by --only is absent). */
const results: {
  parse?: ReturnType<typeof runParseBenchmark>;
  parseBrowser?: Awaited<ReturnType<typeof import('./parse-browser.js').runParseBrowserBenchmark>>;
  subdivide?: Awaited<ReturnType<typeof import('./subdivide.js').runSubdivideBench>>;
  render?: Awaited<ReturnType<typeof import('./render.js').runRenderBenchmark>>;
  content?: Awaited<ReturnType<typeof import('./content.js').runContentBenchmark>>;
  element?: Awaited<ReturnType<typeof import('./element.js').runElementBenchmark>>;
  hostile?: ReturnType<typeof import('./hostile.js').runHostileBenchmark>;
  thumbnails?: ReturnType<typeof import('./thumbnails.js').runThumbnailsBenchmark>;
} = {};
if (only.has('parse')) {
  results.parse = runParseBenchmark({
    ...(passes === undefined ? {} : { passes }),
    ...(warmupPasses === undefined ? {} : { warmupPasses }),
  });
}
if (only.has('parse-browser')) {
  const { runParseBrowserBenchmark } = await import('./parse-browser.js');
  results.parseBrowser = await runParseBrowserBenchmark({
    ...(passes === undefined ? {} : { passes }),
    ...(warmupPasses === undefined ? {} : { warmupPasses }),
  });
}
// Loaded only after the parse benchmark: with Vite and Playwright imported first, parseMD3
// measured 377-464 MB/s instead of 887-889 on this 2-core machine.
// The subdivision benchmark is CPU-only: run it too before the browser benchmarks.
if (only.has('subdivide')) {
  const { runSubdivideBench } = await import('./subdivide.js');
  results.subdivide = await runSubdivideBench();
}
if (only.has('render')) {
  const { runRenderBenchmark } = await import('./render.js');
  results.render = await runRenderBenchmark({
    ...(renderFrames === undefined ? {} : { frames: renderFrames }),
    ...(renderWarmup === undefined ? {} : { warmupFrames: renderWarmup }),
  });
}
if (only.has('content')) {
  const { runContentBenchmark } = await import('./content.js');
  results.content = await runContentBenchmark();
}
if (only.has('element')) {
  const { runElementBenchmark } = await import('./element.js');
  results.element = await runElementBenchmark({
    ...(elementFrames === undefined ? {} : { frames: elementFrames }),
    ...(elementWarmup === undefined ? {} : { warmupFrames: elementWarmup }),
  });
}
if (only.has('hostile')) {
  const { runHostileBenchmark } = await import('./hostile.js');
  results.hostile = runHostileBenchmark({
    ...(hostileRuns === undefined ? {} : { runs: hostileRuns }),
  });
}
if (only.has('thumbnails')) {
  const { runThumbnailsBenchmark } = await import('./thumbnails.js');
  results.thumbnails = runThumbnailsBenchmark();
}
machine.loadAfter = Math.round(loadavg()[0] * 100) / 100;

/**
 * npm run bench keeps freed memory in the process (glibc tunables), so that timings measure the
 * readers and not this virtual machine's page faults, which varied ten-fold from pass to pass.
 */
const allocator = Object.fromEntries(
  ['MALLOC_MMAP_THRESHOLD_', 'MALLOC_TRIM_THRESHOLD_', 'MALLOC_TOP_PAD_'].map((k) => [
    k,
    process.env[k] ?? null,
  ]),
);

const doc = {
  date,
  node: process.version,
  machine,
  allocator,
  results,
};
const text = `${JSON.stringify(doc, null, 2)}\n`;
process.stdout.write(text);

if (values.save) {
  const dir = fileURLToPath(new URL('./results/', import.meta.url));
  mkdirSync(dir, { recursive: true });
  const file = join(dir, `${date.replaceAll(':', '-')}.json`);
  writeFileSync(file, text);
  process.stderr.write(`bench: wrote ${file}\n`);
}
