/** What bench/parse-browser.ts (Node) and bench/parse-page.ts (the page) exchange. */
import type { ParseFigures } from './parse-core.js';

export interface ParsePageOptions {
  /** URL of every file's bytes, one after another. */
  url: string;
  /** Each file's byte length, in order. */
  lengths: number[];
  warmupPasses: number;
  passes: number;
}

export interface ParsePageResult extends ParseFigures {
  crossOriginIsolated: boolean;
  /** The largest difference between the lazy parse's normals and the naive reader's. */
  maxNormalError: number;
}

/** The page's entry point, on `window.md3ParseBench`. */
export interface ParseBenchPage {
  run(options: ParsePageOptions): Promise<ParsePageResult>;
}
