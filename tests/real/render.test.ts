import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';
import { afterAll, describe, expect, it } from 'vitest';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';

/** The real command (dist/ and dist-app/ built by `npm run build`, which the test command runs). */
const BIN = fileURLToPath(new URL('../../bin/md3-toon.js', import.meta.url));

function cli(...args: string[]): Promise<{ code: number | null; stdout: string; stderr: string }> {
  return new Promise((resolve, reject) => {
    const child = spawn(process.execPath, [BIN, ...args]);
    let stdout = '';
    let stderr = '';
    child.stdout.on('data', (d) => {
      stdout += d;
    });
    child.stderr.on('data', (d) => {
      stderr += d;
    });
    child.on('error', reject);
    child.on('close', (code) => resolve({ code, stdout, stderr }));
  });
}

const dir = mkdtempSync(join(tmpdir(), 'md3-toon-render-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('md3-toon render', () => {
  it('renders an OpenArena player surface cel-shaded with an outline', async () => {
    readOpenArenaPk3(); // fails, never skips, without the package
    const out = join(dir, 'sergei-upper.png');
    const r = await cli(
      'render',
      `${OPENARENA_PK3}:models/players/sergei/upper.md3`,
      '--out',
      out,
      '--width',
      '256',
      '--height',
      '256',
      '--background',
      'ffffff',
      '--outline-width',
      '3',
    );
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const png = PNG.sync.read(readFileSync(out));
    expect([png.width, png.height]).toEqual([256, 256]);
    let model = 0;
    let dark = 0;
    for (let i = 0; i < png.data.length; i += 4) {
      const [red, green, blue] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (red + green + blue < 3 * 250) model++;
      if (red + green + blue < 90) dark++;
    }
    // Not blank: the model covers a good part of the picture, and the outline is there.
    expect(model / (256 * 256)).toBeGreaterThan(0.05);
    expect(dark).toBeGreaterThan(200);
  }, 120_000);

  it('fails with one line and exit code 1 on a broken model, writing nothing', async () => {
    const broken = join(dir, 'broken.md3');
    const sample = readFileSync(
      fileURLToPath(new URL('../../public/models/players/toonbot/head.md3', import.meta.url)),
    );
    writeFileSync(broken, sample.subarray(0, 2000));
    const out = join(dir, 'broken.png');
    const r = await cli('render', broken, '--out', out);
    expect(r.code).toBe(1);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/broken\.md3: header: ofsEnd/);
    expect(existsSync(out)).toBe(false);
  });

  it('reports bad options as usage errors', async () => {
    const r = await cli('render', 'x.md3');
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/--out file\.png is required/);
  });
});
