import { type ChildProcess, spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { main } from '../../src/cli/main.js';

export interface Run {
  code: number;
  stdout: string;
  stderr: string;
}

/** Runs the CLI in-process: its exit code and what it printed. */
export async function run(...argv: string[]): Promise<Run> {
  let stdout = '';
  let stderr = '';
  const code = await main(argv, {
    stdout: (s) => {
      stdout += s;
    },
    stderr: (s) => {
      stderr += s;
    },
  });
  return { code, stdout, stderr };
}

/** The real command (dist/ and dist-app/ built by `npm run build`, which the test command runs). */
export const BIN = fileURLToPath(new URL('../../bin/md3-toon.js', import.meta.url));

/** What the real command did: its exit code (null when killed), output and run time. */
export interface BinRun {
  code: number | null;
  stdout: string;
  stderr: string;
  ms: number;
}

/** Runs the real command as a user does; `during` is given the child while it runs. */
export function runBin(
  args: string[],
  options: { env?: NodeJS.ProcessEnv; during?: (child: ChildProcess) => void } = {},
): Promise<BinRun> {
  return new Promise((resolve, reject) => {
    const t0 = performance.now();
    const child = spawn(process.execPath, [BIN, ...args], { env: options.env ?? process.env });
    let stdout = '';
    let stderr = '';
    child.stdout.on('data', (d) => {
      stdout += d;
    });
    child.stderr.on('data', (d) => {
      stderr += d;
    });
    child.on('error', reject);
    child.on('close', (code) =>
      resolve({ code, stdout, stderr, ms: Math.round(performance.now() - t0) }),
    );
    options.during?.(child);
  });
}
