/**
 * Issue 15: a game folder as users keep it (packs, a patch, a .pk3dir, loose files), dropped
 * whole: mounted as FS_AddGameDirectory mounts it, file by file, and its players shown with
 * what they have.
 */
import { zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { catalogue } from '../../src/formats/catalogue.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { toGamePaths } from '../../src/formats/mount.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { loadPlayer } from '../../src/three/player.js';
import { gameFolderFiles } from '../repro/fixtures.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

async function mounted(): Promise<VirtualFS> {
  const vfs = new VirtualFS();
  const result = await vfs.addFiles(toGamePaths(gameFolderFiles()), 'baseq3');
  expect(result.problems).toEqual([]);
  return vfs;
}

describe('a dropped game folder', () => {
  it('stacks its packs by name, its .pk3dir among them, and its loose files over all', async () => {
    const vfs = await mounted();
    const dir = 'models/players/base/';
    expect(vfs.sourceOf(`${dir}upper.md3`)).toBe('baseq3/pak0.pk3');
    expect(vfs.sourceOf(`${dir}lower.md3`)).toBe('baseq3/pak1.pk3'); // the patch
    expect(vfs.sourceOf(`${dir}lower_1.md3`)).toBe('baseq3/pak1.pk3');
    expect(vfs.sourceOf(`${dir}lower_default.skin`)).toBe('baseq3/pak0.pk3');
    expect(vfs.sourceOf(`${dir}head_default.skin`)).toBe('baseq3/zz.pk3dir');
    expect(vfs.sourceOf(`${dir}skin.tga`)).toBe('baseq3'); // the loose file
    expect(vfs.has('baseq3/models/players/base/skin.tga')).toBe(false);
  });

  it('lists every player, and the folder without a head as no player, with the reason', async () => {
    const cat = catalogue(await mounted());
    expect(cat.players.map((p) => p.name)).toEqual(['base', 'modelsonly']);
    expect(cat.players[0].lodLevels).toEqual([1]);
    expect(cat.diagnostics.map((d) => [d.code, d.path])).toContainEqual([
      'MISSING_PART',
      'models/players/headless/',
    ]);
    expect(cat.models.map((m) => m.path)).toContain('models/players/headless/lower.md3');
  });

  it('shows the patched player: its 3-frame legs clamped under a 10-frame animation', async () => {
    const player = await loadPlayer(new ContentCache(await mounted()), 'base');
    expect(player.parts.lower.models[0].numFrames).toBe(3);
    player.play('LEGS_RUN', 0);
    for (const t of [0, 250, 950, 5000]) {
      player.update(t);
      const frame = player.lower.frame;
      expect(frame).toBeGreaterThanOrEqual(0);
      expect(frame).toBeLessThan(3); // frame 2 at most, blended towards itself
    }
    // The loose red skin.tga over pak0's blue one; the .pk3dir's head skin and its face.tga.
    expect(player.lower.surfaces[0].look?.image).toBe('models/players/base/skin.tga');
    const [r, g, b] = player.lower.surfaces[0].look?.color ?? [0, 0, 0];
    expect(r).toBeGreaterThan(g + b); // red: the loose file, not pak0's blue one
    expect(player.head.surfaces[0].look?.image).toBe('models/players/base/face.tga');
    const fly = 'LEGS_FLY' as Parameters<typeof player.play>[0];
    expect(() => player.play(fly)).toThrow(
      /^player base has no animation "LEGS_FLY": it has BOTH_DEATH1, BOTH_DEAD1, /,
    );
    player.dispose();
  });

  it("draws the player without skins with its models' own shaders", async () => {
    const player = await loadPlayer(new ContentCache(await mounted()), 'modelsonly');
    expect(player.diagnostics.map((d) => d.code)).toContain('NO_SKIN_FILES');
    // A name that is no animation says what there is: here, no animation.cfg at all.
    const fly = 'LEGS_FLY' as Parameters<typeof player.play>[0];
    expect(() => player.play(fly)).toThrow(
      'player modelsonly has no animation "LEGS_FLY": it has no animation.cfg',
    );
    player.dispose();
  });
});

describe('the real players pack with a patch over it', () => {
  it("takes the patch's model and the base pack's skins and textures", async () => {
    const base = readOpenArenaPk3();
    const real = PK3Archive.open(base);
    const lower = parseMD3(real.read('models/players/sergei/lower.md3'));
    // The patch: sergei's legs with their first 5 frames only.
    lower.frames = lower.frames.slice(0, 5);
    lower.tags = {
      names: lower.tags.names,
      origins: lower.tags.origins.slice(0, 5 * lower.tags.names.length * 3),
      axes: lower.tags.axes.slice(0, 5 * lower.tags.names.length * 9),
    };
    for (const s of lower.surfaces) {
      s.numFrames = 5;
      s.positions = s.positions.slice(0, 5 * s.numVerts * 3);
      s.normals = s.normals.slice(0, 5 * s.numVerts * 3);
      s.packedNormals = s.packedNormals.slice(0, 5 * s.numVerts);
    }
    const patch = zipSync({ 'models/players/sergei/lower.md3': writeMD3(lower) }, { level: 1 });
    const vfs = new VirtualFS();
    await vfs.addFiles(
      toGamePaths([
        { path: 'baseoa/pak2-players.pk3', bytes: base },
        { path: 'baseoa/zz-patch.pk3', bytes: patch },
      ]),
      'baseoa',
    );
    expect(vfs.sourceOf('models/players/sergei/lower.md3')).toBe('baseoa/zz-patch.pk3');
    expect(vfs.sourceOf('models/players/sergei/lower_default.skin')).toBe(
      'baseoa/pak2-players.pk3',
    );
    const player = await loadPlayer(new ContentCache(vfs), 'sergei', {});
    expect(player.parts.lower.models[0].numFrames).toBe(5);
    player.play('LEGS_RUN', 0);
    player.update(3000);
    expect(player.lower.frame).toBeLessThan(5);
    // Textured from the base pack.
    const textured = player.lower.surfaces.filter((s) => s.look?.map !== undefined);
    expect(textured.length).toBe(player.lower.surfaces.length);
    player.dispose();
  });
});
