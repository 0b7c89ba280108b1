/** Helpers of the browser tests: load the page with URL parameters, read the canvas's pixels. */
import { expect, type Page } from '@playwright/test';
import { PNG } from 'pngjs';

export { near } from '../utils/player-tones.js';

export type RGB = [number, number, number];

export interface Picture {
  png: PNG;
  width: number;
  height: number;
  /** The pixel at (x, y), rounded; outside the picture: undefined. */
  at(x: number, y: number): RGB | undefined;
}

export function decode(buffer: Buffer): Picture {
  const png = PNG.sync.read(buffer);
  const at = (x: number, y: number): RGB | undefined => {
    const xi = Math.round(x);
    const yi = Math.round(y);
    if (xi < 0 || yi < 0 || xi >= png.width || yi >= png.height) return undefined;
    const i = (yi * png.width + xi) * 4;
    return [png.data[i], png.data[i + 1], png.data[i + 2]];
  };
  return { png, width: png.width, height: png.height, at };
}

export const BACKGROUND: RGB = [0x20, 0x24, 0x2c];

export function isBackground([r, g, b]: RGB, background: RGB = BACKGROUND): boolean {
  return (
    Math.abs(r - background[0]) + Math.abs(g - background[1]) + Math.abs(b - background[2]) < 12
  );
}

/** Outline pixels (the outline is black; antialiased edges of it count while mostly black). */
export function isDark([r, g, b]: RGB): boolean {
  return r + g + b < 90;
}

export function isRed([r, g, b]: RGB): boolean {
  return r > g + 60 && r > b + 60;
}

export function isBlue([r, g, b]: RGB): boolean {
  return b > r + 50 && b > g + 30;
}

/** Collects the page's uncaught errors and console warnings, for the test to check at its end. */
export function watch(page: Page): { errors: string[]; warnings: string[] } {
  const errors: string[] = [];
  const warnings: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'warning') warnings.push(m.text());
  });
  return { errors, warnings };
}

/**
 * Loads the page with a query (e.g. `tones=3&frame=1`), waits until it reports ready and two
 * frames have drawn, and hides the status line (text over the canvas: fonts are not the test's
 * subject).
 */
export async function load(page: Page, query: string): Promise<void> {
  await page.goto(`/?${query}`);
  await expect(page.locator('body')).toHaveAttribute('data-status', 'ready', { timeout: 30_000 });
  await page.addStyleTag({
    content: '#status, [data-ui], .lil-gui { visibility: hidden; }',
  });
  await page.evaluate(
    () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))),
  );
}

/** The screen ellipse of an ellipsoidal surface: its bounding box's front face, projected. */
export async function ellipse(
  page: Page,
  surface: string,
): Promise<{ cx: number; cy: number; rx: number; ry: number }> {
  const c = await project(page, surface, 0.5, 0.5);
  const left = await project(page, surface, 0, 0.5);
  const right = await project(page, surface, 1, 0.5);
  const top = await project(page, surface, 0.5, 1);
  const bottom = await project(page, surface, 0.5, 0);
  return {
    cx: c.x,
    cy: c.y,
    rx: Math.abs(right.x - left.x) / 2,
    ry: Math.abs(bottom.y - top.y) / 2,
  };
}

/** Screenshot of the canvas, decoded. */
export async function picture(page: Page): Promise<Picture> {
  return decode(await page.locator('#view').screenshot());
}

/** Screen position of a point in a surface's bounding box (fractions of its size, three.js axes). */
export async function project(
  page: Page,
  surface: string,
  fx = 0.5,
  fy = 0.5,
  fz = 1,
): Promise<{ x: number; y: number }> {
  const p = await page.evaluate(([name, x, y, z]) => window.md3toon?.project(name, x, y, z), [
    surface,
    fx,
    fy,
    fz,
  ] as const);
  if (!p) throw new Error(`surface ${surface} is not in the scene`);
  return p;
}

/** How many pixels of the picture pass `test`, in the box [x0, x1] x [y0, y1] (default: all). */
export function count(
  pic: Picture,
  test: (c: RGB) => boolean,
  box = { x0: 0, y0: 0, x1: pic.width - 1, y1: pic.height - 1 },
): number {
  let n = 0;
  for (let y = Math.round(box.y0); y <= Math.round(box.y1); y++) {
    for (let x = Math.round(box.x0); x <= Math.round(box.x1); x++) {
      const c = pic.at(x, y);
      if (c && test(c)) n++;
    }
  }
  return n;
}

/** The distinct colours passing `test` in a box that cover at least `min` pixels each. */
export function tones(
  pic: Picture,
  test: (c: RGB) => boolean,
  box: { x0: number; y0: number; x1: number; y1: number },
  min: number,
): string[] {
  const histogram = new Map<string, number>();
  for (let y = Math.round(box.y0); y <= Math.round(box.y1); y++) {
    for (let x = Math.round(box.x0); x <= Math.round(box.x1); x++) {
      const c = pic.at(x, y);
      if (c && test(c)) histogram.set(c.join(','), (histogram.get(c.join(',')) ?? 0) + 1);
    }
  }
  return [...histogram].filter(([, n]) => n >= min).map(([c]) => c);
}

/**
 * Walking from (x, y) by `step` (-1: left, 1: right) to the first background pixel, the number
 * of dark pixels just before it: the outline's width across the rim there.
 */
export function rimRun(pic: Picture, x: number, y: number, step: -1 | 1): number {
  let xi = Math.round(x);
  for (;;) {
    const c = pic.at(xi + step, y);
    if (!c || isBackground(c)) break;
    xi += step;
  }
  let run = 0;
  for (let c = pic.at(xi, y); c && isDark(c); c = pic.at(xi, y)) {
    run++;
    xi -= step;
  }
  return run;
}

/** Centroid of the pixels passing `test` in a box. */
export function centroid(
  pic: Picture,
  test: (c: RGB) => boolean,
  box: { x0: number; y0: number; x1: number; y1: number },
): { x: number; y: number; n: number } {
  let sx = 0;
  let sy = 0;
  let n = 0;
  for (let y = Math.round(box.y0); y <= Math.round(box.y1); y++) {
    for (let x = Math.round(box.x0); x <= Math.round(box.x1); x++) {
      const c = pic.at(x, y);
      if (c && test(c)) {
        sx += x;
        sy += y;
        n++;
      }
    }
  }
  return { x: sx / n, y: sy / n, n };
}

export function median(values: number[]): number {
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}
