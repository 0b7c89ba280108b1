import { defineConfig } from 'vite';

export default defineConfig({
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
