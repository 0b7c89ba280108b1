/**
 * Headless Chromium as the tests, the benchmarks and `md3-toon render` start it: Debian's
 * /usr/bin/chromium (CHROMIUM_PATH overrides), WebGL2 on SwiftShader when there is no GPU.
 */
export const CHROMIUM_PATH = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';

/**
 * The features Playwright's launch disables (its `--disable-features`, playwright-core 1.66),
 * kept in the one list Chromium reads: a test compares it with what Playwright passes.
 */
export const PLAYWRIGHT_DISABLED_FEATURES: readonly string[] = Object.freeze([
  'AvoidUnnecessaryBeforeUnloadCheckSync',
  'DestroyProfileOnBrowserClose',
  'HttpsUpgrades',
  'HttpsFirstBalancedModeAutoEnable',
  'LensOverlay',
  'MediaRouter',
  'PaintHolding',
  'SuppressFullscreenFromUnfocusedView',
  'ThirdPartyStoragePartitioning',
  'AvoidCorsURLLoaderRestartOnRedirect',
  'TcpPortRandomizationWin',
  'OptimizationHints',
  'NetworkTimeServiceQuerying',
  'AimEnabled',
  'PreconnectToSearch',
  'msForceBrowserSignIn',
  'msEdgeUpdateLaunchServicesPreferredVersion',
]);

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
  // One --disable-features is read (the last): Playwright's own list, with Chromium's address-bar
  // popup added. Since Chromium 151 the popup's page is built at every browser start, headless too:
  // a second renderer that took 2-3 s of CPU while the first picture was drawn (0.6 s of a call).
  `--disable-features=${[...PLAYWRIGHT_DISABLED_FEATURES, 'WebUIOmniboxPopup', 'WebUIOmniboxAimPopup'].join(',')}`,
]);
