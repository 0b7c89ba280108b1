import { Box3, Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import type { AnimationName } from '../../src/formats/animation.js';
import { positionsToYUp } from '../../src/formats/md3/coords.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import type { MD3Object } from '../../src/three/md3-object.js';
import { loadPlayer, type MD3Player, PlayerError } from '../../src/three/player.js';
import type { ImageDecoder } from '../../src/three/textures.js';
import { OPENARENA_PLAYERS as PLAYERS, readOpenArenaPk3 } from '../utils/openarena.js';

const PACK = readOpenArenaPk3();

/** The pack holds TGA only; a JPG or PNG reaching the decoder would be a surprise. */
const noBrowserDecoder: ImageDecoder = async (_bytes, kind, path) => {
  throw new Error(`${path}: ${kind} needs the browser's decoder`);
};

function open(): ContentCache {
  const vfs = new VirtualFS();
  vfs.addPK3(PACK, 'pak2-players.pk3');
  return new ContentCache(vfs, { decoder: noBrowserDecoder });
}

/**
 * Default-skin surfaces this pack itself leaves without a texture: tony's skins have no line for
 * l_belt and u_vest (the engine draws its default shader there). Anything else missing fails.
 */
const BROKEN_IN_PACK = [
  'models/players/tony/lower.md3: l_belt',
  'models/players/tony/upper.md3: u_vest',
];

/**
 * World-space bounds of a part's vertices at its current frame (the stored frame boxes are not
 * to be trusted: smarine's upper box reaches below its hips).
 */
function partBounds(object: MD3Object): Box3 {
  const f = Math.floor(object.frame);
  object.updateWorldMatrix(true, false);
  const box = new Box3();
  for (const s of object.model.surfaces) {
    const n = s.numVerts * 3;
    const p = positionsToYUp(s.positions.slice(f * n, (f + 1) * n));
    box.union(new Box3().setFromArray(p));
  }
  return box.applyMatrix4(object.matrixWorld);
}

function centre(box: Box3): Vector3 {
  return box.getCenter(new Vector3());
}

describe('OpenArena players assembled', () => {
  const loaded = new Map<string, MD3Player>();
  const content = open();

  it.each(PLAYERS)(
    '%s: head on torso on legs, every default-skin surface textured',
    async (name) => {
      const player = await loadPlayer(content, name);
      loaded.set(name, player);
      player.update(0);
      player.updateMatrixWorld(true);
      const [lower, upper, head] = [player.lower, player.upper, player.head].map(partBounds);
      // Stacked from the feet up, each part touching the one it sits on.
      expect(centre(upper).y).toBeGreaterThan(centre(lower).y);
      expect(centre(head).y).toBeGreaterThan(centre(upper).y);
      expect(upper.clone().expandByScalar(2).intersectsBox(lower)).toBe(true);
      expect(head.clone().expandByScalar(2).intersectsBox(upper)).toBe(true);
      // The torso sits on the hips, not at the feet: upper's box starts above lower's bottom.
      expect(upper.min.y).toBeGreaterThan(lower.min.y + 5);

      const missing = player.diagnostics
        .filter(
          (d) => d.code === 'NO_SHADER' || d.code === 'MISSING_IMAGE' || d.code === 'BAD_IMAGE',
        )
        .map((d) => d.where);
      expect(missing).toEqual(BROKEN_IN_PACK.filter((w) => w.includes(`/${name}/`)));
      // And the rest did get their texture.
      for (const [file, part] of [
        ['lower', player.lower],
        ['upper', player.upper],
        ['head', player.head],
      ] as const) {
        for (const s of part.surfaces) {
          const where = `models/players/${name}/${file}.md3: ${s.surface.name}`;
          if (!missing.includes(where)) expect(s.look?.map, where).toBeTruthy();
        }
      }
    },
  );

  it('plays every animation of each animation.cfg to its end on both timelines', () => {
    let played = 0;
    for (const [name, player] of loaded) {
      const cfg = player.animationConfig!;
      expect(cfg, `${name}: animation.cfg`).toBeDefined();
      for (const anim of cfg.animations) {
        // FLAG_ animations drive the CTF flag model, not the player.
        if (anim.numFrames === 0 || anim.name.startsWith('FLAG_')) continue;
        player.play(anim.name as AnimationName, 0);
        const legs = anim.name.startsWith('LEGS_') || anim.name.startsWith('BOTH_');
        const part = legs ? player.lower : player.upper;
        // Frames at every step stay in the model; past the end it holds or loops as the engine.
        const end = anim.numFrames * anim.frameLerp;
        for (let time = 0; time <= end + anim.frameLerp * 3; time += anim.frameLerp / 2) {
          player.update(time);
          expect(part.frame, `${name} ${anim.name} at ${time} ms`).toBeGreaterThanOrEqual(0);
          expect(part.frame).toBeLessThanOrEqual(part.numFrames - 1);
        }
        const last = anim.reversed ? anim.firstFrame : anim.firstFrame + anim.numFrames - 1;
        if (anim.loopFrames === 0) {
          // Held on the last frame once played through.
          expect(Math.floor(part.frame), `${name} ${anim.name} ends on ${last}`).toBe(
            Math.min(last, part.numFrames - 1),
          );
        } else {
          const first = anim.firstFrame + anim.numFrames - anim.loopFrames;
          const f = Math.floor(part.frame);
          expect(f >= Math.min(first, part.numFrames - 1) || anim.reversed).toBe(true);
        }
        played++;
      }
      player.dispose();
    }
    // 12 players x 25+ animations.
    expect(played).toBeGreaterThan(12 * 25);
  });
});

describe('loading one player from the pack', () => {
  it('inflates only that player files and the shader scripts', async () => {
    const vfs = new VirtualFS();
    vfs.addPK3(PACK, 'pak2-players.pk3');
    expect(vfs.stats.inflated).toBe(0);
    const player = await loadPlayer(
      new ContentCache(vfs, { decoder: noBrowserDecoder }),
      'sergei',
      {
        skin: 'blue',
      },
    );
    const scripts = vfs.list('scripts/').filter((p) => p.endsWith('.shader')).length;
    const sergei = vfs.list('models/players/sergei/').length;
    // lower, upper, head, three skins, animation.cfg and the blue skin's textures.
    expect(vfs.stats.inflated).toBeGreaterThan(7 + scripts);
    expect(vfs.stats.inflated).toBeLessThanOrEqual(sergei + scripts);
    expect(player.skin).toBe('blue');
    player.dispose();
  });

  it('selects LOD models by hand and by screen size', async () => {
    const content = open();
    const far = await loadPlayer(content, 'sergei', { lod: 2 });
    expect(far.parts.lower.level).toBe(2);
    expect(far.lower.model.surfaces[0].numVerts).toBeGreaterThan(0);
    const auto = await loadPlayer(content, 'sergei', { lod: 'auto' });
    expect(auto.parts.head.models).toHaveLength(3);
    const { PerspectiveCamera } = await import('three');
    const camera = new PerspectiveCamera(60, 1, 1, 10000);
    for (const [distance, level] of [
      [60, 0],
      [2000, 2],
    ] as const) {
      camera.position.set(0, 0, distance);
      camera.updateMatrixWorld(true);
      auto.updateMatrixWorld(true);
      auto.parts.lower.update(camera);
      expect(auto.parts.lower.level, `at ${distance} units`).toBe(level);
    }
    await expect(loadPlayer(content, 'tony', { lod: 1 })).rejects.toThrow(PlayerError);
    far.dispose();
    auto.dispose();
  });

  it('names what is missing: no such player, no such skin', async () => {
    const content = open();
    await expect(loadPlayer(content, 'sarge')).rejects.toThrow(
      /no player "sarge": the content has assassin/,
    );
    await expect(loadPlayer(content, 'sergei', { skin: 'pink' })).rejects.toThrow(
      /player sergei has no skin "pink": it has default, blue/,
    );
  });
});
