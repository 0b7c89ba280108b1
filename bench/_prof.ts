import { writeFileSync } from 'node:fs';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../src/cli/chromium.js';
import { serveBenchPage } from './bench-page.js';
import type { ScaleBenchPage } from './scale-types.js';
import { syntheticMD3 } from './synthetic-md3.js';

const served = await serveBenchPage('bench/scale.html', {
  '/a.md3': syntheticMD3(1000),
  '/b.md3': syntheticMD3(250000),
});
const browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS] });
const page = await browser.newPage({ viewport: { width: 640, height: 480 } });
await page.goto(`${served.base}/bench/scale.html`);
await page.waitForFunction(() => 'md3Bench' in window);
const cdp = await page.context().newCDPSession(page);
await cdp.send('Profiler.enable');
await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
await cdp.send('Profiler.start');
const r = await page.evaluate(
  (o) => (window as unknown as { md3Bench: ScaleBenchPage }).md3Bench.run(o),
  {
    models: [
      { triangles: 1000, url: '/a.md3' },
      { triangles: 250000, url: '/b.md3' },
    ],
    width: 640,
    height: 480,
    warmupFrames: 0,
    frames: 1,
    loads: 2,
    step: 0.37,
  },
);
const { profile } = await cdp.send('Profiler.stop');
writeFileSync('/tmp/scale.cpuprofile', JSON.stringify(profile));
console.log(JSON.stringify(r.sizes.map((s) => [s.buildMs, s.firstFrameMs])));
await browser.close();
await served.close();
