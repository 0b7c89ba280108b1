import { defineConfig } from 'vite';

/**
 * The library's browser builds, into dist/ beside the format library that tsc compiles there:
 *
 * - `vite build -c vite.lib.config.ts --mode element`: dist/md3-viewer.js, one ES module with
 *   three.js bundled in that defines `<md3-viewer>` when imported (a plain `<script
 *   type="module">`, no bundler);
 * - `vite build -c vite.lib.config.ts --mode browser`: dist/browser.js, everything for bundler
 *   users (formats, renderer, element class) with three.js left to them (a peer dependency).
 */
export default defineConfig(({ mode }) => {
  const element = mode === 'element';
  return {
    publicDir: false,
    build: {
      outDir: 'dist',
      emptyOutDir: false,
      target: 'es2022',
      sourcemap: true,
      // three.js is most of the standalone module: about 700 kB minified.
      chunkSizeWarningLimit: 1000,
      minify: element ? 'oxc' : false,
      lib: {
        entry: element ? 'src/element/define.ts' : 'src/browser.ts',
        formats: ['es'],
        fileName: () => (element ? 'md3-viewer.js' : 'browser.js'),
      },
      rollupOptions: {
        external: element ? [] : [/^three($|\/)/],
        // Vite keeps the whitespace of ES libraries (for their users' bundlers); the standalone
        // module is the end product, so it is minified whole.
        ...(element ? { output: { minify: true } } : {}),
      },
    },
  };
});
