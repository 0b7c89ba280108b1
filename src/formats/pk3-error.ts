/** The typed error of the PK3 reader and its stable codes. */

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
 * archive of the structure at fault (-1 where none applies); `entry` is the entry's stored name
 * when one is concerned.
 *
 * @example
 * try { archive.read('models/players/sarge/lower.md3') }
 * catch (e) { if (e instanceof PK3Error && e.code === 'CRC_MISMATCH') … }
 */
export class PK3Error extends Error {
  override readonly name = 'PK3Error';
  readonly code: PK3ErrorCode;
  readonly offset: number;
  readonly entry: string | undefined;

  constructor(code: PK3ErrorCode, message: string, offset: number, entry?: string) {
    super(`pk3: ${entry === undefined ? '' : `entry "${entry}": `}${message}`);
    this.code = code;
    this.offset = offset;
    this.entry = entry;
  }
}
