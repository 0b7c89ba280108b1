/**
 * Regressions of the CLI's promises (issue 14): names from a file cannot write control
 * characters to the terminal in text mode; a device, a FIFO or a file too big to read is one
 * line at once, before a byte is read.
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { run } from '../utils/cli.js';
import { makeModel } from '../utils/md3-fixtures.js';

const dir = mkdtempSync(join(tmpdir(), 'md3-toon-hygiene-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('md3-toon inspect in text mode', () => {
  it('escapes control characters in names from the file (no terminal escape injection)', async () => {
    const model = makeModel(1);
    model.name = 'evil\u001b[2J\rfake';
    model.surfaces[0].name = 'a\nmodel.md3: all fine';
    model.surfaces[0].shaders = [{ name: 'x\u009b31m', index: 0 }];
    const file = join(dir, 'evil.md3');
    writeFileSync(file, writeMD3(model));
    const { code, stdout: out } = await run('inspect', file);
    expect(code).toBe(0);
    expect(out).toContain('evil\\x1b[2J\\x0dfake');
    expect(out).toContain('a\\x0amodel.md3: all fine');
    expect(out).toContain('x\\x9b31m');
    for (let i = 0; i < out.length; i++) {
      const c = out.charCodeAt(i);
      if (c !== 10) expect(c < 0x20 || (c >= 0x7f && c <= 0x9f), `char ${c} at ${i}`).toBe(false);
    }
  });
});

describe('inputs that are no file to read', () => {
  it('refuses /dev/zero at once (it grew to 4.3 GB)', async () => {
    const t0 = performance.now();
    const r = await run('inspect', '/dev/zero');
    expect(performance.now() - t0).toBeLessThan(5000);
    expect(r.code).toBe(1);
    expect(r.stderr.trim().split('\n')).toEqual([
      'md3-toon: /dev/zero: is not a regular file (a device, FIFO or socket): not read',
    ]);
  });

  it('refuses a FIFO without waiting for a writer', async () => {
    const fifo = join(dir, 'pipe.md3');
    execFileSync('mkfifo', [fifo]);
    const r = await run('inspect', fifo);
    expect(r.code).toBe(1);
    expect(r.stderr).toMatch(/pipe\.md3: is not a regular file/);
  });

  it('refuses a file over 2 GiB before reading it (a sparse one: no disk used)', async () => {
    const big = join(dir, 'big.pk3');
    execFileSync('truncate', ['-s', '3G', big]);
    const r = await run('inspect', big);
    expect(r.code).toBe(1);
    expect(r.stderr).toMatch(/big\.pk3: is 3221225472 bytes, over the 2147483647-byte limit/);
  });
});
