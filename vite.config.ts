import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { defineConfig } from 'vite';

// lil-gui's stylesheet, which its package does not export: the page links it with its own
// (src/app/style.css) instead of letting lil-gui inject a <style>, which a strict CSP blocks.
const lilGuiCss = join(dirname(createRequire(import.meta.url).resolve('lil-gui')), 'lil-gui.css');

export default defineConfig({
  resolve: { alias: { 'lil-gui.css': lilGuiCss } },
  // three.js alone is about 550 kB minified; warn only past that.
  build: {
    outDir: 'dist-app',
    target: 'es2022',
    chunkSizeWarningLimit: 700,
    // The viewer page and the <md3-viewer> examples.
    rollupOptions: { input: { main: 'index.html', examples: 'examples/index.html' } },
  },
  server: { port: 5173, strictPort: false },
});
