/**
 * Game folders and stacked packs in the CLI: a base pack with a player, a patch pack replacing
 * its lower.md3 and adding a LOD, a .pk3dir folder and a loose file over them; and a weapon
 * whose shader script names a red texture.
 */
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { zipSync } from 'fflate';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { PlayerSummary } from '../../src/cli/inspect-player.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { rleTGA } from '../repro/fixtures.js';
import { run, runBin } from '../utils/cli.js';
import { boxSurface, makeModel } from '../utils/md3-fixtures.js';

const text = (s: string) => new TextEncoder().encode(s);
const P = 'models/players/toy/';

/** A part with `tags` and one surface per name, each `size` units, naming `shader`. */
function part(tags: string[], surfaces: string[], frames = 1, size = 8, shader = ''): Uint8Array {
  const m = makeModel(frames);
  m.tags = {
    names: tags,
    origins: new Float32Array(frames * tags.length * 3),
    axes: new Float32Array(frames * tags.length * 9).map((_, i) => ((i % 9) % 4 === 0 ? 1 : 0)),
  };
  m.surfaces = surfaces.map((name) => {
    const s = boxSurface(name, frames, size);
    s.shaders = shader ? [{ name: shader, index: 0 }] : [];
    return s;
  });
  return writeMD3(m);
}

const GREEN = rleTGA(8, 8, [40, 200, 40]);
const RED = rleTGA(8, 8, [30, 30, 230]);

let dir: string;
let game: string;

beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'md3-toon-stack-'));
  game = join(dir, 'game');
  mkdirSync(join(game, 'zz.pk3dir', 'models', 'players', 'toy'), { recursive: true });
  mkdirSync(join(game, 'models', 'players', 'toy'), { recursive: true });
  const skin = (lines: string) => text(lines);
  // The base: a whole player in green (its skin maps a patch's surface boxz to red already).
  const base = zipSync({
    [`${P}lower.md3`]: part(['tag_torso'], ['boxa'], 3),
    [`${P}upper.md3`]: part(['tag_head', 'tag_weapon'], ['boxa']),
    [`${P}head.md3`]: part([], ['boxa']),
    [`${P}lower_default.skin`]: skin(`boxa,${P}green.tga\nboxz,${P}red.tga\n`),
    [`${P}upper_default.skin`]: skin(`boxa,${P}green.tga\n`),
    [`${P}head_default.skin`]: skin(`boxa,${P}green.tga\n`),
    [`${P}lower_blue.skin`]: skin(`boxa,${P}green.tga\n`),
    [`${P}upper_blue.skin`]: skin(`boxa,${P}green.tga\n`),
    [`${P}head_blue.skin`]: skin(`boxa,${P}green.tga\n`),
    [`${P}green.tga`]: GREEN,
    [`${P}red.tga`]: RED,
  });
  // The patch: a new lower.md3 (fewer frames, a big surface boxz) and its LOD, no skins.
  const patch = zipSync({
    [`${P}lower.md3`]: part(['tag_torso'], ['boxz'], 1, 24),
    [`${P}lower_1.md3`]: part(['tag_torso'], ['boxz'], 1, 24),
  });
  writeFileSync(join(dir, 'base.pk3'), base);
  writeFileSync(join(dir, 'patch.pk3'), patch);
  writeFileSync(join(game, 'pak0.pk3'), base);
  writeFileSync(join(game, 'pak1-patch.pk3'), patch);
  writeFileSync(join(game, 'zz.pk3dir', ...`${P}head.md3`.split('/')), part([], ['boxa']));
  writeFileSync(join(game, ...`${P}upper_default.skin`.split('/')), skin(`boxa,${P}green.tga\n`));
  // A weapon whose shader script names a red texture, in a pack of its own.
  const W = 'models/weapons2/zap/';
  writeFileSync(
    join(game, 'weapon.pk3'),
    zipSync({
      [`${W}zap.md3`]: part([], ['barrel'], 1, 8, `${W}zap`),
      'scripts/zap.shader': text(`${W}zap\n{\n  {\n    map ${W}skin_red.tga\n  }\n}\n`),
      [`${W}skin_red.tga`]: RED,
    }),
  );
});

afterAll(() => {
  if (!process.env.KEEP_STACK) rmSync(dir, { recursive: true, force: true });
});

const sourcesOf = (stdout: string) => (JSON.parse(stdout) as PlayerSummary).sources;

describe('md3-toon inspect, game folders and --pak', () => {
  it('says which pack each file of a player came from, in the engine order', async () => {
    const r = await run('inspect', '--json', `${game}:models/players/toy`);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const sources = sourcesOf(r.stdout);
    expect(sources[`${P}lower.md3`]).toBe(join(game, 'pak1-patch.pk3'));
    expect(sources[`${P}lower_1.md3`]).toBe(join(game, 'pak1-patch.pk3'));
    expect(sources[`${P}upper.md3`]).toBe(join(game, 'pak0.pk3'));
    expect(sources[`${P}lower_default.skin`]).toBe(join(game, 'pak0.pk3'));
    expect(sources[`${P}head.md3`]).toBe(join(game, 'zz.pk3dir'));
    expect(sources[`${P}upper_default.skin`]).toBe(join(game, '/'));
    const summary = JSON.parse(r.stdout) as PlayerSummary;
    expect(summary.parts.lower.frames).toBe(1);
    expect(summary.parts.lower.lods).toEqual([`${P}lower_1.md3`]);
    const human = await run('inspect', `${game}:models/players/toy`);
    expect(human.stdout).toContain(`from ${join(game, 'pak1-patch.pk3')}: lower.md3 lower_1.md3`);
  });

  it('stacks --pak packs under the target, later over earlier', async () => {
    const over = await run(
      'inspect',
      '--json',
      '--pak',
      join(dir, 'base.pk3'),
      `${join(dir, 'patch.pk3')}:models/players/toy`,
    );
    expect(over.code).toBe(0);
    expect(sourcesOf(over.stdout)[`${P}lower.md3`]).toBe(join(dir, 'patch.pk3'));
    const under = await run(
      'inspect',
      '--json',
      '--pak',
      join(dir, 'patch.pk3'),
      `${join(dir, 'base.pk3')}:models/players/toy`,
    );
    expect(sourcesOf(under.stdout)[`${P}lower.md3`]).toBe(join(dir, 'base.pk3'));
    // The patch alone is no player: its skins and other parts are in the base.
    const alone = await run('inspect', `${join(dir, 'patch.pk3')}:models/players/toy`);
    expect(alone.code).toBe(1);
    expect(alone.stderr).toMatch(/no player "toy"/);
  });

  it('takes --pak under a pk3 or folder only, and names a --pak that is not there', async () => {
    const md3 = join(dir, 'one.md3');
    writeFileSync(md3, part([], ['boxa']));
    const usage = await run('inspect', '--pak', join(dir, 'base.pk3'), md3);
    expect(usage.code).toBe(2);
    expect(usage.stderr).toMatch(/--pak stacks packs under a \.pk3 or folder/);
    const missing = await run('inspect', '--pak', join(dir, 'nope.pk3'), join(dir, 'base.pk3'));
    expect(missing.code).toBe(1);
    expect(missing.stderr).toMatch(/--pak .*nope\.pk3: no such file/);
  });

  it('leaves out a pack of a game folder that does not open, saying so', async () => {
    const broken = join(dir, 'broken-game');
    mkdirSync(broken);
    writeFileSync(join(broken, 'pak0.pk3'), readFileSync(join(dir, 'base.pk3')));
    writeFileSync(join(broken, 'pak9.pk3'), 'no zip');
    const r = await run('inspect', '--json', `${broken}:models/players/toy`);
    expect(r.code).toBe(1);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/pak9\.pk3: left out: pk3: /);
    expect(sourcesOf(r.stdout)[`${P}lower.md3`]).toBe(join(broken, 'pak0.pk3'));
  });

  it('lists every model of a bare game folder, and one model of it by path', async () => {
    const all = await run('inspect', '--json', game);
    expect(all.code).toBe(0);
    const files = all.stdout
      .trim()
      .split('\n')
      .map((l) => (JSON.parse(l) as { file: string }).file);
    expect(files).toContain(`${game}:models/weapons2/zap/zap.md3`);
    expect(files).toContain(`${game}:${P}lower.md3`);
    const one = await run('inspect', '--json', `${game}:Models/Weapons2/zap/ZAP.md3`);
    expect(one.code).toBe(0);
    expect(JSON.parse(one.stdout).surfaces[0].shaders).toEqual(['models/weapons2/zap/zap']);
  });
});

describe('md3-toon render, game folders (failing before any browser)', () => {
  const out = () => join(dir, 'x.png');
  /** The real command with no Chromium: what it says before it would start one. */
  const noBrowser = (...args: string[]) =>
    runBin(args, { env: { ...process.env, CHROMIUM_PATH: join(dir, 'no-chromium') } });

  it('names the skins there are for a player of a folder', async () => {
    const r = await run('render', `${game}:models/players/toy`, '--out', out(), '--skin', 'pink');
    expect(r.code).toBe(1);
    expect(r.stderr).toMatch(/player toy has no skin "pink": default, blue/);
  });

  it('takes a player with no skin files at all (the page draws its own shaders)', async () => {
    const skinless = join(dir, 'skinless.pk3');
    writeFileSync(
      skinless,
      zipSync({
        [`${P}lower.md3`]: part(['tag_torso'], ['boxa']),
        [`${P}upper.md3`]: part(['tag_head'], ['boxa']),
        [`${P}head.md3`]: part([], ['boxa']),
      }),
    );
    const inspected = await run('inspect', '--json', `${skinless}:models/players/toy`);
    expect(inspected.code).toBe(0);
    expect((JSON.parse(inspected.stdout) as PlayerSummary).skins).toEqual([]);
    const r = await noBrowser('render', `${skinless}:models/players/toy`, '--out', out());
    expect(r.stderr).toMatch(/Chromium not found at /);
    const red = await run(
      'render',
      `${skinless}:models/players/toy`,
      '--out',
      out(),
      '--skin',
      'red',
    );
    expect(red.stderr).toMatch(/player toy has no skin "red": none/);
  });

  it('says what it chose in a bare game folder', async () => {
    const r = await noBrowser('render', game, '--out', out());
    expect(r.stderr).toContain(
      `md3-toon: ${game}: rendering models/players/toy (its first player)`,
    );
    expect(r.stderr).toMatch(/Chromium not found at /);
  });
});

/** Pixels of `png` that are clearly red, clearly green, and any other than the background. */
function colours(png: PNG): { red: number; green: number; model: number } {
  let red = 0;
  let green = 0;
  let model = 0;
  const bg = [png.data[0], png.data[1], png.data[2]];
  for (let i = 0; i < png.data.length; i += 4) {
    const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
    if (Math.abs(r - bg[0]) + Math.abs(g - bg[1]) + Math.abs(b - bg[2]) > 24) model++;
    if (r > 120 && r > g + 60 && r > b + 60) red++;
    if (g > 100 && g > r + 60 && g > b + 60) green++;
  }
  return { red, green, model };
}

describe('md3-toon render, game folders', () => {
  it('draws the patched lower.md3 of a player, with the base pack skins', async () => {
    const file = join(dir, 'toy.png');
    const args = ['render', `${game}:models/players/toy`, '--out', file, '--color', 'texture'];
    const r = await runBin([...args, '--width', '128', '--height', '128']);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const { red, green } = colours(PNG.sync.read(readFileSync(file)));
    // The patch's big boxz (it hides the green upper part and head) in the base skin's red:
    // only the patch has that surface, and only the base pack's skin colours it.
    expect(red, `red ${red}, green ${green}, ${r.ms} ms`).toBeGreaterThan(2000);
  }, 120_000);

  it('draws a weapon with the texture its shader script names', async () => {
    const file = join(dir, 'zap.png');
    const r = await runBin([
      'render',
      `${game}:models/weapons2/zap/zap.md3`,
      '--out',
      file,
      '--color',
      'texture',
      '--width',
      '128',
      '--height',
      '128',
    ]);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const { red, model } = colours(PNG.sync.read(readFileSync(file)));
    // The texture's red, not a neutral colour, on most of the model (the outline aside).
    expect(red, `${red} of ${model}, ${r.ms} ms`).toBeGreaterThan(0.6 * model);
    expect(model).toBeGreaterThan(1000);
  }, 120_000);
});
