import { readdirSync, readFileSync } from 'node:fs';
import { createServer, type IncomingHttpHeaders, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { LoadingManager } from 'three';
import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';
import { MD3Error } from '../../src/formats/md3/errors.js';
import { MD3Loader } from '../../src/three/md3-loader.js';
import type { MD3Object } from '../../src/three/md3-object.js';
import { caught } from '../utils/errors.js';

const DIR = 'public/models/players/toonbot/';
const LOWER = readFileSync(`${DIR}lower.md3`);
const BROKEN = LOWER.subarray(0, 200);
const TOONBOT = Object.fromEntries(readdirSync(DIR).map((f) => [f, readFileSync(DIR + f)]));

/**
 * Node 20 has fetch and streams but no ProgressEvent, which three's FileLoader makes for every
 * chunk it reads; browsers have it.
 */
class NodeProgressEvent extends Event {
  readonly lengthComputable: boolean;
  readonly loaded: number;
  readonly total: number;

  constructor(type: string, init: { lengthComputable?: boolean; loaded?: number; total?: number }) {
    super(type);
    this.lengthComputable = init.lengthComputable ?? false;
    this.loaded = init.loaded ?? 0;
    this.total = init.total ?? 0;
  }
}

/** A loopback server for the sample and a truncated copy; it records each request's headers. */
let server: Server;
let base: string;
const requests: { url: string; headers: IncomingHttpHeaders }[] = [];

beforeAll(async () => {
  if (typeof ProgressEvent === 'undefined') vi.stubGlobal('ProgressEvent', NodeProgressEvent);
  const files: Record<string, Buffer> = {
    // Beside the model (a URL without models/), and in a game folder.
    ...Object.fromEntries(Object.entries(TOONBOT).map(([f, b]) => [`/toonbot/${f}`, b])),
    ...Object.fromEntries(
      Object.entries(TOONBOT).map(([f, b]) => [`/q3/models/players/toonbot/${f}`, b]),
    ),
    '/toonbot/broken.md3': BROKEN,
    '/bare/lower.md3': LOWER,
  };
  server = createServer((req, res) => {
    requests.push({ url: req.url ?? '', headers: req.headers });
    const body = files[req.url ?? ''];
    if (body === undefined) {
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, { 'Content-Length': body.byteLength }).end(body);
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  base = `http://127.0.0.1:${(server.address() as AddressInfo).port}/`;
});

afterAll(async () => {
  vi.unstubAllGlobals();
  await new Promise((resolve) => server.close(resolve));
});

/**
 * A manager recording its callbacks, mapping names onto the server as a drop handler would;
 * `done` settles at its onLoad, which FileLoader's itemEnd calls after onLoad/onError.
 */
function recordingManager(map: Record<string, string>) {
  const events: string[] = [];
  let loaded = (): void => {};
  const done = new Promise<void>((resolve) => {
    loaded = resolve;
  });
  const manager = new LoadingManager(
    () => {
      events.push('load');
      loaded();
    },
    (url, loaded, total) => events.push(`progress ${url} ${loaded}/${total}`),
    (url) => events.push(`error ${url}`),
  );
  manager.onStart = (url) => events.push(`start ${url}`);
  manager.setURLModifier((url) => map[url] ?? url);
  return { manager, events, done };
}

function expectLower(object: MD3Object): void {
  expect(object.surfaces.map((s) => s.name)).toEqual(['l_legs', 'l_hips']);
  expect([...object.tags.keys()]).toEqual(['tag_torso']);
  expect(object.numFrames).toBe(7);
}

describe('MD3Loader.parse', () => {
  it('builds an MD3Object from an ArrayBuffer or a Uint8Array', () => {
    const loader = new MD3Loader();
    const copy = LOWER.buffer.slice(LOWER.byteOffset, LOWER.byteOffset + LOWER.byteLength);
    for (const bytes of [copy, new Uint8Array(LOWER)]) {
      const object = loader.parse(bytes);
      expectLower(object);
      expect(object.tags.get('tag_torso')?.parent).toBe(object);
      object.dispose();
    }
  });

  it('gives every object the options of setObjectOptions', () => {
    const loader = new MD3Loader().setObjectOptions({ outline: { mode: 'none' } });
    const object = loader.parse(LOWER);
    expect(object.surfaces.every((s) => s.outline === undefined)).toBe(true);
    object.dispose();
    const outlined = new MD3Loader().parse(LOWER);
    expect(outlined.surfaces.every((s) => s.outline !== undefined)).toBe(true);
    outlined.dispose();
  });

  it('throws the MD3Error of a truncated file, message unchanged', () => {
    const error = caught(() => new MD3Loader().parse(BROKEN), MD3Error);
    expect(error.code).toBe('TRUNCATED');
    expect(error.message).not.toContain('broken.md3');
  });
});

describe('MD3Loader.load', () => {
  it('loadAsync resolves a name through setURLModifier, reporting progress to both', async () => {
    const url = `${base}toonbot/lower.md3`;
    const { manager, events, done } = recordingManager({
      'dropped/lower.md3': url,
      'dropped/legs.tga': `${base}toonbot/legs.tga`,
      'dropped/hips.tga': `${base}toonbot/hips.tga`,
    });
    const progress: [number, number, boolean][] = [];
    const object = await new MD3Loader(manager)
      .setPath('dropped/')
      .loadAsync('lower.md3', (e) => progress.push([e.loaded, e.total, e.lengthComputable]));
    expectLower(object);
    object.dispose();
    expect(progress.length).toBeGreaterThan(0);
    expect(progress.at(-1)).toEqual([LOWER.byteLength, LOWER.byteLength, true]);
    await done;
    // The model is an item until its textures are in (FileLoader's and the loader's own).
    expect(events).toEqual([
      `start ${url}`,
      `progress ${url} 1/4`,
      `progress ${base}toonbot/legs.tga 2/4`,
      `progress ${base}toonbot/hips.tga 3/4`,
      `progress ${url} 4/4`,
      'load',
    ]);
  });

  it('sends the request headers', async () => {
    const object = await new MD3Loader()
      .setPath(base)
      .setRequestHeader({ 'X-Test': 'md3' })
      .setWithCredentials(true)
      .loadAsync('toonbot/lower.md3');
    object.dispose();
    expect(requests.at(-1)?.headers['x-test']).toBe('md3');
  });

  it('calls onLoad with the object', async () => {
    const object = await new Promise<MD3Object>((resolve, reject) => {
      new MD3Loader().load(`${base}toonbot/lower.md3`, resolve, undefined, reject);
    });
    expectLower(object);
    object.dispose();
  });

  it('rejects a truncated file with its MD3Error, naming the URL, and tells the manager', async () => {
    const url = `${base}toonbot/broken.md3`;
    const { manager, events, done } = recordingManager({ 'broken.md3': url });
    const error: unknown = await new MD3Loader(manager).loadAsync('broken.md3').catch((e) => e);
    expect(error).toBeInstanceOf(MD3Error);
    const md3 = error as MD3Error;
    expect(md3.code).toBe('TRUNCATED');
    expect(md3.message).toMatch(/^broken\.md3: /);
    expect(md3.offset).toBeGreaterThanOrEqual(0);
    await done;
    // One URL for the manager: FileLoader's item and the loader's own (held for the textures).
    expect(events).toEqual([
      `start ${url}`,
      `error ${url}`,
      `progress ${url} 1/2`,
      `progress ${url} 2/2`,
      'load',
    ]);
  });

  it('reports a missing file as FileLoader does, once', async () => {
    const url = `${base}toonbot/missing.md3`;
    const { manager, events, done } = recordingManager({});
    const error: unknown = await new MD3Loader(manager).loadAsync(url).catch((e) => e);
    await done;
    expect(error).toBeInstanceOf(Error);
    expect(error).not.toBeInstanceOf(MD3Error);
    expect((error as Error).message).toContain('404');
    expect(events.filter((e) => e.startsWith('error'))).toEqual([`error ${url}`]);
  });
});

/** The texture of each surface, by name: its image's width, or null. */
function textures(object: MD3Object): Record<string, number | null> {
  return Object.fromEntries(
    object.surfaces.map((s) => {
      const image = s.look?.map?.image as { width: number } | undefined;
      return [s.name, image?.width ?? null];
    }),
  );
}

describe('MD3Loader textures', () => {
  it('finds the image of each surface from the game folder above models/, as the engine names it', async () => {
    const from = requests.length;
    const object = await new MD3Loader().loadAsync(`${base}q3/models/players/toonbot/lower.md3`);
    expect(textures(object)).toEqual({ l_legs: 32, l_hips: 32 });
    expect(object.surfaces[0].look?.image).toBe('models/players/toonbot/legs.tga');
    // The colour is the texture's average, not the magenta fallback.
    expect(object.surfaces[0].look?.color).not.toEqual([1, 0, 1]);
    expect(object.userData.diagnostics).toEqual([]);
    expect(
      requests
        .slice(from)
        .map((r) => r.url)
        .sort(),
    ).toEqual([
      '/q3/models/players/toonbot/hips.tga',
      '/q3/models/players/toonbot/legs.tga',
      '/q3/models/players/toonbot/lower.md3',
    ]);
    object.dispose();
  });

  it('looks beside the model by file name when its URL has no models/, and reads a skin', async () => {
    const from = requests.length;
    const object = await new MD3Loader()
      .setPath(`${base}toonbot/`)
      .setSkin('default')
      .loadAsync('lower.md3');
    expect(textures(object)).toEqual({ l_legs: 32, l_hips: 32 });
    expect(requests.slice(from).map((r) => r.url)).toContain('/toonbot/lower_default.skin');
    object.dispose();
    const green = await new MD3Loader()
      .setSkin('lower_green.skin')
      .loadAsync(`${base}toonbot/lower.md3`);
    expect(textures(green)).toEqual({ l_legs: 32, l_hips: 32 });
    green.dispose();
  });

  it('leaves a surface whose image is nowhere its fallback colour, says why, and tells the manager nothing', async () => {
    const { manager, events, done } = recordingManager({});
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => undefined);
    const object = await new MD3Loader(manager).setSkin('blue').loadAsync(`${base}bare/lower.md3`);
    await done;
    expect(warn).toHaveBeenCalledTimes(1);
    warn.mockRestore();
    expect(textures(object)).toEqual({ l_legs: null, l_hips: null });
    expect(object.surfaces[0].look).toBeUndefined();
    const diagnostics = object.userData.diagnostics as { code: string; message: string }[];
    expect(diagnostics.map((d) => d.code).sort()).toEqual([
      'MISSING_IMAGE',
      'MISSING_IMAGE',
      'MISSING_SKIN',
    ]);
    expect(diagnostics.find((d) => d.code === 'MISSING_SKIN')?.message).toContain(
      'bare/lower_blue.skin',
    );
    // Each of tga, jpg, jpeg, png was asked for, each a miss: no error for the manager.
    expect(events.filter((e) => e.startsWith('error'))).toEqual([]);
    expect(events.filter((e) => e.includes('legs.'))).toHaveLength(4);
    object.dispose();
  });

  it('setTextures(false) and an own look ask for nothing but the model; parse() is untextured', async () => {
    const from = requests.length;
    const plain = await new MD3Loader().setTextures(false).loadAsync(`${base}toonbot/lower.md3`);
    expect(textures(plain)).toEqual({ l_legs: null, l_hips: null });
    expect(requests.length - from).toBe(1);
    plain.dispose();
    expect(textures(new MD3Loader().parse(LOWER))).toEqual({ l_legs: null, l_hips: null });
    const parsed = await new MD3Loader().parseAsync(LOWER, `${base}toonbot/lower.md3`);
    expect(textures(parsed)).toEqual({ l_legs: 32, l_hips: 32 });
    parsed.dispose();
  });

  it('disposes its textures with the object, and abort() stops the texture requests', async () => {
    const object = await new MD3Loader().loadAsync(`${base}toonbot/lower.md3`);
    const map = object.surfaces[0].look?.map;
    expect(map).toBeTruthy();
    const disposed = vi.fn();
    map?.addEventListener('dispose', disposed);
    object.dispose();
    await Promise.resolve();
    await Promise.resolve();
    expect(disposed).toHaveBeenCalledTimes(1);

    const loader = new MD3Loader();
    const pending = loader.loadAsync(`${base}toonbot/lower.md3`);
    loader.abort();
    await expect(pending).rejects.toThrow();
  });
});
