/**
 * Scale benchmark (issue 19, item 6): load time and frame time for synthetic MD3s of about 1k,
 * 10k, 100k and 250k triangles (the format allows 32 surfaces x 8,192), in headless Chromium on
 * SwiftShader, 640x480; with the curve of each figure against the triangles. The GPU modes' JS ms
 * per frame (what the page's CPU spends issuing a frame) must not grow with the triangles:
 * `jsGrowth` is the largest model's over the smallest's, per mode. Every size has 32 surfaces (32
 * draw calls a pass), so that only the triangles change.
 *
 * bench/scale.html is built with Vite and served with the models (bench/synthetic-md3.ts).
 */
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../src/cli/chromium.js';
import { serveBenchPage } from './bench-page.js';
import type { ScaleBenchPage, ScalePageOptions, ScaleSizeResult } from './scale-types.js';
import { round } from './stats.js';
import { syntheticMD3 } from './synthetic-md3.js';

export interface ScaleBenchOptions {
  /** Triangle counts, ascending (default 1k, 10k, 100k, 250k). */
  sizes?: number[];
  warmupFrames?: number;
  frames?: number;
  loads?: number;
  surfaces?: number;
}

export const SCALE_BENCH_DEFAULTS = Object.freeze({
  sizes: Object.freeze([1_000, 10_000, 100_000, 250_000]),
  /**
   * Surfaces of every size: the same draw calls at each, so that what grows is the triangles
   * alone (the 250k model needs all 32 the format allows).
   */
  surfaces: 32,
  warmupFrames: 5,
  frames: 20,
  loads: 3,
});

/**
 * `jsGrowth`: a GPU mode's JS ms per frame on the largest model over the smallest, at most this
 * (no per-frame CPU cost that grows with the triangles; the slack is timer noise).
 */
export const SCALE_TARGETS = Object.freeze({ jsGrowth: 1.5 });

export interface ScaleBenchResult {
  browser: string;
  webgl: { renderer: string; version: string };
  canvas: { width: number; height: number };
  warmupFrames: number;
  frames: number;
  loads: number;
  surfaces: number;
  sizes: ScaleSizeResult[];
  /** Per figure, ms per 1,000 triangles between the smallest and the largest model (the slope). */
  slopeMsPerKTriangles: Record<string, number>;
  /** Per GPU mode, JS ms per frame on the largest model over the smallest. */
  jsGrowth: Record<string, number>;
  targets: typeof SCALE_TARGETS;
  pass: { jsGrowth: boolean };
  totalSeconds: number;
}

export async function runScaleBenchmark(
  options: ScaleBenchOptions = {},
): Promise<ScaleBenchResult> {
  const started = performance.now();
  const { sizes, warmupFrames, frames, loads, surfaces } = { ...SCALE_BENCH_DEFAULTS, ...options };
  const files: Record<string, Uint8Array> = {};
  const models = sizes.map((triangles) => {
    const url = `/synthetic-${triangles}.md3`;
    files[url] = syntheticMD3(triangles, 10, surfaces);
    return { triangles, url };
  });
  const served = await serveBenchPage('bench/scale.html', files);
  try {
    const browser = await chromium.launch({
      executablePath: CHROMIUM_PATH,
      args: [...CHROMIUM_ARGS],
    });
    try {
      const canvas = { width: 640, height: 480 };
      const page = await browser.newPage({ viewport: canvas, deviceScaleFactor: 1 });
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(String(e)));
      page.on('console', (m) => {
        if (m.type() === 'error' || m.type() === 'warning') errors.push(m.text());
      });
      await page.goto(`${served.base}/bench/scale.html`);
      await page.waitForFunction(() => 'md3Bench' in window);
      const pageOptions: ScalePageOptions = {
        models,
        ...canvas,
        warmupFrames,
        frames,
        loads,
        step: 0.37,
      };
      const result = await page.evaluate(
        (o) => (window as unknown as { md3Bench: ScaleBenchPage }).md3Bench.run(o),
        pageOptions,
      );
      if (errors.length > 0) process.stderr.write(`bench: page said:\n${errors.join('\n')}\n`);
      const small = result.sizes[0];
      const large = result.sizes[result.sizes.length - 1];
      const kTriangles = Math.max(1e-9, (large.triangles - small.triangles) / 1000);
      const slope = (a: number, b: number) => round((b - a) / kTriangles, 4);
      const slopeMsPerKTriangles: Record<string, number> = {
        parseMs: slope(small.parseMs.median, large.parseMs.median),
        buildMs: slope(small.buildMs.median, large.buildMs.median),
        firstFrameMs: slope(small.firstFrameMs.median, large.firstFrameMs.median),
        loadMs: slope(small.loadMs.median, large.loadMs.median),
      };
      const jsGrowth: Record<string, number> = {};
      for (const name of Object.keys(small.modes)) {
        slopeMsPerKTriangles[`${name}.wallMs`] = slope(
          small.modes[name].wallMs.median,
          large.modes[name].wallMs.median,
        );
        slopeMsPerKTriangles[`${name}.jsMs`] = slope(
          small.modes[name].jsMs.median,
          large.modes[name].jsMs.median,
        );
        jsGrowth[name] = round(large.modes[name].jsMs.median / small.modes[name].jsMs.median, 3);
      }
      return {
        browser: `chromium ${browser.version()}`,
        webgl: result.webgl,
        canvas,
        warmupFrames,
        frames,
        loads,
        surfaces,
        sizes: result.sizes,
        slopeMsPerKTriangles,
        jsGrowth,
        targets: SCALE_TARGETS,
        pass: { jsGrowth: Object.values(jsGrowth).every((g) => g <= SCALE_TARGETS.jsGrowth) },
        totalSeconds: Math.round((performance.now() - started) / 100) / 10,
      };
    } finally {
      await browser.close();
    }
  } finally {
    await served.close();
  }
}
