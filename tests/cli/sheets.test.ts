/**
 * `md3-toon render --turntable`, `--animation --directions`, `--icon` and `--yaw` on a real
 * player (the built command: `npm run build` first). The runs start together in beforeAll (each
 * is a browser of its own) and each test reads their files.
 */
import { mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { GifReader } from 'omggif';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Atlas } from '../../src/cli/atlas.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { DEFAULT_PITCH } from '../../src/view/view-angles.js';
import { type BinRun, run, runBin } from '../utils/cli.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';
import { litTones, near, type RGB } from '../utils/player-tones.js';

const SERGEI = `${OPENARENA_PK3}:models/players/sergei`;
const MAJOR = `${OPENARENA_PK3}:models/players/major`;
const CELL = 64;
const VIEWS = 8;
/** The single renders the bake's cells are compared with: direction k at yaw 45k. */
const SINGLE = [1, 4] as const;

let dir: string;
const runs = new Map<string, BinRun>();
const at = (name: string) => join(dir, name);

beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'md3-toon-sheets-'));
  mkdirSync(join(dir, 'icons'));
  const size = ['--width', String(CELL), '--height', String(CELL)];
  const jobs: [string, string[]][] = [
    ['turntable', [SERGEI, '--turntable', String(VIEWS), ...size, '--out', at('tt.png')]],
    [
      'bake',
      [
        SERGEI,
        '--animation',
        'LEGS_RUN',
        '--frames',
        '3',
        '--directions',
        '8',
        ...size,
        '--out',
        at('run.png'),
      ],
    ],
    ['icon', [SERGEI, MAJOR, '--icon', '--out-dir', at('icons'), '--sheet', at('icons.png')]],
    ...SINGLE.map((k): [string, string[]] => [
      `yaw${45 * k}`,
      [
        SERGEI,
        '--legs-animation',
        'LEGS_RUN',
        '--yaw',
        String(45 * k),
        ...size,
        '--out',
        at(`yaw${45 * k}.png`),
      ],
    ]),
  ];
  const done = await Promise.all(jobs.map(([, args]) => runBin(['render', ...args])));
  for (const [i, [name]] of jobs.entries()) runs.set(name, done[i]);
}, 240_000);
afterAll(() => rmSync(dir, { recursive: true, force: true }));

function ran(name: string): BinRun {
  const r = runs.get(name);
  if (!r) throw new Error(`no run ${name}`);
  expect(r.code, `${name}: ${r.stderr}`).toBe(0);
  return r;
}

const png = (name: string) => PNG.sync.read(readFileSync(at(name)));

/** A `w` x `h` cell of an RGBA image `width` wide, from (x, y). */
function crop(data: Uint8Array, width: number, x: number, y: number, w: number, h: number) {
  const out = new Uint8Array(w * h * 4);
  for (let row = 0; row < h; row++) {
    const from = ((y + row) * width + x) * 4;
    out.set(data.subarray(from, from + w * 4), row * w * 4);
  }
  return out;
}

/** The share of pixels whose largest channel difference passes `tolerance`. */
function differing(a: Uint8Array, b: Uint8Array, tolerance = 32): number {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) {
    const d = Math.max(
      Math.abs(a[i] - b[i]),
      Math.abs(a[i + 1] - b[i + 1]),
      Math.abs(a[i + 2] - b[i + 2]),
    );
    if (d > tolerance) n++;
  }
  return n / (a.length / 4);
}

/** The pixels unlike the cell's first (the background): their share and their centroid. */
function figure(cell: Uint8Array, w: number) {
  let n = 0;
  let sx = 0;
  let sy = 0;
  for (let i = 0; i < cell.length; i += 4) {
    const d =
      Math.abs(cell[i] - cell[0]) +
      Math.abs(cell[i + 1] - cell[1]) +
      Math.abs(cell[i + 2] - cell[2]);
    if (d > 24) {
      n++;
      sx += (i / 4) % w;
      sy += Math.floor(i / 4 / w);
    }
  }
  return { share: n / (cell.length / 4), x: sx / Math.max(1, n), y: sy / Math.max(1, n) };
}

describe('render --turntable', () => {
  it('draws N distinct views, each centred in its cell, and a GIF of the same N frames', () => {
    const r = ran('turntable');
    expect(r.stdout).toContain(`wrote ${at('tt.png')} (192x192: 8 views of 64x64)`);
    expect(r.stdout).toContain(`wrote ${at('tt.gif')} (8 frames of 64x64`);
    const sheet = png('tt.png');
    // A near-square grid: 3 x 3 for 8 views, the last cell empty.
    expect([sheet.width, sheet.height]).toEqual([3 * CELL, 3 * CELL]);
    const cells = Array.from({ length: VIEWS }, (_, k) =>
      crop(sheet.data, sheet.width, (k % 3) * CELL, Math.floor(k / 3) * CELL, CELL, CELL),
    );
    for (const [k, cell] of cells.entries()) {
      const f = figure(cell, CELL);
      expect(f.share, `view ${k}: the model is drawn`).toBeGreaterThan(0.05);
      // The model's box is centred: its pixels' centroid near the cell's middle.
      expect(Math.abs(f.x - CELL / 2), `view ${k} x`).toBeLessThan(CELL * 0.12);
      expect(Math.abs(f.y - CELL / 2), `view ${k} y`).toBeLessThan(CELL * 0.12);
      const next = cells[(k + 1) % VIEWS];
      expect(differing(cell, next), `views ${k} and ${k + 1} differ`).toBeGreaterThan(0.02);
    }
    const gif = new GifReader(readFileSync(at('tt.gif')));
    expect([gif.width, gif.height, gif.numFrames()]).toEqual([CELL, CELL, VIEWS]);
    for (const [k, cell] of cells.entries()) {
      const frame = new Uint8Array(CELL * CELL * 4);
      gif.decodeAndBlitFrameRGBA(k, frame);
      // 256 colours hold the few flat tones and the outline: a few levels off at most.
      expect(differing(frame, cell, 12), `frame ${k}`).toBeLessThan(0.01);
      expect(differing(frame, cells[(k + 4) % VIEWS]), `frame ${k} is its own`).toBeGreaterThan(
        0.02,
      );
    }
  });
});

describe('render --animation --directions', () => {
  it('writes an atlas that matches the sheet: 8 directions x 3 frames of LEGS_RUN', () => {
    const r = ran('bake');
    expect(r.stdout).toContain(`wrote ${at('run.json')} (the atlas)`);
    const sheet = png('run.png');
    const atlas = JSON.parse(readFileSync(at('run.json'), 'utf8')) as Atlas;
    expect(atlas.image).toBe('run.png');
    expect([atlas.width, atlas.height]).toEqual([sheet.width, sheet.height]);
    expect([sheet.width, sheet.height]).toEqual([3 * CELL, 8 * CELL]);
    expect(atlas.animation).toBe('LEGS_RUN');
    expect([atlas.legs, atlas.torso]).toEqual(['LEGS_RUN', 'TORSO_STAND']);
    expect(atlas.directions).toEqual([0, 45, 90, 135, 180, 225, 270, 315]);
    expect(atlas.pitch).toBeCloseTo(DEFAULT_PITCH, 9);
    expect(atlas.frames).toHaveLength(3 * 8);
    // sergei's animation.cfg: LEGS_RUN is 11 frames at 20 fps (50 ms each).
    expect([atlas.sourceFrames, atlas.fps, atlas.frameMs]).toEqual([11, 20, 50]);
    const seen = new Set<string>();
    for (const f of atlas.frames) {
      expect(f.x + f.w).toBeLessThanOrEqual(sheet.width);
      expect(f.y + f.h).toBeLessThanOrEqual(sheet.height);
      expect([f.x, f.y, f.w, f.h]).toEqual([f.frame * CELL, f.direction * CELL, CELL, CELL]);
      expect(f.time).toBeCloseTo((f.frame * 550) / 3, 9);
      seen.add(`${f.direction},${f.frame}`);
    }
    expect(seen.size).toBe(24);
    // The frames move: a cell differs from the next frame of its direction.
    const a = crop(sheet.data, sheet.width, 0, 0, CELL, CELL);
    const b = crop(sheet.data, sheet.width, CELL, 0, CELL, CELL);
    expect(differing(a, b)).toBeGreaterThan(0.01);
  });

  it('shows direction k as a single render at yaw 45k does; yaw 180 differs from 0', () => {
    ran('bake');
    const sheet = png('run.png');
    const cell = (k: number) => crop(sheet.data, sheet.width, 0, k * CELL, CELL, CELL);
    for (const k of SINGLE) {
      ran(`yaw${45 * k}`);
      const single = png(`yaw${45 * k}.png`);
      const data = new Uint8Array(single.data);
      expect(differing(data, cell(k), 16), `direction ${k}`).toBeLessThan(0.005);
      for (let other = 0; other < 8; other++) {
        if (other === k) continue;
        expect(
          differing(data, cell(other)),
          `yaw ${45 * k} is not direction ${other}`,
        ).toBeGreaterThan(0.02);
      }
    }
    // The render at yaw 180 against direction 0's cell (yaw 0): the back, not the front.
    expect(differing(new Uint8Array(png('yaw180.png').data), cell(0))).toBeGreaterThan(0.05);
  });
});

describe('render --icon', () => {
  it("frames the player's head alone, tight, 64 x 64, in its own tones", async () => {
    const r = ran('icon');
    expect(r.stdout).toContain(`wrote ${at('icons/sergei.png')} (64x64, the head)`);
    const icon = png('icons/sergei.png');
    expect([icon.width, icon.height]).toEqual([64, 64]);
    const data = new Uint8Array(icon.data);
    const f = figure(data, 64);
    // The head fills the picture: a whole player at this size covers well under a fifth.
    expect(f.share).toBeGreaterThan(0.3);
    const vfs = new VirtualFS();
    vfs.addPK3(readOpenArenaPk3(), 'pak2-players.pk3');
    const tones = await litTones(vfs, 'sergei');
    const head = [...tones].filter(([k]) => k.startsWith('head:')).map(([, t]) => t);
    expect(head.length).toBeGreaterThan(0);
    const shows = (tone: RGB) => {
      let n = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (near([data[i], data[i + 1], data[i + 2]], tone)) n++;
      }
      return n;
    };
    expect(Math.max(...head.map(shows)), 'a head tone on screen').toBeGreaterThan(40);
  });
});

describe('render --sheet', () => {
  it("gathers a batch's pictures in one sheet, each named under it", () => {
    const r = ran('icon');
    expect(r.stdout).toContain(`wrote ${at('icons.png')} (128x80: 2 pictures, 2 x 1)`);
    const sheet = png('icons.png');
    expect([sheet.width, sheet.height]).toEqual([128, 80]);
    for (const [i, name] of ['sergei', 'major'].entries()) {
      const picture = new Uint8Array(png(`icons/${name}.png`).data);
      const cell = crop(sheet.data, sheet.width, i * 64, 0, 64, 64);
      expect(differing(picture, cell, 2), name).toBe(0);
      // Its label: light text on the pictures' dark background, in the strip under it.
      const label = crop(sheet.data, sheet.width, i * 64, 64, 64, 16);
      expect(figure(label, 64).share, `${name}'s label`).toBeGreaterThan(0.03);
    }
  });
});

describe('render sheet flags', () => {
  it('refuses flags that do not go together, in one line, exit code 2', async () => {
    mkdirSync(at('x.gif'), { recursive: true });
    const cases: [string[], RegExp][] = [
      [['--turntable', '8', '--icon', '--out', at('x.png')], /--turntable and --icon do not go/],
      [['--columns', '3', '--out', at('x.png')], /--columns goes with --turntable/],
      [['--turntable', '0', '--out', at('x.png')], /--turntable wants a whole number in 1\.\.360/],
      [['--turntable', '4', '--out', at('x.svg')], /--turntable writes a \.png/],
      [['--animation', 'RUN', '--out', at('x.png')], /--animation "RUN": expected/],
      [
        ['--animation', 'LEGS_RUN', '--time', '5', '--out', at('x.png')],
        /--time is set per cell by --animation/,
      ],
      [['--turntable', '4', '--out', at('x.png')], /--out .*x\.gif is a folder/],
      [['--yaw', 'left', '--out', at('x.png')], /--yaw "left": expected degrees/],
      [['--pitch', '90', '--out', at('x.png')], /--pitch "90": expected degrees in \[-89, 89\]/],
      [['--sheet', at('s.png'), '--out', at('x.png')], /--sheet gathers several pictures/],
      [
        [MAJOR, '--turntable', '4', '--sheet', at('s.png'), '--out-dir', dir],
        /--sheet gathers pictures and icons, not sprite sheets/,
      ],
    ];
    for (const [args, pattern] of cases) {
      const r = await run('render', SERGEI, ...args);
      expect(r.code, `${args.join(' ')}: ${r.stderr}`).toBe(2);
      expect(r.stderr.trim().split('\n'), r.stderr).toHaveLength(1);
      expect(r.stderr).toMatch(pattern);
    }
  });

  it('--help lists the sheet flags and --fov', async () => {
    const r = await run('render', '--help');
    for (const flag of [
      '--turntable N',
      '--columns C',
      '--animation NAME',
      '--frames N',
      '--directions D',
      '--icon',
      '--yaw',
      '--pitch',
      '--margin',
      '--sheet FILE.png',
      '--fov (--field-of-view)',
    ]) {
      expect(r.stdout).toContain(flag);
    }
  });
});
