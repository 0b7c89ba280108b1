/**
 * The page `md3-toon render` drives: the built app served with the input on 127.0.0.1, and
 * headless Chromium showing it. A {@link PageSession} is one browser and one page that serve
 * any number of pictures.
 */
import { readFile } from 'node:fs/promises';
import { type IncomingMessage, type RequestListener, Server, type ServerResponse } from 'node:http';
import { createRequire } from 'node:module';
import { extname, join, normalize, sep } from 'node:path';
import type { Duplex } from 'node:stream';
import { fileURLToPath } from 'node:url';
import type { Browser, Page } from 'playwright-core';
import { type WebSocket, WebSocketServer } from 'ws';
import { messageOf } from '../formats/error.js';
import { ASIDE_PATH, type AsideAsk, type AsideHead } from '../view/page-hooks.js';
import { CHROMIUM_ARGS } from './chromium.js';
import type { FileBody } from './file-pk3.js';

/** Where the built page is: dist-app/ beside dist/ (`npm run build`). */
export const APP_DIR = fileURLToPath(new URL('../../dist-app/', import.meta.url));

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

/** A file the page is given: bytes, a JSON text, or a file on disk read by ranges. */
export type Served = Uint8Array | string | FileBody;

/** What the page is given to show: files at URL paths below `/__input/`. */
export type Input = Map<string, () => Promise<Served>>;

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
 * The bytes `[start, end)` a `Range` header asks for of a body of `size` bytes (one range:
 * `bytes=a-b`, `bytes=a-`, `bytes=-n`), 'unsatisfiable' for one past the end, or undefined
 * for none or one this server answers whole (several ranges, another unit, a malformed one), as
 * RFC 9110 allows.
 */
export function byteRange(
  header: string | undefined,
  size: number,
): [number, number] | 'unsatisfiable' | undefined {
  const match = /^bytes=(\d*)-(\d*)$/.exec(header?.trim() ?? '');
  if (!match || (match[1] === '' && match[2] === '')) return undefined;
  if (match[1] === '') {
    const suffix = Number(match[2]);
    return suffix === 0 ? 'unsatisfiable' : [Math.max(0, size - suffix), size];
  }
  const start = Number(match[1]);
  const last = match[2] === '' ? size - 1 : Number(match[2]);
  if (start >= size) return 'unsatisfiable';
  if (last < start) return undefined;
  return [start, Math.min(last + 1, size)];
}

/** What the server answers for one of the input's files: status, headers and body. */
interface InputAnswer {
  status: number;
  headers: Record<string, string>;
  body?: Uint8Array | string;
}

/**
 * The answer to a GET of `body` with `range` (a Range header): a JSON text whole; bytes by the
 * range, whole without one ({@link byteRange}).
 */
async function inputAnswer(body: Served, range: string | undefined): Promise<InputAnswer> {
  if (typeof body === 'string') {
    return { status: 200, headers: { 'content-type': 'application/json' }, body };
  }
  // Ranges: the page reads a pack's directory and the files a picture needs, not all of it
  // (the players pack is 77 MB; one player's pictures read 2-6 MB of it).
  const size = body instanceof Uint8Array ? body.length : body.size;
  const asked = byteRange(range, size);
  const headers = { 'content-type': TYPES['.md3'], 'accept-ranges': 'bytes' };
  if (asked === 'unsatisfiable') {
    return { status: 416, headers: { ...headers, 'content-range': `bytes */${size}` } };
  }
  const [start, end] = asked ?? [0, size];
  const part = body instanceof Uint8Array ? body.subarray(start, end) : await body.read(start, end);
  return asked === undefined
    ? { status: 200, headers: { ...headers, 'content-length': String(size) }, body: part }
    : {
        status: 206,
        headers: {
          ...headers,
          'content-length': String(end - start),
          'content-range': `bytes ${start}-${end - 1}/${size}`,
        },
        body: part,
      };
}

/** A GET over the socket as it came, or undefined where it is not one. */
function askOf(data: string): AsideAsk | undefined {
  let ask: unknown;
  try {
    ask = JSON.parse(data);
  } catch {
    return undefined;
  }
  if (typeof ask !== 'object' || ask === null) return undefined;
  const { id, path, range } = ask as Record<string, unknown>;
  if (typeof id !== 'number' || typeof path !== 'string') return undefined;
  if (range !== undefined && typeof range !== 'string') return undefined;
  return { id, path, ...(range !== undefined ? { range } : {}) };
}

/**
 * Answers the GETs of the input's files that come over `ws` ({@link AsideAsk}): each head, then
 * its body, as the same GET by HTTP is answered. A path that is not the input's is 404 (the
 * page's own files go by HTTP); a message that is not a GET closes the socket.
 */
function answerAside(ws: WebSocket, input: Input): void {
  // A frame it cannot take (one past maxPayload, a broken one): ws closes the socket; the
  // server goes on.
  ws.on('error', () => {});
  ws.on('message', (data, binary) => {
    const ask = binary ? undefined : askOf(String(data));
    if (!ask) {
      ws.close(1003, 'not a GET');
      return;
    }
    const send = (head: Omit<AsideHead, 'id'>, body?: Uint8Array | string) => {
      if (ws.readyState !== ws.OPEN) return;
      ws.send(JSON.stringify({ id: ask.id, ...head } satisfies AsideHead));
      if (body !== undefined) ws.send(typeof body === 'string' ? Buffer.from(body) : body);
    };
    const path = requestPath(ask.path);
    const item = path === undefined ? undefined : input.get(path);
    if (!item) {
      send({ status: path === undefined ? 400 : 404, headers: [], body: false });
      return;
    }
    Promise.resolve()
      .then(item)
      .then((body) => inputAnswer(body, ask.range))
      .then(
        ({ status, headers, body }) =>
          send({ status, headers: Object.entries(headers), body: body !== undefined }, body),
        () => send({ status: 500, headers: [], body: false }),
      );
  });
}

/** The page's server: its close() also ends its sockets (which would hold the close open). */
class PageServer extends Server {
  readonly #sockets: WebSocketServer;

  constructor(sockets: WebSocketServer, listener: RequestListener) {
    super(listener);
    this.#sockets = sockets;
  }

  override close(callback?: (error?: Error) => void): this {
    for (const ws of this.#sockets.clients) ws.terminate();
    return super.close(callback);
  }
}

/**
 * Serves the built page and the input on 127.0.0.1 only, to requests naming that address as
 * their host (a page elsewhere that rebinds a name to 127.0.0.1 gets 403). Never throws: a path
 * that cannot be decoded is 400 (the page reports the file as missing), one outside the page's
 * folder 403, anything else not there 404. The input's files answer byte ranges ({@link byteRange}).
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
      // A body that cannot be read (a file gone since it was mounted) is a 500: the page says
      // the file failed.
      item()
        .then((body) => inputAnswer(body, request.headers.range))
        .then(
          ({ status, headers, body }) => {
            response.writeHead(status, headers);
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
  // The page's read-aside GETs, over one socket (src/app/fetch-worker.ts): for this server's own
  // page only (a page elsewhere can open a WebSocket to 127.0.0.1; its browser says its origin).
  const sockets = new WebSocketServer({
    noServer: true,
    perMessageDeflate: false,
    maxPayload: 1 << 16,
  });
  const server = new PageServer(sockets, (request, response) => {
    try {
      answer(request, response);
    } catch {
      // Nothing above should throw; if it does, that request fails, never the render.
      if (!response.headersSent) response.writeHead(500);
      response.end();
    }
  });
  server.on('upgrade', (request: IncomingMessage, socket: Duplex, head: Buffer) => {
    // The HTTP server no longer watches an upgraded socket: a reset is nothing to throw.
    socket.on('error', () => {});
    if (
      request.headers.host !== host ||
      request.headers.origin !== `http://${host}` ||
      requestPath(request.url) !== ASIDE_PATH
    ) {
      socket.end('HTTP/1.1 403 Forbidden\r\nconnection: close\r\n\r\n');
      return;
    }
    sockets.handleUpgrade(request, socket, head, (ws) => answerAside(ws, input));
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
 * Playwright's core by `require`: it is CommonJS, and an `import` of it first scans its 5 MB
 * bundle for its exports (150 ms of the 730 ms it took here, before every browser started).
 */
async function requirePlaywright(): Promise<typeof import('playwright-core')> {
  return createRequire(import.meta.url)('playwright-core') as typeof import('playwright-core');
}

/** What `render` says when Playwright's core is not installed: the one line to install it. */
export const NO_PLAYWRIGHT =
  "Playwright's core, which render drives Chromium with, is not installed: npm install playwright-core";

/**
 * Playwright's core (an optional peer: a web app using the library does not need it), or the
 * line saying how to install it.
 */
export async function loadPlaywright(
  load: () => Promise<typeof import('playwright-core')> = requirePlaywright,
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

/** How long the page may take to show the model. */
const READY_TIMEOUT_MS = 120_000;

/** A view's rectangle on the page, CSS pixels. */
export interface ViewRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/**
 * What the page shows, drawn: a failure's line, the picture itself when the page encoded it, the
 * view's rectangle once it has drawn it, or undefined to wait two frames for the view.
 */
export type Shown = () => Promise<string | ViewRect | Buffer | undefined>;

/**
 * The page at `url` (or, given a function, what it shows on the page already loaded)
 * screenshotted once it is ready (`body[data-status=ready]`), or why not, as one line: the
 * page's own error, or the page crashed, the browser closed, or it took over `timeout` ms.
 * `still`: the page's own still picture of `url`, asked for as soon as the page has loaded (its
 * hook waits for what the page loads); where it gives nothing, the screenshot as above. Any page
 * of any browser: it throws for nothing the page or the browser does. `transparent`: the PNG
 * keeps the page's alpha (no page background under it).
 */
export async function capture(
  page: Page,
  url: string | Shown,
  kind: 'png' | 'svg' = 'png',
  timeout = READY_TIMEOUT_MS,
  transparent = false,
  still?: Shown,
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
  /** What `shown` says: its line or picture, or the view to screenshot; undefined for none. */
  const taken = async (shown: Awaited<ReturnType<Shown>>) => {
    if (typeof shown === 'string' || Buffer.isBuffer(shown)) return shown;
    // Drawn, and where: the screenshot makes the compositor draw the page's last frame.
    if (shown !== undefined) return await shot(shown);
    return undefined;
  };
  const shoot = async (): Promise<Buffer | string> => {
    if (typeof url === 'string') {
      await page.goto(url, { timeout });
      if (still) {
        // Asked for at once, not after the ready state's round trips: the page's hook waits for
        // what it loads, and a batch's next picks start building while its first one is drawn.
        const early = await taken(await withTimeout(still(), timeout));
        if (early !== undefined) return early;
      }
      await page.waitForSelector('body[data-status=ready], body[data-status=error]', { timeout });
      if ((await page.getAttribute('body', 'data-status')) === 'error') {
        return (await page.textContent('#status')) || 'the page failed';
      }
    } else {
      // Another pick of the page's content, shown in place (no reload: nothing compiles again).
      const shown = await taken(await url());
      if (shown !== undefined) return shown;
    }
    // Two frames for what was drawn to reach the screen, and where the view is on it.
    const clip = await page.evaluate(
      () =>
        new Promise<{ x: number; y: number; width: number; height: number } | undefined>((done) =>
          requestAnimationFrame(() =>
            requestAnimationFrame(() => {
              const r = document.querySelector('#view')?.getBoundingClientRect();
              done(r && { x: r.x, y: r.y, width: r.width, height: r.height });
            }),
          ),
        ),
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
    // Transparent: the canvas's alpha kept (Chromium composites its premultiplied pixels over
    // no page background and writes the PNG's colours unpremultiplied).
    // The page's region, not the element's screenshot: that one waits for the element to be
    // stable over more frames first (100-300 ms a picture here), for the same pixels.
    return await shot(clip);
  };
  const shot = async (clip: ViewRect | undefined) => {
    if (clip === undefined || clip.width < 1 || clip.height < 1) return 'the page has no view';
    return await page.screenshot({ clip, omitBackground: transparent });
  };
  const failed = async (error: unknown): Promise<string> => {
    // A navigation the crash aborted fails before Playwright tells of the crash: said as the crash.
    const end = await Promise.race([gone, new Promise<undefined>((done) => setTimeout(done, 250))]);
    return end ?? pageFailure(error, crashed, timeout);
  };
  return Promise.race([shoot().catch(failed), gone]);
}

/** `work`, or after `ms` the line saying the page was not ready within that time. */
function withTimeout<T>(work: Promise<T>, ms: number): Promise<T | string> {
  let timer: NodeJS.Timeout | undefined;
  const late = new Promise<string>((resolve) => {
    timer = setTimeout(
      () => resolve(`the page was not ready within ${ms / 1000} s (no picture after ${ms} ms)`),
      ms,
    );
  });
  return Promise.race([work, late]).finally(() => clearTimeout(timer));
}

/** A Playwright error of the page or the browser, as one line saying which went wrong. */
export function pageFailure(error: unknown, crashed: boolean, timeout?: number): string {
  const detail = firstLine(error);
  if (crashed || /\bcrash/i.test(detail)) return `the page crashed (${detail})`;
  if (timeout !== undefined && error instanceof Error && error.name === 'TimeoutError') {
    return `the page was not ready within ${timeout / 1000} s (${detail})`;
  }
  if (/\bclosed\b|\bdisconnected\b/i.test(detail)) return `the browser closed (${detail})`;
  return `the page failed (${detail})`;
}

/** Why Chromium did not start: Playwright's first line, and how the process ended if it did. */
export function launchFailure(error: unknown): string {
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
export function firstLine(error: unknown): string {
  const message = error instanceof Error ? error.message : String(error);
  return message.trim().split(/\r?\n/, 1)[0].trim() || 'no message';
}

/** How long each step of a {@link PageSession} took, in milliseconds. */
export interface SessionTimings {
  /** Chromium's launch. */
  browser: number;
  /** A new page (tab) of it. */
  page: number;
}

/**
 * One headless Chromium and one page of it, with the built page and {@link PageSession.input}
 * served: every picture of a `render` call is taken here, so the browser starts once.
 */
export class PageSession {
  /** Files the page can fetch (below `/__input/`); add to it at any time. */
  readonly input: Input;
  readonly origin: string;
  readonly page: Page;
  readonly timings: SessionTimings;
  readonly #server: Server;
  readonly #browser: Browser;

  private constructor(
    parts: Pick<PageSession, 'input' | 'origin' | 'page' | 'timings'>,
    server: Server,
    browser: Browser,
  ) {
    this.input = parts.input;
    this.origin = parts.origin;
    this.page = parts.page;
    this.timings = parts.timings;
    this.#server = server;
    this.#browser = browser;
  }

  /**
   * Starts the server, Chromium at `executablePath` and a page of `width` x `height` CSS pixels.
   * @returns the session, or one line saying what did not start
   */
  static async open(
    playwright: typeof import('playwright-core'),
    executablePath: string,
    width: number,
    height: number,
  ): Promise<PageSession | string> {
    const input: Input = new Map();
    const { server, origin } = await serve(input);
    const t0 = performance.now();
    let browser: Browser;
    try {
      browser = await playwright.chromium.launch({ executablePath, args: [...CHROMIUM_ARGS] });
    } catch (error) {
      server.close();
      return `Chromium (${executablePath}) did not start (${launchFailure(error)})`;
    }
    const t1 = performance.now();
    try {
      // Raced with the browser's end: a newPage() of a browser killed meanwhile can wait forever.
      const page = await Promise.race([
        browser.newPage({ viewport: { width, height }, deviceScaleFactor: 1 }),
        new Promise<never>((_, reject) =>
          browser.once('disconnected', () => reject(new Error('disconnected'))),
        ),
      ]);
      const timings = { browser: t1 - t0, page: performance.now() - t1 };
      return new PageSession({ input, origin, page, timings }, server, browser);
    } catch (error) {
      await browser.close().catch(() => undefined);
      server.close();
      return pageFailure(error, false);
    }
  }

  /** True once the browser has gone (crashed, killed): later pictures cannot be taken. */
  get closed(): boolean {
    return !this.#browser.isConnected() || this.page.isClosed();
  }

  /** Closes the browser (one that crashed is gone either way) and the server. */
  async close(): Promise<void> {
    await this.#browser.close().catch(() => undefined);
    this.#server.close();
  }
}
