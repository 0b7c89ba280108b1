import { strToU8, zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { openPK3, PK3Error } from '../../src/formats/pk3.js';
import {
  comparePaths,
  findImage,
  VFSError,
  type VFSFile,
  VirtualFS,
} from '../../src/formats/vfs.js';

/** A pk3 whose files hold their own label, so a read shows which source won. */
function pk3(files: Record<string, string>): Uint8Array {
  return zipSync(Object.fromEntries(Object.entries(files).map(([k, v]) => [k, strToU8(v)])));
}

const file = (path: string, text: string): VFSFile => ({ path, bytes: strToU8(text) });

async function text(vfs: VirtualFS, path: string): Promise<string> {
  return vfs.readText(path);
}

async function rejection(promise: Promise<unknown>): Promise<unknown> {
  try {
    await promise;
  } catch (e) {
    return e;
  }
  throw new Error('expected a rejection');
}

describe('VirtualFS lookup', () => {
  it('is case-insensitive, with "\\" equal to "/" and one leading slash ignored', async () => {
    const vfs = new VirtualFS();
    vfs.addPK3(pk3({ 'Models/Players/Sarge/Lower.MD3': 'a' }), 'pak0.pk3');
    for (const p of [
      'models/players/sarge/lower.md3',
      'MODELS\\PLAYERS\\SARGE\\LOWER.md3',
      '/models/players/sarge/lower.md3',
    ]) {
      expect(vfs.has(p), p).toBe(true);
      expect(await text(vfs, p)).toBe('a');
    }
    expect(vfs.has('models/players/sarge')).toBe(false);
    expect(vfs.list()).toEqual(['models/players/sarge/lower.md3']);
  });

  it('lets later sources override earlier ones, and says which source a path comes from', async () => {
    const vfs = new VirtualFS();
    vfs.addPK3(pk3({ 'a.txt': 'pak0', 'b.txt': 'pak0', 'c.txt': 'pak0' }), 'pak0.pk3');
    vfs.addPK3(pk3({ 'A.TXT': 'pak1', 'b.txt': 'pak1' }), 'pak1.pk3');
    await vfs.addFiles([file('b.txt', 'loose')], 'dropped');
    expect(await text(vfs, 'a.txt')).toBe('pak1');
    expect(await text(vfs, 'b.txt')).toBe('loose');
    expect(await text(vfs, 'c.txt')).toBe('pak0');
    expect(['a.txt', 'b.txt', 'c.txt', 'd.txt'].map((p) => vfs.sourceOf(p))).toEqual([
      'pak1.pk3',
      'dropped',
      'pak0.pk3',
      undefined,
    ]);
  });

  it('mounts a batch as a game directory: pk3s and pk3dirs in engine name order, loose files on top', async () => {
    const vfs = new VirtualFS();
    const result = await vfs.addFiles([
      file('loose.txt', 'loose'),
      { path: 'pak2.pk3', bytes: pk3({ 'x.txt': 'pak2', 'y.txt': 'pak2', 'loose.txt': 'pak2' }) },
      { path: 'pak10.pk3', bytes: pk3({ 'x.txt': 'pak10', 'y.txt': 'pak10', 'z.txt': 'pak10' }) },
      { path: 'paka.pk3', bytes: pk3({ 'u.txt': 'paka' }) },
      { path: 'pak_a.pk3', bytes: pk3({ 'u.txt': 'pak_a' }) },
      file('Zz.pk3dir/Y.txt', 'zz.pk3dir'),
      file('a.pk3dir/z.txt', 'a.pk3dir'),
      file('a.pk3dir/w.txt', 'a.pk3dir'),
    ]);
    // FS_PathCmp folds to upper case, so "PAKA" < "PAK_A" ("A" 0x41 < "_" 0x5f), and "pak10" <
    // "pak2"; "a.pk3dir" mounts first, "zz.pk3dir" last.
    expect(result.archives).toEqual(['pak10.pk3', 'pak2.pk3', 'paka.pk3', 'pak_a.pk3']);
    expect(result.folders).toEqual(['a.pk3dir', 'zz.pk3dir']);
    expect(result.files).toBe(4);
    expect(await text(vfs, 'w.txt')).toBe('a.pk3dir');
    expect(await text(vfs, 'x.txt')).toBe('pak2');
    expect(await text(vfs, 'z.txt')).toBe('pak10');
    expect(await text(vfs, 'u.txt')).toBe('pak_a');
    expect(await text(vfs, 'loose.txt')).toBe('loose');
    expect(await text(vfs, 'y.txt')).toBe('zz.pk3dir');
    expect(vfs.sourceOf('y.txt')).toBe('zz.pk3dir');
    expect(vfs.sourceOf('x.txt')).toBe('pak2.pk3');
    expect(vfs.has('zz.pk3dir/y.txt')).toBe(false);
    expect(vfs.has('pak2.pk3')).toBe(false);
  });

  it('remaps files under a .pk3dir folder, at any depth, to the root', async () => {
    const vfs = new VirtualFS();
    await vfs.addFiles([
      file('baseoa\\z_mine.pk3dir\\models\\a.md3', 'a'),
      file('x.pk3dir/models/x.pk3dir/b.md3', 'b'),
      file('x.pk3dir', 'not a folder'),
      file('models/', ''),
    ]);
    expect(vfs.list()).toEqual(['models/a.md3', 'models/x.pk3dir/b.md3', 'x.pk3dir']);
    expect(vfs.sourceOf('models/a.md3')).toBe('baseoa/z_mine.pk3dir');
  });

  it('lists by normalised prefix, sorted', async () => {
    const vfs = new VirtualFS();
    await vfs.addFiles([file('Models/B.md3', ''), file('models/a.md3', ''), file('sound/x', '')]);
    expect(vfs.list('MODELS\\')).toEqual(['models/a.md3', 'models/b.md3']);
    expect(vfs.list('models/c')).toEqual([]);
  });
});

describe('VirtualFS laziness', () => {
  it('inflates nothing until read, and only what is read', async () => {
    const vfs = new VirtualFS();
    vfs.addPK3(pk3({ 'a.txt': 'x'.repeat(1000), 'b.txt': 'y', 'c.txt': 'z' }), 'p.pk3');
    vfs.addPK3(pk3({ 'd.txt': 'w' }), 'q.pk3');
    expect(vfs.has('a.txt') && vfs.list().length === 4 && vfs.sourceOf('d.txt')).toBe('q.pk3');
    expect(vfs.stats).toEqual({ inflated: 0, bytesInflated: 0 });
    await vfs.read('a.txt');
    expect(vfs.stats).toEqual({ inflated: 1, bytesInflated: 1000 });
    await vfs.read('a.txt');
    await vfs.read('d.txt');
    expect(vfs.stats).toEqual({ inflated: 3, bytesInflated: 2001 });
  });

  it('calls a loose file reader only on read, each time, sync or async', async () => {
    let calls = 0;
    const vfs = new VirtualFS();
    await vfs.addFiles([
      {
        path: 'a.txt',
        read: async () => {
          calls++;
          return strToU8('async');
        },
      },
      { path: 'b.txt', read: () => strToU8('sync') },
    ]);
    expect(calls).toBe(0);
    expect(vfs.has('a.txt')).toBe(true);
    expect(await text(vfs, 'a.txt')).toBe('async');
    expect(await text(vfs, 'b.txt')).toBe('sync');
    await vfs.read('a.txt');
    expect(calls).toBe(2);
    expect(vfs.stats.inflated).toBe(0);
  });

  it('keeps call order for archives read lazily', async () => {
    const vfs = new VirtualFS();
    let release: (bytes: Uint8Array) => void = () => {};
    const later = new Promise<Uint8Array>((resolve) => {
      release = resolve;
    });
    const added = vfs.addFiles([{ path: 'slow.pk3', read: () => later }], 'first');
    vfs.addPK3(pk3({ 'x.txt': 'second', 'y.txt': 'second' }), 'second.pk3');
    expect(vfs.has('z.txt')).toBe(false);
    release(pk3({ 'x.txt': 'first', 'z.txt': 'first' }));
    expect((await added).archives).toEqual(['slow.pk3']);
    expect(await text(vfs, 'x.txt')).toBe('second');
    expect(await text(vfs, 'z.txt')).toBe('first');
    expect(vfs.sourceOf('z.txt')).toBe('slow.pk3');
  });
});

describe('VirtualFS errors', () => {
  it('skips and reports an archive that will not open', async () => {
    const vfs = new VirtualFS();
    const result = await vfs.addFiles([
      { path: 'bad.pk3', bytes: strToU8('not a zip') },
      { path: 'unreadable.pk3', read: () => Promise.reject(new Error('gone')) },
      file('ok.txt', 'ok'),
    ]);
    expect(result.archives).toEqual([]);
    expect(result.problems.map((p) => p.source)).toEqual(['bad.pk3', 'unreadable.pk3']);
    expect(result.problems[0].error).toBeInstanceOf(PK3Error);
    expect((result.problems[1].error as VFSError).code).toBe('READ_FAILED');
    expect(vfs.problems).toHaveLength(2);
    expect(await text(vfs, 'ok.txt')).toBe('ok');
    expect(() => vfs.addPK3(strToU8('not a zip'))).toThrow(PK3Error);
  });

  it('throws VFSError for a missing path or an unreadable loose file', async () => {
    const vfs = new VirtualFS();
    await vfs.addFiles([
      { path: 'empty.txt' },
      { path: 'throws.txt', read: () => Promise.reject(new Error('denied')) },
      { path: 'wrong.txt', read: () => new ArrayBuffer(1) as unknown as Uint8Array },
    ]);
    const code = async (p: string) => ((await rejection(vfs.read(p))) as VFSError).code;
    expect(await code('missing.txt')).toBe('NOT_FOUND');
    expect(await code('empty.txt')).toBe('NO_CONTENT');
    expect(await code('throws.txt')).toBe('READ_FAILED');
    expect(await code('wrong.txt')).toBe('READ_FAILED');
    const e = (await rejection(vfs.read('Missing.TXT'))) as VFSError;
    expect(e).toBeInstanceOf(VFSError);
    expect(e.path).toBe('Missing.TXT');
    expect(e.message).toBe('vfs: "Missing.TXT": not found in any source');
  });

  it('passes an archive fault through as PK3Error', async () => {
    const bytes = zipSync({ 'a.txt': [strToU8('hello'), { level: 0 }] });
    bytes[bytes.indexOf(0x68, 30)] ^= 1; // stored: flip a bit of the "h"
    const vfs = new VirtualFS();
    vfs.addPK3(bytes);
    const e = (await rejection(vfs.read('a.txt'))) as PK3Error;
    expect(e).toBeInstanceOf(PK3Error);
    expect(e.code).toBe('CRC_MISMATCH');
  });
});

describe('readText', () => {
  it('decodes latin1, byte for byte', async () => {
    const vfs = new VirtualFS();
    await vfs.addFiles([{ path: 'a.skin', bytes: new Uint8Array([0x61, 0xe9, 0x00, 0xff]) }]);
    expect(await vfs.readText('a.skin')).toBe('a\u00e9\u0000\u00ff');
  });
});

describe('findImage', () => {
  it('tries the name as given, then tga, jpg, jpeg, png, in the engine order', async () => {
    const vfs = new VirtualFS();
    await vfs.addFiles(
      ['m/band.jpg', 'm/band.png', 'm/eyes.tga', 'm/eyes.jpg', 'm/only.pcx', 'm/x.v2.jpeg'].map(
        (p) => file(p, ''),
      ),
    );
    expect(findImage(vfs, 'M\\Band')).toBe('m/band.jpg');
    expect(findImage(vfs, 'm/band.tga')).toBe('m/band.jpg');
    expect(findImage(vfs, 'm/band.png')).toBe('m/band.png');
    expect(findImage(vfs, 'm/eyes')).toBe('m/eyes.tga');
    expect(findImage(vfs, 'm/eyes.jpg')).toBe('m/eyes.jpg');
    expect(findImage(vfs, 'm/x.v2')).toBe('m/x.v2.jpeg');
    expect(findImage(vfs, 'm/only')).toBeUndefined();
    expect(findImage(vfs, '')).toBeUndefined();
    expect(findImage(vfs, 'm/../m/eyes')).toBeUndefined();
  });

  it('works on a PK3Archive too', () => {
    expect(findImage(openPK3(pk3({ 'A/B.TGA': '' })), 'a\\b.jpg')).toBe('a/b.tga');
  });
});

describe('comparePaths', () => {
  it('is FS_PathCmp: case folded to upper, "\\" and ":" equal to "/"', () => {
    const sorted = ['pak_a.pk3', 'PAK2.pk3', 'pak10.pk3', 'paka.pk3', 'pak.pk3'].sort(comparePaths);
    expect(sorted).toEqual(['pak.pk3', 'pak10.pk3', 'PAK2.pk3', 'paka.pk3', 'pak_a.pk3']);
    expect(comparePaths('a\\b', 'A/B')).toBe(0);
    expect(comparePaths('a:b', 'a/b')).toBe(0);
  });
});
