/**
 * The `weapon` setting on the shared stage (every face's view): the weapon built with the player,
 * in its hand, restyled with it; one the content lacks is a diagnostic, the player still shown.
 */
import { describe, expect, it } from 'vitest';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { MD3Object } from '../../src/three/md3-object.js';
import { defaultSettings } from '../../src/view/settings.js';
import { Stage } from '../../src/view/stage.js';
import { walkerFiles, weaponFiles } from '../utils/weapon-fixtures.js';

async function content(files: Record<string, Uint8Array>): Promise<ContentCache> {
  const vfs = new VirtualFS();
  await vfs.addFiles(Object.entries(files).map(([path, bytes]) => ({ path, bytes })));
  return new ContentCache(vfs);
}

describe('Stage with the weapon setting', () => {
  it("holds the weapon on the player's tag_weapon, and drops it when the setting goes", async () => {
    const cache = await content({ ...walkerFiles(), ...weaponFiles('zap', [200, 0, 200]) });
    const stage = new Stage(defaultSettings({ weapon: 'models/weapons2/zap/zap.md3' }));
    await stage.show({ kind: 'content', content: cache, label: 'x', player: 'walker' }, false);
    const weapon = stage.shown?.weapon;
    expect(weapon?.name).toBe('models/weapons2/zap/zap.md3');
    expect(weapon?.parent?.name).toBe('tag_weapon');
    // The walker's own oddities (no skin, no shaders); none of the weapon's.
    expect(stage.shown?.diagnostics.filter((d) => d.where.includes('weapons2'))).toEqual([]);
    // Restyled with the player, barrel included.
    stage.params.mode = 'sketch';
    await stage.rebuild();
    const styles: string[] = [];
    weapon?.traverse((o) => {
      if (o instanceof MD3Object) styles.push(o.style);
    });
    expect(styles).toEqual(['sketch', 'sketch']);
    stage.params.weapon = undefined;
    await stage.rebuild();
    expect(stage.shown?.weapon).toBeUndefined();
    let held = 0;
    stage.shown?.root.traverse((o) => {
      if (o.name.startsWith('models/weapons2/')) held++;
    });
    expect(held).toBe(0);
    stage.dispose();
  });

  it('shows the player without a weapon the content lacks, with a BAD_WEAPON diagnostic', async () => {
    const cache = await content(walkerFiles());
    const stage = new Stage(defaultSettings({ weapon: 'models/weapons2/zap/zap.md3' }));
    await stage.show({ kind: 'content', content: cache, label: 'x', player: 'walker' }, false);
    expect(stage.shown?.player?.name).toBe('walker');
    expect(stage.shown?.weapon).toBeUndefined();
    const d = stage.shown?.diagnostics.find((x) => x.code === 'BAD_WEAPON');
    expect(d?.message).toMatch(/^weapon models\/weapons2\/zap\/zap\.md3: /);
    stage.dispose();
  });
});
