/**
 * What a player's picture must show, found from the format library alone (skin, shader scripts,
 * TGA): each surface's lit tone in the 2-tone ramp of its texture's average colour, as sRGB bytes.
 */
import { resolveSurfaceShader } from '../../src/formats/catalogue.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { buildShaderLibrary, surfaceMaterial } from '../../src/formats/shader-script.js';
import { parseSkin } from '../../src/formats/skin.js';
import { decodeTGA } from '../../src/formats/tga.js';
import type { VirtualFS } from '../../src/formats/vfs.js';
import { averageColor, buildRamp } from '../../src/toon/ramp.js';

export type RGB = [number, number, number];

/** Each surface of `player`'s default skin with a TGA texture: its lit tone. */
export async function litTones(vfs: VirtualFS, player: string): Promise<Map<string, RGB>> {
  const scripts = vfs.list('scripts/').filter((p) => p.endsWith('.shader'));
  const library = buildShaderLibrary(
    await Promise.all(scripts.map(async (path) => ({ path, text: await vfs.readText(path) }))),
  );
  const tones = new Map<string, RGB>();
  for (const part of ['lower', 'upper', 'head']) {
    const folder = `models/players/${player}/`;
    const model = parseMD3(await vfs.read(`${folder}${part}.md3`));
    const skin = parseSkin(await vfs.readText(`${folder}${part}_default.skin`));
    for (const surface of model.surfaces) {
      const shader = resolveSurfaceShader(skin, surface.name, surface.shaders[0]?.name);
      if (!shader) continue;
      const material = surfaceMaterial(library, shader);
      const path = material.imageCandidates.find((p) => vfs.has(p));
      if (!path?.endsWith('.tga')) continue;
      const image = decodeTGA(await vfs.read(path), path);
      const color = averageColor(image.data, image.width, image.height, {
        ignoreAlpha: material.transparency === 'opaque',
      });
      const ramp = buildRamp(color);
      const last = ramp.length - 4;
      tones.set(`${part}:${surface.name}`, [ramp[last], ramp[last + 1], ramp[last + 2]]);
    }
  }
  return tones;
}

/** Whether `c` is within `tolerance` of `t` in each channel. */
export function near(c: RGB, t: RGB, tolerance = 6): boolean {
  return (
    Math.abs(c[0] - t[0]) <= tolerance &&
    Math.abs(c[1] - t[1]) <= tolerance &&
    Math.abs(c[2] - t[2]) <= tolerance
  );
}
