/**
 * One hostile case of bench/hostile.ts, run in its own plain `node` process so that its peak
 * memory is its own: prints one JSON line { ms, maxRssMB, outcome }.
 *
 *   node --import tsx bench/hostile-case.ts <case> <after|before>
 *
 * The library is the built one (dist/, as installed from npm): run `npm run build` first.
 * `after` loads with the default budgets, as users run it; `before` with every budget lifted
 * (and, for shader scripts, every definition parsed up front, as the library did), which is
 * what the same content cost before issue 14.
 */

import {
  badCrcPk3,
  framesOnlyPk3,
  largestModelPk3,
  newlineSkinText,
  shaderFlood,
  textureBombPk3,
} from '../tests/repro/fixtures.js';

/** The built library, as an installed package gives it (npm run build first). */
const DIST = new URL('../dist/web/browser.js', import.meta.url).href;
const {
  BudgetError,
  ContentBudget,
  ContentCache,
  loadModel,
  MD3ToonError,

  parseMD3,
  parseShaderScript,
  parseSkin,
  VirtualFS,
} = (await import(DIST)) as typeof import('../src/browser.js');

const MiB = 1024 * 1024;
const [name, mode] = process.argv.slice(2);
const lifted = {
  download: Number.POSITIVE_INFINITY,
  inflated: Number.POSITIVE_INFINITY,
  texturePixels: Number.POSITIVE_INFINITY,
  shaderText: Number.POSITIVE_INFINITY,
  file: Number.POSITIVE_INFINITY,
  largeModels: true,
};
const budget = () => new ContentBudget(mode === 'before' ? lifted : {});
/** When the case's fixture is built and what it measures begins. */
let start = 0;
const begin = (): void => {
  start = performance.now();
};

async function run(): Promise<string> {
  switch (name) {
    case 'textures':
    case 'textures60': {
      const vfs = new VirtualFS({ budget: budget() });
      const pk3 = textureBombPk3(name === 'textures' ? 32 : 60, 4096);
      begin();
      vfs.addPK3(pk3, 'bomb.pk3');
      const { object, diagnostics } = await loadModel(
        new ContentCache(vfs),
        'models/hostile/box.md3',
      );
      const textured = object.surfaces.filter((s) => s.look?.map !== undefined).length;
      return `${textured} of ${object.surfaces.length} surfaces textured, ${diagnostics.length} diagnostics`;
    }
    case 'frames': {
      const vfs = new VirtualFS({ budget: budget() });
      const pk3 = framesOnlyPk3(256 * MiB);
      begin();
      vfs.addPK3(pk3, 'frames.pk3');
      const bytes = await vfs.read('models/hostile/frames.md3');
      const model = parseMD3(bytes, { largeModels: vfs.budget.limits.largeModels });
      return `${model.frames.length} frames read`;
    }
    case 'badcrc': {
      // One file of 200 MiB is over the default max-file: allowed here, to show the failed read.
      const vfs = new VirtualFS({
        budget: new ContentBudget({ file: 256 * MiB, inflated: 4096 * MiB }),
      });
      const pk3 = badCrcPk3(200 * MiB);
      begin();
      vfs.addPK3(pk3, 'bad.pk3');
      const reads = mode === 'one' ? 1 : 10;
      for (let i = 0; i < reads; i++) {
        await vfs.read('models/hostile/big.bin').catch((e: unknown) => {
          if (!(e instanceof MD3ToonError)) throw e;
        });
      }
      return `${reads} reads, ${vfs.budget.used.inflated / MiB} MiB counted`;
    }
    case 'shaders': {
      const files = shaderFlood(4096, 2000);
      begin();
      if (mode === 'before') {
        // The library as it was: every script read and every definition parsed.
        let shaders = 0;
        for (const f of files)
          shaders += parseShaderScript(new TextDecoder('latin1').decode(f.bytes), f.path).shaders
            .length;
        return `${shaders} definitions parsed`;
      }
      const vfs = new VirtualFS({ budget: budget() });
      await vfs.addFiles(files);
      const library = await new ContentCache(vfs).shaders();
      return `${library.names().length} names, ${vfs.budget.used.shaderText / MiB} Mi characters read`;
    }
    case 'skin': {
      const text = newlineSkinText();
      begin();
      try {
        parseSkin(text, 'x.skin');
      } catch (e) {
        return (e instanceof Error ? e.message : String(e)).slice(0, 60);
      }
      return 'parsed';
    }
    case 'worst': {
      const vfs = new VirtualFS({ budget: budget() });
      const pk3 = largestModelPk3();
      begin();
      vfs.addPK3(pk3, 'worst.pk3');
      const { object, diagnostics } = await loadModel(
        new ContentCache(vfs),
        'models/worst/worst.md3',
      );
      object.frame = 0.5;
      return `${object.surfaces.length} surfaces, ${diagnostics.length} diagnostics, ${vfs.budget.used.inflated / MiB} MiB inflated`;
    }
    default:
      throw new Error(`hostile-case: no case ${name}`);
  }
}

let outcome: string;
try {
  outcome = await run();
} catch (error) {
  if (!(error instanceof MD3ToonError)) throw error;
  outcome = `${error instanceof BudgetError ? 'BudgetError' : error.name} ${error.code}: ${error.message.slice(0, 100)}`;
}
const ms = performance.now() - start;
process.stdout.write(
  `${JSON.stringify({ ms: Math.round(ms), maxRssMB: Math.round(process.resourceUsage().maxRSS / 1024), outcome })}\n`,
);
