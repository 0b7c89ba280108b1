/**
 * `<md3-viewer>` and the page under the strict Content-Security-Policy the README documents: they
 * load, are styled (the element's shadow root takes a constructed stylesheet, the page links
 * lil-gui's, both of which `style-src 'self'` allows) and draw, with no violation reported.
 */
import { expect, type Page, test } from '@playwright/test';
import { count, decode, isBlue, isRed } from './pixels.js';

/** The policy the README gives sites: nothing inline, nothing from elsewhere. */
const POLICY = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'";

/**
 * The page's: the same, and lil-gui's icon font, which its stylesheet carries as a data: URL
 * (without it the panel works, its arrows and ticks unshown).
 */
const PAGE_POLICY = `${POLICY}; font-src 'self' data:`;

/** Serves `path` with a policy as a header. */
async function withPolicy(page: Page, path: string, policy = POLICY): Promise<void> {
  await page.route(`**${path}`, async (route) => {
    const response = await route.fetch();
    await route.fulfill({
      response,
      headers: { ...response.headers(), 'content-security-policy': policy },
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

test('the page works under a strict CSP: the sample, the panel styled, no violation', async ({
  page,
}) => {
  const violations: string[] = [];
  page.on('console', (m) => {
    if (/Content Security Policy/i.test(m.text())) violations.push(m.text());
  });
  await withPolicy(page, '/', PAGE_POLICY);
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-status', 'ready', { timeout: 30_000 });
  // lil-gui's stylesheet came with the page's: its panel has its dark background.
  const panel = await page
    .locator('.lil-gui.lil-root')
    .evaluate((el) => getComputedStyle(el).backgroundColor);
  expect(panel).not.toBe('rgba(0, 0, 0, 0)');
  const pic = decode(await page.locator('#view').screenshot());
  expect(count(pic, isRed)).toBeGreaterThan(40);
  expect(violations).toEqual([]);
});
