/** What the commands share: where they write, exit codes, targets and one-line errors. */
import { statSync } from 'node:fs';
import { open, readFile, stat } from 'node:fs/promises';
import { MD3ToonError } from '../formats/error.js';

/** Where the CLI writes. Each call is a whole chunk of text, newlines included. */
export interface CLIIO {
  stdout: (s: string) => void;
  stderr: (s: string) => void;
  /** stderr is a terminal: `render` says a progress line per picture there. */
  progress?: boolean;
}

/** Exit codes: 0 success, 1 bad input (a file that cannot be read or parsed), 2 usage error. */
export const EXIT_OK = 0;
export const EXIT_INPUT = 1;
export const EXIT_USAGE = 2;

export const PROGRAM = 'md3-toon';

/** A command-line mistake: reported with a hint, exit code 2. */
export class UsageError extends Error {}

/**
 * Where a target's model(s) live: a file or folder, or a path inside an archive or a game
 * folder (`archive` is then a .pk3 file or a folder).
 */
export type Target =
  { kind: 'file'; path: string } | { kind: 'member'; archive: string; member: string };

/**
 * Splits `archive.pk3:member` only where the part before the colon ends in ".pk3" and is an
 * existing file, or is an existing folder (`baseoa:models/players/sarge`), and only when the
 * whole argument is not itself a file or folder: so `C:\q3\pak0.pk3:x.md3` and a file named
 * `a:b.md3` both work. The leftmost such colon wins.
 *
 * @example
 * splitTarget('pak2.pk3:models/a.md3', (p) => p === 'pak2.pk3')
 * // { kind: 'member', archive: 'pak2.pk3', member: 'models/a.md3' }
 */
export function splitTarget(
  arg: string,
  isFile: (path: string) => boolean,
  isFolder: (path: string) => boolean = () => false,
): Target {
  if (isFile(arg) || isFolder(arg)) return { kind: 'file', path: arg };
  for (let i = arg.indexOf(':'); i >= 0; i = arg.indexOf(':', i + 1)) {
    const archive = arg.slice(0, i);
    if ((/\.pk3$/i.test(archive) && isFile(archive)) || (archive !== '' && isFolder(archive))) {
      const member = arg.slice(i + 1);
      return member === '' ? { kind: 'file', path: archive } : { kind: 'member', archive, member };
    }
  }
  return { kind: 'file', path: arg };
}

export function isFolderSync(path: string): boolean {
  try {
    return statSync(path).isDirectory();
  } catch {
    return false;
  }
}

export function isFileSync(path: string): boolean {
  try {
    return statSync(path).isFile();
  } catch {
    return false;
  }
}

/**
 * An error the user can act on, as one line: the message of any of the library's errors
 * ({@link MD3ToonError}), or the system's for a file that cannot be read; undefined for anything
 * else (a bug).
 */
export function userMessage(error: unknown): string | undefined {
  if (error instanceof MD3ToonError || error instanceof InputFileError) return error.message;
  if (error instanceof Error && 'code' in error) {
    switch (error.code) {
      case 'ENOENT':
        return 'no such file';
      case 'EISDIR':
        return 'is a directory, not an .md3 or .pk3 file';
      case 'EACCES':
      case 'EPERM':
        return 'permission denied';
    }
  }
  return undefined;
}

/** The most one input file may hold: Node reads no more than 2 GiB - 1 into one buffer. */
export const MAX_INPUT_BYTES = 2 ** 31 - 1;

/** An input file that is no regular file, or too big to read: said before reading a byte. */
export class InputFileError extends Error {
  override readonly name = 'InputFileError';
}

/**
 * Reads an input file whole, after checking what it is: a folder, a device (`/dev/zero`), a FIFO
 * or a file over `max` bytes is an {@link InputFileError} at once, instead of a read that never
 * ends or runs out of memory.
 */
export async function readInputFile(path: string, max = MAX_INPUT_BYTES): Promise<Uint8Array> {
  const info = await stat(path);
  if (info.isDirectory()) throw new InputFileError('is a directory, not an .md3 or .pk3 file');
  if (!info.isFile()) {
    throw new InputFileError('is not a regular file (a device, FIFO or socket): not read');
  }
  if (info.size > max) {
    throw new InputFileError(`is ${info.size} bytes, over the ${max}-byte limit: not read`);
  }
  // The Buffer's own memory, as a plain Uint8Array (new Uint8Array(buffer) would copy it all:
  // 150-250 ms of a 77 MB pack here).
  const bytes = await readFile(path);
  return new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.length);
}

export const ZIP_MAGIC = [0x50, 0x4b];
export const MD3_MAGIC = [0x49, 0x44, 0x50, 0x33];

/** An archive by name or by content; a file starting "IDP3" is a model whatever its name. */
export function isArchive(path: string, bytes: Uint8Array): boolean {
  if (startsWith(bytes, MD3_MAGIC)) return false;
  return /\.pk3$/i.test(path) || startsWith(bytes, ZIP_MAGIC);
}

/** {@link isArchive} of a file, from its first four bytes. */
export async function isArchiveFile(path: string): Promise<boolean> {
  if (!isFileSync(path)) return false;
  const head = new Uint8Array(4);
  const file = await open(path, 'r');
  try {
    await file.read(head, 0, 4, 0);
  } finally {
    await file.close();
  }
  return isArchive(path, head);
}

export function startsWith(bytes: Uint8Array, magic: readonly number[]): boolean {
  return magic.every((b, i) => bytes[i] === b);
}

/** node:util parseArgs's own errors (unknown option, missing value) are usage errors. */
export function isParseArgsError(error: unknown): error is Error {
  return (
    error instanceof TypeError &&
    'code' in error &&
    typeof error.code === 'string' &&
    error.code.startsWith('ERR_PARSE_ARGS')
  );
}

/**
 * `text` safe to print on a terminal: control characters (C0, DEL, C1) as `\xNN`, so a name in a
 * file cannot move the cursor, clear the screen or fake a line of output.
 */
export function printable(text: string): string {
  let out = '';
  for (const ch of text) {
    const c = ch.codePointAt(0) ?? 0;
    out += c < 0x20 || (c >= 0x7f && c <= 0x9f) ? `\\x${c.toString(16).padStart(2, '0')}` : ch;
  }
  return out;
}
