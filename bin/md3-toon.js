#!/usr/bin/env node
// The md3-toon command. The code lives in dist/, compiled from src/ by `tsc -p tsconfig.lib.json`
// (npm's `prepare` script runs it on install; in a checkout run `npm run build:lib`).
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const entry = new URL('../dist/cli/main.js', import.meta.url);
if (!existsSync(entry)) {
  process.stderr.write(
    `md3-toon: ${fileURLToPath(entry)} is missing: build the library first with ` +
      '`npm run build:lib` (tsc -p tsconfig.lib.json)\n',
  );
  process.exit(1);
}

// A reader that stops early (`| head`) closes the pipe: that is not an error.
process.stdout.on('error', (error) => {
  if (error.code === 'EPIPE') process.exit(process.exitCode ?? 0);
  throw error;
});

// Every failure is one line and a non-zero exit, never a stack trace: what main() does not
// report itself (a bug, or an error thrown where nothing awaits it) is said here, in one line.
const internal = (error) => {
  const message = error instanceof Error ? error.message : String(error);
  // The first line, its control characters (C0, DEL, C1) as spaces.
  const line = Array.from(message.trim().split(/\r?\n/, 1)[0], (ch) => {
    const c = ch.codePointAt(0) ?? 0;
    return c < 0x20 || (c >= 0x7f && c <= 0x9f) ? ' ' : ch;
  }).join('');
  process.stderr.write(
    `md3-toon: internal error: ${line || 'no message'} (a bug: please report it)\n`,
  );
  process.exit(1);
};
process.on('uncaughtException', internal);
process.on('unhandledRejection', internal);

const { main } = await import(entry.href);
// exitCode rather than exit(): let piped output drain first.
process.exitCode = await main(process.argv.slice(2), {
  stdout: (s) => process.stdout.write(s),
  stderr: (s) => process.stderr.write(s),
  progress: process.stderr.isTTY === true,
});
