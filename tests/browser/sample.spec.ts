import { expect, type Page, test } from '@playwright/test';
import { PNG } from 'pngjs';

type RGB = [number, number, number];

const BACKGROUND: RGB = [0x20, 0x24, 0x2c];
function isBackground([r, g, b]: RGB): boolean {
  return (
    Math.abs(r - BACKGROUND[0]) + Math.abs(g - BACKGROUND[1]) + Math.abs(b - BACKGROUND[2]) < 12
  );
}

async function canvasPixels(page: Page): Promise<{ png: PNG; at: (x: number, y: number) => RGB }> {
  const png = PNG.sync.read(await page.locator('#view').screenshot());
  const at = (x: number, y: number): RGB => {
    const i = (Math.round(y) * png.width + Math.round(x)) * 4;
    return [png.data[i], png.data[i + 1], png.data[i + 2]];
  };
  return { png, at };
}

/** Screen position of a point in a surface's bounding box (fractions of its size, three.js axes). */
async function centre(page: Page, surface: string, fy = 0.5): Promise<{ x: number; y: number }> {
  const p = await page.evaluate(([name, y]) => window.md3toon?.project(name, 0.5, y, 1), [
    surface,
    fy,
  ] as const);
  if (!p) throw new Error(`surface ${surface} is not in the scene`);
  return p;
}

test('the page renders the sample model with WebGL2', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-status', 'ready', { timeout: 30_000 });
  await expect(page.locator('#status')).toHaveText(
    /toonbot \(default\): 3 parts, 6 surfaces, 0 diagnostics/,
  );
  // The panel and information overlays are not this test's subject: hide them.
  await page.addStyleTag({ content: '[data-ui], .lil-gui { visibility: hidden; }' });
  // Freeze the animation at its start, so that the picture does not depend on timing.
  await page.evaluate(() => window.md3toon?.pause(0));

  const context = await page.evaluate(() => {
    const gl = window.md3toon?.renderer.getContext();
    return {
      webgl2: typeof WebGL2RenderingContext !== 'undefined' && gl instanceof WebGL2RenderingContext,
      lost: gl?.isContextLost() ?? true,
      renderer: gl ? String(gl.getParameter(gl.RENDERER)) : '',
    };
  });
  expect(context.webgl2).toBe(true);
  expect(context.lost).toBe(false);

  // The page reports ready once every texture has loaded; let two frames draw with them.
  await page.evaluate(
    () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))),
  );
  const { png, at } = await canvasPixels(page);

  // Background in the corners.
  for (const [x, y] of [
    [2, 2],
    [png.width - 3, 2],
  ]) {
    expect(at(x, y)).toEqual([0x20, 0x24, 0x2c]);
  }

  // Model colours where the model is: red torso, blue legs, yellow head.
  // Below the yellow chest emblem.
  const t = await centre(page, 'u_torso', 0.3);
  const torso = at(t.x, t.y);
  expect(torso[0], `torso pixel ${torso}`).toBeGreaterThan(torso[1] + 60);
  expect(torso[0]).toBeGreaterThan(torso[2] + 60);
  // The visor covers the head's centre: sample near the top of the head.
  const head = await centre(page, 'h_head', 0.85);
  const headPixel = at(head.x, head.y);
  expect(headPixel[0], `head pixel ${headPixel}`).toBeGreaterThan(headPixel[2] + 60);
  expect(headPixel[1]).toBeGreaterThan(headPixel[2] + 40);
  const legs = await centre(page, 'l_legs');
  // Between the legs is background; sample the left leg (viewer's right) at the same height.
  let bluest = 0;
  for (let dx = -40; dx <= 40; dx++) {
    const [r, g, b] = at(legs.x + dx, legs.y);
    if (b > r + 50 && b > g + 30) bluest++;
  }
  expect(bluest, 'blue leg pixels on the legs row').toBeGreaterThan(6);

  // Cel shading: the torso shows two tones of one colour (lit and shadow), not a gradient.
  const row: RGB[] = [];
  for (let x = 0; x < png.width; x++) row.push(at(x, t.y));
  const reds = row.filter(([r, g, b]) => r > g + 60 && r > b + 60);
  const distinct = new Set(reds.map((c) => c.join(',')));
  expect(
    distinct.size,
    `torso tones on row ${t.y}: ${[...distinct].join(' ')}`,
  ).toBeLessThanOrEqual(6);

  // Outline: walking out from the torso's centre, the last pixels before the background are
  // dark (the rim), on both sides.
  for (const step of [-1, 1]) {
    let x = Math.round(t.x);
    while (x > 0 && x < png.width - 1 && !isBackground(at(x, t.y))) x += step;
    const rim = [1, 2, 3].map((k) => at(x - step * k, t.y));
    expect(
      rim.some(([r, g, b]) => r + g + b < 90),
      `rim pixels left of ${x}: ${rim.map((c) => c.join(',')).join(' ')}`,
    ).toBe(true);
  }

  // Most of the picture is model, not background: count non-background pixels.
  let model = 0;
  for (let i = 0; i < png.data.length; i += 4) {
    if (
      Math.abs(png.data[i] - 0x20) +
        Math.abs(png.data[i + 1] - 0x24) +
        Math.abs(png.data[i + 2] - 0x2c) >
      30
    )
      model++;
  }
  expect(model / (png.width * png.height)).toBeGreaterThan(0.08);
  expect(errors).toEqual([]);
});
