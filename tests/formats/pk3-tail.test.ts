/**
 * An archive opened from its tail, as a reader by HTTP range opens it: the same entries and the
 * same bytes as the archive held whole, each entry read from its span alone, and a clear error
 * for every byte range that does not hold what it must.
 */
import { strToU8, zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { PK3Archive, PK3Error } from '../../src/formats/pk3.js';
import { type RangeReader, VirtualFS } from '../../src/formats/vfs.js';
import { caught } from '../utils/errors.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

/** Bytes that do not compress (a linear congruential sequence), so the spans are long. */
function noise(length: number, seed: number): Uint8Array {
  const out = new Uint8Array(length);
  let x = seed;
  for (let i = 0; i < length; i++) {
    x = (Math.imul(x, 1664525) + 1013904223) >>> 0;
    out[i] = x >>> 24;
  }
  return out;
}

const ZIP = zipSync({
  'models/a.md3': noise(5000, 1),
  'scripts/x.shader': [strToU8('textures/x { }'), { level: 0 }],
  'models/empty.txt': strToU8(''),
  'textures/b.tga': noise(70_000, 2),
});
/** The central directory's offset, read from the EOCD record (no comment: the last 22 bytes). */
const CENTRAL = new DataView(ZIP.buffer, ZIP.byteOffset).getUint32(ZIP.length - 22 + 16, true);

/** The last `n` bytes of `bytes` (all of them when shorter). */
function tail(bytes: Uint8Array, n: number): Uint8Array {
  return bytes.subarray(Math.max(0, bytes.length - n));
}

describe('PK3Archive.openTail', () => {
  it('lists and reads what open does, each entry from its span alone', () => {
    const whole = PK3Archive.open(ZIP);
    const start = PK3Archive.directoryStart(tail(ZIP, 1024), ZIP.length);
    expect(start).toBe(CENTRAL);
    const partial = PK3Archive.openTail(ZIP.subarray(start), ZIP.length);
    expect(partial.partial).toBe(true);
    expect(whole.partial).toBe(false);
    expect(partial.entries).toEqual(whole.entries);
    for (const entry of partial.list()) {
      const { start: from, end } = partial.span(entry);
      expect(from).toBe(entry.localHeaderOffset);
      expect(partial.read(entry, ZIP.slice(from, end))).toEqual(whole.read(entry.path));
    }
    // Spans tile the archive up to the central directory.
    const spans = partial.list().map((e) => partial.span(e));
    expect(spans[0].start).toBe(0);
    for (let i = 1; i < spans.length; i++) expect(spans[i].start).toBe(spans[i - 1].end);
    expect(spans.at(-1)?.end).toBe(start);
  });

  it('refuses a tail that starts after the central directory, and reads without their bytes', () => {
    const short = tail(ZIP, 40);
    expect(caught(() => PK3Archive.openTail(short, ZIP.length), PK3Error).code).toBe('TRUNCATED');
    const partial = PK3Archive.openTail(tail(ZIP, 2000), ZIP.length);
    const error = caught(() => partial.read('textures/b.tga'), PK3Error);
    expect(error.code).toBe('TRUNCATED');
    expect(error.message).toContain('textures/b.tga');
    const { start, end } = partial.span('textures/b.tga');
    const cut = caught(() => partial.read('textures/b.tga', ZIP.slice(start, end - 10)), PK3Error);
    expect(cut.code).toBe('TRUNCATED');
    expect(cut.message).toContain('data is not among the bytes read');
    // Bytes of another entry: its local header names another size, which the check sees.
    const other = partial.span('models/a.md3');
    const wrong = caught(
      () => partial.read('textures/b.tga', ZIP.slice(other.start, other.end)),
      PK3Error,
    );
    expect(wrong.code).toBe('BAD_LOCAL_HEADER');
    expect(() => PK3Archive.openTail(ZIP, ZIP.length - 1)).toThrow(RangeError);
  });

  it('reads a player from the OpenArena pack through a VirtualFS, fetching only its spans', async () => {
    const pk3 = readOpenArenaPk3();
    const size = pk3.length;
    const first = tail(pk3, 65_557);
    const start = PK3Archive.directoryStart(first, size);
    const archive = PK3Archive.openTail(pk3.subarray(start), size);
    let fetched = 0;
    const readRange: RangeReader = async (from, to) => {
      fetched += to - from;
      return pk3.slice(from, to);
    };
    const vfs = new VirtualFS();
    vfs.addPartialPK3(archive, readRange, 'pak2-players.pk3');
    const whole = new VirtualFS();
    whole.addPK3(pk3, 'pak2-players.pk3');
    expect(vfs.list()).toEqual(whole.list());
    const path = 'models/players/sergei/lower.md3';
    expect(await vfs.read(path)).toEqual(await whole.read(path));
    expect(fetched).toBeGreaterThan(0);
    expect(fetched).toBeLessThan(archive.get(path)!.compressedSize + 200);
    expect(vfs.sourceOf(path)).toBe('pak2-players.pk3');
  });
});
