/**
 * A strict reader for PK3 archives: plain zip files whose entries are stored (method 0) or
 * deflated (method 8). Opening reads only the end-of-central-directory record and the central
 * directory; an entry's local header and data are touched only when it is read.
 *
 * The zip structures themselves are read in zip.ts; the error type lives in pk3-error.ts.
 */
import { inflateSync } from 'fflate';
import { crc32 } from './crc32.js';
import { messageOf } from './error.js';
import { checkedInflateAvailable, inflateRawChecked, inflateRawNative } from './inflate.js';
import { PK3Error, type PK3ErrorCode } from './pk3-error.js';
import {
  type CentralHeader,
  decodeLatin1,
  FLAG_DATA_DESCRIPTOR,
  FLAG_ENCRYPTED,
  findEocd,
  hex,
  hex32,
  LOCAL,
  LOCAL_HEADER_SIZE,
  LOCAL_SIGNATURE,
  MAX_DEFLATE_RATIO,
  METHOD_DEFLATE,
  METHOD_STORED,
  readCentralDirectory,
  readEocd,
} from './zip.js';

export { PK3Error, type PK3ErrorCode } from './pk3-error.js';

const MiB = 1024 * 1024;

/** One central directory entry. */
export interface PK3Entry {
  /** The name as stored, with its original case and slashes. */
  readonly name: string;
  /** The name as {@link normalizePK3Path} makes it: the lookup key. */
  readonly path: string;
  /** Compression method: 0 stored, 8 deflate; others are listed but cannot be read. */
  readonly method: number;
  readonly compressedSize: number;
  /** Declared uncompressed size in bytes. */
  readonly size: number;
  /** Declared CRC-32 of the uncompressed data, as an unsigned integer. */
  readonly crc32: number;
  readonly localHeaderOffset: number;
  /** The stored name ends in "/" (or "\"). */
  readonly isDirectory: boolean;
}

/** Limits that keep a hostile archive (a zip bomb) from exhausting memory. */
export interface PK3Options {
  /** Largest declared uncompressed size of one entry that may be read, in bytes. */
  maxEntrySize?: number;
  /** Most bytes that all reads from one archive may produce together, over its lifetime. */
  maxTotalInflated?: number;
  /** Most entries the central directory may hold. */
  maxEntries?: number;
}

/** Defaults of {@link PK3Options}: 256 MiB per entry, 1 GiB in all, 65535 entries. */
export const PK3_DEFAULTS: Required<PK3Options> = Object.freeze({
  maxEntrySize: 256 * MiB,
  maxTotalInflated: 1024 * MiB,
  maxEntries: 65535,
});

/**
 * The lookup key of a path, matching the engine's case-insensitive, "\"-equals-"/" comparison:
 * lowercased, backslashes turned into slashes, leading "/" and "./" removed.
 *
 * @example
 * normalizePK3Path('.\\Models\\Players\\Sarge\\LOWER.md3') // 'models/players/sarge/lower.md3'
 */
export function normalizePK3Path(path: string): string {
  let p = path.toLowerCase().replaceAll('\\', '/');
  for (;;) {
    if (p.startsWith('/')) p = p.slice(1);
    else if (p.startsWith('./')) p = p.slice(2);
    else return p;
  }
}

/** Per-entry facts the public {@link PK3Entry} does not carry. */
interface EntryMeta {
  readonly flags: number;
}

/** Bytes of an archive from offset `base` on. */
interface Window {
  readonly bytes: Uint8Array;
  readonly view: DataView;
  readonly base: number;
}

function windowOf(bytes: Uint8Array, base: number): Window {
  return { bytes, view: new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength), base };
}

function tailWindow(tail: Uint8Array, archiveSize: number): Window {
  if (!Number.isSafeInteger(archiveSize) || archiveSize < tail.length) {
    throw new RangeError(
      `pk3: archiveSize ${archiveSize} must be a whole number of bytes, at least the tail's ${tail.length}`,
    );
  }
  return windowOf(tail, archiveSize - tail.length);
}

/**
 * A PK3 archive opened over a byte buffer, which it keeps and never copies or modifies.
 *
 * @example
 * const pk3 = PK3Archive.open(bytes);
 * for (const entry of pk3.list('.md3')) parseMD3(pk3.read(entry));
 * const cfg = pk3.readText('models/players/sarge/animation.cfg');
 */
export class PK3Archive {
  /** Files and directories in central directory order, duplicates included. */
  readonly entries: readonly PK3Entry[];
  /** The archive's bytes held: all of them, or (opened by {@link openTail}) its tail. */
  readonly #window: Window;
  readonly #limits: Required<PK3Options>;
  readonly #centralOffset: number;
  readonly #byPath: Map<string, PK3Entry>;
  readonly #meta: Map<PK3Entry, EntryMeta>;
  /** Every entry's local header offset and the central directory's, sorted (for spans). */
  #starts: Float64Array | undefined;
  #bytesInflated = 0;
  readonly #failed = new Map<PK3Entry, PK3Error>();

  private constructor(
    window: Window,
    limits: Required<PK3Options>,
    centralOffset: number,
    entries: PK3Entry[],
    meta: Map<PK3Entry, EntryMeta>,
  ) {
    this.#window = window;
    this.#limits = limits;
    this.#centralOffset = centralOffset;
    this.entries = Object.freeze(entries);
    this.#meta = meta;
    // Later entries replace earlier ones with the same path, as a later pk3 overrides an earlier.
    this.#byPath = new Map(entries.map((e) => [e.path, e]));
  }

  /**
   * Reads the end-of-central-directory record and the central directory; nothing else.
   * Throws {@link PK3Error} for any malformed input, and RangeError for an option that is not a
   * non-negative number.
   */
  static open(bytes: Uint8Array, options: PK3Options = {}): PK3Archive {
    return PK3Archive.#open(windowOf(bytes, 0), options);
  }

  /**
   * Where the central directory of an archive of `archiveSize` bytes starts, from its last
   * `tail.length` bytes (at least the EOCD record): what a reader by HTTP range must fetch from
   * to {@link openTail} it.
   *
   * @throws {@link PK3Error} when the tail holds no valid EOCD record
   */
  static directoryStart(tail: Uint8Array, archiveSize: number, options: PK3Options = {}): number {
    const window = tailWindow(tail, archiveSize);
    const eocd = findEocd(tail, window.view);
    return readEocd(window.view, eocd, resolveLimits(options).maxEntries, window.base).offset;
  }

  /**
   * Opens an archive of `archiveSize` bytes from its tail, the central directory included (see
   * {@link directoryStart}), as a reader by HTTP range does: the entries are listed at once, and
   * each is read with the bytes of its {@link span}, fetched by the caller, given to
   * {@link read}. Checks as {@link open} does.
   *
   * @throws {@link PK3Error} `TRUNCATED` when the tail starts after the central directory
   */
  static openTail(tail: Uint8Array, archiveSize: number, options: PK3Options = {}): PK3Archive {
    return PK3Archive.#open(tailWindow(tail, archiveSize), options);
  }

  static #open(window: Window, options: PK3Options): PK3Archive {
    const limits = resolveLimits(options);
    const { bytes, view, base } = window;
    const eocd = findEocd(bytes, view);
    const dir = readEocd(view, eocd, limits.maxEntries, base);
    if (dir.offset < base) {
      throw new PK3Error(
        'TRUNCATED',
        `the central directory starts at offset ${hex(dir.offset)}, before the bytes read (from ${hex(base)})`,
        { offset: dir.offset },
      );
    }
    const entries: PK3Entry[] = [];
    const meta = new Map<PK3Entry, EntryMeta>();
    for (const header of readCentralDirectory(bytes, view, dir, base)) {
      const entry = toEntry(header);
      entries.push(entry);
      meta.set(entry, { flags: header.flags });
    }
    return new PK3Archive(window, limits, dir.offset, entries, meta);
  }

  /** True when only the archive's tail is held ({@link openTail}): reads need their spans. */
  get partial(): boolean {
    return this.#window.base > 0;
  }

  /**
   * The byte range `[start, end)` of the archive that holds an entry's local header and data:
   * from its local header to the next one (or to the central directory). A reader by range
   * fetches it and gives it to {@link read}.
   */
  span(pathOrEntry: string | PK3Entry): { start: number; end: number } {
    const entry = this.#resolve(pathOrEntry);
    if (this.#starts === undefined) {
      const starts = new Float64Array(this.entries.length + 1);
      this.entries.forEach((e, i) => {
        starts[i] = e.localHeaderOffset;
      });
      starts[this.entries.length] = this.#centralOffset;
      this.#starts = starts.sort();
    }
    const starts = this.#starts;
    const start = entry.localHeaderOffset;
    // The first start past this one (entries may share an offset only in a hostile archive).
    let lo = 0;
    let hi = starts.length - 1;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (starts[mid] <= start) lo = mid + 1;
      else hi = mid;
    }
    return { start, end: Math.max(start, starts[lo]) };
  }

  /**
   * Bytes inflated so far, counted against `maxTotalInflated`: what successful reads produced,
   * and the declared size of each entry whose stream was inflated and then refused (a corrupt
   * stream, a wrong length, a bad CRC). Such an entry is refused again at once, with the same
   * error, and not counted twice.
   */
  get bytesInflated(): number {
    return this.#bytesInflated;
  }

  /** The entry at `path`, case-insensitively and with "\" equal to "/". */
  get(path: string): PK3Entry | undefined {
    return this.#byPath.get(normalizePK3Path(path));
  }

  has(path: string): boolean {
    return this.#byPath.has(normalizePK3Path(path));
  }

  /**
   * Files (not directories) that lookup finds, in central directory order, optionally only those
   * whose path ends in `extension` (case-insensitive; "md3" and ".md3" are the same).
   */
  list(extension?: string): PK3Entry[] {
    let suffix: string | undefined;
    if (extension !== undefined) {
      const ext = extension.toLowerCase();
      suffix = ext.startsWith('.') ? ext : `.${ext}`;
    }
    return this.entries.filter(
      (e) =>
        !e.isDirectory &&
        this.#byPath.get(e.path) === e &&
        (suffix === undefined || e.path.endsWith(suffix)),
    );
  }

  /**
   * Inflates an entry now and returns its bytes in a new buffer, after checking its local header,
   * its length against the declared size and its CRC-32. An archive opened by {@link openTail}
   * reads from `span`, the bytes of the entry's {@link span} (`TRUNCATED` without them).
   */
  read(pathOrEntry: string | PK3Entry, span?: Uint8Array): Uint8Array {
    return this.#read(this.#resolve(pathOrEntry), span, undefined);
  }

  /**
   * {@link read}, with a deflated entry inflated by the platform's native inflater (Node's zlib,
   * or DecompressionStream: several times fflate's speed) where there is one; in a browser its
   * size and CRC-32 are checked by that inflater too ({@link inflateRawChecked}). The checks,
   * limits, bytes and errors are {@link read}'s: a stream the native inflater refuses is
   * inflated again by fflate, whose verdict and message stand.
   */
  async readAsync(pathOrEntry: string | PK3Entry, span?: Uint8Array): Promise<Uint8Array> {
    const entry = this.#resolve(pathOrEntry);
    let inflated: Uint8Array | undefined;
    if (entry.method === METHOD_DEFLATE && !this.#failed.has(entry)) {
      let data: Uint8Array | undefined;
      try {
        data = this.#locate(entry, this.#windowFor(entry, span));
      } catch {
        // #read below fails the same way, and keeps the failure.
      }
      if (data !== undefined && checkedInflateAvailable()) {
        // Its size and CRC-32 checked by the platform's zlib; anything else read by fflate below,
        // which says what is wrong.
        const checked = await inflateRawChecked(data, entry.size, entry.crc32);
        if (checked) return this.#read(entry, span, checked, true);
      } else if (data !== undefined) {
        inflated = await inflateRawNative(data, entry.size + 1);
      }
    }
    return this.#read(entry, span, inflated);
  }

  #windowFor(entry: PK3Entry, span: Uint8Array | undefined): Window {
    return span === undefined ? this.#window : windowOf(span, entry.localHeaderOffset);
  }

  /**
   * `inflated`: the entry's stream inflated already (at most size + 1 bytes), or undefined;
   * `checked`: its size and CRC-32 are checked already.
   */
  #read(
    entry: PK3Entry,
    span: Uint8Array | undefined,
    inflated: Uint8Array | undefined,
    checked = false,
  ) {
    // An entry's bytes never change: one that failed fails again, at no cost the second time.
    const failed = this.#failed.get(entry);
    if (failed !== undefined) throw failed;
    const window = this.#windowFor(entry, span);
    let inflating = false;
    try {
      const data = this.#extract(entry, window, inflated, checked, () => {
        inflating = true;
      });
      this.#bytesInflated += data.length;
      return data;
    } catch (error) {
      // Past the limit, or bytes not given (a span): the entry itself may be sound.
      if (error instanceof PK3Error && error.code !== 'TOTAL_LIMIT' && error.code !== 'TRUNCATED') {
        this.#failed.set(entry, error);
        // A stream inflated and then refused (corrupt, too long, a bad CRC) cost its work too.
        if (inflating) this.#bytesInflated += entry.size;
      }
      throw error;
    }
  }

  /** The error an earlier {@link read} of `entry` failed with, which a new read throws at once. */
  failure(entry: PK3Entry): PK3Error | undefined {
    return this.#failed.get(entry);
  }

  /**
   * {@link read}, decoded as latin1: one character per byte, never lossy and never failing.
   * Quake's text files are ASCII and the engine parses them as bytes, which this matches.
   */
  readText(pathOrEntry: string | PK3Entry): string {
    return decodeLatin1(this.read(pathOrEntry));
  }

  #resolve(pathOrEntry: string | PK3Entry): PK3Entry {
    if (typeof pathOrEntry !== 'string') {
      if (this.#meta.has(pathOrEntry)) return pathOrEntry;
      throw new PK3Error('NOT_FOUND', 'is not an entry of this archive', {
        file: pathOrEntry.name,
      });
    }
    const entry = this.get(pathOrEntry);
    if (entry === undefined) {
      throw new PK3Error('NOT_FOUND', 'not found in the archive', { file: pathOrEntry });
    }
    return entry;
  }

  #extract(
    entry: PK3Entry,
    window: Window,
    given: Uint8Array | undefined,
    checked: boolean,
    inflating: () => void,
  ): Uint8Array {
    const data = this.#locate(entry, window);
    // Where the stream starts in the archive, for INFLATE_FAILED's offset.
    const start = window.base + data.byteOffset - window.bytes.byteOffset;
    const fail = (
      code: PK3ErrorCode,
      message: string,
      offset = entry.localHeaderOffset,
    ): PK3Error => new PK3Error(code, message, { file: entry.name, offset });
    const where = `(local header at offset ${hex(entry.localHeaderOffset)})`;
    inflating();
    let out: Uint8Array;
    if (entry.method === METHOD_STORED) {
      out = data.slice();
    } else {
      // One spare byte: fflate stops silently when a caller's buffer is full, so a stream that
      // inflates to more than declared shows up only as filling the spare byte.
      let inflated: Uint8Array;
      try {
        inflated = given ?? inflateSync(data, { out: new Uint8Array(entry.size + 1) });
      } catch (e) {
        throw fail('INFLATE_FAILED', `deflate stream is corrupt: ${messageOf(e)} ${where}`, start);
      }
      if (inflated.length !== entry.size) {
        const got = inflated.length > entry.size ? 'more than' : `${inflated.length}, not`;
        throw fail('SIZE_MISMATCH', `inflates to ${got} the ${entry.size} bytes declared ${where}`);
      }
      out = inflated.subarray(0, entry.size);
    }
    const crc = checked ? entry.crc32 : crc32(out);
    if (crc !== entry.crc32) {
      throw fail(
        'CRC_MISMATCH',
        `CRC-32 is ${hex32(crc)}, central directory says ${hex32(entry.crc32)} ${where}`,
      );
    }
    return out;
  }

  /** The entry's checks before its stream is read; its stored or deflated bytes. */
  #locate(entry: PK3Entry, window: Window): Uint8Array {
    const { flags } = this.#meta.get(entry)!;
    const at = entry.localHeaderOffset;
    const fail = (code: PK3ErrorCode, message: string, offset = at): PK3Error =>
      new PK3Error(code, message, { file: entry.name, offset });
    const where = `(local header at offset ${hex(at)})`;

    if (entry.isDirectory) throw fail('IS_DIRECTORY', 'is a directory, not a file');
    if (flags & FLAG_ENCRYPTED) throw fail('ENCRYPTED', 'is encrypted, which PK3 does not allow');
    if (entry.method !== METHOD_STORED && entry.method !== METHOD_DEFLATE) {
      throw fail(
        'UNSUPPORTED_METHOD',
        `compression method ${entry.method} is not supported (only 0 stored and 8 deflate)`,
      );
    }
    const { maxEntrySize, maxTotalInflated } = this.#limits;
    if (entry.size > maxEntrySize) {
      throw fail(
        'ENTRY_TOO_LARGE',
        `declares ${entry.size} bytes uncompressed, over the maxEntrySize limit of ${maxEntrySize}`,
      );
    }
    if (this.#bytesInflated + entry.size > maxTotalInflated) {
      throw fail(
        'TOTAL_LIMIT',
        `reading its ${entry.size} bytes after ${this.#bytesInflated} already inflated would pass ` +
          `the maxTotalInflated limit of ${maxTotalInflated}`,
      );
    }
    if (entry.method === METHOD_STORED && entry.compressedSize !== entry.size) {
      throw fail(
        'SIZE_MISMATCH',
        `is stored but its compressed size ${entry.compressedSize} differs from its size ${entry.size}`,
      );
    }
    if (entry.method === METHOD_DEFLATE && entry.size > entry.compressedSize * MAX_DEFLATE_RATIO) {
      throw fail(
        'SIZE_MISMATCH',
        `declares ${entry.size} bytes, more than ${entry.compressedSize} deflated bytes can hold`,
      );
    }

    const start = this.#checkLocalHeader(entry, flags, window, fail, where);
    return window.bytes.subarray(start - window.base, start - window.base + entry.compressedSize);
  }

  /** Checks the local header against the central one, and returns where the data starts. */
  #checkLocalHeader(
    entry: PK3Entry,
    centralFlags: number,
    window: Window,
    fail: (code: PK3ErrorCode, message: string, offset?: number) => PK3Error,
    where: string,
  ): number {
    const { view, base } = window;
    const at = entry.localHeaderOffset - base;
    // open() checked that the header and data fit before the central directory; a span or a
    // tail may not hold them.
    if (at < 0 || at + LOCAL_HEADER_SIZE > window.bytes.length) {
      throw fail('TRUNCATED', `the local header is not among the bytes read ${where}`);
    }
    if (view.getUint32(at, true) !== LOCAL_SIGNATURE) {
      throw fail('BAD_LOCAL_HEADER', `no local header signature ${where}`);
    }
    const flags = view.getUint16(at + LOCAL.flags, true);
    if (flags & FLAG_ENCRYPTED) throw fail('ENCRYPTED', `local header says encrypted ${where}`);
    const method = view.getUint16(at + LOCAL.method, true);
    if (method !== entry.method) {
      throw fail(
        'BAD_LOCAL_HEADER',
        `local header says method ${method}, central directory says ${entry.method} ${where}`,
      );
    }
    // ioquake3's unzip.c (unz64local_CheckCurrentFileCoherencyHeader) refuses the same mismatches.
    if (!(centralFlags & FLAG_DATA_DESCRIPTOR)) {
      const fields = [
        ['CRC-32', LOCAL.crc32, entry.crc32],
        ['compressed size', LOCAL.compressedSize, entry.compressedSize],
        ['size', LOCAL.size, entry.size],
      ] as const;
      for (const [label, field, central] of fields) {
        const local = view.getUint32(at + field, true);
        if (local !== central) {
          throw fail(
            'BAD_LOCAL_HEADER',
            `local header says ${label} ${local}, central directory says ${central} ${where}`,
            base + at + field,
          );
        }
      }
    }
    const start =
      entry.localHeaderOffset +
      LOCAL_HEADER_SIZE +
      view.getUint16(at + LOCAL.nameLength, true) +
      view.getUint16(at + LOCAL.extraLength, true);
    if (start + entry.compressedSize > this.#centralOffset) {
      throw fail(
        'BAD_LOCAL_HEADER',
        `${entry.compressedSize} bytes of data from offset ${hex(start)} run into the central ` +
          `directory at ${hex(this.#centralOffset)} ${where}`,
      );
    }
    if (start + entry.compressedSize > base + window.bytes.length) {
      throw fail('TRUNCATED', `the entry's data is not among the bytes read ${where}`);
    }
    return start;
  }
}

/**
 * {@link PK3Archive.open}, as a function.
 *
 * @example
 * const pk3 = openPK3(new Uint8Array(await file.arrayBuffer()), { maxEntrySize: 64 * 1024 * 1024 });
 */
export function openPK3(bytes: Uint8Array, options?: PK3Options): PK3Archive {
  return PK3Archive.open(bytes, options);
}

function resolveLimits(options: PK3Options): Required<PK3Options> {
  const limits = { ...PK3_DEFAULTS };
  for (const key of Object.keys(PK3_DEFAULTS) as (keyof PK3Options)[]) {
    const value = options[key];
    if (value === undefined) continue;
    if (typeof value !== 'number' || Number.isNaN(value) || value < 0) {
      throw new RangeError(`pk3: option ${key} must be a non-negative number, got ${value}`);
    }
    limits[key] = value;
  }
  return limits;
}

/** The public, frozen entry of a central directory header, with its lookup key. */
function toEntry(header: CentralHeader): PK3Entry {
  const path = normalizePK3Path(header.name);
  return Object.freeze({
    name: header.name,
    path,
    method: header.method,
    compressedSize: header.compressedSize,
    size: header.size,
    crc32: header.crc32,
    localHeaderOffset: header.localHeaderOffset,
    isDirectory: path.endsWith('/'),
  });
}
