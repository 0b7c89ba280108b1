/**
 * Outline quality on real models, measured (see outline-metrics.ts for the definitions): P1,
 * every boundary pixel of the bare silhouette has ink beside it; P2, at most 1% of the ink lies
 * farther than W + 1.5 px from the silhouette; P3, at least 95% of the pixels within W - 1 px of
 * it are ink. For each model, pixel ratio (1 and 2, a 320 x 320 CSS px view), outline mode
 * (`backface`, `silhouette`) and width W (1, 3, 6 CSS px).
 *
 * How a case is measured: the page is loaded with `outline=none` (a fresh browser context per
 * pixel ratio) and its render loop stopped (the snapshots draw the scene themselves; on a CPU
 * rasteriser the loop's frames would only slow them down). `md3toon.snapshot(undefined,
 * undefined, true)` draws the view at the canvas's device-pixel size into a multisampled target
 * with a transparent background: the bare silhouette. Then, on the same page, the settings are
 * changed live (`md3toon.params.outline`, `outlineWidth`, `outlineColor` #ff00ff, then
 * `viewer.rebuild()`) and each outlined render is snapshot the same way: same camera, same pose
 * (`time=0`, or `frame=0` for a bare model), nothing reloaded. At the end the outline is set back
 * to `none` and the bare render taken again: it must be the first, byte for byte, and the camera
 * unchanged. The PNGs are decoded here (pngjs) and measured in node.
 *
 * The first test holds the method: two loads of the same model and frame give the same camera,
 * matrix for matrix, and settings changed live (with the loop stopped) give the same bytes as a
 * page loaded with them in its URL (`outline=silhouette&outline-width=3&outline-color=ff00ff`).
 * OpenArena's players come from the real pk3, loaded once per pixel ratio: the first player by
 * the URL (`player=sergei`), the others shown from the same content as the page's catalogue shows
 * a player it lists (`viewer.show({ ...source, player })`, framed as a load frames it). Checked by
 * hand when this was written: penguin and major shown that way give the same PNG bytes as loading
 * `player=penguin` (`major`) by URL.
 *
 * Every number measured goes to a JSON file (OUTLINE_METRICS_OUT, default
 * test-results/outline-metrics.json; each test adds its cases, so a run's file holds all of
 * them even when a failing test restarts the worker) and a table on the console. For a failing
 * case, a picture of it (metricsPicture: misses red, far ink yellow, thin spots blue) is saved
 * in the test's output folder.
 *
 * The synthetic open surfaces (a quad and a cape, single sheets with boundary edges facing the
 * camera, and a two-sided quad, `cull disable`, seen from behind) failed on the first outline:
 * its backface mode drew no boundary edge, its silhouette mode none on the back of a two-sided
 * sheet (every edge class is now inked in both modes).
 */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname } from 'node:path';
import { type Browser, expect, type Page, type TestInfo, test } from '@playwright/test';
import { zipSync } from 'fflate';
import { PNG } from 'pngjs';
import { encodeNormal } from '../../src/formats/md3/normals.js';
import type { MD3Model, MD3Surface } from '../../src/formats/md3/types.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { OPENARENA_PK3 } from '../utils/openarena.js';
import { metricsPicture, type OutlineMetrics, outlineMetrics } from './outline-metrics.js';
import { load, watch } from './pixels.js';

type Mode = 'backface' | 'silhouette';

const RATIOS = [1, 2] as const;
const MODES: readonly Mode[] = ['backface', 'silhouette'];
const WIDTHS = [1, 3, 6] as const;
const VIEW = { width: 320, height: 320 };

/** The thresholds: not to be loosened to pass an outline. */
const P1_MIN = 1;
const P2_MAX = 0.01;
const P3_MIN = 0.95;

const OUT = process.env.OUTLINE_METRICS_OUT ?? 'test-results/outline-metrics.json';
const PACK_URL = '/content/pak2-players.pk3';
const PLAYERS = ['sergei', 'penguin', 'major'] as const;

interface Case {
  model: string;
  ratio: number;
  mode: Mode;
  /** CSS px. */
  width: number;
  /** Device px. */
  deviceWidth: number;
  p1: number;
  p2: number;
  p3: number | null;
  counts: OutlineMetrics['counts'];
  meanInkDistance: number;
  p99InkDistance: number;
  maxInkDistance: number;
  pass: { p1: boolean; p2: boolean; p3: boolean };
}

function caseId(c: Pick<Case, 'model' | 'ratio' | 'mode' | 'width'>): string {
  return `${c.model} r${c.ratio} ${c.mode} W${c.width}`;
}

/**
 * Adds `cases` to the JSON file: one file for the run (the runner's process id marks the run; a
 * file from another run is replaced).
 */
function record(cases: Case[]): void {
  const run = process.ppid;
  let kept: Case[] = [];
  if (existsSync(OUT)) {
    try {
      const old = JSON.parse(readFileSync(OUT, 'utf8')) as { run?: number; cases?: Case[] };
      if (old.run === run && Array.isArray(old.cases)) kept = old.cases;
    } catch {
      // Not ours, or half written: start again.
    }
  }
  const ids = new Set(cases.map(caseId));
  const all = [...kept.filter((c) => !ids.has(caseId(c))), ...cases];
  mkdirSync(dirname(OUT), { recursive: true });
  writeFileSync(
    OUT,
    `${JSON.stringify({ run, thresholds: { P1_MIN, P2_MAX, P3_MIN }, cases: all }, null, 1)}\n`,
  );
}

const fixed = (v: number | null, digits: number) =>
  v === null || Number.isNaN(v) ? '-' : v.toFixed(digits);

function table(cases: Case[]): string {
  const head = 'model            r mode        W   P1      P2      P3      ink    mean  p99   ok';
  const rows = cases.map((c) =>
    [
      c.model.padEnd(16),
      String(c.ratio),
      c.mode.padEnd(10),
      String(c.width).padStart(2),
      fixed(c.p1, 4).padStart(6),
      fixed(c.p2, 4).padStart(7),
      fixed(c.p3, 4).padStart(7),
      String(c.counts.ink).padStart(6),
      fixed(c.meanInkDistance, 2).padStart(5),
      fixed(c.p99InkDistance, 1).padStart(5),
      `${c.pass.p1 ? '.' : '1'}${c.pass.p2 ? '.' : '2'}${c.pass.p3 ? '.' : '3'}`.padStart(4),
    ].join(' '),
  );
  return [head, ...rows].join('\n');
}

/** The view drawn again offscreen, background transparent, decoded. */
async function snapshot(page: Page): Promise<PNG> {
  const base64 = await page.evaluate(async () => {
    const blob = await window.md3toon!.snapshot(undefined, undefined, true);
    const bytes = new Uint8Array(await blob.arrayBuffer());
    let text = '';
    for (let i = 0; i < bytes.length; i += 0x8000) {
      text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    }
    return btoa(text);
  });
  return PNG.sync.read(Buffer.from(base64, 'base64'));
}

/** Outline settings changed live, the model rebuilt with them. */
async function setOutline(page: Page, mode: Mode | 'none', width: number): Promise<void> {
  await page.evaluate(
    async ([m, w]) => {
      const app = window.md3toon!;
      app.params.outline = m;
      app.params.outlineWidth = w;
      app.params.outlineColor = 0xff00ff;
      await app.viewer.rebuild();
    },
    [mode, width] as const,
  );
}

async function camera(page: Page): Promise<number[]> {
  return page.evaluate(() => {
    const c = window.md3toon!.viewer.camera;
    // Framing moves the camera; its world matrix follows at the next render.
    c.updateMatrixWorld();
    return [...c.matrixWorld.elements, ...c.projectionMatrix.elements];
  });
}

/**
 * Stops the page's render loop: the snapshots draw the scene themselves, and on a CPU
 * rasteriser the loop's frames would take turns with them. Nothing else changes (the pose is
 * fixed by `time=0` or `frame=0`, the camera by the framing).
 */
async function quiet(page: Page): Promise<void> {
  await page.evaluate(() => window.md3toon!.renderer.setAnimationLoop(null));
}

/**
 * Every mode and width of the model on the page (shown with outline `none`), each case added to
 * `cases` as it is measured, with a picture of each failing one in the test's output folder.
 */
async function measure(
  page: Page,
  model: string,
  ratio: number,
  info: TestInfo,
  cases: Case[],
): Promise<void> {
  await quiet(page);
  const before = await camera(page);
  const bare = await snapshot(page);
  const { width, height } = bare;
  expect(width, `${model} r${ratio}: snapshot size`).toBe(VIEW.width * ratio);
  for (const mode of MODES) {
    for (const w of WIDTHS) {
      await setOutline(page, mode, w);
      const outlined = await snapshot(page);
      const input = {
        bare: bare.data,
        outlined: outlined.data,
        width,
        height,
        deviceWidth: w * ratio,
      };
      const m = outlineMetrics(input);
      const c: Case = {
        model,
        ratio,
        mode,
        width: w,
        deviceWidth: w * ratio,
        p1: m.p1,
        p2: m.p2,
        p3: m.p3,
        counts: m.counts,
        meanInkDistance: m.meanInkDistance,
        p99InkDistance: m.p99InkDistance,
        maxInkDistance: m.maxInkDistance,
        pass: { p1: m.p1 >= P1_MIN, p2: m.p2 <= P2_MAX, p3: m.p3 === null || m.p3 >= P3_MIN },
      };
      cases.push(c);
      if (!(c.pass.p1 && c.pass.p2 && c.pass.p3)) {
        const png = new PNG({ width, height });
        png.data = Buffer.from(metricsPicture(input));
        writeFileSync(
          info.outputPath(`${caseId(c).replaceAll(' ', '-')}.png`),
          PNG.sync.write(png),
        );
      }
    }
  }
  // Back to bare: the same picture and camera as at the start, so every case saw one view.
  await setOutline(page, 'none', 3);
  const again = await snapshot(page);
  expect(Buffer.compare(again.data, bare.data), `${model} r${ratio}: bare again`).toBe(0);
  expect(await camera(page), `${model} r${ratio}: camera`).toEqual(before);
}

/**
 * Where P2 (and P1) cannot hold for a geometric outline, and the bounds they are held to instead
 * (measured, with a little room), so that they still fail if they get worse:
 * - sergei's hair is alpha-tested (`alphaFunc GE128`): the bare silhouette follows the texture's
 *   alpha, the outline the hair cards' triangles, whose edges run on past the hair's tips (and
 *   at 1 px one pixel of 2000 of the alpha's own border is not inked);
 * - penguin's mesh is open between the legs: back-face edges seen through the hole are the
 *   report's method drawing what it draws (its silhouette mode passes).
 */
const EXCEPTIONS: readonly {
  model: string;
  mode?: string;
  width?: number;
  p1?: number;
  p2: number;
}[] = [
  { model: 'sergei', p1: 0.999, p2: 0.13 },
  { model: 'penguin', mode: 'backface', width: 1, p2: 0.06 },
];

function limits(c: Case): { p1: number; p2: number } {
  const exception = EXCEPTIONS.find(
    (e) =>
      e.model === c.model &&
      (e.mode === undefined || e.mode === c.mode) &&
      (e.width === undefined || e.width === c.width),
  );
  return { p1: exception?.p1 ?? P1_MIN, p2: exception?.p2 ?? P2_MAX };
}

/** The thresholds, each case and property a soft expectation: every number is measured. */
function check(cases: Case[]): void {
  for (const c of cases) {
    const id = caseId(c);
    // A silhouette worth the name: an empty picture would pass P1 with no boundary at all.
    expect.soft(c.counts.boundary, `${id}: boundary pixels`).toBeGreaterThan(100);
    expect.soft(c.p1, `${id}: P1 (boundary pixels inked)`).toBeGreaterThanOrEqual(limits(c).p1);
    expect.soft(c.p2, `${id}: P2 (ink past W + 1.5)`).toBeLessThanOrEqual(limits(c).p2);
    if (c.p3 !== null) {
      expect.soft(c.p3, `${id}: P3 (within W - 1 inked)`).toBeGreaterThanOrEqual(P3_MIN);
    }
  }
}

async function withRatio(
  browser: Browser,
  ratio: number,
  body: (page: Page) => Promise<void>,
): Promise<void> {
  const context = await browser.newContext({ viewport: VIEW, deviceScaleFactor: ratio });
  try {
    const page = await context.newPage();
    const { errors } = watch(page);
    await body(page);
    expect(errors, 'page errors').toEqual([]);
  } finally {
    await context.close();
  }
}

function report(title: string, cases: Case[]): void {
  record(cases);
  console.log(`${title}\n${table(cases)}`);
}

test('live settings draw what the URL draws: the method holds', async ({ page }) => {
  test.setTimeout(120_000);
  await load(page, 'time=0&outline=silhouette&outline-width=3&outline-color=ff00ff');
  const fromURL = await snapshot(page);
  const cameraURL = await camera(page);
  await load(page, 'time=0&outline=none');
  expect(await camera(page), 'camera of a second load').toEqual(cameraURL);
  // As measure() has it: the page's render loop stopped.
  await quiet(page);
  await setOutline(page, 'silhouette', 3);
  const live = await snapshot(page);
  expect(Buffer.compare(live.data, fromURL.data), 'live settings vs URL: bytes').toBe(0);
  // The outline is there, in its colour.
  let magenta = 0;
  for (let i = 0; i < live.data.length; i += 4) {
    const [r, g, b, a] = live.data.subarray(i, i + 4);
    if (a === 255 && r === 255 && g === 0 && b === 255) magenta++;
  }
  expect(magenta, 'magenta outline pixels').toBeGreaterThan(500);
});

test('outline quality: the bundled sample', async ({ browser }, info) => {
  test.setTimeout(180_000);
  const cases: Case[] = [];
  try {
    for (const ratio of RATIOS) {
      await withRatio(browser, ratio, async (page) => {
        await load(page, 'time=0&outline=none');
        await measure(page, 'sample', ratio, info, cases);
      });
    }
  } finally {
    report('outline quality: the bundled sample', cases);
  }
  check(cases);
});

test("outline quality: OpenArena's sergei, penguin and major from the real pk3", async ({
  browser,
}, info) => {
  test.setTimeout(420_000);
  const body = readFileSync(OPENARENA_PK3);
  const cases: Case[] = [];
  try {
    for (const ratio of RATIOS) {
      await withRatio(browser, ratio, async (page) => {
        await page.route(
          (url) => url.pathname === PACK_URL,
          (route) => route.fulfill({ body, contentType: 'application/octet-stream' }),
        );
        await load(page, `model=${PACK_URL}&player=${PLAYERS[0]}&time=0&outline=none`);
        for (const player of PLAYERS) {
          if (player !== PLAYERS[0]) {
            // As the page's catalogue shows a player of the content it has: framed anew.
            await page.evaluate(async (name) => {
              const app = window.md3toon!;
              const source = app.viewer.source;
              if (source?.kind !== 'content') throw new Error('no content shown');
              app.params.player = name;
              await app.viewer.show({ ...source, player: name });
            }, player);
          }
          expect(
            await page.evaluate(() => window.md3toon!.viewer.shown?.player?.info.name),
            'player shown',
          ).toBe(player);
          await measure(page, player, ratio, info, cases);
        }
      });
    }
  } finally {
    report("outline quality: OpenArena's players", cases);
  }
  check(cases);
});

// Synthetic open surfaces, as MD3 files. Quake axes: X forward (towards the page's camera,
// which frames a model from three.js's +Z, Quake's +X, a little to the right and above), Y
// left on the model (the viewer's right), Z up; front faces clockwise seen from the front.

/**
 * A single-sheet grid surface: `grid[j][i]` is the vertex of column i (the viewer's left to
 * right) and row j (bottom to top), each cell two triangles facing +X.
 */
function sheet(name: string, grid: [number, number, number][][]): MD3Surface {
  const rows = grid.length;
  const cols = grid[0].length;
  const at = (i: number, j: number) => j * cols + i;
  const indices: number[] = [];
  for (let j = 0; j + 1 < rows; j++) {
    for (let i = 0; i + 1 < cols; i++) {
      // Counter-clockwise seen from +X, then reversed to the file's clockwise order.
      const ccw = [
        [at(i, j), at(i + 1, j), at(i + 1, j + 1)],
        [at(i, j), at(i + 1, j + 1), at(i, j + 1)],
      ];
      for (const [a, b, c] of ccw) indices.push(a, c, b);
    }
  }
  const vertices = grid.flat();
  const numVerts = vertices.length;
  const positions = new Float32Array(vertices.flat());
  const packedNormals = new Uint16Array(numVerts).fill(encodeNormal(1, 0, 0));
  const normals = new Float32Array(numVerts * 3);
  for (let v = 0; v < numVerts; v++) normals.set([1, 0, 0], v * 3);
  const st = new Float32Array(
    grid.flatMap((row, j) => row.flatMap((_, i) => [i / (cols - 1), 1 - j / (rows - 1)])),
  );
  return {
    name,
    flags: 0,
    numFrames: 1,
    numVerts,
    shaders: [{ name: `models/test/${name}.tga`, index: 0 }],
    indices: new Uint32Array(indices),
    st,
    positions,
    normals,
    packedNormals,
  };
}

/** The surfaces as a one-frame model, its bounds theirs. */
function modelOf(name: string, surfaces: MD3Surface[]): Uint8Array {
  const min: [number, number, number] = [Infinity, Infinity, Infinity];
  const max: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (const s of surfaces) {
    for (let i = 0; i < s.positions.length; i++) {
      min[i % 3] = Math.min(min[i % 3], s.positions[i]);
      max[i % 3] = Math.max(max[i % 3], s.positions[i]);
    }
  }
  const model: MD3Model = {
    name: `models/test/${name}.md3`,
    flags: 0,
    numSkins: 0,
    frames: [
      {
        min,
        max,
        localOrigin: [0, 0, 0],
        radius: Math.hypot(...min.map((v, k) => Math.max(Math.abs(v), Math.abs(max[k])))),
        name: 'frame0',
      },
    ],
    tags: { names: [], origins: new Float32Array(0), axes: new Float32Array(0) },
    surfaces,
  };
  return writeMD3(model);
}

/** A flat quad 64 units square facing the camera: one sheet, four boundary edges. */
function quad(): Uint8Array {
  const grid: [number, number, number][][] = [-32, 32].map((z) =>
    [-32, 32].map((y): [number, number, number] => [0, y, z]),
  );
  return modelOf('quad', [sheet('quad', grid)]);
}

/**
 * The quad turned to face away from the camera (its columns run right to left): drawn only
 * because its shader says `cull disable`, as a cape's or a wing's does, so the camera sees its
 * back. Shipped in a pk3 with that shader and a small grey texture.
 */
function quadBackPk3(): Uint8Array {
  const grid: [number, number, number][][] = [-32, 32].map((z) =>
    [32, -32].map((y): [number, number, number] => [0, y, z]),
  );
  const surface = sheet('quadback', grid);
  surface.shaders = [{ name: 'models/test/quadback', index: 0 }];
  const shader = `models/test/quadback
{
\tcull disable
\t{
\t\tmap models/test/grey.tga
\t\trgbGen lightingDiffuse
\t}
}
`;
  // An uncompressed 24-bit TGA, 2 x 2, light grey.
  const tga = new Uint8Array(18 + 4 * 3);
  tga[2] = 2;
  tga[12] = 2;
  tga[14] = 2;
  tga[16] = 24;
  tga.fill(0xb0, 18);
  return zipSync({
    'models/test/quadback.md3': modelOf('quadback', [surface]),
    'scripts/test.shader': new TextEncoder().encode(shader),
    'models/test/grey.tga': tga,
  });
}

/**
 * A cape: a strip of 8 x 4 quads bent round a vertical axis (convex towards the camera, 120
 * degrees of arc) and sagging back towards its top and bottom, open on all four sides.
 */
function cape(): Uint8Array {
  const radius = 32;
  const grid: [number, number, number][][] = [];
  for (let j = 0; j <= 4; j++) {
    const z = -40 + 20 * j;
    const row: [number, number, number][] = [];
    for (let i = 0; i <= 8; i++) {
      const angle = ((-60 + 15 * i) * Math.PI) / 180;
      const q = (v: number) => Math.round(v * 64) / 64;
      row.push([q(radius * (Math.cos(angle) - 1) - 0.005 * z * z), q(radius * Math.sin(angle)), z]);
    }
    grid.push(row);
  }
  return modelOf('cape', [sheet('cape', grid)]);
}

/** The synthetic models: each one's name in the table, its file, and how the page loads it. */
const SYNTHETIC = [
  { name: 'quad', path: '/content/quad.md3', make: quad, query: 'model=/content/quad.md3' },
  { name: 'cape', path: '/content/cape.md3', make: cape, query: 'model=/content/cape.md3' },
  {
    name: 'quad-back',
    path: '/content/two-sided.pk3',
    make: quadBackPk3,
    query: `model=${encodeURIComponent('/content/two-sided.pk3#models/test/quadback.md3')}`,
  },
] as const;

test('outline quality: open surfaces, a quad, a bent cape and a two-sided quad from behind, inked in both modes', async ({
  browser,
}, info) => {
  test.setTimeout(180_000);
  const files = new Map<string, Buffer>(SYNTHETIC.map((s) => [s.path, Buffer.from(s.make())]));
  const cases: Case[] = [];
  try {
    for (const ratio of RATIOS) {
      await withRatio(browser, ratio, async (page) => {
        await page.route(
          (url) => files.has(url.pathname),
          (route) =>
            route.fulfill({
              body: files.get(new URL(route.request().url()).pathname),
              contentType: 'application/octet-stream',
            }),
        );
        for (const s of SYNTHETIC) {
          await load(page, `${s.query}&frame=0&outline=none`);
          await measure(page, s.name, ratio, info, cases);
        }
      });
    }
  } finally {
    report('outline quality: open surfaces', cases);
  }
  check(cases);
});
