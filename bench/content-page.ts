/**
 * The content benchmark's page (bench/content.html, built and served by bench/content.ts).
 *
 * From a pk3's bytes in memory to the first finished frame of an assembled, textured player, two
 * ways, alternating, on one renderer:
 *  - `lazy` (this project): VirtualFS.addPK3 reads the central directory only, and loadPlayer
 *    inflates just the player's files and the shader scripts;
 *  - `inflateAll` (what common viewers do): fflate's unzipSync inflates the whole archive, then
 *    VirtualFS.addFiles mounts the files and loadPlayer reads them from memory.
 */
import { unzipSync } from 'fflate';
import { Box3, PerspectiveCamera, Scene, Vector3, WebGLRenderer } from 'three';
import { VirtualFS } from '../src/formats/vfs.js';
import { ContentCache } from '../src/three/content.js';
import { loadPlayer, type MD3Player } from '../src/three/player.js';
import type {
  ContentBenchPage,
  ContentPageOptions,
  ContentPageResult,
  WayTiming,
} from './content-types.js';
import { round, summarize } from './stats.js';

type Way = 'lazy' | 'inflateAll';

const CLEAR = 0x808080;

function frame(): Promise<void> {
  return new Promise((resolve) => requestAnimationFrame(() => resolve()));
}

/** Aims the camera at the object's bounds, 80% of the canvas height, a little from the side. */
function frameCamera(camera: PerspectiveCamera, box: Box3): void {
  const center = box.getCenter(new Vector3());
  const size = box.getSize(new Vector3());
  const half = (Math.max(size.y, size.x / camera.aspect) / 2) * 1.25;
  const distance = half / Math.tan((camera.fov * Math.PI) / 360) + size.z / 2;
  camera.near = distance / 100;
  camera.far = distance * 10;
  camera.updateProjectionMatrix();
  camera.position.set(center.x + distance * 0.35, center.y, center.z + distance);
  camera.lookAt(center);
  camera.updateMatrixWorld();
}

/** What one repetition measured. */
interface Sample {
  mount: number;
  loadPlayer: number;
  firstFrame: number;
  total: number;
  /** JS heap in use after gc(), before the clock started (MB). */
  heapMB: number;
  covered: number;
  inflated: { entries: number; bytes: number };
  drawCalls: number;
  triangles: number;
  /** three.js programs in use with the player drawn. */
  programs: number;
  player: { surfaces: number; texturedSurfaces: number; diagnostics: string[] };
}

function describe(player: MD3Player): Sample['player'] {
  const surfaces = [player.lower, player.upper, player.head].flatMap((m) => m.surfaces);
  return {
    surfaces: surfaces.length,
    texturedSurfaces: surfaces.filter((s) => s.look?.map).length,
    diagnostics: player.diagnostics.map((d) => `${d.code}: ${d.message}`),
  };
}

/** Chromium's JS heap in use, exact with --enable-precise-memory-info; NaN elsewhere. */
function usedHeapMB(): number {
  const memory = (performance as { memory?: { usedJSHeapSize: number } }).memory;
  return memory ? Math.round(memory.usedJSHeapSize / 1e4) / 100 : Number.NaN;
}

const page: ContentBenchPage = {
  async run(options: ContentPageOptions): Promise<ContentPageResult> {
    const canvas = document.querySelector<HTMLCanvasElement>('#view')!;
    // Fetched before any clock starts: both ways begin from the same bytes in memory.
    const buffer = await (await fetch(options.pk3Url)).arrayBuffer();

    const renderer = new WebGLRenderer({ canvas, antialias: options.antialias });
    renderer.setPixelRatio(1);
    renderer.setSize(options.width, options.height);
    renderer.setClearColor(CLEAR);
    const gl = renderer.getContext() as WebGL2RenderingContext;
    const pixel = new Uint8Array(4);
    const finish = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    const all = new Uint8Array(options.width * options.height * 4);
    const debug = gl.getExtension('WEBGL_debug_renderer_info');
    const camera = new PerspectiveCamera(40, options.width / options.height, 1, 1000);
    // Chromium started with --js-flags=--expose-gc: the previous repetition's garbage (a whole
    // inflated archive, for inflateAll) is collected before the clock starts, not inside it.
    // One gc() left its ~135 MB of array buffers counted until a second one after a pause
    // (usedJSHeapSize 240 MB, then 88 MB, as after a lazy repetition).
    const gc = (globalThis as { gc?: () => void }).gc;
    const settle = async (): Promise<void> => {
      gc?.();
      await new Promise((resolve) => setTimeout(resolve, 250));
      gc?.();
      await frame();
    };
    let entries = 0;

    /** Pixels not of the clear colour in the frame just drawn (same task: still the drawing buffer). */
    const covered = (): number => {
      gl.readPixels(0, 0, options.width, options.height, gl.RGBA, gl.UNSIGNED_BYTE, all);
      let n = 0;
      for (let i = 0; i < all.length; i += 4) {
        if (all[i] !== 0x80 || all[i + 1] !== 0x80 || all[i + 2] !== 0x80) n++;
      }
      return n;
    };

    // bench/content.ts's CPU profiler, started and stopped outside the clock's window.
    const profiler = (window as unknown as { md3BenchProfile?: (what: string) => Promise<void> })
      .md3BenchProfile;
    const once = async (way: Way, profiled = false): Promise<Sample> => {
      await settle();
      if (profiled) await profiler?.('start');
      const heapMB = usedHeapMB();
      const t0 = performance.now();
      const bytes = new Uint8Array(buffer);
      const vfs = new VirtualFS();
      let unzipped: { entries: number; bytes: number } | undefined;
      if (way === 'lazy') {
        vfs.addPK3(bytes, options.label);
      } else {
        const files = unzipSync(bytes);
        const list = Object.entries(files)
          .filter(([path]) => !path.endsWith('/'))
          .map(([path, data]) => ({ path, bytes: data }));
        await vfs.addFiles(list, options.label);
        unzipped = { entries: list.length, bytes: list.reduce((n, f) => n + f.bytes.length, 0) };
      }
      const t1 = performance.now();
      const content = new ContentCache(vfs);
      const player = await loadPlayer(content, options.player);
      const t2 = performance.now();
      const scene = new Scene();
      scene.add(player);
      player.update(0);
      player.updateMatrixWorld(true);
      frameCamera(camera, new Box3().setFromObject(player));
      renderer.render(scene, camera);
      finish();
      const t3 = performance.now();
      if (profiled) await profiler?.('stop');
      const sample: Sample = {
        mount: t1 - t0,
        loadPlayer: t2 - t1,
        firstFrame: t3 - t2,
        total: t3 - t0,
        heapMB,
        covered: covered(),
        inflated: unzipped ?? { entries: vfs.stats.inflated, bytes: vfs.stats.bytesInflated },
        drawCalls: renderer.info.render.calls,
        triangles: renderer.info.render.triangles,
        programs: renderer.info.programs?.length ?? 0,
        player: describe(player),
      };
      if (way === 'lazy') entries = vfs.list().length;
      scene.remove(player);
      player.dispose();
      await content.dispose();
      return sample;
    };

    const ways: Way[] = options.ways ?? ['lazy', 'inflateAll'];
    for (let i = 0; i < options.warmup; i++) for (const way of ways) await once(way);
    const samples = new Map<Way, Sample[]>(ways.map((w) => [w, []]));
    // Alternating order (AB, BA, …), so that drift of the machine falls on both ways.
    for (let r = 0; r < options.repetitions; r++) {
      for (const way of r % 2 === 0 ? ways : [...ways].reverse()) {
        samples.get(way)!.push(await once(way));
      }
    }

    // Apart from the timed ones: the profiler slows what it samples.
    const profiled: Sample[] = [];
    for (let r = 0; r < (options.profiled ?? 0); r++) profiled.push(await once('lazy', true));

    const timing = (list: Sample[]): WayTiming => {
      const ms = (of: (s: Sample) => number) => summarize(list.map(of), 3);
      return {
        ms: ms((s) => s.total),
        samples: list.map((s) => round(s.total, 3)),
        heapMB: list.map((s) => s.heapMB),
        phasesMs: {
          mount: ms((s) => s.mount),
          loadPlayer: ms((s) => s.loadPlayer),
          firstFrame: ms((s) => s.firstFrame),
        },
        // The least over the repetitions: every one of them drew at least this much.
        coveredPixels: Math.min(...list.map((s) => s.covered)),
        inflated: list[list.length - 1].inflated,
      };
    };
    const lazy = samples.get('lazy')!;
    const last = lazy[lazy.length - 1];
    return {
      crossOriginIsolated: window.crossOriginIsolated,
      gcBetweenRepetitions: gc !== undefined,
      webgl: {
        renderer: debug ? String(gl.getParameter(debug.UNMASKED_RENDERER_WEBGL)) : 'unknown',
        version: String(gl.getParameter(gl.VERSION)),
      },
      pk3: { bytes: buffer.byteLength, entries },
      programs: last.programs,
      profiled: profiled.map((s) => ({
        total: s.total,
        loadPlayer: s.loadPlayer,
        firstFrame: s.firstFrame,
      })),
      loaded: { ...last.player, drawCalls: last.drawCalls, triangles: last.triangles },
      ways: {
        lazy: timing(lazy),
        inflateAll: ways.includes('inflateAll') ? timing(samples.get('inflateAll')!) : undefined,
      },
    };
  },
};

(window as unknown as { md3Bench: ContentBenchPage }).md3Bench = page;
