/** What bench/render.ts (Node) and bench/render-page.ts (the page) exchange. */

export interface RenderPageOptions {
  /** URL of the MD3 file, served by the bench's preview server. */
  modelUrl: string;
  width: number;
  height: number;
  antialias: boolean;
  warmupFrames: number;
  /** Timed frames of each mode, split over `rounds`. */
  frames: number;
  /** Rounds over all modes, in alternating order; each has its own warm-up. */
  rounds: number;
  /** Frames the animation advances per rendered frame (fractional: blends two frames). */
  step: number;
  /** Only these modes (profiling a split; the bench's report needs them all). Default: all. */
  modes?: readonly string[];
}

export interface Stats {
  median: number;
  min: number;
  max: number;
}

export interface ModeTiming {
  /** Render + a 1-pixel readPixels (waits for SwiftShader to finish the frame). */
  wallMs: Stats;
  /** The JS that sets the frame and issues the draws, before the readPixels. */
  jsMs: Stats;
  drawCalls: number;
  triangles: number;
  /** Pixels not of the clear colour at frame 0: a check that the mode draws the model. */
  coveredPixels: number;
  samples: { wallMs: number[]; jsMs: number[] };
}

export interface GpuBytes {
  /** Per category: bytes of typed arrays uploaded to the GPU. */
  parts: Record<string, number>;
  total: number;
}

export interface RenderPageResult {
  /** Whether the page is cross-origin isolated: performance.now() then ticks in 5 µs, not 100. */
  crossOriginIsolated: boolean;
  webgl: { renderer: string; version: string; maxTextureSize: number };
  model: { frames: number; surfaces: number; verts: number; triangles: number; fileBytes: number };
  modes: Record<string, ModeTiming>;
  gpuBytes: Record<string, GpuBytes>;
}

export interface RenderBenchPage {
  run(options: RenderPageOptions): Promise<RenderPageResult>;
}
