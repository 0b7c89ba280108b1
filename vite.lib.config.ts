import { existsSync, readdirSync, rmSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { defineConfig, type Plugin } from 'vite';
import { glslMinify, threeGLSLMinify } from './scripts/glsl-minify.js';

/**
 * The bundler entries of the package: each a module of its own, with three.js and fflate left
 * to the user's bundler (peer dependency and dependency).
 */
const MODULE_ENTRIES = {
  browser: 'src/browser.ts',
  index: 'src/index.ts',
  'three/index': 'src/three/index.ts',
  'element/index': 'src/element/index.ts',
};

/** The standalone module's chunks of an earlier build (dist/ is not emptied for it): removed. */
function removeStaleChunks(): Plugin {
  return {
    name: 'md3-toon:remove-stale-chunks',
    buildStart() {
      if (!existsSync('dist')) return;
      for (const name of readdirSync('dist')) {
        if (/^md3-viewer-.+\.js(\.map)?$/.test(name)) rmSync(join('dist', name));
      }
    },
  };
}

/**
 * The standalone module's sketch mode loaded on first use: `src/three/sketch-link.ts` (which
 * imports sketch mode's code with the objects that draw it, for the bundler entries) replaced by
 * `sketch-link-lazy.ts`, which imports it the first time the stage asks for sketch mode.
 */
function lazySketch(): Plugin {
  const lazy = resolve('src/three/sketch-link-lazy.ts');
  return {
    name: 'md3-toon:lazy-sketch',
    enforce: 'pre',
    async resolveId(source, importer, options) {
      if (!importer || !/(^|\/)sketch-link\.js$/.test(source)) return null;
      const resolved = await this.resolve(source, importer, { ...options, skipSelf: true });
      return resolved?.id === resolve('src/three/sketch-link.ts') ? lazy : resolved;
    },
  };
}

/**
 * The library's browser builds, into dist/ beside the format library that tsc compiles there:
 *
 * - `vite build -c vite.lib.config.ts --mode element`: dist/md3-viewer.js, one ES module with
 *   three.js bundled in that defines `<md3-viewer>` when imported (a plain `<script
 *   type="module">`, no bundler), and the chunks beside it that it imports on first use;
 * - `vite build -c vite.lib.config.ts --mode browser`: dist/web/, the bundler entries (everything,
 *   the format library, the three.js layer, the element class) as ES modules that keep the
 *   source's module boundaries (one file per source file, GLSL inlined), so that a bundler drops
 *   every module an app does not use: nothing in them runs on import (package.json
 *   `sideEffects`).
 */
export default defineConfig(({ mode }) => {
  const element = mode === 'element';
  return {
    publicDir: false,
    plugins: element
      ? [glslMinify(), threeGLSLMinify(), removeStaleChunks(), lazySketch()]
      : [glslMinify()],
    build: {
      outDir: element ? 'dist' : 'dist/web',
      emptyOutDir: !element,
      target: 'es2022',
      sourcemap: true,
      // three.js is most of the standalone module: about 700 kB minified.
      chunkSizeWarningLimit: 1000,
      minify: element ? 'oxc' : false,
      lib: {
        entry: element ? 'src/element/define.ts' : MODULE_ENTRIES,
        formats: ['es'],
        fileName: () => (element ? 'md3-viewer.js' : '[name].js'),
      },
      rolldownOptions: element
        ? // Vite keeps the whitespace of ES libraries (for their users' bundlers); the standalone
          // module is the end product, so it is minified whole, with every imported constant
          // inlined and no comments but licences.
          {
            // The chunks it imports on first use (sketch mode, its kernel, the SVG export) import
            // what they share with it from it: its exports may grow for them.
            preserveEntrySignatures: 'allow-extension',
            optimization: { inlineConst: { mode: 'all', pass: 2 } },
            output: {
              minify: true,
              comments: { legal: true, annotation: false, jsdoc: false },
              // Beside it in dist/, found relative to its own URL: md3-viewer-sketch-<hash>.js
              // (sketch mode), md3-viewer-wasm-<hash>.js (sketch mode's kernel),
              // md3-viewer-outline-svg-<hash>.js (the SVG export).
              chunkFileNames: (chunk) =>
                `md3-viewer-${chunk.name.replace(/\.generated$|-parts$/, '')}-[hash].js`,
            },
          }
        : {
            external: [/^three($|\/)/, /^fflate($|\/)/],
            output: { preserveModules: true, preserveModulesRoot: 'src' },
          },
    },
  };
});
