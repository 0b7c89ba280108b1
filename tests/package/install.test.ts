/**
 * md3-toon as users install it: the packed tarball (`npm pack`, of the build `npm test` made)
 * installed into an empty folder from npm's cache, then used from there: the commands, what a
 * web app gets (no browser automation), and the types a browser project and a Node project see
 * for `import ... from 'md3-toon'`.
 */
import { execFile } from 'node:child_process';
import {
  existsSync,
  mkdtempSync,
  readdirSync,
  readFileSync,
  rmSync,
  statSync,
  symlinkSync,
  writeFileSync,
} from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { NO_PLAYWRIGHT } from '../../src/cli/render.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const exec = promisify(execFile);

interface Result {
  code: number;
  stdout: string;
  stderr: string;
}

async function run(
  command: string,
  args: string[],
  cwd: string,
  timeout = 180_000,
): Promise<Result> {
  try {
    const { stdout, stderr } = await exec(command, args, { cwd, timeout, maxBuffer: 1 << 26 });
    return { code: 0, stdout, stderr };
  } catch (error) {
    const e = error as { code?: number; stdout?: string; stderr?: string };
    return {
      code: typeof e.code === 'number' ? e.code : 1,
      stdout: e.stdout ?? '',
      stderr: e.stderr ?? '',
    };
  }
}

function sizeOf(path: string): number {
  const s = statSync(path);
  if (!s.isDirectory()) return s.size;
  return readdirSync(path).reduce((sum, name) => sum + sizeOf(join(path, name)), 0);
}

const dir = mkdtempSync(join(tmpdir(), 'md3-toon-install-'));
const app = join(dir, 'app');
const bin = join(app, 'node_modules', '.bin', 'md3-toon');
let tarball = '';

/** `npm install --offline` in the app folder: from npm's cache, as a machine without a registry. */
function install(...specs: string[]): Promise<Result> {
  return run(
    'npm',
    ['install', '--offline', '--no-audit', '--no-fund', '--no-package-lock', ...specs],
    app,
  );
}

beforeAll(async () => {
  readOpenArenaPk3(); // fails, never skips, without the package
  expect(existsSync(join(ROOT, 'dist', 'index.js')), 'the build (npm run build)').toBe(true);
  const pack = await run(
    'npm',
    ['pack', '--ignore-scripts', '--silent', '--pack-destination', dir],
    ROOT,
  );
  expect(pack.code, pack.stderr).toBe(0);
  tarball = join(dir, pack.stdout.trim().split('\n').pop()!);
  await exec('mkdir', ['-p', app]);
  writeFileSync(
    join(app, 'package.json'),
    JSON.stringify({ name: 'app', private: true, type: 'module' }),
  );
  const r = await install(tarball, 'three', 'fflate');
  expect(r.code, r.stderr).toBe(0);
}, 300_000);

afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('the package installed into an empty project', () => {
  it('brings a web app md3-toon, three and fflate only: no browser automation, no PNG package', () => {
    const installed = readdirSync(join(app, 'node_modules')).filter((n) => !n.startsWith('.'));
    expect(installed.sort()).toEqual(['fflate', 'md3-toon', 'three']);
    const mb = (p: string) => sizeOf(join(app, 'node_modules', p)) / 1e6;
    console.log(
      `installed: md3-toon ${mb('md3-toon').toFixed(1)} MB, three ${mb('three').toFixed(1)} MB, fflate ${mb('fflate').toFixed(2)} MB`,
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
  }, 240_000);

  it('gives a browser project the browser API and a Node project the format library', async () => {
    // three.js's types as the project would have them (linked: TypeScript follows the link to
    // this repo's copy, where their own dependencies are).
    await exec('mkdir', ['-p', join(app, 'node_modules', '@types')]);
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
    writeFileSync(
      join(app, 'tsconfig.web.json'),
      JSON.stringify({
        compilerOptions: {
          ...strict,
          module: 'ESNext',
          moduleResolution: 'Bundler',
          lib: ['ES2022', 'DOM', 'DOM.Iterable'],
        },
        files: ['web.ts'],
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
        "const m = await import('md3-toon'); console.log(typeof m.parseMD3, typeof m.loadPlayer);",
      ],
      app,
    );
    expect(runtime.stdout.trim()).toBe('function undefined');
  }, 240_000);
});
