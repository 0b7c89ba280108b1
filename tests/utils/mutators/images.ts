/**
 * Structure-aware mutations of images: TGA header fields, run-length packet headers (counts,
 * the run bit, a packet's pixels dropped), cuts at header, image ID, packet and pixel boundaries;
 * PNG signature, chunk lengths, types and CRCs and every IHDR field (with the CRC fixed up half
 * the time, so the value gets past the CRC check); JPEG markers, segment lengths and frame header
 * fields, fill bytes and RST/TEM markers inserted, segments swapped or dropped.
 */
import { crc32 } from '../../../src/formats/crc32.js';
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

// ---------------------------------------------------------------------------------------- TGA

const TGA_HEADER = [
  ['idLength', 0, 1],
  ['colorMapType', 1, 1],
  ['imageType', 2, 1],
  ['colorMapFirst', 3, 2],
  ['colorMapLength', 5, 2],
  ['colorMapEntrySize', 7, 1],
  ['xOrigin', 8, 2],
  ['yOrigin', 10, 2],
  ['width', 12, 2],
  ['height', 14, 2],
  ['pixelSize', 16, 1],
  ['descriptor', 17, 1],
] as const;

type TGAFields = Record<(typeof TGA_HEADER)[number][0], Field>;

export interface TGALayout extends Layout {
  readonly header: TGAFields;
  /** Offsets of run-length packet headers, in order (type 10 only). */
  readonly packets: readonly number[];
  readonly pixelStart: number;
  readonly bytesPerPixel: number;
}

const MAX_PACKETS = 4096;

export function tgaLayout(bytes: Uint8Array): TGALayout {
  const header = Object.fromEntries(
    TGA_HEADER.map(([name, offset, size]) => [name, { name: `tga.${name}`, offset, size }]),
  ) as TGAFields;
  const fields = Object.values(header);
  const v = (f: Field) => readField(bytes, f);
  const pixelStart = 18 + v(header.idLength);
  const bytesPerPixel = Math.max(1, v(header.pixelSize) >> 3);
  const pixels = v(header.width) * v(header.height);
  const cuts: Cut[] = [
    { at: 18, name: 'end of header' },
    { at: pixelStart, name: 'end of image ID' },
    { at: pixelStart + pixels * bytesPerPixel, name: 'end of raw pixels' },
  ];
  const packets: number[] = [];
  if (v(header.imageType) === 10) {
    let p = pixelStart;
    let done = 0;
    while (p < bytes.length && done < pixels && packets.length < MAX_PACKETS) {
      packets.push(p);
      cuts.push({ at: p, name: `packet ${packets.length - 1}` });
      const count = (bytes[p] & 0x7f) + 1;
      p += 1 + ((bytes[p] & 0x80) !== 0 ? bytesPerPixel : bytesPerPixel * count);
      done += count;
    }
    cuts.push({ at: p, name: 'end of packets' });
  }
  return {
    fields,
    groups: [[header.width, header.height, header.xOrigin, header.yOrigin]],
    cuts,
    header,
    packets,
    pixelStart,
    bytesPerPixel,
  };
}

const TGA_VALUES = [0, 1, 2, 3, 9, 10, 11, 8, 15, 16, 24, 32, 0x20, 0x28, 8192, 8193, 4096, 255];

/** A run-length packet header changed: its count, its run bit, or its pixels dropped. */
function corruptPacket(bytes: Uint8Array, layout: TGALayout, r: Random, log: Log): Uint8Array {
  if (layout.packets.length === 0) return bytes;
  const k = r.int(layout.packets.length);
  const at = layout.packets[k];
  const old = bytes[at];
  const kind = r.int(4);
  if (kind === 0) {
    bytes[at] = r.pick([0x00, 0x7f, 0x80, 0xff]);
    log.push(`packet ${k} header = 0x${bytes[at].toString(16)} (was 0x${old.toString(16)})`);
  } else if (kind === 1) {
    bytes[at] ^= 0x80;
    log.push(`packet ${k} run bit toggled (0x${old.toString(16)} -> 0x${bytes[at].toString(16)})`);
  } else if (kind === 2) {
    const count = (old & 0x7f) + r.pick([1, -1, 16]);
    bytes[at] = (old & 0x80) | (count & 0x7f);
    log.push(`packet ${k} count field = ${count & 0x7f} (was ${old & 0x7f})`);
  } else {
    const next = layout.packets[k + 1] ?? bytes.length;
    log.push(`packet ${k} removed (bytes ${at}..${next})`);
    const out = new Uint8Array(bytes.length - (next - at));
    out.set(bytes.subarray(0, at));
    out.set(bytes.subarray(next), at);
    return out;
  }
  return bytes;
}

/** A header change the decoder may still accept: type 2 <-> 10, size swapped or shrunk. */
function reshapeTGA(bytes: Uint8Array, layout: TGALayout, r: Random, log: Log): void {
  const { header } = layout;
  const kind = r.int(3);
  if (kind === 0) {
    const type = readField(bytes, header.imageType);
    const next = type === 10 ? 2 : 10;
    writeField(bytes, header.imageType, next);
    log.push(`tga.imageType = ${next} (was ${type})`);
  } else if (kind === 1) {
    swapFields(bytes, { fields: [], groups: [[header.width, header.height]], cuts: [] }, r, log);
  } else {
    const f = r.chance(0.5) ? header.width : header.height;
    const old = readField(bytes, f);
    const value = r.range(1, Math.max(1, old));
    writeField(bytes, f, value);
    log.push(`${f.name} = ${value} (was ${old})`);
  }
}

const TGA_OPS: readonly (readonly [number, Mutation<TGALayout>])[] = [
  [25, (b, l, r, log) => void setField(b, l, r, log, TGA_VALUES)],
  [15, (b, l, r, log) => corruptPacket(b, l, r, log)],
  [10, (b, l, r, log) => void reshapeTGA(b, l, r, log)],
  [12, (b, l, r, log) => truncateAtBoundary(b, l, r, log)],
  [5, (b, l, r, log) => void flipBits(b, r, log, l.pixelStart, b.length, 'pixels')],
  [3, (b, _l, r, log) => void randomRun(b, r, log)],
];

export function mutateTGA(source: Uint8Array, r: Random, log: Log): Uint8Array {
  return mutateSteps(source, r, log, tgaLayout, TGA_OPS, 3);
}

// ---------------------------------------------------------------------------------------- PNG

interface Chunk {
  readonly at: number;
  readonly length: Field;
  readonly type: Field;
  readonly crc: Field;
  readonly dataLength: number;
}

export interface PNGLayout extends Layout {
  readonly chunks: readonly Chunk[];
  readonly ihdr: Field[];
}

const IHDR = [
  ['width', 0, 4],
  ['height', 4, 4],
  ['bitDepth', 8, 1],
  ['colorType', 9, 1],
  ['compression', 10, 1],
  ['filter', 11, 1],
  ['interlace', 12, 1],
] as const;

export function pngLayout(bytes: Uint8Array): PNGLayout {
  const fields: Field[] = [
    { name: 'png.signature[0..4]', offset: 0, size: 4, be: true },
    { name: 'png.signature[4..8]', offset: 4, size: 4, be: true },
  ];
  const cuts: Cut[] = [{ at: 8, name: 'end of signature' }];
  const chunks: Chunk[] = [];
  let at = 8;
  for (let i = 0; at + 12 <= bytes.length && i < 64; i++) {
    const length: Field = { name: `chunk ${i}.length`, offset: at, size: 4, be: true };
    const type: Field = { name: `chunk ${i}.type`, offset: at + 4, size: 4, be: true };
    const dataLength = readField(bytes, length);
    const crc: Field = { name: `chunk ${i}.crc`, offset: at + 8 + dataLength, size: 4, be: true };
    chunks.push({ at, length, type, crc, dataLength });
    fields.push(length, type, crc);
    cuts.push(
      { at, name: `chunk ${i}` },
      { at: at + 8, name: `chunk ${i} data` },
      { at: at + 8 + dataLength, name: `chunk ${i} crc` },
    );
    at += 12 + dataLength;
  }
  const ihdr: Field[] = IHDR.map(([name, offset, size]) => ({
    name: `IHDR.${name}`,
    offset: 16 + offset,
    size,
    be: true,
  }));
  fields.push(...ihdr);
  return { fields, groups: [[ihdr[0], ihdr[1]]], cuts, chunks, ihdr };
}

const PNG_VALUES = [
  0, 1, 13, 0x49484452, 0x49444154, 0x49454e44, 0x7fffffff, 0x80000000, 8192, 8193, 16, 2, 3, 4, 6,
];

/** Recomputes the CRC of chunk 0 (IHDR in a well-formed file). */
function fixIHDRCrc(bytes: Uint8Array, log: Log): void {
  if (bytes.length < 33) return;
  writeField(bytes, { name: '', offset: 29, size: 4, be: true }, crc32(bytes.subarray(12, 29)));
  log.push('IHDR CRC recomputed');
}

const PNG_OPS: readonly (readonly [number, Mutation<PNGLayout>])[] = [
  [15, (b, l, r, log) => void setField(b, l, r, log, PNG_VALUES)],
  [
    25,
    (b, l, r, log) => {
      setField(b, l, r, log, PNG_VALUES, r.pick(l.ihdr));
      fixIHDRCrc(b, log);
      return b;
    },
  ],
  [
    5,
    (b, l, r, log) => {
      swapFields(b, l, r, log);
      fixIHDRCrc(b, log);
      return b;
    },
  ],
  [15, (b, l, r, log) => truncateAtBoundary(b, l, r, log)],
  [5, (b, _l, r, log) => void flipBits(b, r, log)],
];

export function mutatePNG(source: Uint8Array, r: Random, log: Log): Uint8Array {
  return mutateSteps(source, r, log, pngLayout, PNG_OPS, 3);
}

// --------------------------------------------------------------------------------------- JPEG

interface Segment {
  readonly at: number;
  readonly end: number;
  readonly marker: Field;
}

export interface JPEGLayout extends Layout {
  readonly segments: readonly Segment[];
}

/** Markers with no length: SOI, EOI, TEM and RST0..7. */
function standalone(marker: number): boolean {
  return (
    marker === 0xd8 || marker === 0xd9 || marker === 0x01 || (marker >= 0xd0 && marker <= 0xd7)
  );
}

export function jpegLayout(bytes: Uint8Array): JPEGLayout {
  const fields: Field[] = [];
  const cuts: Cut[] = [];
  const segments: Segment[] = [];
  const lengths: Field[] = [];
  const sizes: Field[] = [];
  let pos = 0;
  for (let i = 0; pos + 2 <= bytes.length && i < 64; i++) {
    if (bytes[pos] !== 0xff) break;
    const marker: Field = { name: `segment ${i}.marker`, offset: pos + 1, size: 1 };
    const code = bytes[pos + 1];
    fields.push(marker);
    cuts.push({ at: pos, name: `segment ${i} (0x${code.toString(16)})` });
    if (code === 0xda || code === 0xd9) {
      segments.push({ at: pos, end: bytes.length, marker });
      break;
    }
    if (standalone(code)) {
      segments.push({ at: pos, end: pos + 2, marker });
      pos += 2;
      continue;
    }
    const length: Field = { name: `segment ${i}.length`, offset: pos + 2, size: 2, be: true };
    fields.push(length);
    lengths.push(length);
    const n = readField(bytes, length);
    if (code >= 0xc0 && code <= 0xcf && code !== 0xc4 && code !== 0xc8 && code !== 0xcc) {
      const sof = (name: string, offset: number, size: 1 | 2): Field => ({
        name: `SOF.${name}`,
        offset: pos + offset,
        size,
        be: true,
      });
      const height = sof('height', 5, 2);
      const width = sof('width', 7, 2);
      fields.push(sof('precision', 4, 1), height, width, sof('components', 9, 1));
      sizes.push(height, width);
    }
    const end = pos + 2 + Math.max(n, 2);
    segments.push({ at: pos, end, marker });
    cuts.push(
      { at: pos + 2, name: `segment ${i} length` },
      { at: end, name: `end of segment ${i}` },
    );
    pos = end;
  }
  return { fields, groups: [lengths, sizes], cuts, segments };
}

const JPEG_VALUES = [
  0xc0, 0xc1, 0xc2, 0xc3, 0xc4, 0xc8, 0xcc, 0xcf, 0xd0, 0xd7, 0xd8, 0xd9, 0xda, 0x01, 0xff, 0x00,
  0xe0, 0xfe, 2, 7, 8, 0xffff,
];

/** Fill bytes, a TEM or RST marker, or an SOI/EOI/SOS inserted before a segment. */
function insertMarker(bytes: Uint8Array, layout: JPEGLayout, r: Random, log: Log): Uint8Array {
  if (layout.segments.length === 0) return bytes;
  const s = r.pick(layout.segments);
  const insert = r.pick([
    [0xff],
    [0xff, 0xff, 0xff],
    [0xff, 0x01],
    [0xff, 0xd3],
    [0xff, 0xd8],
    [0xff, 0xd9],
    [0xff, 0xda, 0x00, 0x02],
    [0xff, 0xfe, 0x00, 0x02],
    [0xff, 0xc4, 0x00, 0x02],
  ]);
  log.push(`insert ${insert.map((b) => b.toString(16)).join(' ')} at ${s.at}`);
  return insertBytes(bytes, s.at, new Uint8Array(insert));
}

/** Two segments swapped, or one dropped. */
function moveSegment(bytes: Uint8Array, layout: JPEGLayout, r: Random, log: Log): Uint8Array {
  const segs = layout.segments.slice(1).filter((s) => s.end <= bytes.length);
  if (segs.length === 0) return bytes;
  const a = r.pick(segs);
  if (r.chance(0.4) || segs.length < 2) {
    log.push(`drop segment at ${a.at}..${a.end}`);
    return new Uint8Array([...bytes.subarray(0, a.at), ...bytes.subarray(a.end)]);
  }
  const i = segs.indexOf(a);
  const b = segs[(i + 1) % segs.length];
  const [x, y] = a.at < b.at ? [a, b] : [b, a];
  if (x.end > y.at) return bytes;
  log.push(`swap segments at ${x.at} and ${y.at}`);
  return new Uint8Array([
    ...bytes.subarray(0, x.at),
    ...bytes.subarray(y.at, y.end),
    ...bytes.subarray(x.end, y.at),
    ...bytes.subarray(x.at, x.end),
    ...bytes.subarray(y.end),
  ]);
}

const JPEG_OPS: readonly (readonly [number, Mutation<JPEGLayout>])[] = [
  [30, (b, l, r, log) => void setField(b, l, r, log, JPEG_VALUES)],
  [5, (b, l, r, log) => void swapFields(b, l, r, log)],
  [12, (b, l, r, log) => insertMarker(b, l, r, log)],
  [8, (b, l, r, log) => moveSegment(b, l, r, log)],
  [15, (b, l, r, log) => truncateAtBoundary(b, l, r, log)],
  [5, (b, _l, r, log) => void flipBits(b, r, log)],
];

export function mutateJPEG(source: Uint8Array, r: Random, log: Log): Uint8Array {
  return mutateSteps(source, r, log, jpegLayout, JPEG_OPS, 3);
}
