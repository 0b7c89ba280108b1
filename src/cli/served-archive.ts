/**
 * The files of a stack served to the page as one stored (level 0) zip that is never built whole:
 * its central directory is laid out at once from what the stack's archives declare (each entry's
 * size and CRC-32), and an entry's bytes are read from the stack (inflated from its own pack)
 * only when the page asks for a range that holds them. A batch of 72 players from a game folder
 * took 12 s and 1.5 GB here to copy 724 MB into one archive before its first picture; the page
 * reads a player's 2-6 MB of it.
 */
import { crc32 } from '../formats/crc32.js';
import type { VirtualFS } from '../formats/vfs.js';
import type { FileBody } from './file-pk3.js';

const LOCAL_HEADER = 30;
const CENTRAL_HEADER = 46;
const END_RECORD = 22;
/** Zip's 32-bit sizes and offsets (no zip64 here). */
const MAX_ZIP32 = 0xffff_ffff;
const MAX_ENTRIES = 0xffff;
const FLAG_UTF8 = 0x0800;
/** Entries read for the page and kept for its next ranges (a pick reads neighbours together). */
const KEPT_BYTES = 64 << 20;

interface Laid {
  readonly path: string;
  readonly name: Uint8Array;
  readonly utf8: boolean;
  readonly size: number;
  readonly crc: number;
  /** Where its local header starts; its data follows the header. */
  readonly offset: number;
  /** A loose file's bytes, read when the archive was laid out (its CRC needs them). */
  readonly bytes?: Uint8Array;
}

/** A name as zip stores it: latin1 where every character fits, else UTF-8 with the flag. */
function encodeName(path: string): { name: Uint8Array; utf8: boolean } {
  if (![...path].some((c) => c.charCodeAt(0) > 0xff)) {
    return { name: Uint8Array.from(path, (c) => c.charCodeAt(0)), utf8: false };
  }
  return { name: new TextEncoder().encode(path), utf8: true };
}

function localHeader(e: Laid): Uint8Array {
  const out = new Uint8Array(LOCAL_HEADER + e.name.length);
  const v = new DataView(out.buffer);
  v.setUint32(0, 0x04034b50, true);
  v.setUint16(4, 10, true);
  v.setUint16(6, e.utf8 ? FLAG_UTF8 : 0, true);
  v.setUint16(8, 0, true);
  v.setUint32(14, e.crc, true);
  v.setUint32(18, e.size, true);
  v.setUint32(22, e.size, true);
  v.setUint16(26, e.name.length, true);
  out.set(e.name, LOCAL_HEADER);
  return out;
}

function centralDirectory(entries: readonly Laid[], at: number): Uint8Array {
  const size = entries.reduce((n, e) => n + CENTRAL_HEADER + e.name.length, 0);
  const out = new Uint8Array(size + END_RECORD);
  const v = new DataView(out.buffer);
  let p = 0;
  for (const e of entries) {
    v.setUint32(p, 0x02014b50, true);
    v.setUint16(p + 4, 20, true);
    v.setUint16(p + 6, 10, true);
    v.setUint16(p + 8, e.utf8 ? FLAG_UTF8 : 0, true);
    v.setUint32(p + 16, e.crc, true);
    v.setUint32(p + 20, e.size, true);
    v.setUint32(p + 24, e.size, true);
    v.setUint16(p + 28, e.name.length, true);
    v.setUint32(p + 42, e.offset, true);
    out.set(e.name, p + CENTRAL_HEADER);
    p += CENTRAL_HEADER + e.name.length;
  }
  v.setUint32(p, 0x06054b50, true);
  v.setUint16(p + 8, entries.length, true);
  v.setUint16(p + 10, entries.length, true);
  v.setUint32(p + 12, size, true);
  v.setUint32(p + 16, at, true);
  return out;
}

/**
 * The files at `paths` of `vfs`, in that order, as one stored archive served by ranges: its
 * layout now (a loose file is read now, for its CRC), an archive entry's bytes when a range
 * asks for them, each read as one load of `vfs` ({@link VirtualFS.forLoad}) and kept a while
 * for the ranges after it.
 *
 * @throws Error when the archive would pass zip's 4 GiB or 65535 entries (render fewer at once);
 *   what reading a loose file throws
 */
export async function servedArchive(vfs: VirtualFS, paths: readonly string[]): Promise<FileBody> {
  if (paths.length > MAX_ENTRIES) {
    throw new Error(
      `${paths.length} files to serve, over zip's ${MAX_ENTRIES}: render fewer at once`,
    );
  }
  const entries: Laid[] = [];
  let at = 0;
  for (const path of paths) {
    const declared = vfs.declared(path);
    const bytes = declared ? undefined : await vfs.read(path);
    const { name, utf8 } = encodeName(path);
    const size = declared?.size ?? (bytes as Uint8Array).length;
    const crc = declared?.crc32 ?? crc32(bytes as Uint8Array);
    entries.push({ path, name, utf8, size, crc, offset: at, ...(bytes ? { bytes } : {}) });
    at += LOCAL_HEADER + name.length + size;
  }
  const directory = centralDirectory(entries, at);
  const total = at + directory.length;
  if (at > MAX_ZIP32 || total > MAX_ZIP32) {
    throw new Error(
      `${(total / 2 ** 30).toFixed(1)} GiB to serve as one archive, over zip's 4 GiB: render fewer at once`,
    );
  }
  const kept = new Map<Laid, Uint8Array>();
  let keptBytes = 0;
  const dataOf = async (e: Laid): Promise<Uint8Array> => {
    if (e.bytes) return e.bytes;
    const hit = kept.get(e);
    if (hit) return hit;
    const data = await vfs.forLoad().read(e.path);
    if (data.length !== e.size) {
      throw new Error(`${e.path}: read ${data.length} bytes, its archive declared ${e.size}`);
    }
    kept.set(e, data);
    keptBytes += data.length;
    for (const [old, bytes] of kept) {
      if (keptBytes <= KEPT_BYTES || kept.size === 1) break;
      kept.delete(old);
      keptBytes -= bytes.length;
    }
    return data;
  };
  /** The first entry that ends after `offset`. */
  const first = (offset: number): number => {
    let lo = 0;
    let hi = entries.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      const e = entries[mid];
      if (e.offset + LOCAL_HEADER + e.name.length + e.size <= offset) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  };
  const read = async (start: number, end: number): Promise<Uint8Array> => {
    const out = new Uint8Array(end - start);
    for (let i = first(start); i < entries.length && entries[i].offset < end; i++) {
      const e = entries[i];
      const header = localHeader(e);
      const dataAt = e.offset + header.length;
      const put = (bytes: Uint8Array, from: number) => {
        const s = Math.max(start, from);
        const t = Math.min(end, from + bytes.length);
        if (s < t) out.set(bytes.subarray(s - from, t - from), s - start);
      };
      put(header, e.offset);
      if (dataAt < end && dataAt + e.size > start) put(await dataOf(e), dataAt);
    }
    if (end > at) {
      const s = Math.max(start, at);
      out.set(directory.subarray(s - at, end - at), s - start);
    }
    return out;
  };
  return { size: total, read };
}
