import { defineConfig } from 'vite';

export default defineConfig({
  build: { outDir: 'dist-app', target: 'es2022' },
  server: { port: 5173, strictPort: false },
});
