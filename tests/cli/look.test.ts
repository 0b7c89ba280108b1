/**
 * `md3-toon render`'s look flags (the built command: `npm run build` first): `--weapon` in the
 * player's hand where its tag_weapon is, `--transparent` (alpha 0 around the model, 255 on it),
 * `--preset` as a base the flags override (the thumbnail's picture is the one its flags spelled
 * out make, pixel for pixel), and their usage and input errors, said before any browser starts.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { Vector3 } from 'three';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { VirtualFS } from '../../src/formats/vfs.js';
import { weaponPath } from '../../src/formats/weapon.js';
import { ContentCache } from '../../src/three/content.js';
import { PRESETS } from '../../src/view/presets.js';
import { presetValues } from '../../src/view/presets-docs.js';
import { defaultSettings } from '../../src/view/settings.js';
import { Stage } from '../../src/view/stage.js';
import { runBin } from '../utils/cli.js';
import { makeBytes } from '../utils/md3-fixtures.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';
import { weaponPk3 } from '../utils/weapon-fixtures.js';

const SIZE = 96;
const PLAYER = 'sergei';
const TARGET = `${OPENARENA_PK3}:models/players/${PLAYER}`;
/** Magenta: a colour no player of the pack wears. */
const MAGENTA: [number, number, number] = [255, 0, 255];

let dir: string;
let weaponPack: string;
/** sergei with the weapon, --preset thumbnail --transparent. */
let thumbnail: PNG;
/** The same with the preset's flags spelled out and --background transparent. */
let spelled: PNG;
/** sergei as the defaults draw him, no weapon. */
let bare: PNG;

const size = ['--width', String(SIZE), '--height', String(SIZE)];

async function render(args: string[], out: string): Promise<PNG> {
  const r = await runBin(['render', ...args, '--out', out, ...size]);
  expect(r.code, r.stderr).toBe(0);
  return PNG.sync.read(readFileSync(out));
}

/** The pixels (x, y) of `png` for which `test(r, g, b, a)` holds. */
function pixels(png: PNG, test: (r: number, g: number, b: number, a: number) => boolean) {
  const out: [number, number][] = [];
  for (let y = 0; y < png.height; y++) {
    for (let x = 0; x < png.width; x++) {
      const i = (y * png.width + x) * 4;
      const d = png.data;
      if (test(d[i], d[i + 1], d[i + 2], d[i + 3])) out.push([x, y]);
    }
  }
  return out;
}

/** The weapon's shades: red and blue well over green, as the cel ramp darkens magenta. */
const magenta = (r: number, g: number, b: number, a: number) =>
  a === 255 && r > 60 && b > 60 && g < 0.35 * Math.min(r, b) && Math.abs(r - b) < 40;

beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'md3-toon-look-'));
  weaponPack = join(dir, 'zap.pk3');
  writeFileSync(weaponPack, weaponPk3('zap', MAGENTA, 12));
  const flags = presetValues('thumbnail')
    .filter(([name]) => name !== 'background')
    .flatMap(([name, value]) => [`--${name}`, value]);
  const weapon = ['--pak', weaponPack, TARGET, '--weapon', 'zap'];
  // At once: each waits on its browser's start much of the time.
  [thumbnail, spelled, bare] = await Promise.all([
    render([...weapon, '--preset', 'thumbnail', '--transparent'], join(dir, 'thumb.png')),
    render([...weapon, ...flags, '--background', 'transparent'], join(dir, 'spelled.png')),
    render([TARGET], join(dir, 'bare.png')),
  ]);
}, 240_000);
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('render --weapon', () => {
  it("draws the weapon where the torso's tag_weapon is, and nothing of it without", async () => {
    const shown = pixels(thumbnail, magenta);
    expect(shown.length).toBeGreaterThan(20);
    expect(pixels(bare, magenta).length).toBeLessThan(3);
    // Where the stage (the page's own framing, run here in Node) puts the tag on screen.
    const vfs = new VirtualFS();
    vfs.addPK3(readFileSync(weaponPack), 'zap.pk3');
    vfs.addPK3(readOpenArenaPk3(), 'pak2-players.pk3');
    const stage = new Stage(
      defaultSettings({ ...PRESETS.thumbnail.settings, weapon: weaponPath('zap'), time: 0 }),
    );
    stage.camera.aspect = 1;
    stage.camera.updateProjectionMatrix();
    await stage.show({
      kind: 'content',
      content: new ContentCache(vfs),
      label: 'x',
      player: PLAYER,
    });
    // The page's orbit controls aim the camera at the framed target; here, by hand.
    stage.camera.lookAt(stage.target);
    stage.camera.updateMatrixWorld(true);
    stage.shown?.root.updateMatrixWorld(true);
    const tag = stage.shown?.player?.weaponMount.getWorldPosition(new Vector3());
    if (!tag) throw new Error('no tag_weapon shown');
    tag.project(stage.camera);
    const expected = [((tag.x + 1) / 2) * SIZE, ((1 - tag.y) / 2) * SIZE];
    const centre = [0, 1].map((k) => shown.reduce((s, p) => s + p[k], 0) / shown.length);
    // The box is centred on the tag: its pixels' centre within a few pixels of the tag's.
    expect(Math.hypot(centre[0] - expected[0], centre[1] - expected[1])).toBeLessThan(SIZE * 0.06);
    stage.dispose();
  });

  it('says a weapon the content lacks in one line, exit 1, before any browser starts', async () => {
    const r = await runBin(['render', TARGET, '--weapon', 'zap', '--out', join(dir, 'x.png')]);
    expect(r.code).toBe(1);
    expect(r.stderr.trim().split('\n')).toEqual([
      `md3-toon: ${TARGET}: --weapon zap: the content has no models/weapons2/zap/zap.md3 (give the pack that holds it with --pak)`,
    ]);
    // No browser started (that alone takes seconds more on a loaded machine).
    expect(r.ms).toBeLessThan(15_000);
  });
});

describe('render --transparent and --preset', () => {
  it('leaves alpha 0 around the model and 255 on it', () => {
    for (const [x, y] of [
      [0, 0],
      [SIZE - 1, 0],
      [0, SIZE - 1],
      [SIZE - 1, SIZE - 1],
    ]) {
      expect(thumbnail.data[(y * SIZE + x) * 4 + 3], `alpha at ${x},${y}`).toBe(0);
    }
    const opaque = pixels(thumbnail, (_r, _g, _b, a) => a === 255).length;
    const clear = pixels(thumbnail, (_r, _g, _b, a) => a === 0).length;
    // The player covers a good part of the picture, fully opaque; around it, nothing.
    expect(opaque).toBeGreaterThan(SIZE * SIZE * 0.08);
    expect(clear).toBeGreaterThan(SIZE * SIZE * 0.5);
    // Only edges are in between.
    expect(SIZE * SIZE - opaque - clear).toBeLessThan(opaque * 0.25);
    // The weapon's magenta is fully opaque: colours are not darkened by their alpha.
    expect(pixels(thumbnail, magenta).length).toBeGreaterThan(20);
  });

  it('is the picture its flags spelled out make, pixel for pixel', () => {
    expect(thumbnail.width).toBe(spelled.width);
    expect(Buffer.compare(thumbnail.data, spelled.data)).toBe(0);
  });

  it("thumbnail shows the texture's colours times the tone, where the default is flat", () => {
    const colours = (png: PNG) =>
      new Set(
        pixels(png, (_r, _g, _b, a) => a === 255).map(([x, y]) =>
          png.data.readUInt32BE((y * png.width + x) * 4),
        ),
      ).size;
    // Flat: a few tones per surface; the texture times the tone: its texels' many colours.
    expect(colours(thumbnail)).toBeGreaterThan(3 * colours(bare));
  });

  it.each([
    [['--preset', 'glossy'], /--preset "glossy": expected a preset: report or thumbnail/],
    [['--transparent', '--background', 'fff'], /--transparent is --background transparent/],
    [['--preset', 'thumbnail', '--thresholds', '0.5'], /--thresholds "0.5": expected 2 strictly/],
  ])('refuses %j with one line, exit 2', async (flags, message) => {
    const r = await runBin(['render', TARGET, ...flags, '--out', join(dir, 'x.png')]);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(message);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
  });

  it('refuses --weapon for one .md3 (it has no tag_weapon to hold it), exit 2', async () => {
    const model = join(dir, 'box.md3');
    writeFileSync(model, makeBytes(1));
    const r = await runBin(['render', model, '--weapon', 'zap', '--out', join(dir, 'x.png')]);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/--weapon is for players/);
  });
});
