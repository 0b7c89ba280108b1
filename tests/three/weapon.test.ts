/**
 * A weapon in a player's hand as cgame puts it there (CG_AddPlayerWeapon): the weapon on the
 * torso's tag_weapon, its barrel on the weapon's tag_barrel, following the animation frame by
 * frame, blended frames included.
 */
import { type Matrix4, Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import { VirtualFS } from '../../src/formats/vfs.js';
import { barrelPath, weaponPath } from '../../src/formats/weapon.js';
import { ContentCache } from '../../src/three/content.js';
import { loadPlayer, loadWeapon } from '../../src/three/player.js';
import { walkerFiles, weaponFiles } from '../utils/weapon-fixtures.js';

async function content(files: Record<string, Uint8Array>): Promise<ContentCache> {
  const vfs = new VirtualFS();
  await vfs.addFiles(Object.entries(files).map(([path, bytes]) => ({ path, bytes })));
  return new ContentCache(vfs);
}

function closeTo(a: Matrix4, b: Matrix4): void {
  for (const [i, v] of a.elements.entries()) expect(v).toBeCloseTo(b.elements[i], 5);
}

const at = (o: { getWorldPosition(v: Vector3): Vector3 }) => o.getWorldPosition(new Vector3());

describe('weapon paths', () => {
  it("are Quake 3's: models/weapons2/NAME/NAME.md3 and NAME_barrel.md3 beside it", () => {
    expect(weaponPath('machinegun')).toBe('models/weapons2/machinegun/machinegun.md3');
    expect(barrelPath(weaponPath('machinegun'))).toBe(
      'models/weapons2/machinegun/machinegun_barrel.md3',
    );
  });
});

describe('loadWeapon on tag_weapon', () => {
  it("has the world matrix of the torso's tag_weapon at every frame, blends included", async () => {
    const cache = await content({ ...walkerFiles(), ...weaponFiles('zap', [200, 0, 200]) });
    const player = await loadPlayer(cache, 'walker');
    const weapon = await loadWeapon(cache, weaponPath('zap'));
    expect(weapon.diagnostics).toEqual([]);
    player.attachToTag(weapon.object, 'tag_weapon');
    player.play('LEGS_RUN', 0);
    player.play('TORSO_ATTACK', 0);
    const tag = player.upper.tags.get('tag_weapon');
    if (!tag) throw new Error('walker has no tag_weapon');
    const seen = new Set<string>();
    for (const time of [0, 50, 100, 150, 200, 260]) {
      player.update(time);
      player.updateMatrixWorld(true);
      closeTo(weapon.object.matrixWorld, tag.matrixWorld);
      seen.add(at(weapon.object).toArray().join(','));
    }
    // It moved: one place per pose, not the tag's first frame held.
    expect(seen.size).toBe(6);
    player.dispose();
  });

  it('is where the tag puts it: frame 1 at Quake (7, 0, 28), turned 45 degrees', async () => {
    const cache = await content({ ...walkerFiles(), ...weaponFiles('zap', [200, 0, 200]) });
    const player = await loadPlayer(cache, 'walker');
    const weapon = await loadWeapon(cache, weaponPath('zap'));
    player.attachToTag(weapon.object);
    player.play('TORSO_ATTACK', 0);
    player.update(100);
    player.updateMatrixWorld(true);
    // Quake (x, y, z) is three.js (y, z, x): tag_torso 20 up, tag_weapon (7, 0, 8) at frame 1.
    expect(
      at(weapon.object)
        .toArray()
        .map((v) => +v.toFixed(4)),
    ).toEqual([0, 28, 7]);
    // The barrel on the weapon's tag_barrel, 10 forward along the tag's turned forward axis:
    // Quake (7 + 10 cos 45, 10 sin 45, 28).
    const barrel = weapon.barrel;
    if (!barrel) throw new Error('no barrel');
    const d = 10 * Math.SQRT1_2;
    expect(at(barrel).x).toBeCloseTo(d, 4);
    expect(at(barrel).y).toBeCloseTo(28, 4);
    expect(at(barrel).z).toBeCloseTo(7 + d, 4);
    closeTo(barrel.matrixWorld, weapon.object.tags.get('tag_barrel')!.matrixWorld);
    // Its outline thins with depth over the player, as the player's own parts' do.
    for (const o of [weapon.object, barrel]) {
      expect(o.surfaces[0].outline?.depthBounds.object).toBe(player);
    }
    player.dispose();
  });

  it('loads without a barrel; a barrel that does not parse is a diagnostic', async () => {
    const bare = await content(weaponFiles('zap', [200, 0, 200], { barrel: false }));
    const lone = await loadWeapon(bare, weaponPath('zap'));
    expect(lone.barrel).toBeUndefined();
    expect(lone.diagnostics).toEqual([]);
    const broken = await content({
      ...weaponFiles('zap', [200, 0, 200], { barrel: false }),
      'models/weapons2/zap/zap_barrel.md3': new Uint8Array([1, 2, 3]),
    });
    const kept = await loadWeapon(broken, weaponPath('zap'));
    expect(kept.barrel).toBeUndefined();
    expect(kept.diagnostics.map((d) => d.code)).toEqual(['BAD_WEAPON']);
    expect(kept.diagnostics[0].where).toBe('models/weapons2/zap/zap_barrel.md3');
  });

  it('throws for a weapon the content does not have', async () => {
    const cache = await content(walkerFiles());
    await expect(loadWeapon(cache, weaponPath('zap'))).rejects.toThrow(/zap\.md3/);
  });
});
