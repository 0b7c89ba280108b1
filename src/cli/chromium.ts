/**
 * Headless Chromium as the tests, the benchmarks and `md3-toon render` start it: Debian's
 * /usr/bin/chromium (CHROMIUM_PATH overrides), WebGL2 on SwiftShader when there is no GPU.
 */
export const CHROMIUM_PATH = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';

export const CHROMIUM_ARGS: readonly string[] = Object.freeze([
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--ignore-gpu-blocklist',
  // The page's own pixels (text, panels) rastered on the CPU: on SwiftShader, GPU raster first
  // builds its pipelines, 0.7 s of each browser's first picture, for nothing WebGL draws.
  '--disable-gpu-rasterization',
  '--no-sandbox',
  '--disable-background-networking',
  '--disable-component-update',
  '--no-first-run',
]);
