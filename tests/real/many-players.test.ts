/**
 * Going through every player of a content, one after another, as a viewer or a batch does:
 * each load's inflating is bounded on its own and textures nothing shows are let go of, so a
 * budget that holds one player's files holds any number of them in turn.
 */
import type { Texture } from 'three';
import { describe, expect, it } from 'vitest';
import { ContentBudget } from '../../src/formats/budget.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { loadPlayer } from '../../src/three/player.js';
import type { ImageDecoder } from '../../src/three/textures.js';
import { OPENARENA_PLAYERS as PLAYERS, readOpenArenaPk3 } from '../utils/openarena.js';

const PACK = readOpenArenaPk3();
const MiB = 1024 * 1024;

const noBrowserDecoder: ImageDecoder = async (_bytes, kind, path) => {
  throw new Error(`${path}: ${kind} needs the browser's decoder`);
};

function open(limits: ConstructorParameters<typeof ContentBudget>[0]) {
  const vfs = new VirtualFS({ budget: new ContentBudget(limits) });
  vfs.addPK3(PACK, 'pak2-players.pk3');
  return new ContentCache(vfs, { decoder: noBrowserDecoder });
}

/** Textured surfaces of a player's parts. */
function textured(player: Awaited<ReturnType<typeof loadPlayer>>): number {
  let n = 0;
  for (const part of ['lower', 'upper', 'head'] as const) {
    for (const object of player.parts[part].models) {
      n += object.surfaces.filter((s) => s.look?.map !== undefined).length;
    }
  }
  return n;
}

describe('every player of the pack in turn, under a budget that holds one', () => {
  // The most one player needs: kyonshi inflates 5.9 MiB (the shader scripts with the first
  // load) and decodes 1.02 Mi pixels of textures. All twelve together inflate 47 MiB and decode
  // 6 Mi pixels: far over these limits.
  const limits = { inflated: 8 * MiB, texturePixels: 1.5 * MiB };

  it('loads all twelve, each fully textured, when each is disposed before the next', async () => {
    const content = open(limits);
    const alone = open({});
    for (const name of PLAYERS) {
      const player = await loadPlayer(content, name);
      const reference = await loadPlayer(alone, name);
      expect(player.diagnostics.filter((d) => /budget/.test(d.message))).toEqual([]);
      expect(textured(player)).toBe(textured(reference));
      expect(content.vfs.budget.used.texturePixels).toBeLessThanOrEqual(limits.texturePixels);
      player.dispose();
      reference.dispose();
    }
    // Reads outside a load counted nothing of a load's inflating.
    expect(content.vfs.budget.used.inflated).toBeLessThan(MiB);
  });

  it('never lets go of a texture a shown player uses: the next is refused its textures', async () => {
    // kyonshi's 1.02 and smarine's 0.75 Mi pixels do not fit in 1.5 together.
    const content = open(limits);
    const shown = await loadPlayer(content, 'kyonshi');
    const before = textured(shown);
    // Every texture the shown player draws with, and which of them get freed.
    const freed = new Set<string>();
    const maps = new Set<Texture>();
    for (const part of ['lower', 'upper', 'head'] as const) {
      for (const object of shown.parts[part].models) {
        for (const s of object.surfaces) if (s.look?.map) maps.add(s.look.map);
      }
    }
    for (const map of maps) map.addEventListener('dispose', () => freed.add(map.name));
    expect(maps.size).toBeGreaterThan(0);
    const next = await loadPlayer(content, 'smarine');
    const refused = next.diagnostics.filter((d) => d.message.includes('max-texture-pixels'));
    expect(refused.length).toBeGreaterThan(0);
    // The shown one keeps every texture: none freed to make room.
    expect(textured(shown)).toBe(before);
    expect([...freed]).toEqual([]);
    next.dispose();
    shown.dispose();
    // Both let go of: a third loads whole, kyonshi's textures freed to make room for it.
    const third = await loadPlayer(content, 'smarine');
    expect(third.diagnostics.filter((d) => d.message.includes('max-texture-pixels'))).toEqual([]);
    expect(freed.size).toBeGreaterThan(0);
    expect(content.vfs.budget.used.texturePixels).toBeLessThanOrEqual(limits.texturePixels);
    third.dispose();
  });

  it('a total kept over loads (the old budget) would have refused them: the limits bite', async () => {
    // The same limits, every player read under the content's own budget: it runs out.
    const content = open(limits);
    let failed = 0;
    for (const name of PLAYERS) {
      try {
        for (const part of ['lower', 'upper', 'head']) {
          await content.vfs.read(`models/players/${name}/${part}.md3`);
        }
      } catch (error) {
        expect(String(error)).toMatch(/max-inflated/);
        failed++;
      }
    }
    expect(failed).toBeGreaterThan(0);
  });
});
