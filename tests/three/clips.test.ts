import { readFileSync } from 'node:fs';
import { type AnimationClip, AnimationMixer, type NumberKeyframeTrack } from 'three';
import { afterAll, describe, expect, it } from 'vitest';
import {
  ANIMATION_NAMES,
  frameForTime,
  parseAnimationCfg,
} from '../../src/formats/animation-cfg.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import {
  applyClipLoop,
  clipInfo,
  createAnimationClips,
  playerClips,
} from '../../src/three/clips.js';
import { MD3Object } from '../../src/three/md3-object.js';

const DIR = 'public/models/players/toonbot';
const CFG_TEXT = readFileSync(`${DIR}/animation.cfg`, 'utf8');
const cfg = parseAnimationCfg(CFG_TEXT);
const lower = new MD3Object(parseMD3(readFileSync(`${DIR}/lower.md3`)));
const upper = new MD3Object(parseMD3(readFileSync(`${DIR}/upper.md3`)));

afterAll(() => {
  lower.dispose();
  upper.dispose();
});

function clip(clips: AnimationClip[], name: string): AnimationClip {
  const found = clips.find((c) => c.name === name);
  if (found === undefined) throw new Error(`no clip ${name}`);
  return found;
}

function track(c: AnimationClip): { times: number[]; values: number[] } {
  expect(c.tracks).toHaveLength(1);
  const t = c.tracks[0] as NumberKeyframeTrack;
  expect(t.name).toBe('.frame');
  return { times: [...t.times], values: [...t.values] };
}

/** Plays `c` on a fresh mixer for `seconds` (in steps of `dt`) and returns the object's frame. */
function frameAfter(object: MD3Object, c: AnimationClip, seconds: number, dt = seconds): number {
  const mixer = new AnimationMixer(object);
  applyClipLoop(mixer.clipAction(c)).play();
  mixer.update(0);
  for (let t = 0; t < seconds - 1e-9; t += dt) mixer.update(Math.min(dt, seconds - t));
  const frame = object.frame;
  // Stopping restores the property's value from before the first update.
  mixer.stopAllAction();
  mixer.uncacheRoot(object);
  return frame;
}

describe('createAnimationClips', () => {
  it('gives each part its animations, named as in animation.cfg', () => {
    const of = (prefixes: string[]) =>
      ANIMATION_NAMES.filter((n) => prefixes.some((p) => n.startsWith(p)));
    const lowerClips = createAnimationClips(cfg, 'lower', lower.numFrames);
    const upperClips = createAnimationClips(cfg, 'upper', upper.numFrames);
    expect(lowerClips.map((c) => c.name)).toEqual(of(['BOTH_', 'LEGS_']));
    expect(upperClips.map((c) => c.name)).toEqual(of(['BOTH_', 'TORSO_']));
    expect(lowerClips).toHaveLength(20);
    expect(upperClips).toHaveLength(19);
    expect(createAnimationClips(cfg, 'head', 1)).toEqual([]);
  });

  it('steps LEGS_WALK through frames 1-4 at 8 fps, looping', () => {
    const walk = clip(createAnimationClips(cfg, 'lower', lower.numFrames), 'LEGS_WALK');
    expect(walk.duration).toBeCloseTo(0.5, 6);
    const { times, values } = track(walk);
    expect(times).toEqual([0, 0.125, 0.25, 0.375]);
    expect(values).toEqual([1, 2, 3, 4]);
    expect(clipInfo(walk)?.loop).toBe('repeat');
    expect(clipInfo(walk)?.animation).toBe(cfg.byName.LEGS_WALK);
  });

  it('plays reversed rows backwards (LEGS_BACK, and the derived LEGS_BACKWALK)', () => {
    const clips = createAnimationClips(cfg, 'lower', lower.numFrames);
    for (const name of ['LEGS_BACK', 'LEGS_BACKWALK']) {
      expect(track(clip(clips, name)).values).toEqual([4, 3, 2, 1]);
    }
  });

  it('holds the last frame of loopFrames 0 animations (TORSO_GESTURE as "1 4 0 6")', () => {
    // The sample's wave loops (the page shows it waving); Quake 3's gestures play once.
    const once = parseAnimationCfg(CFG_TEXT.replace(/^1\t4\t4\t6/m, '1\t4\t0\t6'));
    expect(once.byName.TORSO_GESTURE.loopFrames).toBe(0);
    const gesture = clip(createAnimationClips(once, 'upper', upper.numFrames), 'TORSO_GESTURE');
    expect(gesture.duration).toBeCloseTo(4 / 6, 6);
    expect(track(gesture).values).toEqual([1, 2, 3, 4]);
    expect(clipInfo(gesture)?.loop).toBe('once');
    expect(frameAfter(upper, gesture, 2, 0.05)).toBe(4);
  });

  it('splits a partial loop into the first pass and a _loop tail', () => {
    // LEGS_RUN as "7 4 2 12": frames 1 2 3 4, then 3 4 3 4 …
    const text = CFG_TEXT.replace(/^7\t4\t4\t12/m, '7\t4\t2\t12');
    const run = parseAnimationCfg(text).byName.LEGS_RUN;
    expect(run.loopFrames).toBe(2);
    const clips = createAnimationClips(parseAnimationCfg(text), 'lower', lower.numFrames);
    const first = clip(clips, 'LEGS_RUN');
    const tail = clip(clips, 'LEGS_RUN_loop');
    expect(clips.indexOf(tail)).toBe(clips.indexOf(first) + 1);
    expect(track(first).values).toEqual([1, 2, 3, 4]);
    expect(clipInfo(first)).toMatchObject({ loop: 'intro', loopClip: 'LEGS_RUN_loop' });
    expect(track(tail).values).toEqual([3, 4]);
    expect(tail.duration).toBeCloseTo(2 / 12, 6);
    expect(clipInfo(tail)?.loop).toBe('repeat');
    // The tail's frames are the engine's past the first pass.
    for (let k = 4; k < 10; k++) {
      expect(frameForTime(run, k * run.frameLerp + 1).frame).toBe(track(tail).values[k % 2]);
    }
  });

  it('clamps frames to the model', () => {
    const clips = createAnimationClips(cfg, 'lower', 3);
    expect(track(clip(clips, 'LEGS_WALK')).values).toEqual([1, 2, 2, 2]);
    expect(track(clip(clips, 'LEGS_IDLE')).values).toEqual([2, 2]);
  });

  it('gives a 0-frame row frame firstFrame - 1, as the engine', () => {
    const text = CFG_TEXT.replace(/^11\t2\t0\t6/m, '11\t0\t0\t6');
    const turn = clip(createAnimationClips(parseAnimationCfg(text), 'lower', 7), 'LEGS_TURN');
    expect(track(turn).values).toEqual([4]);
    expect(turn.duration).toBeCloseTo(1 / 6, 6);
  });
});

describe('AnimationMixer', () => {
  const clips = createAnimationClips(cfg, 'lower', lower.numFrames);
  const walk = clip(clips, 'LEGS_WALK');

  it('moves MD3Object.frame along the clip', () => {
    expect(frameAfter(lower, walk, 0.125)).toBeCloseTo(2, 5);
    const mixer = new AnimationMixer(lower);
    mixer.clipAction(walk).play();
    mixer.update(0.1875);
    expect(lower.frame).toBeCloseTo(2.5, 5);
    expect(lower.surfaces[0].frame.md3FrameA.value).toBe(2);
    expect(lower.surfaces[0].frame.md3FrameB.value).toBe(3);
    expect(lower.surfaces[0].frame.md3Lerp.value).toBeCloseTo(0.5, 5);
    mixer.stopAllAction();
    expect(lower.frame).toBe(0);
  });

  it('agrees with frameForTime inside the first pass and loops with LoopRepeat', () => {
    const anim = cfg.byName.LEGS_WALK;
    for (const ms of [0, 40, 125, 200, 300, 374]) {
      const { frame, t } = frameForTime(anim, ms);
      expect(frameAfter(lower, walk, ms / 1000, 0.01)).toBeCloseTo(frame + t, 4);
    }
    // One period later the walk is back where it was (the last frame held, then a cut).
    expect(frameAfter(lower, walk, 0.5 + 0.1875, 0.02)).toBeCloseTo(2.5, 4);
    expect(frameAfter(lower, walk, 0.45, 0.05)).toBeCloseTo(4, 5);
  });
});

describe('playerClips', () => {
  it('makes the clips of lower and upper', () => {
    const clips = playerClips(cfg, { lower, upper });
    expect(clips.lower.map((c) => c.name)).toContain('LEGS_WALK');
    expect(clips.upper.map((c) => c.name)).toContain('TORSO_STAND');
    expect(clips.upper.map((c) => c.name)).not.toContain('LEGS_WALK');
    expect(clips.head).toEqual([]);
  });
});
