/**
 * The stored archive the page is served for a stack that is not one pack (a game folder, --pak
 * over a pack): laid out from what the packs declare, each entry inflated from its own pack only
 * when a range asks for its bytes.
 */
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { zipSync } from 'fflate';
import { afterAll, describe, expect, it } from 'vitest';
import { mountFilePK3, readFileRange } from '../../src/cli/file-pk3.js';
import { servedArchive } from '../../src/cli/served-archive.js';
import { PK3Archive, PK3Error } from '../../src/formats/pk3.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';

const dir = mkdtempSync(join(tmpdir(), 'md3-toon-served-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

/** Bytes that deflate well and differ per file. */
function filler(seed: number, size: number): Uint8Array {
  const out = new Uint8Array(size);
  for (let i = 0; i < size; i++) out[i] = (i * seed + (i >> 7)) & 0xff;
  return out;
}

async function stack() {
  const vfs = new VirtualFS();
  vfs.addPK3(
    zipSync(
      {
        'models/a/a.md3': filler(3, 100_000),
        'models/a/b.tga': filler(5, 40_000),
        'scripts/x.shader': new TextEncoder().encode('x { }'),
      },
      { level: 6 },
    ),
    'pak0.pk3',
  );
  // A loose file over the pack, and one whose name is not latin1.
  await vfs.addFiles([
    { path: 'models/a/b.tga', bytes: filler(7, 30_000) },
    { path: 'models/a/ü✓.skin', bytes: new TextEncoder().encode('a,b.tga') },
  ]);
  return vfs;
}

describe('servedArchive', () => {
  it('serves what the stack resolves, as a stored archive any zip reader opens', async () => {
    const vfs = await stack();
    const paths = vfs.list().sort();
    const served = await servedArchive(vfs, paths);
    const whole = await served.read(0, served.size);
    const archive = PK3Archive.open(whole);
    expect(archive.entries.map((e) => e.path).sort()).toEqual(paths);
    for (const path of paths) {
      expect(archive.get(path)?.method).toBe(0);
      expect(archive.read(path)).toEqual(await vfs.read(path));
    }
  });

  it('reads an entry from its pack only when a range holds its bytes; any range is the slice', async () => {
    const vfs = await stack();
    const paths = vfs.list().sort();
    const served = await servedArchive(vfs, paths);
    // Laid out from the declared sizes and CRCs: nothing inflated yet.
    expect(vfs.stats.inflated).toBe(0);
    // The central directory, as the page reads it first: still nothing.
    const end = await served.read(served.size - 22, served.size);
    const from = PK3Archive.directoryStart(end, served.size);
    const tail = await served.read(from, served.size);
    expect(vfs.stats.inflated).toBe(0);
    const archive = PK3Archive.openTail(tail, served.size);
    const span = archive.span('models/a/a.md3');
    const bytes = await served.read(span.start, span.end);
    expect(vfs.stats.inflated).toBe(1);
    expect(await archive.readAsync('models/a/a.md3', bytes)).toEqual(
      await vfs.read('models/a/a.md3'),
    );
    const whole = await served.read(0, served.size);
    for (const [s, e] of [
      [0, 10],
      [25, 31_000],
      [span.start + 5, span.end + 500],
      [served.size - 23, served.size],
    ]) {
      expect(await served.read(s, e)).toEqual(whole.slice(s, e));
    }
  });
});

describe('mountFilePK3', () => {
  it('mounts a large pack by its directory: the same files as the pack read whole', async () => {
    const ranged = new VirtualFS();
    const body = await mountFilePK3(ranged, OPENARENA_PK3);
    const whole = new VirtualFS();
    const pack = readOpenArenaPk3();
    whole.addPK3(pack, OPENARENA_PK3);
    expect(body.size).toBe(pack.length);
    expect(ranged.list()).toEqual(whole.list());
    const path = 'models/players/sergei/upper.md3';
    // Compared as Buffers: a megabyte element by element takes the matcher seconds.
    const same = Buffer.from(await ranged.read(path)).equals(Buffer.from(await whole.read(path)));
    expect(same).toBe(true);
    expect(await body.read(1000, 2000)).toEqual(pack.slice(1000, 2000));
    expect(ranged.sourceOf(path)).toBe(OPENARENA_PK3);
  });

  it('reads a small pack whole; refuses a file that is no archive, and a folder', async () => {
    const small = join(dir, 'small.pk3');
    writeFileSync(small, zipSync({ 'a.txt': new TextEncoder().encode('a') }));
    const vfs = new VirtualFS();
    await mountFilePK3(vfs, small);
    expect(await vfs.readText('a.txt')).toBe('a');
    const junk = join(dir, 'junk.pk3');
    writeFileSync(junk, filler(9, 3 << 20));
    await expect(mountFilePK3(new VirtualFS(), junk)).rejects.toBeInstanceOf(PK3Error);
    const folder = join(dir, 'folder.pk3');
    mkdirSync(folder);
    await expect(mountFilePK3(new VirtualFS(), folder)).rejects.toThrow(/is a directory/);
  });

  it('says a file that ends before a range did: it changed while read', async () => {
    const file = join(dir, 'short.bin');
    writeFileSync(file, filler(2, 100));
    await expect(readFileRange(file, 50, 150)).rejects.toThrow(/ends at byte 100, before 150/);
  });
});
