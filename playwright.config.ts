import { defineConfig } from '@playwright/test';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from './src/cli/chromium.js';

/**
 * Browser tests run the system Chromium (Debian's `chromium`; override with CHROMIUM_PATH) with
 * WebGL2 on SwiftShader, a CPU rasteriser: deterministic on one machine, slow on big canvases.
 */
const executablePath = CHROMIUM_PATH;
const port = Number(process.env.MD3TOON_TEST_PORT ?? 4178);

export default defineConfig({
  testDir: 'tests/browser',
  // Baselines of toHaveScreenshot, without the platform in the name: CI renders on the same kind
  // of Linux machine with the same Chromium and SwiftShader.
  snapshotPathTemplate: 'tests/browser/__screenshots__/{testFilePath}/{arg}{ext}',
  timeout: 60_000,
  workers: 1,
  reporter: process.env.CI ? 'list' : 'line',
  use: {
    baseURL: `http://127.0.0.1:${port}`,
    viewport: { width: 320, height: 320 },
    deviceScaleFactor: 1,
    launchOptions: {
      executablePath,
      args: [...CHROMIUM_ARGS],
    },
  },
  webServer: {
    command: `npx vite --host 127.0.0.1 --port ${port} --strictPort --bypass-lock`,
    url: `http://127.0.0.1:${port}/`,
    reuseExistingServer: !process.env.CI,
    timeout: 60_000,
  },
});
