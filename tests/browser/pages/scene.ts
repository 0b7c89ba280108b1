/**
 * A three.js app with its own renderer, scene and DirectionalLight, showing an OpenArena player
 * through the library API; scene.spec.ts drives it through `window.sceneTest`.
 */
import {
  ACESFilmicToneMapping,
  BasicShadowMap,
  Color,
  DirectionalLight,
  DoubleSide,
  Fog,
  Mesh,
  MeshBasicMaterial,
  NoToneMapping,
  OrthographicCamera,
  PerspectiveCamera,
  PlaneGeometry,
  Scene,
  ShadowMaterial,
  WebGLRenderer,
} from 'three';
import { VirtualFS } from '../../../src/formats/vfs.js';
import { ContentCache } from '../../../src/three/content.js';
import type { MD3StyleOptions } from '../../../src/three/md3-object.js';
import { loadPlayer, type MD3Player, type PlayerOptions } from '../../../src/three/player.js';
import type { SceneOptions } from '../../../src/three/scene-link.js';

const SIZE = 256;

const renderer = new WebGLRenderer({ antialias: false });
renderer.setPixelRatio(1);
renderer.setSize(SIZE, SIZE);
renderer.shadowMap.enabled = true;
renderer.shadowMap.type = BasicShadowMap;
document.body.append(renderer.domElement);

const scene = new Scene();
scene.background = new Color(0, 0, 0);
const light = new DirectionalLight(0xffffff, 1);
scene.add(light, light.target);
const camera = new PerspectiveCamera(40, 1, 1, 1000);
// The floor the shadow falls on: white where shadowed, see-through (the black background) lit.
const floor = new Mesh(
  new PlaneGeometry(400, 400),
  new ShadowMaterial({ color: 0xffffff, opacity: 1, side: DoubleSide }),
);
floor.rotation.x = -Math.PI / 2;
floor.position.y = -26;
floor.receiveShadow = true;
floor.visible = false;
scene.add(floor);

let content: ContentCache | undefined;
let player: MD3Player | undefined;
// A board that casts a shadow but is not drawn (colour and depth writes off).
const board = new Mesh(
  new PlaneGeometry(60, 120),
  new MeshBasicMaterial({ colorWrite: false, depthWrite: false, side: DoubleSide }),
);
board.castShadow = true;
board.visible = false;
scene.add(board);

let remembered: unknown[] = [];

/** The canvas as RGBA bytes, top row first, base64 (read right after drawing). */
function pixels(draw: () => void): string {
  draw();
  const gl = renderer.getContext();
  const data = new Uint8Array(SIZE * SIZE * 4);
  gl.readPixels(0, 0, SIZE, SIZE, gl.RGBA, gl.UNSIGNED_BYTE, data);
  const flipped = new Uint8Array(data.length);
  const row = SIZE * 4;
  for (let y = 0; y < SIZE; y++)
    flipped.set(data.subarray(y * row, (y + 1) * row), (SIZE - 1 - y) * row);
  let s = '';
  for (let i = 0; i < flipped.length; i += 0x8000) {
    s += String.fromCharCode(...flipped.subarray(i, i + 0x8000));
  }
  return btoa(s);
}

/** Front view of the player at distance `distance` (it faces +Z). */
function front(distance: number): void {
  camera.position.set(0, 0, distance);
  camera.lookAt(0, 0, 0);
  camera.updateMatrixWorld();
}

const api = {
  /** Loads the player (ms taken): `scene`, `style` and `more` as its options. */
  async load(
    name: string,
    options: SceneOptions,
    style: 'cel' | 'sketch' = 'cel',
    more: PlayerOptions = {},
  ): Promise<number> {
    const t0 = performance.now();
    if (!content) {
      const bytes = new Uint8Array(await (await fetch('/content/pak2-players.pk3')).arrayBuffer());
      const vfs = new VirtualFS();
      vfs.addPK3(bytes, 'pak2-players.pk3');
      content = new ContentCache(vfs);
    }
    if (player) {
      player.removeFromParent();
      player.dispose();
    }
    player = await loadPlayer(content, name, {
      scene: options,
      style,
      outline: { mode: 'none' },
      sketch: { method: 'gpu' },
      ...more,
    });
    scene.add(player);
    player.setFrame(0);
    return performance.now() - t0;
  },
  /** Both timelines at one frame of their files. */
  setFrame(frame: number): void {
    player!.setFrame(frame);
  },
  /** The light's position (its target stays at the origin). */
  light(x: number, y: number, z: number, color = 0xffffff, intensity = 1): void {
    light.position.set(x, y, z);
    light.color.set(color);
    light.intensity = intensity;
  },
  /** The renderer's tone mapping: ACES filmic at `exposure`, or none. */
  toneMapping(exposure: number | null): void {
    renderer.toneMapping = exposure === null ? NoToneMapping : ACESFilmicToneMapping;
    renderer.toneMappingExposure = exposure ?? 1;
  },
  fog(near: number, far: number, color: number | null): void {
    scene.fog = color === null ? null : new Fog(color, near, far);
  },
  /** The player drawn from the front at `distance`. */
  front(distance: number): string {
    return pixels(() => {
      front(distance);
      renderer.render(scene, camera);
    });
  },
  /**
   * From the light's view (an orthographic camera along the light, `half` units each side):
   * `silhouette` draws the player alone; `shadow` the floor alone, with the player casting.
   */
  fromLight(what: 'silhouette' | 'shadow', half: number): string {
    const view = new OrthographicCamera(-half, half, half, -half, 1, 1000);
    view.position.copy(light.position);
    view.lookAt(light.target.position);
    view.updateMatrixWorld();
    light.castShadow = what === 'shadow';
    const shadow = light.shadow;
    Object.assign(shadow.camera, { left: -half, right: half, top: half, bottom: -half });
    shadow.camera.near = 1;
    shadow.camera.far = 1000;
    shadow.camera.updateProjectionMatrix();
    shadow.mapSize.set(1024, 1024);
    shadow.bias = -0.002;
    floor.visible = what === 'shadow';
    const p = player!;
    // The player casts, but is not drawn into the picture: colour and depth writes off.
    const meshes: Mesh[] = [];
    p.traverse((o) => {
      if (o instanceof Mesh) meshes.push(o);
    });
    const materials = (m: Mesh) =>
      (Array.isArray(m.material) ? m.material : [m.material]) as {
        colorWrite: boolean;
        depthWrite: boolean;
      }[];
    for (const m of meshes) {
      m.castShadow = what === 'shadow';
      for (const material of materials(m)) {
        material.colorWrite = what === 'silhouette';
        material.depthWrite = what === 'silhouette';
      }
    }
    try {
      return pixels(() => renderer.render(scene, view));
    } finally {
      for (const m of meshes) {
        for (const material of materials(m)) {
          material.colorWrite = true;
          material.depthWrite = true;
        }
      }
      floor.visible = false;
      light.castShadow = false;
    }
  },
  /**
   * The light straight ahead of the player (+Z) casting shadows, and with `covered` a board
   * between them hiding the light from the player's right half (the viewer's left, x < 0).
   */
  frontShadow(covered: boolean): void {
    light.position.set(0, 0, 100);
    light.castShadow = true;
    Object.assign(light.shadow.camera, { left: -50, right: 50, top: 50, bottom: -50 });
    light.shadow.camera.near = 1;
    light.shadow.camera.far = 300;
    light.shadow.camera.updateProjectionMatrix();
    light.shadow.mapSize.set(512, 512);
    board.position.set(-30, 0, 50);
    board.visible = covered;
  },
  /** No shadows from the light, no board. */
  lightOff(): void {
    light.castShadow = false;
    board.visible = false;
  },
  /** Without the depth material that runs the frame fetch: three.js's default shadow. */
  plainShadows(): void {
    player!.traverse((o) => {
      if (o instanceof Mesh) o.customDepthMaterial = undefined;
    });
  },
  /**
   * Milliseconds to show the player in sketch style and draw it once: by reloading it, or by
   * switching the style in place.
   */
  async timeSketch(how: 'reload' | 'switch'): Promise<number> {
    const t0 = performance.now();
    if (how === 'reload') await api.load(player!.info.name, {}, 'sketch');
    else player!.setStyle('sketch');
    front(130);
    renderer.render(scene, camera);
    renderer.getContext().finish();
    return performance.now() - t0;
  },
  /** Switches the style in place (ms taken). */
  setStyle(style: 'cel' | 'sketch', options: MD3StyleOptions = {}): number {
    const t0 = performance.now();
    player!.setStyle(style, options);
    return performance.now() - t0;
  },
  /** What a reload would replace: the player, a surface's mesh, geometry and frame texture. */
  loaded(): unknown[] {
    const surface = player!.lower.surfaces[0];
    return [player, surface, surface.cel, surface.cel.geometry, surface.frame.md3Frames.value];
  },
  remember(): void {
    remembered = api.loaded();
  },
  /** Whether what {@link remember} saw is still what is shown. */
  same(): boolean {
    const now = api.loaded();
    return now.length === remembered.length && now.every((o, i) => o === remembered[i]);
  },
  /** The material names of the player's first surface (which style it is drawn in). */
  material(): string {
    return player!.lower.surfaces[0].cel.material.name;
  },
};

const w = window as unknown as { sceneTest: typeof api; sceneReady: boolean };
w.sceneTest = api;
w.sceneReady = true;
