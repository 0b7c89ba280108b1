/**
 * A batch's picks after the first read their bytes on the page's shared worker: unseen by the
 * automation's network watch (whose copy of every answer cost the page and the CLI), and the
 * same pictures as where the page reads them itself (no SharedWorker).
 */
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it, vi } from 'vitest';
import { PageSession } from '../../src/cli/render-page.js';
import { run } from '../utils/cli.js';
import { OPENARENA_PK3, OPENARENA_PLAYERS } from '../utils/openarena.js';

const dir = mkdtempSync(join(tmpdir(), 'md3-toon-aside-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

/**
 * `md3-toon render ...args` in this process: its exit code, and the requests for its input
 * that the page made where the automation sees them. `init` runs in the page before its own.
 */
async function render(args: string[], init?: string) {
  const seen: string[] = [];
  const open = PageSession.open.bind(PageSession);
  const spy = vi.spyOn(PageSession, 'open').mockImplementation(async (...a) => {
    const session = await open(...a);
    if (typeof session !== 'string') {
      if (init) await session.page.addInitScript(init);
      session.page.on('request', (request) => {
        if (new URL(request.url()).pathname.startsWith('/__input/')) seen.push(request.url());
      });
    }
    return session;
  });
  try {
    const r = await run('render', ...args, '--width', '96', '--height', '96');
    return { ...r, seen };
  } finally {
    spy.mockRestore();
  }
}

describe('a batch reads its later picks aside', () => {
  it('on the shared worker: the page is seen reading the first player only, same pictures', async () => {
    const first = await render([
      `${OPENARENA_PK3}:models/players/${OPENARENA_PLAYERS[0]}`,
      '--out',
      join(dir, 'first.png'),
    ]);
    expect(first.code, first.stderr).toBe(0);
    expect(first.seen.length).toBeGreaterThan(2);

    const aside = join(dir, 'aside');
    const own = join(dir, 'own');
    mkdirSync(aside);
    mkdirSync(own);
    const batch = await render([OPENARENA_PK3, '--all', '--out-dir', aside]);
    expect(batch.code, batch.stderr).toBe(0);
    // A page without shared workers reads every pick itself, as before.
    const plain = await render(
      [OPENARENA_PK3, '--all', '--out-dir', own],
      'delete globalThis.SharedWorker;',
    );
    expect(plain.code, plain.stderr).toBe(0);

    const pictures = OPENARENA_PLAYERS.map((p) => `${p}.png`);
    expect(readdirSync(aside).sort()).toEqual(pictures);
    expect(readdirSync(own).sort()).toEqual(pictures);
    for (const name of pictures) {
      const a = readFileSync(join(aside, name));
      expect(a.equals(readFileSync(join(own, name))), name).toBe(true);
    }
    // The first player's reads, as a picture of it alone makes them; the eleven others aside.
    expect(batch.seen.length).toBeLessThanOrEqual(first.seen.length + 1);
    // Where the page reads them itself, each of the others is seen too (2 rounds or more each).
    expect(plain.seen.length).toBeGreaterThan(first.seen.length + 2 * 11);
  }, 180_000);
});
