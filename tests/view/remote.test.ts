/**
 * Content from URLs (the page's model= and the element's src) over a fake server: what is
 * requested, what is mounted where, progress, and the errors for what is missing or wrong.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { MD3Error } from '../../src/formats/md3/errors.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { PK3Error } from '../../src/formats/pk3-error.js';
import { loadFromURL, RemoteError } from '../../src/view/remote.js';
import { makeModel } from '../utils/md3-fixtures.js';

const TOONBOT_DIR = 'public/models/players/toonbot/';
const TOONBOT: Record<string, Uint8Array> = Object.fromEntries(
  readdirSync(TOONBOT_DIR).map((f) => [f, new Uint8Array(readFileSync(TOONBOT_DIR + f))]),
);

interface Served {
  body: Uint8Array | string;
  type?: string;
}

/** A fetch over `files` (URL pathname -> body); anything else is a 404 (or `fallback`). */
function server(files: Record<string, Served>, fallback?: Served) {
  const requests: string[] = [];
  const fake = (async (input: RequestInfo | URL) => {
    const url = new URL(String(input));
    requests.push(url.pathname);
    const file = files[decodeURIComponent(url.pathname)] ?? fallback;
    if (!file) return new Response('not found', { status: 404 });
    const body = typeof file.body === 'string' ? new TextEncoder().encode(file.body) : file.body;
    return new Response(body as Uint8Array<ArrayBuffer>, {
      status: 200,
      headers: {
        'content-type': file.type ?? 'application/octet-stream',
        'content-length': String(body.length),
      },
    });
  }) as typeof fetch;
  return { fetch: fake, requests };
}

function toonbotAt(prefix: string): Record<string, Served> {
  return Object.fromEntries(Object.entries(TOONBOT).map(([f, body]) => [prefix + f, { body }]));
}

const BASE = 'http://example.test/page/';

describe('loadFromURL', () => {
  it('reads a player folder by name from a plain server: parts, skin, animation.cfg, textures', async () => {
    const { fetch, requests } = server(toonbotAt('/q3/models/players/toonbot/'));
    const progress: number[] = [];
    const { source } = await loadFromURL('/q3/models/players/toonbot/', {
      base: BASE,
      fetch,
      onProgress: (f) => progress.push(f),
    });
    expect(source.player).toBe('toonbot');
    const vfs = source.content.vfs;
    for (const f of ['lower.md3', 'upper.md3', 'head.md3', 'lower_default.skin', 'animation.cfg']) {
      expect(vfs.has(`models/players/toonbot/${f}`), f).toBe(true);
    }
    // The skins' textures, from the game folder above models/.
    expect(vfs.has('models/players/toonbot/legs.tga')).toBe(true);
    expect(vfs.has('models/players/toonbot/torso.tga')).toBe(true);
    // Only the default skin's files and images: not the green ones.
    expect(requests.some((r) => r.includes('green'))).toBe(false);
    expect(requests[0]).toBe('/q3/models/players/toonbot/lower.md3');
    expect(new Set(requests).size).toBe(requests.length);
    expect(progress[progress.length - 1]).toBe(1);
    for (let i = 1; i < progress.length; i++) expect(progress[i]).toBeGreaterThan(progress[i - 1]);
  });

  it('reads another skin variant when asked', async () => {
    const { fetch, requests } = server(toonbotAt('/models/players/toonbot/'));
    const { source } = await loadFromURL('/models/players/toonbot/', {
      base: BASE,
      fetch,
      skin: 'green',
    });
    expect(source.content.vfs.has('models/players/toonbot/upper_green.skin')).toBe(true);
    expect(source.content.vfs.has('models/players/toonbot/torso_green.tga')).toBe(true);
    expect(requests).not.toContain('/models/players/toonbot/upper_default.skin');
  });

  it("asks for the images a skin names, not the model's own names it replaces", async () => {
    const m = makeModel(1); // its shaders: models/test/box_a.tga, models/test/box_b.tga
    m.surfaces[0].name = 'coat';
    m.surfaces[1].name = 'boots';
    const model = writeMD3(m);
    const dir = '/q3/models/players/skinned/';
    const files: Record<string, Served> = {};
    for (const part of ['lower', 'upper', 'head']) {
      files[`${dir}${part}.md3`] = { body: model };
      files[`${dir}${part}_default.skin`] = { body: 'coat,models/players/skinned/coat.tga\n' };
    }
    files[`${dir}coat.tga`] = { body: TOONBOT['legs.tga'] ?? new Uint8Array(18) };
    const { fetch, requests } = server(files);
    await loadFromURL(dir, { base: BASE, fetch });
    expect(requests).toContain(`${dir}coat.tga`);
    // boots has no skin entry: the engine draws its default shader; its own name is not used.
    expect(requests.filter((r) => r.includes('/models/test/'))).toEqual([]);
  });

  it('a skin the folder does not have names the ones it has', async () => {
    const { fetch } = server(toonbotAt('/models/players/toonbot/'));
    const error = await loadFromURL('/models/players/toonbot/', {
      base: BASE,
      fetch,
      skin: 'purple',
    }).catch((e: unknown) => e);
    expect(error).toBeInstanceOf(RemoteError);
    expect(error).toMatchObject({ code: 'NOT_FOUND' });
    expect((error as RemoteError).message).toMatch(
      /^http:\/\/example\.test\/models\/players\/toonbot\/: player toonbot has no skin "purple": it has default \(of the variants a plain folder is asked for: default, red, blue\)$/,
    );
  });

  it('mounts a folder outside models/ as models/players/NAME/ and finds images beside it', async () => {
    const { fetch } = server(toonbotAt('/assets/robot/'));
    const { source } = await loadFromURL('/assets/robot/', { base: BASE, fetch });
    expect(source.player).toBe('robot');
    expect(source.content.vfs.has('models/players/robot/lower.md3')).toBe(true);
    // The skin names models/players/toonbot/legs.tga: found beside the model, mounted there.
    expect(source.content.vfs.has('models/players/toonbot/legs.tga')).toBe(true);
  });

  it('a folder without lower.md3 is missing, named by its URL', async () => {
    const { fetch } = server({});
    const error = await loadFromURL('/models/players/nobody/', { base: BASE, fetch }).catch(
      (e) => e,
    );
    expect(error).toBeInstanceOf(RemoteError);
    expect(error).toMatchObject({ code: 'HTTP', status: 404, missing: true });
    expect(error.message).toBe('http://example.test/models/players/nobody/lower.md3: HTTP 404');
  });

  it('an HTML page where a file was asked for (an index.html fallback) is missing, not parsed', async () => {
    const { fetch } = server({}, { body: '<!doctype html><title>app</title>', type: 'text/html' });
    const error = await loadFromURL('/models/players/nobody/', { base: BASE, fetch }).catch(
      (e) => e,
    );
    expect(error).toBeInstanceOf(RemoteError);
    expect(error.missing).toBe(true);
    expect(error.message).toMatch(/lower\.md3: the server answered with an HTML page/);
  });

  it('a broken model in a folder is its MD3Error, naming the file', async () => {
    const files = toonbotAt('/models/players/toonbot/');
    files['/models/players/toonbot/upper.md3'] = { body: new Uint8Array(40) };
    const { fetch } = server(files);
    const error = await loadFromURL('/models/players/toonbot/', { base: BASE, fetch }).catch(
      (e) => e,
    );
    expect(error).toBeInstanceOf(MD3Error);
    expect(error.message).toMatch(/^models\/players\/toonbot\/upper\.md3: header: /);
  });

  it('uses a JSON listing: first when asked, or when the names the engine loads are not there', async () => {
    const files = toonbotAt('/listed/models/players/toonbot/');
    files['/listed/models/players/toonbot/'] = {
      body: JSON.stringify(Object.keys(TOONBOT)),
      type: 'application/json',
    };
    const first = server(files);
    const { source } = await loadFromURL('/listed/models/players/toonbot/', {
      base: BASE,
      fetch: first.fetch,
      listing: 'first',
    });
    expect(first.requests).toEqual(['/listed/models/players/toonbot/']);
    // Listed files are read when needed, not up front; the green skin is there too.
    expect(source.content.vfs.has('models/players/toonbot/lower_green.skin')).toBe(true);

    // A listing whose folder has no lower.md3 at its top: read it after the miss.
    const nested: Record<string, Served> = {
      '/nested/': { body: JSON.stringify(['sub/readme.txt']), type: 'application/json' },
      '/nested/sub/readme.txt': { body: 'hello' },
    };
    const second = server(nested);
    const error = await loadFromURL('/nested/', { base: BASE, fetch: second.fetch }).catch(
      (e) => e,
    );
    expect(second.requests).toEqual(['/nested/lower.md3', '/nested/']);
    expect(error).toBeInstanceOf(RemoteError);
    expect(error.code).toBe('NOT_FOUND');
  });

  it("fetches a listing's names below the folder only, each segment escaped", async () => {
    const files = toonbotAt('/escaped/models/players/toonbot/');
    files['/escaped/models/players/toonbot/50%.tga'] = { body: 'percent' };
    const names = [
      ...Object.keys(TOONBOT),
      '50%.tga',
      '../../../../secret.txt',
      '//elsewhere.example/x.tga',
      'http://elsewhere.example/y.tga',
      '/escaped/root.tga',
    ];
    files['/escaped/models/players/toonbot/'] = {
      body: JSON.stringify(names),
      type: 'application/json',
    };
    const served = server(files);
    const { source } = await loadFromURL('/escaped/models/players/toonbot/', {
      base: BASE,
      fetch: served.fetch,
      listing: 'first',
    });
    const vfs = source.content.vfs;
    expect(await vfs.readText('models/players/toonbot/50%.tga')).toBe('percent');
    expect(served.requests).toContain('/escaped/models/players/toonbot/50%25.tga');
    // The names that would leave the folder are not mounted, and were never asked for.
    expect(vfs.list().filter((p) => /secret|x\.tga|root/.test(p))).toEqual([]);
    expect(served.requests.filter((r) => /secret|root|^\/\/|^\/x\.tga/.test(r))).toEqual([]);
    // "http://elsewhere.example/y.tga" is the name of a file in the folder, ":" escaped.
    const literal = vfs.list().filter((p) => p.includes('elsewhere'));
    expect(literal).toHaveLength(1);
    await vfs.read(literal[0]).catch(() => {});
    expect(served.requests.filter((r) => r.includes('elsewhere'))).toEqual([
      '/escaped/models/players/toonbot/http%3A//elsewhere.example/y.tga',
    ]);
  });

  describe('a pk3', () => {
    const pk3 = zipSync({
      ...Object.fromEntries(
        Object.entries(TOONBOT).map(([f, bytes]) => [`models/players/toonbot/${f}`, bytes]),
      ),
      'models/mapobjects/box.md3': TOONBOT['head.md3'],
    });
    const files = { '/paks/test.pk3': { body: pk3 } };

    it('shows its first player, or the one after #', async () => {
      const { fetch } = server(files);
      expect((await loadFromURL('/paks/test.pk3', { base: BASE, fetch })).source.player).toBe(
        'toonbot',
      );
      const named = await loadFromURL('/paks/test.pk3#models/players/toonbot/', {
        base: BASE,
        fetch,
      });
      expect(named.source.player).toBe('toonbot');
      expect(
        (await loadFromURL('/paks/test.pk3#toonbot', { base: BASE, fetch })).source.player,
      ).toBe('toonbot');
    });

    it('shows a model after #, and says which is not there', async () => {
      const { fetch } = server(files);
      const { source } = await loadFromURL('/paks/test.pk3#models/mapobjects/box.md3', {
        base: BASE,
        fetch,
      });
      expect(source.model).toBe('models/mapobjects/box.md3');
      expect(source.player).toBeUndefined();
      for (const inside of ['models/players/nobody/', 'models/nothing.md3']) {
        const error = await loadFromURL(`/paks/test.pk3#${inside}`, { base: BASE, fetch }).catch(
          (e) => e,
        );
        expect(error).toBeInstanceOf(RemoteError);
        expect(error.code).toBe('NOT_FOUND');
      }
    });

    it('a file that is no zip is its PK3Error', async () => {
      const { fetch } = server({ '/paks/bad.pk3': { body: 'not a zip at all' } });
      const error = await loadFromURL('/paks/bad.pk3', { base: BASE, fetch }).catch((e) => e);
      expect(error).toBeInstanceOf(PK3Error);
    });
  });

  it('an .md3 URL mounts the model where the game has it, with the images its shaders name', async () => {
    const files = toonbotAt('/game/models/players/toonbot/');
    const { fetch } = server(files);
    const { source, model } = await loadFromURL('/game/models/players/toonbot/head.md3', {
      base: BASE,
      fetch,
    });
    expect(source.model).toBe('models/players/toonbot/head.md3');
    expect(model?.surfaces.length).toBeGreaterThan(0);
    for (const s of model?.surfaces ?? []) {
      for (const shader of s.shaders) {
        if (shader.name) expect(source.content.vfs.has(shader.name), shader.name).toBe(true);
      }
    }
  });

  it('refuses a URL of another kind, and reports a failed request', async () => {
    const { fetch } = server({});
    const kind = await loadFromURL('/models/thing.obj', { base: BASE, fetch }).catch((e) => e);
    expect(kind).toMatchObject({ code: 'BAD_URL' });
    const failing = (async () => {
      throw new TypeError('Failed to fetch');
    }) as typeof globalThis.fetch;
    const network = await loadFromURL('/a.md3', { base: BASE, fetch: failing }).catch((e) => e);
    expect(network).toBeInstanceOf(RemoteError);
    expect(network.message).toBe('http://example.test/a.md3: request failed (Failed to fetch)');
    expect(network.missing).toBe(false);
  });

  it('stops when aborted', async () => {
    const { fetch } = server(toonbotAt('/models/players/toonbot/'));
    const abort = new AbortController();
    abort.abort(new Error('stop'));
    const aborting = ((input: RequestInfo | URL, init?: RequestInit) => {
      if (init?.signal?.aborted) return Promise.reject(init.signal.reason);
      return fetch(input, init);
    }) as typeof globalThis.fetch;
    const error = await loadFromURL('/models/players/toonbot/', {
      base: BASE,
      fetch: aborting,
      signal: abort.signal,
    }).catch((e) => e);
    expect(error).toEqual(new Error('stop'));
  });
});
