import { describe, expect, it } from 'vitest';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { defaultSettings } from '../../src/view/settings.js';
import { Stage } from '../../src/view/stage.js';
import { makeModel } from '../utils/md3-fixtures.js';
import { walkerFiles, weaponFiles } from '../utils/weapon-fixtures.js';

describe('Stage.rebuild', () => {
  it('restyles what is shown in place for a new mode; builds again for a new outline', async () => {
    const stage = new Stage(defaultSettings());
    await stage.show({ kind: 'model', model: makeModel(2), label: 'box' }, false);
    const shown = stage.shown!.objects[0];
    expect(shown.style).toBe('cel');
    stage.params.mode = 'sketch';
    await stage.rebuild();
    expect(stage.shown!.objects[0]).toBe(shown);
    expect(shown.style).toBe('sketch');
    expect(shown.surfaces[0].sketchMethod).toBe(stage.params.sketchMethod);
    stage.params.mode = 'cel';
    stage.params.tones = 3;
    await stage.rebuild();
    expect(stage.shown!.objects[0]).toBe(shown);
    expect(shown.style).toBe('cel');
    stage.params.outline = 'silhouette';
    await stage.rebuild();
    expect(stage.shown!.objects[0]).not.toBe(shown);
    stage.dispose();
  });
});

describe('Stage.afterDraw', () => {
  it('frees a replaced build only after the next draw, so its programs serve the new one', async () => {
    const stage = new Stage(defaultSettings());
    await stage.show({ kind: 'model', model: makeModel(2), label: 'a' }, false);
    const first = stage.shown!.objects[0];
    const disposed: string[] = [];
    first.traverse((o) => {
      const material = (o as { material?: { addEventListener(t: 'dispose', f: () => void): void } })
        .material;
      material?.addEventListener('dispose', () => disposed.push(o.name));
    });
    await stage.show({ kind: 'model', model: makeModel(3), label: 'b' }, false);
    expect(stage.shown!.objects[0]).not.toBe(first);
    // Replaced, out of the scene, but its materials (and with them three.js's programs) kept.
    expect(stage.scene.getObjectById(first.id)).toBeUndefined();
    expect(disposed).toEqual([]);
    stage.afterDraw();
    expect(disposed.length).toBeGreaterThan(0);
    const count = disposed.length;
    stage.afterDraw();
    expect(disposed.length).toBe(count);
    stage.dispose();
  });
});

describe('Stage.prepare', () => {
  /** The walker's content and zap's model; with `hold`, the walker's reads wait for it. */
  async function walker(hold?: Promise<void>, extra: Record<string, Uint8Array> = {}) {
    const vfs = new VirtualFS();
    await vfs.addFiles(
      Object.entries({ ...walkerFiles(), ...weaponFiles('zap', [200, 0, 200]), ...extra }).map(
        ([path, bytes]) => ({ path, bytes }),
      ),
    );
    const reads: string[] = [];
    /** `fs` with its reads counted. */
    const counted = (fs: VirtualFS) => {
      const read = fs.read.bind(fs);
      fs.read = async (path: string) => {
        reads.push(path);
        if (hold && path.includes('/walker/')) await hold;
        return read(path);
      };
      return fs;
    };
    counted(vfs);
    // And each load's view of it (loadPlayer reads through one).
    const forLoad = vfs.forLoad.bind(vfs);
    vfs.forLoad = () => counted(forLoad());
    return { content: new ContentCache(vfs), reads };
  }

  it('hands its build to the show of the same pick: the files are read once', async () => {
    const { content, reads } = await walker();
    const stage = new Stage(defaultSettings());
    const source = { kind: 'content' as const, content, label: 'x', player: 'walker' };
    await stage.show(source, false);
    const once = reads.length;
    expect(once).toBeGreaterThan(0);
    reads.length = 0;
    stage.prepare({ source });
    await stage.show(source, false);
    expect(reads.length).toBe(once);
    expect(stage.shown?.player?.name).toBe('walker');
    stage.dispose();
  });

  it('builds a prepared pick again at its show when it could not have an image', async () => {
    // A texture refused for room (what was shown and prepared beside it held the budget) or a
    // bad file: the show's own build tries again, after the other prepared builds are let go of.
    const dir = 'models/players/walker/';
    const skin = new TextEncoder().encode(`body,${dir}bad.tga\n`);
    const { content, reads } = await walker(undefined, {
      [`${dir}lower_default.skin`]: skin,
      [`${dir}upper_default.skin`]: skin,
      [`${dir}head_default.skin`]: skin,
      [`${dir}bad.tga`]: new Uint8Array(40).fill(7),
    });
    const stage = new Stage(defaultSettings());
    const source = { kind: 'content' as const, content, label: 'x', player: 'walker' };
    stage.prepare({ source });
    await stage.show(source, false);
    expect(reads.filter((p) => p.endsWith('bad.tga'))).toHaveLength(2);
    expect(stage.shown?.diagnostics.some((d) => d.code === 'BAD_IMAGE')).toBe(true);
    expect(stage.shown?.player?.name).toBe('walker');
    stage.dispose();
  });

  it('is dropped by a show of another pick or settings, which builds its own', async () => {
    const { content } = await walker();
    const stage = new Stage(defaultSettings());
    const model = 'models/weapons2/zap/zap.md3';
    stage.prepare({ source: { kind: 'content', content, label: 'x', player: 'walker' } });
    await stage.show({ kind: 'content', content, label: 'x', model }, false);
    expect(stage.shown?.label).toBe(model);
    expect(stage.shown?.player).toBeUndefined();
    // Prepared with another outline than the show asks for: built again with the show's.
    stage.prepare({
      source: { kind: 'content', content, label: 'x', player: 'walker' },
      settings: { outline: 'none' },
    });
    await stage.show({ kind: 'content', content, label: 'x', player: 'walker' }, false);
    let outlines = 0;
    stage.shown?.root.traverse((o) => {
      if (o.name.includes('outline')) outlines++;
    });
    expect(outlines).toBeGreaterThan(0);
    stage.dispose();
  });

  it("leaves a failing pick's error to its show", async () => {
    const { content } = await walker();
    const stage = new Stage(defaultSettings());
    const source = { kind: 'content' as const, content, label: 'x', player: 'nobody' };
    const alone = await new Stage(defaultSettings()).show(source, false).catch((e: Error) => e);
    expect(alone).toBeInstanceOf(Error);
    stage.prepare({ source });
    await expect(stage.show(source, false)).rejects.toThrow((alone as Error).message);
    stage.dispose();
  });

  const MODEL = 'models/weapons2/zap/zap.md3';
  /** Lets the builds started run to their end (the content is in memory: a few ms). */
  const settle = () => new Promise((resolve) => setTimeout(resolve, 50));

  /** What a show of each pick reads, from content of its own. */
  async function readsAlone(): Promise<{ player: number; model: number }> {
    const counts: number[] = [];
    for (const pick of [{ player: 'walker' }, { model: MODEL }]) {
      const { content, reads } = await walker();
      const stage = new Stage(defaultSettings());
      await stage.show({ kind: 'content', content, label: 'x', ...pick }, false);
      counts.push(reads.length);
      stage.dispose();
    }
    return { player: counts[0], model: counts[1] };
  }

  /** A stage over the walker's content, its two picks, and what each reads alone. */
  async function twoPicks() {
    const alone = await readsAlone();
    const { content, reads } = await walker();
    const stage = new Stage(defaultSettings());
    const player = { kind: 'content' as const, content, label: 'x', player: 'walker' };
    const model = { kind: 'content' as const, content, label: 'x', model: MODEL };
    return { alone, reads, stage, player, model };
  }

  it('builds several picks, in order, each taken by its show: every file read once', async () => {
    const { alone, reads, stage, player, model } = await twoPicks();
    stage.prepare({ source: player }, { source: model });
    await settle();
    // Both built before either is shown...
    expect(reads.length).toBe(alone.player + alone.model);
    // ...and each show takes its build: nothing read again.
    await stage.show(player, false);
    expect(stage.shown?.player?.name).toBe('walker');
    await stage.show(model, false);
    expect(stage.shown?.label).toBe(MODEL);
    expect(reads.length).toBe(alone.player + alone.model);
    stage.dispose();
  });

  it('starts a pick asked for anew at once, not behind the builds it frees', async () => {
    let open = () => {};
    const held = new Promise<void>((resolve) => {
      open = resolve;
    });
    const { content, reads } = await walker(held);
    const stage = new Stage(defaultSettings());
    const player = { kind: 'content' as const, content, label: 'x', player: 'walker' };
    const model = { kind: 'content' as const, content, label: 'x', model: MODEL };
    // The player's build waits at its first read; asked again for the model alone, it is freed.
    stage.prepare({ source: player });
    stage.prepare({ source: model });
    await settle();
    expect(reads.filter((p) => p.includes('/zap/')).length).toBeGreaterThan(0);
    await stage.show(model, false);
    expect(stage.shown?.label).toBe(MODEL);
    open();
    stage.dispose();
  });

  it('keeps a build asked for again and frees the ones not asked for', async () => {
    const { alone, reads, stage, player, model } = await twoPicks();
    stage.prepare({ source: player }, { source: model });
    // Asked again without the player: the model's build is kept (not started again).
    stage.prepare({ source: model });
    await settle();
    expect(reads.length).toBe(alone.player + alone.model);
    await stage.show(model, false);
    expect(stage.shown?.label).toBe(MODEL);
    expect(reads.length).toBe(alone.player + alone.model);
    // The player's build was freed: its show builds it again.
    await stage.show(player, false);
    expect(reads.length).toBe(2 * alone.player + alone.model);
    // A show of something not prepared frees what is: the model is read again by its show.
    const before = reads.length;
    stage.prepare({ source: model });
    await settle();
    const prepared = reads.length;
    expect(prepared).toBeGreaterThan(before);
    await stage.show({ kind: 'model', model: makeModel(2), label: 'box' }, false);
    expect(reads.length).toBe(prepared);
    await stage.show(model, false);
    expect(reads.length).toBeGreaterThan(prepared);
    stage.dispose();
  });
});
