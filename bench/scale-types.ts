/** What bench/scale.ts (Node) and bench/scale-page.ts (the page) exchange. */
import type { Summary } from './stats.js';

export interface ScalePageOptions {
  /** Each size's MD3 file, served by the bench's preview server, smallest first. */
  models: { triangles: number; url: string }[];
  width: number;
  height: number;
  warmupFrames: number;
  frames: number;
  /** Loads timed per size (parse, build, first frame). */
  loads: number;
  /** Frames the animation advances per rendered frame. */
  step: number;
}

export interface ScaleModeTiming {
  /** Render + a 1-pixel readPixels (SwiftShader finishes the frame). */
  wallMs: Summary;
  /** The JS that sets the frame and issues the draws: the per-frame CPU cost on the page. */
  jsMs: Summary;
  drawCalls: number;
  triangles: number;
  /** Pixels not of the clear colour at frame 0: the mode draws the model. */
  coveredPixels: number;
}

export interface ScaleSizeResult {
  triangles: number;
  vertices: number;
  surfaces: number;
  frames: number;
  fileBytes: number;
  /** parseMD3, ms. */
  parseMs: Summary;
  /** new MD3Object (weld, edges, frame texture, materials), ms. */
  buildMs: Summary;
  /** The first render + readPixels (uploads; programs are compiled by a warm-up model first). */
  firstFrameMs: Summary;
  /** The three together, ms per load. */
  loadMs: Summary;
  modes: Record<string, ScaleModeTiming>;
}

export interface ScalePageResult {
  crossOriginIsolated: boolean;
  webgl: { renderer: string; version: string };
  sizes: ScaleSizeResult[];
}

export interface ScaleBenchPage {
  run(options: ScalePageOptions): Promise<ScalePageResult>;
}
