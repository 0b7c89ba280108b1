/**
 * `md3-toon render`: the page's own pipeline in headless Chromium (WebGL2 on SwiftShader when
 * there is no GPU), screenshotted to a PNG. The model is parsed here first, so bad input fails
 * with one line before any browser starts.
 */
import { existsSync } from 'node:fs';
import { readFile, stat, writeFile } from 'node:fs/promises';
import { createServer, type IncomingMessage, type Server, type ServerResponse } from 'node:http';
import { dirname, extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import type { Browser, Page } from 'playwright-core';
import { messageOf } from '../formats/error.js';
import { parseMD3 } from '../formats/md3/read.js';
import {
  budgetOf,
  readSettings,
  SETTINGS,
  type SettingKey,
  settingsFor,
} from '../view/settings.js';
import { settingsHelp, wrap } from '../view/settings-docs.js';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from './chromium.js';
import {
  type CLIIO,
  EXIT_INPUT,
  EXIT_OK,
  isArchiveFile,
  isFileSync,
  isFolderSync,
  isParseArgsError,
  PROGRAM,
  printable,
  readInputFile,
  splitTarget,
  UsageError,
  userMessage,
} from './common.js';
import { readPlayer } from './content-input.js';
import { neededFiles, openStack, pickIn, stackArchive } from './content-stack.js';

/** The drawing settings the CLI takes, each a flag of the setting's name (and older names). */
const CLI_SETTINGS = settingsFor('cli');

/** Every settings flag and the setting it sets. */
const SETTING_FLAGS = new Map<string, SettingKey>(
  CLI_SETTINGS.flatMap((k) => [SETTINGS[k].name, ...SETTINGS[k].flagAliases].map((f) => [f, k])),
);

export const RENDER_USAGE = `Usage: md3-toon render [--pak PACK]... <model> --out file.png|file.svg [options]
  <model>: file.md3, archive.pk3:path.md3, or a player: archive.pk3:models/players/NAME
  or a models/players/NAME folder (legs, torso and head assembled on their tags);
  game-folder:path.md3 and game-folder:models/players/NAME from a game folder (baseoa/, a mod
  folder: its .pk3 files and .pk3dir folders in name order, later over earlier, its loose
  files over all of them, as the game mounts it);
  a bare archive.pk3 or game folder: its first player, else its first model (as the page shows
  it), said on stderr. A model's shaders and images are looked up in the same content.
  --pak PACK                    a .pk3, .pk3dir or game folder mounted under <model>'s content;
                                repeat it: each later one, and <model>'s own, overrides earlier
  --out FILE                    a .png picture, or a .svg of the outline's visible lines
  --width N --height N          image size in pixels (default 512 x 512)
Drawing settings (the page's URL parameters and <md3-viewer>'s attributes of the same names):
${settingsHelp()}${wrap(`Older names still accepted: ${CLI_SETTINGS.flatMap((k) => SETTINGS[k].flagAliases.map((a) => `--${a} (--${SETTINGS[k].name})`)).join(', ')}.`, '', 0, 100).join('\n')}
Chromium: /usr/bin/chromium, or CHROMIUM_PATH.
`;

const STRING_OPTIONS = ['out', 'width', 'height', ...SETTING_FLAGS.keys()] as const;

/** The settings only a player has: a usage error for one .md3. */
const PLAYER_SETTINGS: ReadonlySet<SettingKey> = new Set([
  'skin',
  'legsAnimation',
  'torsoAnimation',
  'time',
  'lod',
]);
/** The settings that name an animation, checked against the player's animation.cfg. */
const ANIMATION_SETTINGS: ReadonlySet<SettingKey> = new Set(['legsAnimation', 'torsoAnimation']);

/**
 * The page's query for the settings flags given: each under the setting's name. The values are
 * checked as the page reads them; an invalid one is a usage error naming the flag as given.
 * @throws UsageError
 */
export function settingsQuery(
  values: Record<string, string | boolean | undefined>,
): URLSearchParams {
  const given = new Map<SettingKey, string>();
  for (const [flag, key] of SETTING_FLAGS) {
    // The name before its older names, as readSettings reads them: the value checked is sent.
    if (typeof values[flag] === 'string' && !given.has(key)) given.set(key, flag);
  }
  const query = new URLSearchParams();
  readSettings(
    (name) => {
      const value = values[name];
      return typeof value === 'string' ? value : undefined;
    },
    {
      face: 'cli',
      warn: (message, invalid) => {
        throw new UsageError(
          invalid
            ? `render: --${invalid.given} ${JSON.stringify(invalid.text)}: expected ${invalid.expected}`
            : `render: ${message}`,
        );
      },
    },
  );
  for (const [key, flag] of given) query.set(SETTINGS[key].name, values[flag] as string);
  return query;
}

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
  '.svg': 'image/svg+xml',
  '.woff2': 'font/woff2',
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

/** What the page is given to show: files at URL paths below `/__input/`. */
export type Input = Map<string, () => Promise<Uint8Array | string>>;

/**
 * The path a request asks for, decoded; undefined for one that cannot name a file: a URL that
 * does not parse (`//`), a malformed escape (a file named `50%.tga` asked for as it is) or a NUL.
 */
export function requestPath(url: string | undefined): string | undefined {
  let path: string;
  try {
    path = decodeURIComponent(new URL(url ?? '/', 'http://x').pathname);
  } catch {
    return undefined;
  }
  return path.includes('\0') ? undefined : path;
}

/**
 * Serves the built page and the input on 127.0.0.1 only, to requests naming that address as
 * their host (a page elsewhere that rebinds a name to 127.0.0.1 gets 403). Never throws: a path
 * that cannot be decoded is 400 (the page reports the file as missing), one outside the page's
 * folder 403, anything else not there 404.
 */
export function serve(input: Input): Promise<{ server: Server; origin: string }> {
  let host = '';
  const answer = (request: IncomingMessage, response: ServerResponse) => {
    if (request.headers.host !== host) {
      response.writeHead(403).end();
      return;
    }
    if (request.method !== 'GET' && request.method !== 'HEAD') {
      response.writeHead(405, { allow: 'GET, HEAD' }).end();
      return;
    }
    const path = requestPath(request.url);
    if (path === undefined) {
      response.writeHead(400).end();
      return;
    }
    const item = input.get(path);
    if (item) {
      item().then(
        (body) => {
          response.writeHead(200, {
            'content-type': typeof body === 'string' ? 'application/json' : TYPES['.md3'],
          });
          response.end(body);
        },
        () => response.writeHead(500).end(),
      );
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
  };
  const server = createServer((request, response) => {
    try {
      answer(request, response);
    } catch {
      // Nothing above should throw; if it does, that request fails, never the render.
      if (!response.headersSent) response.writeHead(500);
      response.end();
    }
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const address = server.address();
      const port = typeof address === 'object' && address ? address.port : 0;
      host = `127.0.0.1:${port}`;
      resolve({ server, origin: `http://${host}` });
    });
  });
}

/**
 * The page's `model` (and `player`) for the argument, the files to serve, and, for a bare pk3
 * or folder, what was chosen in it. One .md3 is served alone; anything else is the stack of
 * `paks` and the target, served as one archive the page picks the model or player from, so a
 * model's shaders find their scripts and images as a player's do: a lone pk3 as it is, a stack
 * or folder as a stored archive of the files the pick needs ({@link neededFiles}).
 */
async function readInput(
  arg: string,
  values: Record<string, string | boolean | undefined>,
  paks: readonly string[],
): Promise<{
  input: Input;
  query: Record<string, string>;
  chose?: string;
  problems: readonly string[];
}> {
  const target = splitTarget(arg, isFileSync, isFolderSync);
  // The budget the flags give (checked already by settingsQuery), for what is read here too.
  const budget = budgetOf(
    readSettings((name) => (typeof values[name] === 'string' ? values[name] : undefined), {
      face: 'cli',
      warn: () => {},
    }),
  );
  const skin = typeof values.skin === 'string' ? values.skin.toLowerCase() : 'default';
  const playerFlags = (what: string) => {
    for (const [flag, key] of SETTING_FLAGS) {
      if (values[flag] !== undefined && PLAYER_SETTINGS.has(key)) {
        throw new UsageError(`render: --${flag} is for players; ${what} is one .md3`);
      }
    }
  };
  if (target.kind === 'file' && isFileSync(target.path) && !(await isArchiveFile(target.path))) {
    if (paks.length > 0) {
      throw new UsageError(`render: --pak stacks packs under a .pk3 or folder; ${arg} is one .md3`);
    }
    playerFlags(arg);
    const bytes = await readInputFile(target.path);
    parseMD3(bytes, { file: arg, largeModels: budget.largeModels });
    return {
      input: new Map([['/__input/model.md3', async () => bytes]]),
      query: { model: '/__input/model.md3' },
      problems: [],
    };
  }
  const base = target.kind === 'file' ? target.path : target.archive;
  const stack = await openStack([...paks, base], budget);
  const pick = pickIn(stack, target.kind === 'member' ? target.member : '');
  const chose = !pick.chosen
    ? undefined
    : 'player' in pick
      ? `rendering models/players/${pick.player} (its first player)`
      : `rendering ${pick.model} (its first model; it has no players)`;
  if ('model' in pick) {
    playerFlags(pick.model);
    parseMD3(await stack.vfs.read(pick.model), {
      file: pick.model,
      largeModels: budget.largeModels,
    });
  } else {
    const player = await readPlayer(stack, pick.player, skin);
    for (const [flag, key] of SETTING_FLAGS) {
      if (!ANIMATION_SETTINGS.has(key)) continue;
      const name = values[flag];
      if (typeof name === 'string' && player.animation && !(name in player.animation.byName)) {
        throw new Error(
          `--${flag} ${name}: player ${player.player.name} has no such animation; it has ${player.animation.animations.map((a) => a.name).join(', ')}`,
        );
      }
    }
  }
  // A model is served in an archive of its own files, where it is the first model the page
  // picks (the page's model= takes no path inside a .pk3 to a .md3); a player is named.
  const bytes =
    stack.single !== undefined && 'player' in pick
      ? stack.single
      : await stackArchive(stack, await neededFiles(stack, pick));
  const input: Input = new Map([['/__input/archive.pk3', async () => bytes]]);
  const query: Record<string, string> =
    'model' in pick
      ? { model: '/__input/archive.pk3' }
      : { model: '/__input/archive.pk3', player: pick.player };
  return { input, query, problems: stack.problems, ...(chose ? { chose } : {}) };
}

async function isFolder(path: string): Promise<boolean> {
  return stat(path).then(
    (s) => s.isDirectory(),
    () => false,
  );
}

/** Share of pixels that differ from the corner pixel (the background). */
/**
 * The share of a screenshot's pixels that differ from its first (the background), found by the
 * page itself: the browser decodes the PNG, so the command needs no PNG package.
 */
async function coverage(page: Page, png: Buffer): Promise<number> {
  return page.evaluate(async (base64) => {
    const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const context = canvas.getContext('2d');
    if (!context) return 1;
    context.drawImage(bitmap, 0, 0);
    const d = context.getImageData(0, 0, bitmap.width, bitmap.height).data;
    let differ = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 24) {
        differ++;
      }
    }
    return differ / (bitmap.width * bitmap.height);
  }, png.toString('base64'));
}

/** What `render` says when Playwright's core is not installed: the one line to install it. */
export const NO_PLAYWRIGHT =
  "Playwright's core, which render drives Chromium with, is not installed: npm install playwright-core";

/**
 * Playwright's core (an optional peer: a web app using the library does not need it), or the
 * line saying how to install it.
 */
export async function loadPlaywright(
  load: () => Promise<typeof import('playwright-core')> = () => import('playwright-core'),
): Promise<typeof import('playwright-core') | string> {
  try {
    return await load();
  } catch (error) {
    const code = (error as { code?: unknown }).code;
    if (code === 'ERR_MODULE_NOT_FOUND' || /Cannot find (module|package)/.test(messageOf(error))) {
      return NO_PLAYWRIGHT;
    }
    throw error;
  }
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
  const { pak, ...flags } = values;
  const paks = pak ?? [];
  if (!values.out) throw new UsageError('render: --out file.png is required');
  // The page would take its default for a bad value, with a warning: here it is an error.
  // --strokes names image files here: the page reads them where the CLI serves them.
  const strokeFiles = typeof values.strokes === 'string' ? values.strokes.split(',') : [];
  const strokePaths = strokeFiles.map(
    (file, i) => `/__input/strokes/${i}${extname(file.trim()).toLowerCase()}`,
  );
  const query = settingsQuery({
    ...flags,
    ...(strokeFiles.length > 0 ? { strokes: strokePaths.join(',') } : {}),
  });
  query.set('render', '1');
  const width = size(values.width, 'width', 512);
  const height = size(values.height, 'height', 512);
  const input = positionals[0];
  const fail = (message: string) => {
    io.stderr(
      `${PROGRAM}: ${printable(input)}: ${printable(message.replace(/\s*[\r\n]+\s*/g, ' '))}\n`,
    );
    return EXIT_INPUT;
  };

  let served: Awaited<ReturnType<typeof readInput>>;
  try {
    served = await readInput(input, flags, paks);
  } catch (error) {
    if (error instanceof UsageError) throw error;
    const message = userMessage(error) ?? messageOf(error);
    return fail(message);
  }
  for (const problem of served.problems) io.stderr(`${PROGRAM}: ${printable(problem)}\n`);
  if (served.chose) io.stderr(`${PROGRAM}: ${printable(input)}: ${printable(served.chose)}\n`);
  if (existsSync(values.out) && (await stat(values.out)).isDirectory()) {
    return fail(`--out ${values.out} is a folder: give a file name such as picture.png`);
  }
  // Said before the render, not after it: the picture would have nowhere to go.
  if (!(await isFolder(dirname(resolve(values.out))))) {
    return fail(`cannot write --out ${values.out}: no folder ${dirname(values.out)}`);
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

  for (const [i, file] of strokeFiles.entries()) {
    const path = file.trim();
    if (!isFileSync(path)) return fail(`--strokes: no image file ${path}`);
    served.input.set(strokePaths[i], () => readInputFile(path));
  }
  for (const [key, value] of Object.entries(served.query)) query.set(key, value);
  // A picture of a moment: players stand at time 0 unless --time says otherwise.
  if (served.query.player && !query.has('time')) query.set('time', '0');
  // And a model from content at frame 0 unless --frame says, as a bare .md3 is.
  if (
    served.query.model === '/__input/archive.pk3' &&
    !served.query.player &&
    !query.has('frame')
  ) {
    query.set('frame', '0');
  }
  const playwright = await loadPlaywright();
  if (typeof playwright === 'string') return fail(playwright);
  const { server, origin } = await serve(served.input);
  try {
    let browser: Browser;
    try {
      browser = await playwright.chromium.launch({ executablePath, args: [...CHROMIUM_ARGS] });
    } catch (error) {
      return fail(`Chromium (${executablePath}) did not start (${launchFailure(error)})`);
    }
    try {
      let page: Page;
      try {
        // Raced with the browser's end: a newPage() of a browser killed meanwhile can wait forever.
        page = await Promise.race([
          browser.newPage({ viewport: { width, height }, deviceScaleFactor: 1 }),
          new Promise<never>((_, reject) =>
            browser.once('disconnected', () => reject(new Error('disconnected'))),
          ),
        ]);
      } catch (error) {
        return fail(pageFailure(error, false));
      }
      const svg = /\.svg$/i.test(values.out);
      const shot = await capture(page, `${origin}/?${query}`, svg ? 'svg' : 'png');
      if (typeof shot === 'string') return fail(shot);
      if (svg ? !shot.includes('<path') : (await coverage(page, shot)) < 0.001) {
        return fail(
          svg
            ? 'no outline in view: the SVG would be empty (is --outline none?)'
            : 'the rendered image is blank (nothing in view)',
        );
      }
      try {
        await writeFile(values.out, shot);
      } catch (error) {
        // One line, never a stack trace: no permission, a full disk.
        return fail(`cannot write --out ${values.out}: ${messageOf(error)}`);
      }
      io.stdout(`wrote ${values.out} (${width}x${height})\n`);
      return EXIT_OK;
    } finally {
      // Closing a browser that crashed or was killed can fail too: it is gone either way.
      await browser.close().catch(() => undefined);
    }
  } finally {
    server.close();
  }
}

/** How long the page may take to show the model. */
const READY_TIMEOUT_MS = 120_000;

/**
 * The page at `url` screenshotted once it is ready (`body[data-status=ready]`), or why not, as
 * one line: the page's own error, or the page crashed, the browser closed, or it took over
 * `timeout` ms. Any page of any browser: it throws for nothing the page or the browser does.
 */
export async function capture(
  page: Page,
  url: string,
  kind: 'png' | 'svg' = 'png',
  timeout = READY_TIMEOUT_MS,
): Promise<Buffer | string> {
  let crashed = false;
  // Raced with the page's end: a call on a page whose browser went away can wait forever.
  const gone = new Promise<string>((resolve) => {
    page.once('crash', () => {
      crashed = true;
      resolve('the page crashed (its renderer process ended)');
    });
    page.once('close', () => resolve('the browser closed (the page was closed)'));
  });
  const shoot = async (): Promise<Buffer | string> => {
    await page.goto(url, { timeout });
    await page.waitForSelector('body[data-status=ready], body[data-status=error]', { timeout });
    if ((await page.getAttribute('body', 'data-status')) === 'error') {
      return (await page.textContent('#status')) || 'the page failed';
    }
    await page.evaluate(
      () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))),
    );
    if (kind === 'svg') {
      // The page's own hook (src/app/main.ts): what its Save SVG writes.
      const text = await page.evaluate(
        async () =>
          (
            await (
              window as unknown as { md3toon?: { svg(): Promise<{ svg: string }> } }
            ).md3toon?.svg()
          )?.svg,
      );
      return text ? Buffer.from(text) : 'the page has no SVG export';
    }
    return await page.locator('#view').screenshot();
  };
  const failed = async (error: unknown): Promise<string> => {
    // A navigation the crash aborted fails before Playwright tells of the crash: said as the crash.
    const end = await Promise.race([gone, new Promise<undefined>((done) => setTimeout(done, 250))]);
    return end ?? pageFailure(error, crashed, timeout);
  };
  return Promise.race([shoot().catch(failed), gone]);
}

/** A Playwright error of the page or the browser, as one line saying which went wrong. */
function pageFailure(error: unknown, crashed: boolean, timeout?: number): string {
  const detail = firstLine(error);
  if (crashed || /\bcrash/i.test(detail)) return `the page crashed (${detail})`;
  if (timeout !== undefined && error instanceof Error && error.name === 'TimeoutError') {
    return `the page was not ready within ${timeout / 1000} s (${detail})`;
  }
  if (/\bclosed\b|\bdisconnected\b/i.test(detail)) return `the browser closed (${detail})`;
  return `the page failed (${detail})`;
}

/** Why Chromium did not start: Playwright's first line, and how the process ended if it did. */
function launchFailure(error: unknown): string {
  const message = error instanceof Error ? error.message : String(error);
  const exit = /process did exit: exitCode=(\w+), signal=(\w+)/.exec(message);
  const how = !exit
    ? ''
    : exit[2] !== 'null'
      ? `; it was killed by ${exit[2]}`
      : `; it exited with code ${exit[1]}`;
  return `${firstLine(error)}${how}`;
}

/** The first line of an error's message (Playwright's go on with a call log). */
function firstLine(error: unknown): string {
  const message = error instanceof Error ? error.message : String(error);
  return message.trim().split(/\r?\n/, 1)[0].trim() || 'no message';
}

function parseRenderArgs(args: string[]) {
  return parseArgs({
    args,
    allowPositionals: true,
    strict: true,
    options: {
      ...Object.fromEntries(STRING_OPTIONS.map((name) => [name, { type: 'string' as const }])),
      pak: { type: 'string', multiple: true },
      help: { type: 'boolean', short: 'h' },
    } as Record<(typeof STRING_OPTIONS)[number], { type: 'string' }> & {
      pak: { type: 'string'; multiple: true };
      help: { type: 'boolean'; short: 'h' };
    },
  });
}
