/**
 * Content benchmark: from a pk3's bytes in memory to the first frame of an assembled, textured
 * player, this project's lazy way (VirtualFS.addPK3, then loadPlayer inflates only what the
 * player needs) against inflating the whole archive first (fflate's unzipSync, as common viewers
 * do), in headless Chromium on SwiftShader, alternating in the same run.
 *
 * bench/content.html is built with Vite into a temporary folder and served by Vite's preview
 * server, which also serves the OpenArena player pack at /bench-content.pk3.
 */

import { basename } from 'node:path';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../src/cli/chromium.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../tests/utils/openarena.js';
import { serveBenchPage } from './bench-page.js';
import {
  type CpuProfile,
  decodeScriptMap,
  type ScriptMap,
  SPLIT_CATEGORIES,
  type SplitCategory,
  splitProfile,
} from './content-split.js';
import type {
  ContentBenchPage,
  ContentPageOptions,
  ContentPageResult,
  WayTiming,
} from './content-types.js';
import { median, round } from './stats.js';

/** The source maps of the scripts the profiles ran (Vite's build serves script.js.map). */
async function scriptMaps(profiles: readonly CpuProfile[]): Promise<Map<string, ScriptMap>> {
  const urls = new Set<string>();
  for (const p of profiles)
    for (const n of p.nodes) if (n.callFrame.url.endsWith('.js')) urls.add(n.callFrame.url);
  const maps = new Map<string, ScriptMap>();
  for (const url of urls) {
    const response = await fetch(`${url}.map`);
    if (response.ok) maps.set(url, decodeScriptMap(await response.json()));
  }
  return maps;
}

export interface ContentBenchOptions {
  /** The player to load (default `sergei`). */
  player?: string;
  /** Timed repetitions of each way (default 7). */
  repetitions?: number;
  /** Untimed repetitions of each way first (default 1). */
  warmup?: number;
  /** Lazy repetitions after the timed ones, under the CPU profiler, for `split` (default 5). */
  profiled?: number;
}

export const CONTENT_BENCH_DEFAULTS: Readonly<Required<ContentBenchOptions>> = Object.freeze({
  player: 'sergei',
  repetitions: 7,
  warmup: 1,
  profiled: 5,
});

/**
 * `lazyMs`: the lazy way's median, bytes in memory to first frame, at most this. `ratio`: the
 * inflate-everything way's median over the lazy way's, at least this. (Issue 19's; they were
 * 1000 ms and 5 before it.)
 */
export const CONTENT_TARGETS = Object.freeze({ lazyMs: 250, ratio: 12 });

export interface ContentBenchResult {
  source: string;
  player: string;
  browser: string;
  webgl: ContentPageResult['webgl'];
  canvas: { width: number; height: number; deviceScaleFactor: number; antialias: boolean };
  crossOriginIsolated: boolean;
  gcBetweenRepetitions: boolean;
  pk3: ContentPageResult['pk3'];
  warmup: number;
  repetitions: number;
  loaded: ContentPageResult['loaded'];
  ways: { lazy: WayTiming; inflateAll: WayTiming };
  /** inflateAll's median over lazy's. */
  ratio: number;
  /**
   * Where the lazy way's time goes: the median ms of each category (bench/content-split.ts) over
   * `repetitions` more lazy repetitions run under Chromium's CPU profiler (which slows them: read
   * the shares, and `totalMs`, their own median, beside them).
   */
  split: {
    repetitions: number;
    totalMs: number;
    ms: Record<SplitCategory, number>;
    /** The profiled repetitions' own loadPlayer and first frame (medians, ms). */
    phasesMs: { loadPlayer: number; firstFrame: number };
    /** three.js programs in use after the last load: one per material variant. */
    programs: number;
  };
  targets: typeof CONTENT_TARGETS;
  pass: { lazyMs: boolean; ratio: boolean };
  totalSeconds: number;
}

export async function runContentBenchmark(
  options: ContentBenchOptions = {},
): Promise<ContentBenchResult> {
  const started = performance.now();
  const { player, repetitions, warmup, profiled } = { ...CONTENT_BENCH_DEFAULTS, ...options };
  if (!Number.isInteger(repetitions) || repetitions < 1) {
    throw new RangeError(`bench: repetitions must be a whole number ≥ 1, not ${repetitions}`);
  }
  if (!Number.isInteger(warmup) || warmup < 0) {
    throw new RangeError(`bench: warmup must be a whole number ≥ 0, not ${warmup}`);
  }
  const pk3 = readOpenArenaPk3();
  if (!Number.isInteger(profiled) || profiled < 0) {
    throw new RangeError(`bench: profiled must be a whole number ≥ 0, not ${profiled}`);
  }
  const served = await serveBenchPage(
    'bench/content.html',
    { '/bench-content.pk3': pk3 },
    { sourcemap: true },
  );
  try {
    const { base } = served;
    const browser = await chromium.launch({
      executablePath: CHROMIUM_PATH,
      // gc() in the page: each repetition starts after the previous one's garbage is collected;
      // performance.memory exact, to show that it was.
      args: [...CHROMIUM_ARGS, '--js-flags=--expose-gc', '--enable-precise-memory-info'],
    });
    const errors: string[] = [];
    try {
      const canvas = { width: 640, height: 480, deviceScaleFactor: 1, antialias: false };
      const page = await browser.newPage({
        viewport: { width: canvas.width, height: canvas.height },
        deviceScaleFactor: canvas.deviceScaleFactor,
      });
      page.on('pageerror', (e) => errors.push(String(e)));
      page.on('console', (m) => {
        if (m.type() === 'error' || m.type() === 'warning') errors.push(m.text());
      });
      const cdp = await page.context().newCDPSession(page);
      await cdp.send('Profiler.enable');
      const profiles: CpuProfile[] = [];
      await page.exposeFunction('md3BenchProfile', async (what: string) => {
        if (what === 'start') await cdp.send('Profiler.start');
        else profiles.push((await cdp.send('Profiler.stop')).profile);
      });
      await page.goto(`${base}/bench/content.html`);
      await page.waitForFunction(() => 'md3Bench' in window);
      const pageOptions: ContentPageOptions = {
        pk3Url: '/bench-content.pk3',
        label: basename(OPENARENA_PK3),
        player,
        width: canvas.width,
        height: canvas.height,
        antialias: canvas.antialias,
        warmup,
        repetitions,
        profiled,
      };
      const result = await page.evaluate(
        (o) => (window as unknown as { md3Bench: ContentBenchPage }).md3Bench.run(o),
        pageOptions,
      );
      const { lazy, inflateAll } = result.ways;
      if (inflateAll === undefined) throw new Error('bench: the page ran no inflateAll way');
      const ratio = round(inflateAll.ms.median / lazy.ms.median, 3);
      const maps = await scriptMaps(profiles);
      const splits = profiles.map((p) => splitProfile(p, maps));
      const split = {
        repetitions: profiles.length,
        totalMs: round(median(result.profiled.map((s) => s.total)), 1),
        ms: Object.fromEntries(
          SPLIT_CATEGORIES.map((c) => [c, round(median(splits.map((s) => s[c])), 1)]),
        ) as Record<SplitCategory, number>,
        phasesMs: {
          loadPlayer: round(median(result.profiled.map((s) => s.loadPlayer)), 1),
          firstFrame: round(median(result.profiled.map((s) => s.firstFrame)), 1),
        },
        programs: result.programs,
      };
      return {
        source: OPENARENA_PK3,
        player,
        browser: `chromium ${browser.version()}`,
        webgl: result.webgl,
        canvas,
        crossOriginIsolated: result.crossOriginIsolated,
        gcBetweenRepetitions: result.gcBetweenRepetitions,
        pk3: result.pk3,
        warmup,
        repetitions,
        loaded: result.loaded,
        ways: { lazy, inflateAll },
        ratio,
        split,
        targets: CONTENT_TARGETS,
        pass: {
          lazyMs: lazy.ms.median <= CONTENT_TARGETS.lazyMs,
          ratio: ratio >= CONTENT_TARGETS.ratio,
        },
        totalSeconds: Math.round((performance.now() - started) / 100) / 10,
      };
    } finally {
      if (errors.length > 0) process.stderr.write(`bench: page said:\n${errors.join('\n')}\n`);
      await browser.close();
    }
  } finally {
    await served.close();
  }
}
