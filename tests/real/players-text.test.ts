import { strFromU8, unzipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import {
  ANIMATION_INDEX,
  ANIMATION_NAMES,
  type AnimationConfig,
  parseAnimationCfg,
} from '../../src/formats/animation-cfg.js';
import { parseSkin, parseSkinFileName, type Skin } from '../../src/formats/skin.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

/** The .skin and animation.cfg files of the pack, by lowercased path. */
function readTextFiles(): Map<string, string> {
  const files = unzipSync(readOpenArenaPk3(), {
    filter: (f) => {
      const name = f.name.toLowerCase();
      return (
        name.endsWith('.skin') ||
        name.endsWith('/animation.cfg') ||
        name.endsWith('/lower.md3') ||
        name.endsWith('/upper.md3')
      );
    },
  });
  const text = new Map<string, string>();
  for (const [name, bytes] of Object.entries(files)) {
    const path = name.toLowerCase();
    if (path.endsWith('.md3')) {
      // The header's numFrames (int32 at byte 76), read here so this test needs no MD3 reader.
      const frames = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getInt32(
        76,
        true,
      );
      md3Frames.set(path, frames);
    } else {
      text.set(path, strFromU8(bytes, true));
    }
  }
  return text;
}

const md3Frames = new Map<string, number>();
const files = readTextFiles();
const byKind = (suffix: string): [string, string][] =>
  [...files].filter(([name]) => name.endsWith(suffix));
const playerOf = (path: string): string => path.split('/')[2];

describe('OpenArena player pack text files', () => {
  const cfgs = byKind('/animation.cfg');
  const skins = byKind('.skin');

  it('has the 12 animation.cfg files and 143 skins', () => {
    expect(cfgs).toHaveLength(12);
    expect(skins).toHaveLength(143);
  });

  it('parses every animation.cfg with sane frames', () => {
    const parsed = new Map<string, AnimationConfig>();
    for (const [path, text] of cfgs) {
      const cfg = parseAnimationCfg(text, path);
      parsed.set(playerOf(path), cfg);
      expect(cfg.animations).toHaveLength(ANIMATION_NAMES.length);
      for (const anim of cfg.animations) {
        expect(anim.firstFrame, `${path} ${anim.name}`).toBeGreaterThanOrEqual(0);
        expect(anim.loopFrames).toBeLessThanOrEqual(anim.numFrames);
        expect(anim.frameLerp).toBeGreaterThanOrEqual(1);
      }
      // After the skip, every BOTH_ and LEGS_ row fits lower.md3 and every BOTH_ and TORSO_ row
      // (Team Arena ones included) fits upper.md3.
      const folder = path.slice(0, -'animation.cfg'.length);
      const lower = md3Frames.get(`${folder}lower.md3`) ?? 0;
      const upper = md3Frames.get(`${folder}upper.md3`) ?? 0;
      expect(lower, path).toBeGreaterThan(0);
      expect(upper, path).toBeGreaterThan(0);
      for (const anim of cfg.animations.slice(0, ANIMATION_INDEX.TORSO_NEGATIVE + 1)) {
        const end = anim.firstFrame + anim.numFrames;
        if (!anim.name.startsWith('TORSO_'))
          expect(end, `${path} ${anim.name}`).toBeLessThanOrEqual(lower);
        if (!anim.name.startsWith('LEGS_'))
          expect(end, `${path} ${anim.name}`).toBeLessThanOrEqual(upper);
      }
      // None of these players has Team Arena rows: all six copy TORSO_GESTURE.
      for (let i = ANIMATION_INDEX.TORSO_GETFLAG; i <= ANIMATION_INDEX.TORSO_NEGATIVE; i++) {
        expect(cfg.animations[i]).toMatchObject({
          firstFrame: cfg.byName.TORSO_GESTURE.firstFrame,
          numFrames: cfg.byName.TORSO_GESTURE.numFrames,
          line: undefined,
        });
      }
    }
    const summary = Object.fromEntries(
      [...parsed].map(([player, cfg]) => [
        player,
        `sex ${cfg.sex}, footsteps ${cfg.footsteps}, skip ${cfg.legsSkip}, ` +
          `LEGS_TURN ${cfg.byName.LEGS_TURN.firstFrame}+${cfg.byName.LEGS_TURN.numFrames}, ` +
          `${cfg.warnings.length} warnings`,
      ]),
    );
    console.log('animation.cfg per player:', summary);

    // Spot checks against the files as written.
    expect(parsed.get('sergei')).toMatchObject({ sex: 'm', legsSkip: 0 });
    expect(parsed.get('sergei')?.byName.LEGS_TURN).toMatchObject({
      firstFrame: 209,
      numFrames: 4,
      fps: 8,
    });
    expect(parsed.get('gargoyle')).toMatchObject({ footsteps: 'flesh', legsSkip: 155 - 95 });
    expect(parsed.get('gargoyle')?.byName.LEGS_TURN.firstFrame).toBe(256 - 60);
    expect(parsed.get('kyonshi')?.sex).toBe('f');
    // merman's LEGS_TURN is "192 0 0 0": taken as the engine takes it, with a warning.
    const merman = parsed.get('merman');
    expect(merman?.byName.LEGS_TURN).toMatchObject({ numFrames: 0, fps: 1, frameLerp: 1000 });
    expect(merman?.warnings.map((w) => w.message)).toEqual([
      expect.stringContaining('LEGS_TURN: frame count 0'),
    ]);
  });

  it('parses every skin, each with at least one surface', () => {
    const parsed = new Map<string, Skin>();
    for (const [path, text] of skins) {
      const skin = parseSkin(text, path);
      parsed.set(path, skin);
      expect(skin.surfaces.size, path).toBeGreaterThan(0);
      const name = parseSkinFileName(path);
      expect(name, path).toBeDefined();
      expect(['lower', 'upper', 'head']).toContain(name?.part);
      for (const entry of skin.entries) {
        expect(entry.surface.includes('tag_'), path).toBe(false);
        expect(entry.surface).toBe(entry.surface.toLowerCase());
      }
    }
    const withWarnings = [...parsed].filter(([, s]) => s.warnings.length > 0).map(([p]) => p);
    console.log(`${parsed.size} skins, ${withWarnings.length} with warnings:`, withWarnings);
    // The two beret skins with an empty "u_vest," line: the engine reads "tag_head" as its shader.
    expect(withWarnings.sort()).toEqual([
      'models/players/beret/upper_cooldude.skin',
      'models/players/beret/upper_macho.skin',
    ]);
    expect(parsed.get('models/players/beret/upper_macho.skin')?.surfaces.get('u_vest')).toBe(
      'tag_head',
    );
  });
});
