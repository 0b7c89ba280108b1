/**
 * Content shared by the `<md3-viewer>` elements of a page: elements whose `src` names the same
 * file (the same pk3 with any `#path`, or the same folder or .md3 with the same skin) fetch and
 * parse it once and share its textures; it is freed when the last of them lets go.
 */
import type { BudgetLimits } from '../formats/budget.js';
import { loadFromURL, pickInArchive, type RemoteContent, splitSource } from '../view/remote.js';

interface Entry {
  /** The content loaded for the key (for an archive: its own first pick). */
  loading: Promise<RemoteContent>;
  users: number;
  /** The last progress fraction, for elements that join while it loads. */
  progress: number;
  listeners: Set<(fraction: number) => void>;
  abort: AbortController;
  settled: boolean;
}

/** What {@link ContentPool.acquire} hands out: release it once, when done with the source. */
export interface Lease {
  content: Promise<RemoteContent>;
  release(): void;
}

export class ContentPool {
  readonly #entries = new Map<string, Entry>();

  /** Entries held now (for tests). */
  get size(): number {
    return this.#entries.size;
  }

  /**
   * The content `src` names, shared with every other lease of the same file. `onProgress` hears
   * the shared download's progress (at once, if it is under way). The promise rejects as
   * {@link loadFromURL} does; a rejected entry is dropped, so asking again retries.
   */
  acquire(
    src: string,
    options: { skin: string; budget?: BudgetLimits; onProgress?: (fraction: number) => void },
  ): Lease {
    const { url, inside } = splitSource(src);
    // A malformed %-escape is loadFromURL's to report (BAD_URL, naming src), not a URIError here.
    let pathname = url.pathname;
    try {
      pathname = decodeURIComponent(pathname);
    } catch {}
    const archive = /\.pk3$/i.test(pathname);
    // Elements with other budgets read the content each under their own.
    const budget = options.budget === undefined ? '' : `\n${JSON.stringify(options.budget)}`;
    const key = `${archive ? url.href : `${url.href}\n${options.skin}`}${budget}`;
    let entry = this.#entries.get(key);
    if (!entry) {
      const abort = new AbortController();
      const listeners = new Set<(fraction: number) => void>();
      const created: Entry = {
        users: 0,
        progress: 0,
        listeners,
        abort,
        settled: false,
        loading: loadFromURL(archive ? url.href : src, {
          skin: options.skin,
          // A pack read by ranges fetches ahead what this first element shows.
          ...(archive ? { readAhead: inside } : {}),
          signal: abort.signal,
          ...(options.budget ? { budget: options.budget } : {}),
          onProgress: (fraction) => {
            created.progress = fraction;
            for (const l of listeners) l(fraction);
          },
        }),
      };
      entry = created;
      this.#entries.set(key, entry);
      entry.loading.then(
        () => {
          created.settled = true;
        },
        () => {
          created.settled = true;
          if (this.#entries.get(key) === created) this.#entries.delete(key);
        },
      );
    }
    const e = entry;
    e.users++;
    const listener = options.onProgress;
    if (listener) {
      e.listeners.add(listener);
      if (e.progress > 0) listener(e.progress);
    }
    let released = false;
    const content = e.loading.then((loaded) => {
      if (!archive) return { ...loaded, source: { ...loaded.source, label: src } };
      return { source: pickInArchive(loaded.source.content, src, inside) };
    });
    // A lease let go before its content arrived may never be awaited: no unhandled rejection.
    content.catch(() => undefined);
    return {
      content,
      release: () => {
        if (released) return;
        released = true;
        if (listener) e.listeners.delete(listener);
        e.users--;
        if (e.users > 0) return;
        if (this.#entries.get(key) === e) this.#entries.delete(key);
        if (!e.settled) e.abort.abort(new DOMException('no element wants it', 'AbortError'));
        e.loading.then(
          (loaded) => void loaded.source.content.dispose(),
          () => undefined,
        );
      },
    };
  }
}

/** The page's pool. */
export const contentPool = new ContentPool();
