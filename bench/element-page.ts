/**
 * The element benchmark's page (bench/element.html, built and served by bench/element.ts).
 *
 * The same animated player (the bundled toonbot, cel + back-face outline, default settings) in
 * N small views, drawn two ways, each in its own fresh page:
 *  - `runShared`: N `<md3-viewer>` elements, which one WebGL context draws (SharedRenderer:
 *    each view rendered into a corner of its canvas, then copied to the element's 2D canvas);
 *  - `runIndependent`: N `<canvas>`, each with its own WebGLRenderer (one context each) and its
 *    own Stage, as a page would do with plain three.js.
 * Frames are run synchronously in one task, so that the element's requestAnimationFrame loop
 * cannot draw in between.
 */
import { WebGLRenderer } from 'three';
import { settingsFromAttributes } from '../src/element/attributes.js';
import { MD3ViewerElement } from '../src/element/define.js';
import { existingSharedRenderer, sharedRenderer } from '../src/element/shared-renderer.js';
import { loadFromURL } from '../src/view/remote.js';
import { Stage } from '../src/view/stage.js';
import type {
  ElementBenchPage,
  ElementPageOptions,
  FrameSplit,
  FrameStats,
  IndependentPageResult,
  IndependentStats,
  SharedPageResult,
  SharedStats,
  WebGLInfo,
} from './element-types.js';
import { round, summarize } from './stats.js';

/** Animation time advanced per frame: 60 frames a second. */
const STEP_MS = 1000 / 60;

function frameStats(samples: number[], drawn: number): FrameStats {
  const { median, min, max } = summarize(samples, 3);
  return {
    medianMs: median,
    minMs: min,
    maxMs: max,
    drawnPerFrame: round(drawn / samples.length, 3),
  };
}

function nextFrame(): Promise<void> {
  return new Promise((resolve) => requestAnimationFrame(() => resolve()));
}

/** Rejects after `ms` with `what()` in the message. */
function withTimeout<T>(promise: Promise<T>, ms: number, what: () => string): Promise<T> {
  let timer = 0;
  const timeout = new Promise<never>((_, reject) => {
    timer = window.setTimeout(() => reject(new Error(`bench: ${what()} after ${ms} ms`)), ms);
  });
  return Promise.race([promise, timeout]).finally(() => window.clearTimeout(timer));
}

function webglInfo(gl: WebGL2RenderingContext | WebGLRenderingContext): WebGLInfo {
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  return {
    renderer: debug ? String(gl.getParameter(debug.UNMASKED_RENDERER_WEBGL)) : 'unknown',
    version: String(gl.getParameter(gl.VERSION)),
  };
}

function container(o: ElementPageOptions): HTMLElement {
  const views = document.getElementById('views');
  if (!views) throw new Error('bench: no #views in the page');
  views.style.gridTemplateColumns = `repeat(auto-fill, ${o.width}px)`;
  views.style.gridAutoRows = `${o.height}px`;
  return views;
}

/** Throws unless every view lies wholly inside the viewport (else some would not be drawn). */
function checkInViewport(views: readonly Element[]): void {
  for (const [i, v] of views.entries()) {
    const r = v.getBoundingClientRect();
    if (r.left < 0 || r.top < 0 || r.right > innerWidth || r.bottom > innerHeight) {
      throw new Error(
        `bench: view ${i} at ${r.left},${r.top}-${r.right},${r.bottom} is not inside the ${innerWidth}x${innerHeight} viewport`,
      );
    }
  }
}

function checkCounts(counts: readonly number[]): void {
  for (const [i, n] of counts.entries()) {
    if (!Number.isInteger(n) || n < 1 || (i > 0 && n <= counts[i - 1])) {
      throw new RangeError(`bench: counts must be ascending whole numbers ≥ 1, not ${counts}`);
    }
  }
}

// ---- shared: <md3-viewer> elements ------------------------------------------------------------

const elements: MD3ViewerElement[] = [];

function totalDrawn(): number {
  let n = 0;
  for (const e of elements) n += e.framesDrawn;
  return n;
}

/** The shared renderer's counters now. */
function counters(): { drawn: number; direct: number; copied: number } {
  const { direct, copied } = sharedRenderer().stats;
  return { drawn: totalDrawn(), direct, copied };
}

/**
 * Runs one shared frame and waits for it: a 1-pixel read of the last copied canvas (the copies
 * are drawn in order) and, when a view was drawn direct, of the WebGL context.
 */
function sharedFrame(t: number, gl: WebGL2RenderingContext, last: CanvasRenderingContext2D): void {
  const stats = sharedRenderer().stats;
  const { direct, copied } = stats;
  sharedRenderer().renderFrame(t);
  if (stats.copied > copied) last.getImageData(0, 0, 1, 1);
  if (stats.direct > direct) gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, PIXEL);
}

const PIXEL = new Uint8Array(4);

/** Times `frames` frames of the shared renderer (after `warmup` untimed ones). */
function timeShared(warmup: number, frames: number): Omit<SharedStats, 'split' | 'still'> {
  const gl = MD3ViewerElement.renderer.getContext() as WebGL2RenderingContext;
  const last = elements[elements.length - 1].canvas.getContext('2d');
  if (!last) throw new Error('bench: no 2D context on the last element');
  const samples: number[] = [];
  const sum = { drawn: 0, direct: 0, copied: 0 };
  let t = performance.now();
  for (let f = 0; f < warmup + frames; f++) {
    const before = counters();
    const start = performance.now();
    sharedFrame(t, gl, last);
    const ms = performance.now() - start;
    t += STEP_MS;
    if (f >= warmup) {
      samples.push(ms);
      const after = counters();
      sum.drawn += after.drawn - before.drawn;
      sum.direct += after.direct - before.direct;
      sum.copied += after.copied - before.copied;
    }
  }
  return {
    ...frameStats(samples, sum.drawn),
    directPerFrame: round(sum.direct / frames, 3),
    copiedPerFrame: round(sum.copied / frames, 3),
  };
}

/**
 * Times `frames` frames with the renderer's probe waiting after each view's drawing and copy,
 * to split each drawn view's time into drawing, copying and the rest (see {@link FrameSplit}).
 */
function splitShared(frames: number): FrameSplit {
  const shared = sharedRenderer();
  const gl = MD3ViewerElement.renderer.getContext() as WebGL2RenderingContext;
  const render: number[] = [];
  const copy: number[] = [];
  const overhead: number[] = [];
  const total: number[] = [];
  let mark = 0;
  let frameRender = 0;
  let frameCopy = 0;
  shared.probe = (phase, view) => {
    if (phase === 'prepared') mark = performance.now();
    else if (phase === 'drawn') {
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, PIXEL);
      const now = performance.now();
      frameRender += now - mark;
      mark = now;
    } else if (phase === 'copied') {
      view.canvas.getContext('2d')?.getImageData(0, 0, 1, 1);
      // Views are drawn, then copied, one after another: each segment from the last event.
      const now = performance.now();
      frameCopy += now - mark;
      mark = now;
    }
  };
  try {
    let t = performance.now();
    for (let f = 0; f < frames; f++) {
      frameRender = 0;
      frameCopy = 0;
      const before = totalDrawn();
      const start = performance.now();
      shared.renderFrame(t);
      const ms = performance.now() - start;
      t += STEP_MS;
      const drawn = totalDrawn() - before;
      if (drawn === 0) continue;
      total.push(ms);
      render.push(frameRender / drawn);
      copy.push(frameCopy / drawn);
      overhead.push((ms - frameRender - frameCopy) / drawn);
    }
  } finally {
    shared.probe = undefined;
  }
  if (total.length === 0) throw new Error('bench: no view was drawn in the split frames');
  const m = (v: number[]) => summarize(v, 3).median;
  return { renderMs: m(render), copyMs: m(copy), overheadMs: m(overhead), frameMs: m(total) };
}

/**
 * Times `frames` frames with every view paused (after a few to let the camera's damping settle):
 * what a page of views that do not move costs per frame.
 */
function timeStill(frames: number): SharedStats['still'] {
  for (const e of elements) e.setAttribute('paused', '');
  const shared = sharedRenderer();
  try {
    let t = performance.now();
    // Pausing redraws each view once; the damping of its controls settles within a few frames.
    for (let f = 0; f < 60; f++, t += STEP_MS) shared.renderFrame(t);
    const samples: number[] = [];
    let drawn = 0;
    for (let f = 0; f < frames; f++, t += STEP_MS) {
      const before = totalDrawn();
      const start = performance.now();
      shared.renderFrame(t);
      samples.push(performance.now() - start);
      drawn += totalDrawn() - before;
    }
    return { medianMs: summarize(samples, 3).median, drawnPerFrame: round(drawn / frames, 3) };
  } finally {
    for (const e of elements) e.removeAttribute('paused');
  }
}

async function runShared(o: ElementPageOptions): Promise<SharedPageResult> {
  checkCounts(o.counts);
  const views = container(o);
  const errors: string[] = [];
  const counts: Record<string, SharedStats> = {};
  const loadMs: Record<string, number> = {};
  for (const count of o.counts) {
    const started = performance.now();
    const loads: Promise<void>[] = [];
    let loaded = 0;
    while (elements.length < count) {
      const element = document.createElement('md3-viewer');
      element.style.width = `${o.width}px`;
      element.style.height = `${o.height}px`;
      element.style.display = 'block';
      loads.push(
        new Promise<void>((resolve, reject) => {
          element.addEventListener('load', () => {
            loaded++;
            resolve();
          });
          element.addEventListener('error', (e) => {
            const message = `${e.detail.code}: ${e.detail.message}`;
            errors.push(message);
            reject(new Error(`bench: an element failed: ${message}`));
          });
        }),
      );
      element.setAttribute('src', o.src);
      views.append(element);
      elements.push(element);
    }
    const fresh = loads.length;
    await withTimeout(Promise.all(loads), o.loadTimeoutMs, () => `${loaded}/${fresh} loaded`);
    loadMs[count] = round(performance.now() - started, 3);
    checkInViewport(elements);
    // The shared renderer draws the views its IntersectionObserver has seen on screen.
    const shared = sharedRenderer();
    await withTimeout(
      (async () => {
        while (!elements.every((e) => shared.isVisible(e))) await nextFrame();
      })(),
      o.loadTimeoutMs,
      () => `${elements.filter((e) => shared.isVisible(e)).length}/${count} visible`,
    );
    counts[count] = {
      ...timeShared(o.warmupFrames, o.frames),
      split: splitShared(o.frames),
      still: timeStill(o.frames),
    };
  }
  return {
    crossOriginIsolated: window.crossOriginIsolated,
    webgl: webglInfo(MD3ViewerElement.renderer.getContext()),
    counts,
    loadMs,
    errors,
  };
}

// ---- independent: a WebGLRenderer per canvas --------------------------------------------------

interface View {
  canvas: HTMLCanvasElement;
  renderer: WebGLRenderer;
  gl: WebGL2RenderingContext | WebGLRenderingContext;
  stage: Stage;
}

const independent: View[] = [];
let lostEvents = 0;
let restoredEvents = 0;
let released = false;

function timeIndependent(warmup: number, frames: number): Omit<IndependentStats, 'contextsLost'> {
  const live = independent.filter((v) => !v.gl.isContextLost());
  const pixel = new Uint8Array(4);
  const samples: number[] = [];
  let drawn = 0;
  let t = performance.now();
  for (let f = 0; f < warmup + frames; f++) {
    let n = 0;
    const start = performance.now();
    for (const v of live) {
      // A context lost during the run (none should be, past the ones lost at creation).
      if (v.gl.isContextLost()) continue;
      v.stage.update(t);
      v.renderer.render(v.stage.scene, v.stage.camera);
      n++;
    }
    // Waits for every context's frame.
    for (const v of live) {
      if (!v.gl.isContextLost()) v.gl.readPixels(0, 0, 1, 1, v.gl.RGBA, v.gl.UNSIGNED_BYTE, pixel);
    }
    const ms = performance.now() - start;
    t += STEP_MS;
    if (f >= warmup) {
      samples.push(ms);
      drawn += n;
    }
  }
  return { ...frameStats(samples, drawn), liveContexts: live.length };
}

async function runIndependent(o: ElementPageOptions): Promise<IndependentPageResult> {
  checkCounts(o.counts);
  const views = container(o);
  const counts: Record<string, IndependentStats> = {};
  const loadMs: Record<string, number> = {};
  let webgl: WebGLInfo | undefined;
  const ratio = window.devicePixelRatio || 1;
  for (const count of o.counts) {
    const started = performance.now();
    const loads: Promise<void>[] = [];
    let loaded = 0;
    while (independent.length < count) {
      const canvas = document.createElement('canvas');
      canvas.style.width = `${o.width}px`;
      canvas.style.height = `${o.height}px`;
      canvas.style.display = 'block';
      canvas.addEventListener('webglcontextlost', () => {
        if (!released) lostEvents++;
      });
      canvas.addEventListener('webglcontextrestored', () => {
        if (!released) restoredEvents++;
      });
      views.append(canvas);
      const renderer = new WebGLRenderer({ canvas, antialias: true, alpha: true });
      renderer.setPixelRatio(ratio);
      renderer.setSize(o.width, o.height, false);
      renderer.setClearColor(0x000000, 0);
      const params = settingsFromAttributes(() => null);
      const stage = new Stage(params);
      stage.camera.aspect = o.width / o.height;
      stage.camera.updateProjectionMatrix();
      const view: View = { canvas, renderer, gl: renderer.getContext(), stage };
      webgl ??= webglInfo(view.gl);
      independent.push(view);
      loads.push(
        (async () => {
          const { source } = await loadFromURL(o.src, { skin: params.skin });
          await stage.show(source);
          loaded++;
        })(),
      );
    }
    const fresh = loads.length;
    await withTimeout(Promise.all(loads), o.loadTimeoutMs, () => `${loaded}/${fresh} loaded`);
    loadMs[count] = round(performance.now() - started, 3);
    checkInViewport(independent.map((v) => v.canvas));
    // Context losses from making too many are reported in a task of their own: let them land.
    await nextFrame();
    await nextFrame();
    counts[count] = { ...timeIndependent(o.warmupFrames, o.frames), contextsLost: lostEvents };
    if (restoredEvents > 0) {
      console.warn(`bench: ${restoredEvents} WebGL contexts were restored after being lost`);
    }
  }
  return {
    crossOriginIsolated: window.crossOriginIsolated,
    webgl: webgl ?? { renderer: 'unknown', version: 'unknown' },
    counts,
    loadMs,
  };
}

/** Loses every context this page made, so that the next page starts with none held. */
function release(): number {
  released = true;
  let n = 0;
  for (const v of independent) {
    v.stage.dispose();
    v.renderer.dispose();
    // A lost context has no extensions (three.js would warn that it has no WEBGL_lose_context).
    if (v.gl.isContextLost()) continue;
    n++;
    v.renderer.forceContextLoss();
  }
  independent.length = 0;
  const shared = existingSharedRenderer();
  if (shared) {
    for (const e of elements) e.remove();
    elements.length = 0;
    shared.renderer.dispose();
    if (!shared.contextLost) {
      n++;
      shared.renderer.forceContextLoss();
    }
  }
  return n;
}

const page: ElementBenchPage = { runShared, runIndependent, release };

(window as unknown as { md3Bench: ElementBenchPage }).md3Bench = page;
