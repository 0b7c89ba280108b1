/**
 * Issue 14, item 3: a broken shader script, image, skin or LOD costs only what needs it (a
 * diagnostic, the fallback colour), never the whole player; a failure is never kept.
 */
import { describe, expect, it } from 'vitest';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { loadPlayer } from '../../src/three/player.js';
import { frailPlayerFiles } from './fixtures.js';

/** The content, and how often each file was read. */
async function content(broken: ('lod' | 'skin' | 'image')[]): Promise<ContentCache> {
  return (await counted(broken)).content;
}

async function counted(broken: ('lod' | 'skin' | 'image')[]) {
  const reads = new Map<string, number>();
  const vfs = new VirtualFS();
  await vfs.addFiles(
    frailPlayerFiles(new Set(broken)).map(({ path, bytes }) => ({
      path,
      read: () => {
        reads.set(path, (reads.get(path) ?? 0) + 1);
        return bytes ?? new Uint8Array();
      },
    })),
    'frail',
  );
  return { content: new ContentCache(vfs), reads };
}

describe('a broken file costs only itself', () => {
  it('the good player loads clean (the fixture is sound)', async () => {
    const player = await loadPlayer(await content([]), 'frail', { lod: 'auto' });
    expect(player.diagnostics.map((d) => d.code)).toEqual([
      'NO_ANIMATION_CFG',
      ...player.diagnostics.slice(1).map(() => 'NO_SHADER'),
    ]);
    expect(player.parts.upper.models).toHaveLength(2);
    expect(player.head.surfaces[0].look?.image).toBe('models/players/frail/face.tga');
    player.dispose();
  });

  it('a truncated LOD model drops its level, with a diagnostic', async () => {
    const player = await loadPlayer(await content(['lod']), 'frail', { lod: 'auto' });
    const bad = player.diagnostics.filter((d) => d.code === 'BAD_LOD');
    expect(bad).toHaveLength(1);
    expect(bad[0].where).toBe('models/players/frail/upper_1.md3');
    expect(bad[0].message).toMatch(/^models\/players\/frail\/upper_1\.md3: .*; LOD 1 is left out$/);
    for (const part of ['lower', 'upper', 'head'] as const) {
      expect(player.parts[part].models).toHaveLength(1);
    }
    player.dispose();
  });

  it('asked for that LOD alone, the player shows level 0', async () => {
    const player = await loadPlayer(await content(['lod']), 'frail', { lod: 1 });
    expect(player.diagnostics.some((d) => d.code === 'BAD_LOD')).toBe(true);
    expect(player.parts.upper.models[0].name).toBe('frail upper');
    expect(player.parts.upper.level).toBe(0);
    player.dispose();
  });

  it('a skin with a NUL costs its part its skin only', async () => {
    const player = await loadPlayer(await content(['skin']), 'frail');
    const bad = player.diagnostics.filter((d) => d.code === 'BAD_SKIN');
    expect(bad.map((d) => d.where)).toEqual(['models/players/frail/lower_default.skin']);
    // The other parts keep their skins' textures.
    expect(player.upper.surfaces[0].look?.image).toBe('models/players/frail/blue.tga');
    player.dispose();
  });

  it('a truncated texture is the fallback colour, and is read again on the next load', async () => {
    const { content: shared, reads } = await counted(['image']);
    const face = 'models/players/frail/face.tga';
    const first = await loadPlayer(shared, 'frail');
    const bad = first.diagnostics.filter((d) => d.code === 'BAD_IMAGE');
    expect(bad.map((d) => d.where)).toEqual(['models/players/frail/head.md3: box0']);
    expect(first.head.surfaces[0].look).toBeUndefined();
    expect(first.upper.surfaces[0].look?.image).toBe('models/players/frail/blue.tga');
    first.dispose();
    // The failure was not kept: a second load asks for the file again.
    expect(reads.get(face)).toBe(1);
    const second = await loadPlayer(shared, 'frail');
    expect(second.diagnostics.some((d) => d.code === 'BAD_IMAGE')).toBe(true);
    expect(reads.get(face)).toBe(2);
    // A good one is kept: blue.tga was read once for both loads.
    expect(reads.get('models/players/frail/blue.tga')).toBe(1);
    second.dispose();
  });
});

describe('partial content shows what is there', () => {
  it("a player with no .skin files is drawn with its models' own shaders, and says why", async () => {
    const files = frailPlayerFiles(new Set()).filter((f) => !f.path.endsWith('.skin'));
    const vfs = new VirtualFS();
    await vfs.addFiles(files, 'models only');
    const player = await loadPlayer(new ContentCache(vfs), 'frail');
    const why = player.diagnostics.filter((d) => d.code === 'NO_SKIN_FILES');
    expect(why).toHaveLength(1);
    expect(why[0].message).toMatch(
      /no \.skin files: drawn with the models' own shaders; the game refuses this player/,
    );
    expect(player.diagnostics.some((d) => d.code === 'MISSING_SKIN')).toBe(false);
    expect(player.lower.surfaces).toHaveLength(2);
    player.dispose();
  });

  it('a skin that is not there names the skins there are', async () => {
    const vfs = new VirtualFS();
    await vfs.addFiles(frailPlayerFiles(new Set()), 'frail');
    await expect(loadPlayer(new ContentCache(vfs), 'frail', { skin: 'green' })).rejects.toThrow(
      'player frail has no skin "green": it has default',
    );
  });
});
