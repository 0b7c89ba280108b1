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
 * screen), `error` (detail.code and detail.message).
 */
import { Color, Spherical, Vector3, type WebGLRenderer } from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { AnimationName } from '../formats/animation.js';
import type { Catalogue } from '../formats/catalogue.js';
import { MD3ToonError, type MD3ToonErrorCategory, messageOf } from '../formats/error.js';
import type { ContentDiagnostic } from '../three/content.js';
import { renderToBlob, type SnapshotOptions } from '../three/snapshot.js';
import { sourcesToTry } from '../view/first.js';
import {
  type Apply,
  budgetOf,
  SETTINGS,
  type SettingProperties,
  type Settings,
} from '../view/settings.js';
import { type Source, Stage } from '../view/stage.js';
import { loadStrokes } from '../view/strokes.js';
import {
  OBSERVED_ATTRIBUTES,
  parseBackground,
  parseCameraOrbit,
  parseFieldOfView,
  parseLoading,
  parseRotationPerSecond,
  parseSpeed,
  REFLECTED_PROPERTIES,
  SETTING_BY_ATTRIBUTE,
  settingsFromAttributes,
  type ViewProperties,
} from './attributes.js';
import { contentPool, type Lease } from './content-pool.js';
import { type SharedRenderer, type SharedView, sharedRenderer } from './shared-renderer.js';

/** Stable codes of the `error` event. */
export type MD3ViewerErrorCode =
  /** The file could not be fetched: a network error or an error status; or `src` is no URL. */
  | 'LOAD_FAILED'
  /** A file was fetched but does not parse (MD3, pk3, skin, animation.cfg, image). */
  | 'PARSE_ERROR'
  /** The content holds no such player, skin or model. */
  | 'NOT_FOUND'
  /**
   * Over a limit: one of the content's budgets (`max-download` and the others), an MD3 past the
   * format's maxima without `large-models`, an image or archive entry over its size limit.
   */
  | 'TOO_LARGE'
  /** The shared WebGL context was lost; the element draws again when it is restored. */
  | 'CONTEXT_LOST'
  /** The browser gives no WebGL2 context. */
  | 'NO_WEBGL';

export interface MD3ViewerErrorDetail {
  code: MD3ViewerErrorCode;
  /** The library's message, naming the file and what is wrong. */
  message: string;
  /** The `src` being loaded ('' for context errors). */
  src: string;
  /** What was thrown. */
  error: unknown;
}

export interface MD3ViewerProgressDetail {
  /** Fraction of the bytes read, 0..1 (1 once everything is read, before `load`). */
  progress: number;
  src: string;
}

export interface MD3ViewerLoadDetail {
  src: string;
  /** What is shown, e.g. `sergei (default)`. */
  label: string;
  surfaces: number;
  triangles: number;
  /** What the loader noticed (missing textures and the like); the model still shows. */
  diagnostics: readonly ContentDiagnostic[];
}

/** The element's own events, for `addEventListener` types. */
export interface MD3ViewerEventMap {
  progress: CustomEvent<MD3ViewerProgressDetail>;
  load: CustomEvent<MD3ViewerLoadDetail>;
  error: CustomEvent<MD3ViewerErrorDetail>;
  /** The camera moved: by the user (a drag, the wheel, keys) or by auto-rotation. */
  'camera-change': CustomEvent<{ source: 'user-interaction' | 'automatic' }>;
}

/** The `error` event's code for each category of the library's errors. */
const CATEGORY_CODES: Readonly<Record<MD3ToonErrorCategory, MD3ViewerErrorCode>> = Object.freeze({
  parse: 'PARSE_ERROR',
  unsupported: 'PARSE_ERROR',
  limit: 'TOO_LARGE',
  'not-found': 'NOT_FOUND',
  io: 'LOAD_FAILED',
  input: 'LOAD_FAILED',
});

/** The error code for what loading threw: by its category, LOAD_FAILED for anything else. */
export function errorCode(error: unknown): MD3ViewerErrorCode {
  return error instanceof MD3ToonError ? CATEGORY_CODES[error.category] : 'LOAD_FAILED';
}

const STYLE = `
:host { display: inline-block; position: relative; width: 300px; height: 150px;
  overflow: hidden; contain: layout paint; vertical-align: middle; outline-offset: 2px; }
:host([hidden]) { display: none; }
canvas { display: block; width: 100%; height: 100%; touch-action: var(--md3-viewer-touch-action, auto); }
:host([camera-controls]) canvas { touch-action: none; cursor: grab; }
[part~="progress"] { position: absolute; left: 0; right: 0; bottom: 0;
  height: var(--md3-viewer-progress-height, 3px);
  background: var(--md3-viewer-progress-track, rgb(0 0 0 / 0.2)); pointer-events: none; }
[part~="progress-bar"] { height: 100%; width: calc(var(--md3-progress, 0) * 100%);
  background: var(--md3-viewer-progress-color, #4c8dff); }
[part~="error"] { position: absolute; left: 0; right: 0; bottom: 0; margin: 0;
  padding: var(--md3-viewer-error-padding, 0.4em 0.6em);
  font: var(--md3-viewer-error-font, 12px/1.3 system-ui, sans-serif);
  color: var(--md3-viewer-error-color, #fff);
  background: var(--md3-viewer-error-background, rgb(150 24 24 / 0.88));
  overflow-wrap: anywhere; max-height: 100%; overflow: auto; }
[hidden] { display: none !important; }
`;

const BaseElement = (globalThis.HTMLElement ?? class {}) as typeof HTMLElement;

/** One constructed stylesheet for every element's shadow root (made on first use). */
let sheet: CSSStyleSheet | undefined;

/**
 * The element's style in its shadow root as a constructed stylesheet, which a
 * Content-Security-Policy of `style-src 'self'` allows (a `<style>` element it blocks); a
 * `<style>` only where the browser cannot construct stylesheets.
 */
function adoptStyle(shadow: ShadowRoot): void {
  if (typeof CSSStyleSheet === 'function' && 'adoptedStyleSheets' in shadow) {
    try {
      sheet ??= new CSSStyleSheet();
      if (sheet.cssRules.length === 0) sheet.replaceSync(STYLE);
      shadow.adoptedStyleSheets = [sheet];
      return;
    } catch {
      // No constructable stylesheets: the <style> below.
    }
  }
  const style = document.createElement('style');
  style.textContent = STYLE;
  shadow.append(style);
}

/** Degrees a key press turns the camera; zoom factor of one press. */
const KEY_TURN = (10 * Math.PI) / 180;
const KEY_ZOOM = 1.15;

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
  #defaultFov = 45;
  #interacting = false;
  #shared: SharedRenderer | undefined;
  #connected = false;
  #dirty = true;
  #last = 0;
  #size = { width: 0, height: 0 };
  #framesDrawn = 0;
  /** Bumped by each load: a slower earlier load does not land over a later one. */
  #loadToken = 0;
  /** Content asked for and not yet shown: handed back if the element goes first. */
  readonly #leases = new Set<Lease>();
  #loadedSrc: string | undefined;
  #loadingSrc: string | undefined;
  #pendingLoad: MD3ViewerLoadDetail | undefined;
  #rebuildQueued = false;
  /** Bumped by each change of `strokes`: a slower earlier load does not land over a later one. */
  #strokesToken = 0;
  /** The stroke images were freed with the GPU resources: loaded again with the next src. */
  #strokesFreed = false;
  /** The stroke images asked for last (settled, never rejected): a load shows with them. */
  #strokesLoading: Promise<void> = Promise.resolve();
  /** The load or rebuild under way (settled, never rejected). */
  #work: Promise<unknown> = Promise.resolve();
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
    shadow.append(this.canvas, this.#progress, this.#error);
    this.stage = new Stage(this.#settings());
    this.#controls = new OrbitControls(this.stage.camera);
    this.#controls.enableDamping = true;
    this.#defaultFov = this.stage.camera.fov;
    this.#controls.addEventListener('change', () => {
      this.#invalidate();
      // model-viewer's camera-change: who moved it, the user or the auto-rotation.
      const source = this.#interacting ? 'user-interaction' : 'automatic';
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
        if (this.#nearViewport) this.#maybeLoad();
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
    this.#maybeLoad();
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
    this.#stopLoading();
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
    this.#strokesToken++;
    this.#strokesFreed = true;
    this.stage.dispose();
  }

  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (old === value) return;
    switch (name) {
      case 'src':
      case 'loading':
        this.#maybeLoad();
        return;
      case 'animation-speed':
        this.stage.speed = parseSpeed(value, this.#warn);
        break;
      case 'paused':
        this.#applyMotion();
        break;
      case 'auto-rotate':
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
        // OrbitControls turns autoRotateSpeed * 6 degrees a second.
        this.#controls.autoRotateSpeed = parseRotationPerSecond(value, this.#warn) / 6;
        break;
      case 'camera-orbit':
        if (this.stage.shown) {
          this.stage.frame();
          this.#applyOrbit();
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
        this.#changeSkin();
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
        this.#loadStrokes();
        return;
      case 'view':
        break;
      case 'rebuild':
      case 'load':
        this.#queueRebuild();
        return;
      case 'content':
        // Read again under the new budget: what it refused may load now.
        this.#loadedSrc = undefined;
        this.#loadingSrc = undefined;
        this.#maybeLoad();
        return;
    }
    this.#invalidate();
  }

  // ---- properties --------------------------------------------------------------------------

  /** Frames drawn so far (each one a copy to the canvas): off-screen elements draw none. */
  get framesDrawn(): number {
    return this.#framesDrawn;
  }

  /**
   * Settles when the loads and rebuilds asked for so far are done and their result is drawn
   * (an off-screen element draws once for it). Failures are `error` events, not rejections.
   */
  get updateComplete(): Promise<void> {
    return this.#work.then(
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
   * Where the camera is around the model's centre, as model-viewer gives it: `theta` (azimuth)
   * and `phi` (polar) in radians, `radius` in model units; `toString()` writes a `camera-orbit`
   * value. Follows drags and auto-rotation (the `camera-orbit` attribute is what was asked).
   */
  getCameraOrbit(): { theta: number; phi: number; radius: number; toString(): string } {
    const offset = this.stage.camera.position.clone().sub(this.#controls.target);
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
   * Plays an animation (`LEGS_RUN`, `TORSO_ATTACK`, `BOTH_DEATH1`), or resumes if none is given;
   * also lifts a pause that `prefers-reduced-motion` made.
   * @throws RangeError for a name the player has no animation for
   */
  play(name?: string): void {
    if (name !== undefined) {
      const player = this.stage.shown?.player;
      if (player) player.play(name as AnimationName, this.stage.time);
      if (name.startsWith('LEGS_') || name.startsWith('BOTH_'))
        this.setAttribute('legs-animation', name);
      if (name.startsWith('TORSO_') || name.startsWith('BOTH_')) {
        this.setAttribute('torso-animation', name);
      }
    }
    this.#motionHeld = false;
    this.removeAttribute('paused');
    this.#applyMotion();
    this.#invalidate();
  }

  /** Stops the animation (and auto-rotation) where it is: sets `paused`. */
  pause(): void {
    this.setAttribute('paused', '');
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
    const moved = this.#controls.update(dt / 1000);
    return this.#dirty || animating || moved;
  }

  draw(renderer: WebGLRenderer): void {
    renderer.setClearColor(0x000000, 0);
    this.stage.updateHelpers();
    renderer.render(this.stage.scene, this.stage.camera);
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

  /** Starts loading `src` if it changed (and, with loading="lazy", once near the viewport). */
  #maybeLoad(): void {
    if (!this.#connected || !this.#shared) return;
    const src = this.getAttribute('src')?.trim() ?? '';
    if (src === '') {
      if (this.#loadedSrc !== undefined || this.#loadingSrc !== undefined) this.#clear();
      return;
    }
    if (src === this.#loadedSrc || src === this.#loadingSrc) return;
    if (parseLoading(this.getAttribute('loading')) === 'lazy' && !this.#nearViewport) return;
    if (this.#strokesFreed) {
      this.#strokesFreed = false;
      if (this.hasAttribute('strokes')) this.#loadStrokes(false);
    }
    this.#work = this.#load(src);
  }

  /** Forgets the load under way and what was loaded (a later one starts afresh). */
  #stopLoading(): void {
    for (const lease of this.#leases) lease.release();
    this.#leases.clear();
    this.#loadToken++;
    this.#loadedSrc = undefined;
    this.#loadingSrc = undefined;
    this.#pendingLoad = undefined;
  }

  /** No src: nothing shown, nothing loading, the GPU resources freed. */
  #clear(): void {
    this.#stopLoading();
    this.#progress.hidden = true;
    this.#clearError();
    this.#strokesToken++;
    this.#strokesFreed = true;
    this.stage.dispose();
    this.canvas.getContext('2d')?.clearRect(0, 0, this.canvas.width, this.canvas.height);
    this.#applyAlt();
  }

  async #load(src: string): Promise<void> {
    const token = ++this.#loadToken;
    this.#loadingSrc = src;
    // Progress 0 in a microtask: a listener added just after the element went into the page
    // (in the same script) hears that the load began, even one that fails at once (a 404).
    this.#progress.hidden = false;
    queueMicrotask(() => {
      if (token === this.#loadToken) this.#setProgress(0, src);
    });
    let lease: Lease | undefined;
    let owned = false;
    try {
      lease = contentPool.acquire(src, {
        skin: this.#settings().skin,
        budget: budgetOf(this.#settings()),
        onProgress: (fraction) => {
          if (token === this.#loadToken) this.#setProgress(fraction, src);
        },
      });
      this.#leases.add(lease);
      const { source } = await lease.content;
      if (token !== this.#loadToken) return;
      await this.#strokesLoading;
      if (token !== this.#loadToken) return;
      this.stage.params = this.#settings();
      this.#fitAspect();
      // From here the stage holds the content, and hands it back when it shows something else.
      await this.#showFirst({ ...source, release: lease.release }, src);
      owned = true;
      this.#leases.delete(lease);
      if (token !== this.#loadToken) {
        if (!this.#connected) this.stage.dispose();
        return;
      }
      this.#applyOrbit();
      this.#loadedSrc = src;
      this.#loadingSrc = undefined;
      this.#clearError();
      const info = this.stage.info();
      this.#pendingLoad = {
        src,
        label: this.stage.shown?.label ?? src,
        surfaces: info.surfaces,
        triangles: info.triangles,
        diagnostics: this.stage.shown?.diagnostics ?? [],
      };
      if (!this.hasAttribute('alt')) this.#applyAlt();
      this.#invalidate();
    } catch (error) {
      if (token !== this.#loadToken) return;
      this.#loadingSrc = undefined;
      // The previous model (if any) stays; asking for the same src again retries.
      this.#loadedSrc = undefined;
      this.#progress.hidden = true;
      this.#fail(errorCode(error), src, messageOf(error), error);
    } finally {
      if (lease && !owned) {
        lease.release();
        this.#leases.delete(lease);
      }
    }
  }

  #changeSkin(): void {
    const source = this.stage.source;
    const skin = this.#settings().skin;
    if (source?.kind === 'content' && source.player !== undefined) {
      const folder = `models/players/${source.player}/`;
      const byName = /\/(?:[?#].*)?$/.test(this.#loadedSrc ?? '');
      if (!byName || source.content.vfs.has(`${folder}lower_${skin}.skin`)) {
        // An archive (or a listed folder) has every skin it has: rebuild (a missing one is a
        // NOT_FOUND error, and the skin shown stays).
        this.#queueRebuild();
        return;
      }
      // A folder read file by file has only the skin it was read for: read it again.
      this.#loadedSrc = undefined;
      this.#maybeLoad();
    }
  }

  /** One rebuild for all the attributes changed in this task (after any load under way). */
  #queueRebuild(): void {
    if (this.#rebuildQueued) return;
    this.#rebuildQueued = true;
    this.#work = this.#work.then(async () => {
      this.#rebuildQueued = false;
      this.stage.params = this.#settings();
      if (!this.stage.shown) return;
      try {
        await this.stage.rebuild();
        this.#playSettings();
        this.#invalidate();
      } catch (error) {
        this.#fail(errorCode(error), this.#loadedSrc ?? '', messageOf(error), error);
      }
    });
  }

  /**
   * `strokes`: the images loaded (in the work queue, so updateComplete waits for them) and made
   * the stroke texture, then a rebuild; none, or ones that fail, give the generated strokes back.
   */
  #loadStrokes(rebuild = true): void {
    const list = this.#settings().strokes;
    const token = ++this.#strokesToken;
    const loading = (async () => {
      try {
        const texture = list ? await loadStrokes(list) : undefined;
        if (token !== this.#strokesToken) {
          texture?.dispose();
          return;
        }
        if (texture && list) this.stage.setStrokes(texture, list.length);
        else this.stage.clearStrokes();
      } catch (error) {
        if (token !== this.#strokesToken) return;
        this.stage.clearStrokes();
        this.#fail(errorCode(error), this.#loadedSrc ?? '', messageOf(error), error);
      }
    })();
    this.#strokesLoading = loading;
    this.#work = Promise.all([this.#work, loading]);
    if (rebuild) this.#queueRebuild();
  }

  /** legs-animation and torso-animation on the shown player. */
  #playSettings(): void {
    const player = this.stage.shown?.player;
    if (!player) return;
    const settings = this.stage.settings();
    for (const name of [settings.legsAnimation, settings.torsoAnimation]) {
      if (name === undefined) continue;
      try {
        player.play(name as AnimationName, this.stage.time);
      } catch (error) {
        console.warn(`md3-toon: ${name} ignored: ${messageOf(error)}`);
      }
    }
  }

  /**
   * Shows `source`; when `src` names nothing inside its content (no `#path`), the content's
   * first player or model that loads (as the page does: a pack's first player may lack what
   * the others have).
   * @throws the first failure, when nothing loads
   */
  async #showFirst(source: Source, src: string): Promise<void> {
    if (source.kind !== 'content' || src.includes('#')) {
      await this.stage.show(source);
      return;
    }
    let first: unknown;
    for (const candidate of sourcesToTry(source, this.#settings().skin)) {
      try {
        await this.stage.show(candidate);
        return;
      } catch (error) {
        if (!(error instanceof MD3ToonError)) throw error;
        first ??= error;
      }
    }
    throw first;
  }

  #setProgress(fraction: number, src: string): void {
    this.#progress.hidden = false;
    this.#progress.style.setProperty('--md3-progress', String(fraction));
    this.dispatchEvent(new CustomEvent('progress', { detail: { progress: fraction, src } }));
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

  /** camera-orbit over the framing that {@link Stage.frame} chose. */
  #applyOrbit(): void {
    const orbit = parseCameraOrbit(this.getAttribute('camera-orbit'), this.#warn);
    if (orbit.azimuth === undefined && orbit.polar === undefined && orbit.radius === undefined) {
      return;
    }
    const camera = this.stage.camera;
    const target = this.stage.target;
    const s = new Spherical().setFromVector3(new Vector3().subVectors(camera.position, target));
    if (orbit.azimuth !== undefined) s.theta = orbit.azimuth;
    if (orbit.polar !== undefined) s.phi = Math.min(Math.PI - 1e-3, Math.max(1e-3, orbit.polar));
    if (orbit.radius) {
      s.radius =
        orbit.radius.unit === 'percent'
          ? (this.stage.framedDistance * orbit.radius.value) / 100
          : orbit.radius.value;
      camera.near = Math.min(camera.near, s.radius / 100);
      camera.far = Math.max(camera.far, s.radius * 10);
      camera.updateProjectionMatrix();
    }
    camera.position.setFromSpherical(s).add(target);
    camera.lookAt(target);
    this.#controls.update();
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
    this.stage.playing = !this.hasAttribute('paused') && !held;
    this.#controls.autoRotate = this.hasAttribute('auto-rotate') && !held;
  }

  readonly #onMotion = (e: MediaQueryListEvent): void => {
    this.#motionHeld = e.matches;
    this.#applyMotion();
    this.#invalidate();
  };

  /** Keyboard orbit when focused: arrows turn, +/- zoom, Home frames the model again. */
  readonly #onKey = (e: KeyboardEvent): void => {
    if (!this.hasAttribute('camera-controls') || !this.stage.shown) return;
    const camera = this.stage.camera;
    const target = this.#controls.target;
    const offset = new Vector3().subVectors(camera.position, target);
    const s = new Spherical().setFromVector3(offset);
    switch (e.key) {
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
        if (this.hasAttribute('disable-zoom')) return;
        s.radius /= KEY_ZOOM;
        break;
      case '-':
      case 'PageDown':
        if (this.hasAttribute('disable-zoom')) return;
        s.radius *= KEY_ZOOM;
        break;
      case 'Home':
        this.stage.frame();
        this.#applyOrbit();
        this.#invalidate();
        e.preventDefault();
        return;
      default:
        return;
    }
    e.preventDefault();
    camera.position.setFromSpherical(s).add(target);
    camera.lookAt(target);
    this.#interacting = true;
    this.#controls.update();
    this.#interacting = false;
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
