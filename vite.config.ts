import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join, posix } from 'node:path';
import { defineConfig, type Plugin } from 'vite';

// lil-gui's stylesheet, which its package does not export: the page links it with its own
// (src/app/style.css) instead of letting lil-gui inject a <style>, which a strict CSP blocks.
const lilGuiCss = join(dirname(createRequire(import.meta.url).resolve('lil-gui')), 'lil-gui.css');

/**
 * `code` with each `url(...)` that holds `data` pointed at `url` instead (unquoted: the same text
 * is right in a stylesheet and in the string of one in a module).
 */
function pointAt(code: string, data: string, url: string): string {
  let out = '';
  let from = 0;
  for (let at = code.indexOf(data); at >= 0; at = code.indexOf(data, from)) {
    const open = code.lastIndexOf('url(', at);
    const close = code.indexOf(')', at + data.length);
    if (open < from || close < 0) break;
    out += `${code.slice(from, open)}url(${url})`;
    from = close + 1;
  }
  return out + code.slice(from);
}

/**
 * lil-gui's icon font as a file of its own. Its stylesheet carries the font as a data: URL, which
 * a policy of `default-src 'self'` (no `font-src data:`) blocks: the panel's arrows and ticks went
 * missing. A build emits the font beside the page's stylesheet and points the url() at it; the dev
 * server serves it at the same path below the base.
 */
function lilGuiFontFile(): Plugin {
  const css = readFileSync(lilGuiCss, 'utf8');
  const found = /url\(\s*["']?data:[a-z/-]*woff2[^,)]*;base64,([A-Za-z0-9+/]+=*)/.exec(css);
  if (!found) {
    throw new Error(`${lilGuiCss} has no data: woff2 font any more: vite.config.ts needs a look`);
  }
  const data = found[1];
  const font = Buffer.from(data, 'base64');
  const name = `lil-gui-icons-${createHash('sha256').update(font).digest('hex').slice(0, 8)}.woff2`;
  let fileName = `assets/${name}`;
  let devURL = `/${fileName}`;
  return {
    name: 'md3-toon:lil-gui-font-file',
    configResolved(config) {
      fileName = posix.join(config.build.assetsDir, name);
      devURL = `${config.base}${fileName}`;
    },
    configureServer(server) {
      server.middlewares.use((request, response, next) => {
        if (request.url?.split('?')[0] !== devURL) return next();
        response.setHeader('content-type', 'font/woff2');
        response.end(font);
      });
    },
    // Dev: the stylesheet as served (build: the CSS is bundled later; generateBundle does it).
    transform: {
      order: 'post',
      handler(code, id) {
        if (this.environment.mode !== 'dev' || !/\.css($|\?)/.test(id)) return undefined;
        return code.includes(data) ? { code: pointAt(code, data, devURL), map: null } : undefined;
      },
    },
    generateBundle(_options, bundle) {
      let emitted: string | undefined;
      for (const file of Object.values(bundle)) {
        if (file.type !== 'asset' || !file.fileName.endsWith('.css')) continue;
        const source =
          typeof file.source === 'string' ? file.source : new TextDecoder().decode(file.source);
        if (!source.includes(data)) continue;
        emitted ??= this.getFileName(this.emitFile({ type: 'asset', fileName, source: font }));
        file.source = pointAt(
          source,
          data,
          posix.relative(posix.dirname(file.fileName), emitted) || name,
        );
      }
    },
  };
}

export default defineConfig({
  resolve: { alias: { 'lil-gui.css': lilGuiCss } },
  plugins: [lilGuiFontFile()],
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
