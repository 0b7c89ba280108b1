/**
 * The checksum zip stores for each entry's uncompressed data.
 *
 * CONTRIBUTOR NOTES: slicing-by-8 (eight tables, eight bytes a step): ~2x the byte-at-a-time
 * loop in V8 (4 MB: 11 ms against 21 in node), which checks every entry inflated.
 */

import { nodeZlib } from './platform.js';

let tables: Uint32Array | undefined;

/** Table k at [256 k, 256 k + 256): the CRC of byte n followed by k zero bytes. */
function crcTables(): Uint32Array {
  const t = new Uint32Array(256 * 8);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  for (let n = 0; n < 256; n++) {
    for (let k = 1; k < 8; k++) {
      const prev = t[256 * (k - 1) + n];
      t[256 * k + n] = t[prev & 0xff] ^ (prev >>> 8);
    }
  }
  return t;
}

/** CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), as zip uses; fflate does not export it. */
export function crc32(data: Uint8Array): number {
  // Node's zlib where the runtime has it: several times this loop's speed (platform.ts).
  const native = nodeZlib()?.crc32;
  if (native) return native(data) >>> 0;
  return crc32Portable(data);
}

/** {@link crc32} in JavaScript, whatever the platform. */
export function crc32Portable(data: Uint8Array): number {
  tables ??= crcTables();
  const t = tables;
  let crc = 0xffffffff;
  let i = 0;
  const end8 = data.length - (data.length % 8);
  for (; i < end8; i += 8) {
    const a = crc ^ (data[i] | (data[i + 1] << 8) | (data[i + 2] << 16) | (data[i + 3] << 24));
    crc =
      t[1792 + (a & 0xff)] ^
      t[1536 + ((a >>> 8) & 0xff)] ^
      t[1280 + ((a >>> 16) & 0xff)] ^
      t[1024 + (a >>> 24)] ^
      t[768 + data[i + 4]] ^
      t[512 + data[i + 5]] ^
      t[256 + data[i + 6]] ^
      t[data[i + 7]];
  }
  for (; i < data.length; i++) crc = t[(crc ^ data[i]) & 0xff] ^ (crc >>> 8);
  return (crc ^ 0xffffffff) >>> 0;
}
