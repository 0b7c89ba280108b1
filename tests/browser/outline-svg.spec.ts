/**
 * SVG export of the outline's visible lines, checked against the outline pass's own pixels: the
 * page's `md3toon.svg()` (what *Save SVG* writes) is parsed by the browser, rasterised by the
 * browser (an <img> of the file drawn on a canvas), and compared with the outline drawn alone
 * (`md3toon.outlinePixels()`: the surfaces write depth only). Agreement is measured both ways
 * with one pixel of tolerance: the outline's ink the SVG covers (recall), and the SVG's ink the
 * outline has (precision). Every number goes to the console.
 */
import { expect, type Page, test } from '@playwright/test';
import { load, watch } from './pixels.js';

const PACK_URL = '/content/pak2-players.pk3';

interface Agreement {
  paths: number;
  visibleEdges: number;
  outline: number;
  svg: number;
  recall: number;
  precision: number;
  iou: number;
}

/** The SVG of the view and its agreement with the outline pass, all measured in the page. */
async function agreement(page: Page): Promise<Agreement & { wellFormed: boolean; title: string }> {
  return page.evaluate(async () => {
    const api = window.md3toon!;
    const out = await api.svg();
    const parsed = new DOMParser().parseFromString(out.svg, 'image/svg+xml');
    const wellFormed =
      parsed.querySelector('parsererror') === null && parsed.documentElement.localName === 'svg';
    const paths = parsed.querySelectorAll('path').length;
    const { width: w, height: h, base64 } = api.outlinePixels();
    const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
    const outline = new Uint8Array(w * h);
    // WebGL rows run bottom to top.
    for (let y = 0; y < h; y++) {
      for (let x = 0; x < w; x++)
        outline[y * w + x] = bytes[((h - 1 - y) * w + x) * 4 + 3] >= 128 ? 1 : 0;
    }
    const image = new Image();
    image.src = URL.createObjectURL(new Blob([out.svg], { type: 'image/svg+xml' }));
    await image.decode();
    const canvas = new OffscreenCanvas(w, h);
    const context = canvas.getContext('2d')!;
    context.drawImage(image, 0, 0, w, h);
    const data = context.getImageData(0, 0, w, h).data;
    const svg = new Uint8Array(w * h);
    for (let i = 0; i < w * h; i++) svg[i] = data[i * 4 + 3] >= 128 ? 1 : 0;
    const near = (mask: Uint8Array, x: number, y: number) => {
      for (let dy = -1; dy <= 1; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const X = x + dx;
          const Y = y + dy;
          if (X >= 0 && Y >= 0 && X < w && Y < h && mask[Y * w + X]) return true;
        }
      }
      return false;
    };
    let inkOutline = 0;
    let inkSVG = 0;
    let covered = 0;
    let kept = 0;
    let both = 0;
    let either = 0;
    for (let y = 0; y < h; y++) {
      for (let x = 0; x < w; x++) {
        const i = y * w + x;
        if (outline[i]) {
          inkOutline++;
          if (near(svg, x, y)) covered++;
        }
        if (svg[i]) {
          inkSVG++;
          if (near(outline, x, y)) kept++;
        }
        if (outline[i] && svg[i]) both++;
        if (outline[i] || svg[i]) either++;
      }
    }
    return {
      wellFormed,
      title: parsed.querySelector('title')?.textContent ?? '',
      paths,
      visibleEdges: out.visibleEdges,
      outline: inkOutline,
      svg: inkSVG,
      recall: covered / inkOutline,
      precision: kept / inkSVG,
      iou: both / either,
    };
  });
}

function expectAgreement(name: string, a: Agreement): void {
  console.log(
    `${name}: ${a.paths} paths for ${a.visibleEdges} visible edges; outline ${a.outline} px, svg ${a.svg} px; recall ${a.recall.toFixed(4)}, precision ${a.precision.toFixed(4)}, IoU ${a.iou.toFixed(3)}`,
  );
  expect(a.outline, `${name}: outline pixels`).toBeGreaterThan(1000);
  // Chained: far fewer paths than edges.
  expect(a.paths, `${name}: paths`).toBeGreaterThan(0);
  expect(a.paths, `${name}: paths against visible edges`).toBeLessThan(a.visibleEdges / 2);
  // Every inked pixel of the outline is in the SVG, within a pixel.
  expect(a.recall, `${name}: recall`).toBeGreaterThanOrEqual(0.99);
  // And the SVG draws little the outline does not: no hidden edges. (Measured 0.85 to 0.95: what
  // it adds is the hidden half of a line where both halves show somewhere along it, at joints.)
  expect(a.precision, `${name}: precision`).toBeGreaterThanOrEqual(0.83);
}

test('the page saves the visible outline as SVG: well-formed, chained, and the outline pass drawn again', async ({
  browser,
}) => {
  test.setTimeout(180_000);
  for (const ratio of [1, 2]) {
    const context = await browser.newContext({
      viewport: { width: 320, height: 320 },
      deviceScaleFactor: ratio,
    });
    const page = await context.newPage();
    const { errors } = watch(page);
    await load(page, 'frame=1&outline-color=ff00ff');
    const a = await agreement(page);
    expect(a.wellFormed, 'well-formed').toBe(true);
    expect(a.title).toMatch(/toonbot/);
    expectAgreement(`sample r${ratio}`, a);
    // The SVG is sized in CSS pixels over a viewBox in device pixels.
    const svg = await page.evaluate(async () => (await window.md3toon!.svg()).svg);
    expect(svg).toContain(`width="320" height="320" viewBox="0 0 ${320 * ratio} ${320 * ratio}"`);
    expect(svg).toContain('stroke="#ff00ff"');
    expect(errors).toEqual([]);
    await context.close();
  }
});

test('hidden lines are left out of the SVG: back-face edges behind the model, an arm over the body', async ({
  page,
}) => {
  test.setTimeout(120_000);
  const { errors } = watch(page);
  await page.route(
    (url) => url.pathname === PACK_URL,
    (route) => route.fulfill({ path: '/usr/share/games/openarena/baseoa/pak2-players.pk3' }),
  );
  await load(page, `model=${PACK_URL}&player=major&time=0&outline-color=ff00ff`);
  const a = await agreement(page);
  expectAgreement('major', a);
  // In backface mode most inked edges are behind the model: the SVG has only those seen.
  const counts = await page.evaluate(async () => {
    let edges = 0;
    window.md3toon!.viewer.scene.traverse((o) => {
      const e = (o as { edges?: { count: number } }).edges;
      if (e) edges += e.count;
    });
    return { edges, visible: (await window.md3toon!.svg()).visibleEdges };
  });
  expect(counts.visible).toBeLessThan(counts.edges / 4);
  expect(errors).toEqual([]);
});
