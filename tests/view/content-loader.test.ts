/**
 * ContentLoader, the three.js Loader for players and content, over a loopback server: a player
 * folder and a pk3 as the page and the element read them, with the manager told of every
 * request, progress in bytes, headers, and aborts.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { createServer, type IncomingHttpHeaders, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { zipSync } from 'fflate';
import { LoadingManager } from 'three';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { MD3Player } from '../../src/three/player.js';
import { ContentLoader } from '../../src/view/content-loader.js';
import { RemoteError } from '../../src/view/http.js';

const DIR = 'public/models/players/toonbot/';
const TOONBOT = Object.fromEntries(
  readdirSync(DIR).map((f) => [f, new Uint8Array(readFileSync(DIR + f))]),
);
const PK3 = zipSync({
  ...Object.fromEntries(
    Object.entries(TOONBOT).map(([f, b]) => [`models/players/toonbot/${f}`, b]),
  ),
  'models/mapobjects/bot.md3': TOONBOT['head.md3'],
});

let server: Server;
let base: string;
const requests: { url: string; headers: IncomingHttpHeaders }[] = [];
/** Answers held back until released (for aborts). */
let hold: Promise<void> | undefined;

beforeAll(async () => {
  const files: Record<string, Uint8Array> = {
    ...Object.fromEntries(
      Object.entries(TOONBOT).map(([f, b]) => [`/q3/models/players/toonbot/${f}`, b]),
    ),
    '/q3/toon.pk3': PK3,
  };
  server = createServer(async (req, res) => {
    requests.push({ url: req.url ?? '', headers: req.headers });
    await hold;
    const body = files[req.url ?? ''];
    if (body === undefined) {
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, { 'content-length': String(body.length) }).end(body);
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  base = `http://127.0.0.1:${(server.address() as AddressInfo).port}/`;
});

afterAll(async () => {
  await new Promise((resolve) => server.close(resolve));
});

function recordingManager() {
  const events: string[] = [];
  const manager = new LoadingManager(
    () => events.push('load'),
    (url, loaded, total) => events.push(`progress ${url.replace(base, '/')} ${loaded}/${total}`),
    (url) => events.push(`error ${url.replace(base, '/')}`),
  );
  return { manager, events };
}

describe('ContentLoader', () => {
  it('loads a player folder with its skin and textures, every request through the manager', async () => {
    const { manager, events } = recordingManager();
    const progress: [number, number][] = [];
    const loader = new ContentLoader(manager).setPath(`${base}q3/models/players/`);
    loader.setRequestHeader({ 'X-Test': 'content' });
    const loaded = await loader.loadAsync('toonbot/', (e) => progress.push([e.loaded, e.total]));
    expect(loaded.object).toBeInstanceOf(MD3Player);
    expect(loaded.player).toBe(loaded.object);
    expect(loaded.model).toBeUndefined();
    expect(loaded.url).toBe(`${base}q3/models/players/toonbot/`);
    const lower = loaded.player!.parts.lower.models[0];
    expect(lower.surfaces.map((s) => s.look?.image)).toEqual([
      'models/players/toonbot/legs.tga',
      'models/players/toonbot/hips.tga',
    ]);
    expect(loaded.diagnostics).toEqual([]);
    // Every file the folder gave was an item of the manager, the folder one too, no errors.
    expect(events.at(-1)).toBe('load');
    expect(events.filter((e) => e.startsWith('error'))).toEqual([]);
    expect(events.some((e) => e.startsWith('progress /q3/models/players/toonbot/legs.tga'))).toBe(
      true,
    );
    expect(requests.at(-1)?.headers['x-test']).toBe('content');
    // Progress in bytes, never decreasing, ending with all bytes read.
    expect(progress.length).toBeGreaterThan(1);
    for (let i = 1; i < progress.length; i++) {
      expect(progress[i][0]).toBeGreaterThanOrEqual(progress[i - 1][0]);
    }
    const [last, total] = progress.at(-1)!;
    expect(last).toBe(total);
    expect(last).toBeGreaterThan(TOONBOT['lower.md3'].length);
    loaded.dispose();
  });

  it('loads a pk3, its first player or the model after #', async () => {
    const loader = new ContentLoader();
    const player = await loader.loadAsync(`${base}q3/toon.pk3`);
    expect(player.player?.name).toBeDefined();
    expect(player.player?.parts.head.models[0].surfaces.length).toBeGreaterThan(0);
    player.dispose();
    const model = await loader.loadAsync(`${base}q3/toon.pk3#models/mapobjects/bot.md3`);
    expect(model.player).toBeUndefined();
    expect(model.model?.name).toBe('models/mapobjects/bot.md3');
    model.dispose();
  });

  it('reports what is not there to onError and the manager, and stops when aborted', async () => {
    const { manager, events } = recordingManager();
    const error = await new Promise<unknown>((resolve) =>
      new ContentLoader(manager).load(
        `${base}q3/none.pk3`,
        () => resolve('loaded'),
        undefined,
        resolve,
      ),
    );
    expect(error).toBeInstanceOf(RemoteError);
    expect((error as RemoteError).message).toContain('none.pk3: HTTP 404');
    expect(events).toContain(`error /q3/none.pk3`);

    let release = (): void => {};
    hold = new Promise((resolve) => {
      release = resolve;
    });
    const controller = new AbortController();
    const loader = new ContentLoader();
    const one = loader.loadAsync(`${base}q3/toon.pk3`, undefined, { signal: controller.signal });
    const all = loader.loadAsync(`${base}q3/models/players/toonbot/`);
    controller.abort(new Error('stop one'));
    await expect(one).rejects.toThrow('stop one');
    loader.abort();
    await expect(all).rejects.toThrow('ContentLoader.abort()');
    release();
    hold = undefined;
  });
});
