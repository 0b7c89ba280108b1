/**
 * The drag-and-drop viewer: drops through a synthetic DataTransfer, the catalogue, the panel's
 * effect on the picture, the settings in the URL hash, errors that keep the previous model, and
 * the PNG snapshot.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { expect, type Page, test } from '@playwright/test';
import { PNG } from 'pngjs';
import { gameFolderFiles, partialPlayersPk3 } from '../repro/fixtures.js';
import { OPENARENA_PK3 } from '../utils/openarena.js';
import { count, decode, isBackground, isDark, isRed, load, type Picture, tones } from './pixels.js';

const SAMPLE = fileURLToPath(new URL('../../public/models/players/toonbot/', import.meta.url));

/** Drops files (served to the page at /drop/NAME) on the page as one DataTransfer. */
async function drop(page: Page, files: Record<string, Buffer>): Promise<void> {
  for (const [name, body] of Object.entries(files)) {
    await page.route(
      (url) => url.pathname === `/drop/${name}`,
      (route) => route.fulfill({ body, contentType: 'application/octet-stream' }),
    );
  }
  await page.evaluate(async (names) => {
    const transfer = new DataTransfer();
    for (const name of names) {
      const bytes = await (await fetch(`/drop/${name}`)).arrayBuffer();
      transfer.items.add(new File([bytes], name));
    }
    window.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true }));
  }, Object.keys(files));
}

async function ready(page: Page, text: RegExp): Promise<void> {
  await expect(page.locator('#status')).toHaveText(text, { timeout: 60_000 });
  await expect(page.locator('body')).toHaveAttribute('data-status', 'ready');
  await page.evaluate(() => window.md3toon?.pause(0));
  await page.evaluate(
    () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))),
  );
}

async function canvas(page: Page): Promise<Picture> {
  return decode(await page.locator('#view').screenshot());
}

function modelPixels(pic: Picture): number {
  return count(pic, (c) => !isBackground(c));
}

function differ(a: Picture, b: Picture): number {
  let n = 0;
  for (let i = 0; i < a.png.data.length; i += 4) {
    if (a.png.data.readUInt32BE(i) !== b.png.data.readUInt32BE(i)) n++;
  }
  return n;
}

test('drop one .md3, then a player folder set; a corrupt file keeps what was shown', async ({
  page,
}) => {
  test.setTimeout(120_000);
  await load(page, '');
  // One bare model.
  await drop(page, { 'head.md3': readFileSync(`${SAMPLE}head.md3`) });
  await ready(page, /head\.md3: ready/);
  const head = await canvas(page);
  expect(modelPixels(head)).toBeGreaterThan(1500);

  // A player's files, loose: mounted as a player folder, textured from its skin.
  const files: Record<string, Buffer> = {};
  for (const name of [
    'lower.md3',
    'upper.md3',
    'head.md3',
    'lower_default.skin',
    'upper_default.skin',
    'head_default.skin',
    'animation.cfg',
  ]) {
    files[name] = readFileSync(`${SAMPLE}${name}`);
  }
  await drop(page, files);
  await ready(page, /dropped \(default\): ready/);
  const player = await canvas(page);
  expect(modelPixels(player)).toBeGreaterThan(1500);
  // All three parts, six surfaces, not the one head.
  await expect(page.locator('#info')).toContainText(/6 surfaces/);
  expect(differ(player, head)).toBeGreaterThan(1000);

  // A corrupt file: its error in the page, the player still on screen, the page still working.
  await drop(page, { 'broken.md3': readFileSync(`${SAMPLE}head.md3`).subarray(0, 300) });
  await expect(page.locator('#status')).toHaveText(/broken\.md3: .*header/, { timeout: 30_000 });
  await expect(page.locator('body')).toHaveAttribute('data-status', 'error');
  await page.evaluate(() => window.md3toon?.render());
  expect(differ(await canvas(page), player)).toBeLessThan(50);
});

test("the page's still picture is the screenshot's pixels, read back without a stall", async ({
  page,
}) => {
  await load(page, '');
  // The CLI's picture: the frames stopped, drawn once, read back behind the draw and encoded.
  const shown = await page.evaluate(() => window.md3toon!.picture({ png: true }));
  const own = decode(Buffer.from(shown.png!, 'base64'));
  // What the compositor shows of that frame (the loop is stopped: it stays on screen).
  const screen = await canvas(page);
  expect([own.png.width, own.png.height]).toEqual([screen.png.width, screen.png.height]);
  expect(differ(own, screen)).toBe(0);
  expect(modelPixels(own)).toBeGreaterThan(2000);
  expect(shown.coverage).toBeGreaterThan(0.02);
  expect(shown.coverage).toBeCloseTo(modelPixels(own) / (own.png.width * own.png.height), 1);
});

test('drop the real pk3, pick a player from the catalogue', async ({ page }) => {
  test.setTimeout(180_000);
  await load(page, '');
  await page.addStyleTag({ content: '[data-ui] { visibility: visible !important; }' });
  await drop(page, { 'pak2-players.pk3': readFileSync(OPENARENA_PK3) });
  await ready(page, /assassin \(default\): ready/);
  await expect(page.locator('#catalogue button[data-player]')).toHaveCount(12);
  await page.locator('#catalogue button[data-player="sergei"]').click();
  await ready(page, /sergei \(default\): ready/);
  await page.addStyleTag({ content: '[data-ui], .lil-gui { visibility: hidden; }' });
  const pic = await canvas(page);
  expect(modelPixels(pic)).toBeGreaterThan(3000);
  expect(count(pic, isDark)).toBeGreaterThan(300);
  await expect(page.locator('#info')).toContainText(/surfaces, \d+ vertices/);
});

test('a frame first drawn later is sent to the GPU then: the same picture as a page that starts on it', async ({
  page,
}) => {
  // Each surface sends only the frames it has drawn (FrameUploads): loading the sample (7 frames)
  // at frame 1 sends frames 1 and 2 and those its framing poses, not 4 and 5; they go when frame 4
  // is asked for. Frames never sent would be zeros on the GPU: a collapsed model.
  await load(page, 'frame=1');
  const first = await canvas(page);
  await page.evaluate(() => {
    window.md3toon!.params.frame = 4;
  });
  await page.evaluate(
    () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))),
  );
  const later = await canvas(page);
  expect(differ(first, later)).toBeGreaterThan(500);
  const fresh = await page.context().newPage();
  await load(fresh, 'frame=4');
  expect(differ(await canvas(fresh), later)).toBeLessThan(30);
  // Both frames whole: the standing sample covers about 17,000 pixels, collapsed about 3,000.
  expect(modelPixels(first)).toBeGreaterThan(10_000);
  expect(modelPixels(later)).toBeGreaterThan(modelPixels(first) * 0.8);
  await fresh.close();
});

test('panel settings change the picture as they should, and live in a link', async ({ page }) => {
  test.setTimeout(120_000);
  await load(page, 'frame=1');
  const thin = await canvas(page);
  // A wider outline through the settings, as the panel sets them: more dark pixels.
  await page.evaluate(async () => {
    const md3 = window.md3toon!;
    md3.params.outlineWidth = 8;
    await md3.viewer.rebuild();
  });
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => done(null))));
  const wide = await canvas(page);
  expect(count(wide, isDark)).toBeGreaterThan(count(thin, isDark) * 1.5);

  // The panel's own controls: mode to sketch (paper-white pixels appear), then the hash.
  await page.addStyleTag({ content: '.lil-gui { visibility: visible !important; }' });
  await page.locator('.lil-gui.lil-root > .lil-title').click();
  const mode = page
    .locator('.lil-controller')
    .filter({ has: page.locator('.lil-name', { hasText: /^Mode$/ }) })
    .locator('select');
  await mode.selectOption('sketch');
  await expect.poll(() => page.evaluate(() => window.location.hash)).toMatch(/mode=sketch/);
  const hash = await page.evaluate(() => window.location.hash);
  expect(hash).toMatch(/outline-width=8/);
  await page.addStyleTag({ content: '.lil-gui { visibility: hidden !important; }' });
  await page.waitForTimeout(500);
  await page.evaluate(() => window.md3toon?.render());
  const sketched = await canvas(page);
  const paper = (p: Picture) => count(p, (c) => c[0] > 200 && c[1] > 195 && c[2] > 180);
  expect(paper(sketched)).toBeGreaterThan(paper(wide) + 500);

  // The shared link in a fresh page gives the same picture.
  const fresh = await page.context().newPage();
  await load(fresh, `frame=1${hash}`);
  expect(differ(await canvas(fresh), sketched)).toBeLessThan(30);
  await fresh.close();
});

test('a pack of partial players: every one listed, the incomplete marked, the first that loads shown', async ({
  page,
}) => {
  // "aaa" has models but no skins (drawn with the models' own shaders); "bbb" has no head.md3;
  // "ccc" has only a red skin, not the default one.
  const pack = Buffer.from(partialPlayersPk3());
  await load(page, '');
  await drop(page, { 'partial.pk3': pack });
  await ready(page, /aaa \(default\): ready/);
  const items = page.locator('#catalogue li');
  await expect(items.filter({ hasText: 'aaa (no skins)' })).toHaveCount(1);
  await expect(page.locator('#catalogue button[data-player="aaa"]')).toHaveAttribute(
    'data-incomplete',
    '',
  );
  await expect(page.locator('#catalogue li.incomplete')).toHaveText(
    /models\/players\/bbb\/: no head\.md3, so no player/,
  );
  await expect(items.filter({ hasText: 'ccc (red)' })).toHaveCount(1);
  expect(modelPixels(await canvas(page))).toBeGreaterThan(300);
  // ccc loads with the skin it has.
  await page.addStyleTag({ content: '[data-ui] { visibility: visible !important; }' });
  await page.locator('#catalogue button[data-player="ccc"]').click();
  await ready(page, /ccc \(red\): ready/);
  await page.addStyleTag({ content: '[data-ui], .lil-gui { visibility: hidden !important; }' });
  // The red skin's texture on screen.
  expect(count(await canvas(page), isRed)).toBeGreaterThan(200);
});

test('a whole game folder dropped: its packs stacked, the patch and the loose texture win', async ({
  page,
}) => {
  // baseq3/ with pak0 (player base, blue skin.tga), pak1 (a patch: base's legs again), more
  // packs, a .pk3dir (base's head skin: a green face.tga) and a loose red skin.tga over all.
  const files = Object.fromEntries(
    gameFolderFiles().map((f) => [f.path, Buffer.from(f.bytes ?? new Uint8Array())]),
  );
  await load(page, '');
  await drop(page, files);
  await ready(page, /base \(default\): ready/);
  const sources = await page.evaluate(() => {
    const source = window.md3toon?.viewer.source;
    const vfs = source?.kind === 'content' ? source.content.vfs : undefined;
    return ['lower.md3', 'upper.md3', 'head_default.skin', 'skin.tga'].map((f) =>
      vfs?.sourceOf(`models/players/base/${f}`),
    );
  });
  // The loose files are the drop's own layer, labelled as the drop is.
  expect(sources).toEqual(['baseq3/pak1.pk3', 'baseq3/pak0.pk3', 'baseq3/zz.pk3dir', '7 files']);
  const pic = await canvas(page);
  // The loose red skin.tga on legs and torso (not pak0's blue), the .pk3dir's green face.
  expect(count(pic, isRed)).toBeGreaterThan(300);
  expect(count(pic, ([r, g, b]) => g > 120 && g > r + 40 && g > b + 40)).toBeGreaterThan(30);
  expect(count(pic, ([r, g, b]) => b > 150 && b > r + 60 && b > g + 60)).toBeLessThan(20);
});

test('save a PNG of the requested size, transparent when asked', async ({ page }) => {
  await load(page, 'frame=1');
  const png = await page.evaluate(async () => {
    const blob = await window.md3toon!.snapshot(640, 480, true);
    return Array.from(new Uint8Array(await blob.arrayBuffer()));
  });
  const image = PNG.sync.read(Buffer.from(png));
  expect([image.width, image.height]).toEqual([640, 480]);
  let clear = 0;
  let opaque = 0;
  for (let i = 3; i < image.data.length; i += 4) {
    if (image.data[i] === 0) clear++;
    if (image.data[i] === 255) opaque++;
  }
  // Transparent around the model, opaque on it.
  expect(clear).toBeGreaterThan(640 * 480 * 0.5);
  expect(opaque).toBeGreaterThan(5000);
});

test('modes, per-fragment shading, debug views, light dragging and keys each change the picture', async ({
  page,
}) => {
  test.setTimeout(180_000);
  await load(page, 'frame=1');
  const base = await canvas(page);
  const set = async (change: string) => {
    await page.evaluate(async (code) => {
      const md3 = window.md3toon!;
      new Function('md3', code)(md3);
      await md3.viewer.rebuild();
      md3.viewer.applyDebug();
      md3.render();
    }, change);
    return canvas(page);
  };
  const greenish = (p: Picture) => count(p, (c) => c[1] > c[0] + 40 && c[1] > 120);
  // Normals as colours: the sample's red torso and blue legs give way to normal colours.
  const normals = await set("md3.params.mode = 'normals'");
  expect(greenish(normals)).toBeGreaterThan(greenish(base) + 500);
  // Plain: textures unshaded, so fewer distinct dark tones than cel's two.
  const plain = await set("md3.params.mode = 'plain'");
  expect(differ(plain, base)).toBeGreaterThan(500);
  // Unshaded: the red torso in one tone instead of cel's lit and shaded two.
  const all = { x0: 0, y0: 0, x1: base.width - 1, y1: base.height - 1 };
  expect(tones(base, isRed, all, 40).length).toBeGreaterThanOrEqual(2);
  expect(tones(plain, isRed, all, 40).length).toBeLessThan(tones(base, isRed, all, 40).length);
  // Per-fragment dot(N, L): the tone boundary moves.
  const fragment = await set("md3.params.mode = 'cel'; md3.params.shade = 'fragment'");
  expect(differ(fragment, base)).toBeGreaterThan(50);
  // Wireframe: triangle edges instead of filled surfaces (at this size the small sample's
  // edges still cover most of it, so the check is that the picture changed a lot).
  const wire = await set("md3.params.shade = 'vertex'; md3.viewer.debug.wireframe = true");
  expect(differ(wire, base)).toBeGreaterThan(1000);
  // Bounds: a yellow box around the model.
  const bounds = await set('md3.viewer.debug.wireframe = false; md3.viewer.debug.bounds = true');
  const yellow = (p: Picture) => count(p, (c) => c[0] > 200 && c[1] > 200 && c[2] < 80);
  expect(yellow(bounds)).toBeGreaterThan(yellow(base) + 100);
  await set('md3.viewer.debug.bounds = false');

  // Shift-drag moves the light: a new direction in the settings, another picture.
  const before = await page.evaluate(() => [...window.md3toon!.params.light]);
  const box = (await page.locator('#view').boundingBox())!;
  await page.keyboard.down('Shift');
  await page.mouse.move(box.x + 100, box.y + 160);
  await page.mouse.down();
  await page.mouse.move(box.x + 220, box.y + 120, { steps: 5 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  const after = await page.evaluate(() => [...window.md3toon!.params.light]);
  expect(after).not.toEqual(before);
  await page.evaluate(() => window.md3toon?.render());
  expect(differ(await canvas(page), base)).toBeGreaterThan(100);

  // Keys: 2 is sketch mode, kept in the hash.
  await page.keyboard.press('2');
  await expect.poll(() => page.evaluate(() => window.location.hash)).toMatch(/mode=sketch/);
});

test('the catalogue of the real pk3 shows the players with their icons', async ({ page }) => {
  test.setTimeout(180_000);
  await load(page, '');
  await page.addStyleTag({ content: '[data-ui] { visibility: visible !important; }' });
  await drop(page, { 'pak2-players.pk3': readFileSync(OPENARENA_PK3) });
  await ready(page, /assassin \(default\): ready/);
  await expect(page.locator('#catalogue button[data-player] canvas.icon')).toHaveCount(12, {
    timeout: 30_000,
  });
});

test('every panel control that draws changes the picture', async ({ page }) => {
  test.setTimeout(300_000);
  await load(page, 'frame=1');
  await page.addStyleTag({ content: '.lil-gui { visibility: hidden !important; }' });
  // Each control set through lil-gui (setValue fires its onChange, as a click would), the model
  // rebuilt, the picture compared with the one before. Controls that do not draw at a fixed
  // frame (play, speed, interpolation, time, skin and LOD of the one-skin sample, weapon,
  // auto-rotate) and the buttons are left out.
  const changes: [string, unknown][] = [
    ['Mode', 'sketch'],
    ['Buckets', 6],
    ['Method', 'gpu'],
    ['Mapping', 'object'],
    ['Stroke scale', 3],
    ['Blend band', 0.2],
    ['Show buckets', 'buckets'],
    ['Mode', 'cel'],
    ['Tones', 4],
    ['Thresholds', '0.2, 0.5, 0.8'],
    ['Shading factor', 0.1],
    ['dot(N, L) per', 'fragment'],
    ['Colour', 'texture'],
    ['Normals', 'computed'],
    ['Width (px)', 7],
    // The crease angle is silhouette mode's.
    ['Outline', 'silhouette'],
    ['Crease angle', 20],
    ['Azimuth', 120],
    ['Elevation', -30],
    ['Follows camera as', 'view'],
    ['Background', '#ffffff'],
    ['Field of view', 70],
    ['Wireframe', true],
    ['Show tags', true],
    ['Show bounds', true],
  ];
  let previous = await canvas(page);
  const unchanged: string[] = [];
  for (const [name, value] of changes) {
    await page.evaluate(
      async ([n, v]) => {
        const gui = document.querySelector('.lil-gui.lil-root');
        const rows = [...(gui?.querySelectorAll('.lil-controller') ?? [])];
        const row = rows.find((r) => r.querySelector('.lil-name')?.textContent === n);
        if (!row) throw new Error(`no control "${n}"`);
        const input = row.querySelector<HTMLInputElement | HTMLSelectElement>('select, input');
        if (!input) throw new Error(`control "${n}" has no input`);
        if (input instanceof HTMLInputElement && input.type === 'checkbox') {
          input.checked = v as boolean;
          input.dispatchEvent(new Event('change', { bubbles: true }));
        } else if (input instanceof HTMLSelectElement) {
          const option = [...input.options].find((o) => o.textContent === String(v));
          if (!option) throw new Error(`control "${n}" has no option ${v}`);
          input.value = option.value;
          input.dispatchEvent(new Event('change', { bubbles: true }));
        } else {
          input.value = String(v);
          input.dispatchEvent(new Event('input', { bubbles: true }));
          input.dispatchEvent(new Event('change', { bubbles: true }));
          input.dispatchEvent(new Event('blur'));
        }
        await new Promise((done) => setTimeout(done, 300));
        window.md3toon?.render();
      },
      [name, value] as const,
    );
    await page.waitForTimeout(200);
    const next = await canvas(page);
    if (differ(next, previous) < 20) unchanged.push(name);
    previous = next;
  }
  expect(unchanged, 'controls that did not change the picture').toEqual([]);
  // And the settings they made are in the link.
  const hash = await page.evaluate(() => window.location.hash);
  expect(hash).toMatch(/tones=4/);
  expect(hash).toMatch(/width=7/);
  expect(hash).toMatch(/background=ffffff/);
});

test('Save PNG downloads the view at the chosen size', async ({ page }) => {
  await load(page, 'frame=1');
  await page.addStyleTag({ content: '.lil-gui { visibility: visible !important; }' });
  await page.locator('.lil-gui.lil-root > .lil-title').click();
  await page.locator('.lil-gui .lil-title', { hasText: 'View' }).click();
  const scale = page
    .locator('.lil-controller')
    .filter({ has: page.locator('.lil-name', { hasText: /^PNG size ×$/ }) })
    .locator('select');
  await scale.selectOption({ label: '2' });
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.locator('.lil-controller', { hasText: 'Save PNG' }).locator('button').click(),
  ]);
  const image = PNG.sync.read(readFileSync((await download.path())!));
  expect([image.width, image.height]).toEqual([640, 640]);
  expect(download.suggestedFilename()).toBe('toonbot_default.png');
});

test('dropped images become the stroke textures', async ({ page }) => {
  await load(page, 'frame=1&antialias=0');
  const files: Record<string, Buffer> = {};
  const colours = [
    [30, 30, 150],
    [30, 150, 30],
    [150, 30, 30],
  ];
  colours.forEach((c, k) => {
    const png = new PNG({ width: 4, height: 4 });
    for (let i = 0; i < 16; i++) png.data.set([...c, 255], i * 4);
    files[`stroke-${k}.png`] = PNG.sync.write(png);
  });
  await drop(page, files);
  await ready(page, /sketch strokes: stroke-0\.png, stroke-1\.png, stroke-2\.png/);
  const pic = await canvas(page);
  for (const c of colours) {
    const n = count(pic, (p) => p.every((v, i) => Math.abs(v - c[i]) <= 2));
    expect(n, `pixels of ${c}`).toBeGreaterThan(200);
  }
});
