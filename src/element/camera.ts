/**
 * `<md3-viewer>`'s camera, as model-viewer's: where it orbits (`camera-target`), from where
 * (`camera-orbit`), within which limits (`min-camera-orbit`, `max-camera-orbit`), keys, and
 * auto-rotation that waits `auto-rotate-delay` ms after the last interaction.
 */
import { Spherical, Vector3 } from 'three';
import type { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Stage } from '../view/stage.js';
import {
  AUTO_ROTATE_DELAY,
  type CameraOrbit,
  type CameraTarget,
  type OrbitLimit,
} from './attributes.js';

/** Where the camera is around its target, as model-viewer's `getCameraOrbit()` gives it. */
export interface SphericalPosition {
  /** Azimuth, radians: 0 in front of the model (+Z), growing towards +X. */
  theta: number;
  /** Polar angle from straight above (+Y), radians. */
  phi: number;
  /** Distance to the target, model units. */
  radius: number;
  /** A `camera-orbit` value: `30deg 75deg 120m`. */
  toString(): string;
}

/** A point, as model-viewer's `getCameraTarget()` gives it. */
export interface Vector3D {
  x: number;
  y: number;
  z: number;
  /** A `camera-target` value: `0m 20m 0m`. */
  toString(): string;
}

/** model-viewer's default polar limits: 22.5deg from straight above or below. */
const MIN_PHI = Math.PI / 8;
const MAX_PHI = Math.PI - Math.PI / 8;
/**
 * The default closest the camera comes, as a fraction of the framing distance: the bounding
 * sphere's radius with 10% to spare (the framing distance is 1.6 times the box's diagonal).
 */
const MIN_RADIUS_OF_FRAMING = (0.5 * 1.1) / 1.6;

/** Degrees a key press turns the camera; zoom factor of one press. */
const KEY_TURN = (10 * Math.PI) / 180;
const KEY_ZOOM = 1.15;

/** What the element asked for, read from its attributes each time the view is framed. */
export interface CameraRequest {
  target: CameraTarget;
  orbit: CameraOrbit;
  min: OrbitLimit;
  max: OrbitLimit;
}

export class ElementCamera {
  readonly #stage: Stage;
  readonly #controls: OrbitControls;
  /** Auto-rotation waits this long after the last interaction (ms). */
  autoRotateDelay = AUTO_ROTATE_DELAY;
  /** Whether auto-rotation is asked for (and not held by reduced motion). */
  autoRotate = false;
  /** Auto-rotation speed, degrees a second (the camera goes clockwise seen from above). */
  rotationPerSecond = 12;
  #idleSince = performance.now();
  #lastTick = 0;

  constructor(stage: Stage, controls: OrbitControls) {
    this.#stage = stage;
    this.#controls = controls;
  }

  /** Restarts the auto-rotation delay (an interaction, auto-rotate turned on, connected). */
  interacted(now = performance.now()): void {
    this.#idleSince = now;
  }

  /**
   * Before each controls update: turns the camera about the target for the time since the last
   * tick (at most 100 ms), once the delay is over. Turned here rather than by OrbitControls'
   * autoRotate, whose damping carries the turn on past an interaction.
   */
  tick(now: number): void {
    const dt = this.#lastTick === 0 ? 0 : Math.min(100, Math.max(0, now - this.#lastTick));
    this.#lastTick = now;
    const idle = Math.min(dt, now - this.#idleSince - this.autoRotateDelay);
    if (!this.autoRotate || idle <= 0) return;
    const camera = this.#stage.camera;
    const target = this.#controls.target;
    const s = new Spherical().setFromVector3(new Vector3().subVectors(camera.position, target));
    s.theta -= (this.rotationPerSecond * Math.PI * idle) / 180 / 1000;
    camera.position.setFromSpherical(s).add(target);
    camera.lookAt(target);
  }

  /**
   * Frames the model ({@link Stage.frame}), then moves the target and the camera as asked,
   * within the limits (the orbit too: model-viewer clamps camera-orbit to them).
   */
  reset(request: CameraRequest): void {
    const stage = this.#stage;
    // No limits while framing: the last model's would pull the camera in or out.
    this.limits(
      { theta: undefined, phi: 0, radius: { value: 0, unit: 'units' } },
      {
        theta: undefined,
        phi: Math.PI,
        radius: { value: Number.POSITIVE_INFINITY, unit: 'units' },
      },
    );
    stage.frame();
    const target = stage.target.clone();
    if (request.target.x !== undefined) target.x = request.target.x;
    if (request.target.y !== undefined) target.y = request.target.y;
    if (request.target.z !== undefined) target.z = request.target.z;
    stage.camera.position.add(target.clone().sub(stage.target));
    stage.target.copy(target);
    this.#controls.target.copy(target);
    this.limits(request.min, request.max);
    this.#orbit(request.orbit);
  }

  /** min-camera-orbit and max-camera-orbit onto the controls (auto: model-viewer's defaults). */
  limits(min: OrbitLimit, max: OrbitLimit): void {
    const c = this.#controls;
    const framed = this.#stage.framedDistance;
    const radius = (r: OrbitLimit['radius'], auto: number) =>
      r === undefined ? auto : r.unit === 'percent' ? (framed * r.value) / 100 : r.value;
    c.minAzimuthAngle = min.theta ?? Number.NEGATIVE_INFINITY;
    c.maxAzimuthAngle = max.theta ?? Number.POSITIVE_INFINITY;
    c.minPolarAngle = Math.max(0, min.phi ?? MIN_PHI);
    c.maxPolarAngle = Math.min(Math.PI, max.phi ?? MAX_PHI);
    c.minDistance = radius(min.radius, framed * MIN_RADIUS_OF_FRAMING);
    c.maxDistance = radius(max.radius, framed);
    const camera = this.#stage.camera;
    if (c.maxDistance * 10 > camera.far && Number.isFinite(c.maxDistance)) {
      camera.far = c.maxDistance * 10;
      camera.updateProjectionMatrix();
    }
    c.update();
  }

  /** camera-orbit over the framing: each term given replaces the framing's. */
  #orbit(orbit: CameraOrbit): void {
    if (orbit.azimuth === undefined && orbit.polar === undefined && orbit.radius === undefined) {
      this.#controls.update();
      return;
    }
    const camera = this.#stage.camera;
    const target = this.#stage.target;
    const s = new Spherical().setFromVector3(new Vector3().subVectors(camera.position, target));
    if (orbit.azimuth !== undefined) s.theta = orbit.azimuth;
    if (orbit.polar !== undefined) s.phi = Math.min(Math.PI - 1e-3, Math.max(1e-3, orbit.polar));
    if (orbit.radius) {
      s.radius =
        orbit.radius.unit === 'percent'
          ? (this.#stage.framedDistance * orbit.radius.value) / 100
          : orbit.radius.value;
      camera.near = Math.min(camera.near, s.radius / 100);
      camera.far = Math.max(camera.far, s.radius * 10);
      camera.updateProjectionMatrix();
    }
    camera.position.setFromSpherical(s).add(target);
    camera.lookAt(target);
    this.#controls.update();
  }

  /** Where the camera is now: follows drags and auto-rotation. */
  orbit(): SphericalPosition {
    const offset = this.#stage.camera.position.clone().sub(this.#controls.target);
    const radius = offset.length();
    const theta = Math.atan2(offset.x, offset.z);
    const phi = radius > 0 ? Math.acos(Math.min(1, Math.max(-1, offset.y / radius))) : 0;
    const deg = (r: number) => `${+((r * 180) / Math.PI).toFixed(4)}deg`;
    return {
      theta,
      phi,
      radius,
      toString: () => `${deg(theta)} ${deg(phi)} ${+radius.toFixed(4)}m`,
    };
  }

  /** The point the camera orbits. */
  target(): Vector3D {
    const { x, y, z } = this.#controls.target;
    const m = (v: number) => `${+v.toFixed(4)}m`;
    return { x, y, z, toString: () => `${m(x)} ${m(y)} ${m(z)}` };
  }

  /**
   * A key press when focused: arrows turn, +/- zoom (unless `zoom` is false). Whether it moved
   * the camera; `Home` is the element's (it frames again).
   */
  key(key: string, zoom: boolean): boolean {
    const camera = this.#stage.camera;
    const target = this.#controls.target;
    const s = new Spherical().setFromVector3(new Vector3().subVectors(camera.position, target));
    switch (key) {
      case 'ArrowLeft':
        s.theta -= KEY_TURN;
        break;
      case 'ArrowRight':
        s.theta += KEY_TURN;
        break;
      case 'ArrowUp':
        s.phi = Math.max(0.05, s.phi - KEY_TURN);
        break;
      case 'ArrowDown':
        s.phi = Math.min(Math.PI - 0.05, s.phi + KEY_TURN);
        break;
      case '+':
      case '=':
      case 'PageUp':
        if (!zoom) return false;
        s.radius /= KEY_ZOOM;
        break;
      case '-':
      case 'PageDown':
        if (!zoom) return false;
        s.radius *= KEY_ZOOM;
        break;
      default:
        return false;
    }
    camera.position.setFromSpherical(s).add(target);
    camera.lookAt(target);
    return true;
  }
}
