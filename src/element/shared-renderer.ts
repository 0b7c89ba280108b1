/**
 * One WebGL context for every `<md3-viewer>` on a page. Browsers keep about 16 contexts and
 * drop the oldest past that, so the elements do not each make one: one requestAnimationFrame
 * loop draws them all, each into the top-left corner of this renderer's canvas at the
 * element's size. As model-viewer does, with one element on screen that canvas is shown in the
 * element, over the element's own canvas, and the picture goes straight to the screen; with
 * several, the canvas is taken out of the page and each picture is copied into its element's
 * own 2D canvas once drawn. A view whose picture did not change is not drawn again: what is on
 * screen stays.
 *
 * CONTRIBUTOR NOTES
 * - The direct view is chosen each frame: the one view on screen with something to show, or
 *   none. A view that stops being it is drawn and copied that frame, so that its own canvas
 *   holds its picture from then on (nothing blank when a second view appears or the first
 *   scrolls away); one that becomes it is drawn that frame. Both happen in one animation frame,
 *   before the page is painted: no frame shows the change half made.
 * - Every view draws into the one drawing buffer, so the direct view is drawn last, and again
 *   in any frame where another view was drawn (an off-screen one that must: its first frame, a
 *   snapshot awaited).
 * - The views to copy are drawn side by side (rows of tiles, {@link ATLAS_WIDTH} wide), all
 *   of them before the first copy: a copy waits for the GPU to finish what it copies, and a copy
 *   after each view's draw made the page and the GPU process take turns (24 views: 1.19x the
 *   per-view time of independent contexts; drawn first, 1.01x, bench/element.ts).
 * - The copy is a `drawImage` of the WebGL canvas: Chromium takes a snapshot of the (resolved,
 *   multisampled) drawing buffer. bench/element.ts splits a drawn view's time: on SwiftShader
 *   (2 cores, 160 x 120 views, Dec 2026) about 18-20 ms drawing, 1.9-2.6 ms copying (waited for
 *   with a 1-pixel read), 0.1-0.2 ms the rest (animation, controls, sizing).
 */
import { WebGLRenderer } from 'three';

/** How wide the rows of copied views may grow, device pixels (a wider view has a row of its own). */
const ATLAS_WIDTH = 2048;

/** What the shared renderer asks of each element it draws. */
export interface SharedView {
  /**
   * The element's own canvas (the renderer sizes it): its picture is copied there while
   * several views are on screen; with this one alone, the renderer's canvas goes over it.
   */
  readonly canvas: HTMLCanvasElement;
  /** Size in CSS pixels to draw at, 0 when there is nothing to draw (hidden, not laid out). */
  cssSize(): { width: number; height: number };
  /** Whether there is anything to draw (a model loaded): only such a view is drawn direct. */
  hasPicture(): boolean;
  /**
   * Called once a frame for each view: advance animation and controls to `now` (ms) and say
   * whether the picture changed since it was last drawn (or must be drawn even off-screen).
   */
  prepare(now: number, visible: boolean): boolean;
  /** Draws the view's scene; the viewport and scissor are already set to its size. */
  draw(renderer: WebGLRenderer): void;
  /** After its picture reached the screen (direct) or its canvas (copied). */
  drawn(): void;
  /** The context was lost (everything GPU-side is gone until restored). */
  contextLost(): void;
  /** The context is back: draw again. */
  contextRestored(): void;
  /** Something outside the view changed its picture (the device pixel ratio): draw again. */
  invalidate(): void;
}

/** What the renderer did, counted since it was made. */
export interface SharedRendererStats {
  /** Views drawn straight to the screen (one view on screen): no copy. */
  direct: number;
  /** Views drawn and copied into their element's canvas. */
  copied: number;
  /** Times a view on screen was left as it was, its picture unchanged. */
  unchanged: number;
}

/** The points in a frame where {@link SharedRenderer.probe} is called, in this order per view. */
export type FramePhase = 'start' | 'prepared' | 'drawn' | 'copied';

export class SharedRenderer {
  readonly renderer: WebGLRenderer;
  /** Counters for tests and benchmarks. */
  readonly stats: SharedRendererStats = { direct: 0, copied: 0, unchanged: 0 };
  /**
   * Called at each {@link FramePhase} of each view (`copied` only for copied views, `drawn` and
   * `copied` only for views drawn): a benchmark's timer; none by default.
   */
  probe: ((phase: FramePhase, view: SharedView) => void) | undefined;
  readonly #views = new Set<SharedView>();
  readonly #visible = new WeakMap<SharedView, boolean>();
  readonly #contexts = new WeakMap<HTMLCanvasElement, CanvasRenderingContext2D>();
  readonly #observer: IntersectionObserver | undefined;
  readonly #targets = new Map<Element, SharedView>();
  /** The view whose element shows the renderer's canvas, if any. */
  #direct: SharedView | undefined;
  /** Whether the direct view was drawn since it became direct. */
  #directDrawn = false;
  #raf = 0;
  #lost = false;
  #ratio = 0;

  /** @throws Error when the browser gives no WebGL2 context */
  constructor() {
    const canvas = document.createElement('canvas');
    canvas.width = 1;
    canvas.height = 1;
    // Styled by the element's sheet when shown in one (over its canvas, letting input through).
    canvas.className = 'shared';
    canvas.setAttribute('part', 'canvas');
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

  /** The view drawn straight to the screen now (the one on screen), if any. */
  get directView(): SharedView | undefined {
    return this.#direct;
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
    if (this.#direct === view) {
      this.#direct = undefined;
      this.renderer.domElement.remove();
    }
    if (this.#views.size === 0 && this.#raf !== 0) {
      cancelAnimationFrame(this.#raf);
      this.#raf = 0;
    }
    // Another view may be alone on screen now.
    this.#schedule();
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

  /** The one view on screen with a picture, if exactly one is. */
  #alone(): SharedView | undefined {
    let alone: SharedView | undefined;
    for (const view of this.#views) {
      if (!this.isVisible(view) || !view.hasPicture()) continue;
      const { width, height } = view.cssSize();
      if (width <= 0 || height <= 0) continue;
      if (alone) return undefined;
      alone = view;
    }
    return alone;
  }

  /**
   * Moves the renderer's canvas to `next`'s element (or out of the page); returns the view that
   * stopped being direct, which must be drawn and copied this frame.
   */
  #switchDirect(next: SharedView | undefined): SharedView | undefined {
    const was = this.#direct;
    if (next === was) return undefined;
    this.#direct = next;
    this.#directDrawn = false;
    const gl = this.renderer.domElement;
    if (next) {
      // Over the element's canvas, where it lies in the element (padding included).
      const own = next.canvas;
      gl.style.left = `${own.offsetLeft}px`;
      gl.style.top = `${own.offsetTop}px`;
      own.after(gl);
      // Its last copied picture would show through where the direct one is transparent.
      this.#contexts.get(own)?.clearRect(0, 0, own.width, own.height);
    } else gl.remove();
    return was;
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
      this.#fitStyle();
      for (const v of this.#views) v.invalidate();
    }
    const left = this.#switchDirect(this.#alone());
    const direct = this.#direct;
    let again = false;
    const copied: SharedView[] = [];
    for (const view of this.#views) {
      if (view === direct) continue;
      const changed = this.#prepare(view, now);
      if (changed) again = true;
      if ((changed || view === left) && view.hasPicture()) copied.push(view);
    }
    const others = this.#drawCopied(copied);
    if (direct) {
      const changed = this.#prepare(direct, now);
      if (changed) again = true;
      // Its first frame direct, or the buffer it shares was drawn over.
      if (changed || others > 0 || !this.#directDrawn) {
        this.#directDrawn = this.#drawDirect(direct);
      }
    }
    return again;
  }

  /**
   * Draws `views` side by side in the drawing buffer (rows of tiles), then copies each tile to
   * its element's canvas: every draw is queued before the first copy waits for the GPU, where a
   * copy after each draw made the page and the GPU process take turns. Returns how many drew.
   */
  #drawCopied(views: readonly SharedView[]): number {
    const ratio = this.#ratio;
    const tiles: { view: SharedView; x: number; y: number; w: number; h: number }[] = [];
    let x = 0;
    let y = 0;
    let row = 0;
    let width = 0;
    for (const view of views) {
      const { width: cw, height: ch } = view.cssSize();
      if (cw <= 0 || ch <= 0) continue;
      const w = Math.max(1, Math.round(cw * ratio));
      const h = Math.max(1, Math.round(ch * ratio));
      if (x > 0 && x + w > ATLAS_WIDTH) {
        x = 0;
        y += row;
        row = 0;
      }
      tiles.push({ view, x, y, w, h });
      x += w;
      row = Math.max(row, h);
      width = Math.max(width, x);
    }
    if (tiles.length === 0) return 0;
    this.#fit(width, y + row);
    const gl = this.renderer.domElement;
    for (const t of tiles) {
      const bottom = (gl.height - t.y - t.h) / ratio;
      this.renderer.setViewport(t.x / ratio, bottom, t.w / ratio, t.h / ratio);
      this.renderer.setScissor(t.x / ratio, bottom, t.w / ratio, t.h / ratio);
      t.view.draw(this.renderer);
      this.probe?.('drawn', t.view);
    }
    for (const t of tiles) {
      const canvas = t.view.canvas;
      if (canvas.width !== t.w || canvas.height !== t.h) {
        canvas.width = t.w;
        canvas.height = t.h;
      }
      let context = this.#contexts.get(canvas);
      if (!context) {
        context = canvas.getContext('2d') ?? undefined;
        if (!context) continue;
        context.globalCompositeOperation = 'copy';
        this.#contexts.set(canvas, context);
      }
      context.drawImage(gl, t.x, t.y, t.w, t.h, 0, 0, t.w, t.h);
      this.stats.copied++;
      this.probe?.('copied', t.view);
      t.view.drawn();
    }
    return tiles.length;
  }

  /** Grows the drawing buffer to hold `w` x `h` device pixels (never shrunk). */
  #fit(w: number, h: number): void {
    const ratio = this.#ratio;
    const gl = this.renderer.domElement;
    if (gl.width >= w && gl.height >= h) return;
    // Resizing the context is the slow part: grown to the most asked for so far.
    this.renderer.setSize(
      Math.max(gl.width, w) / ratio + 1,
      Math.max(gl.height, h) / ratio + 1,
      false,
    );
    this.#fitStyle();
  }

  /** Prepares a view for this frame; whether it changed (and has a size to draw at). */
  #prepare(view: SharedView, now: number): boolean {
    const { width, height } = view.cssSize();
    if (width <= 0 || height <= 0) return false;
    this.probe?.('start', view);
    const visible = this.isVisible(view);
    // A hidden view is drawn only when it must be (its first frame, a snapshot awaited).
    const changed = view.prepare(now, visible);
    this.probe?.('prepared', view);
    if (!changed && visible) this.stats.unchanged++;
    return changed;
  }

  /** Draws the direct view into the top-left corner (its element shows it); whether it drew. */
  #drawDirect(view: SharedView): boolean {
    if (!view.hasPicture()) return false;
    const { width, height } = view.cssSize();
    if (width <= 0 || height <= 0) return false;
    const ratio = this.#ratio;
    const w = Math.max(1, Math.round(width * ratio));
    const h = Math.max(1, Math.round(height * ratio));
    this.#fit(w, h);
    const gl = this.renderer.domElement;
    const canvas = view.canvas;
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
    }
    // The top-left corner: what a direct view shows through its element, clipped to its box.
    const top = (gl.height - h) / ratio;
    this.renderer.setViewport(0, top, w / ratio, h / ratio);
    this.renderer.setScissor(0, top, w / ratio, h / ratio);
    view.draw(this.renderer);
    this.probe?.('drawn', view);
    this.stats.direct++;
    view.drawn();
    return true;
  }

  /** The canvas's CSS size: one CSS pixel per `ratio` device pixels, as the element's own. */
  #fitStyle(): void {
    const gl = this.renderer.domElement;
    gl.style.width = `${gl.width / this.#ratio}px`;
    gl.style.height = `${gl.height / this.#ratio}px`;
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
