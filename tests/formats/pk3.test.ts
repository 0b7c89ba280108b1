import { inflateSync, strToU8, zipSync } from 'fflate';
import { beforeEach, describe, expect, it, vi } from 'vitest';
import {
  normalizePK3Path,
  openPK3,
  PK3_DEFAULTS,
  PK3Archive,
  PK3Error,
  type PK3ErrorCode,
} from '../../src/formats/pk3.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

vi.mock('fflate', async (importOriginal) => {
  const actual = await importOriginal<typeof import('fflate')>();
  return { ...actual, inflateSync: vi.fn(actual.inflateSync) };
});
const inflateSpy = vi.mocked(inflateSync);

const EOCD_SIGNATURE = 0x06054b50;
const CENTRAL_SIGNATURE = 0x02014b50;

/** Where one entry's headers sit in a fixture. */
interface EntryLayout {
  readonly name: string;
  readonly central: number;
  readonly local: number;
  readonly dataStart: number;
}

interface Layout {
  readonly eocd: number;
  readonly centralOffset: number;
  readonly entries: EntryLayout[];
}

function view(bytes: Uint8Array): DataView {
  return new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
}

/** Parses a well-formed fixture independently of the reader under test. */
function layout(bytes: Uint8Array): Layout {
  const v = view(bytes);
  let eocd = bytes.length - 22;
  while (v.getUint32(eocd, true) !== EOCD_SIGNATURE) eocd--;
  const count = v.getUint16(eocd + 10, true);
  const centralOffset = v.getUint32(eocd + 16, true);
  const entries: EntryLayout[] = [];
  let pos = centralOffset;
  for (let i = 0; i < count; i++) {
    expect(v.getUint32(pos, true)).toBe(CENTRAL_SIGNATURE);
    const n = v.getUint16(pos + 28, true);
    const name = new TextDecoder().decode(bytes.subarray(pos + 46, pos + 46 + n));
    const local = v.getUint32(pos + 42, true);
    const dataStart = local + 30 + v.getUint16(local + 26, true) + v.getUint16(local + 28, true);
    entries.push({ name, central: pos, local, dataStart });
    pos += 46 + n + v.getUint16(pos + 30, true) + v.getUint16(pos + 32, true);
  }
  return { eocd, centralOffset, entries };
}

function entryLayout(bytes: Uint8Array, name: string): EntryLayout {
  const found = layout(bytes).entries.find((e) => e.name === name);
  if (found === undefined) throw new Error(`fixture has no ${name}`);
  return found;
}

function setU16(bytes: Uint8Array, offset: number, value: number): void {
  view(bytes).setUint16(offset, value, true);
}

function setU32(bytes: Uint8Array, offset: number, value: number): void {
  view(bytes).setUint32(offset, value, true);
}

function getU32(bytes: Uint8Array, offset: number): number {
  return view(bytes).getUint32(offset, true);
}

const STORED_TEXT = 'stored text\n';
const DEFLATED_TEXT = 'deflated '.repeat(50);

/** A small archive: one stored file, one deflated file, one directory. */
function smallArchive(): Uint8Array {
  return zipSync({
    'scripts/Stored.txt': [strToU8(STORED_TEXT), { level: 0 }],
    'Models\\Players\\Sarge\\LOWER.md3': strToU8(DEFLATED_TEXT),
    'models/players': {},
  });
}

function catchPK3(fn: () => unknown): PK3Error {
  try {
    fn();
  } catch (e) {
    if (e instanceof PK3Error) return e;
    throw new Error(`expected a PK3Error, got ${String(e)}`);
  }
  throw new Error('expected a PK3Error, nothing was thrown');
}

function expectCode(fn: () => unknown, code: PK3ErrorCode): PK3Error {
  const error = catchPK3(fn);
  expect(error.code, error.message).toBe(code);
  return error;
}

/** Opens and reads every file; any error must be a PK3Error. */
function openAndReadAll(bytes: Uint8Array): void {
  try {
    const archive = PK3Archive.open(bytes);
    for (const entry of archive.list()) archive.read(entry);
  } catch (e) {
    if (!(e instanceof PK3Error)) throw e;
  }
}

beforeEach(() => {
  inflateSpy.mockClear();
});

describe('normalizePK3Path', () => {
  it('lowercases, turns backslashes into slashes and strips leading "/" and "./"', () => {
    expect(normalizePK3Path('Models\\Players\\SARGE\\Lower.MD3')).toBe(
      'models/players/sarge/lower.md3',
    );
    expect(normalizePK3Path('/scripts/a.shader')).toBe('scripts/a.shader');
    expect(normalizePK3Path('./scripts/a.shader')).toBe('scripts/a.shader');
    expect(normalizePK3Path('.\\/./x')).toBe('x');
    expect(normalizePK3Path('models/')).toBe('models/');
  });
});

describe('PK3Archive.open', () => {
  it('lists entries without inflating anything', () => {
    const archive = PK3Archive.open(smallArchive());
    expect(archive.entries.map((e) => e.name)).toEqual([
      'scripts/Stored.txt',
      'Models\\Players\\Sarge\\LOWER.md3',
      'models/players/',
    ]);
    expect(archive.entries.map((e) => e.path)).toEqual([
      'scripts/stored.txt',
      'models/players/sarge/lower.md3',
      'models/players/',
    ]);
    expect(archive.entries.map((e) => e.method)).toEqual([0, 8, 8]);
    expect(archive.entries[0].size).toBe(STORED_TEXT.length);
    expect(archive.entries[1].size).toBe(DEFLATED_TEXT.length);
    expect(archive.bytesInflated).toBe(0);
    expect(inflateSpy).not.toHaveBeenCalled();
  });

  it('reads no local header or entry data', () => {
    const bytes = smallArchive();
    const { centralOffset } = layout(bytes);
    bytes.fill(0xee, 0, centralOffset);
    const archive = PK3Archive.open(bytes);
    expect(archive.entries).toHaveLength(3);
    expectCode(() => archive.read('scripts/stored.txt'), 'BAD_LOCAL_HEADER');
  });

  it('accepts input at an unaligned byteOffset', () => {
    const bytes = smallArchive();
    const backing = new Uint8Array(bytes.length + 8);
    backing.set(bytes, 1);
    const archive = PK3Archive.open(backing.subarray(1, 1 + bytes.length));
    expect(archive.readText('scripts/stored.txt')).toBe(STORED_TEXT);
    expect(archive.readText('models/players/sarge/lower.md3')).toBe(DEFLATED_TEXT);
  });

  it('finds the end record behind an archive comment, even one holding its signature', () => {
    const bytes = smallArchive();
    const comment = new Uint8Array([
      0x50,
      0x4b,
      0x05,
      0x06,
      ...strToU8(' not a record '.repeat(3)),
    ]);
    const withComment = new Uint8Array(bytes.length + comment.length);
    withComment.set(bytes);
    withComment.set(comment, bytes.length);
    setU16(withComment, layout(bytes).eocd + 20, comment.length);
    expect(PK3Archive.open(withComment).readText('scripts/stored.txt')).toBe(STORED_TEXT);
  });

  it('opens an empty archive', () => {
    const archive = PK3Archive.open(zipSync({}));
    expect(archive.entries).toEqual([]);
    expect(archive.list()).toEqual([]);
  });

  it('rejects input that is not a zip', () => {
    for (const input of [
      new Uint8Array(0),
      new Uint8Array(21),
      strToU8('IDP3 this is an md3, not a pk3'.repeat(10)),
      new Uint8Array(100_000).fill(0x50),
    ]) {
      const error = expectCode(() => PK3Archive.open(input), 'NOT_ZIP');
      expect(error.message).toMatch(/^pk3: /);
    }
  });

  it('calls a zip whose end is missing truncated', () => {
    const bytes = smallArchive();
    expectCode(() => PK3Archive.open(bytes.subarray(0, bytes.length - 30)), 'TRUNCATED');
  });

  it('throws only PK3Error for every truncation of a small archive', () => {
    const bytes = smallArchive();
    for (let length = 0; length < bytes.length; length++) {
      expect(() => PK3Archive.open(bytes.subarray(0, length)), `length ${length}`).toThrow(
        PK3Error,
      );
      expect(() => openAndReadAll(bytes.subarray(length)), `from ${length}`).not.toThrow();
    }
  });

  it('rejects zip64 archives and entries', () => {
    const bytes = smallArchive();
    const { eocd, entries } = layout(bytes);

    const offset = bytes.slice();
    setU32(offset, eocd + 16, 0xffffffff);
    expect(expectCode(() => PK3Archive.open(offset), 'ZIP64').message).toContain(
      'zip64 not supported',
    );

    const entrySize = bytes.slice();
    setU32(entrySize, entries[1].central + 24, 0xffffffff);
    expect(expectCode(() => PK3Archive.open(entrySize), 'ZIP64').message).toContain(
      'zip64 not supported',
    );

    const locator = new Uint8Array(bytes.length + 20);
    locator.set(bytes.subarray(0, eocd));
    setU32(locator, eocd, 0x07064b50);
    locator.set(bytes.subarray(eocd), eocd + 20);
    expectCode(() => PK3Archive.open(locator), 'ZIP64');
  });

  it('rejects a central directory that does not fit or does not add up', () => {
    const bytes = smallArchive();
    const { eocd, entries } = layout(bytes);
    const patches: [number, number][] = [
      [eocd + 12, getU32(bytes, eocd + 12) + 1],
      [eocd + 16, getU32(bytes, eocd + 16) + 1],
      [entries[0].central + 42, bytes.length],
      [entries[0].central + 20, 0x7fffffff],
    ];
    for (const [offset, value] of patches) {
      const patched = bytes.slice();
      setU32(patched, offset, value);
      expectCode(() => PK3Archive.open(patched), 'BAD_CENTRAL_DIRECTORY');
    }
  });

  it('enforces maxEntries', () => {
    const error = expectCode(
      () => PK3Archive.open(smallArchive(), { maxEntries: 2 }),
      'TOO_MANY_ENTRIES',
    );
    expect(error.message).toContain('maxEntries limit of 2');
    expect(PK3Archive.open(smallArchive(), { maxEntries: 3 }).entries).toHaveLength(3);
  });

  it('has documented defaults and refuses nonsense options', () => {
    expect(PK3_DEFAULTS).toEqual({
      maxEntrySize: 256 * 1024 * 1024,
      maxTotalInflated: 1024 * 1024 * 1024,
      maxEntries: 65535,
    });
    expect(() => PK3Archive.open(smallArchive(), { maxEntrySize: Number.NaN })).toThrow(RangeError);
    expect(() => PK3Archive.open(smallArchive(), { maxEntries: -1 })).toThrow(RangeError);
  });

  it('openPK3 is PK3Archive.open', () => {
    expect(openPK3(smallArchive())).toBeInstanceOf(PK3Archive);
  });
});

describe('lookup', () => {
  it('is case-insensitive with "\\" equal to "/"', () => {
    const archive = PK3Archive.open(smallArchive());
    const entry = archive.get('models/players/sarge/lower.md3');
    expect(entry?.name).toBe('Models\\Players\\Sarge\\LOWER.md3');
    for (const path of [
      'MODELS/PLAYERS/SARGE/LOWER.MD3',
      'models\\players\\sarge\\lower.md3',
      '/Models/Players/Sarge/lower.md3',
      './models\\Players/sarge/Lower.md3',
    ]) {
      expect(archive.get(path), path).toBe(entry);
      expect(archive.has(path), path).toBe(true);
    }
    expect(archive.has('models/players/sarge/upper.md3')).toBe(false);
    expect(archive.get('SCRIPTS\\stored.TXT')?.name).toBe('scripts/Stored.txt');
  });

  it('lets the later of two entries with the same path win', () => {
    const archive = PK3Archive.open(
      zipSync({ 'Dup.TXT': strToU8('first'), 'x.md3': strToU8('x'), 'dup.txt': strToU8('second') }),
    );
    expect(archive.entries).toHaveLength(3);
    expect(archive.readText('DUP.txt')).toBe('second');
    expect(archive.list().map((e) => e.name)).toEqual(['x.md3', 'dup.txt']);
    expect(archive.readText(archive.entries[0])).toBe('first');
  });

  it('lists files only, optionally by case-insensitive extension', () => {
    const archive = PK3Archive.open(
      zipSync({
        'a/B.MD3': strToU8('1'),
        'a/c.md3': strToU8('2'),
        'a/d.skin': strToU8('3'),
        e: {},
      }),
    );
    expect(archive.entries.filter((e) => e.isDirectory).map((e) => e.path)).toEqual(['e/']);
    expect(archive.list().map((e) => e.path)).toEqual(['a/b.md3', 'a/c.md3', 'a/d.skin']);
    for (const ext of ['.md3', 'MD3', '.Md3']) {
      expect(archive.list(ext).map((e) => e.path)).toEqual(['a/b.md3', 'a/c.md3']);
    }
    expect(archive.list('.tga')).toEqual([]);
  });

  it('decodes names as UTF-8 when flag bit 11 is set, else as latin1', () => {
    const bytes = zipSync({ 'modèle.txt': strToU8('x') });
    const { central, local } = layout(bytes).entries[0];
    const flags = view(bytes).getUint16(central + 8, true);
    expect(flags & 0x800).toBe(0x800);
    expect(PK3Archive.open(bytes).entries[0].name).toBe('modèle.txt');

    setU16(bytes, central + 8, flags & ~0x800);
    setU16(bytes, local + 6, flags & ~0x800);
    const latin1 = PK3Archive.open(bytes);
    expect(latin1.entries[0].name).toBe('modÃ¨le.txt');
    expect(latin1.readText('MODÃ¨LE.txt')).toBe('x');
  });

  it('treats directories as listed but unreadable', () => {
    const archive = PK3Archive.open(smallArchive());
    const dir = archive.get('Models\\Players\\');
    expect(dir?.isDirectory).toBe(true);
    expect(archive.list().some((e) => e.isDirectory)).toBe(false);
    expectCode(() => archive.read('models/players/'), 'IS_DIRECTORY');
  });

  it('reports missing entries and entries of another archive as NOT_FOUND', () => {
    const archive = PK3Archive.open(smallArchive());
    const error = expectCode(() => archive.read('Models/Missing.md3'), 'NOT_FOUND');
    expect(error.entry).toBe('Models/Missing.md3');
    expect(error.message).toBe('pk3: entry "Models/Missing.md3": not found in the archive');
    const other = PK3Archive.open(smallArchive()).entries[0];
    expectCode(() => archive.read(other), 'NOT_FOUND');
  });
});

describe('read', () => {
  it('reads stored and deflated entries by path or entry', () => {
    const archive = PK3Archive.open(smallArchive());
    const stored = archive.read('scripts/stored.txt');
    expect(new TextDecoder().decode(stored)).toBe(STORED_TEXT);
    expect(inflateSpy).not.toHaveBeenCalled();
    expect(archive.bytesInflated).toBe(STORED_TEXT.length);

    const entry = archive.get('models/players/sarge/lower.md3')!;
    expect(archive.readText(entry)).toBe(DEFLATED_TEXT);
    expect(inflateSpy).toHaveBeenCalledTimes(1);
    expect(archive.bytesInflated).toBe(STORED_TEXT.length + DEFLATED_TEXT.length);
  });

  it('returns a copy, not a view of the archive', () => {
    const bytes = smallArchive();
    const archive = PK3Archive.open(bytes);
    archive.read('scripts/stored.txt').fill(0);
    expect(archive.readText('scripts/stored.txt')).toBe(STORED_TEXT);
  });

  it('decodes text as latin1, byte for byte', () => {
    const archive = PK3Archive.open(zipSync({ 't.cfg': new Uint8Array([0x61, 0xe9, 0x80, 0x0a]) }));
    expect(archive.readText('t.cfg')).toBe('a\u00e9\u0080\n');
  });

  it('uses the local header name and extra lengths, which may differ from the central ones', () => {
    const extra = { 51966: new Uint8Array(12).fill(7) };
    const bytes = zipSync({ 'a.txt': [strToU8(DEFLATED_TEXT), { extra }] });
    const { eocd, entries } = layout(bytes);
    const { central } = entries[0];
    const extraLength = view(bytes).getUint16(central + 30, true);
    expect(extraLength).toBe(16);
    const cut = central + 46 + 'a.txt'.length;
    const patched = new Uint8Array(bytes.length - extraLength);
    patched.set(bytes.subarray(0, cut));
    patched.set(bytes.subarray(cut + extraLength), cut);
    setU16(patched, central + 30, 0);
    setU32(patched, eocd - extraLength + 12, getU32(bytes, eocd + 12) - extraLength);
    expect(PK3Archive.open(patched).readText('a.txt')).toBe(DEFLATED_TEXT);
  });

  it('names the entry and method of an unsupported compression method', () => {
    const bytes = smallArchive();
    const { central, local } = entryLayout(bytes, 'scripts/Stored.txt');
    setU16(bytes, central + 10, 12);
    setU16(bytes, local + 8, 12);
    const archive = PK3Archive.open(bytes);
    expect(archive.get('scripts/stored.txt')?.method).toBe(12);
    const error = expectCode(() => archive.read('scripts/stored.txt'), 'UNSUPPORTED_METHOD');
    expect(error.entry).toBe('scripts/Stored.txt');
    expect(error.message).toContain('"scripts/Stored.txt"');
    expect(error.message).toContain('method 12');
    expect(archive.readText('models/players/sarge/lower.md3')).toBe(DEFLATED_TEXT);
  });

  it('rejects a local header that disagrees with the central directory', () => {
    const bytes = smallArchive();
    const { local } = entryLayout(bytes, 'Models\\Players\\Sarge\\LOWER.md3');
    const method = bytes.slice();
    setU16(method, local + 8, 0);
    expectCode(
      () => PK3Archive.open(method).read('models/players/sarge/lower.md3'),
      'BAD_LOCAL_HEADER',
    );
    const crc = bytes.slice();
    setU32(crc, local + 14, getU32(bytes, local + 14) ^ 1);
    expectCode(
      () => PK3Archive.open(crc).read('models/players/sarge/lower.md3'),
      'BAD_LOCAL_HEADER',
    );
  });

  it('refuses encrypted entries', () => {
    const bytes = smallArchive();
    const { central, local } = entryLayout(bytes, 'scripts/Stored.txt');
    const both = bytes.slice();
    setU16(both, central + 8, 1);
    setU16(both, local + 6, 1);
    const error = expectCode(() => PK3Archive.open(both).read('scripts/stored.txt'), 'ENCRYPTED');
    expect(error.message).toContain('"scripts/Stored.txt"');
    const localOnly = bytes.slice();
    setU16(localOnly, local + 6, 1);
    expectCode(() => PK3Archive.open(localOnly).read('scripts/stored.txt'), 'ENCRYPTED');
  });

  it('detects a CRC mismatch and says where', () => {
    const bytes = smallArchive();
    const { local, dataStart } = entryLayout(bytes, 'scripts/Stored.txt');
    bytes[dataStart + 3] ^= 0x20;
    const archive = PK3Archive.open(bytes);
    const error = expectCode(() => archive.read('scripts/stored.txt'), 'CRC_MISMATCH');
    expect(error.message).toMatch(
      new RegExp(
        `^pk3: entry "scripts/Stored.txt": CRC-32 is 0x[0-9a-f]{8}, central directory says ` +
          `0x[0-9a-f]{8} \\(local header at offset 0x${local.toString(16)}\\)$`,
      ),
    );
    expect(error.offset).toBe(local);
    // The stream was inflated: its work is counted, once.
    const { size } = archive.get('scripts/stored.txt')!;
    expect(archive.bytesInflated).toBe(size);
    // And the entry is refused again at once, with the same error, counted no more.
    expect(archive.failure(archive.get('scripts/stored.txt')!)).toBe(error);
    expect(() => archive.read('scripts/stored.txt')).toThrow(error);
    expect(archive.bytesInflated).toBe(size);
  });

  it('detects a deflate stream that inflates to more or fewer bytes than declared', () => {
    const name = 'Models\\Players\\Sarge\\LOWER.md3';
    for (const delta of [-1, 1, 100]) {
      const bytes = smallArchive();
      const { central, local } = entryLayout(bytes, name);
      setU32(bytes, central + 24, DEFLATED_TEXT.length + delta);
      setU32(bytes, local + 22, DEFLATED_TEXT.length + delta);
      const error = expectCode(() => PK3Archive.open(bytes).read(name), 'SIZE_MISMATCH');
      expect(error.message).toContain(`${DEFLATED_TEXT.length + delta} bytes declared`);
    }
  });

  it('detects a stored entry whose sizes differ', () => {
    const bytes = smallArchive();
    const { central, local } = entryLayout(bytes, 'scripts/Stored.txt');
    setU32(bytes, central + 24, STORED_TEXT.length - 1);
    setU32(bytes, local + 22, STORED_TEXT.length - 1);
    expectCode(() => PK3Archive.open(bytes).read('scripts/stored.txt'), 'SIZE_MISMATCH');
  });

  it('wraps corrupt deflate data in INFLATE_FAILED', () => {
    const bytes = zipSync({ 'a.bin': strToU8(DEFLATED_TEXT) });
    const { dataStart } = layout(bytes).entries[0];
    bytes[dataStart] = 0xff;
    const error = expectCode(() => PK3Archive.open(bytes).read('a.bin'), 'INFLATE_FAILED');
    expect(error.entry).toBe('a.bin');
  });

  it('enforces maxEntrySize and names the limit', () => {
    const archive = PK3Archive.open(smallArchive(), { maxEntrySize: 11 });
    const error = expectCode(() => archive.read('scripts/stored.txt'), 'ENTRY_TOO_LARGE');
    expect(error.message).toContain('maxEntrySize limit of 11');
    expect(archive.bytesInflated).toBe(0);
    expect(
      PK3Archive.open(smallArchive(), { maxEntrySize: 12 }).read('scripts/stored.txt'),
    ).toHaveLength(12);
  });

  it('enforces maxTotalInflated over the archive lifetime and names the limit', () => {
    const limit = 2 * STORED_TEXT.length + 1;
    const archive = PK3Archive.open(smallArchive(), { maxTotalInflated: limit });
    archive.read('scripts/stored.txt');
    archive.read('scripts/stored.txt');
    const error = expectCode(() => archive.read('scripts/stored.txt'), 'TOTAL_LIMIT');
    expect(error.message).toContain(`maxTotalInflated limit of ${limit}`);
    expect(archive.bytesInflated).toBe(2 * STORED_TEXT.length);
  });

  it('refuses a zip bomb before inflating it', () => {
    const bomb = zipSync({ 'bomb.bin': new Uint8Array(10 * 1024 * 1024) });
    expect(bomb.length).toBeLessThan(64 * 1024);
    const archive = PK3Archive.open(bomb, { maxEntrySize: 1024 * 1024 });
    const error = expectCode(() => archive.read('bomb.bin'), 'ENTRY_TOO_LARGE');
    expect(error.message).toContain(`maxEntrySize limit of ${1024 * 1024}`);
    expect(inflateSpy).not.toHaveBeenCalled();
    expect(archive.bytesInflated).toBe(0);
    expect(PK3Archive.open(bomb).read('bomb.bin')).toHaveLength(10 * 1024 * 1024);
  });

  it('refuses a declared size no deflate stream of that length can reach, before inflating', () => {
    const bytes = zipSync({ 'a.bin': strToU8(DEFLATED_TEXT) });
    const { central, local } = layout(bytes).entries[0];
    setU32(bytes, central + 24, 100 * 1024 * 1024);
    setU32(bytes, local + 22, 100 * 1024 * 1024);
    expectCode(() => PK3Archive.open(bytes).read('a.bin'), 'SIZE_MISMATCH');
    expect(inflateSpy).not.toHaveBeenCalled();
  });
});

describe('PK3Error', () => {
  it('is an Error with a stable code, offset and entry', () => {
    const error = expectCode(() => PK3Archive.open(new Uint8Array(4)), 'NOT_ZIP');
    expect(error).toBeInstanceOf(Error);
    expect(error.name).toBe('PK3Error');
    expect(error.offset).toBe(-1);
    expect(error.entry).toBeUndefined();
  });
});

describe('OpenArena pak2-players.pk3', () => {
  it('opens without inflating and reads every .md3', () => {
    const bytes = readOpenArenaPk3();
    const archive = PK3Archive.open(bytes);
    expect(archive.bytesInflated).toBe(0);
    expect(inflateSpy).not.toHaveBeenCalled();
    const models = archive.list('.md3');
    expect(models).toHaveLength(60);
    const configs = archive.list('.cfg').filter((e) => e.path.endsWith('/animation.cfg'));
    expect(configs).toHaveLength(12);
    for (const entry of models) {
      const data = archive.read(entry);
      expect(data.length, entry.name).toBe(entry.size);
      expect(String.fromCharCode(...data.subarray(0, 4)), entry.name).toBe('IDP3');
    }
    expect(archive.readText(configs[0])).toMatch(/LEGS_|\d+\s+\d+\s+\d+\s+\d+/);
  });
});
