/** What bench/content.ts (Node) and bench/content-page.ts (the page) exchange. */
import type { Stats } from './render-types.js';

export type { Stats };

export interface ContentPageOptions {
  /** URL of the whole pk3, served by the bench's preview server. */
  pk3Url: string;
  /** The label the archive is mounted under (its file name). */
  label: string;
  /** The player to load (`sergei`). */
  player: string;
  width: number;
  height: number;
  antialias: boolean;
  /** Untimed repetitions of each way before the timed ones. */
  warmup: number;
  /** Timed repetitions of each way, alternating. */
  repetitions: number;
  /** The ways to run (default both; a profile of one way runs `['lazy']`). */
  ways?: ('lazy' | 'inflateAll')[];
  /**
   * Lazy repetitions run after the timed ones under the CPU profiler, which the page starts and
   * stops through `window.md3BenchProfile('start' | 'stop')` (bench/content.ts exposes it).
   */
  profiled?: number;
}

/** One way from pk3 bytes in memory to the first frame of the player. */
export interface WayTiming {
  /** Bytes in memory to the frame finished (a 1-pixel readPixels). */
  ms: Stats;
  /** Each timed repetition, ms, in run order. */
  samples: number[];
  /** JS heap in use before each timed repetition, after gc() (MB): flat when nothing leaks. */
  heapMB: number[];
  /** The parts of `ms`. */
  phasesMs: {
    /** Mounting the archive: addPK3, or unzipSync + addFiles. */
    mount: Stats;
    /** loadPlayer: models, skins, shader scripts, images, textures. */
    loadPlayer: Stats;
    /** The scene, the camera framed, render and the 1-pixel readPixels. */
    firstFrame: Stats;
  };
  /** Pixels not of the clear colour in the last repetition's first frame. */
  coveredPixels: number;
  /** Archive entries extracted and their bytes, in one repetition. */
  inflated: { entries: number; bytes: number };
}

export interface ContentPageResult {
  /** Whether the page is cross-origin isolated: performance.now() then ticks in 5 µs, not 100. */
  crossOriginIsolated: boolean;
  /** Whether the page could call gc() before each repetition. */
  gcBetweenRepetitions: boolean;
  webgl: { renderer: string; version: string };
  pk3: { bytes: number; entries: number };
  /** three.js programs in use with the player drawn (the last lazy repetition). */
  programs: number;
  /** The profiled repetitions' phases (ms), in run order. */
  profiled: { total: number; loadPlayer: number; firstFrame: number }[];
  /** The loaded player, the same both ways. */
  loaded: {
    surfaces: number;
    texturedSurfaces: number;
    diagnostics: string[];
    drawCalls: number;
    triangles: number;
  };
  /** inflateAll is left out only when {@link ContentPageOptions.ways} leaves it out. */
  ways: { lazy: WayTiming; inflateAll: WayTiming | undefined };
}

export interface ContentBenchPage {
  run(options: ContentPageOptions): Promise<ContentPageResult>;
}
