/**
 * A weapon for tests (the Debian players pack has none): a box with `tag_barrel` (and
 * `tag_flash`), its barrel, its one-colour texture, as loose files or a .pk3; and a small
 * player whose `tag_weapon` moves and turns from frame to frame.
 */
import { zipSync } from 'fflate';
import { writeTGA } from '../../scripts/sample/tga.js';
import type { MD3Model } from '../../src/formats/md3/types.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { boxSurface, makeModel } from './md3-fixtures.js';

/** A tag: its Quake origin and the angle (degrees) it turns about Quake's Z, per frame. */
export type TagTrack = (frame: number) => { origin: [number, number, number]; yaw: number };

/** A model of `frames` frames with `tags` and one box surface of `size` drawn with `shader`. */
export function modelWithTags(
  name: string,
  tags: Record<string, TagTrack>,
  options: { frames?: number; size?: number; shader?: string; surface?: string } = {},
): MD3Model {
  const frames = options.frames ?? 1;
  const model = makeModel(frames);
  const names = Object.keys(tags);
  const origins = new Float32Array(frames * names.length * 3);
  const axes = new Float32Array(frames * names.length * 9);
  for (let f = 0; f < frames; f++) {
    names.forEach((tag, t) => {
      const { origin, yaw } = tags[tag](f);
      const c = Math.cos((yaw * Math.PI) / 180);
      const s = Math.sin((yaw * Math.PI) / 180);
      origins.set(origin, (f * names.length + t) * 3);
      // Rows are the tag's axes in the parent's frame (forward, left, up).
      axes.set([c, s, 0, -s, c, 0, 0, 0, 1], (f * names.length + t) * 9);
    });
  }
  model.name = name;
  model.tags = { names, origins, axes };
  // Not "box_a": the engine strips a trailing "_x" from surface names at load.
  const surface = boxSurface(options.surface ?? 'body', frames, options.size ?? 8, 0);
  surface.shaders = options.shader ? [{ name: options.shader, index: 0 }] : [];
  model.surfaces = [surface];
  return model;
}

/** A weapon's files: `NAME.md3` (a box, tag_barrel 10 units forward), `NAME_barrel.md3`, `NAME.tga`. */
export function weaponFiles(
  name: string,
  rgb: [number, number, number],
  options: { size?: number; barrel?: boolean } = {},
): Record<string, Uint8Array> {
  const dir = `models/weapons2/${name}/`;
  const shader = `${dir}${name}.tga`;
  const files: Record<string, Uint8Array> = {
    [`${dir}${name}.md3`]: writeMD3(
      modelWithTags(
        `${dir}${name}.md3`,
        {
          tag_barrel: () => ({ origin: [10, 0, 0], yaw: 0 }),
          tag_flash: () => ({ origin: [16, 0, 0], yaw: 0 }),
        },
        { size: options.size ?? 8, shader },
      ),
    ),
    [shader]: writeTGA(4, 4, () => rgb),
  };
  if (options.barrel ?? true) {
    files[`${dir}${name}_barrel.md3`] = writeMD3(
      modelWithTags(`${dir}${name}_barrel.md3`, {}, { size: (options.size ?? 8) / 2, shader }),
    );
  }
  return files;
}

/** {@link weaponFiles} as a .pk3 (stored entries). */
export function weaponPk3(name: string, rgb: [number, number, number], size?: number): Uint8Array {
  const files = weaponFiles(name, rgb, size === undefined ? {} : { size });
  return zipSync(Object.fromEntries(Object.entries(files).map(([p, b]) => [p, [b, { level: 0 }]])));
}

/**
 * A player `walker` of 3 frames: tag_torso 20 up; upper's tag_weapon at Quake (6 + f, 0, 8),
 * turned 45 degrees more each frame; animation.cfg plays frames 0-2 at 10 fps for every
 * animation (frame 1 at 100 ms, 2 at 200 ms).
 */
export function walkerFiles(): Record<string, Uint8Array> {
  const dir = 'models/players/walker/';
  const text = (t: string) => new TextEncoder().encode(t);
  const still: TagTrack = () => ({ origin: [0, 0, 0], yaw: 0 });
  return {
    [`${dir}lower.md3`]: writeMD3(
      modelWithTags('lower', { tag_torso: () => ({ origin: [0, 0, 20], yaw: 0 }) }, { frames: 3 }),
    ),
    [`${dir}upper.md3`]: writeMD3(
      modelWithTags(
        'upper',
        {
          tag_head: () => ({ origin: [0, 0, 15], yaw: 0 }),
          tag_weapon: (f) => ({ origin: [6 + f, 0, 8], yaw: 45 * f }),
        },
        { frames: 3 },
      ),
    ),
    [`${dir}head.md3`]: writeMD3(modelWithTags('head', { tag_x: still }, { frames: 1 })),
    [`${dir}animation.cfg`]: text('0 3 3 10\n'.repeat(25)),
  };
}
