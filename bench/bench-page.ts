/**
 * What the browser benchmarks share: their page built with Vite into a temporary folder, served
 * by Vite's preview server (cross-origin isolated, so performance.now() ticks in 5 µs, not
 * 100) together with some bytes from the OpenArena pack.
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build, type Plugin, preview } from 'vite';

export interface BenchPage {
  /** e.g. `http://127.0.0.1:41234` */
  base: string;
  close(): Promise<void>;
}

/**
 * Builds `html` (a path from the project root, e.g. `bench/render.html`) and serves it, with
 * `files` (URL path -> bytes) beside it.
 */
export async function serveBenchPage(
  html: string,
  files: Record<string, Uint8Array>,
  options: { sourcemap?: boolean } = {},
): Promise<BenchPage> {
  const root = fileURLToPath(new URL('..', import.meta.url));
  const outDir = mkdtempSync(join(tmpdir(), 'md3-toon-bench-'));
  const serveFiles: Plugin = {
    name: 'md3-toon-bench-files',
    configurePreviewServer(server) {
      for (const [path, bytes] of Object.entries(files)) {
        server.middlewares.use(path, (_req, res) => {
          res.setHeader('Content-Type', 'application/octet-stream');
          res.end(Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength));
        });
      }
      server.middlewares.use('/favicon.ico', (_req, res) => {
        res.statusCode = 204;
        res.end();
      });
    },
  };
  const shared = { root, configFile: false as const, logLevel: 'silent' as const };
  try {
    await build({
      ...shared,
      build: {
        outDir,
        emptyOutDir: true,
        target: 'es2022',
        // Served beside the scripts (script.js.map): a profile's frames mapped to sources.
        sourcemap: options.sourcemap ?? false,
        rollupOptions: { input: join(root, html) },
      },
    });
    const server = await preview({
      ...shared,
      plugins: [serveFiles],
      build: { outDir },
      preview: {
        host: '127.0.0.1',
        port: 0,
        strictPort: false,
        headers: {
          'Cross-Origin-Opener-Policy': 'same-origin',
          'Cross-Origin-Embedder-Policy': 'require-corp',
        },
      },
    });
    const address = server.httpServer.address();
    if (!address || typeof address === 'string') throw new Error('bench: no preview address');
    return {
      base: `http://127.0.0.1:${address.port}`,
      close: async () => {
        await server.close();
        rmSync(outDir, { recursive: true, force: true });
      },
    };
  } catch (error) {
    rmSync(outDir, { recursive: true, force: true });
    throw error;
  }
}
