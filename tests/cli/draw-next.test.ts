/**
 * The page's hooks drawing the next pick ahead (`PictureRequest.drawNext`): the showPick that
 * asks for that pick gets the drawing made while the picture before was taken, the same picture
 * and diagnostics as a showPick without it; a showPick of another pick draws its own.
 */
import { createRequire } from 'node:module';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { CHROMIUM_PATH } from '../../src/cli/chromium.js';
import { fileBody } from '../../src/cli/file-pk3.js';
import { PageSession } from '../../src/cli/render-page.js';
import type { PickRequest, PickShown, PictureRequest } from '../../src/view/page-hooks.js';
import { OPENARENA_PK3 } from '../utils/openarena.js';

interface Hooks {
  md3toon: {
    picture(request: PictureRequest): Promise<PickShown>;
    showPick(pick: PickRequest): Promise<PickShown>;
  };
}

let session: PageSession;
beforeAll(async () => {
  const playwright = createRequire(import.meta.url)('playwright-core');
  const opened = await PageSession.open(playwright, CHROMIUM_PATH, 96, 96);
  if (typeof opened === 'string') throw new Error(opened);
  session = opened;
  const pack = await fileBody(OPENARENA_PK3);
  session.input.set('/__input/archive.pk3', async () => pack);
  // Each drawing reads its pixels back once: counted.
  await session.page.addInitScript(() => {
    const gl = WebGL2RenderingContext.prototype;
    const read = gl.readPixels;
    const count = globalThis as unknown as { reads: number };
    count.reads = 0;
    gl.readPixels = function (this: WebGL2RenderingContext, ...args: unknown[]) {
      count.reads++;
      return (read as (...a: unknown[]) => void).apply(this, args);
    } as typeof read;
  });
  await session.page.goto(
    `${session.origin}/?model=/__input/archive.pk3&player=beret&render=1&time=0`,
  );
}, 60_000);
afterAll(() => session?.close());

const reads = () => session.page.evaluate(() => (globalThis as unknown as { reads: number }).reads);
const picture = (request: PictureRequest) =>
  session.page.evaluate((r) => (window as unknown as Hooks).md3toon.picture(r), request);
const showPick = (pick: PickRequest) =>
  session.page.evaluate((p) => (window as unknown as Hooks).md3toon.showPick(p), pick);

describe('a picture that draws the next pick ahead', () => {
  it('hands its showPick that drawing; another pick is drawn as asked', async () => {
    const before = await reads();
    const beret = await picture({ png: true, next: [{ player: 'sergei' }], drawNext: true });
    // Sergei was drawn ahead; tony is asked for instead, and drawn.
    const tony = await showPick({ player: 'tony', png: true });
    const sergeiAhead = await showPick({
      player: 'sergei',
      png: true,
      next: [{ player: 'tony' }],
      drawNext: true,
    });
    const tonyAhead = await showPick({ player: 'tony', png: true });
    const tonyAgain = await showPick({ player: 'tony', png: true });
    const sergei = await showPick({ player: 'sergei', png: true });

    // Drawn: beret, sergei ahead (not asked for next), tony, sergei, tony ahead (taken), tony
    // and sergei again. (6 without drawing ahead, 8 had tony been drawn twice.)
    expect((await reads()) - before).toBe(7);
    expect(tony.png).toBeDefined();
    expect(tonyAhead.png).toBe(tony.png);
    expect(tonyAgain.png).toBe(tony.png);
    expect(sergeiAhead.png).toBe(sergei.png);
    expect(new Set([beret.png, tony.png, sergei.png]).size).toBe(3);
    // Each drawing says what it showed, not what was shown when it was taken.
    expect(tonyAhead.diagnostics).toEqual(tonyAgain.diagnostics);
    expect(sergeiAhead.diagnostics).toEqual(sergei.diagnostics);
    expect(tonyAhead.coverage).toBe(tonyAgain.coverage);
  }, 60_000);

  it('a picture asked for while a pick is drawn ahead draws what is shown once it is', async () => {
    // Asked for at once, while gargoyle (never read before) is still being built and shown.
    const shown = await session.page.evaluate(async () => {
      const { md3toon } = window as unknown as Hooks;
      await md3toon.showPick({
        player: 'tony',
        png: true,
        next: [{ player: 'gargoyle' }],
        drawNext: true,
      });
      return md3toon.picture({ png: true });
    });
    const gargoyle = await showPick({ player: 'gargoyle', png: true });
    expect(shown.png).toBe(gargoyle.png);
    expect(shown.diagnostics).toEqual(gargoyle.diagnostics);
  }, 60_000);

  it('a pick drawn ahead that does not load fails its own showPick, and the page goes on', async () => {
    await showPick({ player: 'tony', png: true, next: [{ player: 'nobody' }], drawNext: true });
    await expect(showPick({ player: 'nobody', png: true })).rejects.toThrow(/nobody/);
    const tony = await showPick({ player: 'tony', png: true });
    const again = await showPick({ player: 'tony', png: true });
    expect(tony.png).toBe(again.png);
  }, 60_000);
});
