/**
 * `md3-toon render` with many pictures in one browser (the built command: `npm run build`
 * first): every player of the players pack by one `--all`; a broken player among good ones;
 * output paths refused before any browser starts.
 */
import {
  chmodSync,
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
import { zipSync } from 'fflate';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { neededFiles, openStack } from '../../src/cli/content-stack.js';
import { readAll } from '../../src/cli/render-input.js';
import type { RenderReport } from '../../src/cli/report.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { runBin } from '../utils/cli.js';
import { OPENARENA_PK3, OPENARENA_PLAYERS, readOpenArenaPk3 } from '../utils/openarena.js';
import { litTones, near, type RGB } from '../utils/player-tones.js';

let dir: string;
beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'md3-toon-batch-'));
});
afterAll(() => rmSync(dir, { recursive: true, force: true }));

/** How many of `tones` cover at least `min` pixels of the picture. */
function tonesShown(png: PNG, tones: Iterable<RGB>, min = 4): number {
  let shown = 0;
  for (const tone of tones) {
    let n = 0;
    for (let i = 0; i < png.data.length && n < min; i += 4) {
      if (near([png.data[i], png.data[i + 1], png.data[i + 2]], tone)) n++;
    }
    if (n >= min) shown++;
  }
  return shown;
}

/** `md3-toon render TARGET --all --out-dir OUT` at 128 x 128, with `extra` flags. */
function renderAll(target: string, out: string, ...extra: string[]) {
  return runBin([
    'render',
    target,
    '--all',
    '--out-dir',
    out,
    '--width',
    '128',
    '--height',
    '128',
    ...extra,
  ]);
}

describe('render --all', () => {
  it('renders the 12 players of the pack in one call, each in its own colours', async () => {
    const out = join(dir, 'players');
    rmSync(out, { recursive: true, force: true });
    mkdirSync(out);
    const r = await renderAll(OPENARENA_PK3, out);
    expect(r.code, r.stderr).toBe(0);
    expect(r.stdout.trim().split('\n')).toEqual(
      OPENARENA_PLAYERS.map((p) => `wrote ${join(out, `${p}.png`)} (128x128)`),
    );
    const vfs = new VirtualFS();
    vfs.addPK3(readOpenArenaPk3(), 'pak2-players.pk3');
    const tones = new Map<string, RGB[]>();
    for (const p of OPENARENA_PLAYERS) tones.set(p, [...(await litTones(vfs, p)).values()]);
    // Each picture shows at least half of its own textures' lit tones; on average far more of
    // its own than of the other players': each shows its own player, not one twelve times.
    const own: number[] = [];
    const cross: number[] = [];
    for (const player of OPENARENA_PLAYERS) {
      const png = PNG.sync.read(readFileSync(join(out, `${player}.png`)));
      expect([png.width, png.height]).toEqual([128, 128]);
      for (const other of OPENARENA_PLAYERS) {
        const theirs = tones.get(other) ?? [];
        const share = tonesShown(png, theirs) / theirs.length;
        if (other === player) {
          expect(share, `${player}: its own tones`).toBeGreaterThanOrEqual(0.5);
          own.push(share);
        } else cross.push(share);
      }
    }
    const mean = (v: number[]) => v.reduce((a, b) => a + b, 0) / v.length;
    expect(mean(own)).toBeGreaterThanOrEqual(0.7);
    expect(mean(cross)).toBeLessThanOrEqual(0.25);
  }, 300_000);

  it("gives a picked player's picture the pixels one render of it gives (built ahead)", async () => {
    // The batch builds each pick while the GPU draws the one before and shows it in place; one
    // render loads the page for that player alone: the same pixels, or the batch draws
    // something else (a build with the previous pick's settings, a stale frame).
    const out = join(dir, 'players');
    const player = OPENARENA_PLAYERS[5];
    const one = join(dir, `one-${player}.png`);
    const r = await runBin([
      'render',
      `${OPENARENA_PK3}:models/players/${player}`,
      '--out',
      one,
      '--width',
      '128',
      '--height',
      '128',
    ]);
    expect(r.code, r.stderr).toBe(0);
    const single = PNG.sync.read(readFileSync(one));
    const picked = PNG.sync.read(readFileSync(join(out, `${player}.png`)));
    expect([picked.width, picked.height]).toEqual([single.width, single.height]);
    let differing = 0;
    for (let i = 0; i < single.data.length; i++) if (single.data[i] !== picked.data[i]) differing++;
    expect(differing, `${player}: bytes differing`).toBe(0);
    // And there is a player in it: not two blank pictures alike.
    let drawn = 0;
    for (let i = 0; i < single.data.length; i += 4) {
      if (single.data[i] !== single.data[0] || single.data[i + 1] !== single.data[1]) drawn++;
    }
    expect(drawn).toBeGreaterThan(500);
  }, 120_000);

  it('renders every player of a game folder under budgets that hold one player, not twelve', async () => {
    // Each picture's files are a load of their own, and textures no picture shows are let go of:
    // 24 MiB holds kyonshi's folder (17.7 MiB, the largest), 2 Mi pixels its textures and the
    // next player's being built; the twelve players' folders hold 115 MiB, their default skins
    // 6 Mi pixels (and the page reads the archive served by ranges: each load its own).
    // Before, the totals ran over the whole batch and the content failed at its third player.
    const game = join(dir, 'game');
    mkdirSync(game, { recursive: true });
    symlinkSync(OPENARENA_PK3, join(game, 'pak2-players.pk3'));
    const out = join(dir, 'budgeted');
    mkdirSync(out);
    const report = join(dir, 'budgeted.json');
    const r = await renderAll(
      game,
      out,
      ...['--max-inflated', '24', '--max-download', '24', '--max-texture-pixels', '2'],
      ...['--report', report],
    );
    expect(r.code, r.stderr).toBe(0);
    expect(r.stderr).not.toMatch(/budget/);
    const items = (
      JSON.parse(readFileSync(report, 'utf8')) as {
        items: { label: string; diagnostics: { code: string; message: string }[] }[];
      }
    ).items;
    // The pictures the pack alone gave under the default budgets, pixel for pixel.
    for (const player of OPENARENA_PLAYERS) {
      const budgeted = PNG.sync.read(readFileSync(join(out, `${player}.png`)));
      const free = PNG.sync.read(readFileSync(join(dir, 'players', `${player}.png`)));
      const said = items.find((i) => i.label === player)?.diagnostics ?? [];
      expect(Buffer.compare(budgeted.data, free.data), `${player}: ${JSON.stringify(said)}`).toBe(
        0,
      );
    }
  }, 300_000);

  it('reports a broken player in one line, writes the others, exits 1; --report says what is missing', async () => {
    // Two good players of the pack with what they need, and one whose legs are no MD3.
    const stack = await openStack([OPENARENA_PK3]);
    const files: Record<string, Uint8Array> = {};
    for (const player of ['beret', 'sergei']) {
      for (const path of await neededFiles(stack, { player }))
        files[path] = await stack.vfs.read(path);
    }
    for (const part of ['upper', 'head']) {
      files[`models/players/broken/${part}.md3`] = files[`models/players/beret/${part}.md3`];
    }
    files['models/players/broken/lower.md3'] = new TextEncoder().encode('not a model at all');
    // And beret's own images left out: his report names them missing.
    const gone = Object.keys(files).filter((p) =>
      /^models\/players\/beret\/.*\.(tga|jpg)$/.test(p),
    );
    expect(gone.length).toBeGreaterThan(0);
    for (const path of gone) delete files[path];
    const pack = join(dir, 'mixed.pk3');
    writeFileSync(pack, zipSync(files, { level: 0 }));
    const out = join(dir, 'mixed');
    mkdirSync(out);
    const r = await renderAll(pack, out, '--report', join(out, 'report.json'));
    expect(r.code, r.stderr).toBe(1);
    // The failure is one line; the rest of stderr is the report's summary.
    const lines = r.stderr.trim().split('\n');
    expect(
      lines.filter((l) => l.startsWith('md3-toon:')),
      r.stderr,
    ).toHaveLength(1);
    expect(lines[0]).toMatch(/^md3-toon: broken: .*lower\.md3/);
    expect(lines[1]).toMatch(/^3 pictures: 2 written, 1 failed, in [0-9.]+ s \(browser start /);
    expect(r.stderr).toMatch(/^ {2}beret: [0-9]+ missing: /m);
    const report = JSON.parse(readFileSync(join(out, 'report.json'), 'utf8')) as RenderReport;
    expect(report.items.map((i) => [i.label, i.ok])).toEqual([
      ['beret', true],
      ['broken', false],
      ['sergei', true],
    ]);
    const [beret, broken, sergei] = report.items;
    expect(broken.error).toMatch(/lower\.md3/);
    expect(beret.renderMs).toBeGreaterThan(0);
    expect(beret.sources).toEqual([pack]);
    expect(beret.files).toContain('models/players/beret/lower.md3');
    expect(beret.missing.length).toBeGreaterThan(0);
    expect(beret.missing.every((d) => d.code === 'MISSING_IMAGE')).toBe(true);
    expect(sergei.missing).toEqual([]);
    expect(sergei.files).toContain('models/players/sergei/head_default.skin');
    expect(existsSync(join(out, 'beret.png'))).toBe(true);
    expect(existsSync(join(out, 'sergei.png'))).toBe(true);
    expect(existsSync(join(out, 'broken.png'))).toBe(false);
    expect(r.stdout).toContain(`wrote ${join(out, 'sergei.png')}`);
  }, 300_000);
});

describe('readAll: the pictures of a content, planned before the browser', () => {
  it('plans each skin of each player, and fails every skin of a broken one', async () => {
    const stack = await openStack([OPENARENA_PK3]);
    const files: Record<string, Uint8Array> = {};
    for (const path of await neededFiles(stack, { player: 'beret' })) {
      files[path] = await stack.vfs.read(path);
      if (path.startsWith('models/players/beret/')) {
        files[path.replace('/beret/', '/broken/')] = files[path];
      }
    }
    files['models/players/broken/lower.md3'] = new TextEncoder().encode('not a model at all');
    const pack = join(dir, 'skins.pk3');
    writeFileSync(pack, zipSync(files, { level: 0 }));
    const skins = Object.keys(files)
      .filter((p) => /^models\/players\/beret\/head_.*\.skin$/.test(p))
      .map((p) => /head_(.*)\.skin$/.exec(p)![1])
      .sort();
    expect(skins.length).toBeGreaterThan(1);
    const planned = await readAll(pack, {}, [], {
      skins: 'all',
      models: false,
      prefix: '/__input',
      files: true,
    });
    const names = planned.items.map((i) => i.name).sort();
    expect(names).toEqual(
      ['beret', 'broken'].flatMap((p) => skins.map((skin) => `${p}_${skin}`)).sort(),
    );
    for (const item of planned.items) {
      if (item.name.startsWith('broken_')) {
        expect(item.failed, item.name).toMatch(/lower\.md3/);
        expect(item.files).toBeUndefined();
      } else {
        expect(item.failed, item.name).toBeUndefined();
        // Its files, the shader names of its parts parsed once: the models and their images.
        expect(item.files).toContain('models/players/beret/lower.md3');
        expect(item.files?.some((f) => /\.(tga|jpg)$/.test(f))).toBe(true);
      }
    }
    // The page is shown the first good player.
    expect(planned.query.player).toBe('beret');
  });
});

describe('readAllAside: the plan made on a worker thread (the built command)', () => {
  /** The built module: the worker is dist/cli/plan-worker.js (npm run build first). */
  const aside = async () =>
    (await import(new URL('../../dist/cli/plan-aside.js', import.meta.url).href)) as {
      readAllAside: typeof import('../../src/cli/plan-aside.js').readAllAside;
    };

  it('plans what readAll plans here, and serves the same bytes, a lone pack and a game folder', async () => {
    const { readAllAside } = await aside();
    const game = join(dir, 'aside-game');
    mkdirSync(game, { recursive: true });
    symlinkSync(OPENARENA_PK3, join(game, 'pak2-players.pk3'));
    for (const arg of [OPENARENA_PK3, game]) {
      const options = { skins: 'default' as const, models: false, prefix: '/__input', files: true };
      const here = await readAll(arg, {}, [], options);
      const there = await readAllAside({ arg, values: {}, paks: [], options });
      const { input: a, ...planHere } = here;
      const { input: b, ...planThere } = there;
      expect(planThere).toEqual(planHere);
      expect(planThere.items.map((i) => i.name)).toEqual([...OPENARENA_PLAYERS]);
      const path = '/__input/archive.pk3';
      const [bodyA, bodyB] = await Promise.all([a.get(path)?.(), b.get(path)?.()]);
      const size = (body: unknown) => (body as { size: number }).size;
      const read = (body: unknown, s: number, e: number) =>
        (body as { read(s: number, e: number): Promise<Uint8Array> }).read(s, e);
      expect(size(bodyB)).toBe(size(bodyA));
      // The directory at its end, and the first entries.
      const end = size(bodyA);
      for (const [s, e] of [
        [0, 200_000],
        [end - 100_000, end],
      ]) {
        const same = Buffer.from(await read(bodyA, s, e)).equals(
          Buffer.from(await read(bodyB, s, e)),
        );
        expect(same, `${arg}: bytes ${s}-${e}`).toBe(true);
      }
    }
  }, 120_000);

  it("says the worker's failures as readAll does: a usage error, a pack that does not open", async () => {
    const { readAllAside } = await aside();
    const options = { skins: 'default' as const, models: false, prefix: '/__input' };
    const member = `${OPENARENA_PK3}:models/players/sergei`;
    const usage = await readAllAside({ arg: member, values: {}, paks: [], options }).catch(
      (e: unknown) => e,
    );
    expect(usage).toBeInstanceOf(Error);
    expect((usage as Error).constructor.name).toBe('UsageError');
    expect((usage as Error).message).toMatch(/--all renders a whole \.pk3 or game folder, not /);
    const junk = join(dir, 'junk.pk3');
    writeFileSync(junk, 'not a zip');
    await expect(readAllAside({ arg: junk, values: {}, paks: [], options })).rejects.toThrow(
      /not a zip archive/,
    );
  });
});

describe('render: output paths', () => {
  /** A Chromium that only leaves a mark: any of these cases starting it fails. */
  let fake: string;
  let mark: string;
  beforeAll(() => {
    mark = join(dir, 'chromium-started');
    fake = join(dir, 'fake-chromium');
    writeFileSync(fake, `#!/bin/sh\ntouch '${mark}'\nexit 1\n`);
    chmodSync(fake, 0o755);
  });
  const env = () => ({ ...process.env, CHROMIUM_PATH: fake });

  it('refuses each in one line, exit code 2, well before any browser would start', async () => {
    const file = join(dir, 'a-file');
    writeFileSync(file, '');
    const cases: [string[], RegExp][] = [
      [
        [OPENARENA_PK3, '--all', '--out-dir', join(dir, 'no', 'such')],
        /--out-dir .*: no such folder/,
      ],
      [[OPENARENA_PK3, '--all', '--out-dir', file], /--out-dir .* is a file/],
      [
        [`${OPENARENA_PK3}:models/players/sergei`, '--out', join(dir, 'no', 'x.png')],
        /cannot write --out .*: no folder/,
      ],
      [[`${OPENARENA_PK3}:models/players/sergei`, '--out', dir], /--out .* is a folder/],
    ];
    if (process.getuid?.() !== 0) {
      const locked = join(dir, 'locked');
      mkdirSync(locked);
      chmodSync(locked, 0o555);
      cases.push([
        [OPENARENA_PK3, '--all', '--out-dir', locked],
        /cannot write in --out-dir .*: no permission/,
      ]);
    }
    // The command's own start (Node, its modules) on this machine, to time the checks against.
    const start = Math.min(
      ...(await Promise.all([0, 1].map(() => runBin(['--version'])))).map((r) => r.ms),
    );
    for (const [args, pattern] of cases) {
      const r = await runBin(['render', ...args], { env: env() });
      expect(r.code, `${args.join(' ')}: ${r.stderr}`).toBe(2);
      expect(r.stderr.trim().split('\n'), r.stderr).toHaveLength(1);
      expect(r.stderr).toMatch(pattern);
      // Launching Chromium takes seconds: the checks take a fraction of one.
      expect(r.ms - start, `${args.join(' ')}: ${r.ms} ms, --version ${start} ms`).toBeLessThan(
        500,
      );
    }
    expect(existsSync(mark), 'a browser was started').toBe(false);
  }, 60_000);

  it('says the version, and --help names every option render takes', async () => {
    const manifest = JSON.parse(
      readFileSync(new URL('../../package.json', import.meta.url), 'utf8'),
    );
    const v = await runBin(['--version']);
    expect(v.stdout).toBe(`md3-toon ${manifest.version}\n`);
    const help = await runBin(['render', '--help']);
    for (const flag of ['--out', '--out-dir', '--all', '--skins', '--models', '--pak', '--width']) {
      expect(help.stdout).toContain(`  ${flag} `);
    }
  }, 60_000);
});
