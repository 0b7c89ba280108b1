/**
 * The parse benchmark in headless Chromium (bench/parse-page.ts): every MD3 of the OpenArena
 * player pack, served by the bench's preview server as one blob, parsed by the same passes as
 * in Node (bench/parse-core.ts).
 */
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../src/cli/chromium.js';
import { OPENARENA_PK3 } from '../tests/utils/openarena.js';
import { serveBenchPage } from './bench-page.js';
import {
  loadParseFiles,
  PARSE_BENCH_DEFAULTS,
  type ParseBenchOptions,
  type ParseBenchResult,
} from './parse.js';
import type { ParseBenchPage, ParsePageOptions } from './parse-types.js';
import { round } from './stats.js';

export async function runParseBrowserBenchmark(
  options: ParseBenchOptions = {},
): Promise<ParseBenchResult & { crossOriginIsolated: boolean }> {
  const { warmupPasses, passes } = { ...PARSE_BENCH_DEFAULTS, ...options };
  const files = loadParseFiles();
  const lengths = files.map((f) => f.bytes.length);
  const all = new Uint8Array(lengths.reduce((n, l) => n + l, 0));
  let at = 0;
  for (const f of files) {
    all.set(f.bytes, at);
    at += f.bytes.length;
  }
  const served = await serveBenchPage('bench/parse.html', { '/parse-files.bin': all });
  try {
    const browser = await chromium.launch({
      executablePath: CHROMIUM_PATH,
      args: [...CHROMIUM_ARGS],
    });
    try {
      const page = await browser.newPage();
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(String(e)));
      await page.goto(`${served.base}/bench/parse.html`);
      await page.waitForFunction(() => 'md3ParseBench' in window);
      const pageOptions: ParsePageOptions = {
        url: '/parse-files.bin',
        lengths,
        warmupPasses,
        passes,
      };
      const result = await page.evaluate(
        (o) => (window as unknown as { md3ParseBench: ParseBenchPage }).md3ParseBench.run(o),
        pageOptions,
      );
      if (errors.length > 0) process.stderr.write(`bench: page said:\n${errors.join('\n')}\n`);
      const { crossOriginIsolated, maxNormalError, ...figures } = result;
      return {
        source: OPENARENA_PK3,
        environment: `chromium ${browser.version()}`,
        gcBetweenPasses: false,
        verified: {
          files: files.length,
          positions: 'exact',
          maxNormalError: round(maxNormalError, 6),
        },
        crossOriginIsolated,
        ...figures,
      };
    } finally {
      await browser.close();
    }
  } finally {
    await served.close();
  }
}
