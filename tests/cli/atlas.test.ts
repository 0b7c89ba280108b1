import { describe, expect, it } from 'vitest';
import { buildAtlas, gridColumns, sampleTimes, yawsAround } from '../../src/cli/atlas.js';
import { animationFlags, companions, sheetMode } from '../../src/cli/sheets.js';

describe('sheet layout', () => {
  it('lays N cells in a near-square grid', () => {
    expect([1, 2, 4, 5, 8, 9, 10, 16, 17].map(gridColumns)).toEqual([1, 2, 2, 3, 3, 3, 4, 4, 5]);
  });

  it('spreads yaws evenly from the start, and samples evenly over the animation', () => {
    expect(yawsAround(8, 0)).toEqual([0, 45, 90, 135, 180, 225, 270, 315]);
    expect(yawsAround(3, 30)).toEqual([30, 150, 270]);
    // Every frame of an 11-frame, 50 ms animation; or 4 samples over its 550 ms.
    expect(sampleTimes(11, 11, 50)).toEqual([0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500]);
    expect(sampleTimes(4, 11, 50)).toEqual([0, 137.5, 275, 412.5]);
  });
});

describe('buildAtlas', () => {
  it('gives each cell its rectangle, direction, frame and time: rows the directions', () => {
    const atlas = buildAtlas({
      image: 'run.png',
      cellWidth: 32,
      cellHeight: 48,
      animation: 'LEGS_RUN',
      legs: 'LEGS_RUN',
      torso: 'TORSO_STAND',
      fps: 20,
      frameMs: 50,
      sourceFrames: 10,
      loopFrames: 10,
      frames: 5,
      directions: [0, 90, 180, 270],
      pitch: 10,
    });
    expect([atlas.width, atlas.height]).toEqual([5 * 32, 4 * 48]);
    expect(atlas.duration).toBe(500);
    expect(atlas.frames).toHaveLength(20);
    expect(atlas.frames[7]).toEqual({
      direction: 1,
      frame: 2,
      x: 64,
      y: 48,
      w: 32,
      h: 48,
      time: 200,
    });
    for (const f of atlas.frames) {
      expect(f.x + f.w).toBeLessThanOrEqual(atlas.width);
      expect(f.y + f.h).toBeLessThanOrEqual(atlas.height);
    }
  });
});

describe('sheetMode', () => {
  it('reads each mode with its defaults', () => {
    expect(sheetMode({})).toBeUndefined();
    expect(sheetMode({ turntable: '10' })).toEqual({
      kind: 'turntable',
      views: 10,
      columns: 4,
      yaw: 0,
    });
    expect(sheetMode({ turntable: '6', columns: '6', yaw: '90', pitch: '20' })).toEqual({
      kind: 'turntable',
      views: 6,
      columns: 6,
      yaw: 90,
      pitch: 20,
    });
    expect(sheetMode({ animation: 'TORSO_ATTACK' })).toEqual({
      kind: 'bake',
      animation: 'TORSO_ATTACK',
      directions: 8,
      yaw: 0,
    });
    expect(sheetMode({ directions: '4', frames: '6' })).toEqual({
      kind: 'bake',
      frames: 6,
      directions: 4,
      yaw: 0,
    });
    expect(sheetMode({ icon: true, margin: '0.1' })).toEqual({ kind: 'icon', yaw: 0, margin: 0.1 });
  });

  it('puts LEGS_ and BOTH_ on the legs, TORSO_ on the torso', () => {
    const flags = (animation: string) => animationFlags(sheetMode({ animation }));
    expect(flags('LEGS_RUN')).toEqual({ 'legs-animation': 'LEGS_RUN' });
    expect(flags('BOTH_DEATH1')).toEqual({ 'legs-animation': 'BOTH_DEATH1' });
    expect(flags('TORSO_GESTURE')).toEqual({ 'torso-animation': 'TORSO_GESTURE' });
    expect(animationFlags(sheetMode({ turntable: '4' }))).toEqual({});
  });

  it('names the files beside the sheet', () => {
    expect(companions('a/b.png', sheetMode({ turntable: '4' }))).toEqual(['a/b.gif']);
    expect(companions('a/b.PNG', sheetMode({ animation: 'LEGS_RUN' }))).toEqual(['a/b.json']);
    expect(companions('a/b.png', sheetMode({ icon: true }))).toEqual([]);
  });
});
