/**
 * md3-toon in a three.js app's own scene (tests/browser/pages/scene.ts: its own renderer, scene
 * and DirectionalLight): the scene's light, fog and shadows reach the model, and the style
 * switches without reloading.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { expect, type Page, test } from '@playwright/test';
import { PNG } from 'pngjs';
import { OPENARENA_PK3 } from '../utils/openarena.js';

const SIZE = 256;

type Pixels = Uint8Array;

// One page for every test: the pack is read once.
test.describe.configure({ mode: 'serial' });
let page: Page;
/** The page's errors and console errors (three.js reports shader compile errors there). */
const errors: string[] = [];

test.beforeAll(async ({ browser }) => {
  page = await browser.newPage();
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  await open(page);
});

test.afterEach(() => {
  expect(errors).toEqual([]);
});

test.afterAll(async () => {
  await page.close();
});

async function open(page: Page): Promise<void> {
  const body = readFileSync(OPENARENA_PK3);
  await page.route(
    (url) => url.pathname === '/content/pak2-players.pk3',
    (route) => route.fulfill({ body, contentType: 'application/octet-stream' }),
  );
  await page.goto('/tests/browser/pages/scene.html');
  await page.waitForFunction(() => (window as unknown as { sceneReady?: boolean }).sceneReady);
}

function bytes(base64: string): Pixels {
  return new Uint8Array(Buffer.from(base64, 'base64'));
}

function dump(name: string, p: Pixels): void {
  const dir = process.env.MD3TOON_SCENE_DUMP;
  if (!dir) return;
  const png = new PNG({ width: SIZE, height: SIZE });
  png.data = Buffer.from(p);
  writeFileSync(`${dir}/${name}.png`, PNG.sync.write(png));
}

function luminance(p: Pixels, i: number): number {
  return 0.299 * p[i * 4] + 0.587 * p[i * 4 + 1] + 0.114 * p[i * 4 + 2];
}

/** Pixels that are not the black background. */
function mask(p: Pixels, threshold = 24): boolean[] {
  const out: boolean[] = [];
  for (let i = 0; i < SIZE * SIZE; i++)
    out.push(p[i * 4] + p[i * 4 + 1] + p[i * 4 + 2] > threshold);
  return out;
}

function iou(a: boolean[], b: boolean[]): number {
  let both = 0;
  let either = 0;
  for (let i = 0; i < a.length; i++) {
    if (a[i] && b[i]) both++;
    if (a[i] || b[i]) either++;
  }
  return either ? both / either : 0;
}

type Api = {
  load(name: string, scene: object, style?: string, more?: object): Promise<number>;
  setFrame(frame: number): void;
  light(x: number, y: number, z: number, color?: number, intensity?: number): void;
  fog(near: number, far: number, color: number | null): void;
  toneMapping(exposure: number | null): void;
  front(distance: number): string;
  fromLight(what: 'silhouette' | 'shadow', half: number): string;
  plainShadows(): void;
  lightOff(): void;
  frontShadow(covered: boolean): void;
  timeSketch(how: 'reload' | 'switch'): Promise<number>;
  setStyle(style: string, options?: object): number;
  remember(): void;
  same(): boolean;
  material(): string;
};

function call<K extends keyof Api>(page: Page, name: K, ...args: Parameters<Api[K]>) {
  return page.evaluate(
    ([n, a]) => {
      const api = (window as unknown as { sceneTest: Record<string, (...x: unknown[]) => unknown> })
        .sceneTest;
      return api[n as string](...(a as unknown[]));
    },
    [name, args] as const,
  ) as Promise<Awaited<ReturnType<Api[K]>>>;
}

test('the scene DirectionalLight moves the tone boundary', async () => {
  // Two tones far apart, the dark one a fifth of the lit one.
  await call(page, 'load', 'sergei', { light: 'scene' }, 'cel', { ramp: { shadingFactor: 0.2 } });
  // From the viewer's right (+X), then from its left: the player faces the camera (+Z).
  await call(page, 'light', 100, 0, 0);
  const right = bytes(await call(page, 'front', 90));
  await call(page, 'light', -100, 0, 0);
  const left = bytes(await call(page, 'front', 90));
  // In each row, the pixels darker lit from the right lie left of the figure's middle, and
  // those darker lit from the left right of it.
  dump('light-right', right);
  dump('light-left', left);
  const model = mask(right);
  const counts = { darkerLeftOfMiddle: 0, darkerRightOfMiddle: 0, otherLeft: 0, otherRight: 0 };
  for (let y = 0; y < SIZE; y++) {
    let sum = 0;
    let n = 0;
    for (let x = 0; x < SIZE; x++) {
      if (model[y * SIZE + x]) {
        sum += x;
        n++;
      }
    }
    const middle = sum / n;
    for (let x = 0; x < SIZE; x++) {
      const i = y * SIZE + x;
      const d = luminance(right, i) - luminance(left, i);
      if (d < -12) x < middle ? counts.darkerLeftOfMiddle++ : counts.otherLeft++;
      if (d > 12) x > middle ? counts.darkerRightOfMiddle++ : counts.otherRight++;
    }
  }
  console.log('light', counts);
  expect(counts.darkerLeftOfMiddle).toBeGreaterThan(400);
  expect(counts.darkerLeftOfMiddle).toBeGreaterThan(2 * counts.otherLeft);
  expect(counts.darkerRightOfMiddle).toBeGreaterThan(400);
  expect(counts.darkerRightOfMiddle).toBeGreaterThan(2 * counts.otherRight);
  // The light's colour tints the tones: a red light leaves little green.
  await call(page, 'light', 100, 30, 40, 0xff0000, 1);
  const red = bytes(await call(page, 'front', 130));
  let green = 0;
  let redSum = 0;
  for (let i = 0; i < SIZE * SIZE; i++) {
    green += red[i * 4 + 1];
    redSum += red[i * 4];
  }
  console.log('red light', { green, redSum });
  expect(green).toBeLessThan(redSum * 0.05);
});

test('the scene fog darkens a far model', async () => {
  await call(page, 'load', 'sergei', { fog: true });
  await call(page, 'fog', 100, 400, null);
  const clear = bytes(await call(page, 'front', 300));
  await call(page, 'fog', 100, 400, 0x000000);
  const foggy = bytes(await call(page, 'front', 300));
  const near = bytes(await call(page, 'front', 90));
  await call(page, 'fog', 100, 400, null);
  const nearClear = bytes(await call(page, 'front', 90));
  const model = mask(clear);
  const nearModel = mask(nearClear);
  let a = 0;
  let b = 0;
  let n = 0;
  for (let i = 0; i < model.length; i++) {
    if (!model[i]) continue;
    n++;
    a += luminance(clear, i);
    b += luminance(foggy, i);
  }
  let c = 0;
  let d = 0;
  for (let i = 0; i < nearModel.length; i++) {
    if (!nearModel[i]) continue;
    c += luminance(nearClear, i);
    d += luminance(near, i);
  }
  console.log('fog', { n, far: b / a, near: d / c });
  expect(n).toBeGreaterThan(200);
  expect(b / a).toBeLessThan(0.6);
  expect(d / c).toBeGreaterThan(0.97);
});

test('an animated player casts its own shape: the shadow matches the silhouette from the light', async () => {
  await call(page, 'load', 'sergei', {});
  await call(page, 'light', 0, 80, 80);
  await call(page, 'setFrame', 0);
  const still = mask(bytes(await call(page, 'fromLight', 'silhouette', 45)));
  await call(page, 'setFrame', 40);
  const silhouette = mask(bytes(await call(page, 'fromLight', 'silhouette', 45)));
  const shadow = mask(bytes(await call(page, 'fromLight', 'shadow', 45)));
  // Sketched on the CPU-cut mesh: the same shadow.
  await call(page, 'setStyle', 'sketch', { sketch: { method: 'cpu' } });
  const cutShadow = mask(bytes(await call(page, 'fromLight', 'shadow', 45)));
  await call(page, 'setStyle', 'cel');
  await call(page, 'plainShadows');
  const plain = mask(bytes(await call(page, 'fromLight', 'shadow', 45)));
  const scores = {
    shadow: iou(shadow, silhouette),
    cutShadow: iou(cutShadow, silhouette),
    stillPose: iou(shadow, still),
    plainShadow: iou(plain, silhouette),
    area: silhouette.filter(Boolean).length,
  };
  console.log('shadow', scores);
  expect(scores.area).toBeGreaterThan(1000);
  expect(scores.shadow).toBeGreaterThan(0.8);
  expect(scores.cutShadow).toBeGreaterThan(0.8);
  expect(scores.stillPose).toBeLessThan(scores.shadow - 0.15);
  expect(scores.plainShadow).toBeLessThan(scores.shadow - 0.15);
});

test('tone mapping applies with toneMapped, and only then', async () => {
  await call(page, 'load', 'sergei', {});
  const plain = bytes(await call(page, 'front', 130));
  await call(page, 'toneMapping', 4);
  const untouched = bytes(await call(page, 'front', 130));
  expect(Buffer.from(untouched).equals(Buffer.from(plain))).toBe(true);
  await call(page, 'setStyle', 'cel', { scene: { toneMapped: true } });
  const mapped = bytes(await call(page, 'front', 130));
  await call(page, 'toneMapping', null);
  const model = mask(plain);
  let a = 0;
  let b = 0;
  for (let i = 0; i < model.length; i++) {
    if (!model[i]) continue;
    a += luminance(plain, i);
    b += luminance(mapped, i);
  }
  console.log('tone mapping', { brighter: b / a });
  // Exposure 4 through ACES: the dark player much brighter.
  expect(b / a).toBeGreaterThan(1.5);
});

test('a surface that receives shadows takes its darkest tone where one falls', async () => {
  await call(page, 'load', 'sergei', { light: 'scene', receiveShadow: true }, 'cel', {
    ramp: { shadingFactor: 0.05 },
  });
  await call(page, 'frontShadow', false);
  const lit = bytes(await call(page, 'front', 90));
  await call(page, 'frontShadow', true);
  const shadowed = bytes(await call(page, 'front', 90));
  dump('receive-lit', lit);
  dump('receive-shadowed', shadowed);
  const model = mask(lit);
  // Left of the board's edge (x = 0, the middle of the picture, with a margin): in the
  // shadow; right of it: lit as before.
  const ratio = { left: [0, 0], right: [0, 0] };
  for (let i = 0; i < model.length; i++) {
    if (!model[i]) continue;
    const x = i % SIZE;
    const side = x < 120 ? ratio.left : x > 136 ? ratio.right : undefined;
    if (!side) continue;
    side[0] += luminance(lit, i);
    side[1] += luminance(shadowed, i);
  }
  const left = ratio.left[1] / ratio.left[0];
  const right = ratio.right[1] / ratio.right[0];
  console.log('receive', { left, right });
  expect(left).toBeLessThan(0.5);
  expect(right).toBeGreaterThan(0.98);
  // Sketched, on the GPU and on the CPU-cut mesh, with every scene option: the shadow's side
  // drawn in the darkest bucket (darker than the lit side).
  const scene = { light: 'scene', receiveShadow: true, fog: true, toneMapped: true };
  for (const method of ['gpu', 'cpu']) {
    await call(page, 'setStyle', 'sketch', { scene, sketch: { method } });
    const sketched = bytes(await call(page, 'front', 90));
    const sides = [0, 0, 0, 0];
    for (let i = 0; i < model.length; i++) {
      const x = i % SIZE;
      if (!model[i] || (x >= 120 && x <= 136)) continue;
      const k = x < 120 ? 0 : 2;
      sides[k] += luminance(sketched, i);
      sides[k + 1]++;
    }
    console.log('receive, sketched', method, sides);
    expect(sides[0] / sides[1]).toBeLessThan(0.8 * (sides[2] / sides[3]));
  }
  await call(page, 'lightOff');
});

test('cel switches to sketch and back without reloading', async () => {
  await call(page, 'load', 'sergei', {});
  const cel = bytes(await call(page, 'front', 130));
  await call(page, 'remember');
  // The first switch compiles the sketch shaders.
  const coldSwitch = await call(page, 'timeSketch', 'switch');
  expect(await call(page, 'material')).toBe('md3-toon sketch (gpu)');
  const sketch = bytes(await call(page, 'front', 130));
  expect(await call(page, 'same')).toBe(true);
  const model = mask(cel);
  let changed = 0;
  let n = 0;
  for (let i = 0; i < model.length; i++) {
    if (!model[i]) continue;
    n++;
    if (Math.abs(luminance(cel, i) - luminance(sketch, i)) > 10) changed++;
  }
  expect(n).toBeGreaterThan(1000);
  expect(changed).toBeGreaterThan(n * 0.3);
  await call(page, 'setStyle', 'cel');
  const back = bytes(await call(page, 'front', 130));
  expect(await call(page, 'same')).toBe(true);
  expect(await call(page, 'material')).toBe('md3-toon cel');
  expect(Buffer.from(back).equals(Buffer.from(cel))).toBe(true);
  if (process.env.MD3TOON_SCENE_TIMING) {
    const warmSwitch = await call(page, 'timeSketch', 'switch');
    await call(page, 'setStyle', 'cel');
    const reload = await call(page, 'timeSketch', 'reload');
    console.log('to sketch and drawn, ms:', { coldSwitch, warmSwitch, reload });
  }
});
