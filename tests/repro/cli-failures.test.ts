/**
 * Issue 14: every failure of the command is one line on stderr and a non-zero exit, never a
 * stack trace. Each failure is run here through the real command (`bin/md3-toon.js`, which loads
 * dist/ and dist-app/: `npm run build` first), so a stack trace from anywhere would show.
 */
import { type ChildProcess, execFileSync } from 'node:child_process';
import {
  cpSync,
  mkdirSync,
  mkdtempSync,
  readFileSync,
  rmSync,
  truncateSync,
  writeFileSync,
} from 'node:fs';
import { request } from 'node:http';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../../src/cli/chromium.js';
import { capture, serve } from '../../src/cli/render.js';
import { byteRange } from '../../src/cli/render-page.js';
import { type BinRun, runBin } from '../utils/cli.js';
import { makeBytes } from '../utils/md3-fixtures.js';
import { newlineSkinPk3 } from './fixtures.js';

const TOONBOT = fileURLToPath(new URL('../../public/models/players/toonbot/', import.meta.url));

type Result = BinRun;
const cli = runBin;

/** A failure as the issue wants it: a non-zero exit and one line, no stack, no error dump. */
function expectOneLine(r: Result, pattern: RegExp): void {
  expect(r.code, r.stderr).not.toBe(0);
  expect(r.code, 'killed by a signal').not.toBeNull();
  expect(r.stderr).not.toMatch(/^\s+at /m);
  expect(r.stderr).not.toMatch(/\b[A-Z][A-Za-z]*Error\b:|^Error\b/m);
  expect(r.stderr.endsWith('\n')).toBe(true);
  const lines = r.stderr.slice(0, -1).split('\n');
  expect(lines, r.stderr).toHaveLength(1);
  expect(lines[0]).toMatch(/^md3-toon: /);
  expect(lines[0]).toMatch(pattern);
}

/** The processes below `pid` (Linux `ps`): Chromium's browser, GPU and renderer processes. */
function descendants(pid: number): { pid: number; args: string }[] {
  const rows = execFileSync('ps', ['-eo', 'pid=,ppid=,args='], { encoding: 'utf8' })
    .trim()
    .split('\n')
    .map((line) => /^\s*(\d+)\s+(\d+)\s+(.*)$/.exec(line))
    .filter((m): m is RegExpExecArray => m !== null)
    .map((m) => ({ pid: Number(m[1]), ppid: Number(m[2]), args: m[3] }));
  const below = new Set([pid]);
  for (let grew = true; grew; ) {
    grew = false;
    for (const row of rows) {
      if (below.has(row.ppid) && !below.has(row.pid)) {
        below.add(row.pid);
        grew = true;
      }
    }
  }
  return rows.filter((row) => row.pid !== pid && below.has(row.pid));
}

/**
 * Kills, every 100 ms while the command runs and from `after` ms after it has a page (a renderer
 * process) on, the processes `pick` chooses among its descendants: the way a page or the browser
 * really goes away (out of memory, a crash, a kill).
 */
function killing(pick: (all: { pid: number; args: string }[]) => number[], after: number) {
  return (child: ChildProcess) => {
    let paged: number | undefined;
    const timer = setInterval(() => {
      if (child.pid === undefined) return;
      const all = descendants(child.pid);
      if (paged === undefined && all.some((p) => p.args.includes('--type=renderer'))) {
        paged = performance.now();
      }
      if (paged === undefined || performance.now() - paged < after) return;
      for (const pid of pick(all)) {
        try {
          process.kill(pid, 'SIGKILL');
        } catch {
          // Gone already.
        }
      }
    }, 100);
    child.on('close', () => clearInterval(timer));
  };
}

const dir = mkdtempSync(join(tmpdir(), 'md3-toon-failures-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const model = join(dir, 'box.md3');
beforeAll(() => writeFileSync(model, makeBytes(1)));

describe('md3-toon render: --out', () => {
  it('on a folder is one line', async () => {
    expectOneLine(await cli(['render', model, '--out', dir]), /--out .* is a folder/);
  });

  it('into a missing folder is one line, said before rendering', async () => {
    const r = await cli(['render', model, '--out', join(dir, 'no', 'such', 'x.png')]);
    expectOneLine(r, /cannot write --out .*: no folder /);
  });
});

describe('inputs that are no model', () => {
  const cases: [string, () => string, RegExp][] = [
    [
      'a file over 2 GiB - 1 (sparse)',
      () => {
        const big = join(dir, 'big.md3');
        writeFileSync(big, '');
        truncateSync(big, 2 ** 31);
        return big;
      },
      /big\.md3: is 2147483648 bytes, over the 2147483647-byte limit/,
    ],
    ['/dev/zero', () => '/dev/zero', /\/dev\/zero: is not a regular file/],
    [
      'a FIFO',
      () => {
        const fifo = join(dir, 'pipe.md3');
        execFileSync('mkfifo', [fifo]);
        return fifo;
      },
      /pipe\.md3: is not a regular file/,
    ],
    ['a missing file', () => join(dir, 'missing.md3'), /missing\.md3: no such file/],
    [
      'a file that is no MD3',
      () => {
        const text = join(dir, 'text.md3');
        writeFileSync(text, 'hello, this is no model\n');
        return text;
      },
      /text\.md3: /,
    ],
  ];
  for (const [name, make, pattern] of cases) {
    it(`${name}: render and inspect say so in one line`, async () => {
      const file = make();
      expectOneLine(await cli(['render', file, '--out', join(dir, 'x.png')]), pattern);
      expectOneLine(await cli(['inspect', file]), pattern);
    });
  }
});

describe('usage errors', () => {
  it('a bad flag value is one line, exit 2', async () => {
    const r = await cli(['render', model, '--out', join(dir, 'x.png'), '--width', '5']);
    expectOneLine(r, /--width wants a whole number of pixels in 16\.\.4096, got "5"/);
    expect(r.code).toBe(2);
    const tones = await cli(['render', model, '--out', join(dir, 'x.png'), '--tones', 'many']);
    expectOneLine(tones, /--tones "many"/);
    expect(tones.code).toBe(2);
  });

  it('an unknown flag is one line, exit 2', async () => {
    const r = await cli(['render', model, '--out', join(dir, 'x.png'), '--no-such-flag']);
    expectOneLine(r, /Unknown option '--no-such-flag'/);
    expect(r.code).toBe(2);
    const inspect = await cli(['inspect', model, '--no-such-flag']);
    expectOneLine(inspect, /nknown option '--no-such-flag'/);
    expect(inspect.code).toBe(2);
  });
});

describe('the page failing', () => {
  it("says the page's own error in one line, exit 1, and writes nothing", async () => {
    // The picture is asked for as soon as the page has loaded: the page's error comes back
    // through that request (the sketch's stroke images fail in the page, not in the CLI).
    const bad = join(dir, 'bad-stroke.png');
    writeFileSync(bad, 'not a png');
    const out = join(dir, 'never.png');
    const r = await cli([
      'render',
      model,
      '--out',
      out,
      '--mode',
      'sketch',
      '--strokes',
      [bad, bad, bad, bad].join(','),
    ]);
    expectOneLine(r, /image "\/__input\/strokes\/[0-3]\.png": not a TGA, JPG or PNG image$/);
    expect(r.code).toBe(1);
    expect(() => readFileSync(out)).toThrow();
  });
});

describe('the browser going away', () => {
  // At once (Playwright's newPage() waits on it) and once the page is loading (goto, the wait):
  // a small model's picture is taken in under 1.5 s after its page's renderer starts.
  for (const after of [0, 400]) {
    it(`a page that crashes is one line (${after} ms after it opens)`, async () => {
      const r = await cli(['render', TOONBOT, '--out', join(dir, 'crash.png')], {
        during: killing(
          (all) => all.filter((p) => p.args.includes('--type=renderer')).map((p) => p.pid),
          after,
        ),
      });
      expectOneLine(r, /toonbot\/?: the page crashed \(.*\)$/);
    }, 120_000);

    it(`a browser that closes is one line (${after} ms after it opens a page)`, async () => {
      const r = await cli(['render', TOONBOT, '--out', join(dir, 'closed.png')], {
        // The browser process: the one without --type=.
        during: killing(
          (all) => all.filter((p) => !p.args.includes('--type=')).map((p) => p.pid),
          after,
        ),
      });
      expectOneLine(r, /toonbot\/?: the (browser closed|page crashed) \(.*\)$/);
    }, 120_000);
  }

  it('a browser that does not start is one line', async () => {
    const r = await cli(['render', TOONBOT, '--out', join(dir, 'none.png')], {
      env: { ...process.env, CHROMIUM_PATH: '/bin/false' },
    });
    expectOneLine(r, /Chromium \(\/bin\/false\) did not start \(.*exited with code 1\)$/);
  }, 60_000);

  it('capture() answers a crash of the page it waits on with one line', async () => {
    const browser = await chromium.launch({
      executablePath: CHROMIUM_PATH,
      args: [...CHROMIUM_ARGS],
    });
    try {
      const page = await browser.newPage();
      const loaded = page.waitForEvent('load');
      // A page that never becomes ready: capture() waits on it until the crash.
      const shot = capture(page, 'data:text/html,<title>waiting</title>', 'png', 30_000);
      await loaded;
      const cdp = await page.context().newCDPSession(page);
      cdp.send('Page.crash').catch(() => undefined);
      const result = await shot;
      expect(typeof result).toBe('string');
      expect(result).toMatch(/^the page crashed \([^\n]*\)$/);
    } finally {
      await browser.close();
    }
  }, 60_000);
});

describe('the little server of render', () => {
  /** A raw request: the path sent as it is, as a page may send it. */
  function get(origin: string, path: string, method = 'GET', host?: string) {
    return new Promise<number>((resolve, reject) => {
      const url = new URL(origin);
      const req = request(
        {
          host: url.hostname,
          port: url.port,
          path,
          method,
          headers: host ? { host } : {},
        },
        (res) => {
          res.resume();
          resolve(res.statusCode ?? 0);
        },
      );
      req.on('error', reject);
      req.end();
    });
  }

  it('answers what it cannot serve with 400, 403, 404 or 405 and goes on', async () => {
    const input = new Map([['/__input/a%b.tga', async () => new Uint8Array([1])]]);
    const { server, origin } = await serve(input);
    try {
      expect(await get(origin, '/__input/a%25b.tga')).toBe(200);
      expect(await get(origin, '/__input/a%b.tga')).toBe(400);
      expect(await get(origin, '/__input/%zz.tga')).toBe(400);
      expect(await get(origin, '/%E0%A4%A')).toBe(400);
      expect(await get(origin, '//')).toBe(400);
      expect(await get(origin, '/a%00b')).toBe(400);
      expect(await get(origin, '/..%2F..%2F..%2Fetc%2Fpasswd')).toBe(403);
      expect(await get(origin, '/../../../etc/passwd')).toBe(404);
      expect(await get(origin, '/__input/other.md3')).toBe(404);
      expect(await get(origin, '/assets')).toBe(404);
      expect(await get(origin, '/index.html', 'POST')).toBe(405);
      expect(await get(origin, '/index.html', 'GET', 'evil.example:80')).toBe(403);
      // Still serving after all that.
      expect(await get(origin, '/__input/a%25b.tga')).toBe(200);
    } finally {
      server.close();
    }
  });

  it('answers byte ranges of the input (the page reads a pack by ranges), the rest whole', async () => {
    const body = Uint8Array.from({ length: 1000 }, (_, i) => i & 255);
    const { server, origin } = await serve(new Map([['/__input/archive.pk3', async () => body]]));
    const ask = async (range?: string) => {
      const r = await fetch(`${origin}/__input/archive.pk3`, range ? { headers: { range } } : {});
      return {
        status: r.status,
        range: r.headers.get('content-range'),
        bytes: new Uint8Array(await r.arrayBuffer()),
      };
    };
    try {
      const part = await ask('bytes=10-19');
      expect([part.status, part.range]).toEqual([206, 'bytes 10-19/1000']);
      expect(part.bytes).toEqual(body.subarray(10, 20));
      expect((await ask('bytes=-24')).bytes).toEqual(body.subarray(976));
      expect((await ask('bytes=990-')).bytes).toEqual(body.subarray(990));
      expect((await ask('bytes=990-5000')).range).toBe('bytes 990-999/1000');
      expect((await ask('bytes=1000-')).status).toBe(416);
      // Several ranges, other units, nonsense: the whole body, as RFC 9110 allows.
      for (const whole of [undefined, 'bytes=0-1,5-6', 'items=0-1', 'bytes=5-2', 'bytes=x']) {
        const r = await ask(whole);
        expect([r.status, r.bytes.length]).toEqual([200, 1000]);
      }
    } finally {
      server.close();
    }
  });

  it('byteRange reads one range of a Range header', () => {
    expect(byteRange('bytes=0-0', 10)).toEqual([0, 1]);
    expect(byteRange(' bytes=3- ', 10)).toEqual([3, 10]);
    expect(byteRange('bytes=-0', 10)).toBe('unsatisfiable');
    expect(byteRange('bytes=-20', 10)).toEqual([0, 10]);
    expect(byteRange('bytes=-', 10)).toBeUndefined();
    expect(byteRange(undefined, 10)).toBeUndefined();
  });

  it('a skin naming a file with "%" is a missing image: the render goes on', async () => {
    const folder = join(dir, 'models', 'players', 'toonbot');
    mkdirSync(folder, { recursive: true });
    cpSync(TOONBOT, folder, { recursive: true });
    cpSync(join(TOONBOT, 'visor.tga'), join(folder, '50%.tga'));
    cpSync(join(TOONBOT, 'visor.tga'), join(folder, '%zz.tga'));
    writeFileSync(
      join(folder, 'head_default.skin'),
      'tag_head,\nh_head,models/players/toonbot/50%.tga\nh_visor,models/players/toonbot/%zz.tga\n',
    );
    const out = join(dir, 'percent.png');
    const r = await cli(['render', folder, '--out', out]);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    expect(r.stdout).toMatch(/^wrote .*percent\.png \(512x512\)\n$/);
  }, 120_000);
});

describe('the pk3 of issue 14', () => {
  it('renders a 200 kB pk3 whose skin is 2e8 newlines and a NUL', async () => {
    const bytes = newlineSkinPk3();
    expect(bytes.length).toBeLessThan(250_000);
    const pk3 = join(dir, 'evil.pk3');
    const png = join(dir, 'evil.png');
    writeFileSync(pk3, bytes);
    const r = await cli(['render', pk3, '--out', png]);
    // The skin (200 MB) is over max-file: a diagnostic, and the player is drawn without it.
    expect(r.code, r.stderr).toBe(0);
    // A bare pk3: only the line that says what was chosen in it.
    expect(r.stderr).toBe(`md3-toon: ${pk3}: rendering models/players/evil (its first player)\n`);
    // The player is on it: pixels other than the corner's (the background).
    const { data } = PNG.sync.read(readFileSync(png));
    let drawn = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data.readUInt32BE(i) !== data.readUInt32BE(0)) drawn++;
    }
    expect(drawn).toBeGreaterThan(1000);
    expect(r.ms).toBeLessThan(90_000);
  }, 180_000);
});
