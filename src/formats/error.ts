/**
 * The base of every error md3-toon throws for content it cannot show: {@link MD3ToonError}, its
 * {@link MD3ToonErrorCategory}, and {@link messageOf} for reporting anything thrown.
 */

/**
 * What kind of failure an {@link MD3ToonError} is, for a caller that handles kinds rather than
 * codes (the `<md3-viewer>` element maps these to its own error codes):
 * - `parse`: bytes or text that are malformed, or hold values the engine refuses or misreads (a
 *   truncated MD3, a bad CRC, an animation row with too few numbers, a name too long, a LOD
 *   level the three parts do not all have);
 * - `unsupported`: a well-formed file using a feature of its format that is not read here (nor,
 *   mostly, by the engine): zip64, an encrypted entry, a compression method other than deflate,
 *   a colour-mapped TGA, an image in none of the formats read;
 * - `limit`: over a size limit this library applies so that hostile input cannot exhaust memory
 *   (`maxEntrySize`, `maxTotalInflated`, `maxEntries`, the image limits): raise it to read the file;
 * - `not-found`: no such file, archive entry, player, skin or model in the content;
 * - `io`: the bytes could not be had: a network error, an HTTP error status, a reader that failed;
 * - `input`: the caller passed what cannot be used: not bytes, a URL of no kind read here, a
 *   loose file with no contents, an inconsistent model to write.
 */
export type MD3ToonErrorCategory = 'parse' | 'unsupported' | 'limit' | 'not-found' | 'io' | 'input';

/** What every {@link MD3ToonError} subclass's constructor takes after its code and message. */
export interface MD3ToonErrorOptions {
  /** The file at fault as the caller named it: a path, an archive entry, a URL. */
  readonly file?: string | undefined;
  /** Byte offset in the file of the structure at fault. */
  readonly offset?: number | undefined;
  /** What led to this error (the standard ES2022 `Error.cause`). */
  readonly cause?: unknown;
}

/**
 * The base of md3-toon's error classes: `MD3Error`, `PK3Error`, `Q3TextError`, `ImageError`,
 * `VFSError`, and in the three.js and browser parts `PlayerError` and `RemoteError`. Each subclass narrows `code` to its own stable codes and gives each code one
 * {@link MD3ToonErrorCategory} (its static `categories` table). Every subclass is constructed
 * the same way: `new XError(code, message, { file, offset, cause, ...its own })`, where
 * `message` says what is wrong and the class prefixes where (file, entry, line, offset).
 *
 * @example
 * try { await loadPlayer(content, 'sarge') }
 * catch (e) {
 *   if (e instanceof MD3ToonError && e.category === 'not-found') showPicker();
 *   else throw e;
 * }
 */
export abstract class MD3ToonError<Code extends string = string> extends Error {
  /** Stable: match on this (or on `category`), not on the message. */
  readonly code: Code;
  readonly category: MD3ToonErrorCategory;
  /** The file at fault as the caller named it; undefined when none was named. */
  readonly file: string | undefined;
  /** Byte offset in the file of the structure at fault; -1 where none applies. */
  readonly offset: number;
  /** What is wrong: the message without where it happened (file, entry, line, offset). */
  readonly detail: string;

  /**
   * @param message - the whole message as users read it, where first
   * @param detail - the subclass's `message` argument: what is wrong
   */
  protected constructor(
    code: Code,
    category: MD3ToonErrorCategory,
    message: string,
    detail: string,
    options: MD3ToonErrorOptions,
  ) {
    super(message, options.cause === undefined ? undefined : { cause: options.cause });
    this.code = code;
    this.category = category;
    this.file = options.file;
    this.offset = options.offset ?? -1;
    this.detail = detail;
  }
}

/**
 * The message of anything thrown: an Error's `message`, else the value as a string.
 *
 * @example
 * catch (e) { status.textContent = messageOf(e) }
 */
export function messageOf(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}

/** " (offset 0x1c)" for a known offset, "" for -1. */
export function offsetSuffix(offset: number): string {
  return offset >= 0 ? ` (offset 0x${offset.toString(16)})` : '';
}
