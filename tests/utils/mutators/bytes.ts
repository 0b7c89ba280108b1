/**
 * The format-independent half of the structure-aware mutators: a file's fields as a table, and
 * the mutations every binary format gets from that table (a field set to an extreme, to a
 * neighbour's value or nudged; two fields of a kind swapped; a cut at a field or block boundary),
 * plus blind bit flips and runs. Every mutation appends what it did to a log, so a failing case
 * prints a description that can be read and replayed.
 */
import type { Random } from '../fuzz.js';

/** What the mutations did, in order. */
export type Log = string[];

/** One integer field of a binary structure. */
export interface Field {
  readonly name: string;
  readonly offset: number;
  readonly size: 1 | 2 | 4;
  /** Read and written as a signed integer (MD3's int32s); else unsigned. */
  readonly signed?: boolean;
  /** Big-endian (PNG, JPEG); else little-endian. */
  readonly be?: boolean;
}

/** A named offset in the file where a cut is interesting: a block's start or end. */
export interface Cut {
  readonly at: number;
  readonly name: string;
}

/** The fields of one file, as its format's layout function finds them. */
export interface Layout {
  readonly fields: readonly Field[];
  /** Fields of one kind (all offsets, all counts): swaps stay inside a group. */
  readonly groups: readonly (readonly Field[])[];
  /** Block boundaries besides the fields' own. */
  readonly cuts: readonly Cut[];
}

export function readField(bytes: Uint8Array, f: Field): number {
  if (f.offset < 0 || f.offset + f.size > bytes.length) return 0;
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const le = !f.be;
  if (f.size === 1) return f.signed ? view.getInt8(f.offset) : view.getUint8(f.offset);
  if (f.size === 2) return f.signed ? view.getInt16(f.offset, le) : view.getUint16(f.offset, le);
  return f.signed ? view.getInt32(f.offset, le) : view.getUint32(f.offset, le);
}

/** Writes `value` wrapped to the field's width; a field past the end is left alone. */
export function writeField(bytes: Uint8Array, f: Field, value: number): void {
  if (f.offset < 0 || f.offset + f.size > bytes.length) return;
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const le = !f.be;
  const v = Number.isFinite(value) ? Math.trunc(value) : 0;
  if (f.size === 1) view.setUint8(f.offset, v & 0xff);
  else if (f.size === 2) view.setUint16(f.offset, v & 0xffff, le);
  else view.setUint32(f.offset, v >>> 0, le);
}

/** The extremes of a field's width, in its signedness. */
function extremes(f: Field): number[] {
  if (f.size === 1) return f.signed ? [0, 1, -1, 127, -128] : [0, 1, 0x7f, 0x80, 0xfe, 0xff];
  if (f.size === 2) {
    return f.signed ? [0, 1, -1, 0x7fff, -0x8000] : [0, 1, 0x7fff, 0x8000, 0xfffe, 0xffff];
  }
  return f.signed
    ? [0, 1, -1, 0x7fffffff, -0x80000000, 0x40000000, -2]
    : [0, 1, 0x7fffffff, 0x80000000, 0xfffffffe, 0xffffffff];
}

/**
 * Sets one field: to an extreme of its width, a format-specific value (`extra`: engine limits,
 * structure sizes), the file's length give or take one, another field's value, its own value
 * nudged, or random bits.
 */
export function setField(
  bytes: Uint8Array,
  layout: Layout,
  r: Random,
  log: Log,
  extra: readonly number[] = [],
  field: Field = r.pick(layout.fields),
): void {
  if (field === undefined) return;
  const old = readField(bytes, field);
  let value: number;
  let why: string;
  const kind = r.int(6);
  if (kind === 0) {
    value = r.pick(extremes(field));
    why = 'extreme';
  } else if (kind === 1 && extra.length > 0) {
    value = r.pick(extra);
    why = 'limit';
  } else if (kind === 2) {
    value = bytes.length + r.range(-2, 2);
    why = 'file length';
  } else if (kind === 3) {
    const other = r.pick(layout.fields);
    value = readField(bytes, other);
    why = `value of ${other.name}`;
  } else if (kind === 4) {
    const delta = r.pick([1, -1, 2, -2, 4, -4, 8, -8, 64, -64]);
    value = old + delta;
    why = `nudged ${delta > 0 ? '+' : ''}${delta}`;
  } else {
    value = r.u32();
    why = 'random';
  }
  writeField(bytes, field, value);
  log.push(`${field.name} = ${readField(bytes, field)} (${why}, was ${old})`);
}

/** Swaps the values of two fields of one group (two offsets, two counts). */
export function swapFields(bytes: Uint8Array, layout: Layout, r: Random, log: Log): void {
  const groups = layout.groups.filter((g) => g.length >= 2);
  if (groups.length === 0) return;
  const group = r.pick(groups);
  const a = r.pick(group);
  let b = r.pick(group);
  if (a === b) b = group[(group.indexOf(a) + 1) % group.length];
  const va = readField(bytes, a);
  const vb = readField(bytes, b);
  writeField(bytes, a, vb);
  writeField(bytes, b, va);
  log.push(`swap ${a.name} (${va}) <-> ${b.name} (${vb})`);
}

/** All cut points of a layout: each field's start and end, and the layout's own cuts. */
export function cutPoints(layout: Layout): Cut[] {
  const cuts: Cut[] = [...layout.cuts];
  for (const f of layout.fields) {
    cuts.push({ at: f.offset, name: `start of ${f.name}` });
    cuts.push({ at: f.offset + f.size, name: `end of ${f.name}` });
  }
  return cuts;
}

/** Cuts the file at a field or block boundary, or a byte either side of one. */
export function truncateAtBoundary(
  bytes: Uint8Array,
  layout: Layout,
  r: Random,
  log: Log,
): Uint8Array {
  const cuts = cutPoints(layout).filter((c) => c.at >= 0 && c.at <= bytes.length);
  if (cuts.length === 0) return truncateAnywhere(bytes, r, log);
  const cut = r.pick(cuts);
  const delta = r.pick([0, 0, 0, -1, 1]);
  const at = Math.max(0, Math.min(bytes.length, cut.at + delta));
  log.push(`truncate to ${at} (${cut.name}${delta ? ` ${delta > 0 ? '+' : ''}${delta}` : ''})`);
  return bytes.slice(0, at);
}

export function truncateAnywhere(bytes: Uint8Array, r: Random, log: Log): Uint8Array {
  const at = r.int(bytes.length + 1);
  log.push(`truncate to ${at}`);
  return bytes.slice(0, at);
}

/** Flips 1 to 8 random bits, inside [start, end) when given. */
export function flipBits(
  bytes: Uint8Array,
  r: Random,
  log: Log,
  start = 0,
  end = bytes.length,
  what = '',
): void {
  if (end <= start) return;
  const flips: string[] = [];
  for (let n = r.range(1, 8); n > 0; n--) {
    const at = start + r.int(end - start);
    const bit = r.int(8);
    bytes[at] ^= 1 << bit;
    flips.push(`${at}:${bit}`);
  }
  log.push(`flip bits${what ? ` in ${what}` : ''} ${flips.join(' ')}`);
}

/** Overwrites 1 to 64 bytes with random ones, inside [start, end) when given. */
export function randomRun(
  bytes: Uint8Array,
  r: Random,
  log: Log,
  start = 0,
  end = bytes.length,
  what = '',
): void {
  if (end <= start) return;
  const at = start + r.int(end - start);
  const length = Math.min(end - at, r.range(1, 64));
  for (let i = at; i < at + length; i++) bytes[i] = r.int(256);
  log.push(`random bytes${what ? ` in ${what}` : ''} at ${at}..${at + length}`);
}

/** Fills [at, at + length) with one byte value. */
export function fillRange(
  bytes: Uint8Array,
  at: number,
  length: number,
  value: number,
  log: Log,
  what: string,
): void {
  const end = Math.min(bytes.length, at + length);
  if (at < 0 || at >= end) return;
  bytes.fill(value, at, end);
  log.push(`fill ${what} ${at}..${end} with 0x${value.toString(16)}`);
}

/** A copy of `bytes` with `insert` placed at `at`. */
export function insertBytes(bytes: Uint8Array, at: number, insert: Uint8Array): Uint8Array {
  const out = new Uint8Array(bytes.length + insert.length);
  out.set(bytes.subarray(0, at));
  out.set(insert, at);
  out.set(bytes.subarray(at), at + insert.length);
  return out;
}

/** The blind mutations, for any format: bit flips, a random run, a cut anywhere. */
export function blind(bytes: Uint8Array, r: Random, log: Log): Uint8Array {
  const kind = r.int(3);
  if (kind === 0) flipBits(bytes, r, log);
  else if (kind === 1) randomRun(bytes, r, log);
  else return truncateAnywhere(bytes, r, log);
  return bytes;
}

/** Picks one of `ops` by weight. */
export function weighted<T>(r: Random, ops: readonly (readonly [number, T])[]): T {
  let total = 0;
  for (const [w] of ops) total += w;
  let x = r.next() * total;
  for (const [w, op] of ops) {
    x -= w;
    if (x < 0) return op;
  }
  return ops[ops.length - 1][1];
}

/** One structure-aware mutation: returns the new bytes when it changed their length. */
export type Mutation<L> = (
  bytes: Uint8Array,
  layout: L,
  r: Random,
  log: Log,
) => Uint8Array | undefined;

/**
 * One to `maxSteps` mutations of a copy of `source` (mostly one), each picked by weight and
 * given the layout as the steps before it left the file. A step that finds nothing to change
 * (no triangles to corrupt, no run-length packets) falls back to a blind mutation, so that no
 * case is the unchanged file.
 */
export function mutateSteps<L>(
  source: Uint8Array,
  r: Random,
  log: Log,
  layoutOf: (bytes: Uint8Array) => L,
  ops: readonly (readonly [number, Mutation<L>])[],
  maxSteps: number,
): Uint8Array {
  let bytes: Uint8Array = source.slice();
  const steps = r.chance(0.6) ? 1 : r.range(2, maxSteps);
  for (let i = 0; i < steps; i++) {
    const before = log.length;
    bytes = weighted(r, ops)(bytes, layoutOf(bytes), r, log) ?? bytes;
    if (log.length === before) bytes = blind(bytes, r, log);
  }
  return bytes;
}
