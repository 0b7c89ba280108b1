/**
 * Assembled OpenArena players rendered from the real pk3 (served to the page as one archive,
 * never extracted): cel-shaded from each surface's texture colour, and sketched.
 */
import { readFileSync } from 'node:fs';
import { expect, type Page, test } from '@playwright/test';
import { zipSync } from 'fflate';
import { VirtualFS } from '../../src/formats/vfs.js';
import { OPENARENA_PK3 } from '../utils/openarena.js';
import { litTones as playerTones } from '../utils/player-tones.js';
import {
  count,
  decode,
  isBackground,
  isDark,
  load,
  near,
  type Picture,
  type RGB,
} from './pixels.js';

const PACK_URL = '/content/pak2-players.pk3';

async function servePack(page: Page): Promise<void> {
  const body = readFileSync(OPENARENA_PK3);
  // By path: a glob could also match the page's own URL, whose query names the pack.
  await page.route(
    (url) => url.pathname === PACK_URL,
    (route) => route.fulfill({ body, contentType: 'application/octet-stream' }),
  );
}

async function litTones(player: string): Promise<Map<string, RGB>> {
  const vfs = new VirtualFS();
  vfs.addPK3(new Uint8Array(readFileSync(OPENARENA_PK3)), 'pak2-players.pk3');
  return playerTones(vfs, player);
}

async function canvas(page: Page): Promise<Picture> {
  return decode(await page.locator('#view').screenshot());
}

test('sergei from the pk3, cel-shaded: the colours of his textures, outlined', async ({ page }) => {
  test.setTimeout(120_000);
  await servePack(page);
  await load(page, `model=${PACK_URL}&player=sergei&time=0`);
  await expect(page.locator('#status')).toHaveText(/sergei \(default\): 3 parts/);
  await expect(page.locator('#view')).toHaveScreenshot('player-sergei-cel.png', {
    maxDiffPixels: 30,
  });
  const pic = await canvas(page);
  const model = count(pic, (c) => !isBackground(c));
  expect(model, 'model pixels').toBeGreaterThan(4000);
  expect(count(pic, isDark), 'outline pixels').toBeGreaterThan(400);
  // The lit tone of several surfaces' own texture colours is on screen.
  const tones = await litTones('sergei');
  const shown = [...tones].filter(([, tone]) => count(pic, (c) => near(c, tone)) >= 30);
  expect(
    shown.length,
    `lit tones on screen: ${shown.map(([n]) => n).join(', ')}`,
  ).toBeGreaterThanOrEqual(3);
});

test('major from the pk3, sketched with the outline; a bad player name is an error', async ({
  page,
}) => {
  test.setTimeout(120_000);
  await servePack(page);
  await load(page, `model=${PACK_URL}&player=major&time=0&mode=sketch&buckets=4`);
  await expect(page.locator('#view')).toHaveScreenshot('player-major-sketch.png', {
    maxDiffPixels: 30,
  });
  const pic = await canvas(page);
  const model = count(pic, (c) => !isBackground(c));
  expect(model, 'model pixels').toBeGreaterThan(4000);
  // Pencil on paper: light paper, grey strokes, black outline.
  const paper = count(pic, (c) => c[0] + c[1] + c[2] > 3 * 200 && !isBackground(c));
  const strokes = count(
    pic,
    (c) => !isBackground(c) && c[0] + c[1] + c[2] <= 3 * 200 && !isDark(c),
  );
  expect(paper / model, 'paper').toBeGreaterThan(0.1);
  expect(strokes / model, 'strokes').toBeGreaterThan(0.05);
  expect(count(pic, isDark), 'outline pixels').toBeGreaterThan(400);

  await page.goto(`/?model=${PACK_URL}&player=sarge`);
  await expect(page.locator('body')).toHaveAttribute('data-status', 'error', { timeout: 30_000 });
  await expect(page.locator('#status')).toHaveText(/no player "sarge": the content has assassin/);
});

/**
 * Serves /content/statues.pk3: two of sergei's parts under another folder, so no player and
 * two models (a.md3 his upper body, b.md3 his head).
 */
async function serveStatues(page: Page): Promise<void> {
  const vfs = new VirtualFS();
  vfs.addPK3(readFileSync(OPENARENA_PK3), 'pak2-players.pk3');
  const upper = await vfs.read('models/players/sergei/upper.md3');
  const head = await vfs.read('models/players/sergei/head.md3');
  const body = Buffer.from(
    zipSync({ 'models/mapobjects/statue/b.md3': head, 'models/mapobjects/statue/a.md3': upper }),
  );
  await page.route(
    (url) => url.pathname === '/content/statues.pk3',
    (route) => route.fulfill({ body, contentType: 'application/octet-stream' }),
  );
}

test('a pk3 of models and no player, from the URL: its first model, as a drop shows it', async ({
  page,
}) => {
  await serveStatues(page);
  await load(page, 'model=/content/statues.pk3&frame=0');
  expect(await page.evaluate(() => window.md3toon?.viewer.shown?.label)).toBe(
    'models/mapobjects/statue/a.md3',
  );
  const pic = decode(await page.locator('#view').screenshot());
  expect(
    count(pic, (c) => !isBackground(c)),
    'model pixels',
  ).toBeGreaterThan(2000);
  expect(count(pic, isDark), 'outline pixels').toBeGreaterThan(100);
});

test('model=x.pk3#path.md3 shows that model of the archive', async ({ page }) => {
  await serveStatues(page);
  await load(
    page,
    `model=${encodeURIComponent('/content/statues.pk3#models/mapobjects/statue/b.md3')}&frame=0`,
  );
  expect(await page.evaluate(() => window.md3toon?.viewer.shown?.label)).toBe(
    'models/mapobjects/statue/b.md3',
  );
  expect(
    count(decode(await page.locator('#view').screenshot()), (c) => !isBackground(c)),
  ).toBeGreaterThan(500);
});
