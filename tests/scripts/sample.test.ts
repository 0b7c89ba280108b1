import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { makeSample, SAMPLE_DIR } from '../../scripts/sample/toonbot.js';
import { parseAnimationCfg } from '../../src/formats/animation-cfg.js';
import { diagnoseMD3 } from '../../src/formats/md3/diagnostics.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { parseSkin, skinShaderFor } from '../../src/formats/skin.js';

const publicDir = join(import.meta.dirname, '..', '..', 'public');

describe('the bundled sample model', () => {
  const files = makeSample();

  it('is what the script generates, byte for byte, and nothing else', () => {
    for (const [path, contents] of files) {
      const onDisk = readFileSync(join(publicDir, path));
      const expected = typeof contents === 'string' ? Buffer.from(contents) : Buffer.from(contents);
      expect(onDisk.equals(expected), `${path} differs: run npm run sample`).toBe(true);
    }
    const committed = readdirSync(join(publicDir, SAMPLE_DIR)).map((f) => `${SAMPLE_DIR}/${f}`);
    expect(committed.sort()).toEqual([...files.keys()].sort());
  });

  it('generates identical bytes twice', () => {
    const again = makeSample();
    for (const [path, contents] of files) expect(again.get(path)).toEqual(contents);
  });

  it('is a clean three-part player with tags, animation frames and textured surfaces', () => {
    const md3 = (part: string) => parseMD3(files.get(`${SAMPLE_DIR}/${part}.md3`) as Uint8Array);
    const lower = md3('lower');
    const upper = md3('upper');
    const head = md3('head');
    for (const m of [lower, upper, head]) {
      expect(diagnoseMD3(m)).toEqual([]);
      expect(m.surfaces.length).toBeGreaterThanOrEqual(2);
    }
    expect(lower.tags.names).toContain('tag_torso');
    expect(upper.tags.names).toEqual(
      expect.arrayContaining(['tag_head', 'tag_torso', 'tag_weapon']),
    );
    expect(lower.frames.length).toBeGreaterThan(4);
    expect(upper.frames.length).toBeGreaterThan(4);
    // Frames differ: the walk moves the legs.
    const legs = lower.surfaces[0];
    const n = legs.numVerts * 3;
    expect(legs.positions.subarray(n, 2 * n)).not.toEqual(legs.positions.subarray(0, n));

    const cfg = parseAnimationCfg(
      files.get(`${SAMPLE_DIR}/animation.cfg`) as string,
      'animation.cfg',
    );
    expect(cfg.byName.LEGS_WALK.firstFrame).toBe(1);
    // Every animation's frames exist in the part that plays it.
    // FLAG_ animations belong to the CTF flag model, not the player.
    for (const a of cfg.animations.filter((x) => !x.name.startsWith('FLAG'))) {
      const frames = a.name.startsWith('LEGS')
        ? lower.frames.length
        : a.name.startsWith('TORSO')
          ? upper.frames.length
          : Math.min(lower.frames.length, upper.frames.length);
      expect(a.firstFrame + a.numFrames, a.name).toBeLessThanOrEqual(frames);
    }

    for (const [part, model] of [
      ['lower', lower],
      ['upper', upper],
      ['head', head],
    ] as const) {
      const skin = parseSkin(files.get(`${SAMPLE_DIR}/${part}_default.skin`) as string);
      for (const s of model.surfaces) {
        const texture = skinShaderFor(skin, s.name);
        expect(texture, `${part} ${s.name}`).toBeTruthy();
        expect(files.has(texture as string), texture).toBe(true);
      }
    }
  });
});
