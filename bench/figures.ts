/**
 * The figures of the suite's table (bench/table.ts), read from each benchmark's result: the
 * figure, its same-run baseline, the ratio and the target (each benchmark's own `targets`); and
 * the checks that each benchmark measured something real (pictures drawn, outputs verified),
 * which a smoke run asserts without asserting any timing.
 */
import type { Figure } from './table.js';
import { ms, num, times } from './table.js';

/** What bench/run.ts collects: each benchmark's result, absent when not run. */
export interface SuiteResults {
  parse?: ReturnType<typeof import('./parse.js').runParseBenchmark>;
  parseBrowser?: Awaited<ReturnType<typeof import('./parse-browser.js').runParseBrowserBenchmark>>;
  subdivide?: Awaited<ReturnType<typeof import('./subdivide.js').runSubdivideBench>>;
  render?: Awaited<ReturnType<typeof import('./render.js').runRenderBenchmark>>;
  content?: Awaited<ReturnType<typeof import('./content.js').runContentBenchmark>>;
  element?: Awaited<ReturnType<typeof import('./element.js').runElementBenchmark>>;
  hostile?: ReturnType<typeof import('./hostile.js').runHostileBenchmark>;
  thumbnails?: ReturnType<typeof import('./thumbnails.js').runThumbnailsBenchmark>;
  scale?: Awaited<ReturnType<typeof import('./scale.js').runScaleBenchmark>>;
}

const mbps = (v: number) => `${num(v, 0)} MB/s`;

function parseFigures(name: string, r: NonNullable<SuiteResults['parse']>): Figure[] {
  const naive = r.readers.naive.medianMBps;
  return [
    {
      bench: name,
      figure: 'MD3 to GPU-ready (validated, int16 frames), all player files',
      value: mbps(r.readers.gpuReady.medianMBps),
      baseline: `naive reader ${mbps(naive)}`,
      ratio: times(r.readers.gpuReady.medianMBps / naive),
      target: `>= ${mbps(r.targets.lazyMBps)}`,
      met: r.readers.gpuReady.medianMBps >= r.targets.lazyMBps,
    },
    {
      bench: name,
      figure: 'eager float decode',
      value: mbps(r.readers.eager.medianMBps),
      baseline: `naive reader ${mbps(naive)}`,
      ratio: times(r.overNaive.eager),
      target: `>= ${times(r.targets.eagerOverNaive)} naive`,
      met: r.pass.eagerOverNaive,
    },
  ];
}

/** Every row of the table, in the suite's order. */
export function suiteFigures(results: SuiteResults): Figure[] {
  const out: Figure[] = [];
  if (results.parse) out.push(...parseFigures('parse (node)', results.parse));
  if (results.parseBrowser) out.push(...parseFigures('parse (Chromium)', results.parseBrowser));
  const s = results.subdivide;
  if (s) {
    for (const c of s.cases) {
      const bytes = c.allocations.subdivide.bytesPerUpdate;
      out.push({
        bench: 'subdivide',
        figure: `${c.mesh}, ${c.buckets} buckets (${num(c.inputTriangles, 0)} triangles, ${c.surfaces} surfaces)`,
        value: `${num(c.subdivide.medianMTrisPerSec, 1)} M tri/s, ${bytes === null ? 'bytes not measured' : `${num(bytes, 0)} B/update`}`,
        baseline: `per-surface calls ${num(c.perSurface.medianMTrisPerSec, 1)}, naive clipper ${num(c.naive.medianMTrisPerSec, 1)} M tri/s`,
        ratio: `${times(c.batchRatio)} per-surface, ${times(c.ratio)} naive`,
        target: `>= ${num(s.targets.trianglesPerSec / 1e6, 0)} M/s, ${s.targets.bytesPerUpdate} B/update`,
        met: c.pass.trianglesPerSec && (bytes === null || c.pass.zeroAllocation),
      });
    }
  }
  const r = results.render;
  if (r) {
    const a = r.modes.md3Object;
    const b = r.modes.morphOutlineEffect;
    out.push({
      bench: 'render',
      figure: `${r.model} animated, cel + outline, ${r.canvas.width}x${r.canvas.height}`,
      value: ms(a.wallMs.median),
      baseline: `three.js morph + MeshToonMaterial + OutlineEffect ${ms(b.wallMs.median)}`,
      ratio: `${times(r.ratios.wallMs)} faster`,
    });
    out.push({
      bench: 'render',
      figure: 'the same against the static-mesh floor',
      value: ms(a.wallMs.median),
      baseline: `frame 0, no morph targets, MeshToonMaterial + OutlineEffect ${ms(r.floorMs)}`,
      ratio: times(r.ratioToFloor),
      target: `<= ${times(r.targets.ratioToFloor)}`,
      met: r.pass.ratioToFloor,
    });
    out.push({
      bench: 'render',
      figure: 'JS ms per frame, all frames over 1 frame',
      value: ms(a.jsMs.median),
      baseline: `1-frame copy ${ms(r.modes.md3Object1Frame.jsMs.median)}`,
      ratio: times(r.jsGrowth.md3Object),
      target: `<= ${times(r.targets.jsGrowth)}`,
      met: r.pass.jsGrowth,
    });
  }
  const c = results.content;
  if (c) {
    out.push({
      bench: 'content',
      figure: `pk3 bytes to first frame of ${c.player}, ${c.canvas.width}x${c.canvas.height}`,
      value: ms(c.ways.lazy.ms.median),
      baseline: `inflate all first ${ms(c.ways.inflateAll.ms.median)}`,
      ratio: times(c.ratio),
      target: `<= ${ms(c.targets.lazyMs)}, >= ${times(c.targets.ratio)}`,
      met: c.pass.lazyMs && c.pass.ratio,
    });
  }
  const e = results.element;
  if (e) {
    const counts = Object.keys(e.shared).filter((n) => e.independent[n]);
    const last = counts[counts.length - 1];
    for (const count of counts) {
      const shared = e.shared[count];
      const independent = e.independent[count];
      // The shared way over the independent way, as issue 19 states its targets.
      const whole = 1 / e.ratios.independentOverShared[count];
      const perView = 1 / e.ratios.perDrawnView[count];
      const target =
        count === '1'
          ? { at: whole, most: e.targets.oneView }
          : count === last && count !== '1'
            ? { at: perView, most: e.targets.perDrawnView }
            : undefined;
      out.push({
        bench: 'element',
        figure: `<md3-viewer>, ${count} view${count === '1' ? '' : 's'}: ms per frame (per drawn view)`,
        value: `${ms(shared.medianMs)} (${ms(shared.medianMs / shared.drawnPerFrame)})`,
        baseline: `a WebGLRenderer per canvas ${ms(independent.medianMs)} (${ms(independent.medianMs / independent.drawnPerFrame)}; ${independent.liveContexts} of ${count} contexts live)`,
        ratio: `${times(whole)} (${times(perView)} per drawn view)`,
        ...(target
          ? {
              target: `<= ${times(target.most)}${count === '1' ? '' : ' per drawn view'}`,
              met: target.at <= target.most,
            }
          : {}),
      });
    }
  }
  const t = results.thumbnails;
  if (t) {
    out.push({
      bench: 'thumbnails',
      figure: `${t.players} player thumbnails ${t.size}, one render --all`,
      value: `${num(t.batch.wallMs / 1000, 1)} s`,
      baseline: `${t.players} separate renders ${num(t.separate.wallMs / 1000, 1)} s`,
      ratio: times(t.speedup),
      target: '>= 8x, < 15 s',
      met: t.targets.speedupAtLeast8 && t.targets.batchUnder15s,
    });
    out.push({
      bench: 'thumbnails',
      figure: 'one more thumbnail (median after the first)',
      value: ms(t.batch.marginalMs),
      baseline: `browser start ${ms(t.batch.browserStartMs ?? Number.NaN)}, page ${ms(t.batch.pageMs ?? Number.NaN)}`,
      target: '< 600 ms',
      met: t.targets.marginalUnder600ms,
    });
  }
  const h = results.hostile;
  if (h) {
    for (const [name, modes] of Object.entries(h.cases)) {
      const after = modes.after;
      if (!after) continue;
      const other = Object.entries(modes).find(([mode]) => mode !== 'after');
      out.push({
        bench: 'hostile',
        figure: `${name}: ${after.outcome}`,
        value: `${ms(after.ms)}, ${num(after.maxRssMB, 0)} MB peak`,
        ...(other
          ? {
              baseline: `${other[0]}: ${ms(other[1].ms)}, ${num(other[1].maxRssMB, 0)} MB, ${other[1].outcome}`,
            }
          : {}),
      });
    }
  }
  const sc = results.scale;
  if (sc) {
    const small = sc.sizes[0];
    for (const size of sc.sizes) {
      out.push({
        bench: 'scale',
        figure: `synthetic ${num(size.triangles, 0)} triangles, ${size.surfaces} surfaces: load; frame cel / cel+outline / sketch`,
        value: `${ms(size.loadMs.median)}; ${ms(size.modes.cel.wallMs.median)} / ${ms(size.modes.celOutline.wallMs.median)} / ${ms(size.modes.sketchGPU.wallMs.median)}`,
        baseline:
          size === small
            ? undefined
            : `${num(small.triangles, 0)} triangles: ${ms(small.loadMs.median)}; ${ms(small.modes.celOutline.wallMs.median)} cel+outline`,
        ratio: size === small ? undefined : times(size.loadMs.median / small.loadMs.median),
      });
    }
    for (const [mode, growth] of Object.entries(sc.jsGrowth)) {
      const last = sc.sizes[sc.sizes.length - 1];
      out.push({
        bench: 'scale',
        figure: `${mode}: JS ms per frame, ${num(last.triangles, 0)} over ${num(small.triangles, 0)} triangles`,
        value: ms(last.modes[mode].jsMs.median),
        baseline: ms(small.modes[mode].jsMs.median),
        ratio: times(growth),
        target: `<= ${times(sc.targets.jsGrowth)}`,
        met: growth <= sc.targets.jsGrowth,
      });
    }
  }
  return out;
}

/**
 * What each benchmark must have measured, whatever the timings: a list of what failed (empty
 * when all is well). A smoke run exits 1 on any.
 */
export function suiteChecks(results: SuiteResults): string[] {
  const failed: string[] = [];
  const check = (ok: boolean, what: string) => {
    if (!ok) failed.push(what);
  };
  for (const [name, p] of [
    ['parse', results.parse],
    ['parse-browser', results.parseBrowser],
  ] as const) {
    if (!p) continue;
    check(p.verified.files > 0, `${name}: no files parsed`);
    for (const [reader, t] of Object.entries(p.readers)) {
      check(
        t.medianMBps > 0 && Number.isFinite(t.medianMBps),
        `${name}: ${reader} measured nothing`,
      );
    }
  }
  if (results.subdivide) {
    for (const c of results.subdivide.cases) {
      const what = `subdivide ${c.mesh} ${c.buckets}`;
      check(c.outputTriangles >= c.inputTriangles, `${what}: fewer triangles out than in`);
      check(
        c.verified.triangles === c.verified.naiveTriangles,
        `${what}: not the naive clipper's triangles`,
      );
    }
  }
  if (results.render) {
    for (const [mode, t] of Object.entries(results.render.modes)) {
      // clearOnly is the empty frame's cost: it draws nothing, and must not.
      const empty = mode === 'clearOnly';
      check(empty === t.coveredPixels < 1000, `render ${mode}: drew ${t.coveredPixels} pixels`);
      check(empty === (t.triangles === 0), `render ${mode}: ${t.triangles} triangles drawn`);
    }
  }
  if (results.content) {
    const c = results.content;
    check(
      c.ways.lazy.ms.median > 0 && c.ways.inflateAll.ms.median > 0,
      'content: a way measured nothing',
    );
  }
  if (results.element) {
    const e = results.element;
    for (const [count, f] of Object.entries(e.shared)) {
      check(f.drawnPerFrame >= 1, `element ${count}: no view drawn`);
    }
    check(e.module === undefined || e.module.gzipBytes > 0, 'element: no module measured');
  }
  if (results.hostile) {
    for (const [name, modes] of Object.entries(results.hostile.cases)) {
      check(modes.after !== undefined, `hostile ${name}: not run as users run it`);
    }
  }
  if (results.thumbnails) {
    const t = results.thumbnails;
    check(t.written === t.players, `thumbnails: ${t.written} of ${t.players} pictures written`);
  }
  if (results.scale) {
    for (const size of results.scale.sizes) {
      for (const [mode, t] of Object.entries(size.modes)) {
        check(
          t.coveredPixels > 1000,
          `scale ${size.triangles} ${mode}: drew ${t.coveredPixels} pixels`,
        );
      }
    }
  }
  return failed;
}
