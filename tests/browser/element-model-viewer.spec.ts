/**
 * `<md3-viewer>` next to model-viewer: poster, reveal and the poster and progress-bar slots;
 * camera-target, min/max-camera-orbit, auto-rotate-delay; the animation clock (animation-name,
 * currentTime, duration, play, pause, finished). Small elements: SwiftShader draws on the CPU.
 */
import { expect, type Page, test } from '@playwright/test';
import { count, decode, isBlue, isDark, isRed, type Picture, type RGB } from './pixels.js';

const PAGE = '/tests/browser/pages/element.html';
const TOONBOT = '/models/players/toonbot/';
/** A green square, as the poster image. */
const GREEN_POSTER =
  "data:image/svg+xml,<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'><rect width='10' height='10' fill='%2300ff00'/></svg>";

declare global {
  interface Window {
    mvEvents: string[];
  }
}

const isGreen = ([r, g, b]: RGB) => g > 200 && r < 60 && b < 60;
const isWhite = ([r, g, b]: RGB) => r > 240 && g > 240 && b > 240;

/** Adds one element with these attributes (and inner HTML), recording its events by name. */
async function add(page: Page, attributes: Record<string, string>, html = ''): Promise<void> {
  await page.evaluate(
    ([all, inner]) => {
      window.mvEvents = [];
      const el = document.createElement('md3-viewer');
      el.id = 'v';
      for (const [k, v] of Object.entries(all)) el.setAttribute(k, v);
      el.innerHTML = inner;
      for (const type of ['load', 'error', 'poster-dismissed', 'play', 'pause', 'finished']) {
        el.addEventListener(type, () => window.mvEvents.push(type));
      }
      document.body.append(el);
    },
    [attributes, html] as const,
  );
}

const waitFor = (page: Page, type: string, timeout = 30_000) =>
  page.waitForFunction((t) => window.mvEvents.includes(t), type, { timeout });

/** Runs `body` with `el` the element; gives what it returns. */
function on<T>(page: Page, body: string): Promise<T> {
  return page.evaluate(
    (b) =>
      new Function('el', b)(
        document.querySelector<HTMLElementTagNameMap['md3-viewer']>('#v')!,
      ) as T,
    body,
  );
}

const settled = (page: Page) => on(page, 'return el.updateComplete.then(() => undefined)');
const shot = async (page: Page): Promise<Picture> => decode(await page.locator('#v').screenshot());

function expectToonbot(pic: Picture): void {
  expect(count(pic, isRed)).toBeGreaterThan(40);
  expect(count(pic, isBlue)).toBeGreaterThan(40);
  expect(count(pic, isDark)).toBeGreaterThan(40);
}

/** Mean row of the pixels that are not the white background. */
function centroidY(pic: Picture): number {
  let sum = 0;
  let n = 0;
  for (let y = 0; y < pic.height; y++) {
    for (let x = 0; x < pic.width; x++) {
      if (!isWhite(pic.at(x, y)!)) {
        sum += y;
        n++;
      }
    }
  }
  return sum / Math.max(1, n);
}

test.describe('md3-viewer as model-viewer', () => {
  test('poster until drawn; reveal=manual keeps it until dismissPoster(); the slots', async ({
    page,
  }) => {
    await page.goto(PAGE);
    // Hold the model's first file back: the poster shows meanwhile.
    let release = () => {};
    const held = new Promise<void>((r) => {
      release = r;
    });
    await page.route(`**${TOONBOT}lower.md3`, async (route) => {
      await held;
      await route.continue();
    });
    await add(page, { src: TOONBOT, poster: GREEN_POSTER, background: '#ffffff' });
    await page.waitForFunction(
      () => document.querySelector('md3-viewer')!.shadowRoot!.querySelector('img')!.complete,
    );
    const before = await shot(page);
    expect(count(before, isGreen), 'the poster while loading').toBeGreaterThan(5000);
    // The default progress bar shows while loading.
    expect(await on(page, "return el.shadowRoot.querySelector('[part=progress]').hidden")).toBe(
      false,
    );
    release();
    await waitFor(page, 'load');
    expect(await page.evaluate(() => window.mvEvents)).toEqual(['poster-dismissed', 'load']);
    const after = await shot(page);
    expect(count(after, isGreen), 'no poster once drawn').toBe(0);
    expectToonbot(after);
    expect(await on(page, "return el.shadowRoot.querySelector('[part=progress]').hidden")).toBe(
      true,
    );
    await page.unroute(`**${TOONBOT}lower.md3`);

    // reveal=manual, a slotted poster and progress bar: loaded and drawn, still behind the
    // poster until dismissPoster().
    await page.evaluate(() => document.querySelector('#v')!.remove());
    await add(
      page,
      { src: TOONBOT, reveal: 'manual', background: '#ffffff' },
      '<div slot="poster" style="width:100%;height:100%;background:#00ff00"></div>' +
        '<div slot="progress-bar" id="bar"></div>',
    );
    await waitFor(page, 'load');
    await settled(page);
    const manual = await shot(page);
    expect(count(manual, isGreen), 'the slotted poster stays').toBeGreaterThan(30000);
    expect(count(manual, isRed)).toBe(0);
    // The slotted bar replaces the default one (which is then not rendered).
    expect(
      await on(
        page,
        "const slot = el.shadowRoot.querySelector('slot[name=progress-bar]'); return [slot.assignedElements().map((e) => e.id), el.shadowRoot.querySelector('[part=progress]').getClientRects().length]",
      ),
    ).toEqual([['bar'], 0]);
    await on(page, 'el.dismissPoster()');
    await settled(page);
    expect(await page.evaluate(() => window.mvEvents)).toEqual(['load', 'poster-dismissed']);
    const dismissed = await shot(page);
    expect(count(dismissed, isGreen)).toBe(0);
    expectToonbot(dismissed);
  });

  test('camera-target moves the orbit centre; min/max-camera-orbit clamp the camera', async ({
    page,
  }) => {
    await page.goto(PAGE);
    await add(page, { src: TOONBOT, background: '#ffffff', 'camera-controls': '', paused: '' });
    await waitFor(page, 'load');
    await settled(page);
    const centre = await on<{ x: number; y: number; z: number; radius: number }>(
      page,
      'const t = el.getCameraTarget(); return { x: t.x, y: t.y, z: t.z, radius: el.getCameraOrbit().radius }',
    );
    const y0 = centroidY(await shot(page));
    // The centre a fifth of the camera distance higher: the model lower in the picture.
    const up = centre.y + centre.radius / 5;
    await on(page, `el.setAttribute('camera-target', 'auto ${up}m auto')`);
    await settled(page);
    const target = await on<{ x: number; y: number; text: string }>(
      page,
      'const t = el.getCameraTarget(); return { x: t.x, y: t.y, text: t.toString() }',
    );
    expect(target.y).toBeCloseTo(up, 6);
    expect(target.x).toBeCloseTo(centre.x, 6);
    expect(target.text).toMatch(/^-?[\d.]+m -?[\d.]+m -?[\d.]+m$/);
    const y1 = centroidY(await shot(page));
    expect(y1 - y0, `model centroid row ${y0} -> ${y1}`).toBeGreaterThan(10);

    // max-camera-orbit: theta up to 30deg; an orbit asked past it is clamped, a drag too.
    const DEG = Math.PI / 180;
    await on(
      page,
      "el.setAttribute('max-camera-orbit', '30deg auto 300%'); el.setAttribute('min-camera-orbit', '-30deg auto auto'); el.setAttribute('camera-orbit', '90deg 0deg 250%')",
    );
    await settled(page);
    type Orbit = { theta: number; phi: number; radius: number };
    const orbit = () =>
      on<Orbit>(
        page,
        'const o = el.getCameraOrbit(); return { theta: o.theta, phi: o.phi, radius: o.radius }',
      );
    const clamped = await orbit();
    expect(clamped.theta).toBeCloseTo(30 * DEG, 3);
    // phi: model-viewer's default lower limit, 22.5deg.
    expect(clamped.phi).toBeCloseTo(22.5 * DEG, 3);
    expect(clamped.radius).toBeCloseTo(centre.radius * 2.5, 1);
    const box = (await page.locator('#v').boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 150, box.y + box.height / 2, { steps: 5 });
    await page.mouse.up();
    await page.waitForTimeout(400);
    const dragged = await orbit();
    expect(dragged.theta).toBeGreaterThanOrEqual(-30 * DEG - 1e-6);
    expect(dragged.theta).toBeLessThanOrEqual(30 * DEG + 1e-6);
    expect(Math.abs(dragged.theta - clamped.theta)).toBeGreaterThan(0.1);
    // The default largest radius is the framing: 250% asked gives 100%.
    await on(page, "el.removeAttribute('max-camera-orbit')");
    await on(page, "el.setAttribute('camera-orbit', 'auto auto 250%')");
    expect((await orbit()).radius).toBeCloseTo(centre.radius, 1);
  });

  test('auto-rotate waits auto-rotate-delay ms, and again after an interaction', async ({
    page,
  }) => {
    await page.goto(PAGE);
    await add(page, {
      src: TOONBOT,
      'camera-controls': '',
      'rotation-per-second': '180deg',
      'auto-rotate-delay': '1500',
    });
    await waitFor(page, 'load');
    await settled(page);
    const theta = () => on<number>(page, 'return el.getCameraOrbit().theta');
    await on(page, "el.setAttribute('auto-rotate', '')");
    const t0 = await theta();
    await page.waitForTimeout(700);
    expect(await theta(), 'no turn before the delay').toBeCloseTo(t0, 6);
    await expect
      .poll(async () => Math.abs((await theta()) - t0), { message: 'turning after the delay' })
      .toBeGreaterThan(0.3);
    // A key press is an interaction: the delay starts again.
    await page.locator('#v').focus();
    await page.keyboard.press('ArrowLeft');
    const t2 = await theta();
    await page.waitForTimeout(700);
    expect(await theta()).toBeCloseTo(t2, 6);
  });

  test('animation: currentTime and duration, play/pause events, finished, pixels at a time', async ({
    page,
  }) => {
    await page.goto(PAGE);
    await add(page, { src: TOONBOT, 'animation-name': 'LEGS_RUN', background: '#ffffff' });
    await waitFor(page, 'load');
    // LEGS_RUN: 4 frames at 12 fps (83 ms each); the torso's TORSO_STAND 2 at 2 fps: 1 s.
    expect(await on<number>(page, 'return el.duration')).toBeCloseTo(1, 6);
    const time = () => on<number>(page, 'return el.currentTime');
    const a = await time();
    await expect
      .poll(async () => (await time()) - a, { message: 'the clock runs while playing' })
      .toBeGreaterThan(0.1);
    await on(page, 'el.pause()');
    const p0 = await time();
    await page.waitForTimeout(400);
    expect(await time(), 'and stops when paused').toBe(p0);
    // timeScale is animation-speed.
    expect(
      await on(
        page,
        "el.timeScale = 0.5; const r = [el.getAttribute('animation-speed'), el.stage.speed]; el.timeScale = 1; return r",
      ),
    ).toEqual(['0.5', 0.5]);
    // Two moments of the run, paused: two pictures.
    await on(page, 'el.currentTime = 0');
    await settled(page);
    expect(await time()).toBe(0);
    const first = await shot(page);
    await on(page, 'el.currentTime = 0.17');
    await settled(page);
    const third = await shot(page);
    let differ = 0;
    for (let y = 0; y < first.height; y++) {
      for (let x = 0; x < first.width; x++) {
        const [p, q] = [first.at(x, y)!, third.at(x, y)!];
        if (Math.abs(p[0] - q[0]) + Math.abs(p[1] - q[1]) + Math.abs(p[2] - q[2]) > 60) differ++;
      }
    }
    expect(differ, 'the legs moved between frame 0 and frame 2').toBeGreaterThan(50);
    await on(page, 'el.play()');
    expect(
      await page.evaluate(() =>
        window.mvEvents.filter((e) => e !== 'load' && e !== 'poster-dismissed'),
      ),
    ).toEqual(['pause', 'play']);

    // Two passes of the run, then finished, held at their end (83 ms * 4 * 2).
    await on(page, 'el.play({ repetitions: 2 })');
    await waitFor(page, 'finished', 10_000);
    expect(await time()).toBeCloseTo(0.664, 3);
    await page.waitForTimeout(200);
    expect(await time()).toBeCloseTo(0.664, 3);
    // A torso animation that does not loop ends by itself: TORSO_ATTACK, 2 frames at 10 fps.
    await page.evaluate(() => {
      window.mvEvents = [];
    });
    await on(page, "el.setAttribute('animation-name', 'TORSO_ATTACK')");
    await waitFor(page, 'finished', 10_000);
    expect(await time()).toBeCloseTo(0.2, 3);
    expect(await on<boolean>(page, 'return el.stage.playing')).toBe(false);
    // play() after the end plays it again from the start, to its end again.
    expect(await on<number>(page, 'el.play(); return el.currentTime')).toBe(0);
    await page.waitForFunction(() => window.mvEvents.filter((e) => e === 'finished').length === 2);
    expect(await time()).toBeCloseTo(0.2, 3);
  });
});
