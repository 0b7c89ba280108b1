/**
 * A `.pk3` URL read by HTTP ranges where the server allows them: its head and size, then its tail
 * (the central directory), then each entry's bytes only when read, so a player in a 77 MB pack
 * costs its own files. What a pick will read (its models, skin, animation.cfg, the shader scripts,
 * then the images they name) is fetched ahead in few requests, neighbouring entries in one range.
 */
import type { ContentBudget } from '../formats/budget.js';
import { PK3Archive } from '../formats/pk3.js';
import type { RangeReader, VirtualFS } from '../formats/vfs.js';
import { contentLength, type FetchOptions, fetchRange, RemoteError } from './http.js';

/** Smaller archives are read whole: a range request and its round trips would save little. */
export const RANGED_MIN_SIZE = 1 << 20;
/** The first range asked for: a server that ignores ranges answers it with the whole file. */
const HEAD = 64 << 10;
/** The first tail read: the EOCD record with a maximal comment, and most central directories. */
const TAIL = 128 << 10;
/** Entries this close together are fetched in one range: the gap costs less than a request. */
const MERGE_GAP = 32 << 10;

/** Bytes fetched ahead kept at most: a batch of hundreds of players reads each once. */
const KEPT_BYTES = 64 << 20;

/** Byte ranges already fetched, read from before asking the server again (the oldest go first). */
class Blocks {
  readonly #blocks: { start: number; bytes: Uint8Array }[] = [];
  #bytes = 0;

  add(start: number, bytes: Uint8Array): void {
    this.#blocks.push({ start, bytes });
    this.#bytes += bytes.length;
    while (this.#bytes > KEPT_BYTES && this.#blocks.length > 1) {
      this.#bytes -= this.#blocks.shift()!.bytes.length;
    }
  }

  get(start: number, end: number): Uint8Array | undefined {
    for (const b of this.#blocks) {
      if (b.start <= start && end <= b.start + b.bytes.length) {
        return b.bytes.subarray(start - b.start, end - b.start);
      }
    }
    return undefined;
  }
}

/** An archive mounted by ranges: {@link prefetch} what a pick will read before reading it. */
export class RangedPK3 {
  readonly url: string;
  readonly archive: PK3Archive;
  readonly #get: (start: number, end: number, budget?: ContentBudget) => Promise<Uint8Array>;
  readonly #blocks = new Blocks();

  constructor(
    url: string,
    archive: PK3Archive,
    get: (start: number, end: number, budget?: ContentBudget) => Promise<Uint8Array>,
  ) {
    this.url = url;
    this.archive = archive;
    this.#get = get;
  }

  /** Keeps bytes fetched already (from `start` of the archive) for reads that fall in them. */
  keep(start: number, bytes: Uint8Array): void {
    this.#blocks.add(start, bytes);
  }

  /**
   * Reads `[start, end)`: from what was fetched ahead, else by a request of its own (counted
   * against `budget`'s download, the reading load's); its `ahead` is {@link fetchSpans}.
   */
  readonly readRange: RangeReader = Object.assign(
    async (start: number, end: number, budget?: ContentBudget) =>
      this.#blocks.get(start, end) ?? (await this.#get(start, end, budget)),
    {
      ahead: (spans: readonly { start: number; end: number }[], budget?: ContentBudget) =>
        this.fetchSpans(spans, budget),
    },
  );

  /**
   * Fetches the entries at `paths` (those the archive has) in as few ranges as neighbouring
   * entries allow; later reads of them cost no request.
   */
  prefetch(paths: readonly string[]): Promise<void> {
    return this.fetchSpans(
      paths.flatMap((p) => {
        const entry = this.archive.get(p);
        return entry === undefined ? [] : [this.archive.span(entry)];
      }),
    );
  }

  /**
   * Fetches the byte ranges `spans` not fetched yet, neighbours (within 32 KiB) in one range,
   * counted against `budget` (the load's that will read them; default the content's).
   */
  async fetchSpans(
    spans: readonly { start: number; end: number }[],
    budget?: ContentBudget,
  ): Promise<void> {
    const wanted = spans
      .filter((span) => this.#blocks.get(span.start, span.end) === undefined)
      .sort((a, b) => a.start - b.start);
    const runs: { start: number; end: number }[] = [];
    for (const span of wanted) {
      const last = runs.at(-1);
      if (last && span.start - last.end <= MERGE_GAP) last.end = Math.max(last.end, span.end);
      else runs.push({ ...span });
    }
    await Promise.all(
      runs.map(async (run) =>
        this.#blocks.add(run.start, await this.#get(run.start, run.end, budget)),
      ),
    );
  }
}

/** What {@link mountRemotePK3} is given. */
export interface RangedOptions extends Omit<FetchOptions, 'onBytes'> {
  /** `false`: read the archive whole, as a server without ranges is read. */
  ranges?: boolean;
  /** Progress for one request, by a key of its own (a URL and its range). */
  track?: (key: string) => (done: number, total: number) => void;
}

/**
 * Mounts the archive at `url` in `vfs` as `label`, by ranges where the server answers them: a
 * first range request for its head, which a server without ranges answers with the whole file
 * (read as such, nothing lost) and one with ranges with the file's size (Content-Range, or else
 * a HEAD request); a small archive is then read whole, a large one by its tail and, later, the
 * spans of the entries read. `whole` reads the file by a plain GET, where neither answer serves.
 * Returns the ranged reader, or undefined when the archive was read whole.
 *
 * @throws RemoteError for a request that fails; PK3Error for an archive that does not open
 */
export async function mountRemotePK3(
  vfs: VirtualFS,
  url: string,
  label: string,
  options: RangedOptions,
  whole: () => Promise<Uint8Array>,
): Promise<RangedPK3 | undefined> {
  if (options.ranges === false) {
    vfs.addPK3(await whole(), label);
    return undefined;
  }
  const range = (s: number, e: number, budget = options.budget) =>
    fetchRange(url, s, e, {
      ...options,
      ...(budget ? { budget } : {}),
      ...(options.track ? { onBytes: options.track(`${url}#${s}-${e}`) } : {}),
    });
  let head: Awaited<ReturnType<typeof range>>;
  try {
    head = await range(0, HEAD);
  } catch (error) {
    // 416: an empty file, which has no first byte to give.
    if (!(error instanceof RemoteError && error.status === 416)) throw error;
    vfs.addPK3(await whole(), label);
    return undefined;
  }
  if (!head.partial) {
    vfs.addPK3(head.bytes, label);
    return undefined;
  }
  const size = head.total ?? (await contentLength(url, options));
  if (size === undefined) {
    vfs.addPK3(await whole(), label);
    return undefined;
  }
  if (size <= head.bytes.length) {
    vfs.addPK3(head.bytes, label);
    return undefined;
  }
  if (size < RANGED_MIN_SIZE) {
    const rest = await range(head.bytes.length, size);
    const bytes = new Uint8Array(size);
    bytes.set(head.bytes, 0);
    bytes.set(
      rest.partial ? rest.bytes : rest.bytes.subarray(head.bytes.length),
      head.bytes.length,
    );
    vfs.addPK3(bytes, label);
    return undefined;
  }
  const from = Math.max(head.bytes.length, size - TAIL);
  const last = await range(from, size);
  let tail = last.partial ? last.bytes : last.bytes.subarray(from);
  const start = PK3Archive.directoryStart(tail, size);
  if (start < from) {
    const rest = await range(start, from);
    const joined = new Uint8Array(size - start);
    joined.set(rest.partial ? rest.bytes : rest.bytes.subarray(start, from), 0);
    joined.set(tail, from - start);
    tail = joined;
  }
  // No lifetime total: the VFS's budget bounds what each load inflates (VirtualFS.addPK3).
  const archive = PK3Archive.openTail(tail, size, { maxTotalInflated: Number.POSITIVE_INFINITY });
  const ranged = new RangedPK3(url, archive, async (s, e, budget) => {
    const got = await range(s, e, budget);
    return got.partial ? got.bytes : got.bytes.subarray(s, e);
  });
  ranged.keep(0, head.bytes);
  vfs.addPartialPK3(archive, ranged.readRange, label);
  return ranged;
}
