/**
 * `<md3-viewer>` and the page under the strict Content-Security-Policy the README documents: they
 * load, are styled (the element's shadow root takes a constructed stylesheet, the page links
 * lil-gui's, both of which `style-src 'self'` allows) and draw, with no violation reported. The
 * page's policy is the element's: lil-gui's icon font, a data: URL in its stylesheet, is a file
 * of the build's (vite.config.ts), which `default-src 'self'` allows.
 */
import { existsSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { createServer } from 'node:http';
import { extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, type Page, test } from '@playwright/test';
import { count, decode, isBlue, isRed } from './pixels.js';

/** The policy the README gives sites: nothing inline, nothing from elsewhere. */
const POLICY = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'";

/** Serves `path` of the dev server with a policy as a header. */
async function withPolicy(page: Page, path: string): Promise<void> {
  await page.route(`**${path}`, async (route) => {
    const response = await route.fetch();
    await route.fulfill({
      response,
      headers: { ...response.headers(), 'content-security-policy': POLICY },
    });
  });
}

test('<md3-viewer> works under a strict CSP, with no violation', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await withPolicy(page, '/tests/browser/pages/element-csp.html');
  await page.goto('/tests/browser/pages/element-csp.html');
  const viewer = page.locator('md3-viewer');
  await page.waitForFunction(() => document.querySelector('md3-viewer')?.loaded === true, null, {
    timeout: 40_000,
  });
  await page.evaluate(() => document.querySelector('md3-viewer')?.updateComplete);
  // Styled: the canvas-like default size (a blocked <style> left it 300 x 17).
  const box = await viewer.boundingBox();
  expect([Math.round(box?.width ?? 0), Math.round(box?.height ?? 0)]).toEqual([300, 150]);
  const pic = decode(await viewer.screenshot());
  expect(count(pic, isRed)).toBeGreaterThan(40);
  expect(count(pic, isBlue)).toBeGreaterThan(40);
  // Sketch mode compiles the subdivision kernel, which 'wasm-unsafe-eval' allows.
  await page.evaluate(() => document.querySelector('md3-viewer')?.setAttribute('mode', 'sketch'));
  await page.evaluate(() => document.querySelector('md3-viewer')?.updateComplete);
  expect(await page.evaluate(() => window.cspViolations)).toEqual([]);
  expect(errors).toEqual([]);
});

/** Checks the page at `url` under {@link POLICY}: ready, the panel styled, its font, no violation. */
async function checkPage(page: Page, url: string, policyOn: string): Promise<void> {
  const violations: string[] = [];
  page.on('console', (m) => {
    if (/Content Security Policy/i.test(m.text())) violations.push(m.text());
  });
  const fonts: { url: string; status: number }[] = [];
  page.on('response', (r) => {
    if (/\.woff2(\?|$)/.test(r.url())) fonts.push({ url: r.url(), status: r.status() });
  });
  await page.addInitScript(() => {
    const seen: string[] = [];
    Object.assign(window, { cspViolations: seen });
    document.addEventListener('securitypolicyviolation', (e) =>
      seen.push(`${e.violatedDirective} ${e.blockedURI}`),
    );
  });
  if (policyOn) await withPolicy(page, policyOn);
  await page.goto(url);
  await expect(page.locator('body')).toHaveAttribute('data-status', 'ready', { timeout: 30_000 });
  // lil-gui's stylesheet came with the page's: its panel has its dark background.
  const panel = await page
    .locator('.lil-gui.lil-root')
    .evaluate((el) => getComputedStyle(el).backgroundColor);
  expect(panel).not.toBe('rgba(0, 0, 0, 0)');
  // Its icon font loads (from a data: URL it would be blocked: the face's status "error").
  const face = await page.evaluate(async () => {
    const faces = [...document.fonts].filter((f) => f.family.replace(/["']/g, '') === 'lil-gui');
    const statuses = await Promise.all(
      faces.map((f) =>
        f.load().then(
          () => f.status,
          () => f.status,
        ),
      ),
    );
    return { statuses, check: document.fonts.check('12px "lil-gui"') };
  });
  expect(face).toEqual({ statuses: ['loaded'], check: true });
  expect(fonts).toHaveLength(1);
  expect(fonts[0].url).toMatch(/\/assets\/lil-gui-icons-[0-9a-f]{8}\.woff2$/);
  expect(fonts[0].status).toBe(200);
  const pic = decode(await page.locator('#view').screenshot());
  expect(count(pic, isRed)).toBeGreaterThan(40);
  expect(await page.evaluate(() => window.cspViolations)).toEqual([]);
  expect(violations).toEqual([]);
}

test('the page works under the same strict CSP: the sample, the panel and its font, no violation', async ({
  page,
}) => {
  await checkPage(page, '/', '/');
});

/** dist-app/, built by `npm run build`, served as a site would, every answer with {@link POLICY}. */
const DIST_APP = fileURLToPath(new URL('../../dist-app/', import.meta.url));
const TYPES: Record<string, string> = {
  '.html': 'text/html',
  '.js': 'text/javascript',
  '.css': 'text/css',
  '.svg': 'image/svg+xml',
  '.woff2': 'font/woff2',
};

test('the built page (dist-app) works under the same strict CSP, its font a file of the build', async ({
  page,
}) => {
  expect(existsSync(join(DIST_APP, 'index.html')), 'npm run build first').toBe(true);
  const server = createServer((request, response) => {
    const path = new URL(request.url ?? '/', 'http://x').pathname;
    const file = normalize(join(DIST_APP, path.endsWith('/') ? `${path}index.html` : path));
    if (!file.startsWith(DIST_APP)) {
      response.writeHead(403).end();
      return;
    }
    readFile(file).then(
      (body) => {
        response.writeHead(200, {
          'content-type': TYPES[extname(file)] ?? 'application/octet-stream',
          'content-security-policy': POLICY,
        });
        response.end(body);
      },
      () => response.writeHead(404).end(),
    );
  });
  await new Promise<void>((done) => server.listen(0, '127.0.0.1', done));
  try {
    const address = server.address();
    const port = typeof address === 'object' && address ? address.port : 0;
    await checkPage(page, `http://127.0.0.1:${port}/`, '');
  } finally {
    server.close();
  }
});
