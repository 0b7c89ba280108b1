/**
 * loadPlayer over an archive read by ranges (a pk3 URL): what it reads is fetched ahead in two
 * rounds, the parts with their skins and animation.cfg, then every part's images, instead of a
 * request per file after the one it depends on.
 */
import { describe, expect, it } from 'vitest';
import { ContentBudget } from '../../src/formats/budget.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { type RangeReader, VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { loadPlayer } from '../../src/three/player.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

type Span = { start: number; end: number };

/** The pack mounted as a URL would be (its directory only), with a reader that records. */
function ranged(bytes: Uint8Array, vfs = new VirtualFS()) {
  const archive = PK3Archive.openTail(
    bytes.subarray(
      PK3Archive.directoryStart(bytes.subarray(bytes.length - (128 << 10)), bytes.length),
    ),
    bytes.length,
  );
  const rounds: Span[][] = [];
  const reads: Span[] = [];
  const reader: RangeReader = Object.assign(
    async (start: number, end: number) => {
      reads.push({ start, end });
      return bytes.subarray(start, end);
    },
    {
      ahead: async (spans: readonly Span[]) => {
        rounds.push([...spans]);
      },
    },
  );
  vfs.addPartialPK3(archive, reader, 'pak2-players.pk3');
  return { vfs, archive, rounds, reads };
}

describe('loadPlayer from an archive read by ranges', () => {
  it('fetches ahead what it reads: its parts, skins and animation.cfg, then their images', async () => {
    const { vfs, archive, rounds, reads } = ranged(readOpenArenaPk3());
    const content = new ContentCache(vfs);
    // The shader scripts are read once for the content, before any player.
    await content.shaders();
    reads.length = 0;
    const player = await loadPlayer(content, 'sergei');
    expect(rounds).toHaveLength(2);
    const named = (round: Span[]) =>
      archive.entries
        .filter((e) => round.some((s) => s.start === archive.span(e).start))
        .map((e) => e.name.replace('models/players/sergei/', ''))
        .sort();
    expect(named(rounds[0])).toEqual([
      'animation.cfg',
      'head.md3',
      'head_default.skin',
      'lower.md3',
      'lower_default.skin',
      'upper.md3',
      'upper_default.skin',
    ]);
    expect(named(rounds[1]).length).toBeGreaterThan(0);
    expect(named(rounds[1]).every((n) => /\.(tga|jpg)$/.test(n))).toBe(true);
    // Everything read was asked for ahead.
    const ahead = rounds.flat();
    for (const r of reads) {
      expect(
        ahead.some((s) => s.start === r.start && s.end === r.end),
        `${r.start}`,
      ).toBe(true);
    }
    // And read once each (an image two parts share is asked for by both).
    expect(reads.length).toBe(new Set(ahead.map((s) => s.start)).size);
    player.dispose();
  });

  it('leaves out what nothing has, and an entry over the file limit, to the read', async () => {
    const { vfs, archive, rounds } = ranged(readOpenArenaPk3());
    await vfs.prefetch(['models/players/sergei/lower.md3', 'no/such/file.tga']);
    expect(rounds).toEqual([[archive.span('models/players/sergei/lower.md3')]]);
    // lower.md3 is 957 KiB: over a 100 KiB file limit, it is the read's to refuse.
    const small = ranged(
      readOpenArenaPk3(),
      new VirtualFS({ budget: new ContentBudget({ file: 100 << 10 }) }),
    );
    await small.vfs.prefetch([
      'models/players/sergei/lower.md3',
      'models/players/sergei/lower_default.skin',
    ]);
    expect(small.rounds).toEqual([
      [small.archive.span('models/players/sergei/lower_default.skin')],
    ]);
    await expect(small.vfs.read('models/players/sergei/lower.md3')).rejects.toThrow(/limit/);
  });
});
