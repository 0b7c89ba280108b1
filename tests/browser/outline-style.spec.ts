/**
 * The stylised lines, each a setting: width falling off with depth and with the edge's screen
 * length, a colour per surface from its ramp, and pencil strokes that stay the same from frame
 * to frame. Measured on toonbot on white, on the picture and in the SVG of the same view.
 */
import { expect, type Page, test } from '@playwright/test';
import { count, decode, load, type Picture, type RGB, watch } from './pixels.js';

const BASE = 'frame=1&background=ffffff&outline-color=ff00ff';

function isMagenta([r, g, b]: RGB): boolean {
  return r > 200 && b > 200 && g < 60;
}

/** Not the white background: the model or its line. */
function isInk([r, g, b]: RGB): boolean {
  return r + g + b < 3 * 245;
}

async function picture(page: Page): Promise<Picture> {
  return decode(await page.locator('#view').screenshot());
}

/** The SVG's stroke widths and colours, as written. */
async function strokes(page: Page): Promise<{ widths: number[]; colors: string[] }> {
  const svg = await page.evaluate(async () => (await window.md3toon!.svg()).svg);
  const widths = [...svg.matchAll(/stroke-width="([\d.]+)"/g)].map((m) => Number(m[1]));
  const colors = [...new Set([...svg.matchAll(/stroke="(#[0-9a-f]{6})"/g)].map((m) => m[1]))];
  return { widths, colors };
}

test('width falls off with depth and on short edges; the SVG writes the widths drawn', async ({
  page,
}) => {
  test.setTimeout(120_000);
  const { errors } = watch(page);
  await load(page, BASE);
  const even = count(await picture(page), isMagenta);
  const evenStrokes = await strokes(page);
  // One width: the line's, or twice it where both sides of an edge show (centred).
  expect([...new Set(evenStrokes.widths)].sort(), `widths ${evenStrokes.widths}`).toEqual([3, 6]);

  await load(page, `${BASE}&outline-depth-ratio=4&outline-width=6`);
  const wide = await page.evaluate(() => window.md3toon!.params.outlineWidth);
  expect(wide).toBe(6);
  const depth = count(await picture(page), isMagenta);
  const depthStrokes = await strokes(page);
  // Near lines 6 px, far ones down to 1.5: several widths, the widest at most 6 px each side.
  expect(new Set(depthStrokes.widths).size).toBeGreaterThan(3);
  expect(Math.min(...depthStrokes.widths)).toBeLessThan(4);
  expect(Math.max(...depthStrokes.widths)).toBeLessThanOrEqual(12);

  await load(page, `${BASE}&outline-width=6`);
  const six = count(await picture(page), isMagenta);
  expect(depth, `ink: depth falloff ${depth}, even 6 px ${six}`).toBeLessThan(six * 0.85);
  expect(depth).toBeGreaterThan(even * 0.8);

  await load(page, `${BASE}&outline-width=6&outline-length-taper=60`);
  const taper = count(await picture(page), isMagenta);
  expect(taper, `ink: length taper ${taper}, even 6 px ${six}`).toBeLessThan(six * 0.9);
  expect(errors).toEqual([]);
});

test("a colour per surface from its ramp's darkest tone", async ({ page }) => {
  const { errors } = watch(page);
  await load(page, `${BASE}&outline-color-from=ramp&outline-ramp-factor=0.6`);
  const pic = await picture(page);
  expect(count(pic, isMagenta), 'no line in outline-color').toBe(0);
  const { colors } = await strokes(page);
  // toonbot's surfaces have different colours, so their lines do: none black, none magenta.
  expect(colors.length, `colours ${colors}`).toBeGreaterThanOrEqual(4);
  expect(colors).not.toContain('#000000');
  expect(colors).not.toContain('#ff00ff');
  expect(errors).toEqual([]);
});

test('pencil lines: the same strokes every time for a seed, others for another seed', async ({
  page,
}) => {
  test.setTimeout(120_000);
  const { errors } = watch(page);
  const pencil = `${BASE}&mode=sketch&outline-style=pencil&outline-width=4&outline-color=000000`;
  await load(page, `${pencil}&outline-seed=1`);
  const a = await picture(page);
  await page.evaluate(() => window.md3toon!.render());
  const again = await picture(page);
  await load(page, `${pencil}&outline-seed=2`);
  const b = await picture(page);
  await load(page, `${BASE}&mode=sketch&outline-width=4&outline-color=000000`);
  const ink = await picture(page);
  const differ = (p: Picture, q: Picture) => {
    let n = 0;
    for (let i = 0; i < p.png.data.length; i += 4) {
      if (Math.abs(p.png.data[i] - q.png.data[i]) > 40) n++;
    }
    return n;
  };
  expect(differ(a, again), 'the same frame drawn again').toBe(0);
  expect(differ(a, b), 'another seed').toBeGreaterThan(300);
  // Pencil is not the ink line (strokes, gaps, overshoot), and it still draws as much rim.
  const dark = ([r, g, b]: RGB) => r + g + b < 200;
  expect(differ(a, ink), 'pencil against ink').toBeGreaterThan(1000);
  expect(count(a, dark), 'pencil dark pixels').toBeGreaterThan(count(ink, dark) * 0.5);
  expect(count(a, isInk)).toBeGreaterThan(4000);
  expect(errors).toEqual([]);
});
