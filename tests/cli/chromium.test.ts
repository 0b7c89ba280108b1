import { readFileSync } from 'node:fs';
import { chromium } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import {
  CHROMIUM_ARGS,
  CHROMIUM_PATH,
  PLAYWRIGHT_DISABLED_FEATURES,
} from '../../src/cli/chromium.js';
import { loadPlaywright, PageSession } from '../../src/cli/render-page.js';

/** The features each `--disable-features` of a command line names, in order. */
function disabledLists(commandLine: string[]): string[][] {
  return commandLine
    .filter((arg) => arg.startsWith('--disable-features='))
    .map((arg) => arg.slice('--disable-features='.length).split(','));
}

describe('the Chromium the CLI starts', () => {
  it('keeps every feature Playwright disables in the one --disable-features Chromium reads', async () => {
    const server = await chromium.launchServer({
      executablePath: CHROMIUM_PATH,
      args: [...CHROMIUM_ARGS],
    });
    try {
      const pid = server.process().pid;
      expect(pid).toBeDefined();
      const commandLine = readFileSync(`/proc/${pid}/cmdline`, 'utf8').split('\0');
      const lists = disabledLists(commandLine);
      // Playwright's own, then ours: Chromium reads the last of a repeated switch.
      expect(lists.length).toBe(2);
      const [playwright, read] = lists;
      expect(playwright.length).toBeGreaterThan(3);
      // A Playwright that disables more than the list was written from: update the list.
      expect(playwright.filter((f) => !read.includes(f))).toEqual([]);
      expect([...PLAYWRIGHT_DISABLED_FEATURES].sort()).toEqual([...playwright].sort());
      expect(read).toContain('WebUIOmniboxPopup');
    } finally {
      await server.close();
    }
  }, 60_000);

  it("builds no address-bar popup page beside the picture's (a second renderer's CPU)", async () => {
    const playwright = await loadPlaywright();
    if (typeof playwright === 'string') throw new Error(playwright);
    // Without the flag Chromium builds it: the check below sees it.
    const plain = await playwright.chromium.launch({
      executablePath: CHROMIUM_PATH,
      args: CHROMIUM_ARGS.filter((a) => !a.startsWith('--disable-features=')),
    });
    const targets = async (browser: typeof plain) => {
      const cdp = await browser.newBrowserCDPSession();
      const { targetInfos } = await cdp.send('Target.getTargets', { filter: [{}] });
      return targetInfos.map((t) => `${t.type} ${t.url}`);
    };
    try {
      await plain.newPage();
      expect((await targets(plain)).some((t) => t.includes('omnibox-popup'))).toBe(true);
    } finally {
      await plain.close();
    }
    const session = await PageSession.open(playwright, CHROMIUM_PATH, 64, 64);
    if (typeof session === 'string') throw new Error(session);
    try {
      const browser = session.page.context().browser();
      if (!browser) throw new Error('no browser');
      const seen = await targets(browser);
      expect(seen.some((t) => t.startsWith('page '))).toBe(true);
      expect(seen.filter((t) => t.startsWith('browser_ui'))).toEqual([]);
    } finally {
      await session.close();
    }
  }, 60_000);
});
