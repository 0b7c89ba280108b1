/**
 * The parse benchmark's page: the same passes as in Node (bench/parse-core.ts), over the same
 * files, in headless Chromium, where users parse. Each file gets its own buffer, as a fetch of
 * each would give it.
 */
import { parseMD3 } from '../src/formats/md3/read.js';
import { parseNaiveMD3 } from './naive-md3.js';
import { runParsePasses } from './parse-core.js';
import type { ParseBenchPage, ParsePageOptions } from './parse-types.js';

/** The largest normal difference of the lazy parse against the naive reader; throws on others. */
function verify(files: readonly Uint8Array[]): number {
  let worst = 0;
  files.forEach((bytes, f) => {
    const ours = parseMD3(bytes);
    const naive = parseNaiveMD3(bytes);
    ours.surfaces.forEach((s, i) => {
      const n = naive.surfaces[i];
      const p = s.positions;
      if (p.length !== n.positions.length || p.some((v, k) => v !== n.positions[k])) {
        throw new Error(`file ${f} surface ${i}: positions differ from the naive reader's`);
      }
      const normals = s.normals;
      for (let k = 0; k < normals.length; k++) {
        worst = Math.max(worst, Math.abs(normals[k] - n.normals[k]));
      }
    });
  });
  return worst;
}

const page: ParseBenchPage = {
  async run(options: ParsePageOptions) {
    const all = new Uint8Array(await (await fetch(options.url)).arrayBuffer());
    const files: Uint8Array[] = [];
    let at = 0;
    for (const length of options.lengths) {
      files.push(all.slice(at, at + length));
      at += length;
    }
    const maxNormalError = verify(files);
    const figures = runParsePasses(files, options.warmupPasses, options.passes);
    return { ...figures, crossOriginIsolated: window.crossOriginIsolated, maxNormalError };
  },
};

(window as unknown as { md3ParseBench: ParseBenchPage }).md3ParseBench = page;
