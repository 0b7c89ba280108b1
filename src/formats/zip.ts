/**
 * The zip structure layer under the PK3 reader: format constants, the end-of-central-directory
 * record and the central directory, read strictly and reported as {@link PK3Error}s.
 *
 * Layout: PKWARE APPNOTE.TXT 6.3.10, sections 4.3.7 (local header), 4.3.12 (central directory)
 * and 4.3.16 (end of central directory).
 */
import { PK3Error, type PK3ErrorCode } from './pk3-error.js';

/** "PK\x05\x06" read as a little-endian uint32. */
const EOCD_SIGNATURE = 0x06054b50;
/** "PK\x06\x07": the zip64 end-of-central-directory locator, which sits just before the EOCD. */
const ZIP64_LOCATOR_SIGNATURE = 0x07064b50;
/** "PK\x01\x02" */
const CENTRAL_SIGNATURE = 0x02014b50;
/** "PK\x03\x04" */
export const LOCAL_SIGNATURE = 0x04034b50;

const EOCD_SIZE = 22;
const ZIP64_LOCATOR_SIZE = 20;
const CENTRAL_HEADER_SIZE = 46;
export const LOCAL_HEADER_SIZE = 30;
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
export const LOCAL = {
  flags: 6,
  method: 8,
  crc32: 14,
  compressedSize: 18,
  size: 22,
  nameLength: 26,
  extraLength: 28,
} as const;

export const METHOD_STORED = 0;
export const METHOD_DEFLATE = 8;
export const FLAG_ENCRYPTED = 0x0001;
/** Sizes and CRC are zero in the local header and follow the data instead. */
export const FLAG_DATA_DESCRIPTOR = 0x0008;
const FLAG_UTF8 = 0x0800;
/** A 32-bit field with this value means "see the zip64 extra field". */
const ZIP64_MARKER_32 = 0xffffffff;
const ZIP64_MARKER_16 = 0xffff;
/**
 * Deflate's best case is a 258-byte match coded in 1 bit of length code and 1 bit of distance
 * code, so no stream inflates to more than 1032 times its size; larger declarations are lies.
 */
export const MAX_DEFLATE_RATIO = 1032;

/** Where the central directory lies and how many headers it holds, as the EOCD declares. */
export interface CentralDirectory {
  readonly offset: number;
  readonly size: number;
  readonly count: number;
}

/** One central directory header's fields, as stored. */
export interface CentralHeader {
  /** The name, decoded as UTF-8 when flag bit 11 is set and as latin1 otherwise. */
  readonly name: string;
  readonly method: number;
  readonly compressedSize: number;
  readonly size: number;
  readonly crc32: number;
  readonly localHeaderOffset: number;
  /** General-purpose bit flags. */
  readonly flags: number;
}

/** Finds the EOCD record, scanning back over at most a maximal comment. */
export function findEocd(bytes: Uint8Array, view: DataView): number {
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
    throw new PK3Error('TRUNCATED', 'starts like a zip but has no end-of-central-directory record');
  }
  throw new PK3Error('NOT_ZIP', 'not a zip archive: no end-of-central-directory record');
}

/**
 * Reads and checks the EOCD record at `eocd` in `view`, which holds the archive's bytes from
 * offset `base` on (0: the whole archive; more: only its tail, read by range).
 */
export function readEocd(
  view: DataView,
  eocd: number,
  maxEntries: number,
  base = 0,
): CentralDirectory {
  const u16 = (field: number): number => view.getUint16(eocd + field, true);
  const u32 = (field: number): number => view.getUint32(eocd + field, true);
  const count = u16(EOCD.entries);
  const size = u32(EOCD.centralSize);
  const offset = u32(EOCD.centralOffset);
  const record = base + eocd;
  const at = ` (end-of-central-directory record at offset ${hex(record)})`;
  const hasLocator =
    eocd >= ZIP64_LOCATOR_SIZE &&
    view.getUint32(eocd - ZIP64_LOCATOR_SIZE, true) === ZIP64_LOCATOR_SIGNATURE;
  if (hasLocator || size === ZIP64_MARKER_32 || offset === ZIP64_MARKER_32) {
    throw new PK3Error('ZIP64', `zip64 not supported${at}`, { offset: record });
  }
  if (u16(EOCD.disk) !== 0 || u16(EOCD.centralDisk) !== 0 || u16(EOCD.entriesOnDisk) !== count) {
    throw new PK3Error('BAD_CENTRAL_DIRECTORY', `multi-disk archives are not supported${at}`, {
      offset: record,
    });
  }
  if (count > maxEntries) {
    throw new PK3Error(
      'TOO_MANY_ENTRIES',
      `${count} entries, over the maxEntries limit of ${maxEntries}${at}`,
      { offset: record },
    );
  }
  if (offset + size > record) {
    throw new PK3Error(
      'BAD_CENTRAL_DIRECTORY',
      `central directory (${size} bytes at offset ${hex(offset)}) runs past the end record${at}`,
      { offset: record },
    );
  }
  if (count * CENTRAL_HEADER_SIZE > size) {
    throw new PK3Error(
      'BAD_CENTRAL_DIRECTORY',
      `${count} entries cannot fit in a central directory of ${size} bytes${at}`,
      { offset: record },
    );
  }
  return { offset, size, count };
}

const utf8 = new TextDecoder('utf-8');

/**
 * Reads and checks the `dir.count` headers of the central directory, which must fill it exactly,
 * each with its local header and data lying before it. `bytes` (and `view`) hold the archive from
 * offset `base` on, the central directory included.
 */
export function readCentralDirectory(
  bytes: Uint8Array,
  view: DataView,
  dir: CentralDirectory,
  base = 0,
): CentralHeader[] {
  const end = dir.offset - base + dir.size;
  const headers: CentralHeader[] = [];
  let pos = dir.offset - base;
  for (let i = 0; i < dir.count; i++) {
    const bad = (message: string, code: PK3ErrorCode = 'BAD_CENTRAL_DIRECTORY'): PK3Error =>
      new PK3Error(code, `central directory entry #${i} at offset ${hex(base + pos)}: ${message}`, {
        offset: base + pos,
      });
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
    headers.push({
      name,
      method: u16(CENTRAL.method),
      compressedSize,
      size,
      crc32: u32(CENTRAL.crc32),
      localHeaderOffset,
      flags,
    });
    pos = recordEnd;
  }
  if (pos !== end) {
    throw new PK3Error(
      'BAD_CENTRAL_DIRECTORY',
      `${dir.count} entries end at offset ${hex(base + pos)}, but the central directory ends at ${hex(base + end)}`,
      { offset: base + pos },
    );
  }
  return headers;
}

/** Characters per String.fromCharCode call: well under engines' argument-count limits. */
const DECODE_CHUNK = 0x2000;

export function decodeLatin1(bytes: Uint8Array): string {
  let text = '';
  for (let i = 0; i < bytes.length; i += DECODE_CHUNK) {
    text += String.fromCharCode(...bytes.subarray(i, i + DECODE_CHUNK));
  }
  return text;
}

export function hex(n: number): string {
  return `0x${n.toString(16)}`;
}

export function hex32(n: number): string {
  return `0x${n.toString(16).padStart(8, '0')}`;
}
