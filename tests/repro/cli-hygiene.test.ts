/**
 * Regressions of the CLI's promises (issue 14): names from a file cannot write control
 * characters to the terminal in text mode.
 */
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { main } from '../../src/cli/main.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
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
    let out = '';
    const code = await main(['inspect', file], {
      stdout: (t) => {
        out += t;
      },
      stderr: () => {},
    });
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
