/**
 * Runs every benchmark and prints one JSON document to stdout: MD3 parsing, sketch subdivision,
 * rendering (cel against three.js's way, sketch CPU against GPU), loading a player from a pk3
 * (lazy against inflating everything first), and `<md3-viewer>` elements on one shared context
 * against a three.js renderer per view.
 *
 *   npm run bench                     # JSON on stdout; the table on stderr; both in bench/results/
 *   npm run bench -- --smoke          # every benchmark once, tiny: checks what they measure, no timing (CI)
 *   npm run bench -- --out-dir DIR    # write <date>.json and <date>.md there (default bench/results/, git-ignored)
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
import { type SuiteResults, suiteChecks, suiteFigures } from './figures.js';
import { runParseBenchmark } from './parse.js';
import { machineLine, markdownTable } from './table.js';

function count(value: string | undefined, name: string): number | undefined {
  if (value === undefined) return undefined;
  if (!/^[0-9]+$/.test(value)) throw new Error(`bench: --${name} wants a whole number`);
  return Number(value);
}

const { values } = parseArgs({
  options: {
    smoke: { type: 'boolean' },
    'out-dir': { type: 'string' },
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
/** A smoke run: every benchmark at its smallest, to check that each measures what it says. */
const smoke = values.smoke === true;
const passes = count(values.passes, 'passes') ?? (smoke ? 2 : undefined);
const warmupPasses = count(values.warmup, 'warmup') ?? (smoke ? 1 : undefined);
const renderFrames = count(values['render-frames'], 'render-frames') ?? (smoke ? 2 : undefined);
const renderWarmup = count(values['render-warmup'], 'render-warmup') ?? (smoke ? 1 : undefined);
const elementFrames = count(values['element-frames'], 'element-frames') ?? (smoke ? 2 : undefined);
const elementWarmup = count(values['element-warmup'], 'element-warmup') ?? (smoke ? 1 : undefined);
const hostileRuns = count(values['hostile-runs'], 'hostile-runs') ?? (smoke ? 1 : undefined);

const BENCHMARKS = [
  'parse',
  'parse-browser',
  'subdivide',
  'render',
  'content',
  'element',
  'hostile',
  'thumbnails',
  'scale',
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
const results: SuiteResults = {};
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
  results.subdivide = await runSubdivideBench({ quick: smoke });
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
  results.content = await runContentBenchmark(
    smoke ? { repetitions: 1, warmup: 0, profiled: 1 } : {},
  );
}
if (only.has('element')) {
  const { runElementBenchmark } = await import('./element.js');
  results.element = await runElementBenchmark({
    ...(smoke ? { counts: [1, 2], rounds: 1 } : {}),
    ...(elementFrames === undefined ? {} : { frames: elementFrames }),
    ...(elementWarmup === undefined ? {} : { warmupFrames: elementWarmup }),
  });
}
if (only.has('hostile')) {
  const { runHostileBenchmark } = await import('./hostile.js');
  results.hostile = runHostileBenchmark({
    ...(smoke ? { only: ['textures', 'skin'], afterOnly: true } : {}),
    ...(hostileRuns === undefined ? {} : { runs: hostileRuns }),
  });
}
if (only.has('thumbnails')) {
  const { runThumbnailsBenchmark } = await import('./thumbnails.js');
  results.thumbnails = runThumbnailsBenchmark(
    smoke ? { players: ['sergei', 'tony'], separate: 1, batches: 1 } : {},
  );
}
if (only.has('scale')) {
  const { runScaleBenchmark } = await import('./scale.js');
  results.scale = await runScaleBenchmark(
    smoke ? { sizes: [1_000, 10_000], frames: 2, warmupFrames: 1, loads: 1 } : {},
  );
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
  smoke,
  results,
};
const text = `${JSON.stringify(doc, null, 2)}\n`;
process.stdout.write(text);

const browser = [results.render, results.scale, results.content, results.element].find(
  (r) => r,
)?.browser;
const table = `# md3-toon benchmarks\n\n${machineLine({ ...doc, ...(browser ? { browser } : {}) })}\n\n${markdownTable(suiteFigures(results))}`;
process.stderr.write(`\n${table}\n`);
const dir = values['out-dir'] ?? fileURLToPath(new URL('./results/', import.meta.url));
mkdirSync(dir, { recursive: true });
const stem = join(dir, `${smoke ? 'smoke-' : ''}${date.replaceAll(':', '-')}`);
writeFileSync(`${stem}.json`, text);
writeFileSync(`${stem}.md`, table);
process.stderr.write(`bench: wrote ${stem}.json and ${stem}.md\n`);

// Every benchmark must have measured what it says, in a smoke run as in a full one.
const failed = suiteChecks(results);
if (failed.length > 0) {
  process.stderr.write(
    `bench: ${failed.length} check(s) failed:\n${failed.map((f) => `  ${f}`).join('\n')}\n`,
  );
  process.exitCode = 1;
}
