/**
 * `<md3-viewer>` on a page (served by Vite from the sources): many elements on one WebGL
 * context, live attributes, events, errors, context loss, freeing on removal, visibility, and
 * the element's manners (size, accessibility, keyboard, reduced motion).
 */
import { readFileSync } from 'node:fs';
import { expect, type Page, test } from '@playwright/test';
import { PNG } from 'pngjs';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { manySurfacesMD3, partialPlayersPk3 } from '../repro/fixtures.js';
import { OPENARENA_PK3 } from '../utils/openarena.js';
import { count, decode, isBlue, isDark, isRed, type Picture, type RGB } from './pixels.js';

const PAGE = '/tests/browser/pages/element.html';
const TOONBOT = '/models/players/toonbot/';
const PACK_URL = '/content/pak2-players.pk3';

declare global {
  interface Window {
    webglContexts: number;
    events: { type: string; detail: unknown; frames: number; painted: number }[];
  }
}

/** Adds elements with these attributes to #grid, recording their events in window.events. */
async function addViewers(page: Page, list: Record<string, string>[]): Promise<void> {
  await page.evaluate((all) => {
    window.events ??= [];
    const grid = document.querySelector('#grid')!;
    all.forEach((attributes, i) => {
      const el = document.createElement('md3-viewer');
      el.id = attributes.id ?? `v${i}`;
      for (const [k, v] of Object.entries(attributes)) if (k !== 'id') el.setAttribute(k, v);
      for (const type of ['progress', 'load', 'error']) {
        el.addEventListener(type, (e) => {
          // What is on screen when the event fires: load must come after a drawn frame. The
          // shared renderer's canvas when it is shown in the element (the only one on screen),
          // else the element's own; read at once, while the drawing buffer holds the frame.
          const shown = [...el.shadowRoot!.querySelectorAll('canvas')].pop()!;
          const scratch = document.createElement('canvas');
          scratch.width = el.canvas.width;
          scratch.height = el.canvas.height;
          const c = scratch.getContext('2d')!;
          c.drawImage(shown, 0, 0);
          const data = c.getImageData(0, 0, el.canvas.width, el.canvas.height).data;
          let painted = 0;
          for (let p = 3; p < data.length; p += 4) if (data[p] > 0) painted++;
          window.events.push({
            type: `${el.id}:${type}`,
            detail: JSON.parse(
              JSON.stringify((e as CustomEvent).detail, (key, v) =>
                key === 'error' ? undefined : v,
              ),
            ),
            frames: el.framesDrawn,
            painted,
          });
        });
      }
      grid.append(el);
    });
  }, list);
}

async function waitForEvent(page: Page, type: string, timeout = 40_000): Promise<void> {
  await page.waitForFunction((t) => window.events?.some((e) => e.type === t), type, { timeout });
}

async function shot(page: Page, id: string): Promise<Picture> {
  return decode(await page.locator(`#${id}`).screenshot());
}

async function frames(page: Page, id: string): Promise<number> {
  return page.evaluate(
    (i) => document.querySelector<HTMLElementTagNameMap['md3-viewer']>(`#${i}`)!.framesDrawn,
    id,
  );
}

/** Waits until the element has drawn `n` more frames. */
async function drawn(page: Page, id: string, n = 2): Promise<void> {
  const start = await frames(page, id);
  await page.waitForFunction(
    ([i, s]) =>
      document.querySelector<HTMLElementTagNameMap['md3-viewer']>(`#${i}`)!.framesDrawn >= s,
    [id, start + n] as const,
    { timeout: 20_000 },
  );
}

/** Waits for the element's updateComplete: its rebuilds done and drawn. */
async function settled(page: Page, id: string): Promise<void> {
  await page.evaluate(
    (i) => document.querySelector<HTMLElementTagNameMap['md3-viewer']>(`#${i}`)!.updateComplete,
    id,
  );
}

const near = (a: RGB, b: RGB, d = 24) =>
  Math.abs(a[0] - b[0]) + Math.abs(a[1] - b[1]) + Math.abs(a[2] - b[2]) < d;

/** toonbot as it is drawn in cel mode: red torso, blue legs, a dark outline. */
function expectToonbot(pic: Picture, min = 40): void {
  expect(count(pic, isRed)).toBeGreaterThan(min);
  expect(count(pic, isBlue)).toBeGreaterThan(min);
  expect(count(pic, isDark)).toBeGreaterThan(min);
}

test.describe('md3-viewer', () => {
  test('24 elements on one page each draw their model, through one WebGL context', async ({
    page,
  }) => {
    test.setTimeout(150_000);
    const messages: string[] = [];
    page.on('console', (m) => messages.push(m.text()));
    const requests: string[] = [];
    page.on('request', (r) => requests.push(new URL(r.url()).pathname));
    await page.setViewportSize({ width: 960, height: 480 });
    await page.goto(PAGE);
    await page.addStyleTag({ content: 'md3-viewer { width: 120px; height: 160px; }' });
    const list = Array.from({ length: 24 }, (_, i) => ({
      src: TOONBOT,
      background: '#ffffff',
      // Every third one sketched, to have both materials on the one context.
      ...(i % 3 === 2 ? { mode: 'sketch', 'outline-width': '2' } : {}),
    }));
    await addViewers(page, list);
    for (let i = 0; i < 24; i++) await waitForEvent(page, `v${i}:load`, 120_000);
    for (let i = 0; i < 24; i++) {
      const pic = await shot(page, `v${i}`);
      expect(pic.width).toBe(120);
      expect(count(pic, isDark), `v${i} outline`).toBeGreaterThan(40);
      if (i % 3 === 2) {
        // Sketch: pencil greys on white, no colour.
        expect(count(pic, isRed), `v${i} sketched`).toBe(0);
        expect(count(pic, (c) => !near(c, [255, 255, 255]) && !isDark(c))).toBeGreaterThan(200);
      } else {
        expectToonbot(pic);
      }
    }
    expect(await page.evaluate(() => window.webglContexts)).toBe(1);
    // One download for the 24 (they share the content and its textures).
    expect(requests.filter((p) => p === `${TOONBOT}lower.md3`)).toHaveLength(1);
    expect(messages.filter((m) => /too many active webgl contexts/i.test(m))).toEqual([]);
    expect(messages.filter((m) => /context lost/i.test(m))).toEqual([]);
  });

  test('events: progress from 0 to 1, then load after the first frame is drawn', async ({
    page,
  }) => {
    await page.goto(PAGE);
    await addViewers(page, [{ src: TOONBOT }]);
    await waitForEvent(page, 'v0:load');
    const events = await page.evaluate(() => window.events);
    const progress = events.filter((e) => e.type === 'v0:progress');
    const values = progress.map((e) => (e.detail as { progress: number }).progress);
    expect(values[0]).toBe(0);
    expect(values[values.length - 1]).toBe(1);
    expect(values.length).toBeGreaterThan(2);
    for (let i = 1; i < values.length; i++) expect(values[i]).toBeGreaterThanOrEqual(values[i - 1]);
    // Load is last, once.
    const types = events.map((e) => e.type);
    expect(types.filter((t) => t === 'v0:load')).toHaveLength(1);
    expect(types[types.length - 1]).toBe('v0:load');
    const load = events[events.length - 1];
    expect(load.frames).toBeGreaterThanOrEqual(1);
    expect(load.painted).toBeGreaterThan(1000);
    const surfaces = ['lower', 'upper', 'head']
      .map((p) => parseMD3(readFileSync(`public/models/players/toonbot/${p}.md3`)).surfaces.length)
      .reduce((a, b) => a + b);
    expect(load.detail).toMatchObject({ src: TOONBOT, label: 'toonbot (default)', surfaces });
    expect(types).not.toContain('v0:error');
  });

  test('a bad src gives error with a code and the library message; the model shown stays', async ({
    page,
  }) => {
    await page.route('**/broken/*.md3', (route) =>
      route.fulfill({
        body: Buffer.from('IDP3 is not enough'),
        contentType: 'application/octet-stream',
      }),
    );
    await page.route('**/bad.md3', (route) =>
      route.fulfill({ body: Buffer.alloc(64, 7), contentType: 'application/octet-stream' }),
    );
    await page.goto(PAGE);
    await addViewers(page, [
      { src: '/models/players/nobody/' },
      { src: '/models/bad.md3' },
      { src: '/models/players/broken/' },
      { src: TOONBOT, background: '#ffffff' },
    ]);
    for (const id of ['v0', 'v1', 'v2']) await waitForEvent(page, `${id}:error`);
    const events = await page.evaluate(() => window.events);
    const error = (id: string) =>
      events.find((e) => e.type === `${id}:error`)?.detail as { code: string; message: string };
    expect(error('v0').code).toBe('LOAD_FAILED');
    expect(error('v0').message).toContain('/models/players/nobody/lower.md3');
    expect(error('v1').code).toBe('PARSE_ERROR');
    expect(error('v1').message).toMatch(
      /^\/models\/bad\.md3: header: needs bytes .* but the file ends at 0x40/,
    );
    expect(error('v2').code).toBe('PARSE_ERROR');
    expect(error('v2').message).toMatch(/^models\/players\/broken\/lower\.md3: header: /);
    for (const id of ['v0', 'v1', 'v2']) {
      expect(events.some((e) => e.type === `${id}:load`)).toBe(false);
      // Shown in the element's error part, with the same message.
      const part = page.locator(`#${id}`).locator('[part="error"]');
      await expect(part).toBeVisible();
      await expect(part).toHaveText(error(id).message);
    }

    // A loaded element keeps its model when its next src fails.
    await waitForEvent(page, 'v3:load');
    await page.evaluate(() => {
      document.querySelector('#v3')!.setAttribute('src', '/models/players/missing/');
    });
    await waitForEvent(page, 'v3:error');
    await page.locator('#v3 >> [part="error"]').evaluate((e) => {
      (e as HTMLElement).style.visibility = 'hidden';
    });
    expectToonbot(await shot(page, 'v3'));
    // And loads again when given a good one.
    await page.evaluate(() => {
      window.events = [];
      document.querySelector('#v3')!.setAttribute('src', '/models/players/toonbot/');
    });
    await waitForEvent(page, 'v3:load');
    await expect(page.locator('#v3 >> [part="error"]')).toBeHidden();
  });

  test('a budget: over it, TOO_LARGE naming the setting; raising it reads the src again', async ({
    page,
  }) => {
    // 33 surfaces: one past the format's maximum, refused unless large-models is on.
    const body = Buffer.from(manySurfacesMD3(33));
    await page.route('**/many.md3', (route) =>
      route.fulfill({ body, contentType: 'application/octet-stream' }),
    );
    await page.goto(PAGE);
    await addViewers(page, [{ id: 'big', src: '/models/many.md3', background: '#ffffff' }]);
    await waitForEvent(page, 'big:error');
    const events = await page.evaluate(() => window.events);
    const error = events.find((e) => e.type === 'big:error')?.detail as {
      code: string;
      message: string;
    };
    expect(error.code).toBe('TOO_LARGE');
    expect(error.message).toMatch(
      /numSurfaces is 33, over the format's maximum of 32; the large-models setting/,
    );
    await page.evaluate(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#big')!;
      el.largeModels = true;
    });
    await waitForEvent(page, 'big:load');
    expect(await page.locator('#big').getAttribute('large-models')).toBe('');
    await expect(page.locator('#big >> [part="error"]')).toBeHidden();
    // The boxes are drawn: their fallback colour and outline on the white background.
    const pic = await shot(page, 'big');
    expect(count(pic, (c) => c[0] + c[1] + c[2] < 600)).toBeGreaterThan(200);
  });

  test('a pack whose first player is broken shows the next one that loads', async ({ page }) => {
    const body = Buffer.from(partialPlayersPk3({ brokenFirst: true }));
    await page.route('**/partial.pk3', (route) =>
      route.fulfill({ body, contentType: 'application/octet-stream' }),
    );
    await page.goto(PAGE);
    await addViewers(page, [{ id: 'pack', src: '/content/partial.pk3', background: '#ffffff' }]);
    await waitForEvent(page, 'pack:load');
    const events = await page.evaluate(() => window.events);
    expect(events.some((e) => e.type === 'pack:error')).toBe(false);
    const detail = events.find((e) => e.type === 'pack:load')?.detail as { label: string };
    expect(detail.label).toBe('aaa (default)');
    // Its catalogue, for the page to build a picker from: every player, the folder without a
    // head as a diagnostic, its models.
    const cat = await page.evaluate(() => {
      const c = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#pack')!.catalogue;
      return (
        c && {
          players: c.players.map((p) => `${p.name}:${p.skins.map((s) => s.name).join('+')}`),
          missing: c.diagnostics.filter((d) => d.code === 'MISSING_PART').map((d) => d.path),
        }
      );
    });
    expect(cat).toEqual({
      players: ['aa:', 'aaa:', 'ccc:red'],
      missing: ['models/players/bbb/'],
    });
    const pic = await shot(page, 'pack');
    expect(count(pic, (c) => c[0] + c[1] + c[2] < 600)).toBeGreaterThan(200);
    // A player of it by #path, with the only skin it has: its red texture on screen.
    await page.evaluate(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#pack')!;
      el.skin = 'red';
      el.src = '/content/partial.pk3#models/players/ccc/';
    });
    await page.waitForFunction(() =>
      window.events.some(
        (e) => e.type === 'pack:load' && (e.detail as { label: string }).label === 'ccc (red)',
      ),
    );
    expect(count(await shot(page, 'pack'), isRed)).toBeGreaterThan(200);
  });

  test('attribute and property changes apply live', async ({ page }) => {
    await page.goto(PAGE);
    await addViewers(page, [{ src: TOONBOT, background: '#ffffff' }]);
    await waitForEvent(page, 'v0:load');
    await page.evaluate(() =>
      document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.pause(),
    );
    await settled(page, 'v0');
    const cel = await shot(page, 'v0');
    expectToonbot(cel);

    // Outline colour: the dark rim turns red.
    await page.evaluate(() => {
      document.querySelector('#v0')!.setAttribute('outline-color', '#00ff00');
    });
    await settled(page, 'v0');
    const green = await shot(page, 'v0');
    expect(count(green, ([r, g, b]) => g > 200 && r < 60 && b < 60)).toBeGreaterThan(200);
    expect(count(green, isDark)).toBeLessThan(count(cel, isDark) / 4);

    // Mode by property: sketch is pencil grey, no colour.
    await page.evaluate(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
      el.outlineColor = null;
      el.mode = 'sketch';
    });
    await expect(page.locator('#v0')).toHaveAttribute('mode', 'sketch');
    await settled(page, 'v0');
    const sketch = await shot(page, 'v0');
    expect(count(sketch, isRed)).toBe(0);
    expect(count(sketch, isBlue)).toBe(0);
    expect(count(sketch, isDark)).toBeGreaterThan(100);

    // Background and tones.
    await page.evaluate(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
      el.mode = 'cel';
      el.tones = 3;
      el.background = '#0000ff';
    });
    await expect(page.locator('#v0')).toHaveAttribute('tones', '3');
    await settled(page, 'v0');
    const blue = await shot(page, 'v0');
    expect(count(blue, ([r, g, b]) => b > 240 && r < 10 && g < 10)).toBeGreaterThan(10_000);
    expect(
      await page.evaluate(
        () => document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.tones,
      ),
    ).toBe(3);

    // Another skin: read again for a folder src; the torso turns green.
    await page.evaluate(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
      el.background = '#ffffff';
      el.tones = null;
      el.skin = 'green';
    });
    await page.waitForFunction(
      () =>
        document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.stage.shown?.label ===
        'toonbot (green)',
    );
    await settled(page, 'v0');
    const greenSkin = await shot(page, 'v0');
    expect(count(greenSkin, ([r, g, b]) => g > r + 40 && g > b + 40)).toBeGreaterThan(300);
    expect(count(greenSkin, isRed)).toBeLessThan(count(cel, isRed) / 4);

    // A bad value warns with the attribute's name and keeps the default.
    const warnings: string[] = [];
    page.on('console', (m) => {
      if (m.type() === 'warning') warnings.push(m.text());
    });
    await page.evaluate(() => document.querySelector('#v0')!.setAttribute('outline-width', 'wide'));
    await expect.poll(() => warnings.join('\n')).toContain('outline-width="wide" ignored');
    // Once, however often the settings are read again (each rebuild, a skin, a tone change).
    await page.evaluate(() => document.querySelector('#v0')!.setAttribute('tones', '3'));
    await settled(page, 'v0');
    await page.evaluate(() => document.querySelector('#v0')!.setAttribute('skin', 'default'));
    await settled(page, 'v0');
    const wide = warnings.filter((w) => w.includes('outline-width="wide" ignored'));
    expect(wide, warnings.join('\n')).toHaveLength(1);

    // No src: nothing shown.
    await page.evaluate(() => document.querySelector('#v0')!.removeAttribute('src'));
    const state = await page.evaluate(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
      const data = el.canvas
        .getContext('2d')!
        .getImageData(0, 0, el.canvas.width, el.canvas.height).data;
      let painted = 0;
      for (let p = 3; p < data.length; p += 4) if (data[p] > 0) painted++;
      return { loaded: el.loaded, painted };
    });
    expect(state).toEqual({ loaded: false, painted: 0 });
  });

  test('context loss shows the error state, and the element draws again on restore', async ({
    page,
  }) => {
    await page.goto(PAGE);
    await addViewers(page, [{ src: TOONBOT, background: '#ffffff' }]);
    await waitForEvent(page, 'v0:load');
    await page.evaluate(() => {
      const gl = (
        customElements.get('md3-viewer') as unknown as { renderer: import('three').WebGLRenderer }
      ).renderer.getContext();
      (window as unknown as { lose: WEBGL_lose_context }).lose =
        gl.getExtension('WEBGL_lose_context')!;
      (window as unknown as { lose: WEBGL_lose_context }).lose.loseContext();
    });
    await waitForEvent(page, 'v0:error');
    const events = await page.evaluate(() => window.events);
    expect(events.find((e) => e.type === 'v0:error')?.detail).toMatchObject({
      code: 'CONTEXT_LOST',
    });
    await expect(page.locator('#v0 >> [part="error"]')).toBeVisible();

    const before = await frames(page, 'v0');
    await page.evaluate(() =>
      (window as unknown as { lose: WEBGL_lose_context }).lose.restoreContext(),
    );
    await page.waitForFunction(
      (n) =>
        document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.framesDrawn > n + 1,
      before,
      { timeout: 20_000 },
    );
    await expect(page.locator('#v0 >> [part="error"]')).toBeHidden();
    // Drawn again from re-uploaded geometry and textures, not the canvas's old pixels: clear it.
    await page.evaluate(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
      el.canvas.getContext('2d')!.clearRect(0, 0, el.canvas.width, el.canvas.height);
      el.setAttribute('light', '0.4 0.8 0.61');
    });
    await drawn(page, 'v0');
    expectToonbot(await shot(page, 'v0'));
  });

  test('removing elements returns renderer.info.memory to its previous counts; programs stay', async ({
    page,
  }) => {
    await page.goto(PAGE);
    await addViewers(page, [{ id: 'keep', src: TOONBOT }]);
    await waitForEvent(page, 'keep:load');
    const memory = () =>
      page.evaluate(() => {
        const r = (
          customElements.get('md3-viewer') as unknown as { renderer: import('three').WebGLRenderer }
        ).renderer;
        return { ...r.info.memory, programs: r.info.programs?.length ?? 0 };
      });
    const before = await memory();
    await addViewers(page, [
      { id: 'a', src: TOONBOT, mode: 'sketch' },
      { id: 'b', src: TOONBOT, outline: 'silhouette', tones: '3' },
      { id: 'c', src: TOONBOT, mode: 'sketch', 'sketch-method': 'gpu' },
    ]);
    for (const id of ['a', 'b', 'c']) await waitForEvent(page, `${id}:load`);
    const during = await memory();
    expect(during.geometries).toBeGreaterThan(before.geometries);
    expect(during.textures).toBeGreaterThan(before.textures);
    // Moved in the DOM (removed and inserted in one task): kept, not loaded again.
    await page.evaluate(() => {
      window.events = [];
      const a = document.querySelector('#a')!;
      document.querySelector('#grid')!.append(a);
    });
    await settled(page, 'a');
    expect(await memory()).toEqual(during);
    expect(await page.evaluate(() => window.events.map((e) => e.type))).toEqual([]);
    await page.evaluate(() => {
      for (const id of ['a', 'b', 'c']) document.querySelector(`#${id}`)!.remove();
    });
    await drawn(page, 'keep');
    const { programs: keptPrograms, ...after } = await memory();
    const { programs: programsBefore, ...memoryBefore } = before;
    expect(after).toEqual(memoryBefore);
    // The shader programs stay compiled (keepPrograms), not freed with the views.
    expect(keptPrograms).toBe(during.programs);
    expect(keptPrograms).toBeGreaterThan(programsBefore);
  });

  test('off-screen elements do not draw; lazy ones fetch only near the viewport', async ({
    page,
  }) => {
    const requested: string[] = [];
    page.on('request', (r) => requested.push(new URL(r.url()).pathname));
    await page.goto(PAGE);
    await page.addStyleTag({ content: '.far { margin-top: 3000px; display: block; }' });
    await addViewers(page, [
      { id: 'near', src: TOONBOT },
      { id: 'far', src: '/models/players/toonbot/?far', class: 'far' },
      { id: 'lazy', src: '/models/players/toonbot/?lazy', class: 'far', loading: 'lazy' },
    ]);
    await waitForEvent(page, 'near:load');
    await waitForEvent(page, 'far:load');
    // The eager one far below drew its first frame (for load) and then nothing.
    await drawn(page, 'near', 5);
    expect(await frames(page, 'far')).toBe(1);
    expect(requested.some((p) => p.includes('lazy'))).toBe(false);
    expect(await page.evaluate(() => window.events.some((e) => e.type.startsWith('lazy:')))).toBe(
      false,
    );

    await page.locator('#lazy').scrollIntoViewIfNeeded();
    await waitForEvent(page, 'lazy:load');
    await drawn(page, 'lazy', 3);
    expect(await frames(page, 'near')).toBeGreaterThan(5);
  });

  test('manners: canvas-like default size, CSS sizing, role and label, keyboard orbit', async ({
    page,
  }) => {
    await page.setViewportSize({ width: 640, height: 400 });
    await page.goto(PAGE);
    await addViewers(page, [{ src: TOONBOT, alt: 'A robot waving', 'camera-controls': '' }]);
    await waitForEvent(page, 'v0:load');
    const box = await page.locator('#v0').boundingBox();
    expect([box?.width, box?.height]).toEqual([300, 150]);
    expect(
      await page.evaluate(
        () => document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.canvas.width,
      ),
    ).toBe(300);
    await expect(page.getByRole('img', { name: 'A robot waving' })).toBeVisible();
    await expect(page.locator('#v0')).toHaveAttribute('tabindex', '0');

    // Sized by CSS: the canvas follows (ResizeObserver).
    await page.evaluate(() => {
      const el = document.querySelector<HTMLElement>('#v0')!;
      el.style.width = '200px';
      el.style.height = '260px';
    });
    await page.waitForFunction(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
      return el.canvas.width === 200 && el.canvas.height === 260;
    });
    expectToonbot(await shot(page, 'v0'));

    // Keyboard orbit when focused: the camera turns about the target.
    const azimuth = () =>
      page.evaluate(() => {
        const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
        const p = el.stage.camera.position.clone().sub(el.stage.target);
        return (Math.atan2(p.x, p.z) * 180) / Math.PI;
      });
    const a0 = await azimuth();
    await page.locator('#v0').focus();
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    await expect.poll(azimuth).toBeCloseTo(a0 + 20, 0);
  });

  test('prefers-reduced-motion holds animation and auto-rotate until play()', async ({ page }) => {
    await page.emulateMedia({ reducedMotion: 'reduce' });
    await page.goto(PAGE);
    await addViewers(page, [{ src: TOONBOT, 'auto-rotate': '', 'auto-rotate-delay': '0' }]);
    await waitForEvent(page, 'v0:load');
    const state = () =>
      page.evaluate(() => {
        const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
        const p = el.stage.camera.position.clone().sub(el.stage.target);
        return { time: el.stage.time, azimuth: Math.atan2(p.x, p.z), playing: el.stage.playing };
      });
    const s0 = await state();
    await page.waitForTimeout(600);
    const s1 = await state();
    expect(s1.playing).toBe(false);
    expect(s1.time).toBe(s0.time);
    expect(s1.azimuth).toBeCloseTo(s0.azimuth, 6);
    await page.evaluate(() =>
      document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.play(),
    );
    await page.waitForTimeout(600);
    const s2 = await state();
    expect(s2.playing).toBe(true);
    expect(s2.time).toBeGreaterThan(s1.time);
    expect(Math.abs(s2.azimuth - s1.azimuth)).toBeGreaterThan(0.001);
  });

  test('toBlob draws a PNG at the size asked, toSVG the outline; play(name) sets the animation', async ({
    page,
  }) => {
    await page.goto(PAGE);
    await addViewers(page, [{ src: TOONBOT, background: '#ffffff' }]);
    await waitForEvent(page, 'v0:load');
    const png = await page.evaluate(async () => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
      const blob = await el.toBlob({ width: 240, height: 320 });
      // model-viewer's option names are understood too.
      const jpeg = await el.toBlob({ mimeType: 'image/jpeg', qualityArgument: 0.5 });
      return {
        type: blob.type,
        jpeg: jpeg.type,
        bytes: [...new Uint8Array(await blob.arrayBuffer())],
      };
    });
    expect(png.type).toBe('image/png');
    expect(png.jpeg).toBe('image/jpeg');
    const pic = decode(Buffer.from(png.bytes));
    expect([pic.width, pic.height]).toEqual([240, 320]);
    expectToonbot(pic, 200);
    // toSVG: the outline's visible lines, sized like the element, chained into paths.
    const svg = await page.evaluate(async () => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
      const text = await el.toSVG();
      const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
      return {
        ok: doc.querySelector('parsererror') === null,
        width: doc.documentElement.getAttribute('width'),
        height: doc.documentElement.getAttribute('height'),
        paths: [...doc.querySelectorAll('path')].map((p) => p.getAttribute('d')?.length ?? 0),
        css: [el.clientWidth, el.clientHeight],
      };
    });
    expect(svg.ok).toBe(true);
    expect([Number(svg.width), Number(svg.height)]).toEqual(svg.css);
    expect(svg.paths.length).toBeGreaterThan(3);
    expect(Math.max(...svg.paths)).toBeGreaterThan(40);
    await page.evaluate(() =>
      document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.play('LEGS_RUN'),
    );
    await expect(page.locator('#v0')).toHaveAttribute('legs-animation', 'LEGS_RUN');
    expect(
      await page.evaluate(
        () => document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.animations,
      ),
    ).toContain('TORSO_GESTURE');
  });

  test("model-viewer's camera: field-of-view, disable-zoom, rotation-per-second, camera-change, getCameraOrbit; skins and animations", async ({
    page,
  }) => {
    test.setTimeout(90_000);
    const warnings: string[] = [];
    page.on('console', (m) => {
      if (m.type() === 'warning') warnings.push(m.text());
    });
    await page.goto(PAGE);
    await addViewers(page, [
      {
        src: TOONBOT,
        'camera-controls': '',
        'field-of-view': '30deg',
        'disable-zoom': '',
        paused: '',
        background: '#ffffff',
      },
    ]);
    await waitForEvent(page, 'v0:load');
    await settled(page, 'v0');
    type Orbit = { theta: number; phi: number; radius: number; text: string };
    const orbit = () =>
      page.evaluate(() => {
        const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!;
        const o = el.getCameraOrbit();
        return { theta: o.theta, phi: o.phi, radius: o.radius, text: o.toString() };
      }) as Promise<Orbit>;
    const el = (f: string) =>
      page.evaluate(
        (body) =>
          new Function('el', body)(
            document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!,
          ) as unknown,
        f,
      );
    expect(await el('return el.stage.camera.fov')).toBe(30);
    // A folder URL knows the skins it could find (a server lists no folder: default, red and
    // blue are asked for); a pk3 lists them all.
    expect(await el('return el.availableSkins')).toEqual(['default']);
    expect(await el('return el.availableAnimations')).toContain('TORSO_GESTURE');
    const ink = (pic: Picture) => count(pic, (c) => !near(c, [255, 255, 255]));
    const narrow = ink(await shot(page, 'v0'));
    // A wider field of view from the same place: the model is smaller.
    await el("el.setAttribute('field-of-view', '60deg')");
    await settled(page, 'v0');
    expect(await el('return el.stage.camera.fov')).toBe(60);
    const wide = ink(await shot(page, 'v0'));
    expect(wide, `model pixels at 60deg ${wide}, at 30deg ${narrow}`).toBeLessThan(narrow * 0.6);

    const start = await orbit();
    expect(start.text).toMatch(/^-?[\d.]+deg [\d.]+deg [\d.]+m$/);
    await page.evaluate(() => {
      window.events = [];
      document.querySelector('#v0')!.addEventListener('camera-change', (e) => {
        window.events.push({
          type: 'camera-change',
          detail: (e as CustomEvent).detail,
          frames: 0,
          painted: 0,
        });
      });
    });
    // The wheel does nothing with disable-zoom; a drag turns the camera, as the user's doing.
    const box = (await page.locator('#v0').boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -400);
    await page.waitForTimeout(300);
    expect((await orbit()).radius).toBeCloseTo(start.radius, 3);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2, { steps: 6 });
    await page.mouse.up();
    await page.waitForTimeout(300);
    const dragged = await orbit();
    expect(Math.abs(dragged.theta - start.theta)).toBeGreaterThan(0.2);
    const sources = await page.evaluate(() =>
      window.events.map((e) => (e.detail as { source: string }).source),
    );
    expect(sources.length).toBeGreaterThan(0);
    expect(sources).toContain('user-interaction');
    // Zoom again once allowed.
    await el("el.removeAttribute('disable-zoom')");
    await page.mouse.wheel(0, -400);
    await page.waitForTimeout(500);
    expect((await orbit()).radius).toBeLessThan(dragged.radius * 0.98);

    // Auto-rotation at 180deg a second: the camera turns by itself, and says so.
    await page.evaluate(() => {
      window.events = [];
    });
    await el(
      "el.setAttribute('rotation-per-second', '180deg'); el.setAttribute('auto-rotate-delay', '0'); el.setAttribute('auto-rotate', '')",
    );
    const before = await orbit();
    await page.waitForTimeout(1000);
    const after = await orbit();
    const turned = Math.abs(
      Math.atan2(Math.sin(after.theta - before.theta), Math.cos(after.theta - before.theta)),
    );
    expect(turned, `turned ${turned} rad in a second`).toBeGreaterThan(0.5);
    expect(
      await page.evaluate(() => window.events.map((e) => (e.detail as { source: string }).source)),
    ).toContain('automatic');
    // A bad value: one warning, the default kept.
    await el("el.setAttribute('field-of-view', 'wide')");
    await settled(page, 'v0');
    expect(await el('return el.stage.camera.fov')).toBe(40);
    expect(warnings.filter((w) => w.includes('field-of-view="wide"'))).toHaveLength(1);
  });

  test('a 404 src gives progress 0 then error LOAD_FAILED, to listeners added after it went in', async ({
    page,
  }) => {
    await page.route(
      (url) => url.pathname === '/no/such/model.md3',
      (route) => route.fulfill({ status: 404, body: 'not found' }),
    );
    await page.goto(PAGE);
    const seen = await page.evaluate(
      () =>
        new Promise<{ type: string; detail: unknown }[]>((done) => {
          const el = document.createElement('md3-viewer');
          el.setAttribute('src', '/no/such/model.md3');
          document.querySelector('#grid')!.append(el);
          const events: { type: string; detail: unknown }[] = [];
          el.addEventListener('progress', (e) =>
            events.push({ type: 'progress', detail: e.detail }),
          );
          el.addEventListener('error', (e) => {
            events.push({
              type: 'error',
              detail: { code: e.detail.code, message: e.detail.message },
            });
            done(events);
          });
        }),
    );
    expect(seen[0]).toMatchObject({ type: 'progress', detail: { progress: 0 } });
    const last = seen[seen.length - 1];
    expect(last).toMatchObject({ type: 'error', detail: { code: 'LOAD_FAILED' } });
    expect((last.detail as { message: string }).message).toMatch(/404/);
  });

  test('a pk3 src with #player shows that player from the archive', async ({ page }) => {
    test.setTimeout(90_000);
    const body = readFileSync(OPENARENA_PK3);
    await page.route(
      (url) => url.pathname === PACK_URL,
      (route) => route.fulfill({ body, contentType: 'application/octet-stream' }),
    );
    await page.goto(PAGE);
    await addViewers(page, [
      { src: `${PACK_URL}#models/players/sergei/`, background: '#ffffff' },
      { src: `${PACK_URL}#models/players/nobody/` },
    ]);
    await waitForEvent(page, 'v0:load', 60_000);
    await waitForEvent(page, 'v1:error', 60_000);
    const events = await page.evaluate(() => window.events);
    expect(events.find((e) => e.type === 'v0:load')?.detail).toMatchObject({
      label: 'sergei (default)',
    });
    expect(events.find((e) => e.type === 'v1:error')?.detail).toMatchObject({ code: 'NOT_FOUND' });
    const pic = await shot(page, 'v0');
    expect(count(pic, isDark)).toBeGreaterThan(100);
    expect(count(pic, (c) => !near(c, [255, 255, 255]) && !isDark(c))).toBeGreaterThan(1000);
  });

  test('strokes: the images as the sketch buckets, live, and back to pencil without them', async ({
    page,
  }) => {
    test.setTimeout(90_000);
    const colours: RGB[] = [
      [30, 30, 150],
      [30, 150, 30],
      [150, 30, 30],
    ];
    await page.route(
      (url) => /^\/strokes\/[0-2]\.png$/.test(url.pathname),
      (route) => {
        const c = colours[Number(/([0-2])\.png$/.exec(route.request().url())![1])];
        const png = new PNG({ width: 4, height: 4 });
        for (let i = 0; i < 16; i++) png.data.set([...c, 255], i * 4);
        return route.fulfill({ body: PNG.sync.write(png), contentType: 'image/png' });
      },
    );
    await page.goto(PAGE);
    await addViewers(page, [
      {
        src: TOONBOT,
        mode: 'sketch',
        buckets: '3',
        strokes: '/strokes/0.png /strokes/1.png /strokes/2.png',
        background: '#ffffff',
        paused: '',
      },
    ]);
    await waitForEvent(page, 'v0:load');
    const ofColour = (pic: Picture, c: RGB) => count(pic, (p) => near(p, c, 12));
    const mine = await shot(page, 'v0');
    for (const c of colours) expect(ofColour(mine, c), `pixels of ${c}`).toBeGreaterThan(100);
    // Removed: the generated pencil strokes again (grey on paper), none of the colours.
    await page.evaluate(() => {
      document.querySelector('md3-viewer')!.strokes = null;
    });
    await settled(page, 'v0');
    const pencil = await shot(page, 'v0');
    for (const c of colours) expect(ofColour(pencil, c), `pixels of ${c}`).toBeLessThan(20);
    expect(count(pencil, (p) => p[0] > 200 && p[1] > 195 && p[2] > 180)).toBeGreaterThan(500);
  });

  test('draws at the device pixel ratio', async ({ browser }) => {
    const context = await browser.newContext({
      deviceScaleFactor: 2,
      viewport: { width: 320, height: 320 },
    });
    const page = await context.newPage();
    await page.goto(PAGE);
    await addViewers(page, [{ src: TOONBOT, style: 'width: 150px; height: 100px' }]);
    await waitForEvent(page, 'v0:load');
    const size = await page.evaluate(() => {
      const c = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v0')!.canvas;
      return [c.width, c.height, c.clientWidth, c.clientHeight];
    });
    expect(size).toEqual([300, 200, 150, 100]);
    await context.close();
  });
});
