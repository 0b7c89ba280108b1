import { describe, expect, it } from 'vitest';
import { catalogue, resolveSurfaceShader } from '../../src/formats/catalogue.js';
import { parseSkin } from '../../src/formats/skin.js';
import { VirtualFS } from '../../src/formats/vfs.js';

async function vfsOf(paths: string[]): Promise<VirtualFS> {
  const vfs = new VirtualFS();
  await vfs.addFiles(paths.map((path) => ({ path, bytes: new Uint8Array() })));
  return vfs;
}

const parts = (dir: string, suffix = '') =>
  ['lower', 'upper', 'head'].map((p) => `${dir}${p}${suffix}.md3`);
const skins = (dir: string, variant: string, which = ['lower', 'upper', 'head']) =>
  which.map((p) => `${dir}${p}_${variant}.skin`);

describe('catalogue', () => {
  it('lists a player with its parts, LODs, skins, icons and animation.cfg', async () => {
    const dir = 'models/players/sarge/';
    const vfs = await vfsOf([
      ...parts('Models/Players/Sarge/'),
      ...parts(dir, '_1'),
      `${dir}lower_2.md3`,
      ...skins(dir, 'red'),
      ...skins(dir, 'default'),
      `${dir}icon_default.tga`,
      `${dir}icon_red.png`,
      `${dir}animation.cfg`,
      `${dir}band.tga`,
    ]);
    const { players, models, diagnostics } = catalogue(vfs);
    expect(diagnostics).toEqual([]);
    expect(models).toEqual([]);
    expect(players).toEqual([
      {
        name: 'sarge',
        folder: dir,
        parts: {
          lower: { path: `${dir}lower.md3`, lods: [`${dir}lower_1.md3`, `${dir}lower_2.md3`] },
          upper: { path: `${dir}upper.md3`, lods: [`${dir}upper_1.md3`] },
          head: { path: `${dir}head.md3`, lods: [`${dir}head_1.md3`] },
        },
        lodLevels: [1],
        skins: [
          {
            name: 'default',
            files: {
              lower: `${dir}lower_default.skin`,
              upper: `${dir}upper_default.skin`,
              head: `${dir}head_default.skin`,
            },
            complete: true,
            icon: `${dir}icon_default.tga`,
          },
          {
            name: 'red',
            files: {
              lower: `${dir}lower_red.skin`,
              upper: `${dir}upper_red.skin`,
              head: `${dir}head_red.skin`,
            },
            complete: true,
            icon: `${dir}icon_red.png`,
          },
        ],
        animationCfg: `${dir}animation.cfg`,
      },
    ]);
  });

  it('reports broken player folders instead of throwing', async () => {
    const vfs = await vfsOf([
      // No head: no player; its models are listed as models.
      ...parts('models/players/nohead/').slice(0, 2),
      ...skins('models/players/nohead/', 'default'),
      // A blue skin without its head part, and no default skin.
      ...parts('models/players/odd/'),
      ...skins('models/players/odd/', 'blue', ['lower', 'upper']),
      ...skins('models/players/odd/', 'red'),
      'models/players/odd/lower.skin',
      'models/players/odd/torso_red.skin',
      'models/players/odd/tech/head_red.skin',
      // Only textures: not reported.
      'models/players/textures/skin.tga',
      'models/players/null.txt',
    ]);
    const { players, models, diagnostics } = catalogue(vfs);
    expect(players.map((p) => p.name)).toEqual(['odd']);
    expect(players[0].skins.map((s) => [s.name, s.complete, s.icon])).toEqual([
      ['blue', false, undefined],
      ['red', true, undefined],
    ]);
    expect(players[0].animationCfg).toBeUndefined();
    expect(models.map((m) => m.path)).toEqual([
      'models/players/nohead/lower.md3',
      'models/players/nohead/upper.md3',
    ]);
    expect(diagnostics.map((d) => [d.code, d.path])).toEqual([
      ['MISSING_PART', 'models/players/nohead/'],
      ['STRAY_SKIN', 'models/players/odd/tech/head_red.skin'],
      ['STRAY_SKIN', 'models/players/odd/lower.skin'],
      ['STRAY_SKIN', 'models/players/odd/torso_red.skin'],
      ['INCOMPLETE_SKIN', 'models/players/odd/'],
      ['NO_DEFAULT_SKIN', 'models/players/odd/'],
    ]);
    expect(diagnostics[0].message).toMatch(/no head\.md3/);
    expect(diagnostics[4].message).toMatch(/'blue' has no head_blue\.skin/);
  });

  it('lists other models sorted, with their LODs folded in', async () => {
    const vfs = await vfsOf([
      'models/weapons2/shotgun/shotgun.md3',
      'models/weapons2/shotgun/shotgun_2.md3',
      'models/weapons2/shotgun/shotgun_1.md3',
      'models/weapons2/shotgun/shotgun_hand.md3',
      'models/powerups/armor/armor_3.md3',
      'models/powerups/armor/armor.md3',
      'models/mapobjects/lamp_1.md3',
      'models/players/x.md3',
      'models/players/sarge/upper_1.md3',
      'maps/elsewhere.md3',
    ]);
    const { players, models, diagnostics } = catalogue(vfs);
    expect(players).toEqual([]);
    expect(diagnostics).toEqual([]);
    expect(models).toEqual([
      { path: 'maps/elsewhere.md3', lods: [] },
      { path: 'models/mapobjects/lamp_1.md3', lods: [] },
      { path: 'models/players/sarge/upper_1.md3', lods: [] },
      { path: 'models/players/x.md3', lods: [] },
      { path: 'models/powerups/armor/armor.md3', lods: [] },
      { path: 'models/powerups/armor/armor_3.md3', lods: [] },
      {
        path: 'models/weapons2/shotgun/shotgun.md3',
        lods: ['models/weapons2/shotgun/shotgun_1.md3', 'models/weapons2/shotgun/shotgun_2.md3'],
      },
      { path: 'models/weapons2/shotgun/shotgun_hand.md3', lods: [] },
    ]);
  });

  it('sorts players by name', async () => {
    const vfs = await vfsOf(
      ['zed', 'abe', 'mid'].flatMap((n) => [
        ...parts(`models/players/${n}/`),
        ...skins(`models/players/${n}/`, 'default'),
      ]),
    );
    expect(catalogue(vfs).players.map((p) => p.name)).toEqual(['abe', 'mid', 'zed']);
  });
});

describe('resolveSurfaceShader', () => {
  const skin = parseSkin('u_torso,models/players/x/torso.tga\ntag_head,\nu_empty,');

  it('takes the skin entry, matched as the engine names surfaces', () => {
    expect(resolveSurfaceShader(skin, 'U_Torso_1', 'model/own')).toBe('models/players/x/torso.tga');
    expect(resolveSurfaceShader(skin, 'u_torso', undefined)).toBe('models/players/x/torso.tga');
  });

  it('gives undefined (the default shader) for no entry or an empty path', () => {
    expect(resolveSurfaceShader(skin, 'u_other', 'model/own')).toBeUndefined();
    expect(resolveSurfaceShader(skin, 'u_empty', 'model/own')).toBeUndefined();
  });

  it("uses the model's own shader without a skin", () => {
    expect(resolveSurfaceShader(undefined, 'w_barrel', 'models\\weapons2\\gun')).toBe(
      'models\\weapons2\\gun',
    );
    expect(resolveSurfaceShader(undefined, 'w_barrel', '')).toBeUndefined();
    expect(resolveSurfaceShader(undefined, 'w_barrel', undefined)).toBeUndefined();
  });
});
