/**
 * `md3-toon render`: the page's own pipeline in headless Chromium (WebGL2 on SwiftShader when
 * there is no GPU), screenshotted to a PNG. The model is parsed here first, so bad input fails
 * with one line before any browser starts.
 */
import { existsSync } from 'node:fs';
import { readFile, stat, writeFile } from 'node:fs/promises';
import { createServer, type Server } from 'node:http';
import { extname, join, normalize, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { parseMD3 } from '../formats/md3/read.js';
import { normalizePK3Path, PK3Archive } from '../formats/pk3.js';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from './chromium.js';
import {
  type CLIIO,
  EXIT_INPUT,
  EXIT_OK,
  isFileSync,
  isParseArgsError,
  PROGRAM,
  splitTarget,
  UsageError,
  userMessage,
} from './common.js';

export const RENDER_USAGE = `Usage: md3-toon render <file.md3 | archive.pk3:path.md3> --out file.png [options]
  --width N --height N          image size in pixels (default 512 x 512)
  --mode cel                    rendering mode (cel)
  --tones N                     2..8 tones (default 2)
  --thresholds a,b,...          tones-1 ascending values of clamp(dot(N, L), 0, 1)
  --shading-factor F            each darker tone is the colour times F, in linear light (0.5)
  --light x,y,z                 towards the light, world axes (Y up)
  --outline backface|silhouette|none   (default backface)
  --outline-width N             in pixels (default 3)
  --outline-color RRGGBB        (default 000000)
  --frame N                     frame, fractions blend towards the next (default 0)
  --normals file|computed       (default file)
  --background RRGGBB           (default 20242c)
Chromium: /usr/bin/chromium, or CHROMIUM_PATH.
`;

/** Query parameters of the page, from the command's options (the page validates them too). */
const PARAMS: Record<string, string> = {
  tones: 'tones',
  thresholds: 'thresholds',
  'shading-factor': 'shading',
  light: 'light',
  outline: 'outline',
  'outline-width': 'width',
  'outline-color': 'outlineColor',
  frame: 'frame',
  normals: 'normals',
  background: 'background',
};

const STRING_OPTIONS = ['out', 'width', 'height', 'mode', ...Object.keys(PARAMS)] as const;

/** Where the built page is: dist-app/ beside dist/ (`npm run build`). */
const APP_DIR = fileURLToPath(new URL('../../dist-app/', import.meta.url));

const TYPES: Record<string, string> = {
  '.html': 'text/html',
  '.js': 'text/javascript',
  '.css': 'text/css',
  '.md3': 'application/octet-stream',
  '.tga': 'application/octet-stream',
  '.skin': 'text/plain',
  '.cfg': 'text/plain',
};

function size(value: string | undefined, name: string, fallback: number): number {
  if (value === undefined) return fallback;
  if (!/^[0-9]+$/.test(value) || Number(value) < 16 || Number(value) > 4096) {
    throw new UsageError(
      `render: --${name} wants a whole number of pixels in 16..4096, got "${value}"`,
    );
  }
  return Number(value);
}

/** Serves the built page and the model on 127.0.0.1 only. */
function serve(model: Uint8Array): Promise<{ server: Server; origin: string }> {
  const server = createServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url ?? '/', 'http://x').pathname);
    if (path === '/__input/model.md3') {
      response.writeHead(200, { 'content-type': TYPES['.md3'] });
      response.end(model);
      return;
    }
    const file = normalize(join(APP_DIR, path === '/' ? 'index.html' : path));
    if (!file.startsWith(APP_DIR.endsWith(sep) ? APP_DIR : APP_DIR + sep)) {
      response.writeHead(403).end();
      return;
    }
    readFile(file).then(
      (body) => {
        response.writeHead(200, {
          'content-type': TYPES[extname(file)] ?? 'application/octet-stream',
        });
        response.end(body);
      },
      () => response.writeHead(404).end(),
    );
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const address = server.address();
      const port = typeof address === 'object' && address ? address.port : 0;
      resolve({ server, origin: `http://127.0.0.1:${port}` });
    });
  });
}

async function readModel(arg: string): Promise<Uint8Array> {
  const target = splitTarget(arg, isFileSync);
  if (target.kind === 'file') {
    if ((await stat(target.path)).isDirectory())
      throw new Error('is a directory, not an .md3 file');
    return new Uint8Array(await readFile(target.path));
  }
  const archive = PK3Archive.open(new Uint8Array(await readFile(target.archive)));
  const entry = archive.get(target.member);
  if (entry === undefined || entry.isDirectory) {
    throw new Error(`no file "${normalizePK3Path(target.member)}" in the archive`);
  }
  return archive.read(entry);
}

/** Share of pixels that differ from the corner pixel (the background). */
function coverage(png: PNG): number {
  const d = png.data;
  let differ = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 24)
      differ++;
  }
  return differ / (png.width * png.height);
}

export async function render(args: string[], io: CLIIO): Promise<number> {
  let parsed: ReturnType<typeof parseRenderArgs>;
  try {
    parsed = parseRenderArgs(args);
  } catch (error) {
    if (isParseArgsError(error)) throw new UsageError(`render: ${error.message.split('. ')[0]}`);
    throw error;
  }
  const { values, positionals } = parsed;
  if (values.help) {
    io.stdout(RENDER_USAGE);
    return EXIT_OK;
  }
  if (positionals.length !== 1) throw new UsageError('render: give exactly one model');
  if (!values.out) throw new UsageError('render: --out file.png is required');
  if (values.mode !== undefined && values.mode !== 'cel') {
    throw new UsageError(`render: --mode "${values.mode}" is not available (cel)`);
  }
  const width = size(values.width, 'width', 512);
  const height = size(values.height, 'height', 512);
  const input = positionals[0];
  const fail = (message: string) => {
    io.stderr(`${PROGRAM}: ${input}: ${message.replace(/\s*[\r\n]+\s*/g, ' ')}\n`);
    return EXIT_INPUT;
  };

  let bytes: Uint8Array;
  try {
    bytes = await readModel(input);
    parseMD3(bytes);
  } catch (error) {
    const message = userMessage(error) ?? (error instanceof Error ? error.message : String(error));
    return fail(message);
  }
  if (!existsSync(join(APP_DIR, 'index.html'))) {
    return fail(`the page is not built (${APP_DIR}): run npm run build`);
  }
  const executablePath = CHROMIUM_PATH;
  if (!existsSync(executablePath)) {
    return fail(
      `Chromium not found at ${executablePath}: install Debian's chromium or set CHROMIUM_PATH`,
    );
  }

  const query = new URLSearchParams({ model: '/__input/model.md3', render: '1' });
  for (const [option, param] of Object.entries(PARAMS)) {
    const value = values[option as keyof typeof values];
    if (typeof value === 'string') query.set(param, value);
  }
  const { server, origin } = await serve(bytes);
  const browser = await chromium.launch({
    executablePath,
    args: [...CHROMIUM_ARGS],
  });
  try {
    const page = await browser.newPage({ viewport: { width, height }, deviceScaleFactor: 1 });
    await page.goto(`${origin}/?${query}`);
    await page.waitForSelector('body[data-status=ready], body[data-status=error]', {
      timeout: 120_000,
    });
    if ((await page.getAttribute('body', 'data-status')) === 'error') {
      return fail((await page.textContent('#status')) ?? 'the page failed');
    }
    await page.evaluate(
      () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))),
    );
    const image = await page.locator('#view').screenshot();
    if (coverage(PNG.sync.read(image)) < 0.001)
      return fail('the rendered image is blank (nothing in view)');
    await writeFile(values.out, image);
    io.stdout(`wrote ${values.out} (${width}x${height})\n`);
    return EXIT_OK;
  } finally {
    await browser.close();
    server.close();
  }
}

function parseRenderArgs(args: string[]) {
  return parseArgs({
    args,
    allowPositionals: true,
    strict: true,
    options: {
      ...Object.fromEntries(STRING_OPTIONS.map((name) => [name, { type: 'string' as const }])),
      help: { type: 'boolean', short: 'h' },
    } as Record<(typeof STRING_OPTIONS)[number], { type: 'string' }> & {
      help: { type: 'boolean'; short: 'h' };
    },
  });
}
