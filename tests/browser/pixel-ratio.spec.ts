import { expect, type Page, test } from '@playwright/test';
import { decode, load, median, project, rimRun, watch } from './pixels.js';

/** The torso's left rim run, in device pixels, from a device-scale screenshot. */
async function rim(page: Page, ratio: number): Promise<number> {
  const pic = decode(await page.locator('#view').screenshot({ scale: 'device' }));
  expect(pic.width).toBe(320 * ratio);
  const runs: number[] = [];
  for (const fy of [0.2, 0.25, 0.3, 0.35, 0.4, 0.45]) {
    const p = await project(page, 'u_torso', 0.5, fy);
    runs.push(rimRun(pic, p.x * ratio, Math.round(p.y * ratio), -1));
  }
  return median(runs);
}

test('outline width is in CSS pixels: twice the device pixels at pixel ratio 2', async ({
  browser,
}) => {
  const runs: number[] = [];
  for (const ratio of [1, 2]) {
    const context = await browser.newContext({
      viewport: { width: 320, height: 320 },
      deviceScaleFactor: ratio,
    });
    const page = await context.newPage();
    const { errors } = watch(page);
    await load(page, 'width=3&frame=1');
    runs.push(await rim(page, ratio));
    expect(errors).toEqual([]);
    await context.close();
  }
  // The visible rim is the width asked for outside the silhouette: 3 and 6 device pixels (a
  // pixel more where the torso's rim runs at a slant across the scan line).
  console.log(`rim runs ${runs}`);
  expect(runs[0], `rim runs ${runs}`).toBeGreaterThanOrEqual(2);
  expect(runs[0]).toBeLessThanOrEqual(4);
  expect(Math.abs(runs[1] - 2 * runs[0]), `rim runs ${runs} (device pixels)`).toBeLessThanOrEqual(
    1.5,
  );
});
