import { crc32 as zlibCrc32 } from 'node:zlib';
import { describe, expect, it, vi } from 'vitest';
import { crc32, crc32Portable } from '../../src/formats/crc32.js';

/** The byte-at-a-time definition, as a reference independent of the tables. */
function bitwise(data: Uint8Array): number {
  let crc = 0xffffffff;
  for (const byte of data) {
    crc ^= byte;
    for (let k = 0; k < 8; k++) crc = crc & 1 ? 0xedb88320 ^ (crc >>> 1) : crc >>> 1;
  }
  return (crc ^ 0xffffffff) >>> 0;
}

describe('crc32', () => {
  it('is the zip CRC-32 of the check string', () => {
    expect(crc32(new TextEncoder().encode('123456789'))).toBe(0xcbf43926);
    expect(crc32(new Uint8Array(0))).toBe(0);
  });

  it('matches the bitwise definition for every length 0-40 and unaligned views (seed 7)', () => {
    let s = 7;
    const bytes = new Uint8Array(4096 + 3);
    for (let i = 0; i < bytes.length; i++) {
      s = (Math.imul(s, 1103515245) + 12345) >>> 0;
      bytes[i] = s >>> 24;
    }
    for (let offset = 0; offset < 3; offset++) {
      for (let n = 0; n <= 40; n++) {
        const view = bytes.subarray(offset, offset + n);
        expect(crc32(view), `offset ${offset} length ${n}`).toBe(bitwise(view));
      }
      const long = bytes.subarray(offset, offset + 4096);
      expect(crc32(long)).toBe(bitwise(long));
      expect(crc32(long)).toBe(zlibCrc32(long) >>> 0);
      expect(crc32Portable(long)).toBe(bitwise(long));
      for (let n = 0; n <= 40; n++) {
        const view = bytes.subarray(offset, offset + n);
        expect(crc32Portable(view), `portable, offset ${offset} length ${n}`).toBe(bitwise(view));
      }
    }
  });

  it("takes Node's zlib where the runtime hands it out, the portable loop where not", () => {
    const data = new TextEncoder().encode('123456789');
    const zlib = process.getBuiltinModule('node:zlib');
    const native = vi.spyOn(zlib, 'crc32');
    expect(crc32(data)).toBe(0xcbf43926);
    expect(native).toHaveBeenCalledTimes(1);
    vi.spyOn(process, 'getBuiltinModule').mockReturnValue(undefined);
    expect(crc32(data)).toBe(0xcbf43926);
    expect(native).toHaveBeenCalledTimes(1);
    vi.restoreAllMocks();
  });
});
