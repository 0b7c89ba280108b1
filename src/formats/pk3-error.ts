/** The typed error of the PK3 reader and its stable codes. */
import { MD3ToonError, type MD3ToonErrorCategory, type MD3ToonErrorOptions } from './error.js';

/** Stable codes of {@link PK3Error}: match on these, not on messages. */
export type PK3ErrorCode =
  /** No end-of-central-directory record: not a zip file. */
  | 'NOT_ZIP'
  /** The buffer ends before a structure the archive declares. */
  | 'TRUNCATED'
  /** The EOCD or a central directory header is inconsistent or points outside the archive. */
  | 'BAD_CENTRAL_DIRECTORY'
  /** An entry's local header is missing or disagrees with its central directory header. */
  | 'BAD_LOCAL_HEADER'
  /** Compression method other than stored (0) or deflate (8). */
  | 'UNSUPPORTED_METHOD'
  /** General-purpose flag bit 0 is set. */
  | 'ENCRYPTED'
  /** The archive or an entry needs zip64 records. */
  | 'ZIP64'
  /** No entry has that path. */
  | 'NOT_FOUND'
  /** The entry is a directory and has no contents to read. */
  | 'IS_DIRECTORY'
  /** The data is not as long as the declared uncompressed size. */
  | 'SIZE_MISMATCH'
  /** The data's CRC-32 differs from the central directory's. */
  | 'CRC_MISMATCH'
  /** The deflate stream is corrupt. */
  | 'INFLATE_FAILED'
  /** The entry declares more than `maxEntrySize` bytes. */
  | 'ENTRY_TOO_LARGE'
  /** Reading the entry would take the archive past `maxTotalInflated` bytes. */
  | 'TOTAL_LIMIT'
  /** The archive has more than `maxEntries` entries. */
  | 'TOO_MANY_ENTRIES';

/**
 * The one error the PK3 reader throws, whatever the input. `offset` is the byte offset in the
 * archive of the structure at fault (-1 where none applies); `file` (also `entry`) is the entry's
 * stored name when one is concerned, undefined for a fault of the archive as a whole.
 *
 * @example
 * try { archive.read('models/players/sarge/lower.md3') }
 * catch (e) { if (e instanceof PK3Error && e.code === 'CRC_MISMATCH') … }
 * // e.message: 'pk3: entry "models/players/sarge/lower.md3": CRC-32 is 0x…, central directory
 * //             says 0x… (local header at offset 0x…)'
 */
export class PK3Error extends MD3ToonError<PK3ErrorCode> {
  /** Each code's category. */
  static readonly categories: Readonly<Record<PK3ErrorCode, MD3ToonErrorCategory>> = Object.freeze({
    NOT_ZIP: 'parse',
    TRUNCATED: 'parse',
    BAD_CENTRAL_DIRECTORY: 'parse',
    BAD_LOCAL_HEADER: 'parse',
    UNSUPPORTED_METHOD: 'unsupported',
    ENCRYPTED: 'unsupported',
    ZIP64: 'unsupported',
    NOT_FOUND: 'not-found',
    IS_DIRECTORY: 'not-found',
    SIZE_MISMATCH: 'parse',
    CRC_MISMATCH: 'parse',
    INFLATE_FAILED: 'parse',
    ENTRY_TOO_LARGE: 'limit',
    TOTAL_LIMIT: 'limit',
    TOO_MANY_ENTRIES: 'limit',
  });

  override readonly name = 'PK3Error';

  /** `options.file`: the entry's stored name, when one is concerned. */
  constructor(code: PK3ErrorCode, message: string, options: MD3ToonErrorOptions = {}) {
    const { file } = options;
    super(
      code,
      PK3Error.categories[code],
      `pk3: ${file === undefined ? '' : `entry "${file}": `}${message}`,
      message,
      options,
    );
  }

  /** The entry's stored name when one is concerned: the same as `file`. */
  get entry(): string | undefined {
    return this.file;
  }
}
