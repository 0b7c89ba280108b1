import { defineConfig } from 'vite';

export default defineConfig({
  // three.js alone is about 550 kB minified; warn only past that.
  build: { outDir: 'dist-app', target: 'es2022', chunkSizeWarningLimit: 700 },
  server: { port: 5173, strictPort: false },
});
