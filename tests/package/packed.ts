/**
 * md3-toon as users install it, for the package tests: the packed tarball (`npm pack`, of the
 * build `npm test` made) installed into an empty project from npm's cache.
 */
import { execFile } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';
import { expect } from 'vitest';

export const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const exec = promisify(execFile);

export interface Result {
  code: number;
  stdout: string;
  stderr: string;
}

/** `command args` in `cwd`, its exit code and output (never throws for a failed command). */
export async function run(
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

/** A temporary folder with the tarball in it and an empty project, `app`, beside it. */
export interface Packed {
  dir: string;
  app: string;
  tarball: string;
}

/**
 * `npm install --prefer-offline` in the app folder: from npm's cache where it has them, else
 * the registry. (`npm ci` caches the tarballs of the lockfile, not the registry's documents
 * that name a package's versions: `--offline` failed on a machine whose cache only `npm ci` had
 * filled, ENOTCACHED for fflate.)
 */
export function install(app: string, ...specs: string[]): Promise<Result> {
  return run(
    'npm',
    ['install', '--prefer-offline', '--no-audit', '--no-fund', '--no-package-lock', ...specs],
    app,
  );
}

/** Packs the build and installs it, with three and fflate, into a fresh empty project. */
export async function installPacked(prefix: string): Promise<Packed> {
  expect(existsSync(join(ROOT, 'dist', 'index.js')), 'the build (npm run build)').toBe(true);
  const dir = mkdtempSync(join(tmpdir(), prefix));
  const pack = await run(
    'npm',
    ['pack', '--ignore-scripts', '--silent', '--pack-destination', dir],
    ROOT,
  );
  expect(pack.code, pack.stderr).toBe(0);
  const tarball = join(dir, pack.stdout.trim().split('\n').pop()!);
  const app = join(dir, 'app');
  mkdirSync(app);
  writeFileSync(
    join(app, 'package.json'),
    JSON.stringify({ name: 'app', private: true, type: 'module' }),
  );
  const r = await install(app, tarball, 'three', 'fflate');
  expect(r.code, r.stderr).toBe(0);
  return { dir, app, tarball };
}
