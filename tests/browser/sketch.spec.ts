/**
 * Sketch rendering in the browser: the CPU subdivision and the per-pixel buckets draw the same
 * picture; committed baselines for 3 and 5 buckets in each mapping, with the outline, each also
 * checked for the stroke textures it should show where it should show them.
 *
 * Where each bucket lies on screen comes from the page's `debug=buckets` view (a flat colour per
 * bucket), rendered with the same settings.
 */
import { expect, type Page, test } from '@playwright/test';
import { PNG } from 'pngjs';
import { generateSketchTextures, type SketchImage } from '../../src/toon/sketch-textures.js';
import { count, decode, isBackground, isDark, load, type Picture, type RGB } from './pixels.js';

/** The shader's debug palette (linear), as the canvas shows it (sRGB). */
const PALETTE: RGB[] = (
  [
    [0.9, 0.1, 0.1],
    [0.1, 0.8, 0.1],
    [0.1, 0.2, 0.9],
    [0.9, 0.9, 0.1],
    [0.9, 0.1, 0.9],
    [0.1, 0.9, 0.9],
    [1.0, 0.5, 0.0],
    [0.5, 0.0, 1.0],
  ] as RGB[]
).map((c) => c.map((v) => Math.round(255 * srgb(v))) as RGB);

function srgb(linear: number): number {
  return linear <= 0.0031308 ? linear * 12.92 : 1.055 * linear ** (1 / 2.4) - 0.055;
}

function luminance([r, g, b]: RGB): number {
  return (0.2126 * r + 0.7152 * g + 0.0722 * b) / 255;
}

function textureLuminance(image: SketchImage): number {
  let sum = 0;
  for (let i = 0; i < image.data.length; i += 4) {
    sum += luminance([image.data[i], image.data[i + 1], image.data[i + 2]]);
  }
  return sum / (image.width * image.height);
}

/** Per pixel, the bucket the debug view shows there, or -1 (outline, background, edges). */
function bucketMap(pic: Picture, buckets: number): Int8Array {
  const map = new Int8Array(pic.width * pic.height).fill(-1);
  for (let y = 0; y < pic.height; y++) {
    for (let x = 0; x < pic.width; x++) {
      const c = pic.at(x, y)!;
      for (let k = 0; k < buckets; k++) {
        const p = PALETTE[k];
        if (Math.abs(c[0] - p[0]) + Math.abs(c[1] - p[1]) + Math.abs(c[2] - p[2]) < 12) {
          map[y * pic.width + x] = k;
        }
      }
    }
  }
  return map;
}

/** Pixels whose 5x5 neighbourhood is all in one bucket: clear of boundaries, rims and outline. */
function interiors(map: Int8Array, width: number, height: number): Map<number, number[]> {
  const out = new Map<number, number[]>();
  for (let y = 2; y < height - 2; y++) {
    for (let x = 2; x < width - 2; x++) {
      const k = map[y * width + x];
      if (k < 0) continue;
      let same = true;
      for (let dy = -2; dy <= 2 && same; dy++) {
        for (let dx = -2; dx <= 2; dx++) {
          if (map[(y + dy) * width + x + dx] !== k) {
            same = false;
            break;
          }
        }
      }
      if (same) out.set(k, [...(out.get(k) ?? []), y * width + x]);
    }
  }
  return out;
}

async function canvas(page: Page): Promise<Picture> {
  return decode(await page.locator('#view').screenshot());
}

/** Pixels of the model (not background) in either picture, and those that differ between them. */
function compare(a: Picture, b: Picture): { model: number; differ: number } {
  let model = 0;
  let differ = 0;
  for (let y = 0; y < a.height; y++) {
    for (let x = 0; x < a.width; x++) {
      const p = a.at(x, y)!;
      const q = b.at(x, y)!;
      if (isBackground(p) && isBackground(q)) continue;
      model++;
      if (Math.max(...p.map((v, i) => Math.abs(v - q[i]))) > 8) differ++;
    }
  }
  return { model, differ };
}

async function trianglesDrawn(page: Page): Promise<number> {
  return page.evaluate(() => {
    const md3 = window.md3toon!;
    md3.render();
    return md3.renderer.info.render.triangles;
  });
}

/** The engines that cut the CPU-subdivided surfaces shown (see SubdivisionBuffers.engine). */
async function cutEngines(page: Page): Promise<string[]> {
  return page.evaluate(() => {
    const engines = new Set<string>();
    window.md3toon!.viewer.scene.traverse((o) => {
      const engine = (o as { buffers?: { engine?: string } }).buffers?.engine;
      if (engine !== undefined) engines.add(engine);
    });
    return [...engines];
  });
}

test('CPU subdivision and per-pixel buckets: the same picture but for boundary pixels', async ({
  page,
}) => {
  test.setTimeout(120_000);
  // One sample a pixel: with multisampling, the CPU's cut edges are antialiased like any
  // triangle edge, so every pixel a boundary crosses mixes two textures there and not in the
  // per-pixel picture (measured: about 5% of the model's pixels differ that way).
  for (const mapping of ['screen', 'uv', 'object']) {
    const query = `mode=sketch&buckets=4&mapping=${mapping}&frame=1&antialias=0`;
    await load(page, `${query}&sketch=cpu`);
    const cpu = await canvas(page);
    const cpuTriangles = await trianglesDrawn(page);
    // Cut by the WebAssembly kernel, as Chromium runs it (the JavaScript engine is the same
    // output, checked in tests/geometry/subdivide/wasm.test.ts).
    expect(await cutEngines(page), `${mapping}: engine`).toEqual(['wasm']);
    await load(page, `${query}&sketch=gpu`);
    const gpu = await canvas(page);
    const gpuTriangles = await trianglesDrawn(page);
    // The CPU picture really is the cut mesh: more triangles than the model's.
    expect(cpuTriangles, `${mapping}: triangles cpu vs gpu`).toBeGreaterThan(gpuTriangles);
    const { model, differ } = compare(cpu, gpu);
    const fraction = differ / model;
    test.info().annotations.push({
      type: 'cpu-gpu',
      description: `${mapping}: ${differ} of ${model} model pixels differ (${(100 * fraction).toFixed(3)}%); triangles ${cpuTriangles} cpu, ${gpuTriangles} gpu`,
    });
    expect(model, `${mapping}: model pixels`).toBeGreaterThan(5000);
    expect(fraction, `${mapping}: ${differ} of ${model} pixels differ`).toBeLessThan(0.01);
  }
  // The bucket maps alone: where the boundaries are drawn.
  await load(page, 'mode=sketch&buckets=5&debug=buckets&frame=1&antialias=0&sketch=cpu');
  const a = bucketMap(await canvas(page), 5);
  await load(page, 'mode=sketch&buckets=5&debug=buckets&frame=1&antialias=0&sketch=gpu');
  const b = bucketMap(await canvas(page), 5);
  let model = 0;
  let differ = 0;
  for (let i = 0; i < a.length; i++) {
    if (a[i] < 0 && b[i] < 0) continue;
    model++;
    if (a[i] !== b[i]) differ++;
  }
  test.info().annotations.push({
    type: 'cpu-gpu',
    description: `bucket maps (5 buckets): ${differ} of ${model} pixels differ (${((100 * differ) / model).toFixed(3)}%)`,
  });
  expect(differ / model).toBeLessThan(0.01);
});

for (const buckets of [3, 5]) {
  test(`sketch, ${buckets} buckets, uv / screen / object mapping: strokes of each bucket where it lies`, async ({
    page,
  }) => {
    test.setTimeout(120_000);
    const textures = generateSketchTextures({ buckets });
    const means = textures.map(textureLuminance);
    for (const mapping of ['uv', 'screen', 'object']) {
      const query = `mode=sketch&buckets=${buckets}&mapping=${mapping}&frame=1`;
      await load(page, `${query}&debug=buckets`);
      const map = bucketMap(await canvas(page), buckets);
      await load(page, query);
      await expect(page.locator('#view')).toHaveScreenshot(`sketch-${buckets}-${mapping}.png`, {
        maxDiffPixels: 30,
      });
      const pic = await canvas(page);
      const regions = interiors(map, pic.width, pic.height);
      const seen: number[] = [];
      for (let k = 0; k < buckets; k++) {
        const pixels = regions.get(k) ?? [];
        if (pixels.length < 200) continue;
        seen.push(k);
        const at = (i: number) => pic.at(i % pic.width, Math.floor(i / pic.width))!;
        const mean = pixels.reduce((sum, i) => sum + luminance(at(i)), 0) / pixels.length;
        expect(
          Math.abs(mean - means[k]),
          `${mapping}, bucket ${k}: luminance ${mean} vs texture ${means[k]}`,
        ).toBeLessThan(0.08);
        if (mapping === 'screen') {
          // One texel per pixel, pixel centres on texel centres: every pixel is its bucket's
          // texel at (x, y) from the bottom-left corner of the canvas, exactly.
          const t = textures[k];
          let match = 0;
          for (const i of pixels) {
            const x = i % pic.width;
            const y = pic.height - 1 - Math.floor(i / pic.width);
            const o = ((y % t.height) * t.width + (x % t.width)) * 4;
            const c = at(i);
            if (
              Math.abs(c[0] - t.data[o]) <= 3 &&
              Math.abs(c[1] - t.data[o + 1]) <= 3 &&
              Math.abs(c[2] - t.data[o + 2]) <= 3
            ) {
              match++;
            }
          }
          expect(
            match / pixels.length,
            `screen, bucket ${k}: pixels that are its texels`,
          ).toBeGreaterThan(0.95);
        }
      }
      expect(
        seen.length,
        `${mapping}: buckets shown with 200+ interior pixels: ${seen}`,
      ).toBeGreaterThanOrEqual(Math.min(buckets, 3));
      // The outline is drawn with the sketch.
      expect(count(pic, isDark), `${mapping}: outline pixels`).toBeGreaterThan(400);
    }
  });
}

test('blend: tones mix across a band, the picture between the hard ones', async ({ page }) => {
  await load(page, 'mode=sketch&buckets=4&mapping=screen&frame=1&sketch=gpu');
  const hard = await canvas(page);
  await load(page, 'mode=sketch&buckets=4&mapping=screen&frame=1&sketch=gpu&blend=0.2');
  await expect(page.locator('#view')).toHaveScreenshot('sketch-blend.png', { maxDiffPixels: 30 });
  const soft = await canvas(page);
  const { model, differ } = compare(hard, soft);
  // The band is 0.2 wide around three boundaries: a good part of the model, not all of it.
  expect(differ / model).toBeGreaterThan(0.05);
  expect(differ / model).toBeLessThan(0.8);
});

test('your own stroke images, one per bucket, drawn where each bucket lies', async ({ page }) => {
  // Four flat images, one colour each: every model pixel away from the rim is one of them,
  // in the bucket the debug view shows there.
  const colours: RGB[] = [
    [40, 40, 160],
    [40, 160, 40],
    [160, 40, 40],
    [230, 230, 230],
  ];
  for (const [k, c] of colours.entries()) {
    const png = new PNG({ width: 8, height: 8 });
    for (let i = 0; i < 64; i++) png.data.set([...c, 255], i * 4);
    const body = PNG.sync.write(png);
    // By path: a glob would also match the page's own URL, whose query names these images.
    await page.route(
      (url) => url.pathname === `/strokes/${k}.png`,
      (route) => route.fulfill({ body, contentType: 'image/png' }),
    );
  }
  const query = 'mode=sketch&buckets=4&mapping=screen&frame=1&antialias=0';
  await load(page, `${query}&debug=buckets`);
  const map = bucketMap(await canvas(page), 4);
  const strokes = [0, 1, 2, 3].map((k) => `/strokes/${k}.png`).join(',');
  await load(page, `${query}&strokes=${strokes}`);
  const pic = await canvas(page);
  const regions = interiors(map, pic.width, pic.height);
  let checked = 0;
  for (const [k, pixels] of regions) {
    for (const i of pixels) {
      const c = pic.at(i % pic.width, Math.floor(i / pic.width))!;
      expect(
        c.every((v, j) => Math.abs(v - colours[k][j]) <= 2),
        `bucket ${k}: ${c}`,
      ).toBe(true);
      checked++;
    }
  }
  expect(regions.size).toBeGreaterThanOrEqual(3);
  expect(checked).toBeGreaterThan(2000);
});
