/**
 * A three.js app with its own renderer, scene and camera, as the README's three.js section
 * writes one: `window.app` loads through MD3Loader or ContentLoader and draws one frame.
 */
import { Color, type Object3D, PerspectiveCamera, Scene, WebGLRenderer } from 'three';
import { MD3Loader } from '../../../src/three/md3-loader.js';
import type { MD3Object } from '../../../src/three/md3-object.js';
import { ContentLoader } from '../../../src/view/content-loader.js';

const canvas = document.querySelector<HTMLCanvasElement>('#view')!;
const renderer = new WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(256, 256, false);
const camera = new PerspectiveCamera(40, 1, 1, 1000);

/** Draws `object` alone from in front (Quake's +x, three's +x after the Y-up turn), centred. */
function draw(object: Object3D, radius: number, centreY: number): void {
  const scene = new Scene();
  scene.background = new Color(0, 0, 0);
  scene.add(object);
  camera.position.set(radius * 3, centreY, 0);
  camera.lookAt(0, centreY, 0);
  renderer.render(scene, camera);
}

function radiusOf(model: MD3Object): number {
  return model.model.frames[0]?.radius ?? 30;
}

const app = {
  /** MD3Loader: one model from `url`, textured unless `textures` is false. */
  async md3(url: string, options: { textures?: boolean; skin?: string } = {}) {
    const loader = new MD3Loader().setTextures(options.textures ?? true).setSkin(options.skin);
    const object = await loader.loadAsync(url);
    draw(object, radiusOf(object), 0);
    const looks = object.surfaces.map((s) => s.look?.image ?? null);
    const diagnostics = (object.userData.diagnostics ?? []) as { code: string }[];
    object.dispose();
    return { looks, diagnostics: diagnostics.map((d) => d.code) };
  },
  /** ContentLoader: what `url` names (a player folder, a pk3, pk3#player). */
  async content(url: string) {
    const progress: number[] = [];
    const loaded = await new ContentLoader().loadAsync(url, (e) => progress.push(e.loaded));
    const player = loaded.player;
    if (player) {
      player.update(0);
      player.updateMatrixWorld(true);
    }
    draw(loaded.object, 40, player ? 0 : 0);
    const result = {
      name: loaded.object.name,
      player: player !== undefined,
      progress,
      diagnostics: loaded.diagnostics.map((d) => d.code),
      /** three.js programs in use with it drawn, and once it is disposed. */
      programs: renderer.info.programs?.length ?? -1,
      programsAfterDispose: -1,
    };
    loaded.dispose();
    // three.js frees a program when the last material using it is disposed.
    result.programsAfterDispose = renderer.info.programs?.length ?? -1;
    return result;
  },
};

declare global {
  interface Window {
    app: typeof app;
  }
}
window.app = app;
