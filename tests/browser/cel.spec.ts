/**
 * Screenshot tests of the cel shading and outlines, one page load per configuration (URL
 * parameters, see src/view/settings.ts), several configurations per test to keep the run short.
 * Every picture is frozen with `frame=`, compared with its committed baseline
 * (tests/browser/__screenshots__/), and also checked for its content, so that a baseline
 * regenerated from a broken picture does not pass unnoticed.
 */
import { expect, type Page, test } from '@playwright/test';
import {
  centroid,
  count,
  decode,
  ellipse,
  isBlue,
  isDark,
  isRed,
  load,
  median,
  type Picture,
  project,
  rimRun,
  tones,
  watch,
} from './pixels.js';

/** The canvas, decoded, after it matched the baseline `name`. */
async function shot(page: Page, name: string): Promise<Picture> {
  await expect(page.locator('#view')).toHaveScreenshot(name, { maxDiffPixels: 30 });
  return decode(await page.locator('#view').screenshot());
}

/** The torso's inner box: well inside its screen ellipse, clear of the rim and its outline. */
async function torsoInterior(page: Page, scale = 0.45) {
  const e = await ellipse(page, 'u_torso');
  return {
    x0: e.cx - e.rx * scale,
    x1: e.cx + e.rx * scale,
    y0: e.cy - e.ry * scale,
    y1: e.cy + e.ry * scale,
  };
}

/** Distinct red tones of the torso that cover at least 20 pixels each (antialiasing does not). */
async function torsoTones(page: Page, pic: Picture): Promise<string[]> {
  return tones(pic, isRed, await torsoInterior(page, 0.7), 20);
}

/**
 * The outline's width on the torso's left rim (the side clear of the arms): the median dark run
 * over rows in its lower half, below the raised arm.
 */
async function torsoRim(page: Page, pic: Picture): Promise<number> {
  const runs: number[] = [];
  for (const fy of [0.2, 0.25, 0.3, 0.35, 0.4, 0.45]) {
    const p = await project(page, 'u_torso', 0.5, fy);
    runs.push(rimRun(pic, p.x, Math.round(p.y), -1));
  }
  return median(runs);
}

test('cel tones: two and three tones on the torso; invalid parameters are ignored', async ({
  page,
}) => {
  const { errors, warnings } = watch(page);

  await load(page, 'tones=2&frame=1');
  const two = await shot(page, 'tones-2.png');
  const twoTones = await torsoTones(page, two);
  expect(twoTones, `2-tone torso: ${twoTones.join(' ')}`).toHaveLength(2);

  await load(page, 'tones=3&frame=1');
  const three = await shot(page, 'tones-3.png');
  const threeTones = await torsoTones(page, three);
  expect(threeTones.length, `3-tone torso: ${threeTones.join(' ')}`).toBeGreaterThanOrEqual(3);
  // The lit tone is the same colour; the extra tone is a new, darker one.
  expect(threeTones).toContain(twoTones.sort()[1]);

  // Bad values fall back to the defaults with a warning each; the page still renders.
  await load(page, 'tones=9&width=abc&outline=dashed&bogus=1&frame=1');
  const params = await page.evaluate(() => window.md3toon?.params);
  expect(params).toMatchObject({ tones: 2, outlineWidth: 3, outline: 'backface', frame: 1 });
  expect(warnings.filter((w) => w.startsWith('md3-toon:'))).toHaveLength(4);
  expect(await torsoTones(page, decode(await page.locator('#view').screenshot()))).toHaveLength(2);

  expect(errors).toEqual([]);
});

test('outline widths 1, 3 and 6 px: dark rims, wider for wider lines', async ({ page }) => {
  const { errors } = watch(page);
  const rims: number[] = [];
  const darks: number[] = [];
  for (const width of [1, 3, 6]) {
    await load(page, `width=${width}&frame=1`);
    const pic = await shot(page, `outline-width-${width}.png`);
    const rim = await torsoRim(page, pic);
    expect(rim, `${width} px outline: rim run`).toBeGreaterThanOrEqual(1);
    expect(rim).toBeLessThanOrEqual(width + 3);
    rims.push(rim);
    darks.push(count(pic, isDark));
    // The lines stay on the rim: the torso's interior has no dark pixel.
    expect(count(pic, isDark, await torsoInterior(page))).toBe(0);
  }
  expect(rims[0], `rim runs ${rims}`).toBeLessThan(rims[1]);
  expect(rims[1], `rim runs ${rims}`).toBeLessThan(rims[2]);
  expect(darks[0], `dark pixels ${darks}`).toBeLessThan(darks[1]);
  expect(darks[1], `dark pixels ${darks}`).toBeLessThan(darks[2]);
  expect(errors).toEqual([]);
});

test('outline modes: backface and silhouette both draw the rim, not the interior', async ({
  page,
}) => {
  const { errors } = watch(page);
  const pictures: Picture[] = [];
  for (const mode of ['backface', 'silhouette']) {
    await load(page, `outline=${mode}&width=3&frame=1`);
    const pic = await shot(page, `outline-${mode}.png`);
    pictures.push(pic);
    expect(await torsoRim(page, pic), `${mode}: rim run`).toBeGreaterThanOrEqual(2);
    expect(count(pic, isDark, await torsoInterior(page)), `${mode}: dark inside`).toBe(0);
  }
  // Silhouette mode also draws crease edges (60 degrees): the flat feet get lines across them
  // that back faces do not draw. Count dark pixels inside the feet (blue within 3 px above and
  // below), on the legs' bottom fifth.
  const a = await project(page, 'l_legs', 0, 0.2);
  const b = await project(page, 'l_legs', 1, 0);
  const box = { x0: Math.min(a.x, b.x), x1: Math.max(a.x, b.x), y0: a.y, y1: b.y };
  const inside = (pic: Picture) => {
    let n = 0;
    for (let y = Math.round(box.y0); y <= Math.round(box.y1); y++) {
      for (let x = Math.round(box.x0); x <= Math.round(box.x1); x++) {
        const blue = (dy: number[]) => dy.some((d) => isBlue(pic.at(x, y + d) ?? [0, 0, 0]));
        if (isDark(pic.at(x, y) ?? [255, 255, 255]) && blue([-1, -2, -3]) && blue([1, 2, 3])) n++;
      }
    }
    return n;
  };
  const [backface, silhouette] = pictures.map(inside);
  expect(silhouette, `dark pixels inside the feet: backface ${backface}`).toBeGreaterThan(
    backface + 10,
  );
  expect(errors).toEqual([]);
});

test('normals from the file and computed: the same cel look', async ({ page }) => {
  const { errors } = watch(page);
  const pictures: Picture[] = [];
  const toneSets: string[][] = [];
  for (const normals of ['file', 'computed']) {
    await load(page, `normals=${normals}&frame=1`);
    const pic = await shot(page, `normals-${normals}.png`);
    pictures.push(pic);
    toneSets.push((await torsoTones(page, pic)).sort());
    expect(await torsoRim(page, pic), `${normals}: rim run`).toBeGreaterThanOrEqual(2);
  }
  // Same ramp, same two tones; the tone boundaries move a little (the sample's file normals are
  // the analytic ellipsoid normals, so computed ones differ only slightly).
  expect(toneSets[0]).toHaveLength(2);
  expect(toneSets[1]).toEqual(toneSets[0]);
  const [a, b] = pictures;
  let differ = 0;
  for (let i = 0; i < a.png.data.length; i += 4) {
    if (a.png.data.readUInt32BE(i) !== b.png.data.readUInt32BE(i)) differ++;
  }
  expect(differ, 'pixels that differ between file and computed normals').toBeGreaterThan(0);
  expect(errors).toEqual([]);
});

test('animation frames 2 and 3, and midway 2.5: the legs swing through', async ({ page }) => {
  const { errors } = watch(page);
  // The sample's walk frames 1-4 swing the legs by 28 degrees times sin(22.5, 112.5, 202.5,
  // 292.5 degrees): frames 2 and 3 are far apart (+26 and -11 degrees).
  const legs: { left: number; right: number }[] = [];
  const pictures: Picture[] = [];
  for (const frame of ['2', '3', '2.5']) {
    await load(page, `frame=${frame}`);
    const pic = await shot(page, `frame-${frame.replace('.', '-')}.png`);
    pictures.push(pic);
    const hips = await project(page, 'l_hips', 0.5, 0);
    const below = { x0: 0, x1: pic.width - 1, y0: hips.y, y1: pic.height - 1 };
    const all = centroid(pic, isBlue, below);
    expect(all.n, `blue leg pixels at frame ${frame}`).toBeGreaterThan(500);
    legs.push({
      left: centroid(pic, isBlue, { ...below, x1: all.x }).x,
      right: centroid(pic, isBlue, { ...below, x0: all.x }).x,
    });
  }
  const [a, b, mid] = legs;
  const between = (v: number, p: number, q: number) =>
    v > Math.min(p, q) + 0.5 && v < Math.max(p, q) - 0.5;
  const where = `legs (x of each leg's centroid): ${JSON.stringify(legs)}`;
  expect(Math.abs(a.left - b.left), where).toBeGreaterThan(4);
  expect(between(mid.left, a.left, b.left), where).toBe(true);
  expect(between(mid.right, a.right, b.right), where).toBe(true);
  // The midway picture is neither end frame.
  for (const end of [pictures[0], pictures[1]]) {
    let differ = 0;
    for (let i = 0; i < end.png.data.length; i += 4) {
      if (end.png.data.readUInt32BE(i) !== pictures[2].png.data.readUInt32BE(i)) differ++;
    }
    expect(differ).toBeGreaterThan(200);
  }
  expect(errors).toEqual([]);
});
