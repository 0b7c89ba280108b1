/**
 * Element benchmark: frame time of 1, 8 and 24 visible `<md3-viewer>` elements (one shared WebGL
 * context draws them all), against the same views as independent three.js renderers (a
 * WebGLRenderer and context per canvas), in the same run, in headless Chromium on SwiftShader;
 * and the size of the standalone module, dist/md3-viewer.js, raw and gzipped.
 *
 * bench/element.html is built with Vite into a temporary folder and served by Vite's preview
 * server, with the bundled sample player (public/models/players/toonbot/) that every view shows.
 * The shared and the independent views each run in a fresh page of the same browser, shared
 * first; Chromium keeps about 16 WebGL contexts and loses the oldest past that, which the
 * independent way counts (`contextsLost`).
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../src/cli/chromium.js';
import { serveBenchPage } from './bench-page.js';
import type {
  ElementBenchPage,
  ElementPageOptions,
  FrameStats,
  IndependentPageResult,
  IndependentStats,
  SharedPageResult,
  SharedStats,
  WebGLInfo,
} from './element-types.js';
import { median, round } from './stats.js';

export interface ElementBenchOptions {
  /** View counts, ascending (default 1, 8, 24). */
  counts?: number[];
  /** Untimed frames before each count's timed ones (default 5). */
  warmupFrames?: number;
  /** Timed frames per count and way (default 30). */
  frames?: number;
  /** Build the standalone module to weigh it (default true; false leaves `module` out). */
  weighModule?: boolean;
  /**
   * Rounds of both ways, the order turned each round (shared, independent; independent,
   * shared; ...), so that a machine's drift falls on both (default 3). Each figure is the
   * median of the rounds' medians: the first page of a fresh browser ran slow (one view, shared
   * way first: 16.4 ms, then 13.5), and an odd count leaves that round out of the median.
   */
  rounds?: number;
}

export const ELEMENT_BENCH_DEFAULTS = Object.freeze({
  src: '/models/players/toonbot/',
  counts: Object.freeze([1, 8, 24]),
  warmupFrames: 5,
  frames: 30,
  weighModule: true,
  rounds: 3,
});

/**
 * Issue 19's: the shared way's ms per frame over the independent way's, for one view at most
 * `oneView`; per drawn view, at 24 views, at most `perDrawnView`.
 */
export const ELEMENT_TARGETS = Object.freeze({ oneView: 1.1, perDrawnView: 1.0 });

const WAYS = ['shared', 'independent'] as const;

/** Each count's median ms per frame. */
function medians(counts: Record<string, FrameStats>): Record<string, number> {
  return Object.fromEntries(Object.entries(counts).map(([n, s]) => [n, s.medianMs]));
}

/**
 * Several rounds' stats as one: per count, the first round's (its split, its views drawn) with
 * the median of the rounds' medians, and the least and most of any round.
 */
function pooled<S extends FrameStats>(rounds: Record<string, S>[]): Record<string, S> {
  const out: Record<string, S> = {};
  for (const n of Object.keys(rounds[0])) {
    const all = rounds.map((r) => r[n]);
    out[n] = {
      ...all[0],
      medianMs: round(median(all.map((s) => s.medianMs)), 3),
      minMs: Math.min(...all.map((s) => s.minMs)),
      maxMs: Math.max(...all.map((s) => s.maxMs)),
    };
  }
  return out;
}

/** The standalone module, from the project root. */
const MODULE = 'dist/md3-viewer.js';

/** Chromium's console warning when a page makes one WebGL context more than it keeps. */
const TOO_MANY_CONTEXTS = 'Too many active WebGL contexts';

export interface ElementBenchResult {
  src: string;
  browser: string;
  webgl: WebGLInfo;
  crossOriginIsolated: boolean;
  viewport: { width: number; height: number };
  /** Each view's size in CSS pixels. */
  canvas: { width: number; height: number; deviceScaleFactor: number };
  warmupFrames: number;
  frames: number;
  /** Rounds of both ways, in turned order; each figure is the median of theirs. */
  rounds: number;
  /** Each round's median ms per frame, per count. */
  roundsMs: { shared: Record<string, number>[]; independent: Record<string, number>[] };
  /**
   * `<md3-viewer>` elements, one shared context: ms per frame (renderFrame and a 1-pixel read
   * of what it drew: the last copied canvas, the WebGL context when a view was drawn direct),
   * how many views were drawn direct and copied, the split of a drawn view's time, and the
   * frame when every view is paused.
   */
  shared: Record<string, SharedStats>;
  /** A WebGLRenderer per canvas: ms per frame (every live view rendered + read). */
  independent: Record<string, IndependentStats>;
  /** Chromium's "Too many active WebGL contexts" warnings in the independent page. */
  contextWarnings: number;
  /** Adding each count's views until every one had loaded, ms. */
  loadMs: { shared: Record<string, number>; independent: Record<string, number> };
  /**
   * Per count: median frame time, independent over shared; and the same per view drawn (the
   * independent way draws only its live contexts, 16 of 24).
   */
  ratios: {
    independentOverShared: Record<string, number>;
    perDrawnView: Record<string, number>;
  };
  targets: typeof ELEMENT_TARGETS;
  /** dist/md3-viewer.js as `npm run build` makes it (absent with `weighModule: false`). */
  module?: { path: string; bytes: number; gzipBytes: number };
  totalSeconds: number;
}

/**
 * The standalone module's bytes, raw and gzipped (level 9), built from the sources now into a
 * temporary folder (so that they are this checkout's, whatever dist/ holds).
 */
function moduleBytes(root: string): ElementBenchResult['module'] {
  const outDir = mkdtempSync(join(tmpdir(), 'md3-toon-module-'));
  try {
    execFileSync(
      'npx',
      [
        'vite',
        'build',
        '-c',
        'vite.lib.config.ts',
        '--mode',
        'element',
        '--logLevel',
        'warn',
        '--outDir',
        outDir,
      ],
      { cwd: root, stdio: ['ignore', 'ignore', 'inherit'] },
    );
    const bytes = readFileSync(join(outDir, 'md3-viewer.js'));
    return {
      path: MODULE,
      bytes: bytes.byteLength,
      gzipBytes: gzipSync(bytes, { level: 9 }).byteLength,
    };
  } finally {
    rmSync(outDir, { recursive: true, force: true });
  }
}

function checkOptions(counts: readonly number[], warmupFrames: number, frames: number): void {
  if (!Number.isInteger(frames) || frames < 1) {
    throw new RangeError(`bench: frames must be a whole number ≥ 1, not ${frames}`);
  }
  if (!Number.isInteger(warmupFrames) || warmupFrames < 0) {
    throw new RangeError(`bench: warmupFrames must be a whole number ≥ 0, not ${warmupFrames}`);
  }
  if (
    counts.length === 0 ||
    counts.some((n, i) => !Number.isInteger(n) || n < 1 || n <= (counts[i - 1] ?? 0))
  ) {
    throw new RangeError(`bench: counts must be ascending whole numbers ≥ 1, not ${counts}`);
  }
}

export async function runElementBenchmark(
  options: ElementBenchOptions = {},
): Promise<ElementBenchResult> {
  const started = performance.now();
  const { src, counts, warmupFrames, frames, weighModule, rounds } = {
    ...ELEMENT_BENCH_DEFAULTS,
    ...options,
  };
  checkOptions(counts, warmupFrames, frames);
  const root = fileURLToPath(new URL('..', import.meta.url));
  const module = weighModule ? moduleBytes(root) : undefined;
  const served = await serveBenchPage('bench/element.html', {});
  try {
    const browser = await chromium.launch({
      executablePath: CHROMIUM_PATH,
      args: [...CHROMIUM_ARGS],
    });
    // What the pages said, once each with a count (SwiftShader repeats its driver messages).
    const said = new Map<string, number>();
    const say = (text: string) => said.set(text, (said.get(text) ?? 0) + 1);
    try {
      const viewport = { width: 1280, height: 720 };
      const canvas = { width: 160, height: 120, deviceScaleFactor: 1 };
      const page = await browser.newPage({
        viewport,
        deviceScaleFactor: canvas.deviceScaleFactor,
      });
      let contextWarnings = 0;
      let counting = false;
      page.on('pageerror', (e) => say(String(e)));
      page.on('console', (m) => {
        if (m.text().includes(TOO_MANY_CONTEXTS)) {
          if (counting) contextWarnings++;
        } else if (m.type() === 'error' || m.type() === 'warning') say(m.text());
      });
      const pageOptions: ElementPageOptions = {
        src,
        width: canvas.width,
        height: canvas.height,
        counts: [...counts],
        warmupFrames,
        frames,
        loadTimeoutMs: 60_000,
      };
      const open = async () => {
        await page.goto(`${served.base}/bench/element.html`);
        await page.waitForFunction(() => 'md3Bench' in window);
      };
      const release = () =>
        page.evaluate(() =>
          (window as unknown as { md3Bench: ElementBenchPage }).md3Bench.release(),
        );
      const sharedRounds: SharedPageResult[] = [];
      const independentRounds: IndependentPageResult[] = [];
      for (let r = 0; r < Math.max(1, rounds); r++) {
        for (const way of r % 2 === 0 ? WAYS : [...WAYS].reverse()) {
          await open();
          if (way === 'shared') {
            sharedRounds.push(
              await page.evaluate(
                (o) => (window as unknown as { md3Bench: ElementBenchPage }).md3Bench.runShared(o),
                pageOptions,
              ),
            );
          } else {
            counting = true;
            independentRounds.push(
              await page.evaluate(
                (o) =>
                  (window as unknown as { md3Bench: ElementBenchPage }).md3Bench.runIndependent(o),
                pageOptions,
              ),
            );
            counting = false;
          }
          await release();
        }
      }
      const shared = { ...sharedRounds[0], counts: pooled(sharedRounds.map((r) => r.counts)) };
      const independent = {
        ...independentRounds[0],
        counts: pooled(independentRounds.map((r) => r.counts)),
      };
      for (const e of shared.errors) say(`md3-viewer error event: ${e}`);
      const ratio = (f: (s: FrameStats) => number) =>
        Object.fromEntries(
          counts.map((n) => [String(n), round(f(independent.counts[n]) / f(shared.counts[n]), 3)]),
        );
      const ratios = {
        independentOverShared: ratio((s) => s.medianMs),
        perDrawnView: ratio((s) => s.medianMs / s.drawnPerFrame),
      };
      return {
        src,
        browser: `chromium ${browser.version()}`,
        webgl: shared.webgl,
        crossOriginIsolated: shared.crossOriginIsolated && independent.crossOriginIsolated,
        viewport,
        canvas,
        warmupFrames,
        frames,
        rounds: Math.max(1, rounds),
        roundsMs: {
          shared: sharedRounds.map((r) => medians(r.counts)),
          independent: independentRounds.map((r) => medians(r.counts)),
        },
        shared: shared.counts,
        independent: independent.counts,
        contextWarnings,
        loadMs: { shared: shared.loadMs, independent: independent.loadMs },
        ratios,
        targets: ELEMENT_TARGETS,
        ...(module === undefined ? {} : { module }),
        totalSeconds: Math.round((performance.now() - started) / 100) / 10,
      };
    } finally {
      if (said.size > 0) {
        const lines = [...said].map(([text, n]) => (n > 1 ? `${text} (x${n})` : text));
        process.stderr.write(`bench: element pages said:\n${lines.join('\n')}\n`);
      }
      await browser.close();
    }
  } finally {
    await served.close();
  }
}
