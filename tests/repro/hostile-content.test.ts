/**
 * Regressions of hostile content reported in issue 14, each rebuilt here from a few lines (no
 * fixture files): text that crashed the tab, a shader script that stopped every model, a bad
 * script that was cached as a failure, URLs that left the site, and a `%` in a `src`.
 */
import { zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { MD3ToonError } from '../../src/formats/error.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { buildShaderLibrary } from '../../src/formats/shader-script/index.js';
import { parseSkin } from '../../src/formats/skin.js';
import { Q3TextError } from '../../src/formats/text-error.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { loadFromURL, RemoteError } from '../../src/view/remote.js';
import { parseSettings } from '../../src/view/settings.js';
import { caught } from '../utils/errors.js';
import { makeModel } from '../utils/md3-fixtures.js';

describe('hostile text', () => {
  it('names the line of a NUL after 2e8 newlines without a string per line', () => {
    // Splitting this into lines ran Node out of memory and crashed the page.
    const error = caught(() => parseSkin(`${'\n'.repeat(2e8)}\0`, 'x.skin'), Q3TextError);
    expect(error.code).toBe('INVALID_CHARACTER');
    expect(error.line).toBe(2e8 + 1);
    expect(error.message).toMatch(/^x\.skin line 200000001: NUL/);
  });

  it('collects 150,000 diagnostics of one script (a spread of them overflowed the stack)', () => {
    let text = '';
    for (let i = 0; i < 150_000; i++) text += `s${i}\n{\nbogus\n}\n`;
    const library = buildShaderLibrary([{ path: 'scripts/many.shader', text }], {
      maxShaders: 200_000,
    });
    const unknown = () => library.diagnostics.filter((d) => d.code === 'UNKNOWN_KEYWORD');
    // Definitions are read for the names asked for: none yet.
    expect(library.names()).toHaveLength(150_000);
    expect(unknown()).toHaveLength(0);
    expect(library.get('s7')?.failure).toMatch(/bogus/);
    expect(unknown()).toHaveLength(1);
    for (const name of library.names()) library.get(name);
    expect(unknown()).toHaveLength(150_000);
  });
});

describe('a shader script with a bad CRC', () => {
  const good = 'models/x/skin\n{\n{\nmap models/x/skin.tga\n}\n}\n';
  /** A stored pk3 whose scripts/bad.shader fails its CRC check. */
  function pack(): Uint8Array {
    const bytes = zipSync(
      {
        'scripts/bad.shader': [new TextEncoder().encode('BADMARK\n{\n}\n'), { level: 0 }],
        'scripts/good.shader': [new TextEncoder().encode(good), { level: 0 }],
      },
      { level: 0 },
    );
    const text = new TextDecoder('latin1').decode(bytes);
    const at = text.indexOf('BADMARK\n');
    expect(at).toBeGreaterThan(0);
    bytes[at] ^= 0x20;
    return bytes;
  }

  it('costs only its own shaders, and a failure is not kept', async () => {
    const vfs = new VirtualFS();
    vfs.addPK3(pack(), 'bad.pk3');
    const content = new ContentCache(vfs);
    const library = await content.shaders();
    expect(library.get('models/x/skin')?.file).toBe('scripts/good.shader');
    const ignored = library.diagnostics.find((d) => d.file === 'scripts/bad.shader');
    expect(ignored?.code).toBe('IGNORED_FILE');
    expect(ignored?.message).toMatch(/CRC-32/);
    // The same library for the next model: nothing read twice.
    expect(await content.shaders()).toBe(library);
  });

  it('is not kept when reading the scripts fails: the next call reads them again', async () => {
    const vfs = new VirtualFS();
    vfs.addPK3(pack(), 'bad.pk3');
    const readText = vfs.readText.bind(vfs);
    let fail = true;
    vfs.readText = async (path: string) => {
      if (fail) throw new TypeError('the disk went away');
      return readText(path);
    };
    const content = new ContentCache(vfs);
    await expect(content.shaders()).rejects.toThrow('the disk went away');
    fail = false;
    const library = await content.shaders();
    expect(library.get('models/x/skin')?.file).toBe('scripts/good.shader');
  });
});

describe('URLs from settings stay on the site', () => {
  it.each([
    ['model', '%2F%09%2Fhost%2Fx.pk3'],
    ['model', '%2F%0A%2Fhost%2Fx.pk3'],
    ['model', '//host/x.pk3'],
    ['model', '/%5Chost/x.pk3'],
    ['strokes', '%2F%09%2Fhost%2Fa.png,/b.png,/c.png,/d.png'],
  ])('refuses %s=%s', (name, value) => {
    const warnings: string[] = [];
    const settings = parseSettings(`${name}=${value}`, { warn: (m) => warnings.push(m) });
    expect(settings.model).toBeUndefined();
    expect(settings.strokes).toBeUndefined();
    expect(warnings.join('\n')).toMatch(new RegExp(`${name}=.* ignored`));
  });

  it('still takes paths on the site, spaces and escapes included', () => {
    const settings = parseSettings(
      'model=/content/my%20pack.pk3&mode=sketch&buckets=2&strokes=/a.png,/b.png',
    );
    expect(settings.model).toBe('/content/my pack.pk3');
    expect(settings.strokes).toEqual(['/a.png', '/b.png']);
  });
});

describe('a % in src', () => {
  it('is a typed error naming the source, not a URIError', async () => {
    const fetch = async () => new Response('');
    for (const src of ['/x.pk3#models/%zz', '/models/%zz/x.md3']) {
      const error = await loadFromURL(src, { base: 'https://site.example/', fetch }).then(
        () => undefined,
        (e: unknown) => e,
      );
      expect(error).toBeInstanceOf(RemoteError);
      expect(error).toBeInstanceOf(MD3ToonError);
      expect((error as RemoteError).code).toBe('BAD_URL');
      expect((error as RemoteError).message).toContain(src);
    }
  });
});

describe('names from files are game paths', () => {
  /** A model whose surfaces name these shaders, on a server that answers for `good` only. */
  function site(shaders: string[], fail: (url: URL) => boolean = () => false) {
    const model = makeModel(1);
    model.surfaces = shaders.map((name, i) => ({
      ...model.surfaces[i % 2],
      name: `s${i}`,
      shaders: [{ name, index: 0 }],
    }));
    const bytes = writeMD3(model);
    const requested: string[] = [];
    const fetch = (async (input: RequestInfo | URL) => {
      const url = new URL(String(input));
      requested.push(url.href);
      if (fail(url)) throw new TypeError('Failed to fetch');
      if (url.pathname === '/game/models/mapobjects/x/x.md3')
        return new Response(bytes as Uint8Array<ArrayBuffer>);
      if (url.pathname === '/game/models/mapobjects/x/good.tga') return new Response('tga');
      return new Response('not found', { status: 404 });
    }) as typeof globalThis.fetch;
    return { fetch, requested };
  }

  it('never fetches a shader name as a URL, and loads with what it finds', async () => {
    // OpenArena's major names "D:\\projects\\oamajor\\head": a URL with scheme d:, once.
    const { fetch, requested } = site([
      'D:\\projects\\oamajor\\head',
      'http://evil.example/x',
      '///evil.example/x',
      'models/%2e%2e/%2e%2e/x',
      'models/../../x',
      'models/mapobjects/x/good',
    ]);
    const { source } = await loadFromURL('/game/models/mapobjects/x/x.md3', {
      base: 'https://site.example/',
      fetch,
    });
    expect(source.content.vfs.has('models/mapobjects/x/good.tga')).toBe(true);
    for (const href of requested) {
      expect(href.startsWith('https://site.example/game/'), href).toBe(true);
      expect(href, href).not.toMatch(/evil|%2e|\.\.|d:|D%3A/i);
    }
  });

  it('leaves out an image whose request fails, instead of failing the load', async () => {
    const { fetch } = site(['models/mapobjects/x/good', 'models/mapobjects/x/cors'], (url) =>
      url.pathname.includes('cors'),
    );
    const { source } = await loadFromURL('/game/models/mapobjects/x/x.md3', {
      base: 'https://site.example/',
      fetch,
    });
    expect(source.content.vfs.has('models/mapobjects/x/good.tga')).toBe(true);
  });
});
