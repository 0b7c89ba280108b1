import { Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import { writeTGA } from '../../scripts/sample/tga.js';
import type { MD3Model } from '../../src/formats/md3/types.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { loadModel, loadPlayer } from '../../src/three/player.js';
import { makeModel } from '../utils/md3-fixtures.js';

/** A model with the given tags (origin (x, 0, z) per tag, every frame) and shader names. */
function part(tags: [string, number, number][], frames = 3, shader = ''): MD3Model {
  const model = makeModel(frames);
  const n = tags.length;
  const origins = new Float32Array(frames * n * 3);
  const axes = new Float32Array(frames * n * 9);
  for (let f = 0; f < frames; f++) {
    tags.forEach(([, x, z], t) => {
      origins.set([x + f, 0, z], (f * n + t) * 3);
      axes.set([1, 0, 0, 0, 1, 0, 0, 0, 1], (f * n + t) * 9);
    });
  }
  model.tags = { names: tags.map(([name]) => name), origins, axes };
  // Not "box_a": the engine strips a trailing "_x" from surface names (LOD suffixes) at load.
  model.surfaces.forEach((s, i) => {
    s.name = `box${i}`;
    s.shaders = shader ? [{ name: shader, index: 0 }] : [];
  });
  return model;
}

const red = writeTGA(4, 4, () => [200, 30, 30]);

/** A player whose parts break expectations, and a weapon with its own shader. */
function content(withAnimations = false): ContentCache {
  const dir = 'models/players/odd/';
  const head = part([], 3);
  head.surfaces = [];
  const lod = part([], 2);
  const files: Record<string, Uint8Array | string> = {
    [`${dir}lower.md3`]: writeMD3(part([['tag_torso', 0, 20]])),
    [`${dir}upper.md3`]: writeMD3(
      part([
        ['tag_head', 0, 15],
        ['tag_weapon', 6, 8],
      ]),
    ),
    [`${dir}head.md3`]: writeMD3(head),
    // LOD 1 lost its tags and a frame.
    [`${dir}lower_1.md3`]: writeMD3(lod),
    [`${dir}upper_1.md3`]: writeMD3(lod),
    [`${dir}head_1.md3`]: writeMD3(head),
    [`${dir}lower_default.skin`]: 'box0,models/players/odd/red.tga\nbox1,models/players/odd/red\n',
    [`${dir}upper_default.skin`]:
      'box0,models/players/odd/red.tga\nbox1,models/players/odd/gone.tga\n',
    [`${dir}head_default.skin`]: 'box0,models/players/odd/red.tga\n',
    [`${dir}red.tga`]: red,
    'models/weapons2/zap/zap.md3': writeMD3(
      part([['tag_flash', 10, 0]], 1, 'models\\weapons2\\zap\\zap.jpg'),
    ),
    'models/weapons2/zap/zap.tga': red,
  };
  // 25 animations, each frames 0-2 looping at 10 fps.
  if (withAnimations) files[`${dir}animation.cfg`] = '0 3 3 10\n'.repeat(25);
  const vfs = new VirtualFS();
  void vfs.addFiles(
    Object.entries(files).map(([path, v]) => ({
      path,
      bytes: typeof v === 'string' ? new TextEncoder().encode(v) : v,
    })),
  );
  return new ContentCache(vfs);
}

describe('loadPlayer on content that breaks expectations', () => {
  it('loads with diagnostics: a part with no surfaces, LODs without tags or frames', async () => {
    const player = await loadPlayer(content(), 'odd', { lod: 'auto' });
    const codes = player.diagnostics.map((d) => d.code);
    expect(codes).toContain('MISSING_TAG');
    expect(codes).toContain('BAD_LOD');
    expect(codes).toContain('NO_ANIMATION_CFG');
    // upper's box1 names an image that is not there: a diagnostic, the fallback colour.
    const missing = player.diagnostics.find((d) => d.code === 'MISSING_IMAGE');
    expect(missing?.where).toBe('models/players/odd/upper.md3: box1');
    expect(player.upper.surfaces[1].look).toBeUndefined();
    // The extension fallback found red.tga for "models/players/odd/red".
    expect(player.lower.surfaces[1].look?.image).toBe('models/players/odd/red.tga');
    expect(player.head.surfaces).toHaveLength(0);
    expect(player.parts.lower.models).toHaveLength(2);
    player.dispose();
  });

  it('sits upper on tag_torso and head on tag_head, following the animation', async () => {
    const player = await loadPlayer(content(true), 'odd');
    const at = (o: { getWorldPosition(v: Vector3): Vector3 }) =>
      o.getWorldPosition(new Vector3()).toArray();
    player.updateMatrixWorld(true);
    // Quake (x, y, z) is three.js (y, z, x): tag_torso at z 20 is y 20.
    expect(at(player.parts.upper)).toEqual([0, 20, 0]);
    expect(at(player.parts.head)).toEqual([0, 35, 0]);
    // 150 ms into a 10 fps run: frame 1 blended halfway to 2, where tag_torso is at x 1.5;
    // the head rides on the torso's tag_head (x + 1.5 at its own frame 1.5 too).
    player.play('LEGS_RUN', 0);
    player.play('TORSO_STAND', 0);
    player.update(150);
    player.updateMatrixWorld(true);
    expect(player.lower.frame).toBeCloseTo(1.5);
    expect(at(player.parts.upper)).toEqual([0, 20, 1.5]);
    expect(at(player.parts.head)).toEqual([0, 35, 3]);
    player.dispose();
  });

  it('loads another model with its own shaders and attaches it to tag_weapon', async () => {
    const cache = content();
    const player = await loadPlayer(cache, 'odd');
    const { object, diagnostics } = await loadModel(cache, 'models/weapons2/zap/zap.md3');
    expect(diagnostics).toEqual([]);
    // "zap.jpg" is not there; the engine's fallback finds zap.tga.
    expect(object.surfaces[0].look?.image).toBe('models/weapons2/zap/zap.tga');
    expect(object.surfaces[0].look?.color[0]).toBeGreaterThan(0.4);
    player.attachToTag(object);
    player.updateMatrixWorld(true);
    // tag_weapon of upper is at Quake (6, 0, 8) above tag_torso (0, 0, 20): three (0, 28, 6).
    expect(object.getWorldPosition(new Vector3()).toArray()).toEqual([0, 28, 6]);
    player.dispose();
  });
});
