/**
 * md3-toon as users install it: the packed tarball (`npm pack`, of the build `npm test` made)
 * installed into an empty folder from npm's cache, then used from there: the commands, what a
 * web app gets (no browser automation), and the types a browser project and a Node project see
 * for `import ... from 'md3-toon'`.
 */
import {
  existsSync,
  mkdirSync,
  readdirSync,
  readFileSync,
  rmSync,
  statSync,
  symlinkSync,
  writeFileSync,
} from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { NO_PLAYWRIGHT } from '../../src/cli/render.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';
import { install as installIn, installPacked, ROOT, run } from './packed.js';

function sizeOf(path: string): number {
  const s = statSync(path);
  if (!s.isDirectory()) return s.size;
  return readdirSync(path).reduce((sum, name) => sum + sizeOf(join(path, name)), 0);
}

let dir = '';
let app = '';
let bin = '';
const install = (...specs: string[]) => installIn(app, ...specs);

beforeAll(async () => {
  readOpenArenaPk3(); // fails, never skips, without the package
  ({ dir, app } = await installPacked('md3-toon-install-'));
  bin = join(app, 'node_modules', '.bin', 'md3-toon');
}, 300_000);

afterAll(() => {
  if (dir) rmSync(dir, { recursive: true, force: true });
});

describe('the package installed into an empty project', () => {
  it('brings a web app md3-toon, three, fflate and ws only: no browser automation, no PNG package', () => {
    const installed = readdirSync(join(app, 'node_modules')).filter((n) => !n.startsWith('.'));
    // ws: the socket render's server answers its page's reads on (Node only, never bundled).
    expect(installed.sort()).toEqual(['fflate', 'md3-toon', 'three', 'ws']);
    const mb = (p: string) => sizeOf(join(app, 'node_modules', p)) / 1e6;
    console.log(
      `installed: md3-toon ${mb('md3-toon').toFixed(1)} MB, three ${mb('three').toFixed(1)} MB, fflate ${mb('fflate').toFixed(2)} MB, ws ${mb('ws').toFixed(2)} MB`,
    );
  });

  it('runs `md3-toon inspect` on the players pack', async () => {
    const r = await run(bin, ['inspect', `${OPENARENA_PK3}:models/players/sergei`], app);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    expect(r.stdout).toMatch(/sergei/);
  });

  it('asks for Playwright in one line for `render`, and renders once it is installed', async () => {
    const out = join(dir, 'sergei.png');
    const args = [
      'render',
      `${OPENARENA_PK3}:models/players/sergei`,
      '--out',
      out,
      '--width',
      '200',
      '--height',
      '200',
    ];
    const missing = await run(bin, args, app);
    expect(missing.code).toBe(1);
    expect(missing.stderr.trim().split('\n')).toHaveLength(1);
    expect(missing.stderr.trim().endsWith(NO_PLAYWRIGHT)).toBe(true);
    expect(existsSync(out)).toBe(false);
    const r = await install('playwright-core');
    expect(r.code, r.stderr).toBe(0);
    const rendered = await run(bin, args, app);
    expect(rendered.stderr).toBe('');
    expect(rendered.code).toBe(0);
    // A PNG with a player on it (a blank one is an error of the command itself).
    const png = readFileSync(out);
    expect(png.subarray(1, 4).toString()).toBe('PNG');
    expect(png.length).toBeGreaterThan(5000);
    // Every player of the pack, checked on the package's own worker thread: one per player.
    const all = join(dir, 'all');
    mkdirSync(all);
    const batch = await run(
      bin,
      ['render', OPENARENA_PK3, '--all', '--out-dir', all, '--width', '96', '--height', '96'],
      app,
    );
    expect(batch.stderr).toBe('');
    expect(batch.code).toBe(0);
    expect(batch.stdout.trim().split('\n')).toHaveLength(12);
    expect(existsSync(join(all, 'sergei.png'))).toBe(true);
  }, 300_000);

  it('gives a browser project the browser API and a Node project the format library', async () => {
    // three.js's types as the project would have them (linked: TypeScript follows the link to
    // this repo's copy, where their own dependencies are).
    mkdirSync(join(app, 'node_modules', '@types'), { recursive: true });
    symlinkSync(
      join(ROOT, 'node_modules', '@types', 'three'),
      join(app, 'node_modules', '@types', 'three'),
    );
    const tsc = join(ROOT, 'node_modules', 'typescript', 'bin', 'tsc');
    const strict = { strict: true, noEmit: true, target: 'ES2022', skipLibCheck: false, types: [] };
    writeFileSync(
      join(app, 'web.ts'),
      [
        "import { ContentCache, loadPlayer, MD3ViewerElement, parseMD3, VirtualFS } from 'md3-toon';",
        'const vfs: VirtualFS = new VirtualFS();',
        'const cache = new ContentCache(vfs);',
        'export const player: ReturnType<typeof loadPlayer> = loadPlayer(cache, "models/players/sergei/");',
        'export const parse: typeof parseMD3 = parseMD3;',
        'export const element: typeof MD3ViewerElement = MD3ViewerElement;',
        '',
      ].join('\n'),
    );
    // The entries of each layer, for bundlers that keep only what an app uses.
    writeFileSync(
      join(app, 'entries.ts'),
      [
        "import { parseMD3 } from 'md3-toon/formats';",
        "import { createCelMaterial, MD3Loader, type MD3Object } from 'md3-toon/three';",
        "import { defineMD3Viewer, MD3ViewerElement } from 'md3-toon/element';",
        'export const parse: typeof parseMD3 = parseMD3;',
        'export const model: Promise<MD3Object> = new MD3Loader().loadAsync("lower.md3");',
        'export const cel: typeof createCelMaterial = createCelMaterial;',
        'export const define: (name?: string) => void = defineMD3Viewer;',
        'export const element: typeof HTMLElement = MD3ViewerElement;',
        '',
      ].join('\n'),
    );
    writeFileSync(
      join(app, 'tsconfig.web.json'),
      JSON.stringify({
        compilerOptions: {
          ...strict,
          module: 'ESNext',
          moduleResolution: 'Bundler',
          lib: ['ES2022', 'DOM', 'DOM.Iterable'],
        },
        files: ['web.ts', 'entries.ts'],
      }),
    );
    const web = await run('node', [tsc, '-p', 'tsconfig.web.json'], app);
    expect(web.stdout + web.stderr).toBe('');
    expect(web.code).toBe(0);

    writeFileSync(
      join(app, 'node.ts'),
      [
        "import { parseMD3, VirtualFS } from 'md3-toon';",
        'export const model: ReturnType<typeof parseMD3> | undefined = undefined;',
        'export const vfs = new VirtualFS();',
        '',
      ].join('\n'),
    );
    writeFileSync(
      join(app, 'node-browser-only.ts'),
      "import { loadPlayer } from 'md3-toon';\nexport const f = loadPlayer;\n",
    );
    const nodeConfig = (file: string) =>
      JSON.stringify({
        compilerOptions: {
          ...strict,
          module: 'NodeNext',
          moduleResolution: 'NodeNext',
          lib: ['ES2022'],
        },
        files: [file],
      });
    writeFileSync(join(app, 'tsconfig.node.json'), nodeConfig('node.ts'));
    writeFileSync(join(app, 'tsconfig.node-bad.json'), nodeConfig('node-browser-only.ts'));
    const node = await run('node', [tsc, '-p', 'tsconfig.node.json'], app);
    expect(node.stdout + node.stderr).toBe('');
    expect(node.code).toBe(0);
    // The Node entry has no three.js layer: its types say so, as its module does.
    const bad = await run('node', [tsc, '-p', 'tsconfig.node-bad.json'], app);
    expect(bad.code).not.toBe(0);
    expect(bad.stdout).toMatch(/TS2305.*loadPlayer/);
    const runtime = await run(
      'node',
      [
        '--input-type=module',
        '-e',
        "const m = await import('md3-toon'); const f = await import('md3-toon/formats'); console.log(typeof m.parseMD3, typeof m.loadPlayer, f.parseMD3 === m.parseMD3);",
      ],
      app,
    );
    expect(runtime.stdout.trim()).toBe('function undefined true');
  }, 240_000);
});
