import {
  existsSync,
  mkdirSync,
  mkdtempSync,
  readFileSync,
  rmSync,
  symlinkSync,
  writeFileSync,
} from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { zipSync } from 'fflate';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { PlayerSummary } from '../../src/cli/inspect-player.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { rleTGA } from '../repro/fixtures.js';
import { run, runBin } from '../utils/cli.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';

/** The real command, with its arguments as a list. */
const cli = (...args: string[]) => runBin(args);

const dir = mkdtempSync(join(tmpdir(), 'md3-toon-render-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('md3-toon render', () => {
  it('renders an OpenArena player surface cel-shaded with an outline', async () => {
    readOpenArenaPk3(); // fails, never skips, without the package
    const out = join(dir, 'sergei-upper.png');
    const r = await cli(
      'render',
      `${OPENARENA_PK3}:models/players/sergei/upper.md3`,
      '--out',
      out,
      '--width',
      '256',
      '--height',
      '256',
      '--background',
      'ffffff',
      '--outline-width',
      '3',
    );
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const png = PNG.sync.read(readFileSync(out));
    expect([png.width, png.height]).toEqual([256, 256]);
    let model = 0;
    let dark = 0;
    for (let i = 0; i < png.data.length; i += 4) {
      const [red, green, blue] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (red + green + blue < 3 * 250) model++;
      if (red + green + blue < 90) dark++;
    }
    // Not blank: the model covers a good part of the picture, and the outline is there.
    expect(model / (256 * 256)).toBeGreaterThan(0.05);
    expect(dark).toBeGreaterThan(200);
  }, 120_000);

  it('renders it sketched, by the CPU subdivision and per pixel, with the outline', async () => {
    const shots: PNG[] = [];
    for (const method of ['cpu', 'gpu']) {
      const out = join(dir, `sergei-sketch-${method}.png`);
      const r = await cli(
        'render',
        `${OPENARENA_PK3}:models/players/sergei/upper.md3`,
        '--out',
        out,
        '--width',
        '256',
        '--height',
        '256',
        '--mode',
        'sketch',
        '--buckets',
        '5',
        '--thresholds',
        '0,0.25,0.5,0.75',
        '--sketch',
        method,
        '--mapping',
        'object',
      );
      expect(r.stderr).toBe('');
      expect(r.code).toBe(0);
      shots.push(PNG.sync.read(readFileSync(out)));
    }
    const [cpu, gpu] = shots;
    let model = 0;
    let paper = 0;
    let strokes = 0;
    let dark = 0;
    let differ = 0;
    const background = [cpu.data[0], cpu.data[1], cpu.data[2]];
    for (let i = 0; i < cpu.data.length; i += 4) {
      const c = [cpu.data[i], cpu.data[i + 1], cpu.data[i + 2]];
      if (c.every((v, k) => Math.abs(v - background[k]) < 8)) continue;
      model++;
      const sum = c[0] + c[1] + c[2];
      if (sum > 3 * 200) paper++;
      else if (sum >= 90) strokes++;
      else dark++;
      if (c.some((v, k) => Math.abs(v - gpu.data[i + k]) > 8)) differ++;
    }
    // Pencil on paper with an outline: light paper, grey strokes, black lines.
    expect(model / (256 * 256)).toBeGreaterThan(0.05);
    expect(paper / model, `paper ${paper} of ${model}`).toBeGreaterThan(0.1);
    expect(strokes / model, `strokes ${strokes} of ${model}`).toBeGreaterThan(0.05);
    expect(dark).toBeGreaterThan(200);
    // The two methods agree but for the boundaries (antialiased in the CPU's picture only).
    expect(differ / model, `${differ} of ${model} pixels differ`).toBeLessThan(0.1);
  }, 120_000);

  it('renders an assembled player from the pack, in a chosen skin, pose and time', async () => {
    const out = join(dir, 'sergei-player.png');
    const r = await cli(
      'render',
      `${OPENARENA_PK3}:models/players/sergei`,
      '--out',
      out,
      '--width',
      '256',
      '--height',
      '256',
      '--skin',
      'red',
      '--legs',
      'LEGS_RUN',
      '--torso',
      'TORSO_ATTACK',
      '--time',
      '150',
      '--color',
      'texture',
    );
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const png = PNG.sync.read(readFileSync(out));
    const background = [png.data[0], png.data[1], png.data[2]];
    let model = 0;
    let reddish = 0;
    let dark = 0;
    for (let i = 0; i < png.data.length; i += 4) {
      const [red, green, blue] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if ([red, green, blue].every((v, k) => Math.abs(v - background[k]) < 8)) continue;
      model++;
      if (red > green + 40 && red > blue + 40) reddish++;
      if (red + green + blue < 90) dark++;
    }
    // The whole player (taller than one part), in the red skin's textures, outlined.
    expect(model / (256 * 256)).toBeGreaterThan(0.06);
    expect(reddish, `red pixels of ${model}`).toBeGreaterThan(100);
    expect(dark).toBeGreaterThan(200);
  }, 120_000);

  it('writes the outline of a player as SVG, its lines in the width and colour asked for', async () => {
    const out = join(dir, 'sergei.svg');
    const r = await cli(
      'render',
      `${OPENARENA_PK3}:models/players/sergei`,
      '--out',
      out,
      '--width',
      '256',
      '--height',
      '320',
      '--outline-width',
      '2',
      '--outline-color',
      '00ff00',
    );
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    expect(r.stdout).toContain('wrote');
    const svg = readFileSync(out, 'utf8');
    expect(svg.startsWith('<?xml')).toBe(true);
    expect(svg).toContain('width="256" height="320" viewBox="0 0 256 320"');
    expect(svg).toContain('stroke="#00ff00"');
    const paths = svg.match(/<path d="M[^"]+"/g) ?? [];
    expect(paths.length).toBeGreaterThan(10);
    // Every point on the picture, and the player's lines spread over its height.
    const ys = paths.flatMap((d) =>
      [...d.matchAll(/[ML][\d.]+ ([\d.]+)/g)].map((m) => Number(m[1])),
    );
    expect(Math.min(...ys)).toBeGreaterThanOrEqual(0);
    expect(Math.max(...ys)).toBeLessThanOrEqual(320);
    expect(Math.max(...ys) - Math.min(...ys)).toBeGreaterThan(150);
    // With the outline off there is nothing to write: one line, exit 1.
    const none = await cli(
      'render',
      `${OPENARENA_PK3}:models/players/sergei`,
      '--out',
      join(dir, 'none.svg'),
      '--outline',
      'none',
    );
    expect(none.code).toBe(1);
    expect(none.stderr).toMatch(/no outline in view/);
    expect(existsSync(join(dir, 'none.svg'))).toBe(false);
  }, 120_000);

  it('rejects a skin or animation the player does not have, naming those it has', async () => {
    const target = `${OPENARENA_PK3}:models/players/sergei`;
    const skin = await cli('render', target, '--out', join(dir, 'x.png'), '--skin', 'pink');
    expect(skin.code).toBe(1);
    expect(skin.stderr).toMatch(/has no skin "pink": default, blue, red/);
    const legs = await cli('render', target, '--out', join(dir, 'x.png'), '--legs', 'LEGS_FLY');
    expect(legs.code).toBe(1);
    expect(legs.stderr).toMatch(
      /--legs LEGS_FLY: player sergei has no such animation; it has BOTH_DEATH1, .*LEGS_RUN/,
    );
    expect(existsSync(join(dir, 'x.png'))).toBe(false);
  });

  it('rejects a bad sketch option before starting a browser', async () => {
    const r = await cli(
      'render',
      `${OPENARENA_PK3}:models/players/sergei/upper.md3`,
      '--out',
      join(dir, 'x.png'),
      '--mode',
      'sketch',
      '--buckets',
      '9',
    );
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/--buckets "9": expected an integer in 2\.\.8/);
  });

  it('fails with one line and exit code 1 on a broken model, writing nothing', async () => {
    const broken = join(dir, 'broken.md3');
    const sample = readFileSync(
      fileURLToPath(new URL('../../public/models/players/toonbot/head.md3', import.meta.url)),
    );
    writeFileSync(broken, sample.subarray(0, 2000));
    const out = join(dir, 'broken.png');
    const r = await cli('render', broken, '--out', out);
    expect(r.code).toBe(1);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/broken\.md3: header: ofsEnd/);
    expect(existsSync(out)).toBe(false);
  });

  it('renders a bare pk3 as the page shows it, with the flags the page has', async () => {
    const out = join(dir, 'first.png');
    const r = await cli(
      'render',
      OPENARENA_PK3,
      '--out',
      out,
      '--width',
      '256',
      '--height',
      '256',
      '--outline',
      'silhouette',
      '--crease',
      '30',
      '--outline-color',
      'ff00ff',
      '--shade',
      'fragment',
      '--light-space',
      'view',
    );
    expect(r.stderr).toBe(
      `md3-toon: ${OPENARENA_PK3}: rendering models/players/assassin (its first player)\n`,
    );
    expect(r.code).toBe(0);
    const png = PNG.sync.read(readFileSync(out));
    let ink = 0;
    for (let i = 0; i < png.data.length; i += 4) {
      const [red, green, blue] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (red > 200 && green < 60 && blue > 200) ink++;
    }
    // The outline colour reached the page: magenta ink, which no OpenArena skin has this much of.
    expect(ink).toBeGreaterThan(300);
  }, 120_000);

  it('says in one line that --out is a folder, and that a folder for it is missing', async () => {
    const target = `${OPENARENA_PK3}:models/players/sergei/upper.md3`;
    const folder = await cli('render', target, '--out', dir);
    expect(folder.code).toBe(2);
    expect(folder.stderr.trim().split('\n')).toHaveLength(1);
    expect(folder.stderr).toMatch(/is a folder/);
    const missing = await cli('render', target, '--out', join(dir, 'no', 'such', 'x.png'));
    expect(missing.code).toBe(2);
    expect(missing.stderr.trim().split('\n')).toHaveLength(1);
    expect(missing.stderr).toMatch(/cannot write --out .*: no folder /);
  }, 120_000);

  it('reports bad options as usage errors', async () => {
    const r = await cli('render', 'x.md3');
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/--out file\.png is required/);
  });
});

describe('md3-toon on a game folder: the real pack and a patch over it', () => {
  const S = 'models/players/sergei/';
  let game: string;
  const setUp = () => {
    game = join(dir, 'baseoa');
    mkdirSync(game);
    symlinkSync(OPENARENA_PK3, join(game, 'pak2-players.pk3'));
    const pack = PK3Archive.open(readOpenArenaPk3());
    // The patch: sergei's lower.md3 written anew with its first 200 frames (LEGS_TURN's are
    // past them) as it and as its LOD 2, and his red skin's body texture in plain green.
    const lower = parseMD3(pack.read(`${S}lower.md3`));
    const patched = writeMD3({
      ...lower,
      frames: lower.frames.slice(0, 200),
      surfaces: lower.surfaces.map((s) => ({
        ...s,
        numFrames: 200,
        positions: s.positions.subarray(0, 200 * s.numVerts * 3),
        normals: s.normals.subarray(0, 200 * s.numVerts * 3),
        packedNormals: s.packedNormals.subarray(0, 200 * s.numVerts),
      })),
      tags: {
        ...lower.tags,
        origins: lower.tags.origins.subarray(0, 200 * lower.tags.names.length * 3),
        axes: lower.tags.axes.subarray(0, 200 * lower.tags.names.length * 9),
      },
    });
    writeFileSync(
      join(game, 'zz-patch.pk3'),
      zipSync(
        {
          [`${S}lower.md3`]: patched,
          [`${S}lower_2.md3`]: patched,
          [`${S}skinred.tga`]: rleTGA(16, 16, [40, 220, 40]),
        },
        { level: 0 },
      ),
    );
  };

  beforeAll(setUp);

  it('says which pack each of the player files came from', async () => {
    const r = await run('inspect', '--json', `${game}:models/players/sergei`);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const summary = JSON.parse(r.stdout) as PlayerSummary;
    const patch = join(game, 'zz-patch.pk3');
    const base = join(game, 'pak2-players.pk3');
    expect(summary.sources[`${S}lower.md3`]).toBe(patch);
    expect(summary.sources[`${S}lower_2.md3`]).toBe(patch);
    expect(summary.sources[`${S}skinred.tga`]).toBe(patch);
    expect(summary.sources[`${S}upper.md3`]).toBe(base);
    expect(summary.sources[`${S}lower_1.md3`]).toBe(base);
    expect(summary.sources[`${S}animation.cfg`]).toBe(base);
    expect(summary.parts.lower.frames).toBe(200);
    expect(summary.parts.lower.lods).toEqual([`${S}lower_1.md3`, `${S}lower_2.md3`]);
  });

  it('renders the player with the patch over the pack', async () => {
    const out = join(dir, 'sergei-patched.png');
    const r = await cli(
      'render',
      `${game}:models/players/sergei`,
      '--out',
      out,
      '--skin',
      'red',
      '--color',
      'texture',
      '--width',
      '192',
      '--height',
      '192',
    );
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const png = PNG.sync.read(readFileSync(out));
    let green = 0;
    for (let i = 0; i < png.data.length; i += 4) {
      const [red, g, blue] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (g > 100 && g > red + 60 && g > blue + 60) green++;
    }
    // The patch's green body texture, where the pack's own red skin is red and brown.
    expect(green, `${r.ms} ms`).toBeGreaterThan(500);
  }, 120_000);
});
