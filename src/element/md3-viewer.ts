/**
 * `<md3-viewer>`: a Quake 3 model, cel-shaded or sketched with outlines, as one HTML element.
 *
 * ```html
 * <script type="module" src="md3-viewer.js"></script>
 * <md3-viewer src="models/players/sergei/" mode="sketch" outline-width="3"></md3-viewer>
 * ```
 *
 * Each element has its own scene ({@link Stage}, the viewer page's) and canvas; one WebGL
 * context draws them all ({@link SharedRenderer}). Every attribute is also a property and
 * applies live. Events: `progress` (detail.progress 0..1), `load` (after the first frame is on
 * screen), `error` (detail.code and detail.message), and model-viewer's `camera-change`,
 * `poster-dismissed`, `play`, `pause`, `finished`. The features live one to a file, as
 * model-viewer's mixins: camera.ts, animation.ts, poster.ts, style.ts, events.ts.
 */
import { Color, type WebGLRenderer } from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { AnimationName } from '../formats/animation.js';
import type { Catalogue } from '../formats/catalogue.js';
import { messageOf } from '../formats/error.js';
import { keepPrograms } from '../three/program-pool.js';
import { renderToBlob, type SnapshotOptions } from '../three/snapshot.js';
import { type Apply, SETTINGS, type SettingProperties, type Settings } from '../view/settings.js';
import { Stage } from '../view/stage.js';
import { ElementAnimation, type PlayOptions } from './animation.js';
import {
  OBSERVED_ATTRIBUTES,
  parseAnimationName,
  parseAutoRotateDelay,
  parseBackground,
  parseCameraOrbit,
  parseCameraTarget,
  parseFieldOfView,
  parseLoading,
  parseOrbitLimit,
  parseReveal,
  parseRotationPerSecond,
  parseSpeed,
  REFLECTED_PROPERTIES,
  SETTING_BY_ATTRIBUTE,
  settingsFromAttributes,
  type ViewProperties,
} from './attributes.js';
import {
  type CameraRequest,
  ElementCamera,
  type SphericalPosition,
  type Vector3D,
} from './camera.js';
import type {
  MD3ViewerErrorCode,
  MD3ViewerErrorDetail,
  MD3ViewerEventMap,
  MD3ViewerLoadDetail,
} from './events.js';
import { ElementLoader, type LoadingHost } from './loading.js';
import { Poster } from './poster.js';
import { type SharedRenderer, type SharedView, sharedRenderer } from './shared-renderer.js';
import { adoptStyle } from './style.js';

export type { PlayOptions } from './animation.js';
export type { SphericalPosition, Vector3D } from './camera.js';
export {
  errorCode,
  type MD3ViewerErrorCode,
  type MD3ViewerErrorDetail,
  type MD3ViewerEventMap,
  type MD3ViewerLoadDetail,
  type MD3ViewerProgressDetail,
} from './events.js';

const BaseElement = (globalThis.HTMLElement ?? class {}) as typeof HTMLElement;

/**
 * Every attribute is a property too (defined below, on the prototype): strings as written,
 * numbers parsed (null when absent), booleans by presence; null removes the attribute. The
 * drawing settings' properties, names and docs come from the settings table
 * (src/view/settings.ts), the element's own from {@link VIEW_ATTRIBUTES}.
 */
export interface MD3ViewerElement extends SettingProperties, ViewProperties {}

// biome-ignore lint/suspicious/noUnsafeDeclarationMerging: the properties are defined on the prototype from the tables, below.
export class MD3ViewerElement extends BaseElement implements SharedView {
  static get observedAttributes(): readonly string[] {
    return OBSERVED_ATTRIBUTES;
  }

  /** The one WebGL renderer every element on the page draws with (made on first use). */
  static get renderer(): WebGLRenderer {
    return sharedRenderer().renderer;
  }

  /** The element's scene, camera and what it shows (for three.js users: add lights, helpers). */
  readonly stage: Stage;
  readonly canvas: HTMLCanvasElement;
  readonly #progress: HTMLElement;
  readonly #error: HTMLElement;
  readonly #controls: OrbitControls;
  readonly #camera: ElementCamera;
  readonly #animation: ElementAnimation;
  readonly #poster: Poster;
  /** dismissPoster() was called before the model was drawn: it goes when it is. */
  #dismissAsked = false;
  #defaultFov = 45;
  #interacting = false;
  #shared: SharedRenderer | undefined;
  #connected = false;
  #dirty = true;
  #last = 0;
  #size = { width: 0, height: 0 };
  #framesDrawn = 0;
  readonly #loader: ElementLoader;
  /** The `load` event due once the model is drawn. */
  #pendingLoad: MD3ViewerLoadDetail | undefined;
  #drawWaiters: (() => void)[] = [];
  #errorDetail: MD3ViewerErrorDetail | undefined;
  #motionHeld = false;
  #motionQuery: MediaQueryList | undefined;
  #resize: ResizeObserver | undefined;
  #near: IntersectionObserver | undefined;
  #nearViewport = false;

  constructor() {
    super();
    const shadow = this.attachShadow({ mode: 'open' });
    adoptStyle(shadow);
    this.canvas = document.createElement('canvas');
    this.canvas.setAttribute('part', 'canvas');
    this.canvas.width = 300;
    this.canvas.height = 150;
    this.#progress = document.createElement('div');
    this.#progress.setAttribute('part', 'progress');
    this.#progress.hidden = true;
    const bar = document.createElement('div');
    bar.setAttribute('part', 'progress-bar');
    this.#progress.append(bar);
    this.#error = document.createElement('p');
    this.#error.setAttribute('part', 'error');
    this.#error.setAttribute('role', 'alert');
    this.#error.hidden = true;
    this.#poster = new Poster(this.canvas, this.#progress);
    shadow.append(this.canvas, this.#poster.container, this.#poster.progressSlot, this.#error);
    this.stage = new Stage(this.#settings());
    this.#animation = new ElementAnimation(this.stage);
    this.#controls = new OrbitControls(this.stage.camera);
    this.#camera = new ElementCamera(this.stage, this.#controls);
    this.#loader = new ElementLoader(this.#loadingHost());
    this.#controls.enableDamping = true;
    this.#defaultFov = this.stage.camera.fov;
    this.#controls.addEventListener('change', () => {
      this.#invalidate();
      // model-viewer's camera-change: who moved it, the user or the auto-rotation.
      const source = this.#interacting ? 'user-interaction' : 'automatic';
      if (this.#interacting) this.#camera.interacted();
      this.dispatchEvent(new CustomEvent('camera-change', { detail: { source } }));
    });
    this.#controls.addEventListener('start', () => {
      this.#interacting = true;
    });
    this.#controls.addEventListener('end', () => {
      this.#interacting = false;
    });
    this.stage.controls = this.#controls;
    this.addEventListener('keydown', this.#onKey);
  }

  // ---- lifecycle ---------------------------------------------------------------------------

  connectedCallback(): void {
    if (this.#connected) return;
    this.#connected = true;
    if (!this.hasAttribute('role')) this.setAttribute('role', 'img');
    this.#applyAlt();
    this.#applyCameraControls();
    this.#motionQuery = window.matchMedia?.('(prefers-reduced-motion: reduce)');
    this.#motionHeld = this.#motionQuery?.matches ?? false;
    this.#motionQuery?.addEventListener('change', this.#onMotion);
    this.#camera.interacted();
    this.#applyMotion();
    this.#resize = new ResizeObserver((entries) => {
      for (const e of entries) {
        this.#size = { width: e.contentRect.width, height: e.contentRect.height };
      }
      this.#invalidate();
    });
    this.#resize.observe(this);
    this.#near = new IntersectionObserver(
      (entries) => {
        this.#nearViewport = entries.some((e) => e.isIntersecting);
        if (this.#nearViewport) this.#loader.maybeLoad();
      },
      { rootMargin: '200px' },
    );
    this.#near.observe(this);
    try {
      this.#shared = sharedRenderer();
      this.#shared.add(this, this);
    } catch (error) {
      this.#fail('NO_WEBGL', '', `md3-viewer: no WebGL2 (${messageOf(error)})`, error);
      return;
    }
    this.#loader.maybeLoad();
  }

  disconnectedCallback(): void {
    // Moving the element (removed and inserted in one task) keeps everything.
    queueMicrotask(() => {
      if (!this.isConnected) this.#teardown();
    });
  }

  /** Frees the GPU resources and stops loading; the element loads again if reconnected. */
  #teardown(): void {
    if (!this.#connected) return;
    this.#connected = false;
    this.#loader.stop();
    this.#pendingLoad = undefined;
    this.#shared?.remove(this, this);
    this.#shared = undefined;
    const waiters = this.#drawWaiters;
    this.#drawWaiters = [];
    for (const w of waiters) w();
    this.#resize?.disconnect();
    this.#near?.disconnect();
    this.#motionQuery?.removeEventListener('change', this.#onMotion);
    if (this.#controls.domElement !== null) {
      this.#controls.disconnect();
      this.#controls.domElement = null;
    }
    this.#loader.freeStrokes();
    this.stage.dispose();
  }

  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (old === value) return;
    switch (name) {
      case 'reveal':
        // Turned to auto over a drawn model: the poster goes now.
        if (
          this.#framesDrawn > 0 &&
          this.stage.shown &&
          parseReveal(value, this.#warn) === 'auto'
        ) {
          this.#hidePoster();
        }
        this.#loader.maybeLoad();
        return;
      case 'src':
      case 'loading':
        this.#loader.maybeLoad();
        return;
      case 'poster':
        this.#poster.setImage(value);
        return;
      case 'animation-name':
        this.stage.params = this.#settings();
        this.#playSettings();
        break;
      case 'auto-rotate-delay':
        this.#camera.autoRotateDelay = parseAutoRotateDelay(value, this.#warn);
        return;
      case 'animation-speed':
        this.stage.speed = parseSpeed(value, this.#warn);
        break;
      case 'paused':
        this.#applyMotion();
        // Not for the markup's own `paused` as the element upgrades.
        if (this.#connected) {
          this.dispatchEvent(new CustomEvent(value === null ? 'play' : 'pause', { detail: null }));
        }
        break;
      case 'auto-rotate':
        this.#camera.interacted();
        this.#applyMotion();
        break;
      case 'camera-controls':
      case 'disable-zoom':
      case 'disable-pan':
        this.#applyCameraControls();
        break;
      case 'field-of-view':
        this.stage.camera.fov = parseFieldOfView(value, this.#warn) ?? this.#defaultFov;
        this.stage.camera.updateProjectionMatrix();
        this.#invalidate();
        break;
      case 'rotation-per-second':
        this.#camera.rotationPerSecond = parseRotationPerSecond(value, this.#warn);
        break;
      case 'camera-orbit':
      case 'camera-target':
        if (this.stage.shown) this.#camera.reset(this.#cameraRequest());
        break;
      case 'min-camera-orbit':
      case 'max-camera-orbit':
        if (this.stage.shown) {
          const { min, max } = this.#cameraRequest();
          this.#camera.limits(min, max);
        }
        break;
      case 'background':
        {
          const color = parseBackground(value, this.#warn);
          this.stage.scene.background = color === undefined ? null : new Color(color);
        }
        break;
      case 'alt':
        this.#applyAlt();
        break;
      default: {
        const key = SETTING_BY_ATTRIBUTE.get(name);
        if (key === undefined) return;
        this.#applySetting(SETTINGS[key].apply);
        return;
      }
    }
    this.#invalidate();
  }

  /** A drawing setting changed: applied as its table entry says. */
  #applySetting(apply: Apply): void {
    switch (apply) {
      case 'skin':
        this.#loader.changeSkin();
        return;
      case 'light':
        this.stage.params = this.#settings();
        this.stage.setLight(this.stage.params.light);
        break;
      case 'animation':
        this.stage.params = this.#settings();
        this.#playSettings();
        break;
      case 'strokes':
        this.#loader.loadStrokes();
        return;
      case 'view':
        break;
      case 'rebuild':
      case 'load':
        this.#loader.queueRebuild();
        return;
      case 'content':
        // Read again under the new budget: what it refused may load now.
        this.#loader.reload();
        return;
    }
    this.#invalidate();
  }

  // ---- properties --------------------------------------------------------------------------

  /**
   * Frames drawn so far (each one on screen: straight there when this element is the only one
   * on screen, else copied to its canvas); off-screen elements draw none.
   */
  get framesDrawn(): number {
    return this.#framesDrawn;
  }

  /**
   * Settles when the loads and rebuilds asked for so far are done and their result is drawn
   * (an off-screen element draws once for it). Failures are `error` events, not rejections.
   */
  get updateComplete(): Promise<void> {
    return this.#loader.work.then(
      () =>
        new Promise<void>((resolve) => {
          if (!this.stage.shown || !this.#shared || this.#shared.contextLost) {
            resolve();
            return;
          }
          this.#drawWaiters.push(resolve);
          this.#invalidate();
        }),
    );
  }

  /** Whether a model is shown. */
  get loaded(): boolean {
    return this.stage.shown !== undefined;
  }

  /** The last error, until the next successful load (or context restore). */
  get error(): MD3ViewerErrorDetail | undefined {
    return this.#errorDetail;
  }

  /**
   * What the loaded content holds (a pk3 or a folder): its players with their skins, its other
   * models, and what the catalogue found wrong (`diagnostics`: a folder missing a part, a skin
   * some parts lack); undefined for a lone `.md3` or before a load. A page builds its picker
   * from it and sets `src` to `pack.pk3#models/players/NAME/` or `#path/to/model.md3`.
   */
  get catalogue(): Catalogue | undefined {
    return this.stage.catalogue();
  }

  /**
   * Where the camera is around its target, as model-viewer gives it: `theta` (azimuth) and
   * `phi` (polar) in radians, `radius` in model units; `toString()` writes a `camera-orbit`
   * value. Follows drags and auto-rotation (the `camera-orbit` attribute is what was asked).
   */
  getCameraOrbit(): SphericalPosition {
    return this.#camera.orbit();
  }

  /** The point the camera orbits (world axes, Y up); `toString()` writes a `camera-target`. */
  getCameraTarget(): Vector3D {
    return this.#camera.target();
  }

  /**
   * Seconds into the animations shown (a player's legs and torso start together); setting it
   * poses them there, playing or paused.
   */
  get currentTime(): number {
    return this.#animation.currentTime;
  }

  set currentTime(seconds: number) {
    this.#animation.currentTime = seconds;
    this.#applyMotion();
    this.#invalidate();
  }

  /** model-viewer's name for `animation-speed`: how fast the clock runs (1: as authored). */
  get timeScale(): number {
    return this.stage.speed;
  }

  set timeScale(scale: number) {
    this.setAttribute('animation-speed', String(scale));
  }

  /** Seconds of the longer of the legs' and torso's animations, one pass; 0 before a load. */
  get duration(): number {
    return this.#animation.duration;
  }

  /** The player's skins that are complete (every part has one), empty for a model. */
  get availableSkins(): string[] {
    const player = this.stage.shown?.player;
    return player ? player.info.skins.filter((s) => s.complete).map((s) => s.name) : [];
  }

  /** The player's animations, as {@link animations} (model-viewer's name). */
  get availableAnimations(): string[] {
    return this.animations;
  }

  /** The player's animations (animation.cfg names), empty for a model. */
  get animations(): string[] {
    const cfg = this.stage.shown?.player?.animationConfig;
    return cfg ? cfg.animations.map((a) => a.name) : [];
  }

  // ---- methods -----------------------------------------------------------------------------

  /**
   * A picture of the view (PNG unless `type` says), drawn again at `width` x `height` (default:
   * the canvas's size in device pixels).
   */
  async toBlob(
    options: SnapshotOptions & { mimeType?: string; qualityArgument?: number } = {},
  ): Promise<Blob> {
    const shared = this.#shared;
    if (!shared || shared.contextLost) throw new Error('md3-viewer: no WebGL context to draw with');
    if (!this.stage.shown) throw new Error('md3-viewer: nothing loaded to take a picture of');
    const background = this.stage.scene.background;
    // model-viewer's names too: mimeType and qualityArgument.
    const { mimeType, qualityArgument, ...rest } = options;
    const type = rest.type ?? mimeType;
    const quality = rest.quality ?? qualityArgument;
    return renderToBlob(shared.renderer, this.stage.scene, this.stage.camera, {
      ...rest,
      ...(type === undefined ? {} : { type }),
      ...(quality === undefined ? {} : { quality }),
      width: options.width ?? this.canvas.width,
      height: options.height ?? this.canvas.height,
      transparent: options.transparent ?? background === null,
    });
  }

  /**
   * The outline's visible lines for the current view and frame as an SVG document (a string):
   * one path per chain of edges, widths and colours as drawn, hidden parts left out; sized in
   * CSS pixels like the element (default), or `width` x `height` device pixels. Asynchronous:
   * the SVG export is a file of its own, fetched on first use.
   */
  async toSVG(options: { width?: number; height?: number } = {}): Promise<string> {
    const shared = this.#shared;
    if (!shared || shared.contextLost) throw new Error('md3-viewer: no WebGL context to draw with');
    if (!this.stage.shown) throw new Error('md3-viewer: nothing loaded to draw the outline of');
    const out = await this.stage.outlineSVG(
      shared.renderer,
      options.width ?? this.canvas.width,
      options.height ?? this.canvas.height,
    );
    return out.svg;
  }

  /**
   * Plays, as model-viewer's `play()`: with `{ repetitions }`, the animations named start
   * again and `finished` comes after that many passes; with a name (`LEGS_RUN`, `TORSO_ATTACK`,
   * `BOTH_DEATH1`), that animation on its part (setting legs-animation or torso-animation);
   * with neither, it resumes. Also lifts a pause that `prefers-reduced-motion` made.
   * @throws RangeError for a name the player has no animation for
   */
  play(what?: string | PlayOptions): void {
    if (typeof what === 'string') {
      const player = this.stage.shown?.player;
      if (player) player.play(what as AnimationName, this.stage.time);
      if (what.startsWith('LEGS_') || what.startsWith('BOTH_'))
        this.setAttribute('legs-animation', what);
      if (what.startsWith('TORSO_') || what.startsWith('BOTH_')) {
        this.setAttribute('torso-animation', what);
      }
    } else if (what !== undefined || this.#animation.finished) {
      this.#playSettings(what);
    }
    this.#motionHeld = false;
    if (this.hasAttribute('paused')) this.removeAttribute('paused');
    else this.dispatchEvent(new CustomEvent('play', { detail: null }));
    this.#applyMotion();
    this.#invalidate();
  }

  /** Stops the animation where it is (auto-rotation goes on): sets `paused`. */
  pause(): void {
    this.setAttribute('paused', '');
  }

  /**
   * Takes the poster down (model-viewer's): at once if the model is drawn, else when it is;
   * with `reveal="manual"` the only way; a `lazy` element loads now.
   */
  dismissPoster(): void {
    if (this.#framesDrawn > 0 && this.stage.shown) this.#hidePoster();
    else {
      this.#dismissAsked = true;
      this.#loader.maybeLoad();
    }
  }

  /** Puts the poster up again, over the model, until dismissPoster(). */
  showPoster(): void {
    this.#poster.show();
  }

  #hidePoster(): void {
    this.#dismissAsked = false;
    if (this.#poster.hide())
      this.dispatchEvent(new CustomEvent('poster-dismissed', { detail: null }));
  }

  override addEventListener<K extends keyof MD3ViewerEventMap>(
    type: K,
    listener: (this: MD3ViewerElement, ev: MD3ViewerEventMap[K]) => unknown,
    options?: boolean | AddEventListenerOptions,
  ): void;
  override addEventListener<K extends keyof HTMLElementEventMap>(
    type: K,
    listener: (this: HTMLElement, ev: HTMLElementEventMap[K]) => unknown,
    options?: boolean | AddEventListenerOptions,
  ): void;
  override addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void;
  override addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void {
    super.addEventListener(type, listener, options);
  }

  // ---- SharedView --------------------------------------------------------------------------

  cssSize(): { width: number; height: number } {
    if (this.#size.width === 0 && this.#size.height === 0 && this.isConnected) {
      this.#size = { width: this.clientWidth, height: this.clientHeight };
    }
    return this.#size;
  }

  hasPicture(): boolean {
    return this.stage.shown !== undefined;
  }

  prepare(now: number, visible: boolean): boolean {
    const dt = this.#last === 0 ? 0 : Math.min(100, Math.max(0, now - this.#last));
    this.#last = now;
    if (!this.stage.shown) return false;
    if (!visible && this.#pendingLoad === undefined && this.#drawWaiters.length === 0) {
      return false;
    }
    const { width, height } = this.cssSize();
    const aspect = width / Math.max(1, height);
    if (Math.abs(this.stage.camera.aspect - aspect) > 1e-6) {
      this.stage.camera.aspect = aspect;
      this.stage.camera.updateProjectionMatrix();
      this.#dirty = true;
    }
    const animating = this.stage.playing && this.stage.speed > 0 && this.#hasAnimation();
    this.stage.update(now);
    if (this.#animation.tick()) {
      this.#applyMotion();
      this.stage.update(now);
      this.dispatchEvent(new CustomEvent('finished', { detail: null }));
    }
    this.#camera.tick(now);
    const moved = this.#controls.update(dt / 1000);
    return this.#dirty || animating || moved;
  }

  draw(renderer: WebGLRenderer): void {
    renderer.setClearColor(0x000000, 0);
    this.stage.updateHelpers();
    renderer.render(this.stage.scene, this.stage.camera);
    this.stage.afterDraw();
    keepPrograms(renderer);
  }

  drawn(): void {
    this.#framesDrawn++;
    this.#dirty = false;
    const waiters = this.#drawWaiters;
    this.#drawWaiters = [];
    for (const w of waiters) w();
    const pending = this.#pendingLoad;
    if (pending) {
      this.#pendingLoad = undefined;
      this.#progress.hidden = true;
      if (this.#dismissAsked || parseReveal(this.getAttribute('reveal'), this.#warn) === 'auto') {
        this.#hidePoster();
      }
      this.dispatchEvent(new CustomEvent('load', { detail: pending }));
    }
  }

  contextLost(): void {
    this.#fail('CONTEXT_LOST', '', 'md3-viewer: the WebGL context was lost', undefined);
  }

  invalidate(): void {
    this.#invalidate();
  }

  contextRestored(): void {
    if (this.#errorDetail?.code === 'CONTEXT_LOST') {
      this.#errorDetail = undefined;
      this.#error.hidden = true;
    }
    this.#dirty = true;
  }

  // ---- loading -----------------------------------------------------------------------------

  /** Warnings already given: each attribute value is warned of once, however often it is read. */
  readonly #warned = new Set<string>();

  readonly #warn = (message: string): void => {
    if (this.#warned.has(message)) return;
    this.#warned.add(message);
    console.warn(message);
  };

  #settings(): Settings {
    return settingsFromAttributes((name) => this.getAttribute(name), this.#warn);
  }

  /** What the loader asks of the element (see {@link LoadingHost}). */
  #loadingHost(): LoadingHost {
    return {
      stage: this.stage,
      ready: () => this.#connected && this.#shared !== undefined,
      deferred: () =>
        parseLoading(this.getAttribute('loading'), this.#warn) === 'lazy' &&
        !this.#nearViewport &&
        !this.#dismissAsked,
      attribute: (name) => this.getAttribute(name),
      settings: () => this.#settings(),
      started: () => {
        this.#progress.hidden = false;
      },
      progress: (fraction, src) => {
        if (fraction === undefined) {
          this.#progress.hidden = true;
          return;
        }
        this.#progress.hidden = false;
        this.#progress.style.setProperty('--md3-progress', String(fraction));
        this.dispatchEvent(new CustomEvent('progress', { detail: { progress: fraction, src } }));
      },
      fail: (code, src, message, error) => this.#fail(code, src, message, error),
      beforeShow: () => this.#fitAspect(),
      shown: (detail) => {
        this.#playSettings();
        this.#camera.reset(this.#cameraRequest());
        this.#clearError();
        this.#pendingLoad = detail;
        if (!this.hasAttribute('alt')) this.#applyAlt();
        this.#invalidate();
      },
      rebuilt: () => this.#playSettings(),
      cleared: () => {
        this.#pendingLoad = undefined;
        this.#progress.hidden = true;
        this.#poster.show();
        this.#clearError();
        this.canvas.getContext('2d')?.clearRect(0, 0, this.canvas.width, this.canvas.height);
        this.#applyAlt();
        // The shared canvas, if shown over this one, goes at the next frame.
        this.#invalidate();
      },
    };
  }

  /**
   * The animations asked for (animation-name over legs-animation and torso-animation), started
   * together from the beginning.
   */
  #playSettings(options?: PlayOptions): void {
    if (!this.stage.shown) return;
    const settings = this.stage.settings();
    const named = parseAnimationName(this.getAttribute('animation-name'), this.#warn);
    this.#animation.restart(
      named.legs ?? settings.legsAnimation,
      named.torso ?? settings.torsoAnimation,
      options,
      this.#warn,
    );
    this.#applyMotion();
    this.#invalidate();
  }

  /** The camera's attributes, read. */
  #cameraRequest(): CameraRequest {
    const get = (name: string) => this.getAttribute(name);
    return {
      target: parseCameraTarget(get('camera-target'), this.#warn),
      orbit: parseCameraOrbit(get('camera-orbit'), this.#warn),
      min: parseOrbitLimit('min-camera-orbit', get('min-camera-orbit'), this.#warn),
      max: parseOrbitLimit('max-camera-orbit', get('max-camera-orbit'), this.#warn),
    };
  }

  #fail(code: MD3ViewerErrorCode, src: string, message: string, error: unknown): void {
    const detail: MD3ViewerErrorDetail = { code, message, src, error };
    this.#errorDetail = detail;
    this.#error.textContent = message;
    this.#error.hidden = false;
    this.dispatchEvent(new CustomEvent('error', { detail }));
  }

  #clearError(): void {
    this.#errorDetail = undefined;
    this.#error.hidden = true;
    this.#error.textContent = '';
  }

  // ---- view --------------------------------------------------------------------------------

  #invalidate(): void {
    this.#dirty = true;
    this.#shared?.invalidate();
  }

  #fitAspect(): void {
    const { width, height } = this.cssSize();
    this.stage.camera.aspect = width > 0 && height > 0 ? width / height : 2;
    this.stage.camera.updateProjectionMatrix();
  }

  #hasAnimation(): boolean {
    const shown = this.stage.shown;
    if (!shown) return false;
    if (shown.player) return shown.player.animationConfig !== undefined;
    return shown.objects.some((o) => o.numFrames > 1);
  }

  #applyAlt(): void {
    const alt = this.getAttribute('alt');
    const label = alt ?? (this.stage.shown ? `3D model: ${this.stage.shown.label}` : '3D model');
    this.setAttribute('aria-label', label);
  }

  #applyCameraControls(): void {
    this.#controls.enableZoom = !this.hasAttribute('disable-zoom');
    this.#controls.enablePan = !this.hasAttribute('disable-pan');
    const on = this.hasAttribute('camera-controls');
    if (on && this.#controls.domElement === null) {
      this.#controls.connect(this.canvas);
      if (!this.hasAttribute('tabindex')) this.setAttribute('tabindex', '0');
    } else if (!on && this.#controls.domElement !== null) {
      this.#controls.disconnect();
      this.#controls.domElement = null;
    }
  }

  /** paused, auto-rotate and prefers-reduced-motion. */
  #applyMotion(): void {
    const held = this.#motionHeld;
    this.stage.playing = !this.hasAttribute('paused') && !held && !this.#animation.finished;
    this.#camera.autoRotate = this.hasAttribute('auto-rotate') && !held;
  }

  readonly #onMotion = (e: MediaQueryListEvent): void => {
    this.#motionHeld = e.matches;
    this.#applyMotion();
    this.#invalidate();
  };

  /** Keyboard orbit when focused: arrows turn, +/- zoom, Home frames the model again. */
  readonly #onKey = (e: KeyboardEvent): void => {
    if (!this.hasAttribute('camera-controls') || !this.stage.shown) return;
    if (e.key === 'Home') {
      this.#camera.reset(this.#cameraRequest());
    } else {
      if (!this.#camera.key(e.key, !this.hasAttribute('disable-zoom'))) return;
      this.#interacting = true;
      this.#controls.update();
      this.#interacting = false;
    }
    e.preventDefault();
    this.#invalidate();
  };
}

// Every attribute as a property: strings as they are, numbers parsed (null when absent),
// booleans by presence. Setting null (or false) removes the attribute.
for (const { property, attribute, kind } of REFLECTED_PROPERTIES) {
  Object.defineProperty(MD3ViewerElement.prototype, property, {
    get(this: HTMLElement) {
      if (kind === 'boolean') return this.hasAttribute(attribute);
      const text = this.getAttribute(attribute);
      return text === null || kind === 'string' ? text : Number(text);
    },
    set(this: HTMLElement, value: unknown) {
      if (kind === 'boolean') this.toggleAttribute(attribute, Boolean(value));
      else if (value === null || value === undefined) this.removeAttribute(attribute);
      else this.setAttribute(attribute, String(value));
    },
    configurable: true,
    enumerable: true,
  });
}

/**
 * Defines `<md3-viewer>` (or `name`); does nothing if that name is defined already, so that two
 * copies of the module on one page do not throw.
 */
export function defineMD3Viewer(name = 'md3-viewer'): void {
  if (typeof customElements === 'undefined' || customElements.get(name)) return;
  // A subclass per extra name: one constructor can be defined under one name only.
  customElements.define(
    name,
    name === 'md3-viewer' ? MD3ViewerElement : class extends MD3ViewerElement {},
  );
}

declare global {
  interface HTMLElementTagNameMap {
    'md3-viewer': MD3ViewerElement;
  }
}
