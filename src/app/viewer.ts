/**
 * The page's view: a {@link Stage} drawn by its own renderer on the page's canvas, with orbit
 * controls, the page background following the settings, and PNG snapshots.
 */
import { AxesHelper, Box3, BoxHelper, Color, type Object3D, Vector3, WebGLRenderer } from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { OutlineSVG } from '../three/outline-svg.js';
import { keepPrograms } from '../three/program-pool.js';
import { renderToBlob } from '../three/snapshot.js';
import type { Settings } from '../view/settings.js';
import { Stage } from '../view/stage.js';

export type { Source } from '../view/stage.js';

export class Viewer extends Stage {
  readonly renderer: WebGLRenderer;
  override controls: OrbitControls;
  autoRotate = false;
  /** ms per frame, smoothed. */
  frameMs = 0;

  constructor(canvas: HTMLCanvasElement, params: Settings) {
    super(params);
    // An alpha channel only when asked for: a context's alpha is fixed when it is made.
    this.renderer = new WebGLRenderer({
      canvas,
      antialias: params.antialias,
      alpha: params.background === 'transparent',
    });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = true;
    this.applyView();
  }

  /** Settings that need no rebuild: background, field of view. */
  applyView(): void {
    if (this.camera.fov !== this.params.fieldOfView) {
      this.camera.fov = this.params.fieldOfView;
      this.camera.updateProjectionMatrix();
    }
    const bg = this.params.background;
    // Transparent: nothing drawn behind the model, the page's own background gone too, so that
    // a screenshot without a page background (md3-toon render --transparent) keeps alpha 0.
    const background = new Color(bg === 'transparent' ? 0xffffff : bg);
    this.scene.background = bg === 'transparent' ? null : background;
    this.renderer.setClearColor(0x000000, bg === 'transparent' ? 0 : 1);
    document.body.style.background =
      bg === 'transparent' ? 'transparent' : `#${bg.toString(16).padStart(6, '0')}`;
    document.documentElement.style.background = bg === 'transparent' ? 'transparent' : '';
    // Text over the view stays readable on a light background.
    const { r, g, b } = background;
    document.body.dataset.theme = 0.2126 * r + 0.7152 * g + 0.0722 * b > 0.35 ? 'light' : 'dark';
  }

  resize(): void {
    const canvas = this.renderer.domElement;
    const { clientWidth: w, clientHeight: h } = canvas;
    const ratio = this.renderer.getPixelRatio();
    if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
      this.renderer.setSize(w, h, false);
      this.camera.aspect = w / Math.max(1, h);
      this.camera.updateProjectionMatrix();
    }
  }

  render(): void {
    this.resize();
    this.updateHelpers();
    const t0 = performance.now();
    this.renderer.render(this.scene, this.camera);
    this.afterDraw();
    keepPrograms(this.renderer);
    const ms = performance.now() - t0;
    this.frameMs = this.frameMs === 0 ? ms : this.frameMs * 0.9 + ms * 0.1;
  }

  /** The tags' axes and the bounding box, as `debug` asks. */
  protected override debugHelpers(root: Object3D): Object3D[] {
    const helpers: Object3D[] = [];
    if (this.debug.tags) {
      const size = new Box3().setFromObject(root).getSize(new Vector3()).length() / 12;
      const tags: Object3D[] = [];
      root.traverse((o) => {
        if (o.name.startsWith('tag_')) tags.push(o);
      });
      for (const tag of tags) {
        const axes = new AxesHelper(size);
        tag.add(axes);
        helpers.push(axes);
      }
    }
    if (this.debug.bounds) {
      const bounds = new BoxHelper(root, 0xffff00);
      this.scene.add(bounds);
      helpers.push(bounds);
    }
    return helpers;
  }

  override frame(box?: Box3): void {
    this.resize();
    super.frame(box);
  }

  /**
   * The view as a PNG of `width` x `height` pixels (default the canvas's), drawn again at that
   * size into an offscreen target, with a transparent background when asked.
   */
  snapshot(width?: number, height?: number, transparent = false): Promise<Blob> {
    const canvas = this.renderer.domElement;
    return renderToBlob(this.renderer, this.scene, this.camera, {
      width: width ?? canvas.width,
      height: height ?? canvas.height,
      transparent,
    });
  }

  /** The visible outline of the view as SVG, at the canvas's size (or `width` x `height`). */
  svg(width?: number, height?: number): Promise<OutlineSVG> {
    const canvas = this.renderer.domElement;
    return this.outlineSVG(this.renderer, width ?? canvas.width, height ?? canvas.height);
  }
}
