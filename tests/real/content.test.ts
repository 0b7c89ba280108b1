import { beforeAll, describe, expect, it } from 'vitest';
import { catalogue, PLAYER_PARTS, resolveSurfaceShader } from '../../src/formats/catalogue.js';
import { imageDimensions, imageKind } from '../../src/formats/image.js';
import { type MD3Model, parseMD3 } from '../../src/formats/md3/index.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { parseSkin, type Skin } from '../../src/formats/skin.js';
import { decodeTGA } from '../../src/formats/tga.js';
import { findImage, VirtualFS } from '../../src/formats/vfs.js';
import { OPENARENA_PLAYERS as PLAYERS, readOpenArenaPk3 } from '../utils/openarena.js';

const PACK = readOpenArenaPk3();
const LABEL = 'pak2-players.pk3';

function openPack(): VirtualFS {
  const vfs = new VirtualFS();
  vfs.addPK3(PACK, LABEL);
  return vfs;
}

/**
 * The shaders the pack's scripts/*.shader define, each with its first stage image: enough to tell
 * a skin path the engine resolves through a script (R_FindShader looks for a script of the name
 * without its extension before any image) from one that is really missing.
 */
function shaderScripts(texts: string[]): Map<string, string | undefined> {
  const shaders = new Map<string, string | undefined>();
  for (const text of texts) {
    const tokens = text
      .replace(/\/\/[^\n]*/g, '')
      .replace(/\/\*[\s\S]*?\*\//g, '')
      .split(/(\{|\})|\s+/)
      .filter((t): t is string => t !== undefined && t !== '');
    let depth = 0;
    let current: string | undefined;
    for (let i = 0; i < tokens.length; i++) {
      const t = tokens[i];
      if (t === '{') depth++;
      else if (t === '}') depth--;
      else if (depth === 0 && tokens[i + 1] === '{') {
        current = t.toLowerCase().replaceAll('\\', '/');
        if (!shaders.has(current)) shaders.set(current, undefined);
      } else if (depth === 2 && current !== undefined && shaders.get(current) === undefined) {
        const key = t.toLowerCase();
        const image =
          key === 'map' || key === 'clampmap'
            ? tokens[i + 1]
            : key === 'animmap'
              ? tokens[i + 2]
              : undefined;
        if (image !== undefined && !image.startsWith('$')) shaders.set(current, image);
      }
    }
  }
  return shaders;
}

const stripExtension = (name: string): string => {
  const n = name.toLowerCase().replaceAll('\\', '/');
  const dot = n.lastIndexOf('.');
  return dot > n.lastIndexOf('/') ? n.slice(0, dot) : n;
};

describe('OpenArena player pack through VirtualFS', () => {
  it('catalogues its 12 players, each with a complete default skin', () => {
    const vfs = openPack();
    const started = performance.now();
    const cat = catalogue(vfs);
    const ms = performance.now() - started;
    expect(vfs.stats).toEqual({ inflated: 0, bytesInflated: 0 });
    expect(cat.players.map((p) => p.name)).toEqual(PLAYERS);
    for (const player of cat.players) {
      const byName = new Map(player.skins.map((s) => [s.name, s]));
      expect(byName.get('default')?.complete, player.name).toBe(true);
      expect(byName.get('default')?.icon, player.name).toBe(
        `models/players/${player.name}/icon_default.tga`,
      );
      expect(player.animationCfg).toBe(`models/players/${player.name}/animation.cfg`);
    }
    const withLods = cat.players.filter((p) => p.lodLevels.length > 0).map((p) => p.name);
    expect(withLods).toEqual(['gargoyle', 'kyonshi', 'merman', 'sergei']);
    const parts = cat.players.flatMap((p) =>
      PLAYER_PARTS.flatMap((part) => [p.parts[part].path, ...p.parts[part].lods]),
    );
    expect(parts).toHaveLength(60);
    // The pack holds player models only; its one oddity is a skin pair in gargoyle/tech/.
    expect(cat.models).toEqual([]);
    expect(cat.diagnostics.map((d) => [d.code, d.path])).toEqual([
      ['STRAY_SKIN', 'models/players/gargoyle/tech/head_blue.skin'],
      ['STRAY_SKIN', 'models/players/gargoyle/tech/head_red.skin'],
    ]);
    const skins = cat.players.flatMap((p) => p.skins);
    const complete = skins.filter((s) => s.complete);
    const files = skins.reduce((n, s) => n + Object.keys(s.files).length, 0);
    // 143 .skin files: 141 in player folders plus the two strays.
    expect(files).toBe(141);
    console.log(
      `catalogue: ${cat.players.length} players, ${skins.length} skin variants ` +
        `(${complete.length} complete, ${skins.filter((s) => s.icon !== undefined).length} with icons), ` +
        `${parts.length} part models, in ${ms.toFixed(1)} ms`,
    );
  });

  it('inflates only the files of the one player it shows', async () => {
    const vfs = openPack();
    const tony = catalogue(vfs).players.find((p) => p.name === 'tony')!;
    const skin = tony.skins.find((s) => s.name === 'default')!;
    const read = new Set<string>();
    for (const part of PLAYER_PARTS) {
      const parsed = parseSkin(await vfs.readText(skin.files[part]!), skin.files[part]);
      const model = parseMD3(await vfs.read(tony.parts[part].path));
      read.add(skin.files[part]!).add(tony.parts[part].path);
      for (const surface of model.surfaces) {
        const shader = resolveSurfaceShader(parsed, surface.name, surface.shaders[0]?.name);
        const image = shader === undefined ? undefined : findImage(vfs, shader);
        if (image !== undefined && !read.has(image)) {
          await vfs.read(image);
          read.add(image);
        }
      }
    }
    await vfs.read(tony.animationCfg!);
    read.add(tony.animationCfg!);
    const archive = PK3Archive.open(PACK);
    const bytes = [...read].reduce((n, p) => n + archive.get(p)!.size, 0);
    expect([...read].every((p) => p.startsWith('models/players/tony/'))).toBe(true);
    expect(vfs.stats).toEqual({ inflated: read.size, bytesInflated: bytes });
    console.log(`showing tony inflated ${read.size} of ${archive.list().length} entries`);
  });
});

describe('OpenArena player pack images', () => {
  it('decodes every TGA, with the size its header declares', async () => {
    const vfs = openPack();
    const kinds = new Map<string, number>();
    let decoded = 0;
    let pixels = 0;
    let decodeMs = 0;
    for (const path of vfs.list()) {
      if (imageKind(path) === undefined) continue;
      const bytes = await vfs.read(path);
      const kind = imageKind(path, bytes);
      const size = imageDimensions(bytes, kind, path);
      expect(kind, path).toBe('tga');
      const started = performance.now();
      const image = decodeTGA(bytes, path);
      decodeMs += performance.now() - started;
      expect([image.width, image.height], path).toEqual([size.width, size.height]);
      expect(image.data.length).toBe(size.width * size.height * 4);
      expect(image.header.topDown, path).toBe(false);
      const key = `type ${image.header.imageType}/${image.header.pixelSize}-bit`;
      kinds.set(key, (kinds.get(key) ?? 0) + 1);
      decoded++;
      pixels += image.width * image.height;
    }
    // The pack has TGAs only: no JPEG or PNG.
    expect(decoded).toBe(174);
    expect([...kinds.keys()].sort()).toEqual([
      'type 10/24-bit',
      'type 10/32-bit',
      'type 2/24-bit',
      'type 2/32-bit',
    ]);
    console.log(
      `images: ${decoded} TGAs decoded (${[...kinds].map(([k, n]) => `${k}: ${n}`).join(', ')}), ` +
        `${(pixels / 1e6).toFixed(1)} Mpx in ${decodeMs.toFixed(0)} ms`,
    );
  });
});

describe('OpenArena player pack surfaces', () => {
  const vfs = openPack();
  const cat = catalogue(vfs);
  const models = new Map<string, MD3Model>();
  let scripts = new Map<string, string | undefined>();

  beforeAll(async () => {
    for (const player of cat.players) {
      for (const part of PLAYER_PARTS) {
        for (const path of [player.parts[part].path, ...player.parts[part].lods]) {
          models.set(path, parseMD3(await vfs.read(path)));
        }
      }
    }
    const texts = await Promise.all(
      vfs
        .list('scripts/')
        .filter((p) => p.endsWith('.shader'))
        .map((p) => vfs.readText(p)),
    );
    scripts = shaderScripts(texts);
  });

  it('resolves every skinned surface to an image or a shader script, but for the pack’s own faults', async () => {
    let checked = 0;
    let viaImage = 0;
    let viaScript = 0;
    let scriptShadowsImage = 0;
    const unresolved: string[] = [];
    const scriptImageMissing = new Set<string>();
    for (const player of cat.players) {
      for (const variant of player.skins.filter((s) => s.complete)) {
        for (const part of PLAYER_PARTS) {
          const skinPath = variant.files[part]!;
          const skin: Skin = parseSkin(await vfs.readText(skinPath), skinPath);
          for (const path of [player.parts[part].path, ...player.parts[part].lods]) {
            for (const surface of models.get(path)!.surfaces) {
              checked++;
              const shader = resolveSurfaceShader(skin, surface.name, surface.shaders[0]?.name);
              const where = `${path} ${surface.name} (${variant.name})`;
              if (shader === undefined) {
                unresolved.push(`${where}: no skin entry, default shader`);
                continue;
              }
              const image = findImage(vfs, shader);
              const script = stripExtension(shader);
              if (scripts.has(script)) {
                viaScript++;
                if (image !== undefined) scriptShadowsImage++;
                const stage = scripts.get(script);
                if (stage !== undefined && findImage(vfs, stage) === undefined) {
                  scriptImageMissing.add(`${script} -> ${stage}`);
                }
              } else if (image !== undefined) {
                viaImage++;
              } else {
                unresolved.push(`${where}: '${shader}' is no image and no shader`);
              }
            }
          }
        }
      }
    }
    console.log(
      `surfaces: ${checked} skinned surfaces checked: ${viaImage} resolve to an image, ` +
        `${viaScript} to a shader script (${scriptShadowsImage} of them shadowing an image of ` +
        `the same name), ${unresolved.length} unresolved:\n  ${unresolved.join('\n  ')}\n` +
        `script stages whose image is not in this pack:\n  ${[...scriptImageMissing].join('\n  ')}`,
    );
    expect(checked).toBe(viaImage + viaScript + unresolved.length);
    // The pack's own faults: beret's "u_vest," line takes "tag_head" from the next line as its
    // shader (as the engine parses it), and tony's skins have no l_belt or u_vest entry.
    expect(unresolved.sort()).toEqual(
      [
        "models/players/beret/upper.md3 u_vest (cooldude): 'tag_head' is no image and no shader",
        "models/players/beret/upper.md3 u_vest (macho): 'tag_head' is no image and no shader",
        ...['default', 'blue', 'red'].flatMap((v) => [
          `models/players/tony/lower.md3 l_belt (${v}): no skin entry, default shader`,
          `models/players/tony/upper.md3 u_vest (${v}): no skin entry, default shader`,
        ]),
      ].sort(),
    );
    // Four scripts map images from OpenArena's base paks, which this pack does not hold.
    expect([...scriptImageMissing].sort()).toEqual([
      'models/players/kyonshi/cuffbeh -> textures/oafx/suitshell.tga',
      'models/players/kyonshi/lowerbeh -> textures/oafx/suitshell.tga',
      'models/players/kyonshi/torsobeh -> textures/oafx/suitshell.tga',
      'models/players/major/buh -> textures/effects/tinfx2.tga',
    ]);
  });

  it('reports how many surfaces resolve by their own shader names', () => {
    let total = 0;
    let viaImage = 0;
    const viaScript: string[] = [];
    const none = new Map<string, number>();
    for (const model of models.values()) {
      for (const surface of model.surfaces) {
        total++;
        const shader = resolveSurfaceShader(undefined, surface.name, surface.shaders[0]?.name);
        if (shader !== undefined && findImage(vfs, shader) !== undefined) viaImage++;
        else if (shader !== undefined && scripts.has(stripExtension(shader)))
          viaScript.push(shader);
        else none.set(shader ?? '(empty)', (none.get(shader ?? '(empty)') ?? 0) + 1);
      }
    }
    console.log(
      `own shader names: ${total} surfaces, ${viaImage} resolve to an image, ${viaScript.length} ` +
        `to a shader script (${viaScript.join(', ')}), ${total - viaImage - viaScript.length} to ` +
        `neither: ${[...none].map(([n, k]) => `${n} ×${k}`).join(', ')}`,
    );
    // Player models rely on their skins: their own names are exporter leftovers, but smarine's.
    expect(total).toBe(108);
    expect(viaImage).toBe(0);
    expect(viaScript).toEqual([
      'models/players/smarine/l_legs',
      'models/players/smarine/u_torso',
      'models/players/smarine/h_head',
    ]);
    expect(none.get('(empty)')).toBe(33);
  });
});
