/**
 * Issue 14's content budgets, each on the hostile content that showed the need (built by
 * ./fixtures.ts): a limit passed is a BudgetError (or MD3Error OVER_MAXIMUM) naming the limit
 * and the file, and what else the content holds still loads.
 */
import { describe, expect, it } from 'vitest';
import { BUDGET_DEFAULTS, BudgetError, ContentBudget } from '../../src/formats/budget.js';
import { MD3Error } from '../../src/formats/md3/errors.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { PK3Archive, PK3Error } from '../../src/formats/pk3.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { loadModel } from '../../src/three/player.js';
import { fetchBytes } from '../../src/view/http.js';
import { loadFromURL } from '../../src/view/remote.js';
import { budgetOf, parseSettings } from '../../src/view/settings.js';
import { caught } from '../utils/errors.js';
import {
  badCrcPk3,
  framesOnlyMD3,
  framesOnlyPk3,
  manySurfacesMD3,
  shaderFlood,
  textureBombPk3,
} from './fixtures.js';

const MiB = 1024 * 1024;

describe('ContentBudget', () => {
  it('counts against each limit, and refuses what would pass it, counting nothing', () => {
    const budget = new ContentBudget({ texturePixels: 100 });
    budget.charge('texturePixels', 60, 'a.tga');
    const error = caught(() => budget.charge('texturePixels', 50, 'b.tga'), BudgetError);
    expect(error).toMatchObject({
      code: 'OVER_BUDGET',
      category: 'limit',
      file: 'b.tga',
      limit: 'texturePixels',
      max: 100,
      used: 60,
      requested: 50,
    });
    expect(error.message).toBe(
      'b.tga: over the texture budget: 50 pixels more would pass the limit of 100 pixels (60 pixels used before it); the max-texture-pixels setting raises it',
    );
    expect(budget.used.texturePixels).toBe(60);
    budget.charge('texturePixels', 40, 'c.tga');
    expect(budget.left('texturePixels')).toBe(0);
    budget.release('texturePixels', 40);
    expect(budget.left('texturePixels')).toBe(40);
  });

  it("gives each load its own inflated and download totals; the content's others", () => {
    const content = new ContentBudget({ inflated: 100, download: 100, texturePixels: 100 });
    const a = content.forLoad();
    const b = content.forLoad();
    a.charge('inflated', 80, 'a.md3');
    b.charge('inflated', 80, 'b.md3');
    a.charge('download', 90, 'a.pk3');
    expect(content.used.inflated).toBe(0);
    expect(caught(() => a.charge('inflated', 30, 'c.md3'), BudgetError)).toMatchObject({
      limit: 'inflated',
      used: 80,
    });
    // Texture pixels are held by the content: a load's charge is every load's.
    a.charge('texturePixels', 70, 'a.tga');
    expect(content.used.texturePixels).toBe(70);
    expect(b.left('texturePixels')).toBe(30);
    expect(caught(() => b.charge('texturePixels', 40, 'b.tga'), BudgetError)).toMatchObject({
      limit: 'texturePixels',
      used: 70,
    });
    b.release('texturePixels', 70);
    expect(content.used).toMatchObject({ texturePixels: 0, inflated: 0, download: 0 });
    expect(a.used).toMatchObject({ texturePixels: 0, inflated: 80, download: 90 });
    // A load's load is the content's: no deeper nesting.
    a.forLoad().charge('texturePixels', 10, 'd.tga');
    expect(content.used.texturePixels).toBe(10);
  });

  it("reads through a load's view of a VirtualFS: the same files, its own inflated total", async () => {
    const vfs = new VirtualFS({ budget: new ContentBudget({ inflated: 3 * MiB }) });
    const load = vfs.forLoad();
    // Mounted after the view was made: one content.
    vfs.addPK3(framesOnlyPk3(2 * MiB), 'frames.pk3');
    expect(load.has('models/hostile/frames.md3')).toBe(true);
    await load.read('models/hostile/frames.md3');
    await vfs.forLoad().read('models/hostile/frames.md3');
    expect(vfs.budget.used.inflated).toBe(0);
    expect(load.budget.used.inflated).toBe(vfs.size('models/hostile/frames.md3'));
    expect(vfs.stats.inflated).toBe(2);
    const error = await load.read('models/hostile/frames.md3').catch((e: unknown) => e);
    expect(error).toBeInstanceOf(BudgetError);
  });

  it('has the documented defaults, and the settings give them', () => {
    expect(new ContentBudget().limits).toEqual(BUDGET_DEFAULTS);
    expect(budgetOf(parseSettings('', { warn: () => {} }))).toEqual(BUDGET_DEFAULTS);
    expect(
      budgetOf(
        parseSettings(
          'max-download=1&max-inflated=2&max-texture-pixels=3&max-shader-text=4&max-file=5&large-models=1',
        ),
      ),
    ).toEqual({
      download: MiB,
      inflated: 2 * MiB,
      texturePixels: 3 * MiB,
      shaderText: 4 * MiB,
      file: 5 * MiB,
      largeModels: true,
    });
  });

  it('refuses a limit that is no number', () => {
    expect(() => new ContentBudget({ download: Number.NaN })).toThrow(RangeError);
    expect(() => new ContentBudget({ inflated: -1 })).toThrow(RangeError);
  });
});

describe('MD3 past the format maxima', () => {
  it('refuses 60 surfaces at once, before any texture is read', async () => {
    const vfs = new VirtualFS();
    vfs.addPK3(textureBombPk3(60, 4096), 'bomb.pk3');
    const error = await loadModel(new ContentCache(vfs), 'models/hostile/box.md3').then(
      () => undefined,
      (e: unknown) => e,
    );
    expect(error).toBeInstanceOf(MD3Error);
    expect(error).toMatchObject({ code: 'OVER_MAXIMUM', category: 'limit' });
    expect((error as MD3Error).message).toMatch(
      /^models\/hostile\/box\.md3: header: numSurfaces is 60, over the format's maximum of 32; the large-models setting/,
    );
    // Only the model was inflated: no image.
    expect(vfs.stats.inflated).toBe(1);
    // large-models reads it.
    expect(parseMD3(manySurfacesMD3(60), { largeModels: true }).surfaces).toHaveLength(60);
  });

  it('refuses a 64 MB frames-only model (under 1 MB in its pk3) by its frame count', async () => {
    const pk3 = framesOnlyPk3(64 * MiB);
    expect(pk3.length).toBeLessThan(MiB);
    const vfs = new VirtualFS();
    vfs.addPK3(pk3, 'frames.pk3');
    // Over the 32 MiB of one file: refused before it is inflated.
    const big = await vfs.read('models/hostile/frames.md3').then(
      () => undefined,
      (e: unknown) => e,
    );
    expect(big).toBeInstanceOf(BudgetError);
    expect(big).toMatchObject({
      limit: 'file',
      max: 32 * MiB,
      requested: 108 + Math.floor((64 * MiB - 108) / 56) * 56,
    });
    expect((big as BudgetError).message).toBe(
      'models/hostile/frames.md3: 64.0 MiB, over the limit of 32 MiB for one file; the max-file setting raises it',
    );
    expect(vfs.stats.inflated).toBe(0);
    // With a larger file limit, the frame count refuses it.
    const roomy = new VirtualFS({ budget: new ContentBudget({ file: 128 * MiB }) });
    roomy.addPK3(pk3, 'frames.pk3');
    const bytes = await roomy.read('models/hostile/frames.md3');
    const error = caught(() => parseMD3(bytes, { file: 'frames.md3' }), MD3Error);
    expect(error.code).toBe('OVER_MAXIMUM');
    const frames = Math.floor((64 * MiB - 108) / 56);
    expect(error.message).toContain(`numFrames is ${frames}, over the format's maximum of 1024`);
    expect(error.offset).toBe(76);
  });

  it('checks each surface: vertices and triangles', () => {
    const one = framesOnlyMD3(108 + 56 * 1025);
    expect(caught(() => parseMD3(one), MD3Error).code).toBe('OVER_MAXIMUM');
    expect(parseMD3(one, { largeModels: true }).frames).toHaveLength(1025);
  });
});

describe('the texture budget', () => {
  it('decodes textures until the budget is spent; the other surfaces get their fallback', async () => {
    // 32 surfaces of 4096x4096 (16 Mi pixels each): the default 32 Mi pixels holds two.
    const vfs = new VirtualFS();
    vfs.addPK3(textureBombPk3(32, 4096), 'bomb.pk3');
    const { object, diagnostics } = await loadModel(
      new ContentCache(vfs),
      'models/hostile/box.md3',
    );
    const over = diagnostics.filter((d) => d.message.includes('max-texture-pixels'));
    expect(over).toHaveLength(30);
    expect(over[0]).toMatchObject({ code: 'BAD_IMAGE' });
    expect(over[0].message).toMatch(
      /^models\/hostile\/s\d+\.tga: over the texture budget: 16 Mi pixels more would pass the limit of 32 Mi pixels \(32 Mi pixels used before it\)/,
    );
    expect(vfs.budget.used.texturePixels).toBe(32 * MiB);
    expect(object.surfaces.filter((s) => s.look?.map !== undefined)).toHaveLength(2);
    object.dispose();
  });

  it('gives back what a failed decode was charged, and tries again later', async () => {
    const vfs = new VirtualFS({ budget: new ContentBudget({ texturePixels: 100 }) });
    // A TGA whose header says 8x8 but whose body is cut short.
    const tga = new Uint8Array(18 + 10);
    tga[2] = 2;
    tga[12] = 8;
    tga[14] = 8;
    tga[16] = 24;
    await vfs.addFiles([{ path: 'models/x/a.tga', bytes: tga }]);
    const content = new ContentCache(vfs);
    await expect(content.image('models/x/a.tga')).rejects.toThrow(/TGA|tga/);
    expect(vfs.budget.used.texturePixels).toBe(0);
    // Not kept: a second call reads it again.
    const before = vfs.stats.inflated;
    await expect(content.image('models/x/a.tga')).rejects.toThrow();
    expect(vfs.stats.inflated).toBe(before);
  });
});

describe('the inflated budget', () => {
  it('counts each read of an entry; a bad CRC entry costs its inflation once', async () => {
    const size = 16 * MiB;
    const vfs = new VirtualFS({ budget: new ContentBudget({ inflated: 20 * MiB }) });
    vfs.addPK3(badCrcPk3(size), 'bad.pk3');
    for (let i = 0; i < 10; i++) {
      const error = await vfs.read('models/hostile/big.bin').then(
        () => undefined,
        (e: unknown) => e,
      );
      expect(error).toBeInstanceOf(PK3Error);
      expect(error).toMatchObject({ code: 'CRC_MISMATCH' });
    }
    expect(vfs.budget.used.inflated).toBe(size);
    expect(await vfs.readText('models/hostile/good.txt')).toBe('good');
  });

  it('refuses an entry over what is left, naming the setting', async () => {
    const vfs = new VirtualFS({ budget: new ContentBudget({ inflated: MiB }) });
    vfs.addPK3(framesOnlyPk3(2 * MiB), 'frames.pk3');
    const error = await vfs.read('models/hostile/frames.md3').then(
      () => undefined,
      (e: unknown) => e,
    );
    expect(error).toBeInstanceOf(BudgetError);
    expect((error as BudgetError).message).toMatch(
      /^models\/hostile\/frames\.md3: over the inflated budget: 2\.0 MiB more would pass the limit of 1 MiB; the max-inflated setting raises it$/,
    );
    expect(vfs.stats.inflated).toBe(0);
  });

  it('a PK3Archive counts a failed inflation against its own maxTotalInflated', () => {
    const archive = PK3Archive.open(badCrcPk3(MiB));
    expect(() => archive.read('models/hostile/big.bin')).toThrow(PK3Error);
    expect(archive.bytesInflated).toBe(MiB);
  });
});

describe('the shader text budget', () => {
  it('reads scripts until the budget is spent: 4096 x 2000 shaders', async () => {
    const flood = shaderFlood(4096, 2000);
    const perFile = flood[0].bytes?.length ?? 0;
    const vfs = new VirtualFS();
    await vfs.addFiles(flood);
    const content = new ContentCache(vfs);
    const library = await content.shaders();
    const fit = Math.floor(BUDGET_DEFAULTS.shaderText / perFile);
    expect(vfs.budget.used.shaderText).toBe(fit * perFile);
    const left = library.diagnostics.filter((d) => d.message.includes('max-shader-text'));
    expect(left).toHaveLength(4096 - fit);
    expect(left[0].code).toBe('IGNORED_FILE');
    expect(library.names()).toHaveLength(2000);
    expect(library.get('models/flood/s7')?.stages[0].map).toBe('models/flood/s7.tga');
  });
});

describe('the download budget', () => {
  /** A fetch that answers `total` bytes in 64 kB chunks, counting the chunks pulled. */
  function server(total: number, length: boolean) {
    const state = { pulled: 0 };
    const fetch = (async () => {
      let sent = 0;
      const body = new ReadableStream<Uint8Array>({
        pull(controller) {
          state.pulled++;
          const n = Math.min(65536, total - sent);
          if (n <= 0) {
            controller.close();
            return;
          }
          sent += n;
          controller.enqueue(new Uint8Array(n));
        },
      });
      return new Response(body, {
        headers: length ? { 'content-length': String(total) } : {},
      });
    }) as typeof globalThis.fetch;
    return { fetch, state };
  }

  it('refuses a Content-Length over the budget before reading the body', async () => {
    const { fetch, state } = server(4 * MiB, true);
    const budget = new ContentBudget({ download: MiB });
    const error = await fetchBytes('http://x/big.pk3', { fetch, budget }).then(
      () => undefined,
      (e: unknown) => e,
    );
    expect(error).toBeInstanceOf(BudgetError);
    expect((error as BudgetError).message).toMatch(
      /^http:\/\/x\/big\.pk3: over the download budget/,
    );
    expect(state.pulled).toBeLessThanOrEqual(1);
  });

  it('stops a body without a length where it passes the budget', async () => {
    const { fetch, state } = server(64 * MiB, false);
    const error = await loadFromURL('http://x/big.pk3', {
      fetch,
      budget: { download: MiB },
    }).then(
      () => undefined,
      (e: unknown) => e,
    );
    expect(error).toBeInstanceOf(BudgetError);
    expect(error).toMatchObject({ limit: 'download', max: MiB });
    expect(state.pulled).toBeLessThan(24);
  });
});
