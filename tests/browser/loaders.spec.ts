/**
 * md3-toon's loaders in a three.js app of its own (tests/browser/pages/three-app.ts): the
 * README's first example textured by MD3Loader, and ContentLoader reading a player from the
 * 77 MB OpenArena pack by HTTP ranges, a few percent of its bytes.
 */
import { readFileSync } from 'node:fs';
import { expect, type Page, test } from '@playwright/test';
import { decodeTGA } from '../../src/formats/tga.js';
import { averageColor, buildRamp } from '../../src/toon/ramp.js';
import { OPENARENA_PK3 } from '../utils/openarena.js';
import { count, decode, near, type Picture, type RGB } from './pixels.js';

const TOONBOT = 'public/models/players/toonbot/';

/** The two tones of the ramp of a TGA's average colour, as the cel material draws them. */
function tonesOf(file: string): RGB[] {
  const image = decodeTGA(new Uint8Array(readFileSync(file)), file);
  const ramp = buildRamp(
    averageColor(image.data, image.width, image.height, { ignoreAlpha: true }),
  );
  const tones: RGB[] = [];
  for (let i = 0; i < ramp.length; i += 4) tones.push([ramp[i], ramp[i + 1], ramp[i + 2]]);
  return tones;
}

const isModel = ([r, g, b]: RGB): boolean => r + g + b > 30;
/** The fallback colour's tones: magenta. */
const isMagenta = ([r, g, b]: RGB): boolean => r > 2 * g + 40 && b > 2 * g + 40;

async function open(page: Page): Promise<void> {
  await page.goto('/tests/browser/pages/three-app.html');
  await page.waitForFunction(() => window.app !== undefined);
}

async function picture(page: Page): Promise<Picture> {
  return decode(await page.locator('#view').screenshot());
}

test('MD3Loader textures the model from its own shader names, as the README example shows', async ({
  page,
}) => {
  await open(page);
  const textured = await page.evaluate(() => window.app.md3('/models/players/toonbot/lower.md3'));
  expect(textured.looks).toEqual([
    'models/players/toonbot/legs.tga',
    'models/players/toonbot/hips.tga',
  ]);
  expect(textured.diagnostics).toEqual([]);
  const pic = await picture(page);
  const model = count(pic, isModel);
  expect(model, 'model pixels').toBeGreaterThan(2000);
  expect(count(pic, isMagenta), 'fallback pixels').toBe(0);
  const legs = tonesOf(`${TOONBOT}legs.tga`);
  const onScreen = count(pic, (c) => legs.some((t) => near(c, t)));
  expect(onScreen / model, "the legs texture's tones").toBeGreaterThan(0.3);

  // Without textures, the same model is the fallback colour.
  const bare = await page.evaluate(() =>
    window.app.md3('/models/players/toonbot/lower.md3', { textures: false }),
  );
  expect(bare.looks).toEqual([null, null]);
  const plain = await picture(page);
  expect(count(plain, isMagenta) / count(plain, isModel), 'fallback pixels').toBeGreaterThan(0.5);
});

test('ContentLoader reads sergei from the players pack by ranges: 5% of its bytes, textured', async ({
  page,
}) => {
  test.setTimeout(90_000);
  const pack = readFileSync(OPENARENA_PK3);
  let sent = 0;
  const ranges: string[] = [];
  await page.route(
    (url) => url.pathname === '/oa/pak2-players.pk3',
    async (route) => {
      const range = /^bytes=(\d+)-(\d+)$/.exec(route.request().headers().range ?? '');
      if (!range) {
        sent += pack.length;
        await route.fulfill({ body: pack, contentType: 'application/octet-stream' });
        return;
      }
      const start = Number(range[1]);
      const end = Math.min(Number(range[2]) + 1, pack.length);
      ranges.push(`${start}-${end - 1}`);
      sent += end - start;
      await route.fulfill({
        status: 206,
        body: pack.subarray(start, end),
        headers: {
          'content-type': 'application/octet-stream',
          'content-range': `bytes ${start}-${end - 1}/${pack.length}`,
        },
      });
    },
  );
  await open(page);
  const loaded = await page.evaluate(() => window.app.content('/oa/pak2-players.pk3#sergei'));
  expect(loaded.player).toBe(true);
  expect(loaded.name).toContain('sergei');
  console.log(`sergei by ranges: ${sent} of ${pack.length} bytes, ${ranges.length} ranges`);
  expect(sent / pack.length).toBeLessThan(0.05);
  expect(ranges.length).toBeGreaterThanOrEqual(3);
  expect(loaded.progress.length).toBeGreaterThan(1);
  const pic = await picture(page);
  expect(count(pic, isModel), 'model pixels').toBeGreaterThan(2000);
  expect(count(pic, isMagenta), 'fallback pixels').toBeLessThan(20);
  // One program per material variant, shared by the surfaces and parts: the cel material (its
  // alpha-tested surfaces, the hair, too: the test is a uniform) and the outline; none is left
  // once the player is disposed.
  expect(loaded.programs, 'programs').toBe(2);
  expect(loaded.programsAfterDispose, 'programs after dispose').toBe(0);
});
