import { describe, expect, it } from 'vitest';
import { loadPlaywright, NO_PLAYWRIGHT } from '../../src/cli/render.js';

describe('render without Playwright installed', () => {
  it('says in one line how to install it', async () => {
    const missing = Object.assign(
      new Error("Cannot find package 'playwright-core' imported from x"),
      {
        code: 'ERR_MODULE_NOT_FOUND',
      },
    );
    expect(await loadPlaywright(() => Promise.reject(missing))).toBe(NO_PLAYWRIGHT);
    expect(NO_PLAYWRIGHT).toMatch(/npm install playwright-core$/);
    expect(NO_PLAYWRIGHT).not.toContain('\n');
  });

  it('passes on any other failure of the import, and the module when it is there', async () => {
    await expect(loadPlaywright(() => Promise.reject(new SyntaxError('broken')))).rejects.toThrow(
      'broken',
    );
    const module = await loadPlaywright();
    expect(typeof module === 'string' ? module : typeof module.chromium.launch).toBe('function');
  });
});
