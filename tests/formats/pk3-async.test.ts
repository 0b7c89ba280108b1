import { deflateSync, zipSync } from 'fflate';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { crc32 } from '../../src/formats/crc32.js';
import {
  checkedInflateAvailable,
  inflateRawChecked,
  inflateRawNative,
} from '../../src/formats/inflate.js';
import { PK3Archive, PK3Error } from '../../src/formats/pk3.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

/** Text-like bytes (seeded, so fixed). */
function payload(size: number, seed = 1): Uint8Array {
  const out = new Uint8Array(size);
  let s = seed;
  for (let i = 0; i < size; i++) {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    out[i] = 0x61 + ((s >>> 24) % 16);
  }
  return out;
}

const NAME = 'models/players/x/big.md3';
const DATA = payload(256 * 1024);

function archiveBytes(): Uint8Array {
  return zipSync({ [NAME]: DATA });
}

function at(bytes: Uint8Array, offset: number): number {
  return new DataView(bytes.buffer, bytes.byteOffset).getUint32(offset, true);
}

/** The central header's offset and the entry's data start, for the one-entry fixture. */
function places(bytes: Uint8Array): { central: number; local: number; data: number } {
  const eocd = bytes.length - 22;
  const central = at(bytes, eocd + 16);
  const local = at(bytes, central + 42);
  const view = new DataView(bytes.buffer, bytes.byteOffset);
  const data = local + 30 + view.getUint16(local + 26, true) + view.getUint16(local + 28, true);
  return { central, local, data };
}

/** The fixture with its declared size `delta` bytes off, in both headers. */
function resizedArchive(delta: number): Uint8Array {
  const bytes = archiveBytes();
  const { central, local } = places(bytes);
  const view = new DataView(bytes.buffer, bytes.byteOffset);
  view.setUint32(central + 24, DATA.length + delta, true);
  view.setUint32(local + 22, DATA.length + delta, true);
  return bytes;
}

/** The fixture with a CRC-32 one bit off, in both headers. */
function wrongCrcArchive(): Uint8Array {
  const bytes = archiveBytes();
  const { central, local } = places(bytes);
  const view = new DataView(bytes.buffer, bytes.byteOffset);
  view.setUint32(central + 16, at(bytes, central + 16) ^ 1, true);
  view.setUint32(local + 14, at(bytes, local + 14) ^ 1, true);
  return bytes;
}

/** The sync reader's verdict and the async one's, from fresh archives over the same bytes. */
async function both(bytes: Uint8Array): Promise<{ sync: unknown; async: unknown }> {
  let sync: unknown;
  try {
    sync = PK3Archive.open(bytes).read(NAME);
  } catch (error) {
    sync = error;
  }
  let async: unknown;
  try {
    async = await PK3Archive.open(bytes).readAsync(NAME);
  } catch (error) {
    async = error;
  }
  return { sync, async };
}

function sameError(a: unknown, b: unknown): void {
  expect(a).toBeInstanceOf(PK3Error);
  expect(b).toBeInstanceOf(PK3Error);
  const [x, y] = [a as PK3Error, b as PK3Error];
  expect({ code: y.code, message: y.message, offset: y.offset }).toEqual({
    code: x.code,
    message: x.message,
    offset: x.offset,
  });
}

describe('PK3Archive.readAsync', () => {
  afterEach(() => {
    vi.unstubAllGlobals();
  });

  it('gives read’s bytes for the deflated entries of the OpenArena pack, counted alike', async () => {
    const bytes = readOpenArenaPk3();
    const sync = PK3Archive.open(bytes);
    const async = PK3Archive.open(bytes);
    const deflated = sync
      .list()
      .filter((e) => e.method === 8)
      .slice(0, 80);
    expect(deflated.length).toBeGreaterThan(20);
    for (const entry of deflated) {
      const got = await async.readAsync(entry.path);
      expect(Buffer.from(got).equals(Buffer.from(sync.read(entry.path))), entry.path).toBe(true);
    }
    expect(async.bytesInflated).toBe(sync.bytesInflated);
  });

  it('refuses a corrupt stream as read does, and again at once', async () => {
    const bytes = archiveBytes();
    const { data } = places(bytes);
    bytes[data + 1000] ^= 0xff;
    bytes[data + 1001] ^= 0x5a;
    const { sync, async } = await both(bytes);
    sameError(sync, async);
    const archive = PK3Archive.open(bytes);
    const first = await archive.readAsync(NAME).catch((e: unknown) => e);
    const counted = archive.bytesInflated;
    await expect(archive.readAsync(NAME)).rejects.toBe(first);
    expect(archive.bytesInflated).toBe(counted);
  });

  it('refuses a declared size one more or one less than the stream’s, as read does', async () => {
    for (const delta of [-1, 1]) {
      const { sync, async } = await both(resizedArchive(delta));
      sameError(sync, async);
      expect((async as PK3Error).code).toBe('SIZE_MISMATCH');
    }
  });

  it('refuses a wrong CRC-32 as read does', async () => {
    const { sync, async } = await both(wrongCrcArchive());
    sameError(sync, async);
    expect((async as PK3Error).code).toBe('CRC_MISMATCH');
  });

  it('refuses a bad local header before inflating, as read does', async () => {
    const bytes = archiveBytes();
    const { local } = places(bytes);
    bytes[local] = 0;
    const { sync, async } = await both(bytes);
    sameError(sync, async);
  });

  it('inflates with fflate where the platform has no DecompressionStream', async () => {
    vi.stubGlobal('DecompressionStream', undefined);
    const got = await PK3Archive.open(archiveBytes()).readAsync(NAME);
    expect(Buffer.from(got).equals(Buffer.from(DATA))).toBe(true);
  });
});

describe('inflateRawNative', () => {
  const stream = deflateSync(DATA);

  it('inflates a raw deflate stream', async () => {
    const got = await inflateRawNative(stream, DATA.length + 1);
    expect(got && Buffer.from(got).equals(Buffer.from(DATA))).toBe(true);
  });

  it('stops at the limit: a longer stream fills it exactly', async () => {
    const got = await inflateRawNative(stream, 1000);
    expect(got?.length).toBe(1000);
    expect(Buffer.from(got!).equals(Buffer.from(DATA.subarray(0, 1000)))).toBe(true);
  });

  it('leaves a stream it refuses to the caller (undefined)', async () => {
    const junk = new Uint8Array(stream.length + 4);
    junk.set(stream);
    junk.fill(7, stream.length);
    // Bytes after the final block: fflate ignores them, as Node's zlib does; Chromium's refuses
    // them, and PK3Archive's fflate then decides. Either way the bytes are fflate's.
    const tail = await inflateRawNative(junk, DATA.length + 1);
    expect(tail === undefined || Buffer.from(tail).equals(Buffer.from(DATA))).toBe(true);
    expect(await inflateRawNative(stream.subarray(0, 5000), DATA.length + 1)).toBeUndefined();
    expect(await inflateRawNative(new Uint8Array([0xff, 0xff, 0xff]), 10)).toBeUndefined();
  });

  it("is undefined without Node's zlib or DecompressionStream", async () => {
    vi.stubGlobal('DecompressionStream', undefined);
    vi.spyOn(process, 'getBuiltinModule').mockReturnValue(undefined);
    expect(await inflateRawNative(stream, DATA.length + 1)).toBeUndefined();
    vi.restoreAllMocks();
    vi.unstubAllGlobals();
  });

  it("uses Node's zlib where the runtime hands it out, else the stream: the same bytes", async () => {
    const zlib = process.getBuiltinModule('node:zlib');
    const sync = vi.spyOn(zlib, 'inflateRawSync');
    const byZlib = await inflateRawNative(stream, DATA.length + 1);
    expect(sync).toHaveBeenCalledTimes(1);
    // A plain Uint8Array (a Buffer's slice() would share memory).
    expect(byZlib && Object.getPrototypeOf(byZlib)).toBe(Uint8Array.prototype);
    vi.spyOn(process, 'getBuiltinModule').mockReturnValue(undefined);
    const byStream = await inflateRawNative(stream, DATA.length + 1);
    expect(sync).toHaveBeenCalledTimes(1);
    vi.restoreAllMocks();
    expect(byZlib && Buffer.from(byZlib).equals(Buffer.from(DATA))).toBe(true);
    expect(byStream && Buffer.from(byStream).equals(Buffer.from(DATA))).toBe(true);
  });

  it("cuts at the limit with Node's zlib too (it throws there; the stream cuts)", async () => {
    const got = await inflateRawNative(stream, 1000);
    expect(got?.length).toBe(1000);
  });
});

/** Runs `body` as a browser would: no Node zlib, DecompressionStream's formats recorded. */
async function asBrowser<T>(body: (formats: string[]) => Promise<T>): Promise<T> {
  const formats: string[] = [];
  const Native = DecompressionStream;
  vi.spyOn(process, 'getBuiltinModule').mockReturnValue(undefined);
  vi.stubGlobal(
    'DecompressionStream',
    class extends Native {
      constructor(format: CompressionFormat) {
        formats.push(format);
        super(format);
      }
    },
  );
  try {
    return await body(formats);
  } finally {
    vi.restoreAllMocks();
    vi.unstubAllGlobals();
  }
}

describe('PK3Archive.readAsync where only the Compression Streams API inflates (a browser)', () => {
  it('inflates as gzip with the entry’s CRC-32 and size, giving read’s bytes', async () => {
    const bytes = readOpenArenaPk3();
    const sync = PK3Archive.open(bytes);
    const deflated = sync
      .list()
      .filter((e) => e.method === 8)
      .slice(0, 16);
    await asBrowser(async (formats) => {
      expect(checkedInflateAvailable()).toBe(true);
      const async = PK3Archive.open(bytes);
      for (const entry of deflated) {
        const got = await async.readAsync(entry.path);
        expect(Buffer.from(got).equals(Buffer.from(sync.read(entry.path))), entry.path).toBe(true);
      }
      expect(formats).toEqual(deflated.map(() => 'gzip'));
      expect(async.bytesInflated).toBe(deflated.reduce((n, e) => n + e.size, 0));
    });
  });

  it('refuses a corrupt stream, a wrong size and a wrong CRC-32 as read does', async () => {
    const corrupt = archiveBytes();
    corrupt[places(corrupt).data + 1000] ^= 0xff;
    const cases: [Uint8Array, string][] = [
      [corrupt, 'INFLATE_FAILED'],
      [resizedArchive(-1), 'SIZE_MISMATCH'],
      [resizedArchive(1), 'SIZE_MISMATCH'],
      [wrongCrcArchive(), 'CRC_MISMATCH'],
    ];
    for (const [bytes, code] of cases) {
      const { sync, async } = await asBrowser(() => both(bytes));
      sameError(sync, async);
      expect((async as PK3Error).code).toBe(code);
    }
  });
});

describe('inflateRawChecked', () => {
  const stream = deflateSync(DATA);
  const crc = crc32(DATA);

  it('inflates a raw deflate stream whose size and CRC-32 are the ones given', async () => {
    const got = await inflateRawChecked(stream, DATA.length, crc);
    expect(got && Buffer.from(got).equals(Buffer.from(DATA))).toBe(true);
  });

  it('is undefined for another CRC-32, another size, a corrupt or cut stream', async () => {
    expect(await inflateRawChecked(stream, DATA.length, (crc ^ 1) >>> 0)).toBeUndefined();
    expect(await inflateRawChecked(stream, DATA.length - 1, crc)).toBeUndefined();
    expect(await inflateRawChecked(stream, DATA.length + 1, crc)).toBeUndefined();
    const corrupt = stream.slice();
    corrupt[1000] ^= 0xff;
    expect(await inflateRawChecked(corrupt, DATA.length, crc)).toBeUndefined();
    expect(await inflateRawChecked(stream.subarray(0, 5000), DATA.length, crc)).toBeUndefined();
  });

  it('stops a stream at the size given: a bomb costs that much', async () => {
    const bomb = deflateSync(new Uint8Array(8 << 20));
    expect(await inflateRawChecked(bomb, 1000, crc32(new Uint8Array(1000)))).toBeUndefined();
  });

  it('is undefined without DecompressionStream', async () => {
    vi.stubGlobal('DecompressionStream', undefined);
    expect(await inflateRawChecked(stream, DATA.length, crc)).toBeUndefined();
    vi.unstubAllGlobals();
  });
});
