/**
 * The page's read-aside GETs over one WebSocket to the CLI's server (`/__aside`): answered as
 * the same GET by HTTP is, for the server's own page only; and the page's shared worker, as
 * built, reads over it, or fetches where the socket is refused, never opens, or closes.
 */
import { readdirSync } from 'node:fs';
import type { IncomingMessage, Server } from 'node:http';
import { join } from 'node:path';
import type { Duplex } from 'node:stream';
import { type Browser, chromium } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { WebSocket, WebSocketServer } from 'ws';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../../src/cli/chromium.js';
import { APP_DIR, type Input, serve } from '../../src/cli/render-page.js';
import { ASIDE_PATH, type AsideHead } from '../../src/view/page-hooks.js';

const body = Uint8Array.from({ length: 300_000 }, (_, i) => (i * 7) & 255);
const input = (): Input =>
  new Map([
    ['/__input/archive.pk3', async () => body],
    ['/__input/catalogue.json', async () => '{"players":[]}'],
    ['/__input/gone.pk3', () => Promise.reject(new Error('gone'))],
  ]);

/** A socket to `origin`'s aside path, opened with `headers` (Origin is the server's unless given). */
function connect(origin: string, headers: Record<string, string> = {}, path = ASIDE_PATH) {
  return new WebSocket(`${origin.replace(/^http/, 'ws')}${path}`, {
    headers: { origin, ...headers },
  });
}

/** Whether a socket opens, or the status its upgrade was refused with. */
function opened(ws: WebSocket): Promise<true | number> {
  return new Promise((resolve) => {
    ws.once('open', () => resolve(true));
    ws.once('unexpected-response', (_request, response) => resolve(response.statusCode ?? 0));
    ws.once('error', () => resolve(0));
  });
}

/** Sends `asks` and gathers their answers: each head, with the binary message after it. */
async function ask(ws: WebSocket, ...asks: unknown[]) {
  const answers = new Map<number, { head: AsideHead; body?: Uint8Array }>();
  const expected = asks.length;
  const done = new Promise<void>((resolve) => {
    let head: AsideHead | undefined;
    ws.on('message', (data: Buffer, binary: boolean) => {
      if (binary) {
        if (head) answers.set(head.id, { head, body: new Uint8Array(data) });
        head = undefined;
      } else {
        const next = JSON.parse(String(data)) as AsideHead;
        if (next.body) head = next;
        else answers.set(next.id, { head: next });
      }
      if (answers.size === expected) resolve();
    });
  });
  for (const a of asks) ws.send(typeof a === 'string' ? a : JSON.stringify(a));
  await done;
  return answers;
}

describe('the server answers GETs of the input over its socket', () => {
  let server: Server;
  let origin: string;
  beforeAll(async () => {
    ({ server, origin } = await serve(input()));
  });
  afterAll(() => server.close());

  it('as HTTP answers them: ranges, the whole body, a JSON text, 404, 400, 416, 500', async () => {
    const ws = connect(origin);
    expect(await opened(ws)).toBe(true);
    const answers = await ask(
      ws,
      { id: 1, path: '/__input/archive.pk3', range: 'bytes=1000-1999' },
      { id: 2, path: '/__input/archive.pk3' },
      { id: 3, path: '/__input/catalogue.json' },
      { id: 4, path: '/__input/other.pk3' },
      { id: 5, path: '/__input/a%b.pk3' },
      { id: 6, path: '/__input/archive.pk3', range: 'bytes=400000-' },
      { id: 7, path: '/__input/gone.pk3' },
      { id: 8, path: '/index.html' },
    );
    const one = answers.get(1);
    expect(one?.head.status).toBe(206);
    expect(Object.fromEntries(one?.head.headers ?? [])).toMatchObject({
      'content-range': 'bytes 1000-1999/300000',
      'content-length': '1000',
    });
    expect(one?.body).toEqual(body.subarray(1000, 2000));
    const http = await fetch(`${origin}/__input/archive.pk3`, {
      headers: { range: 'bytes=1000-1999' },
    });
    expect(new Uint8Array(await http.arrayBuffer())).toEqual(one?.body);
    expect(answers.get(2)?.head.status).toBe(200);
    expect(answers.get(2)?.body).toEqual(body);
    expect(new TextDecoder().decode(answers.get(3)?.body)).toBe('{"players":[]}');
    // The page's own files go by HTTP: only the input is answered here.
    expect([4, 5, 6, 7, 8].map((id) => answers.get(id)?.head.status)).toEqual([
      404, 400, 416, 500, 404,
    ]);
    expect([4, 5, 6, 7, 8].map((id) => answers.get(id)?.body)).toEqual([
      undefined,
      undefined,
      undefined,
      undefined,
      undefined,
    ]);
    ws.close();
  });

  it('refuses a socket for another origin, host or path; HTTP goes on', async () => {
    expect(await opened(connect(origin, { origin: 'http://evil.example' }))).toBe(403);
    expect(await opened(connect(origin, { origin: 'null' }))).toBe(403);
    expect(await opened(connect(origin, { host: 'evil.example' }))).toBe(403);
    expect(await opened(connect(origin, {}, '/__input/archive.pk3'))).toBe(403);
    expect((await fetch(`${origin}/__input/catalogue.json`)).status).toBe(200);
  });

  it('closes a socket that sends what is not a GET; others stay open', async () => {
    const other = connect(origin);
    expect(await opened(other)).toBe(true);
    for (const bad of ['not json', '{"id":"1","path":"/x"}', '{"id":1,"path":"/x","range":5}']) {
      const ws = connect(origin);
      expect(await opened(ws)).toBe(true);
      const closed = new Promise<number>((resolve) => ws.once('close', resolve));
      ws.send(bad);
      expect(await closed, bad).toBe(1003);
    }
    const binary = connect(origin);
    expect(await opened(binary)).toBe(true);
    const closed = new Promise<number>((resolve) => binary.once('close', resolve));
    binary.send(new Uint8Array([1, 2, 3]));
    expect(await closed).toBe(1003);
    // A message past the server's 64 KiB limit: closed (1009, too big), the server unharmed.
    const big = connect(origin);
    expect(await opened(big)).toBe(true);
    const tooBig = new Promise<number>((resolve) => big.once('close', resolve));
    big.on('error', () => {});
    big.send('x'.repeat(1 << 17));
    expect(await tooBig).toBe(1009);
    const answers = await ask(other, { id: 9, path: '/__input/catalogue.json' });
    expect(answers.get(9)?.head.status).toBe(200);
    other.close();
  });

  it('closes its sockets when it closes', async () => {
    const { server: own, origin: at } = await serve(input());
    const ws = connect(at);
    expect(await opened(ws)).toBe(true);
    const closed = new Promise<void>((resolve) => ws.once('close', () => resolve()));
    own.close();
    await closed;
    expect(ws.readyState).toBe(WebSocket.CLOSED);
  });
});

/** The page's shared worker as built (dist-app/assets). */
const WORKER = readdirSync(join(APP_DIR, 'assets')).find((f) => /^fetch-worker-.*\.js$/.test(f));

describe("the page's shared worker reads over the socket", () => {
  let browser: Browser;
  beforeAll(async () => {
    browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS] });
  });
  afterAll(() => browser.close());

  /**
   * GETs by the worker from a page of a server started with `input()`, its upgrades handled by
   * `upgrade` where given (else the server's own): the bytes each answered and the HTTP
   * requests for the input the server saw.
   */
  async function read(
    gets: { path: string; range?: string }[],
    upgrade?: (request: IncomingMessage, socket: Duplex, head: Buffer) => void,
  ) {
    const { server, origin } = await serve(input());
    if (upgrade) {
      server.removeAllListeners('upgrade');
      server.on('upgrade', upgrade);
    }
    const seen: string[] = [];
    server.prependListener('request', (request: IncomingMessage) => {
      if (request.url?.startsWith('/__input/')) seen.push(request.url);
    });
    const page = await browser.newPage();
    try {
      // Any page of the origin: the worker is its.
      await page.goto(`${origin}/favicon.svg`);
      const answers = await page.evaluate(
        async ({ worker, gets }) => {
          const shared = new SharedWorker(`/assets/${worker}`, { type: 'module' });
          shared.port.start();
          const out: { status: number; bytes: number[] }[] = [];
          for (const [id, get] of gets.entries()) {
            const answer = await new Promise<{ status: number; body: ArrayBuffer }>((resolve) => {
              shared.port.onmessage = (event) => resolve(event.data);
              shared.port.postMessage({
                id,
                url: new URL(get.path, location.href).href,
                headers: get.range ? [['range', get.range]] : [],
              });
            });
            out.push({ status: answer.status, bytes: [...new Uint8Array(answer.body)] });
          }
          return out;
        },
        { worker: WORKER, gets },
      );
      return { answers, seen };
    } finally {
      await page.close();
      server.close();
    }
  }

  const gets = [
    { path: '/__input/archive.pk3', range: 'bytes=5000-5099' },
    { path: '/__input/archive.pk3', range: 'bytes=299990-' },
    { path: '/__input/other.pk3' },
  ];
  const expected = [
    { status: 206, bytes: [...body.subarray(5000, 5100)] },
    { status: 206, bytes: [...body.subarray(299990)] },
    { status: 404, bytes: [] },
  ];

  it('the same answers as HTTP, and no HTTP request for the input', async () => {
    expect(WORKER).toBeDefined();
    const { answers, seen } = await read(gets);
    expect(answers).toEqual(expected);
    expect(seen).toEqual([]);
  }, 60_000);

  it('fetched where the upgrade is refused', async () => {
    const { answers, seen } = await read(gets, (_request, socket) =>
      socket.end('HTTP/1.1 403 Forbidden\r\n\r\n'),
    );
    expect(answers).toEqual(expected);
    expect(seen).toHaveLength(3);
  }, 60_000);

  it('fetched where the socket never opens (after a wait) or closes before answering', async () => {
    const hung: Duplex[] = [];
    const silent = await read(gets.slice(0, 1), (_request, socket) => {
      hung.push(socket);
    });
    expect(silent.answers).toEqual(expected.slice(0, 1));
    expect(silent.seen).toHaveLength(1);
    for (const socket of hung) socket.destroy();

    const closing = new WebSocketServer({ noServer: true });
    const dropped = await read(gets, (request, socket, head) =>
      closing.handleUpgrade(request, socket, head, (ws) => ws.on('message', () => ws.terminate())),
    );
    expect(dropped.answers).toEqual(expected);
    expect(dropped.seen).toHaveLength(3);
    closing.close();
  }, 60_000);
});
