/**
 * The built module, dist/md3-viewer.js (`npm run build`), on a static page from a plain file
 * server: no bundler, no import map, no other script. Loaded twice (two copies of the module),
 * which must not throw. The chunks beside it (dist/md3-viewer-*.js) load relative to its URL on
 * first use: sketch mode and its WebAssembly kernel, the SVG export of `toSVG()`.
 */
import { existsSync, readFileSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { extname, join, normalize } from 'node:path';
import { expect, test } from '@playwright/test';
import { count, decode, isBlue, isDark, isRed } from './pixels.js';

const MODULE = 'dist/md3-viewer.js';

const HEAD = `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>static</title><link rel="icon" href="data:,">
<script type="module" src="/md3-viewer.js"></script>`;

const PAGE = `${HEAD}
<script type="module" src="/md3-viewer.js?second-copy"></script>
</head><body style="margin:0">
<md3-viewer id="a" src="/models/players/toonbot/" background="#ffffff" style="width:200px;height:240px"></md3-viewer>
<md3-viewer id="b" src="/models/players/toonbot/" mode="sketch" background="#ffffff" style="width:200px;height:240px"></md3-viewer>
</body></html>`;

/** One cel viewer: sketch mode's code is loaded only when it is asked for. */
const CEL_PAGE = `${HEAD}
</head><body style="margin:0">
<md3-viewer id="a" src="/models/players/toonbot/" background="#ffffff" style="width:200px;height:240px"></md3-viewer>
</body></html>`;

const TYPES: Record<string, string> = {
  '.js': 'text/javascript',
  '.md3': 'application/octet-stream',
  '.tga': 'image/x-tga',
  '.skin': 'text/plain',
  '.cfg': 'text/plain',
};

let server: Server;
let origin: string;

test.beforeAll(async () => {
  expect(existsSync(MODULE), `${MODULE} is built by npm run build`).toBe(true);
  server = createServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url ?? '/', 'http://x').pathname);
    let file: string | undefined;
    if (path === '/' || path === '/cel.html') {
      response.writeHead(200, { 'content-type': 'text/html' }).end(path === '/' ? PAGE : CEL_PAGE);
      return;
    }
    if (path === '/md3-viewer.js') file = MODULE;
    else if (/^\/md3-viewer-[\w-]+\.js$/.test(path)) file = join('dist', path);
    else if (path.startsWith('/models/')) file = join('public', normalize(path));
    if (!file || !existsSync(file) || file.endsWith('/')) {
      response.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
      return;
    }
    const body = readFileSync(file);
    response
      .writeHead(200, {
        'content-type': TYPES[extname(file)] ?? 'application/octet-stream',
        'content-length': body.length,
      })
      .end(body);
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  origin = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
});

test.afterAll(async () => {
  await new Promise((resolve) => server.close(resolve));
});

test('the built module renders on a static page without a bundler, defined once from two copies', async ({
  page,
}) => {
  const errors: string[] = [];
  const scripts: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('request', (r) => {
    if (r.resourceType() === 'script')
      scripts.push(new URL(r.url()).pathname + new URL(r.url()).search);
  });
  await page.setViewportSize({ width: 420, height: 260 });
  await page.goto(`${origin}/`);
  await page.waitForFunction(
    () =>
      [...document.querySelectorAll('md3-viewer')].every(
        (e) => (e as unknown as { loaded: boolean; framesDrawn: number }).framesDrawn > 1,
      ),
    undefined,
    { timeout: 60_000 },
  );
  expect(errors).toEqual([]);
  // The sketch viewer fetched sketch mode and the kernel, and cuts in it.
  expect(scripts.sort()).toEqual([
    expect.stringMatching(/^\/md3-viewer-sketch-[\w-]+\.js$/),
    expect.stringMatching(/^\/md3-viewer-wasm-[\w-]+\.js$/),
    '/md3-viewer.js',
    '/md3-viewer.js?second-copy',
  ]);
  const engines = await page.evaluate(() => {
    const found: string[] = [];
    const b = document.querySelector('#b') as unknown as {
      stage: { scene: { traverse(f: (o: object) => void): void } };
    };
    b.stage.scene.traverse((o) => {
      const engine = (o as { buffers?: { engine?: string } }).buffers?.engine;
      if (engine) found.push(engine);
    });
    return [...new Set(found)];
  });
  expect(engines).toEqual(['wasm']);
  const cel = decode(await page.locator('#a').screenshot());
  expect(count(cel, isRed)).toBeGreaterThan(100);
  expect(count(cel, isBlue)).toBeGreaterThan(100);
  expect(count(cel, isDark)).toBeGreaterThan(100);
  const sketch = decode(await page.locator('#b').screenshot());
  expect(count(sketch, isRed)).toBe(0);
  expect(count(sketch, isDark)).toBeGreaterThan(100);
  // toSVG() fetches the SVG export.
  const svg = await page.evaluate(() =>
    (document.querySelector('#a') as unknown as { toSVG(): Promise<string> }).toSVG(),
  );
  expect(svg).toMatch(/<svg [^>]*>[\s\S]*<path d="M/);
  expect(scripts.filter((s) => /^\/md3-viewer-outline-svg-[\w-]+\.js$/.test(s))).toHaveLength(1);
});

test('a cel viewer loads sketch mode on first use, and then draws it', async ({ page }) => {
  const errors: string[] = [];
  const scripts: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('request', (r) => {
    if (r.resourceType() === 'script') scripts.push(new URL(r.url()).pathname);
  });
  await page.setViewportSize({ width: 220, height: 260 });
  await page.goto(`${origin}/cel.html`);
  await page.waitForFunction(
    () => (document.querySelector('#a') as unknown as { framesDrawn: number }).framesDrawn > 1,
    undefined,
    { timeout: 60_000 },
  );
  expect(scripts).toEqual(['/md3-viewer.js']);
  const cel = decode(await page.locator('#a').screenshot());
  expect(count(cel, isRed)).toBeGreaterThan(100);
  const delay = await page.evaluate(async () => {
    const a = document.querySelector('#a') as unknown as HTMLElement & {
      updateComplete: Promise<void>;
    };
    const start = performance.now();
    a.setAttribute('mode', 'sketch');
    await a.updateComplete;
    return performance.now() - start;
  });
  console.log(`standalone: cel to the first sketch frame in ${delay.toFixed(0)} ms`);
  expect(scripts.sort()).toEqual([
    expect.stringMatching(/^\/md3-viewer-sketch-[\w-]+\.js$/),
    expect.stringMatching(/^\/md3-viewer-wasm-[\w-]+\.js$/),
    '/md3-viewer.js',
  ]);
  const engines = await page.evaluate(() => {
    const found: string[] = [];
    const a = document.querySelector('#a') as unknown as {
      stage: { scene: { traverse(f: (o: object) => void): void } };
    };
    a.stage.scene.traverse((o) => {
      const engine = (o as { buffers?: { engine?: string } }).buffers?.engine;
      if (engine) found.push(engine);
    });
    return [...new Set(found)];
  });
  expect(engines).toEqual(['wasm']);
  const sketch = decode(await page.locator('#a').screenshot());
  expect(count(sketch, isRed)).toBe(0);
  expect(count(sketch, isDark)).toBeGreaterThan(100);
  // Back to cel and to sketch again: nothing more to load.
  await page.evaluate(async () => {
    const a = document.querySelector('#a') as unknown as HTMLElement & {
      updateComplete: Promise<void>;
    };
    a.setAttribute('mode', 'cel');
    await a.updateComplete;
    a.setAttribute('mode', 'sketch');
    await a.updateComplete;
  });
  expect(scripts).toHaveLength(3);
  expect(errors).toEqual([]);
});
