/**
 * Players and Quake 3 content from URLs, as a three.js {@link Loader}: what the page's `model=`
 * and the element's `src` read, for a three.js app's own scene.
 */
import { Loader, type LoadingManager } from 'three';
import type { BudgetLimits } from '../formats/budget.js';
import type { ContentCache, ContentDiagnostic } from '../three/content.js';
import type { MD3Object } from '../three/md3-object.js';
import { loadModel, loadPlayer, type MD3Player, type PlayerOptions } from '../three/player.js';
import type { ByteProgress } from './http.js';
import { loadFromURL } from './remote.js';

/** What {@link ContentLoader} gives: the object to add to a scene, and what it was made from. */
export interface LoadedContent {
  /** The player, or the single model: add it to a scene. */
  readonly object: MD3Player | MD3Object;
  /** The object, when it is a player. */
  readonly player: MD3Player | undefined;
  /** The object, when it is a single model. */
  readonly model: MD3Object | undefined;
  /** The content it came from (its files, textures and catalogue), for more of it. */
  readonly content: ContentCache;
  /** What loading noticed: missing textures and skins, a missing animation.cfg, … */
  readonly diagnostics: readonly ContentDiagnostic[];
  /** The URL as asked for (`path + url`). */
  readonly url: string;
  /** Frees the object and the content's textures. */
  dispose(): void;
}

/** What one load may be given besides its URL. */
export interface ContentLoadOptions {
  /** Aborts this load (as {@link ContentLoader.abort} aborts them all). */
  signal?: AbortSignal;
}

/**
 * Loads what a URL names, as the page and `<md3-viewer>` do: a player folder (`…/sergei/`), a
 * `.pk3` (its first player, else its first model), `x.pk3#sergei` or
 * `x.pk3#models/weapons2/shotgun/shotgun.md3`, or one `.md3` with its textures. A `.pk3` is read
 * by HTTP ranges where the server answers them: its directory, then only the files shown.
 *
 * three.js's terms: `path`, request headers and credentials as set on the loader; every request
 * through the manager (`resolveURL`, so `setURLModifier` maps URLs; `itemStart`/`itemEnd`, a
 * file that is not there no error to it: a plain folder is probed for skins), the URL itself an
 * item until the object is built; `onProgress` with a ProgressEvent of the bytes read and
 * expected so far over every request; `abort()`, or a load's own `signal`.
 *
 * Errors (to `onError`, or the rejection of `loadAsync`): RemoteError (`HTTP`, `BAD_URL`,
 * `NOT_FOUND`), the format errors of content that does not parse (PK3Error, MD3Error, …),
 * PlayerError, BudgetError; the signal's reason when aborted.
 *
 * @example
 * const loader = new ContentLoader().setSkin('blue').setPlayerOptions({ outline: { width: 3 } });
 * const { object, player, dispose } = await loader.loadAsync('/q3/pak2-players.pk3#sergei');
 * scene.add(object);
 * player?.play('LEGS_RUN');
 */
export class ContentLoader extends Loader<LoadedContent> {
  #options: PlayerOptions = {};
  #skin = 'default';
  #budget: Partial<BudgetLimits> | undefined;
  #ranges = true;
  #abort = new AbortController();

  constructor(manager?: LoadingManager) {
    super(manager);
  }

  /** Options of every player (and, but for skin and LOD, every single model) made. */
  setPlayerOptions(options: PlayerOptions): this {
    this.#options = options;
    return this;
  }

  /** The player skin variant read and shown (default `default`). */
  setSkin(skin: string): this {
    this.#skin = skin;
    return this;
  }

  /** What one load may cost (defaults: BUDGET_DEFAULTS). */
  setBudget(budget: Partial<BudgetLimits> | undefined): this {
    this.#budget = budget;
    return this;
  }

  /** `false`: read a `.pk3` whole, never by ranges (default true). */
  setRanges(enabled: boolean): this {
    this.#ranges = enabled;
    return this;
  }

  override load(
    url: string,
    onLoad: (content: LoadedContent) => void,
    onProgress?: (event: ProgressEvent) => void,
    onError?: (error: unknown) => void,
    options: ContentLoadOptions = {},
  ): void {
    const requested = this.path + url;
    const manager = this.manager;
    // The URL is an item until the object is built (after onLoad, as FileLoader ends its own).
    const item = manager.resolveURL(requested);
    manager.itemStart(item);
    this.#load(requested, onProgress, options).then(
      (content) => {
        onLoad(content);
        manager.itemEnd(item);
      },
      (error: unknown) => {
        if (onError) onError(error);
        else console.error(error);
        manager.itemError(item);
        manager.itemEnd(item);
      },
    );
  }

  override loadAsync(
    url: string,
    onProgress?: (event: ProgressEvent) => void,
    options: ContentLoadOptions = {},
  ): Promise<LoadedContent> {
    return new Promise((resolve, reject) => this.load(url, resolve, onProgress, reject, options));
  }

  /** Aborts every pending load of this loader. */
  override abort(): this {
    this.#abort.abort(new DOMException('ContentLoader.abort()', 'AbortError'));
    this.#abort = new AbortController();
    return this;
  }

  async #load(
    requested: string,
    onProgress: ((event: ProgressEvent) => void) | undefined,
    options: ContentLoadOptions,
  ): Promise<LoadedContent> {
    const signal = options.signal
      ? AbortSignal.any([options.signal, this.#abort.signal])
      : this.#abort.signal;
    const { source } = await loadFromURL(requested, {
      skin: this.#skin,
      signal,
      fetch: this.#fetch,
      ranges: this.#ranges,
      ...(this.#budget ? { budget: this.#budget } : {}),
      ...(onProgress ? { onProgress: (_: number, bytes) => onProgress(progressEvent(bytes)) } : {}),
    });
    const { content } = source;
    try {
      if (source.player !== undefined) {
        const player = await loadPlayer(content, source.player, {
          ...this.#options,
          skin: this.#skin,
        });
        return loaded(player, undefined, content, player.diagnostics, requested);
      }
      const { skin: _, lod: __, ...objectOptions } = this.#options;
      const { object, diagnostics } = await loadModel(content, source.model ?? '', objectOptions);
      return loaded(undefined, object, content, diagnostics, requested);
    } catch (error) {
      void content.dispose();
      throw error;
    }
  }

  /** fetch through the manager, with this loader's headers and credentials. */
  readonly #fetch = (async (input: RequestInfo | URL, init?: RequestInit): Promise<Response> => {
    const manager = this.manager;
    const url = manager.resolveURL(input instanceof Request ? input.url : String(input));
    const headers = new Headers(this.requestHeader);
    for (const [name, value] of new Headers(init?.headers)) headers.set(name, value);
    manager.itemStart(url);
    try {
      const response = await fetch(url, {
        ...init,
        headers,
        credentials: this.withCredentials ? 'include' : 'same-origin',
      });
      // A file that is not there is how a plain folder is probed: no error to the manager.
      if (!response.ok && response.status !== 404 && response.status !== 410) {
        manager.itemError(url);
      }
      return response;
    } catch (error) {
      if (!init?.signal?.aborted) manager.itemError(url);
      throw error;
    } finally {
      manager.itemEnd(url);
    }
  }) as typeof fetch;
}

function loaded(
  player: MD3Player | undefined,
  model: MD3Object | undefined,
  content: ContentCache,
  diagnostics: readonly ContentDiagnostic[],
  url: string,
): LoadedContent {
  const object = (player ?? model) as MD3Player | MD3Object;
  return {
    object,
    player,
    model,
    content,
    diagnostics,
    url,
    dispose: () => {
      object.dispose();
      void content.dispose();
    },
  };
}

/** A ProgressEvent of bytes (a plain object of its fields where there is none, as in Node). */
function progressEvent({ loaded, total }: ByteProgress): ProgressEvent {
  const init = { lengthComputable: total > 0, loaded, total };
  return typeof ProgressEvent === 'function'
    ? new ProgressEvent('progress', init)
    : ({ type: 'progress', ...init } as ProgressEvent);
}
