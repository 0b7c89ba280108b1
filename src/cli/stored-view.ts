/**
 * A pk3 served as if it were stored (zip method 0): the same entries, names, sizes and CRCs, each
 * deflated entry's bytes inflated here, by Node's own zlib, when the page first asks for them.
 * The page then reads a picture's files by ranges with nothing to inflate (fflate in the page
 * took 60-90 ms of each batch picture here), and nothing is inflated before the first picture
 * (inflating every picture's files first cost 3 s of the 5.5 s before it).
 *
 * What this cannot lay out ahead (an entry of another method, or larger than the page would
 * read, or a layout past 4 GiB) is copied as it is, compressed, for the page to report; an entry
 * whose bytes do not inflate to its declared size is served at that size, and the page's CRC
 * check names it.
 */
import { inflateRawSync } from 'node:zlib';
import { PK3_DEFAULTS, PK3Archive, type PK3Entry } from '../formats/pk3.js';

/** A body the CLI's server answers ranges of without holding it whole. */
export interface RangedBody {
  readonly size: number;
  /** The bytes `[start, end)`. */
  read(start: number, end: number): Uint8Array;
}

const LOCAL = 0x04034b50;
const CENTRAL = 0x02014b50;
const END = 0x06054b50;

/** One run of the served bytes: ready bytes, or an entry's data made when asked for. */
type Part =
  | { start: number; bytes: Uint8Array }
  | { start: number; size: number; entry: PK3Entry; data: Uint8Array };

/** Inflated entries kept for the next ranges (a picture reads an entry in one or two). */
const CACHE_BYTES = 64 * 1024 * 1024;

function u16(b: Uint8Array, at: number): number {
  return b[at] | (b[at + 1] << 8);
}

/**
 * The stored view of the pk3 `bytes`, or undefined where it cannot be laid out (not a pk3 this
 * reader opens, ZIP64 sizes): then serve the bytes as they are.
 */
export function storedView(bytes: Uint8Array): RangedBody | undefined {
  let archive: PK3Archive;
  try {
    archive = PK3Archive.open(bytes);
  } catch {
    return undefined;
  }
  const parts: Part[] = [];
  const central: Uint8Array[] = [];
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let at = 0;
  for (const entry of archive.entries) {
    const local = entry.localHeaderOffset;
    if (local + 30 > bytes.length || view.getUint32(local, true) !== LOCAL) return undefined;
    const nameLength = u16(bytes, local + 26);
    const extraLength = u16(bytes, local + 28);
    const name = bytes.subarray(local + 30, local + 30 + nameLength);
    const dataStart = local + 30 + nameLength + extraLength;
    const inflate = entry.method === 8 && entry.size <= PK3_DEFAULTS.maxEntrySize;
    const copied = !inflate && entry.method !== 0;
    const method = copied ? entry.method : 0;
    const size = copied ? entry.compressedSize : entry.size;
    if (dataStart + (entry.method === 0 ? entry.size : entry.compressedSize) > bytes.length) {
      return undefined;
    }
    // Bit 3 (sizes in a data descriptor after the data) off: the header has them.
    const flags = u16(bytes, local + 6) & ~0x0008;
    const header = new Uint8Array(30 + nameLength);
    const h = new DataView(header.buffer);
    h.setUint32(0, LOCAL, true);
    h.setUint16(4, 20, true);
    h.setUint16(6, flags, true);
    h.setUint16(8, method, true);
    h.setUint16(10, u16(bytes, local + 10), true);
    h.setUint16(12, u16(bytes, local + 12), true);
    h.setUint32(14, entry.crc32, true);
    h.setUint32(18, copied ? entry.compressedSize : entry.size, true);
    h.setUint32(22, entry.size, true);
    h.setUint16(26, nameLength, true);
    header.set(name, 30);
    parts.push({ start: at, bytes: header });
    const offset = at;
    at += header.length;
    if (inflate) {
      parts.push({
        start: at,
        size,
        entry,
        data: bytes.subarray(dataStart, dataStart + entry.compressedSize),
      });
    } else {
      parts.push({ start: at, bytes: bytes.subarray(dataStart, dataStart + size) });
    }
    at += size;
    const record = new Uint8Array(46 + nameLength);
    const c = new DataView(record.buffer);
    c.setUint32(0, CENTRAL, true);
    c.setUint16(4, 20, true);
    c.setUint16(6, 20, true);
    c.setUint16(8, flags, true);
    c.setUint16(10, method, true);
    c.setUint16(12, u16(bytes, local + 10), true);
    c.setUint16(14, u16(bytes, local + 12), true);
    c.setUint32(16, entry.crc32, true);
    c.setUint32(20, copied ? entry.compressedSize : entry.size, true);
    c.setUint32(24, entry.size, true);
    c.setUint16(28, nameLength, true);
    c.setUint32(42, offset, true);
    record.set(name, 46);
    central.push(record);
    // Offsets and sizes are 32-bit here (no ZIP64): past that, serve the pk3 as it is.
    if (at > 0xffff_fff0) return undefined;
  }
  const centralStart = at;
  for (const record of central) {
    parts.push({ start: at, bytes: record });
    at += record.length;
  }
  const end = new Uint8Array(22);
  const e = new DataView(end.buffer);
  e.setUint32(0, END, true);
  e.setUint16(8, Math.min(central.length, 0xffff), true);
  e.setUint16(10, Math.min(central.length, 0xffff), true);
  e.setUint32(12, at - centralStart, true);
  e.setUint32(16, centralStart, true);
  parts.push({ start: at, bytes: end });
  at += end.length;
  if (at > 0xffff_ffff) return undefined;
  return new StoredView(parts, at);
}

class StoredView implements RangedBody {
  readonly size: number;
  readonly #parts: Part[];
  /** Inflated data, most recently used last. */
  readonly #cache = new Map<PK3Entry, Uint8Array>();
  #cached = 0;

  constructor(parts: Part[], size: number) {
    this.#parts = parts;
    this.size = size;
  }

  read(start: number, end: number): Uint8Array {
    const out = new Uint8Array(Math.max(0, end - start));
    // The first part that ends after `start` (parts are in order).
    let lo = 0;
    let hi = this.#parts.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.#parts[mid].start <= start) lo = mid;
      else hi = mid - 1;
    }
    for (let i = lo; i < this.#parts.length && this.#parts[i].start < end; i++) {
      const part = this.#parts[i];
      const body = 'bytes' in part ? part.bytes : this.#inflated(part);
      const from = Math.max(start, part.start);
      const to = Math.min(end, part.start + body.length);
      if (to > from) out.set(body.subarray(from - part.start, to - part.start), from - start);
    }
    return out;
  }

  /** An entry's data at its declared size: inflated (once), cut or padded with zeros to fit. */
  #inflated(part: Extract<Part, { entry: PK3Entry }>): Uint8Array {
    const hit = this.#cache.get(part.entry);
    if (hit) {
      this.#cache.delete(part.entry);
      this.#cache.set(part.entry, hit);
      return hit;
    }
    let data: Uint8Array;
    try {
      // One output chunk of the declared size: no chunks joined (a copy of it all) after.
      data = inflateRawSync(part.data, {
        maxOutputLength: Math.max(1, part.size),
        chunkSize: Math.max(64, part.size),
      });
    } catch {
      // Damaged: zeros, which the page's CRC check reports as the entry's damage.
      data = new Uint8Array(0);
    }
    if (data.length !== part.size) {
      const fitted = new Uint8Array(part.size);
      fitted.set(data.subarray(0, part.size));
      data = fitted;
    }
    this.#cache.set(part.entry, data);
    this.#cached += data.length;
    for (const [entry, bytes] of this.#cache) {
      if (this.#cached <= CACHE_BYTES || this.#cache.size === 1) break;
      this.#cache.delete(entry);
      this.#cached -= bytes.length;
    }
    return data;
  }
}
