/**
 * How the shared renderer puts `<md3-viewer>` pictures on screen: one element on screen is drawn
 * straight there (the renderer's canvas shown in it, no copy), several are copied into their
 * own canvases, the change either way keeps every picture; a view whose picture did not change
 * is not drawn again.
 */
import { expect, type Page, test } from '@playwright/test';
import { count, decode, isBlue, isDark, isRed, type Picture } from './pixels.js';

const PAGE = '/tests/browser/pages/element.html';
const TOONBOT = '/models/players/toonbot/';

interface Counters {
  direct: number;
  copied: number;
  unchanged: number;
  /** framesDrawn of each element, by id. */
  frames: Record<string, number>;
  /** The id of the element whose shadow root holds the renderer's canvas, null when none. */
  holder: string | null;
}

/** The shared renderer's stats, each element's framesDrawn and where the renderer's canvas is. */
async function counters(page: Page): Promise<Counters> {
  return page.evaluate(async () => {
    // The page's module (the dev server serves one instance of it).
    const url = '/src/element/shared-renderer.ts';
    const { existingSharedRenderer } = (await import(
      /* @vite-ignore */ url
    )) as typeof import('../../src/element/shared-renderer.js');
    const shared = existingSharedRenderer()!;
    const frames: Record<string, number> = {};
    for (const el of document.querySelectorAll('md3-viewer')) frames[el.id] = el.framesDrawn;
    const root = shared.renderer.domElement.getRootNode();
    const holder = root instanceof ShadowRoot ? (root.host as HTMLElement).id : null;
    return { ...shared.stats, frames, holder };
  });
}

/** Adds an element to #grid with these attributes; resolves on its load event. */
async function addViewer(page: Page, id: string, attributes: Record<string, string>) {
  await page.evaluate(
    ([i, all]) =>
      new Promise<void>((resolve, reject) => {
        const el = document.createElement('md3-viewer');
        el.id = i;
        for (const [k, v] of Object.entries(all)) el.setAttribute(k, v);
        el.addEventListener('load', () => resolve());
        el.addEventListener('error', (e) => reject(new Error(e.detail.message)));
        document.querySelector('#grid')!.append(el);
      }),
    [id, attributes] as const,
  );
}

/** Waits for `n` animation frames of the page. */
async function frames(page: Page, n: number): Promise<void> {
  await page.evaluate(async (count) => {
    for (let i = 0; i < count; i++) await new Promise((r) => requestAnimationFrame(r));
  }, n);
}

async function shot(page: Page, id: string): Promise<Picture> {
  return decode(await page.locator(`#${id}`).screenshot());
}

/** toonbot in cel mode: red torso, blue legs, a dark outline. */
function expectToonbot(pic: Picture, what: string): void {
  expect(count(pic, isRed), `${what}: red`).toBeGreaterThan(40);
  expect(count(pic, isBlue), `${what}: blue`).toBeGreaterThan(40);
  expect(count(pic, isDark), `${what}: outline`).toBeGreaterThan(40);
}

/** Pixels whose colour differs by more than `d` (summed over the channels) between a and b. */
function differing(a: Picture, b: Picture, d = 48): number {
  expect([b.width, b.height]).toEqual([a.width, a.height]);
  let n = 0;
  for (let y = 0; y < a.height; y++) {
    for (let x = 0; x < a.width; x++) {
      const p = a.at(x, y)!;
      const q = b.at(x, y)!;
      if (Math.abs(p[0] - q[0]) + Math.abs(p[1] - q[1]) + Math.abs(p[2] - q[2]) > d) n++;
    }
  }
  return n;
}

const MOVING = { src: TOONBOT, background: '#ffffff', style: 'width:160px;height:120px' };
/** A still pose (paused from the start), so that two pictures of it can be compared. */
const STILL = { ...MOVING, paused: '' };

test.describe('md3-viewer views', () => {
  test('one element on screen is drawn without a copy; a second makes both copied, and back', async ({
    page,
  }) => {
    test.setTimeout(120_000);
    await page.setViewportSize({ width: 400, height: 200 });
    await page.goto(PAGE);
    await addViewer(page, 'a', STILL);
    await frames(page, 3);
    const alone = await counters(page);
    // Drawn straight to the screen: the renderer's canvas is in the element, nothing copied.
    expect(alone.holder).toBe('a');
    expect(alone.direct).toBeGreaterThan(0);
    expect(alone.copied).toBe(0);
    const direct = await shot(page, 'a');
    expectToonbot(direct, 'direct');

    // A second one: both copied into their own canvases, the renderer's canvas out of the page.
    await addViewer(page, 'b', STILL);
    await frames(page, 3);
    const two = await counters(page);
    expect(two.holder).toBeNull();
    expect(two.copied).toBeGreaterThanOrEqual(2);
    expect(two.frames.a).toBeGreaterThan(alone.frames.a);
    const copied = await shot(page, 'a');
    expectToonbot(copied, 'copied');
    expectToonbot(await shot(page, 'b'), 'second');
    // The same picture either way (the same pose and size; antialiasing may differ a little).
    expect(differing(direct, copied)).toBeLessThan(direct.width * direct.height * 0.01);

    // The second goes: the first is drawn direct again, with nothing copied from then on.
    await page.evaluate(() => document.querySelector('#b')!.remove());
    await frames(page, 3);
    const back = await counters(page);
    expect(back.holder).toBe('a');
    const again = await shot(page, 'a');
    expect(differing(direct, again)).toBeLessThan(direct.width * direct.height * 0.01);
    await page.evaluate(() => document.querySelector('#a')!.removeAttribute('paused'));
    await frames(page, 5);
    const playing = await counters(page);
    expect(playing.copied).toBe(back.copied);
    expect(playing.direct).toBeGreaterThan(back.direct + 2);
    expectToonbot(await shot(page, 'a'), 'direct, playing');
  });

  test('an element scrolled away keeps its picture; one with its src removed shows nothing', async ({
    page,
  }) => {
    test.setTimeout(120_000);
    await page.setViewportSize({ width: 400, height: 200 });
    await page.goto(PAGE);
    await page.addStyleTag({ content: '#grid { flex-direction: column; }' });
    await addViewer(page, 'a', STILL);
    await addViewer(page, 'b', { ...STILL, style: 'width:160px;height:120px;margin-top:600px' });
    await frames(page, 3);
    // b is below the fold: a is alone on screen, drawn direct.
    expect((await counters(page)).holder).toBe('a');
    // Scrolled to b: a leaves the screen (copied into its own canvas as it goes), b is direct.
    await page.locator('#b').scrollIntoViewIfNeeded();
    await expect.poll(async () => (await counters(page)).holder).toBe('b');
    expectToonbot(await shot(page, 'b'), 'b direct');
    // a's own canvas holds its picture meanwhile (copied into it as it left the screen).
    const painted = await page.evaluate(() => {
      const el = document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#a')!;
      const data = el.canvas
        .getContext('2d')!
        .getImageData(0, 0, el.canvas.width, el.canvas.height).data;
      let n = 0;
      for (let p = 0; p < data.length; p += 4) if (data[p] > 200 && data[p + 1] < 120) n++;
      return n;
    });
    expect(painted, 'red pixels in the canvas of the element off screen').toBeGreaterThan(40);
    // Back to a: direct again.
    const before = await counters(page);
    await page.evaluate(() => window.scrollTo(0, 0));
    await expect.poll(async () => (await counters(page)).holder).toBe('a');
    expectToonbot(await shot(page, 'a'), 'a again');
    expect((await counters(page)).copied).toBeGreaterThan(before.copied);

    // Nothing to show: the renderer's canvas leaves the element, which shows the background.
    await page.evaluate(() => document.querySelector('#a')!.removeAttribute('src'));
    await expect.poll(async () => (await counters(page)).holder).toBeNull();
    const empty = await shot(page, 'a');
    expect(count(empty, isRed) + count(empty, isBlue) + count(empty, isDark)).toBe(0);
  });

  test('a view whose picture did not change is not drawn again, and is when a setting changes', async ({
    page,
  }) => {
    test.setTimeout(120_000);
    await page.setViewportSize({ width: 400, height: 200 });
    await page.goto(PAGE);
    await addViewer(page, 'still', STILL);
    await addViewer(page, 'moving', MOVING);
    // Let the camera's damping settle.
    await frames(page, 10);
    const start = await counters(page);
    await frames(page, 10);
    const later = await counters(page);
    // The paused one keeps its copied picture; the animated one is drawn every frame.
    expect(later.frames.still).toBe(start.frames.still);
    expect(later.frames.moving).toBeGreaterThan(start.frames.moving + 5);
    expect(later.unchanged).toBeGreaterThan(start.unchanged + 5);
    expectToonbot(await shot(page, 'still'), 'kept');

    // A setting changes its picture: drawn again (once), with the new background.
    await page.evaluate(() =>
      document.querySelector('#still')!.setAttribute('background', '#00ff00'),
    );
    await page.evaluate(
      () => document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#still')!.updateComplete,
    );
    await frames(page, 5);
    const changed = await counters(page);
    expect(changed.frames.still).toBeGreaterThan(later.frames.still);
    expect(changed.frames.still).toBeLessThan(later.frames.still + 4);
    const green = await shot(page, 'still');
    expect(count(green, ([r, g, b]) => g > 200 && r < 60 && b < 60)).toBeGreaterThan(
      green.width * green.height * 0.5,
    );
    expectToonbot(green, 'redrawn');
  });
});
