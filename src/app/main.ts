import {
  Box3,
  Color,
  type DataTexture,
  type Object3D,
  PerspectiveCamera,
  Scene,
  SRGBColorSpace,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { TGALoader } from 'three/examples/jsm/loaders/TGALoader.js';
import { frameForTime } from '../formats/animation-time.js';
import { positionsToYUp } from '../formats/md3/coords.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Surface } from '../formats/md3/types.js';
import { type Skin, skinShaderFor } from '../formats/skin.js';
import { MD3Object, type MD3ObjectOptions, type SurfaceLook } from '../three/md3-object.js';
import { averageColor } from '../toon/ramp.js';
import { type AppParams, parseParams } from './params.js';
import { fetchPlayer, type PlayerFiles } from './sample.js';

const SAMPLE = `${import.meta.env.BASE_URL}models/players/toonbot`;
/** The page's settings, from its URL query (see params.ts); invalid ones warn and default. */
const params = parseParams(window.location.search);

const canvas = document.querySelector<HTMLCanvasElement>('#view')!;
const status = document.querySelector<HTMLParagraphElement>('#status')!;

function setStatus(text: string, state: 'loading' | 'ready' | 'error'): void {
  status.textContent = text;
  status.dataset.state = state;
  document.body.dataset.status = state;
}

const renderer = new WebGLRenderer({ canvas, antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new Scene();
scene.background = new Color(params.background);
document.body.style.background = `#${params.background.toString(16).padStart(6, '0')}`;
const camera = new PerspectiveCamera(40, 1, 1, 1000);
camera.position.set(60, 20, 90);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = true;

const textures = new TGALoader();

/** Loads every texture a skin names; a texture that fails to load is left out (fallback colour). */
async function skinLooks(
  skin: Skin,
  surfaces: readonly MD3Surface[],
): Promise<Map<string, SurfaceLook>> {
  const looks = new Map<string, SurfaceLook>();
  await Promise.all(
    surfaces.map(async (surface) => {
      const path = skinShaderFor(skin, surface.name) || surface.shaders[0]?.name;
      if (!path) return;
      try {
        const texture: DataTexture = await textures.loadAsync(
          `${import.meta.env.BASE_URL}${path.replace(/\\/g, '/')}`,
        );
        texture.colorSpace = SRGBColorSpace;
        const { data, width, height } = texture.image;
        // Implicit Quake 3 shaders are opaque: the engine ignores TGA alpha.
        const color = averageColor(data as Uint8Array, width, height, { ignoreAlpha: true });
        looks.set(surface.name, { color, map: texture });
      } catch {
        // Missing texture: MD3Object draws the surface in its fallback colour.
      }
    }),
  );
  return looks;
}

interface Player {
  root: Object3D;
  lower: MD3Object;
  upper: MD3Object;
  head: MD3Object;
}

/** MD3Object's options for the page's settings. */
function objectOptions(p: AppParams): Omit<MD3ObjectOptions, 'look'> {
  return {
    ramp: {
      tones: p.tones,
      ...(p.thresholds ? { thresholds: p.thresholds } : {}),
      shadingFactor: p.shading,
    },
    colorMode: p.color,
    light: { lightDirection: new Vector3(...p.light), lightSpace: p.lightSpace },
    outline: { mode: p.outline, width: p.width, color: p.outlineColor, creaseAngle: p.crease },
    normals: p.normals,
  };
}

async function assemble(files: PlayerFiles, p: AppParams): Promise<Player> {
  const options = objectOptions(p);
  const part = async (model: PlayerFiles['lower'], skin: Skin) => {
    const looks = await skinLooks(skin, model.surfaces);
    return new MD3Object(model, { ...options, look: (s) => looks.get(s.name) });
  };
  const [lower, upper, head] = await Promise.all([
    part(files.lower, files.skins.lower),
    part(files.upper, files.skins.upper),
    part(files.head, files.skins.head),
  ]);
  upper.tags.get('tag_head')?.add(head);
  lower.tags.get('tag_torso')?.add(upper);
  return { root: lower, lower, upper, head };
}

function resize(): void {
  const { clientWidth: w, clientHeight: h } = canvas;
  const ratio = renderer.getPixelRatio();
  if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
}

function render(): void {
  resize();
  renderer.render(scene, camera);
}

function frameObject(object: Object3D): void {
  frameBox(new Box3().setFromObject(object));
}

function frameBox(box: Box3): void {
  const center = box.getCenter(new Vector3());
  const size = box.getSize(new Vector3()).length();
  controls.target.copy(center);
  camera.position
    .copy(center)
    .add(new Vector3(0.35, 0.15, 1).normalize().multiplyScalar(size * 1.6));
  camera.near = size / 100;
  camera.far = size * 10;
  camera.updateProjectionMatrix();
  controls.update();
}

let player: Player | undefined;
let playerCfg: PlayerFiles['animation'] | undefined;
/** Animation time in ms; `pause(ms)` freezes it there (tests and screenshots). */
let paused: number | undefined;
const started = performance.now();

/** Poses the player at animation time `time` (ms), or at the fixed `frame=` of the URL. */
function pose(time: number, frame: number | undefined): void {
  if (!player || !playerCfg) return;
  if (frame !== undefined) {
    player.lower.frame = frame;
    player.upper.frame = frame;
    return;
  }
  const legs = frameForTime(playerCfg.byName.LEGS_WALK, time);
  // The gesture holds its last frame: replay it every two seconds.
  const torso = frameForTime(playerCfg.byName.TORSO_GESTURE, time % 2000);
  player.lower.setFrame(legs.frame, legs.nextFrame, legs.t);
  player.upper.setFrame(torso.frame, torso.nextFrame, torso.t);
}

function animate(now: number): void {
  pose(paused ?? now - started, params.frame);
}

/** A neutral colour for a bare model's surfaces (no skin, so no textures to look for). */
const BARE_COLOR: [number, number, number] = [0.72, 0.75, 0.82];

/** `model=`: one .md3 instead of the sample, through the same parser a user's file goes through. */
async function startModel(url: string): Promise<void> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const model = parseMD3(await response.arrayBuffer());
  const object = new MD3Object(model, { ...objectOptions(params), fallbackColor: BARE_COLOR });
  scene.add(object);
  object.frame = Math.min(params.frame ?? 0, object.numFrames - 1);
  // Frame the camera on the shown frame's stored bounds: the geometry's are frame 0's.
  const { min, max } = model.frames[Math.floor(object.frame)];
  const corners = positionsToYUp(new Float32Array([...min, ...max]));
  frameBox(new Box3().setFromArray(corners));
  setStatus(
    `${model.name || url}: ${model.surfaces.length} surfaces, ${model.frames.length} frames`,
    'ready',
  );
}

async function start(): Promise<void> {
  if (params.render) status.hidden = true;
  setStatus('Loading the sample model…', 'loading');
  try {
    if (params.model !== undefined) await startModel(params.model);
    else await startSample();
  } catch (error) {
    setStatus(error instanceof Error ? error.message : String(error), 'error');
  }
  renderer.setAnimationLoop((now) => {
    animate(now);
    controls.update();
    render();
  });
}

async function startSample(): Promise<void> {
  const files = await fetchPlayer(SAMPLE);
  playerCfg = files.animation;
  player = await assemble(files, params);
  scene.add(player.root);
  // Frame the camera on the first frame of the animation, whatever the time or `frame=`, so
  // that the view is the same on every load.
  pose(0, undefined);
  player.root.updateMatrixWorld(true);
  frameObject(player.root);
  animate(performance.now());
  const surfaces = [files.lower, files.upper, files.head].reduce(
    (n, m) => n + m.surfaces.length,
    0,
  );
  setStatus(`toonbot: 3 parts, ${surfaces} surfaces`, 'ready');
}

/** Where a point of a surface's bounding box lands on screen, in CSS pixels. */
function project(name: string, fx = 0.5, fy = 0.5, fz = 0.5): { x: number; y: number } | undefined {
  const object = scene.getObjectByName(name);
  if (!object) return undefined;
  const box = new Box3().setFromObject(object);
  const p = new Vector3(fx, fy, fz)
    .multiply(box.getSize(new Vector3()))
    .add(box.min)
    .project(camera);
  return { x: ((p.x + 1) / 2) * canvas.clientWidth, y: ((1 - p.y) / 2) * canvas.clientHeight };
}

function pause(ms: number | undefined): void {
  paused = ms;
}

declare global {
  interface Window {
    md3toon?: {
      renderer: WebGLRenderer;
      project: typeof project;
      render: typeof render;
      pause: typeof pause;
      /** The settings the page was built with (after validation). */
      params: AppParams;
    };
  }
}
window.md3toon = { renderer, project, render, pause, params };
window.addEventListener('resize', render);
void start();
