/**
 * Structure-aware mutations of zip (pk3) archives: every field of the end-of-central-directory
 * record, of each central directory header and of each local header; a field set to the same
 * value in an entry's central and local headers (so their agreement check passes and the reader
 * goes on); offsets and sizes swapped between entries; deflate streams with flipped bits, a bad
 * block type or cut short; stored data changed under its CRC; names with backslashes, NULs and
 * bad UTF-8; a zip64 locator; comments, trailing and leading bytes; cuts at structure boundaries.
 */
import type { Random } from '../fuzz.js';
import {
  type Cut,
  type Field,
  flipBits,
  insertBytes,
  type Layout,
  type Log,
  type Mutation,
  mutateSteps,
  randomRun,
  readField,
  setField,
  swapFields,
  truncateAtBoundary,
  writeField,
} from './bytes.js';

const EOCD_SIGNATURE = 0x06054b50;
const EOCD_SIZE = 22;
const CENTRAL_SIZE = 46;
const LOCAL_SIZE = 30;
const MAX_LAYOUT_ENTRIES = 256;

const EOCD_FIELDS = [
  ['signature', 0, 4],
  ['disk', 4, 2],
  ['centralDisk', 6, 2],
  ['entriesOnDisk', 8, 2],
  ['entries', 10, 2],
  ['centralSize', 12, 4],
  ['centralOffset', 16, 4],
  ['commentLength', 20, 2],
] as const;

const CENTRAL_FIELDS = [
  ['signature', 0, 4],
  ['versionMadeBy', 4, 2],
  ['versionNeeded', 6, 2],
  ['flags', 8, 2],
  ['method', 10, 2],
  ['time', 12, 2],
  ['date', 14, 2],
  ['crc32', 16, 4],
  ['compressedSize', 20, 4],
  ['size', 24, 4],
  ['nameLength', 28, 2],
  ['extraLength', 30, 2],
  ['commentLength', 32, 2],
  ['diskStart', 34, 2],
  ['internalAttributes', 36, 2],
  ['externalAttributes', 38, 4],
  ['localHeaderOffset', 42, 4],
] as const;

const LOCAL_FIELDS = [
  ['signature', 0, 4],
  ['versionNeeded', 4, 2],
  ['flags', 6, 2],
  ['method', 8, 2],
  ['time', 10, 2],
  ['date', 12, 2],
  ['crc32', 14, 4],
  ['compressedSize', 18, 4],
  ['size', 22, 4],
  ['nameLength', 26, 2],
  ['extraLength', 28, 2],
] as const;

type Table = readonly (readonly [string, number, 1 | 2 | 4])[];
type Fields<T extends Table> = Record<T[number][0], Field>;

function fieldsAt<T extends Table>(table: T, at: number, prefix: string): Fields<T> {
  const out: Record<string, Field> = {};
  for (const [name, offset, size] of table) {
    out[name] = { name: `${prefix}.${name}`, offset: at + offset, size };
  }
  return out as Fields<T>;
}

/** One entry as its central header describes it, with its local header's fields. */
export interface ZipEntryLayout {
  readonly index: number;
  readonly central: Fields<typeof CENTRAL_FIELDS>;
  readonly local: Fields<typeof LOCAL_FIELDS> | undefined;
  readonly centralAt: number;
  readonly localAt: number;
  readonly nameAt: number;
  readonly nameLength: number;
  readonly method: number;
  /** The data's start and end, from the local header's name and extra lengths. */
  readonly dataStart: number;
  readonly dataEnd: number;
}

export interface ZipLayout extends Layout {
  readonly eocdAt: number;
  readonly eocd: Fields<typeof EOCD_FIELDS> | undefined;
  readonly entries: readonly ZipEntryLayout[];
}

function findEocd(bytes: Uint8Array): number {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  for (let pos = bytes.length - EOCD_SIZE; pos >= Math.max(0, bytes.length - 0x10015); pos--) {
    if (bytes[pos] === 0x50 && view.getUint32(pos, true) === EOCD_SIGNATURE) return pos;
  }
  return -1;
}

/** The archive's structures as far as they can be followed. */
export function zipLayout(bytes: Uint8Array): ZipLayout {
  const eocdAt = findEocd(bytes);
  const fields: Field[] = [];
  const cuts: Cut[] = [];
  const entries: ZipEntryLayout[] = [];
  const offsets: Field[] = [];
  const sizes: Field[] = [];
  const lengths: Field[] = [];
  const crcs: Field[] = [];
  const methods: Field[] = [];
  if (eocdAt < 0) return { fields, groups: [], cuts, eocdAt, eocd: undefined, entries };
  const eocd = fieldsAt(EOCD_FIELDS, eocdAt, 'eocd');
  fields.push(...Object.values(eocd));
  offsets.push(eocd.centralOffset);
  sizes.push(eocd.centralSize);
  cuts.push({ at: eocdAt, name: 'eocd' }, { at: eocdAt + EOCD_SIZE, name: 'end of eocd' });
  const count = Math.min(readField(bytes, eocd.entries), MAX_LAYOUT_ENTRIES);
  let pos = readField(bytes, eocd.centralOffset);
  cuts.push({ at: pos, name: 'central directory' });
  for (let i = 0; i < count && pos + CENTRAL_SIZE <= bytes.length; i++) {
    const central = fieldsAt(CENTRAL_FIELDS, pos, `central ${i}`);
    const nameLength = readField(bytes, central.nameLength);
    const localAt = readField(bytes, central.localHeaderOffset);
    const local =
      localAt + LOCAL_SIZE <= bytes.length
        ? fieldsAt(LOCAL_FIELDS, localAt, `local ${i}`)
        : undefined;
    const dataStart =
      local === undefined
        ? localAt + LOCAL_SIZE
        : localAt +
          LOCAL_SIZE +
          readField(bytes, local.nameLength) +
          readField(bytes, local.extraLength);
    const dataEnd = Math.min(bytes.length, dataStart + readField(bytes, central.compressedSize));
    entries.push({
      index: i,
      central,
      local,
      centralAt: pos,
      localAt,
      nameAt: pos + CENTRAL_SIZE,
      nameLength,
      method: readField(bytes, central.method),
      dataStart,
      dataEnd,
    });
    fields.push(...Object.values(central));
    offsets.push(central.localHeaderOffset);
    sizes.push(central.compressedSize, central.size);
    lengths.push(central.nameLength, central.extraLength, central.commentLength);
    crcs.push(central.crc32);
    methods.push(central.method);
    if (local !== undefined) {
      fields.push(...Object.values(local));
      sizes.push(local.compressedSize, local.size);
      lengths.push(local.nameLength, local.extraLength);
      crcs.push(local.crc32);
      methods.push(local.method);
      cuts.push(
        { at: localAt, name: `local ${i}` },
        { at: localAt + LOCAL_SIZE, name: `end of local ${i} header` },
        { at: dataStart, name: `data ${i}` },
        { at: dataEnd, name: `end of data ${i}` },
      );
    }
    cuts.push({ at: pos, name: `central ${i}` });
    pos +=
      CENTRAL_SIZE +
      nameLength +
      readField(bytes, central.extraLength) +
      readField(bytes, central.commentLength);
  }
  return {
    fields,
    groups: [offsets, sizes, lengths, crcs, methods],
    cuts,
    eocdAt,
    eocd,
    entries,
  };
}

const ZIP_VALUES = [
  0,
  8,
  9,
  12,
  14,
  99,
  0x0001,
  0x0008,
  0x0800,
  0x0809,
  0xffff,
  0xffffffff,
  30,
  46,
  22,
  0x10000,
  1024 * 1024,
  1024 * 1024 + 1,
  4 * 1024 * 1024 + 1,
];

/** Sets one field to the same value in an entry's central and local headers. */
function setBoth(bytes: Uint8Array, layout: ZipLayout, r: Random, log: Log): void {
  const withLocal = layout.entries.filter((e) => e.local !== undefined);
  if (withLocal.length === 0) return;
  const e = r.pick(withLocal);
  const name = r.pick(['flags', 'method', 'crc32', 'compressedSize', 'size'] as const);
  const central = e.central[name];
  const local = e.local![name];
  const old = readField(bytes, central);
  const value = r.chance(0.5)
    ? r.pick(ZIP_VALUES)
    : name === 'flags'
      ? old ^ r.pick([1, 8, 0x800])
      : old + r.pick([-1, 1, -16, 16]);
  writeField(bytes, central, value);
  writeField(bytes, local, value);
  log.push(`entry ${e.index} ${name} = ${readField(bytes, central)} in both headers (was ${old})`);
}

/** Corrupts a deflate stream: flipped bits, random bytes, block type 3, or cut short. */
function corruptDeflate(bytes: Uint8Array, layout: ZipLayout, r: Random, log: Log): void {
  const deflated = layout.entries.filter((e) => e.method === 8 && e.dataEnd > e.dataStart);
  if (deflated.length === 0) return;
  const e = r.pick(deflated);
  const what = `deflate data of entry ${e.index}`;
  const kind = r.int(5);
  if (kind === 0) flipBits(bytes, r, log, e.dataStart, e.dataEnd, what);
  else if (kind === 1) randomRun(bytes, r, log, e.dataStart, e.dataEnd, what);
  else if (kind === 2) {
    // BFINAL and BTYPE are the first byte's low three bits; type 3 is reserved.
    bytes[e.dataStart] = (bytes[e.dataStart] & ~0x06) | r.pick([0x06, 0x00, 0x02, 0x04]);
    log.push(`${what}: first block header bits = ${bytes[e.dataStart] & 7}`);
  } else if (kind === 3) {
    // A stored block: LEN and NLEN that disagree or run past the data.
    bytes[e.dataStart] = r.pick([0x00, 0x01]);
    const lenAt = e.dataStart + 1;
    if (lenAt + 4 <= e.dataEnd) {
      const len = r.pick([0, 1, 0xffff, e.dataEnd - lenAt - 4, e.dataEnd - lenAt]);
      const nlen = r.chance(0.7) ? ~len & 0xffff : r.int(0x10000);
      writeField(bytes, { name: '', offset: lenAt, size: 2 }, len);
      writeField(bytes, { name: '', offset: lenAt + 2, size: 2 }, nlen);
      log.push(`${what}: stored block LEN ${len} NLEN ${nlen}`);
    }
  } else {
    // Fewer compressed bytes, declared consistently in both headers.
    const size = r.int(e.dataEnd - e.dataStart);
    writeField(bytes, e.central.compressedSize, size);
    if (e.local !== undefined) writeField(bytes, e.local.compressedSize, size);
    log.push(`${what}: compressedSize = ${size} in both headers`);
  }
}

function corruptStored(bytes: Uint8Array, layout: ZipLayout, r: Random, log: Log): void {
  const stored = layout.entries.filter((e) => e.method === 0 && e.dataEnd > e.dataStart);
  if (stored.length === 0) return;
  const e = r.pick(stored);
  flipBits(bytes, r, log, e.dataStart, e.dataEnd, `stored data of entry ${e.index}`);
}

/** A name byte set to "\", "/", ".", NUL, a high byte; or bad UTF-8 with the UTF-8 flag set. */
function corruptName(bytes: Uint8Array, layout: ZipLayout, r: Random, log: Log): void {
  const named = layout.entries.filter((e) => e.nameLength > 0);
  if (named.length === 0) return;
  const e = r.pick(named);
  const at = e.nameAt + r.int(e.nameLength);
  if (at >= bytes.length) return;
  if (r.chance(0.3)) {
    bytes[at] = r.pick([0xc3, 0xff, 0x80, 0xed]);
    writeField(bytes, e.central.flags, readField(bytes, e.central.flags) | 0x800);
    log.push(`entry ${e.index} name byte ${at} = 0x${bytes[at].toString(16)} with the UTF-8 flag`);
  } else {
    bytes[at] = r.pick([0x5c, 0x2f, 0x2e, 0x00, 0xe9, 0x20, 0x3a]);
    log.push(`entry ${e.index} name byte ${at} = 0x${bytes[at].toString(16)}`);
  }
}

/** A zip64 end-of-central-directory locator signature just before the EOCD. */
function zip64Locator(bytes: Uint8Array, layout: ZipLayout, log: Log): void {
  const at = layout.eocdAt - 20;
  if (at < 0) return;
  writeField(bytes, { name: '', offset: at, size: 4 }, 0x07064b50);
  log.push(`zip64 locator signature at ${at}`);
}

/** Bytes after the EOCD: a declared comment, undeclared garbage, or a second EOCD signature. */
function trailing(bytes: Uint8Array, layout: ZipLayout, r: Random, log: Log): Uint8Array {
  const extra = new Uint8Array(r.pick([1, 4, 21, 22, 100, 0xffff]));
  for (let i = 0; i < extra.length; i++) extra[i] = r.int(256);
  const kind = r.int(3);
  if (kind === 2 && extra.length >= EOCD_SIZE) {
    // An EOCD signature inside the comment.
    const at = r.int(extra.length - EOCD_SIZE + 1);
    extra.set([0x50, 0x4b, 0x05, 0x06], at);
  }
  const out = insertBytes(bytes, bytes.length, extra);
  if (kind >= 1 && layout.eocd !== undefined) {
    writeField(out, layout.eocd.commentLength, extra.length);
  }
  log.push(
    `append ${extra.length} bytes${kind >= 1 ? ' as the comment' : ''}${kind === 2 ? ' with an EOCD signature' : ''}`,
  );
  return out;
}

/** Bytes before the archive: every offset is now off by their length. */
function leading(bytes: Uint8Array, r: Random, log: Log): Uint8Array {
  const n = r.pick([1, 4, 30, 512]);
  log.push(`prepend ${n} zero bytes`);
  return insertBytes(bytes, 0, new Uint8Array(n));
}

const OPS: readonly (readonly [number, Mutation<ZipLayout>])[] = [
  [25, (b, l, r, log) => void setField(b, l, r, log, ZIP_VALUES)],
  [8, (b, l, r, log) => void swapFields(b, l, r, log)],
  [10, (b, l, r, log) => void setBoth(b, l, r, log)],
  [15, (b, l, r, log) => void corruptDeflate(b, l, r, log)],
  [4, (b, l, r, log) => void corruptStored(b, l, r, log)],
  [5, (b, l, r, log) => void corruptName(b, l, r, log)],
  [2, (b, l, _r, log) => void zip64Locator(b, l, log)],
  [4, (b, l, r, log) => trailing(b, l, r, log)],
  [2, (b, _l, r, log) => leading(b, r, log)],
  [10, (b, l, r, log) => truncateAtBoundary(b, l, r, log)],
  [3, (b, _l, r, log) => void flipBits(b, r, log)],
  [2, (b, _l, r, log) => void randomRun(b, r, log)],
];

/** One to four zip mutations of a copy of `source`, mostly one. */
export function mutateZip(source: Uint8Array, r: Random, log: Log): Uint8Array {
  return mutateSteps(source, r, log, zipLayout, OPS, 4);
}
