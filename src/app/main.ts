import {
  Box3,
  Color,
  DirectionalLight,
  HemisphereLight,
  type Material,
  MeshLambertMaterial,
  type Object3D,
  PerspectiveCamera,
  Scene,
  SRGBColorSpace,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { TGALoader } from 'three/examples/jsm/loaders/TGALoader.js';
import { type Skin, skinShaderFor } from '../formats/skin.js';
import { attachAtTag, modelObject } from '../three/player.js';
import { fetchPlayer, type PlayerFiles } from './sample.js';

const SAMPLE = `${import.meta.env.BASE_URL}models/players/toonbot`;
/** Shown for a surface whose texture is missing: clearly not black. */
const FALLBACK_COLOR = 0xff00ff;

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
scene.background = new Color(0x20242c);
const camera = new PerspectiveCamera(40, 1, 1, 1000);
camera.position.set(60, 20, 90);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = true;
scene.add(new HemisphereLight(0xffffff, 0x404050, 1.4));
const sun = new DirectionalLight(0xffffff, 2.2);
sun.position.set(50, 80, 60);
scene.add(sun);

const textures = new TGALoader();

/** Materials from a skin; `pending` settles when every texture has loaded or fallen back. */
function materialFactory(skin: Skin, pending: Promise<void>[]) {
  return (surfaceName: string, shaders: readonly string[]): Material => {
    const path = skinShaderFor(skin, surfaceName) || shaders[0];
    const material = new MeshLambertMaterial({ color: 0xffffff });
    if (!path) {
      material.color.setHex(FALLBACK_COLOR);
      return material;
    }
    const url = `${import.meta.env.BASE_URL}${path.replace(/\\/g, '/')}`;
    pending.push(
      textures.loadAsync(url).then(
        (texture) => {
          texture.colorSpace = SRGBColorSpace;
          material.map = texture;
          material.needsUpdate = true;
        },
        () => {
          material.color.setHex(FALLBACK_COLOR);
        },
      ),
    );
    return material;
  };
}

async function assemble(player: PlayerFiles): Promise<Object3D> {
  const pending: Promise<void>[] = [];
  const lower = modelObject(player.lower, materialFactory(player.skins.lower, pending));
  const upper = modelObject(player.upper, materialFactory(player.skins.upper, pending));
  const head = modelObject(player.head, materialFactory(player.skins.head, pending));
  attachAtTag(upper, player.upper, 'tag_head', head);
  attachAtTag(lower, player.lower, 'tag_torso', upper);
  await Promise.all(pending);
  return lower;
}

function resize(): void {
  const { clientWidth: w, clientHeight: h } = canvas;
  if (
    canvas.width !== Math.round(w * renderer.getPixelRatio()) ||
    canvas.height !== Math.round(h * renderer.getPixelRatio())
  ) {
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
  const box = new Box3().setFromObject(object);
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

async function start(): Promise<void> {
  setStatus('Loading the sample model…', 'loading');
  try {
    const player = await fetchPlayer(SAMPLE);
    const object = await assemble(player);
    scene.add(object);
    object.updateMatrixWorld(true);
    frameObject(object);
    const surfaces = [player.lower, player.upper, player.head].reduce(
      (n, m) => n + m.surfaces.length,
      0,
    );
    setStatus(`toonbot: 3 parts, ${surfaces} surfaces`, 'ready');
  } catch (error) {
    setStatus(error instanceof Error ? error.message : String(error), 'error');
  }
  renderer.setAnimationLoop(() => {
    controls.update();
    render();
  });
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

declare global {
  interface Window {
    md3toon?: { renderer: WebGLRenderer; project: typeof project; render: typeof render };
  }
}
window.md3toon = { renderer, project, render };
window.addEventListener('resize', render);
void start();
