/**
 * One WebGL context for every `<md3-viewer>` on a page. Browsers keep about 16 contexts and
 * drop the oldest past that, so the elements do not each make one: this renderer draws each
 * visible element's scene into the bottom-left corner of its own (never attached) canvas, at
 * the element's size, and copies those pixels to the element's 2D canvas, in one
 * requestAnimationFrame loop for them all.
 */
import { WebGLRenderer } from 'three';

/** What the shared renderer asks of each element it draws. */
export interface SharedView {
  /** The element's own canvas: its pixels are copied there (the renderer sizes it). */
  readonly canvas: HTMLCanvasElement;
  /** Size in CSS pixels to draw at, 0 when there is nothing to draw (hidden, not laid out). */
  cssSize(): { width: number; height: number };
  /**
   * Called once a frame for each view: advance animation and controls to `now` (ms) and say
   * whether the picture changed since it was last drawn (or must be drawn even off-screen).
   */
  prepare(now: number, visible: boolean): boolean;
  /** Draws the view's scene; the viewport and scissor are already set to its size. */
  draw(renderer: WebGLRenderer): void;
  /** After its pixels reached its canvas. */
  drawn(): void;
  /** The context was lost (everything GPU-side is gone until restored). */
  contextLost(): void;
  /** The context is back: draw again. */
  contextRestored(): void;
  /** Something outside the view changed its picture (the device pixel ratio): draw again. */
  invalidate(): void;
}

export class SharedRenderer {
  readonly renderer: WebGLRenderer;
  readonly #views = new Set<SharedView>();
  readonly #visible = new WeakMap<SharedView, boolean>();
  readonly #contexts = new WeakMap<HTMLCanvasElement, CanvasRenderingContext2D>();
  readonly #observer: IntersectionObserver | undefined;
  readonly #targets = new Map<Element, SharedView>();
  #raf = 0;
  #lost = false;
  #ratio = 0;

  /** @throws Error when the browser gives no WebGL2 context */
  constructor() {
    const canvas = document.createElement('canvas');
    canvas.width = 1;
    canvas.height = 1;
    this.renderer = new WebGLRenderer({ canvas, antialias: true, alpha: true });
    this.renderer.setScissorTest(true);
    canvas.addEventListener('webglcontextlost', () => {
      this.#lost = true;
      for (const v of this.#views) v.contextLost();
    });
    canvas.addEventListener('webglcontextrestored', () => {
      this.#lost = false;
      // three.js has rebuilt its state (its listener ran first); the canvas keeps its size.
      this.#ratio = 0;
      for (const v of this.#views) v.contextRestored();
      this.#schedule();
    });
    this.#observer =
      typeof IntersectionObserver === 'undefined'
        ? undefined
        : new IntersectionObserver((entries) => {
            for (const e of entries) {
              const view = this.#targets.get(e.target);
              if (view) this.#visible.set(view, e.isIntersecting);
            }
            this.#schedule();
          });
  }

  /** Whether the context is lost now. */
  get contextLost(): boolean {
    return this.#lost;
  }

  /** Starts drawing `view` (for `element`, whose visibility decides whether it is drawn). */
  add(view: SharedView, element: Element): void {
    this.#views.add(view);
    this.#targets.set(element, view);
    this.#visible.set(view, this.#observer === undefined);
    this.#observer?.observe(element);
    this.#schedule();
  }

  /** Stops drawing `view`. */
  remove(view: SharedView, element: Element): void {
    this.#views.delete(view);
    this.#targets.delete(element);
    this.#observer?.unobserve(element);
    if (this.#views.size === 0 && this.#raf !== 0) {
      cancelAnimationFrame(this.#raf);
      this.#raf = 0;
    }
  }

  /** Whether `view` is on screen (as the IntersectionObserver last said). */
  isVisible(view: SharedView): boolean {
    return this.#visible.get(view) ?? false;
  }

  /** Asks for a frame (the loop runs while some view changes, and stops when none does). */
  #schedule(): void {
    if (this.#raf === 0 && this.#views.size > 0) {
      this.#raf = requestAnimationFrame((now) => {
        this.#raf = 0;
        if (this.renderFrame(now)) this.#schedule();
      });
    }
  }

  /** Asks for a frame because a view changed. */
  invalidate(): void {
    this.#schedule();
  }

  /**
   * Draws every view that is visible and changed; returns whether another frame is wanted
   * (something is animating). Called by the loop; benchmarks call it directly.
   */
  renderFrame(now: number): boolean {
    if (this.#lost) return false;
    const ratio = window.devicePixelRatio || 1;
    if (ratio !== this.#ratio) {
      this.#ratio = ratio;
      this.renderer.setPixelRatio(ratio);
      for (const v of this.#views) v.invalidate();
    }
    const gl = this.renderer.domElement;
    let again = false;
    for (const view of this.#views) {
      const visible = this.isVisible(view);
      const { width, height } = view.cssSize();
      if (width <= 0 || height <= 0) continue;
      // A hidden view is drawn only when it must be (its first frame, a snapshot awaited).
      const changed = view.prepare(now, visible);
      if (!changed) continue;
      // Something moves or changed: look again next frame (a view that stops changing, or is
      // off screen, lets the loop stop; invalidate() and visibility changes start it again).
      again = true;
      const w = Math.max(1, Math.round(width * ratio));
      const h = Math.max(1, Math.round(height * ratio));
      if (gl.width < w || gl.height < h) {
        // Grown to the largest view so far (never shrunk: resizing the context is the slow part).
        this.renderer.setSize(
          Math.max(gl.width, w) / ratio + 1,
          Math.max(gl.height, h) / ratio + 1,
          false,
        );
      }
      const canvas = view.canvas;
      if (canvas.width !== w || canvas.height !== h) {
        canvas.width = w;
        canvas.height = h;
      }
      this.renderer.setViewport(0, 0, w / ratio, h / ratio);
      this.renderer.setScissor(0, 0, w / ratio, h / ratio);
      view.draw(this.renderer);
      let context = this.#contexts.get(canvas);
      if (!context) {
        context = canvas.getContext('2d') ?? undefined;
        if (!context) continue;
        context.globalCompositeOperation = 'copy';
        this.#contexts.set(canvas, context);
      }
      // The viewport is the bottom-left corner; canvas rows run top to bottom.
      context.drawImage(gl, 0, gl.height - h, w, h, 0, 0, w, h);
      view.drawn();
    }
    return again;
  }
}

let shared: SharedRenderer | undefined;

/** The page's shared renderer, made on first use. @throws Error when there is no WebGL2 */
export function sharedRenderer(): SharedRenderer {
  shared ??= new SharedRenderer();
  return shared;
}

/** The shared renderer if one was made. */
export function existingSharedRenderer(): SharedRenderer | undefined {
  return shared;
}
