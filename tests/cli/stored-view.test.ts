import { zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { storedView } from '../../src/cli/stored-view.js';
import { crc32 } from '../../src/formats/crc32.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

describe('storedView: a pk3 served as if stored, inflated as it is read', () => {
  it('holds the players pack: the same entries, each stored, the same bytes', () => {
    const bytes = readOpenArenaPk3();
    const original = PK3Archive.open(bytes);
    const view = storedView(bytes);
    if (!view) throw new Error('no view');
    // Its directory, read from its tail (as the page does), without inflating any entry.
    const tailSize = Math.min(view.size, 4 * 1024 * 1024);
    const served = PK3Archive.openTail(view.read(view.size - tailSize, view.size), view.size);
    expect(served.entries.map((e) => [e.name, e.size, e.crc32])).toEqual(
      original.entries.map((e) => [e.name, e.size, e.crc32]),
    );
    expect(served.entries.every((e) => e.method === 0 && e.compressedSize === e.size)).toBe(true);
    // One player's files, as the page reads them: local header and data by range.
    const sergei = served.entries.filter(
      (e) => e.path.startsWith('models/players/sergei/') && !e.isDirectory,
    );
    expect(sergei.length).toBeGreaterThan(10);
    for (const entry of sergei) {
      const header = view.read(entry.localHeaderOffset, entry.localHeaderOffset + 30);
      const skip = 30 + (header[26] | (header[27] << 8)) + (header[28] | (header[29] << 8));
      const start = entry.localHeaderOffset + skip;
      const data = view.read(start, start + entry.size);
      expect(crc32(data), entry.path).toBe(entry.crc32);
      expect(Buffer.from(data).equals(original.read(entry.path)), entry.path).toBe(true);
    }
  });

  it('answers any range as the whole would', () => {
    const files: Record<string, Uint8Array> = {};
    for (let i = 0; i < 20; i++) {
      files[`dir/f${i}.txt`] = new TextEncoder().encode(`file ${i} `.repeat(50 * i + 1));
    }
    const bytes = zipSync(files, { level: 9 });
    const view = storedView(bytes);
    if (!view) throw new Error('no view');
    const whole = view.read(0, view.size);
    for (const [a, b] of [
      [0, 1],
      [5, 300],
      [29, 31],
      [1000, 4000],
      [view.size - 22, view.size],
      [view.size - 5, view.size + 100],
    ]) {
      expect(view.read(a, Math.min(b, view.size))).toEqual(
        whole.subarray(a, Math.min(b, view.size)),
      );
    }
    const archive = PK3Archive.open(whole);
    for (const [name, data] of Object.entries(files)) expect(archive.read(name)).toEqual(data);
  });

  it('serves a damaged entry at its declared size, which the reader reports by its CRC', () => {
    const bytes = zipSync(
      { 'a.txt': new TextEncoder().encode('hello hello hello hello') },
      { level: 9 },
    );
    const original = PK3Archive.open(bytes);
    const entry = original.entries[0];
    const damaged = bytes.slice();
    // The deflated data starts after the local header and the name.
    damaged[entry.localHeaderOffset + 30 + 5 + 2] ^= 0xff;
    const view = storedView(damaged);
    if (!view) throw new Error('no view');
    const served = PK3Archive.open(view.read(0, view.size));
    expect(served.entries[0].size).toBe(entry.size);
    expect(() => served.read('a.txt')).toThrow(/CRC|damaged|corrupt/i);
  });

  it('leaves what is not a pk3 to be served as it is', () => {
    expect(storedView(new Uint8Array([1, 2, 3]))).toBeUndefined();
  });
});
