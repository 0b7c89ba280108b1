import { Box3, PerspectiveCamera, Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import {
  DEFAULT_PITCH,
  DEFAULT_YAW,
  defaultDistance,
  fitDistance,
  viewDirection,
} from '../../src/view/framing.js';
import { defaultSettings } from '../../src/view/settings.js';
import { Stage } from '../../src/view/stage.js';
import { makeModel } from '../utils/md3-fixtures.js';

/** The box's 8 corners in normalised device coordinates of `camera`. */
function projectedCorners(box: Box3, camera: PerspectiveCamera): Vector3[] {
  camera.updateMatrixWorld(true);
  const out: Vector3[] = [];
  for (let i = 0; i < 8; i++) {
    out.push(
      new Vector3(
        i & 1 ? box.max.x : box.min.x,
        i & 2 ? box.max.y : box.min.y,
        i & 4 ? box.max.z : box.min.z,
      ).project(camera),
    );
  }
  return out;
}

/** The largest |x| and |y| of the projected corners. */
function extent(points: Vector3[]): { x: number; y: number } {
  return {
    x: Math.max(...points.map((p) => Math.abs(p.x))),
    y: Math.max(...points.map((p) => Math.abs(p.y))),
  };
}

describe('viewDirection', () => {
  it('is the usual three-quarter view when no angle is given', () => {
    expect(viewDirection().toArray()).toEqual(new Vector3(0.35, 0.15, 1).normalize().toArray());
    expect(DEFAULT_YAW).toBeCloseTo(19.29, 2);
    expect(DEFAULT_PITCH).toBeCloseTo(8.06, 2);
    // The same view from its angles, to rounding.
    const again = viewDirection({ yaw: DEFAULT_YAW, pitch: DEFAULT_PITCH });
    expect(again.distanceTo(viewDirection())).toBeLessThan(1e-12);
  });

  it('puts yaw 0 in front (+Z), 90 at the left (+X), 180 behind; pitch above', () => {
    const near = (v: Vector3, x: number, y: number, z: number) =>
      expect(v.distanceTo(new Vector3(x, y, z))).toBeLessThan(1e-12);
    near(viewDirection({ yaw: 0, pitch: 0 }), 0, 0, 1);
    near(viewDirection({ yaw: 90, pitch: 0 }), 1, 0, 0);
    near(viewDirection({ yaw: 180, pitch: 0 }), 0, 0, -1);
    near(viewDirection({ yaw: -90, pitch: 0 }), -1, 0, 0);
    near(viewDirection({ yaw: 0, pitch: 90 }), 0, 1, 0);
    // One angle alone keeps the other's default.
    expect(viewDirection({ yaw: 0 }).y).toBeCloseTo(Math.sin((DEFAULT_PITCH * Math.PI) / 180));
  });
});

describe('fitDistance', () => {
  const box = new Box3(new Vector3(-10, 0, -4), new Vector3(12, 56, 6));
  for (const [yaw, pitch, margin, aspect] of [
    [0, 0, 0, 1],
    [45, 20, 0.05, 1],
    [200, -30, 0.2, 2],
    [90, 60, 0.1, 0.5],
  ] as const) {
    it(`puts the tightest corner on the margin: yaw ${yaw}, pitch ${pitch}, margin ${margin}, aspect ${aspect}`, () => {
      const direction = viewDirection({ yaw, pitch });
      const d = fitDistance(box, direction, { fov: 40, aspect }, margin);
      const camera = new PerspectiveCamera(40, aspect, 0.1, 1000);
      const center = box.getCenter(new Vector3());
      camera.position.copy(center).addScaledVector(direction, d);
      camera.lookAt(center);
      const e = extent(projectedCorners(box, camera));
      const fill = 1 - 2 * margin;
      expect(Math.max(e.x, e.y)).toBeCloseTo(fill, 9);
      expect(e.x).toBeLessThanOrEqual(fill + 1e-9);
      expect(e.y).toBeLessThanOrEqual(fill + 1e-9);
    });
  }

  it('backs off further for a larger margin', () => {
    const direction = viewDirection({ yaw: 30, pitch: 10 });
    const lens = { fov: 40, aspect: 1 };
    expect(fitDistance(box, direction, lens, 0.2)).toBeGreaterThan(
      fitDistance(box, direction, lens, 0.05),
    );
  });
});

describe('Stage.frame', () => {
  const shown = async (settings: Parameters<typeof defaultSettings>[0] = {}) => {
    const stage = new Stage(defaultSettings(settings));
    await stage.show({ kind: 'model', model: makeModel(2), label: 'box' });
    return stage;
  };

  it('keeps the usual framing when yaw, pitch and margin are not given', async () => {
    const stage = await shown();
    const box = new Box3().setFromObject(stage.shown!.root);
    const center = box.getCenter(new Vector3());
    const expected = center
      .clone()
      .add(new Vector3(0.35, 0.15, 1).normalize().multiplyScalar(defaultDistance(box, 1)));
    expect(stage.camera.position.toArray()).toEqual(expected.toArray());
    expect(stage.target.toArray()).toEqual(center.toArray());
    stage.dispose();
  });

  it('looks from yaw and pitch, and fits the box with a margin', async () => {
    const stage = await shown({ yaw: 180, pitch: 30, margin: 0.1 });
    const box = new Box3().setFromObject(stage.shown!.root);
    const offset = stage.camera.position.clone().sub(stage.target).normalize();
    expect(offset.distanceTo(viewDirection({ yaw: 180, pitch: 30 }))).toBeLessThan(1e-9);
    const e = extent(projectedCorners(box, stage.camera));
    expect(Math.max(e.x, e.y)).toBeCloseTo(0.8, 6);
    stage.dispose();
  });

  it('fits every view of `fit` at one distance, and aim() turns the camera at it', async () => {
    const stage = await shown({ yaw: 0, pitch: 0, margin: 0.05 });
    const views = [0, 90, 180, 270].map((yaw) => ({ yaw, pitch: 0 }));
    stage.reframe(undefined, views);
    const distance = stage.framedDistance;
    const box = new Box3().setFromObject(stage.shown!.root);
    let tightest = 0;
    for (const view of views) {
      stage.aim(view);
      expect(stage.camera.position.distanceTo(stage.target)).toBeCloseTo(distance, 9);
      const e = extent(projectedCorners(box, stage.camera));
      expect(Math.max(e.x, e.y)).toBeLessThanOrEqual(0.9 + 1e-9);
      tightest = Math.max(tightest, e.x, e.y);
    }
    expect(tightest).toBeCloseTo(0.9, 6);
    stage.dispose();
  });
});
