/**
 * One case-insensitive file lookup over the content a user gave: loose files, pk3 archives and
 * .pk3dir folders, layered as the engine's search path layers a game directory
 * (FS_AddGameDirectory in code/qcommon/files.c).
 */

import { ContentBudget } from './budget.js';
import {
  MD3ToonError,
  type MD3ToonErrorCategory,
  type MD3ToonErrorOptions,
  messageOf,
} from './error.js';
import { SUPPORTED_IMAGE_EXTENSIONS } from './image.js';
import {
  normalizePK3Path,
  openPK3,
  type PK3Archive,
  type PK3Entry,
  PK3Error,
  type PK3Options,
} from './pk3.js';
import { imageCandidates, isLoadableQ3Path, normalizeQ3Path } from './shader-path.js';
import { decodeLatin1 } from './zip.js';

/** A loose file: its path from the game folder (baseq3, baseoa) and its bytes or a reader. */
export interface VFSFile {
  /** Any case, "\" or "/"; `x.pk3dir/models/a.md3` is mounted as `models/a.md3`. */
  readonly path: string;
  /** The contents, when already in memory. */
  readonly bytes?: Uint8Array;
  /** Reads the contents on demand (a browser File's `arrayBuffer`, say); called on each read. */
  readonly read?: () => Promise<Uint8Array> | Uint8Array;
}

/** Stable codes of {@link VFSError}: match on these, not on messages. */
export type VFSErrorCode =
  /** No source has that path. */
  | 'NOT_FOUND'
  /** A loose file was given with neither `bytes` nor `read`. */
  | 'NO_CONTENT'
  /** A loose file's `read` threw, rejected or gave something other than a Uint8Array. */
  | 'READ_FAILED';

/** What a {@link VFSError} is made with: always the path asked for. */
export interface VFSErrorOptions extends MD3ToonErrorOptions {
  readonly file: string;
}

/**
 * The error {@link VirtualFS} throws for a path it cannot produce. Faults inside an archive
 * (a bad CRC, a corrupt deflate stream) stay {@link PK3Error}s.
 *
 * @example
 * try { await vfs.read('models/players/sarge/lower.md3') }
 * catch (e) { if (e instanceof VFSError && e.code === 'NOT_FOUND') … }
 */
export class VFSError extends MD3ToonError<VFSErrorCode> {
  /** Each code's category. */
  static readonly categories: Readonly<Record<VFSErrorCode, MD3ToonErrorCategory>> = Object.freeze({
    NOT_FOUND: 'not-found',
    NO_CONTENT: 'input',
    READ_FAILED: 'io',
  });

  override readonly name = 'VFSError';
  /** The path as the caller asked for it. */
  declare readonly file: string;

  /** `options.file` is the path as the caller asked for it. */
  constructor(code: VFSErrorCode, message: string, options: VFSErrorOptions) {
    super(code, VFSError.categories[code], `vfs: "${options.file}": ${message}`, message, options);
  }

  /** The path as the caller asked for it: the same as `file`. */
  get path(): string {
    return this.file;
  }
}

/** Something {@link VirtualFS.addFiles} skipped: an archive that would not open. */
export interface VFSProblem {
  /** The archive's path as given. */
  readonly source: string;
  /** A {@link PK3Error}, or a {@link VFSError} when its bytes could not be read. */
  readonly error: PK3Error | VFSError;
}

/** What one {@link VirtualFS.addFiles} call mounted. */
export interface VFSAddResult {
  /** Loose files, .pk3dir folders' files included. */
  readonly files: number;
  /** Archives opened, in mount order (later wins). */
  readonly archives: readonly string[];
  /** .pk3dir folders, in mount order. */
  readonly folders: readonly string[];
  /** Archives that failed to open and were skipped. */
  readonly problems: readonly VFSProblem[];
}

/** Counters that show what reading has cost so far. */
export interface VFSStats {
  /** Archive entries extracted (inflated, or copied when stored). */
  readonly inflated: number;
  /** Bytes those extractions produced. */
  readonly bytesInflated: number;
}

/** Options of {@link VirtualFS}. */
export interface VFSOptions {
  /**
   * What the content may cost (default: a new {@link ContentBudget} with the defaults): each
   * archive entry read is counted against its `inflated` total before it is inflated (a load's
   * total, read through {@link VirtualFS.forLoad}).
   */
  readonly budget?: ContentBudget;
}

/** The part of a {@link VirtualFS} that lookups need: a PK3Archive fits it too. */
export interface FileLookup {
  has(path: string): boolean;
}

/**
 * Reads the bytes `[start, end)` of an archive that is not held whole (an HTTP range request,
 * say); may give more than asked only when it starts at `start`.
 */
export interface RangeReader {
  /** `budget`: the reading load's, which what is fetched counts against (its `download`). */
  (start: number, end: number, budget?: ContentBudget): Promise<Uint8Array>;
  /**
   * Fetches these byte ranges ahead, in as few requests as they lie in, for reads of them to
   * come ({@link VirtualFS.prefetch}); a failure is the reads' to report.
   */
  ahead?(spans: readonly { start: number; end: number }[], budget?: ContentBudget): Promise<void>;
}

type Item =
  | {
      readonly kind: 'entry';
      readonly archive: PK3Archive;
      readonly entry: PK3Entry;
      readonly readRange?: RangeReader | undefined;
    }
  | { readonly kind: 'file'; readonly file: VFSFile };

/** What a {@link VirtualFS} and its loads' views share: what is mounted, and the counters. */
interface VFSState {
  readonly batches: Batch[];
  readonly problems: VFSProblem[];
  index: Map<string, Resolved> | undefined;
  generation: number;
  inflated: number;
  bytesInflated: number;
}

/**
 * An archive's limits in a VirtualFS: no total over its lifetime unless one is asked for (the
 * content's budget bounds each load's inflating; a viewer may show every player of a 2 GB pack,
 * one after another).
 */
function archiveOptions(options: PK3Options | undefined): PK3Options {
  return { maxTotalInflated: Number.POSITIVE_INFINITY, ...options };
}

/** One layer of the search path: an archive, a .pk3dir folder, or a batch's loose files. */
interface Mount {
  readonly label: string;
  readonly items: ReadonlyMap<string, Item>;
}

/** One add call: its mounts in priority order, lowest first; slots fill as archives open. */
interface Batch {
  readonly mounts: (Mount | undefined)[];
}

interface Resolved {
  readonly mount: Mount;
  readonly item: Item;
}

const PK3DIR = '.pk3dir';

/**
 * A virtual file system over user-given content with the engine's lookup rules: paths compare
 * case-insensitively with "\" equal to "/" ({@link normalizeQ3Path}), and later sources override
 * earlier ones, as a pk3 later in the pak order overrides an earlier one.
 *
 * Each `addFiles` call is one game directory: its .pk3 files and .pk3dir folders mount in the
 * engine's name order (FS_PathCmp: case-insensitive, upper-case folded), and its other loose files
 * on top of them, as the engine searches a directory before its paks. Each call (and each
 * `addPK3`) overrides every earlier one, in call order even while archives are still being read.
 *
 * Lazy: opening an archive reads only its central directory; an entry is inflated only when
 * read, and {@link stats} counts every extraction. Nothing is cached: cache in the caller.
 *
 * @example
 * const vfs = new VirtualFS();
 * vfs.addPK3(pak0, 'pak0.pk3');
 * await vfs.addFiles([...input.files].map((f) => ({ path: f.webkitRelativePath || f.name,
 *   read: async () => new Uint8Array(await f.arrayBuffer()) })), 'dropped');
 * const skin = parseSkin(await vfs.readText('models/players/sarge/head_default.skin'));
 */
export class VirtualFS implements FileLookup {
  /** What this content may cost, shared with everything that reads it. */
  readonly budget: ContentBudget;
  /** The files: shared with the views of {@link forLoad}. */
  #s: VFSState = {
    batches: [],
    problems: [],
    index: undefined,
    generation: 0,
    inflated: 0,
    bytesInflated: 0,
  };

  constructor(options: VFSOptions = {}) {
    this.budget = options.budget ?? new ContentBudget();
  }

  /**
   * The same files (mounted now and later: one content), read under a budget of one load
   * ({@link ContentBudget.forLoad}): read a model or player through it, and what bounds its
   * inflating is what that load inflates, not all the content ever did.
   *
   * @example
   * const load = vfs.forLoad();
   * const lower = parseMD3(await load.read('models/players/sarge/lower.md3'));
   */
  forLoad(): VirtualFS {
    const view = new VirtualFS({ budget: this.budget.forLoad() });
    view.#s = this.#s;
    return view;
  }

  /** Counts the mounts: it changes whenever what the VFS holds may have changed. */
  get generation(): number {
    return this.#s.generation;
  }

  /**
   * Mounts one archive over everything added so far. Reads only its central directory.
   *
   * @param label - what {@link sourceOf} reports for its files
   * @throws {@link PK3Error} when the archive is malformed
   */
  addPK3(bytes: Uint8Array, label = 'archive.pk3', options?: PK3Options): void {
    const archive = openPK3(bytes, archiveOptions(options));
    this.#s.batches.push({ mounts: [archiveMount(archive, label)] });
    this.#s.index = undefined;
    this.#s.generation++;
  }

  /**
   * Mounts an archive opened from its tail ({@link PK3Archive.openTail}, by a reader that
   * fetches HTTP ranges) over everything added so far: each entry read fetches only its
   * {@link PK3Archive.span} with `readRange`, after the budget allows it.
   *
   * @param label - what {@link sourceOf} reports for its files
   */
  addPartialPK3(archive: PK3Archive, readRange: RangeReader, label = 'archive.pk3'): void {
    this.#s.batches.push({ mounts: [archiveMount(archive, label, readRange)] });
    this.#s.index = undefined;
    this.#s.generation++;
  }

  /**
   * Mounts a batch of loose files over everything added so far: files whose path ends in ".pk3"
   * are opened as archives (their central directory only) and files under a `*.pk3dir/` folder
   * are mounted at the root; see the class notes for the order. Files given with `bytes` are
   * visible at once; archives given only with `read` become visible when the promise settles.
   * An archive that fails to open is skipped and reported in the result and in
   * {@link problems}; the promise never rejects.
   *
   * @param label - what {@link sourceOf} reports for the batch's loose files
   * @param options - limits for the batch's archives
   */
  addFiles(files: Iterable<VFSFile>, label = 'files', options?: PK3Options): Promise<VFSAddResult> {
    const { loose, layers, count } = classify(files);
    const batch: Batch = { mounts: [] };
    this.#s.batches.push(batch);
    this.#s.index = undefined;
    this.#s.generation++;
    const problems: VFSProblem[] = [];
    const pending: Promise<void>[] = [];
    const mountArchive = (slot: number, file: VFSFile, bytes: Uint8Array): void => {
      try {
        batch.mounts[slot] = archiveMount(openPK3(bytes, archiveOptions(options)), file.path);
        this.#s.index = undefined;
        this.#s.generation++;
      } catch (error) {
        if (!(error instanceof PK3Error)) throw error;
        problems.push({ source: file.path, error });
      }
    };
    layers.forEach((layer, slot) => {
      if (layer.kind === 'folder') {
        batch.mounts[slot] = { label: layer.key, items: layer.items };
      } else if (layer.file.bytes !== undefined) {
        mountArchive(slot, layer.file, layer.file.bytes);
      } else {
        const { file } = layer;
        pending.push(
          readLoose(file, file.path).then(
            (bytes) => mountArchive(slot, file, bytes),
            (error: VFSError) => {
              problems.push({ source: file.path, error });
            },
          ),
        );
      }
    });
    batch.mounts[layers.length] = { label, items: loose };

    return Promise.all(pending).then(() => {
      for (const p of problems) this.#s.problems.push(p);
      return {
        files: count,
        archives: layers.flatMap((l, slot) =>
          l.kind === 'archive' && batch.mounts[slot] !== undefined ? [l.file.path] : [],
        ),
        folders: layers.flatMap((l) => (l.kind === 'folder' ? [l.key] : [])),
        problems,
      };
    });
  }

  /** Archives {@link addFiles} skipped so far, in the order they failed. */
  get problems(): readonly VFSProblem[] {
    return this.#s.problems;
  }

  /** A snapshot of the read counters. */
  get stats(): VFSStats {
    return { inflated: this.#s.inflated, bytesInflated: this.#s.bytesInflated };
  }

  /** Whether any source has `path` (a file, not a directory). */
  has(path: string): boolean {
    return this.#lookup().has(normalizeQ3Path(path));
  }

  /**
   * The contents of the file `path` resolves to: an archive entry is inflated now and counted in
   * {@link stats}; a loose file's bytes are returned as given (not copied) or read now.
   *
   * @throws {@link VFSError} `NOT_FOUND`, `NO_CONTENT` or `READ_FAILED`; {@link PK3Error} for an
   *   archive entry that fails its checks; {@link BudgetError} for a file over the budget's
   *   `file` limit, or an entry whose size would pass its `inflated` total (each read counts, a
   *   failed one too)
   */
  async read(path: string): Promise<Uint8Array> {
    const found = this.#lookup().get(normalizeQ3Path(path));
    if (found === undefined)
      throw new VFSError('NOT_FOUND', 'not found in any source', { file: path });
    const { item } = found;
    if (item.kind === 'file') {
      const given = item.file.bytes?.length;
      if (given !== undefined) this.budget.checkFile(given, path);
      const bytes = await readLoose(item.file, path);
      if (given === undefined) this.budget.checkFile(bytes.length, path);
      return bytes;
    }
    this.budget.checkFile(item.entry.size, path);
    // An entry that failed before fails again at no cost: not counted twice.
    if (item.archive.failure(item.entry) === undefined) {
      this.budget.charge('inflated', item.entry.size, path);
    }
    const { archive, entry, readRange } = item;
    let data: Uint8Array;
    if (readRange !== undefined && archive.partial && archive.failure(entry) === undefined) {
      const { start, end } = archive.span(entry);
      data = await archive.readAsync(entry, await readRange(start, end, this.budget));
    } else {
      data = await archive.readAsync(entry);
    }
    this.#s.inflated++;
    this.#s.bytesInflated += data.length;
    return data;
  }

  /**
   * Fetches the files at `paths` that archives read by ranges hold ahead of reading them, in as
   * few requests as neighbouring entries allow ({@link RangeReader.ahead}): a player's parts and
   * skins, then their images, cost a request or two instead of one each. Other sources, paths
   * nothing has, entries over the budget's file limit or failed before are left to {@link read}.
   * Never rejects.
   */
  async prefetch(paths: readonly string[]): Promise<void> {
    const spans = new Map<RangeReader, { start: number; end: number }[]>();
    const lookup = this.#lookup();
    for (const path of paths) {
      const item = lookup.get(normalizeQ3Path(path))?.item;
      if (item?.kind !== 'entry' || item.readRange?.ahead === undefined) continue;
      const { archive, entry, readRange } = item;
      if (!archive.partial || archive.failure(entry) !== undefined) continue;
      if (entry.size > this.budget.limits.file) continue;
      const list = spans.get(readRange) ?? [];
      list.push(archive.span(entry));
      spans.set(readRange, list);
    }
    await Promise.all(
      [...spans].map(([reader, list]) => reader.ahead?.(list, this.budget).catch(() => {})),
    );
  }

  /**
   * The size in bytes of the file `path` resolves to, when known before reading it: an archive
   * entry's declared size, a loose file's given bytes; undefined for a loose file read on demand
   * or a path nothing has.
   */
  size(path: string): number | undefined {
    const found = this.#lookup().get(normalizeQ3Path(path));
    if (found === undefined) return undefined;
    const { item } = found;
    return item.kind === 'entry' ? item.entry.size : item.file.bytes?.length;
  }

  /**
   * The declared size and CRC-32 of the archive entry `path` resolves to, from its archive's
   * central directory, nothing read (what a stored archive of it can list before serving its
   * bytes); undefined for a loose file, an entry that failed before, or a path nothing has.
   */
  declared(path: string): { size: number; crc32: number } | undefined {
    const found = this.#lookup().get(normalizeQ3Path(path));
    if (found?.item.kind !== 'entry') return undefined;
    const { archive, entry } = found.item;
    if (archive.failure(entry) !== undefined) return undefined;
    return { size: entry.size, crc32: entry.crc32 };
  }

  /**
   * {@link read}, decoded as latin1: one character per byte, never lossy, as the engine's text
   * parsers see bytes.
   */
  async readText(path: string): Promise<string> {
    return decodeLatin1(await this.read(path));
  }

  /**
   * Every path that resolves, normalised and sorted, optionally only those under `prefix`
   * (compared after normalising it: `list('Models\\Players')` lists `models/players/…`).
   */
  list(prefix = ''): string[] {
    const p = normalizeQ3Path(prefix);
    return [...this.#lookup().keys()].filter((k) => k.startsWith(p)).sort();
  }

  /**
   * Where `path` resolves: the label of its archive (as given to addPK3, or its path in
   * addFiles), of its .pk3dir folder, or of the addFiles batch; undefined when nothing has it.
   */
  sourceOf(path: string): string | undefined {
    return this.#lookup().get(normalizeQ3Path(path))?.mount.label;
  }

  #lookup(): Map<string, Resolved> {
    if (this.#s.index !== undefined) return this.#s.index;
    const index = new Map<string, Resolved>();
    for (const batch of this.#s.batches) {
      for (const mount of batch.mounts) {
        if (mount === undefined) continue;
        for (const [key, item] of mount.items) index.set(key, { mount, item });
      }
    }
    this.#s.index = index;
    return index;
  }
}

/**
 * The first image file the engine would load for a shader name with no .shader script, among
 * the formats this project shows (tga, jpg, jpeg, png, in that order after the name's own
 * extension; see {@link imageCandidates}); undefined when none exists, or for '' and names the
 * engine refuses to open.
 *
 * @example
 * findImage(vfs, 'models\\players\\sarge\\band') // 'models/players/sarge/band.tga'
 */
export function findImage(files: FileLookup, shaderName: string): string | undefined {
  if (!isLoadableQ3Path(shaderName)) return undefined;
  for (const candidate of imageCandidates(shaderName)) {
    const ext = candidate.slice(candidate.lastIndexOf('.') + 1);
    if (!(SUPPORTED_IMAGE_EXTENSIONS as readonly string[]).includes(ext)) continue;
    if (files.has(candidate)) return candidate;
  }
  return undefined;
}

/** A pk3 or .pk3dir of one addFiles batch, keyed by its normalised path for sorting. */
type Layer =
  | { readonly kind: 'archive'; readonly key: string; readonly file: VFSFile }
  | { readonly kind: 'folder'; readonly key: string; readonly items: Map<string, Item> };

/**
 * Splits a batch into loose files, .pk3dir folders (the first path segment ending in ".pk3dir",
 * with at least a file below it) and .pk3 archives, the last two in the engine's mount order.
 */
function classify(files: Iterable<VFSFile>): {
  loose: Map<string, Item>;
  layers: Layer[];
  count: number;
} {
  const loose = new Map<string, Item>();
  const folders = new Map<string, Map<string, Item>>();
  const layers: Layer[] = [];
  let count = 0;
  for (const file of files) {
    const key = normalizePK3Path(file.path);
    if (key === '' || key.endsWith('/')) continue;
    const segments = key.split('/');
    const dir = segments.findIndex((s, i) => i < segments.length - 1 && s.endsWith(PK3DIR));
    if (dir >= 0) {
      const name = segments.slice(0, dir + 1).join('/');
      let items = folders.get(name);
      if (items === undefined) {
        items = new Map();
        folders.set(name, items);
        layers.push({ kind: 'folder', key: name, items });
      }
      items.set(segments.slice(dir + 1).join('/'), { kind: 'file', file });
      count++;
    } else if (key.endsWith('.pk3')) {
      layers.push({ kind: 'archive', key, file });
    } else {
      loose.set(key, { kind: 'file', file });
      count++;
    }
  }
  layers.sort((a, b) => comparePaths(a.key, b.key));
  return { loose, layers, count };
}

function archiveMount(archive: PK3Archive, label: string, readRange?: RangeReader): Mount {
  return {
    label,
    items: new Map(
      archive
        .list()
        .map((entry) => [entry.path, { kind: 'entry', archive, entry, readRange }] as const),
    ),
  };
}

async function readLoose(file: VFSFile, path: string): Promise<Uint8Array> {
  if (file.bytes !== undefined) return file.bytes;
  if (file.read === undefined) {
    throw new VFSError('NO_CONTENT', `loose file "${file.path}" has neither bytes nor read`, {
      file: path,
    });
  }
  let data: unknown;
  try {
    data = await file.read();
  } catch (cause) {
    throw new VFSError('READ_FAILED', `reading "${file.path}" failed: ${messageOf(cause)}`, {
      file: path,
      cause,
    });
  }
  if (!(data instanceof Uint8Array)) {
    throw new VFSError('READ_FAILED', `reading "${file.path}" gave no Uint8Array`, {
      file: path,
    });
  }
  return data;
}

/**
 * The engine's FS_PathCmp: byte order after folding a-z to upper case and "\" and ":" to "/".
 * Upper-case folding puts "_" after letters, unlike a lower-case compare.
 */
export function comparePaths(a: string, b: string): number {
  const n = Math.min(a.length, b.length);
  for (let i = 0; i < n; i++) {
    const ca = foldPathChar(a.charCodeAt(i));
    const cb = foldPathChar(b.charCodeAt(i));
    if (ca !== cb) return ca < cb ? -1 : 1;
  }
  return a.length - b.length;
}

function foldPathChar(c: number): number {
  if (c >= 0x61 && c <= 0x7a) return c - 0x20;
  if (c === 0x5c || c === 0x3a) return 0x2f;
  return c;
}
