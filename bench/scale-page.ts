/**
 * The scale benchmark's page (bench/scale.html, built and served by bench/scale.ts): for each
 * synthetic MD3, the load (parse, MD3Object, first frame) and the frame time of the GPU modes
 * (cel, cel + outline, sketch's per-pixel buckets + outline), animated, in one canvas.
 */
import { PerspectiveCamera, Scene } from 'three';
import { parseMD3 } from '../src/formats/md3/read.js';
import type { MD3Model } from '../src/formats/md3/types.js';
import { MD3Object, type MD3ObjectOptions } from '../src/three/md3-object.js';
import type { RGB } from '../src/toon/ramp.js';
import { benchRenderer } from './gl-page.js';
import type {
  ScaleBenchPage,
  ScaleModeTiming,
  ScalePageOptions,
  ScalePageResult,
  ScaleSizeResult,
} from './scale-types.js';
import { summarize } from './stats.js';

const COLOR: RGB = [0.8, 0.55, 0.35];

/** The GPU modes: their per-frame CPU cost must not grow with the triangles. */
const MODES: Record<string, MD3ObjectOptions> = {
  cel: { outline: { mode: 'none' } },
  celOutline: {},
  sketchGPU: { style: 'sketch', sketch: { method: 'gpu', buckets: 4 } },
};

function frame(): Promise<void> {
  return new Promise((resolve) => requestAnimationFrame(() => resolve()));
}

const page: ScaleBenchPage = {
  async run(options: ScalePageOptions): Promise<ScalePageResult> {
    const canvas = document.querySelector<HTMLCanvasElement>('#view')!;
    const { renderer, finish, coveredPixels, webgl } = benchRenderer(canvas, {
      ...options,
      antialias: false,
    });
    // Every model is the same blob (radius about 26 units): one camera for all.
    const camera = new PerspectiveCamera(40, options.width / options.height, 1, 1000);
    camera.position.set(20, 15, 70);
    camera.lookAt(0, 0, 0);
    camera.updateMatrixWorld();

    const build = (model: MD3Model, mode: MD3ObjectOptions) => {
      const object = new MD3Object(model, { look: () => ({ color: COLOR }), ...mode });
      const scene = new Scene();
      scene.add(object);
      return { object, scene };
    };

    const fetched = new Map<string, Uint8Array>();
    for (const m of options.models) {
      fetched.set(m.url, new Uint8Array(await (await fetch(m.url)).arrayBuffer()));
    }
    // Compile every mode's programs once on the smallest model, so that no size pays for them.
    const smallest = parseMD3(fetched.get(options.models[0].url)!);
    for (const mode of Object.values(MODES)) {
      const { object, scene } = build(smallest, mode);
      renderer.render(scene, camera);
      finish();
      object.dispose();
    }

    const sizes: ScaleSizeResult[] = [];
    for (const m of options.models) {
      const bytes = fetched.get(m.url)!;
      const parse: number[] = [];
      const built: number[] = [];
      const first: number[] = [];
      const load: number[] = [];
      let model: MD3Model | undefined;
      for (let i = 0; i < options.loads; i++) {
        await frame();
        const t0 = performance.now();
        model = parseMD3(bytes);
        const t1 = performance.now();
        const { object, scene } = build(model, {});
        const t2 = performance.now();
        renderer.render(scene, camera);
        finish();
        const t3 = performance.now();
        object.dispose();
        parse.push(t1 - t0);
        built.push(t2 - t1);
        first.push(t3 - t2);
        load.push(t3 - t0);
      }
      const parsed = model ?? parseMD3(bytes);
      const modes: Record<string, ScaleModeTiming> = {};
      const span = Math.max(1, parsed.frames.length - 1);
      for (const [name, mode] of Object.entries(MODES)) {
        const { object, scene } = build(parsed, mode);
        const wall: number[] = [];
        const js: number[] = [];
        let value = 0;
        let drawCalls = 0;
        let triangles = 0;
        for (let i = 0; i < options.warmupFrames + options.frames; i++) {
          // Two frames: the last picture composited (SwiftShader's threads done with it) before
          // the clock starts. With one, the 250k model's JS time read 1.6-2.2x the 1k model's
          // while a CPU profile of the same frames found the same JS work in render (2.1 and 2.6
          // ms a frame): the main thread was waiting for a core, not working.
          await frame();
          await frame();
          const t0 = performance.now();
          object.frame = value;
          renderer.render(scene, camera);
          const t1 = performance.now();
          finish();
          const t2 = performance.now();
          value = (value + options.step) % span;
          if (i >= options.warmupFrames) {
            js.push(t1 - t0);
            wall.push(t2 - t0);
          }
          drawCalls = renderer.info.render.calls;
          triangles = renderer.info.render.triangles;
        }
        object.frame = 0;
        renderer.render(scene, camera);
        const covered = coveredPixels();
        object.dispose();
        modes[name] = {
          wallMs: summarize(wall, 3),
          jsMs: summarize(js, 3),
          drawCalls,
          triangles,
          coveredPixels: covered,
        };
      }
      sizes.push({
        triangles: parsed.surfaces.reduce((n, s) => n + s.indices.length / 3, 0),
        vertices: parsed.surfaces.reduce((n, s) => n + s.numVerts, 0),
        surfaces: parsed.surfaces.length,
        frames: parsed.frames.length,
        fileBytes: bytes.byteLength,
        parseMs: summarize(parse, 3),
        buildMs: summarize(built, 3),
        firstFrameMs: summarize(first, 3),
        loadMs: summarize(load, 3),
        modes,
      });
    }
    return {
      crossOriginIsolated: window.crossOriginIsolated,
      webgl,
      sizes,
    };
  },
};

(window as unknown as { md3Bench: ScaleBenchPage }).md3Bench = page;
