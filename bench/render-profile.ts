/**
 * Profiles the render benchmark's modes by CPU time: SwiftShader draws in Chromium's GPU
 * process, so that process's CPU time (user + system, all its threads, from /proc) per timed
 * frame is the work a mode costs, less blurred by other load on the machine than wall time.
 * Linux only; for finding where the time goes, not a figure of the report.
 *
 *   node --import tsx bench/render-profile.ts md3Object,md3ObjectNoOutline,floor [frames] [rounds]
 */
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../src/cli/chromium.js';
import { PK3Archive } from '../src/formats/pk3.js';
import { readOpenArenaPk3 } from '../tests/utils/openarena.js';
import { serveBenchPage } from './bench-page.js';
import { RENDER_BENCH_DEFAULTS } from './render.js';
import type { RenderBenchPage, RenderPageOptions } from './render-types.js';
import { median } from './stats.js';

/** Clock ticks per second of /proc/<pid>/stat's times (USER_HZ, 100 on Linux). */
const TICKS_PER_SECOND = Number(execFileSync('getconf', ['CLK_TCK']).toString().trim());

/** The processes below `root` (this one): ps's table walked down from it. */
function descendants(root: number): { pid: number; args: string }[] {
  const rows = execFileSync('ps', ['-eo', 'pid=,ppid=,args=']).toString().trim().split('\n');
  const table = rows.map((row) => {
    const [pid, ppid, ...args] = row.trim().split(/\s+/);
    return { pid: Number(pid), ppid: Number(ppid), args: args.join(' ') };
  });
  const out: { pid: number; args: string }[] = [];
  const queue = [root];
  while (queue.length > 0) {
    const parent = queue.shift()!;
    for (const row of table) {
      if (row.ppid === parent) {
        out.push(row);
        queue.push(row.pid);
      }
    }
  }
  return out;
}

/** CPU seconds (user + system) of the GPU processes this process started. */
function gpuSeconds(): number {
  let ticks = 0;
  for (const { pid, args } of descendants(process.pid)) {
    if (!args.includes('--type=gpu-process')) continue;
    const fields = readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
    ticks += Number(fields[11]) + Number(fields[12]);
  }
  return ticks / TICKS_PER_SECOND;
}

const [list, framesArg, roundsArg] = process.argv.slice(2);
if (!list) {
  process.stderr.write('usage: render-profile.ts mode,mode,... [frames] [rounds]\n');
  process.exit(2);
}
const modes = list.split(',');
const frames = Number(framesArg ?? 60);
const rounds = Number(roundsArg ?? 4);
const archive = PK3Archive.open(readOpenArenaPk3());
const served = await serveBenchPage('bench/render.html', {
  '/bench-model.md3': archive.read(RENDER_BENCH_DEFAULTS.model),
});
const browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS] });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  page.on('pageerror', (e) => process.stderr.write(`${e}\n`));
  const cpu = new Map<string, number[]>();
  let started = 0;
  await page.exposeFunction('md3BenchMark', (name: string, edge: string) => {
    if (edge === 'start') started = gpuSeconds();
    else cpu.set(name, [...(cpu.get(name) ?? []), gpuSeconds() - started]);
  });
  await page.goto(`${served.base}/bench/render.html`);
  await page.waitForFunction(() => 'md3Bench' in window);
  const options: RenderPageOptions = {
    modelUrl: '/bench-model.md3',
    width: 1280,
    height: 720,
    antialias: false,
    warmupFrames: 5,
    frames,
    rounds,
    step: 0.37,
    modes,
  };
  const result = await page.evaluate(
    (o) => (window as unknown as { md3Bench: RenderBenchPage }).md3Bench.run(o),
    options,
  );
  const perRound = Math.ceil(frames / rounds);
  for (const [name, t] of Object.entries(result.modes)) {
    const ms = (cpu.get(name) ?? []).map((s) => (s * 1000) / perRound);
    process.stdout.write(
      `${name.padEnd(24)} gpu-process CPU ms/frame median ${median(ms).toFixed(2).padStart(6)} ` +
        `[${ms.map((v) => v.toFixed(1)).join(' ')}]  wall median ${t.wallMs.median.toFixed(2)}  ` +
        `calls ${t.drawCalls} triangles ${t.triangles} covered ${t.coveredPixels}\n`,
    );
  }
} finally {
  await browser.close();
  await served.close();
}
