/**
 * Render benchmark: MD3Object (cel + back-face outline, frames in a texture) against three.js's
 * own way (morph targets, MeshToonMaterial, OutlineEffect) and against the static-mesh floor
 * (the same meshes at frame 0 with no morph targets), and sketch mode's CPU subdivision
 * against its per-pixel buckets; same page, same canvas, same model, in headless Chromium on
 * SwiftShader (a CPU rasteriser: its times are CPU times).
 *
 * bench/render.html is built with Vite into a temporary folder and served by Vite's preview
 * server, which also serves the model's bytes from the OpenArena pack at /bench-model.md3.
 */

import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../src/cli/chromium.js';
import { PK3Archive } from '../src/formats/pk3.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../tests/utils/openarena.js';
import { serveBenchPage } from './bench-page.js';
import type { RenderBenchPage, RenderPageOptions, RenderPageResult } from './render-types.js';
import { round } from './stats.js';

export interface RenderBenchOptions {
  model?: string;
  warmupFrames?: number;
  frames?: number;
}

export const RENDER_BENCH_DEFAULTS = Object.freeze({
  model: 'models/players/sergei/upper.md3',
  warmupFrames: 10,
  frames: 60,
});

/**
 * `jsGrowth`: MD3Object's JS ms per frame with every frame over a 1-frame copy, at most this
 * (1 = no growth; the slack is timer noise). `bytesPerFileByte`: MD3Object's GPU bytes over the
 * file's. `ratioToFloor`: MD3Object's animated cel + outline wall ms over the static-mesh floor's
 * (three.js MeshToonMaterial + OutlineEffect on frame 0, no morph targets), at most this
 * (issue 19).
 */
export const RENDER_TARGETS = Object.freeze({
  jsGrowth: 1.25,
  bytesPerFileByte: 2,
  ratioToFloor: 1.3,
});

/** The modes whose samples the JSON keeps. */
const SAMPLED = ['md3Object', 'morphOutlineEffect', 'floor', 'sketchCPU', 'sketchGPU'];

/** One way's passes, from its modes: wall ms medians, draw calls and triangles. */
export interface PassSplit {
  /** Both passes, as drawn. */
  both: { wallMs: number; drawCalls: number; triangles: number };
  /** The surface pass alone (no outline). */
  surface: { wallMs: number; drawCalls: number; triangles: number };
  /** The outline pass alone (no surface drawn before it: nothing hides its fragments). */
  outline: { wallMs: number; drawCalls: number; triangles: number };
  /** Both passes' wall ms less the surface pass's: what the outline adds. */
  outlineAddsMs: number;
}

type Timing = Omit<RenderPageResult['modes'][string], 'samples'> & {
  samples?: RenderPageResult['modes'][string]['samples'];
};

export interface RenderBenchResult {
  source: string;
  model: string;
  browser: string;
  webgl: RenderPageResult['webgl'];
  canvas: { width: number; height: number; deviceScaleFactor: number; antialias: boolean };
  crossOriginIsolated: boolean;
  warmupFrames: number;
  frames: number;
  rounds: number;
  stepFramesPerRender: number;
  modelInfo: RenderPageResult['model'];
  modes: Record<string, Timing>;
  gpuBytes: RenderPageResult['gpuBytes'];
  /** GPU bytes over the MD3 file's bytes. */
  perFileByte: {
    md3Object: number;
    morph: number;
    morphAsUploaded: number;
  };
  /** (b) morph targets + OutlineEffect over (a) MD3Object. */
  ratios: {
    wallMs: number;
    jsMs: number;
    gpuBytes: number;
    gpuBytesAsUploaded: number;
    wallMs1Frame: number;
    jsMs1Frame: number;
  };
  /**
   * The static-mesh floor: frame 0 of the model as plain three.js meshes, MeshToonMaterial +
   * OutlineEffect, same page and run. `floorMs`: its wall ms median; `ratioToFloor`:
   * MD3Object's (animated, cel + outline) over it.
   */
  floorMs: number;
  ratioToFloor: number;
  /** Each way split into its passes: MD3Object animated, and the floor. */
  split: { md3Object: PassSplit; floor: PassSplit };
  /** Sketch mode: the CPU subdivision (redone every frame) over the per-pixel buckets. */
  sketch: { cpuOverGpuWallMs: number; cpuOverGpuJsMs: number };
  /** JS ms per frame, full model over its 1-frame copy. */
  jsGrowth: { md3Object: number; morphOutlineEffect: number };
  targets: typeof RENDER_TARGETS;
  pass: { jsGrowth: boolean; bytesPerFileByte: boolean; ratioToFloor: boolean };
  totalSeconds: number;
}

export async function runRenderBenchmark(
  options: RenderBenchOptions = {},
): Promise<RenderBenchResult> {
  const started = performance.now();
  const { model, warmupFrames, frames } = { ...RENDER_BENCH_DEFAULTS, ...options };
  const archive = PK3Archive.open(readOpenArenaPk3());
  const modelBytes = archive.read(model);
  const served = await serveBenchPage('bench/render.html', { '/bench-model.md3': modelBytes });
  try {
    const { base } = served;
    const browser = await chromium.launch({
      executablePath: CHROMIUM_PATH,
      args: [...CHROMIUM_ARGS],
    });
    try {
      const canvas = { width: 1280, height: 720, deviceScaleFactor: 1, antialias: false };
      const page = await browser.newPage({
        viewport: { width: canvas.width, height: canvas.height },
        deviceScaleFactor: canvas.deviceScaleFactor,
      });
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(String(e)));
      page.on('console', (m) => {
        if (m.type() === 'error' || m.type() === 'warning') errors.push(m.text());
      });
      await page.goto(`${base}/bench/render.html`);
      await page.waitForFunction(() => 'md3Bench' in window);
      const pageOptions: RenderPageOptions = {
        modelUrl: '/bench-model.md3',
        width: canvas.width,
        height: canvas.height,
        antialias: canvas.antialias,
        warmupFrames,
        frames,
        rounds: 2,
        step: 0.37,
      };
      const result = await page.evaluate(
        (o) => (window as unknown as { md3Bench: RenderBenchPage }).md3Bench.run(o),
        pageOptions,
      );
      if (errors.length > 0) process.stderr.write(`bench: page said:\n${errors.join('\n')}\n`);
      const m = result.modes;
      const a = m.md3Object;
      const b = m.morphOutlineEffect;
      const g = result.gpuBytes;
      const fileBytes = result.model.fileBytes;
      const jsGrowthA = round(a.jsMs.median / m.md3Object1Frame.jsMs.median, 3);
      const perFile = round(g.md3Object.total / fileBytes, 3);
      const ratioToFloor = round(a.wallMs.median / m.floor.wallMs.median, 3);
      const pass = (name: string) => {
        const t = m[name];
        return { wallMs: t.wallMs.median, drawCalls: t.drawCalls, triangles: t.triangles };
      };
      const split = (both: string, surface: string, outline: string): PassSplit => ({
        both: pass(both),
        surface: pass(surface),
        outline: pass(outline),
        outlineAddsMs: round(m[both].wallMs.median - m[surface].wallMs.median, 3),
      });
      return {
        source: OPENARENA_PK3,
        model,
        browser: `chromium ${browser.version()}`,
        webgl: result.webgl,
        canvas,
        crossOriginIsolated: result.crossOriginIsolated,
        warmupFrames,
        frames,
        rounds: pageOptions.rounds,
        stepFramesPerRender: pageOptions.step,
        modelInfo: result.model,
        modes: Object.fromEntries(
          Object.entries(m).map(([k, v]) => [
            k,
            SAMPLED.includes(k) ? v : { ...v, samples: undefined },
          ]),
        ),
        gpuBytes: g,
        perFileByte: {
          md3Object: perFile,
          morph: round(g.morph.total / fileBytes, 3),
          morphAsUploaded: round(g.morphAsUploaded.total / fileBytes, 3),
        },
        ratios: {
          wallMs: round(b.wallMs.median / a.wallMs.median, 3),
          jsMs: round(b.jsMs.median / a.jsMs.median, 3),
          gpuBytes: round(g.morph.total / g.md3Object.total, 3),
          gpuBytesAsUploaded: round(g.morphAsUploaded.total / g.md3Object.total, 3),
          wallMs1Frame: round(
            m.morphOutlineEffect1Frame.wallMs.median / m.md3Object1Frame.wallMs.median,
            3,
          ),
          jsMs1Frame: round(
            m.morphOutlineEffect1Frame.jsMs.median / m.md3Object1Frame.jsMs.median,
            3,
          ),
        },
        floorMs: m.floor.wallMs.median,
        ratioToFloor,
        split: {
          md3Object: split('md3Object', 'md3ObjectNoOutline', 'md3ObjectOutlineOnly'),
          floor: split('floor', 'floorNoOutline', 'floorOutlineOnly'),
        },
        sketch: {
          cpuOverGpuWallMs: round(m.sketchCPU.wallMs.median / m.sketchGPU.wallMs.median, 3),
          cpuOverGpuJsMs: round(m.sketchCPU.jsMs.median / m.sketchGPU.jsMs.median, 3),
        },
        jsGrowth: {
          md3Object: jsGrowthA,
          morphOutlineEffect: round(b.jsMs.median / m.morphOutlineEffect1Frame.jsMs.median, 3),
        },
        targets: RENDER_TARGETS,
        pass: {
          jsGrowth: jsGrowthA <= RENDER_TARGETS.jsGrowth,
          bytesPerFileByte: perFile <= RENDER_TARGETS.bytesPerFileByte,
          ratioToFloor: ratioToFloor <= RENDER_TARGETS.ratioToFloor,
        },
        totalSeconds: Math.round((performance.now() - started) / 100) / 10,
      };
    } finally {
      await browser.close();
    }
  } finally {
    await served.close();
  }
}
