import {
  Box3,
  Color,
  type DataArrayTexture,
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
import type { AnimationName } from '../formats/animation.js';
import { frameForTime } from '../formats/animation-time.js';
import { catalogue, PLAYER_PARTS } from '../formats/catalogue.js';
import { positionsToYUp } from '../formats/md3/coords.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Surface } from '../formats/md3/types.js';
import { type Skin, skinShaderFor } from '../formats/skin.js';
import { type VFSFile, VirtualFS } from '../formats/vfs.js';
import { ContentCache } from '../three/content.js';
import { MD3Object, type MD3ObjectOptions, type SurfaceLook } from '../three/md3-object.js';
import { loadPlayer, type MD3Player } from '../three/player.js';
import { createDefaultSketchTexture, createSketchTexture } from '../three/sketch-texture.js';
import { decodeImage } from '../three/textures.js';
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

const renderer = new WebGLRenderer({ canvas, antialias: params.antialias });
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

/** Sketch mode's stroke textures, made once and shared by every part of the model. */
let strokes: DataArrayTexture | undefined;

/** MD3Object's options for the page's settings. */
function objectOptions(p: AppParams): Omit<MD3ObjectOptions, 'look'> {
  const sketch = p.mode === 'sketch';
  if (sketch) strokes ??= createDefaultSketchTexture({ buckets: p.buckets });
  return {
    style: p.mode,
    ramp: {
      tones: p.tones,
      ...(p.thresholds && !sketch ? { thresholds: p.thresholds } : {}),
      shadingFactor: p.shading,
    },
    ...(sketch
      ? {
          sketch: {
            buckets: p.buckets,
            ...(p.thresholds ? { thresholds: p.thresholds } : {}),
            method: p.sketch,
            mapping: p.mapping,
            scale: p.strokeScale,
            blend: p.blend,
            debugBuckets: p.debug === 'buckets',
            strokes,
          },
        }
      : {}),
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
  const time = paused ?? now - started;
  if (contentPlayer) contentPlayer.update(params.time ?? time);
  pose(time, params.frame);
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

/** A player from Quake 3 content: `model=` a .pk3 or a folder, `player=`, `skin=`, ... */
let contentPlayer: MD3Player | undefined;

async function startContent(url: string): Promise<void> {
  const vfs = new VirtualFS();
  if (/\.pk3$/i.test(url)) {
    vfs.addPK3(new Uint8Array(await (await fetchOk(url)).arrayBuffer()), url);
  } else {
    await vfs.addFiles(await folderFiles(url), url);
  }
  const content = new ContentCache(vfs);
  const players = catalogue(vfs).players;
  const which = params.player ?? players[0]?.name;
  if (which === undefined) throw new Error(`${url}: no player models in it`);
  const player = await loadPlayer(content, which, {
    ...objectOptions(params),
    skin: params.skin,
    lod: params.lod,
  });
  for (const [name, part] of [
    ['legs', params.legs],
    ['torso', params.torso],
  ] as const) {
    if (part === undefined) continue;
    try {
      player.play(part as AnimationName, 0);
    } catch {
      console.warn(`md3-toon: ${name}=${part} ignored: ${player.name} has no such animation`);
    }
  }
  contentPlayer = player;
  scene.add(player);
  player.update(params.time ?? 0);
  player.updateMatrixWorld(true);
  frameObject(player);
  for (const d of player.diagnostics) console.info(`md3-toon: ${d.message}`);
  const surfaces = PLAYER_PARTS.reduce((n, p) => n + player.parts[p].models[0].surfaces.length, 0);
  setStatus(
    `${player.name} (${player.skin}): 3 parts, ${surfaces} surfaces, ${player.diagnostics.length} diagnostics`,
    'ready',
  );
}

async function fetchOk(url: string): Promise<Response> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return response;
}

/**
 * A folder URL's files: the URL answers with a JSON array of paths relative to it. Mounted as the
 * game sees them: below the `models/` in the URL when there is one, else as
 * `models/players/FOLDER/`. Each file is fetched only when read.
 */
async function folderFiles(url: string): Promise<VFSFile[]> {
  const list: unknown = await (await fetchOk(url)).json();
  if (!Array.isArray(list) || !list.every((p) => typeof p === 'string')) {
    throw new Error(`${url}: the folder listing is not a JSON array of file names`);
  }
  const base = new URL(url, window.location.href);
  const at = base.pathname.toLowerCase().lastIndexOf('/models/');
  const prefix =
    at >= 0
      ? base.pathname.slice(at + 1)
      : `models/players/${base.pathname.split('/').filter(Boolean).pop() ?? 'player'}/`;
  return (list as string[]).map((path) => ({
    path: prefix + path,
    read: async () => new Uint8Array(await (await fetchOk(new URL(path, base).href)).arrayBuffer()),
  }));
}

/** `strokes=`: the user's own stroke images, decoded like any texture, one layer each. */
async function loadStrokes(urls: string[]): Promise<DataArrayTexture> {
  const images = await Promise.all(
    urls.map(async (url) =>
      decodeImage(new Uint8Array(await (await fetchOk(url)).arrayBuffer()), url),
    ),
  );
  return createSketchTexture(images, 256);
}

async function start(): Promise<void> {
  if (params.render) status.hidden = true;
  setStatus('Loading the sample model…', 'loading');
  try {
    if (params.mode === 'sketch' && params.strokes) strokes = await loadStrokes(params.strokes);
    if (params.model !== undefined && /\.md3$/i.test(params.model)) await startModel(params.model);
    else if (params.model !== undefined) await startContent(params.model);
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
