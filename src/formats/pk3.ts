/**
 * A strict reader for PK3 archives: plain zip files whose entries are stored (method 0) or
 * deflated (method 8). Opening reads only the end-of-central-directory record and the central
 * directory; an entry's local header and data are touched only when it is read.
 *
 * Layout: PKWARE APPNOTE.TXT 6.3.10, sections 4.3.7 (local header), 4.3.12 (central directory)
 * and 4.3.16 (end of central directory).
 */
import { inflateSync } from 'fflate';

/** "PK\x05\x06" read as a little-endian uint32. */
const EOCD_SIGNATURE = 0x06054b50;
/** "PK\x06\x07": the zip64 end-of-central-directory locator, which sits just before the EOCD. */
const ZIP64_LOCATOR_SIGNATURE = 0x07064b50;
/** "PK\x01\x02" */
const CENTRAL_SIGNATURE = 0x02014b50;
/** "PK\x03\x04" */
const LOCAL_SIGNATURE = 0x04034b50;

const EOCD_SIZE = 22;
const ZIP64_LOCATOR_SIZE = 20;
const CENTRAL_HEADER_SIZE = 46;
const LOCAL_HEADER_SIZE = 30;
/** The EOCD comment length is a uint16, so the record starts at most this far before the end. */
const MAX_COMMENT_SIZE = 0xffff;

/** End-of-central-directory field offsets. */
const EOCD = {
  disk: 4,
  centralDisk: 6,
  entriesOnDisk: 8,
  entries: 10,
  centralSize: 12,
  centralOffset: 16,
  commentLength: 20,
} as const;

/** Central directory header field offsets. */
const CENTRAL = {
  flags: 8,
  method: 10,
  crc32: 16,
  compressedSize: 20,
  size: 24,
  nameLength: 28,
  extraLength: 30,
  commentLength: 32,
  diskStart: 34,
  localHeaderOffset: 42,
} as const;

/** Local file header field offsets. */
const LOCAL = {
  flags: 6,
  method: 8,
  crc32: 14,
  compressedSize: 18,
  size: 22,
  nameLength: 26,
  extraLength: 28,
} as const;

const METHOD_STORED = 0;
const METHOD_DEFLATE = 8;
const FLAG_ENCRYPTED = 0x0001;
/** Sizes and CRC are zero in the local header and follow the data instead. */
const FLAG_DATA_DESCRIPTOR = 0x0008;
const FLAG_UTF8 = 0x0800;
/** A 32-bit field with this value means "see the zip64 extra field". */
const ZIP64_MARKER_32 = 0xffffffff;
const ZIP64_MARKER_16 = 0xffff;
/**
 * Deflate's best case is a 258-byte match coded in 1 bit of length code and 1 bit of distance
 * code, so no stream inflates to more than 1032 times its size; larger declarations are lies.
 */
const MAX_DEFLATE_RATIO = 1032;
const MiB = 1024 * 1024;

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
  readonly #bytes: Uint8Array;
  readonly #view: DataView;
  readonly #limits: Required<PK3Options>;
  readonly #centralOffset: number;
  readonly #byPath: Map<string, PK3Entry>;
  readonly #meta: Map<PK3Entry, EntryMeta>;
  #bytesInflated = 0;

  private constructor(
    bytes: Uint8Array,
    view: DataView,
    limits: Required<PK3Options>,
    centralOffset: number,
    entries: PK3Entry[],
    meta: Map<PK3Entry, EntryMeta>,
  ) {
    this.#bytes = bytes;
    this.#view = view;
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
    const limits = resolveLimits(options);
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const eocd = findEocd(bytes, view);
    const dir = readEocd(view, eocd, limits);
    const meta = new Map<PK3Entry, EntryMeta>();
    const entries = readCentralDirectory(bytes, view, dir, meta);
    return new PK3Archive(bytes, view, limits, dir.offset, entries, meta);
  }

  /** Bytes produced by successful reads so far, counted against `maxTotalInflated`. */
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
   * its length against the declared size and its CRC-32.
   */
  read(pathOrEntry: string | PK3Entry): Uint8Array {
    const entry = this.#resolve(pathOrEntry);
    const data = this.#extract(entry);
    this.#bytesInflated += data.length;
    return data;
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
      throw new PK3Error('NOT_FOUND', 'is not an entry of this archive', -1, pathOrEntry.name);
    }
    const entry = this.get(pathOrEntry);
    if (entry === undefined) {
      throw new PK3Error('NOT_FOUND', 'not found in the archive', -1, pathOrEntry);
    }
    return entry;
  }

  #extract(entry: PK3Entry): Uint8Array {
    const { flags } = this.#meta.get(entry)!;
    const at = entry.localHeaderOffset;
    const fail = (code: PK3ErrorCode, message: string, offset = at): PK3Error =>
      new PK3Error(code, message, offset, entry.name);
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

    const start = this.#checkLocalHeader(entry, flags, fail, where);
    const data = this.#bytes.subarray(start, start + entry.compressedSize);
    let out: Uint8Array;
    if (entry.method === METHOD_STORED) {
      out = data.slice();
    } else {
      // One spare byte: fflate stops silently when a caller's buffer is full, so a stream that
      // inflates to more than declared shows up only as filling the spare byte.
      let inflated: Uint8Array;
      try {
        inflated = inflateSync(data, { out: new Uint8Array(entry.size + 1) });
      } catch (e) {
        const reason = e instanceof Error ? e.message : String(e);
        throw fail('INFLATE_FAILED', `deflate stream is corrupt: ${reason} ${where}`, start);
      }
      if (inflated.length !== entry.size) {
        const got = inflated.length > entry.size ? 'more than' : `${inflated.length}, not`;
        throw fail('SIZE_MISMATCH', `inflates to ${got} the ${entry.size} bytes declared ${where}`);
      }
      out = inflated.subarray(0, entry.size);
    }
    const crc = crc32(out);
    if (crc !== entry.crc32) {
      throw fail(
        'CRC_MISMATCH',
        `CRC-32 is ${hex32(crc)}, central directory says ${hex32(entry.crc32)} ${where}`,
      );
    }
    return out;
  }

  /** Checks the local header against the central one, and returns where the data starts. */
  #checkLocalHeader(
    entry: PK3Entry,
    centralFlags: number,
    fail: (code: PK3ErrorCode, message: string, offset?: number) => PK3Error,
    where: string,
  ): number {
    const view = this.#view;
    const at = entry.localHeaderOffset;
    // open() checked that the header and data fit before the central directory.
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
            at + field,
          );
        }
      }
    }
    const start =
      at +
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

interface CentralDirectory {
  readonly offset: number;
  readonly size: number;
  readonly count: number;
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

/** Finds the EOCD record, scanning back over at most a maximal comment. */
function findEocd(bytes: Uint8Array, view: DataView): number {
  const last = bytes.length - EOCD_SIZE;
  const first = Math.max(0, last - MAX_COMMENT_SIZE);
  let fitting = -1;
  for (let pos = last; pos >= first; pos--) {
    if (bytes[pos] !== 0x50 || view.getUint32(pos, true) !== EOCD_SIGNATURE) continue;
    const end = pos + EOCD_SIZE + view.getUint16(pos + EOCD.commentLength, true);
    // A signature whose comment ends exactly at the end of the buffer cannot be comment text.
    if (end === bytes.length) return pos;
    if (end < bytes.length && fitting < 0) fitting = pos;
  }
  if (fitting >= 0) return fitting;
  if (bytes.length >= 4 && view.getUint32(0, true) === LOCAL_SIGNATURE) {
    throw new PK3Error(
      'TRUNCATED',
      'starts like a zip but has no end-of-central-directory record',
      -1,
    );
  }
  throw new PK3Error('NOT_ZIP', 'not a zip archive: no end-of-central-directory record', -1);
}

function readEocd(view: DataView, eocd: number, limits: Required<PK3Options>): CentralDirectory {
  const u16 = (field: number): number => view.getUint16(eocd + field, true);
  const u32 = (field: number): number => view.getUint32(eocd + field, true);
  const count = u16(EOCD.entries);
  const size = u32(EOCD.centralSize);
  const offset = u32(EOCD.centralOffset);
  const at = ` (end-of-central-directory record at offset ${hex(eocd)})`;
  const hasLocator =
    eocd >= ZIP64_LOCATOR_SIZE &&
    view.getUint32(eocd - ZIP64_LOCATOR_SIZE, true) === ZIP64_LOCATOR_SIGNATURE;
  if (hasLocator || size === ZIP64_MARKER_32 || offset === ZIP64_MARKER_32) {
    throw new PK3Error('ZIP64', `zip64 not supported${at}`, eocd);
  }
  if (u16(EOCD.disk) !== 0 || u16(EOCD.centralDisk) !== 0 || u16(EOCD.entriesOnDisk) !== count) {
    throw new PK3Error('BAD_CENTRAL_DIRECTORY', `multi-disk archives are not supported${at}`, eocd);
  }
  if (count > limits.maxEntries) {
    throw new PK3Error(
      'TOO_MANY_ENTRIES',
      `${count} entries, over the maxEntries limit of ${limits.maxEntries}${at}`,
      eocd,
    );
  }
  if (offset + size > eocd) {
    throw new PK3Error(
      'BAD_CENTRAL_DIRECTORY',
      `central directory (${size} bytes at offset ${hex(offset)}) runs past the end record${at}`,
      eocd,
    );
  }
  if (count * CENTRAL_HEADER_SIZE > size) {
    throw new PK3Error(
      'BAD_CENTRAL_DIRECTORY',
      `${count} entries cannot fit in a central directory of ${size} bytes${at}`,
      eocd,
    );
  }
  return { offset, size, count };
}

const utf8 = new TextDecoder('utf-8');

function readCentralDirectory(
  bytes: Uint8Array,
  view: DataView,
  dir: CentralDirectory,
  meta: Map<PK3Entry, EntryMeta>,
): PK3Entry[] {
  const end = dir.offset + dir.size;
  const entries: PK3Entry[] = [];
  let pos = dir.offset;
  for (let i = 0; i < dir.count; i++) {
    const bad = (message: string, code: PK3ErrorCode = 'BAD_CENTRAL_DIRECTORY'): PK3Error =>
      new PK3Error(code, `central directory entry #${i} at offset ${hex(pos)}: ${message}`, pos);
    if (pos + CENTRAL_HEADER_SIZE > end) throw bad('runs past the end of the central directory');
    if (view.getUint32(pos, true) !== CENTRAL_SIGNATURE) throw bad('no header signature');
    const u16 = (field: number): number => view.getUint16(pos + field, true);
    const u32 = (field: number): number => view.getUint32(pos + field, true);
    const nameLength = u16(CENTRAL.nameLength);
    const next = pos + CENTRAL_HEADER_SIZE + nameLength + u16(CENTRAL.extraLength);
    const recordEnd = next + u16(CENTRAL.commentLength);
    if (recordEnd > end) throw bad('name, extra field or comment runs past the central directory');
    const compressedSize = u32(CENTRAL.compressedSize);
    const size = u32(CENTRAL.size);
    const localHeaderOffset = u32(CENTRAL.localHeaderOffset);
    const diskStart = u16(CENTRAL.diskStart);
    if (
      compressedSize === ZIP64_MARKER_32 ||
      size === ZIP64_MARKER_32 ||
      localHeaderOffset === ZIP64_MARKER_32 ||
      diskStart === ZIP64_MARKER_16
    ) {
      throw bad('zip64 not supported', 'ZIP64');
    }
    if (diskStart !== 0) throw bad(`starts on disk ${diskStart}; multi-disk is not supported`);
    if (localHeaderOffset + LOCAL_HEADER_SIZE + compressedSize > dir.offset) {
      throw bad(
        `local header at ${hex(localHeaderOffset)} and ${compressedSize} bytes of data do not ` +
          'fit before the central directory',
      );
    }
    if (nameLength === 0) throw bad('empty name');
    const flags = u16(CENTRAL.flags);
    const nameBytes = bytes.subarray(
      pos + CENTRAL_HEADER_SIZE,
      pos + CENTRAL_HEADER_SIZE + nameLength,
    );
    const name = flags & FLAG_UTF8 ? utf8.decode(nameBytes) : decodeLatin1(nameBytes);
    const path = normalizePK3Path(name);
    const entry: PK3Entry = Object.freeze({
      name,
      path,
      method: u16(CENTRAL.method),
      compressedSize,
      size,
      crc32: u32(CENTRAL.crc32),
      localHeaderOffset,
      isDirectory: path.endsWith('/'),
    });
    entries.push(entry);
    meta.set(entry, { flags });
    pos = recordEnd;
  }
  if (pos !== end) {
    throw new PK3Error(
      'BAD_CENTRAL_DIRECTORY',
      `${dir.count} entries end at offset ${hex(pos)}, but the central directory ends at ${hex(end)}`,
      pos,
    );
  }
  return entries;
}

/** Characters per String.fromCharCode call: well under engines' argument-count limits. */
const DECODE_CHUNK = 0x2000;

function decodeLatin1(bytes: Uint8Array): string {
  let text = '';
  for (let i = 0; i < bytes.length; i += DECODE_CHUNK) {
    text += String.fromCharCode(...bytes.subarray(i, i + DECODE_CHUNK));
  }
  return text;
}

let crcTable: Uint32Array | undefined;

/** CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), as zip uses; fflate does not export it. */
function crc32(data: Uint8Array): number {
  if (crcTable === undefined) {
    crcTable = new Uint32Array(256);
    for (let n = 0; n < 256; n++) {
      let c = n;
      for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
      crcTable[n] = c >>> 0;
    }
  }
  const table = crcTable;
  let crc = 0xffffffff;
  for (let i = 0; i < data.length; i++) crc = table[(crc ^ data[i]) & 0xff] ^ (crc >>> 8);
  return (crc ^ 0xffffffff) >>> 0;
}

function hex(n: number): string {
  return `0x${n.toString(16)}`;
}

function hex32(n: number): string {
  return `0x${n.toString(16).padStart(8, '0')}`;
}
