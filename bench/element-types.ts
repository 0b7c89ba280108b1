/** What bench/element.ts (Node) and bench/element-page.ts (the page) exchange. */

export interface ElementPageOptions {
  /** The player folder every view shows (`/models/players/toonbot/`). */
  src: string;
  /** Each view's size in CSS pixels. */
  width: number;
  height: number;
  /** View counts, ascending: views are added to reach each one, then timed. */
  counts: number[];
  warmupFrames: number;
  frames: number;
  /** Longest wait for the views of one count to load, ms. */
  loadTimeoutMs: number;
}

export interface FrameStats {
  medianMs: number;
  minMs: number;
  maxMs: number;
  /**
   * Views drawn per timed frame, on average: shared, copies to element canvases (framesDrawn
   * deltas); independent, contexts rendered (the live ones).
   */
  drawnPerFrame: number;
}

/**
 * Where a copied or direct view's time goes, ms per drawn view (medians over frames timed with
 * a wait after each phase, which the plain frames do not have): `renderMs` its drawing, waited
 * for (a 1-pixel readPixels); `copyMs` the copy into its element's canvas, waited for (a
 * 1-pixel getImageData), 0 for the direct view; `overheadMs` the rest of the frame (animation,
 * controls, sizing, choosing the direct view), the frame's time less the other two.
 */
export interface FrameSplit {
  renderMs: number;
  copyMs: number;
  overheadMs: number;
  /** The median frame time with those waits in, ms. */
  frameMs: number;
}

export interface SharedStats extends FrameStats {
  /** Views drawn straight to the screen per timed frame (1 when one view is on screen). */
  directPerFrame: number;
  /** Views drawn and copied to their element's canvas per timed frame. */
  copiedPerFrame: number;
  split: FrameSplit;
  /**
   * Every view paused (nothing moves): ms per frame and views drawn per frame (0: each keeps
   * its last picture).
   */
  still: { medianMs: number; drawnPerFrame: number };
}

export interface IndependentStats extends FrameStats {
  /** `webglcontextlost` events on this count's canvases so far. */
  contextsLost: number;
  /** Contexts not lost when timing started (the ones drawn). */
  liveContexts: number;
}

export interface WebGLInfo {
  renderer: string;
  version: string;
}

export interface SharedPageResult {
  crossOriginIsolated: boolean;
  webgl: WebGLInfo;
  /** Per view count. */
  counts: Record<string, SharedStats>;
  /** Per count: from adding that count's new views until every one of them loaded, ms. */
  loadMs: Record<string, number>;
  /** `error` events the elements fired (code: message). */
  errors: string[];
}

export interface IndependentPageResult {
  crossOriginIsolated: boolean;
  webgl: WebGLInfo;
  counts: Record<string, IndependentStats>;
  loadMs: Record<string, number>;
}

export interface ElementBenchPage {
  /** `<md3-viewer>` elements drawn by the shared renderer. */
  runShared(options: ElementPageOptions): Promise<SharedPageResult>;
  /** A canvas, WebGLRenderer and Stage per view. */
  runIndependent(options: ElementPageOptions): Promise<IndependentPageResult>;
  /** Frees the page's WebGL contexts (before the next page), returns how many it had. */
  release(): number;
}
