/**
 * Runs every benchmark and prints one JSON document to stdout: MD3 parsing, sketch subdivision,
 * rendering (cel against three.js's way, sketch CPU against GPU), and loading a player from a
 * pk3 (lazy against inflating everything first).
 *
 *   npm run bench                     # print
 *   npm run bench -- --save           # and write bench/results/<date>.json (git-ignored)
 *   npm run bench -- --passes 30 --warmup 5
 *   npm run bench -- --render-frames 30 --render-warmup 5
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
  },
});
const passes = count(values.passes, 'passes');
const warmupPasses = count(values.warmup, 'warmup');
const renderFrames = count(values['render-frames'], 'render-frames');
const renderWarmup = count(values['render-warmup'], 'render-warmup');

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

const parse = runParseBenchmark({
  ...(passes === undefined ? {} : { passes }),
  ...(warmupPasses === undefined ? {} : { warmupPasses }),
});
// Loaded only after the parse benchmark: with Vite and Playwright imported first, parseMD3
// measured 377-464 MB/s instead of 887-889 on this 2-core machine.
// The subdivision benchmark is CPU-only: run it too before the browser benchmarks.
const { runSubdivideBench } = await import('./subdivide.js');
const subdivide = await runSubdivideBench();
const { runRenderBenchmark } = await import('./render.js');
const render = await runRenderBenchmark({
  ...(renderFrames === undefined ? {} : { frames: renderFrames }),
  ...(renderWarmup === undefined ? {} : { warmupFrames: renderWarmup }),
});
const { runContentBenchmark } = await import('./content.js');
const content = await runContentBenchmark();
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
  results: { parse, subdivide, render, content },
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
