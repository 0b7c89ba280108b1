/**
 * `<md3-viewer>`'s loading: `src` read through the shared content pool, the first player or
 * model that loads shown, a slower earlier load never landing over a later one; rebuilds for
 * the settings that need them, one per task; the `strokes` images. What the element shows of
 * it (progress, errors, the `load` event) goes through {@link LoadingHost}.
 */
import { MD3ToonError, messageOf } from '../formats/error.js';
import { sourcesToTry } from '../view/first.js';
import { budgetOf, type Settings } from '../view/settings.js';
import type { Source, Stage } from '../view/stage.js';
import { loadStrokes } from '../view/strokes.js';
import { contentPool, type Lease } from './content-pool.js';
import { errorCode, type MD3ViewerErrorCode, type MD3ViewerLoadDetail } from './events.js';

/** What the loader asks of its element. */
export interface LoadingHost {
  readonly stage: Stage;
  /** Connected, with a renderer: loads may start. */
  ready(): boolean;
  /** `loading="lazy"` and not yet wanted (far from the viewport, no dismissPoster()). */
  deferred(): boolean;
  attribute(name: string): string | null;
  settings(): Settings;
  /** Loading `src` began (before its first progress). */
  started(src: string): void;
  /** Progress, 0..1, of loading `src` (undefined: loading is over, hide the bar). */
  progress(fraction: number | undefined, src: string): void;
  fail(code: MD3ViewerErrorCode, src: string, message: string, error: unknown): void;
  /** Just before the stage shows the new content (the camera's aspect is set then). */
  beforeShow(): void;
  /** `src` is shown: its `load` event is due once it is drawn. */
  shown(detail: MD3ViewerLoadDetail): void;
  /** A rebuild is done: the animations start again. */
  rebuilt(): void;
  /** No src any more: nothing is shown. */
  cleared(): void;
}

export class ElementLoader {
  readonly #host: LoadingHost;
  /** Bumped by each load: a slower earlier load does not land over a later one. */
  #token = 0;
  /** Content asked for and not yet shown: handed back if the element goes first. */
  readonly #leases = new Set<Lease>();
  #loadedSrc: string | undefined;
  #loadingSrc: string | undefined;
  #rebuildQueued = false;
  /** Bumped by each change of `strokes`: a slower earlier load does not land over a later one. */
  #strokesToken = 0;
  /** The stroke images were freed with the GPU resources: loaded again with the next src. */
  #strokesFreed = false;
  /** The stroke images asked for last (settled, never rejected): a load shows with them. */
  #strokesLoading: Promise<void> = Promise.resolve();
  /** The load or rebuild under way (settled, never rejected). */
  #work: Promise<unknown> = Promise.resolve();

  constructor(host: LoadingHost) {
    this.#host = host;
  }

  /** Settles when the loads and rebuilds asked for so far are done. */
  get work(): Promise<unknown> {
    return this.#work;
  }

  /** The src shown, once loaded. */
  get loadedSrc(): string | undefined {
    return this.#loadedSrc;
  }

  /** Starts loading `src` if it changed (and, with loading="lazy", once wanted). */
  maybeLoad(): void {
    const host = this.#host;
    if (!host.ready()) return;
    const src = host.attribute('src')?.trim() ?? '';
    if (src === '') {
      if (this.#loadedSrc !== undefined || this.#loadingSrc !== undefined) this.#clear();
      return;
    }
    if (src === this.#loadedSrc || src === this.#loadingSrc) return;
    if (host.deferred()) return;
    if (this.#strokesFreed) {
      this.#strokesFreed = false;
      if (host.attribute('strokes') !== null) this.loadStrokes(false);
    }
    this.#work = this.#load(src);
  }

  /** Reads `src` again (a budget changed: what it refused may load now). */
  reload(): void {
    this.#loadedSrc = undefined;
    this.#loadingSrc = undefined;
    this.maybeLoad();
  }

  /** Forgets the load under way and what was loaded (a later one starts afresh). */
  stop(): void {
    for (const lease of this.#leases) lease.release();
    this.#leases.clear();
    this.#token++;
    this.#loadedSrc = undefined;
    this.#loadingSrc = undefined;
  }

  /** The GPU resources are being freed: the stroke images go with them. */
  freeStrokes(): void {
    this.#strokesToken++;
    this.#strokesFreed = true;
  }

  /** No src: nothing shown, nothing loading, the GPU resources freed. */
  #clear(): void {
    this.stop();
    this.freeStrokes();
    this.#host.stage.dispose();
    this.#host.cleared();
  }

  async #load(src: string): Promise<void> {
    const host = this.#host;
    const token = ++this.#token;
    this.#loadingSrc = src;
    host.started(src);
    // Progress 0 in a microtask: a listener added just after the element went into the page
    // (in the same script) hears that the load began, even one that fails at once (a 404).
    queueMicrotask(() => {
      if (token === this.#token) host.progress(0, src);
    });
    let lease: Lease | undefined;
    let owned = false;
    try {
      lease = contentPool.acquire(src, {
        skin: host.settings().skin,
        budget: budgetOf(host.settings()),
        onProgress: (fraction) => {
          if (token === this.#token) host.progress(fraction, src);
        },
      });
      this.#leases.add(lease);
      const { source } = await lease.content;
      if (token !== this.#token) return;
      await this.#strokesLoading;
      if (token !== this.#token) return;
      host.stage.params = host.settings();
      host.beforeShow();
      // From here the stage holds the content, and hands it back when it shows something else.
      await this.#showFirst({ ...source, release: lease.release }, src);
      owned = true;
      this.#leases.delete(lease);
      if (token !== this.#token) {
        if (!host.ready()) host.stage.dispose();
        return;
      }
      this.#loadedSrc = src;
      this.#loadingSrc = undefined;
      const info = host.stage.info();
      host.shown({
        src,
        label: host.stage.shown?.label ?? src,
        surfaces: info.surfaces,
        triangles: info.triangles,
        diagnostics: host.stage.shown?.diagnostics ?? [],
      });
    } catch (error) {
      if (token !== this.#token) return;
      this.#loadingSrc = undefined;
      // The previous model (if any) stays; asking for the same src again retries.
      this.#loadedSrc = undefined;
      host.progress(undefined, src);
      host.fail(errorCode(error), src, messageOf(error), error);
    } finally {
      if (lease && !owned) {
        lease.release();
        this.#leases.delete(lease);
      }
    }
  }

  /** `skin` changed: a rebuild, or a new read of a folder that has only the skin it was read for. */
  changeSkin(): void {
    const source = this.#host.stage.source;
    const skin = this.#host.settings().skin;
    if (source?.kind === 'content' && source.player !== undefined) {
      const folder = `models/players/${source.player}/`;
      const byName = /\/(?:[?#].*)?$/.test(this.#loadedSrc ?? '');
      if (!byName || source.content.vfs.has(`${folder}lower_${skin}.skin`)) {
        // An archive (or a listed folder) has every skin it has: rebuild (a missing one is a
        // NOT_FOUND error, and the skin shown stays).
        this.queueRebuild();
        return;
      }
      // A folder read file by file has only the skin it was read for: read it again.
      this.#loadedSrc = undefined;
      this.maybeLoad();
    }
  }

  /** One rebuild for all the attributes changed in this task (after any load under way). */
  queueRebuild(): void {
    if (this.#rebuildQueued) return;
    this.#rebuildQueued = true;
    const host = this.#host;
    this.#work = this.#work.then(async () => {
      this.#rebuildQueued = false;
      host.stage.params = host.settings();
      if (!host.stage.shown) return;
      try {
        await host.stage.rebuild();
        host.rebuilt();
      } catch (error) {
        host.fail(errorCode(error), this.#loadedSrc ?? '', messageOf(error), error);
      }
    });
  }

  /**
   * `strokes`: the images loaded (in the work queue, so updateComplete waits for them) and made
   * the stroke texture, then a rebuild; none, or ones that fail, give the generated strokes back.
   */
  loadStrokes(rebuild = true): void {
    const host = this.#host;
    const list = host.settings().strokes;
    const token = ++this.#strokesToken;
    const loading = (async () => {
      try {
        const texture = list ? await loadStrokes(list) : undefined;
        if (token !== this.#strokesToken) {
          texture?.dispose();
          return;
        }
        if (texture && list) host.stage.setStrokes(texture, list.length);
        else host.stage.clearStrokes();
      } catch (error) {
        if (token !== this.#strokesToken) return;
        host.stage.clearStrokes();
        host.fail(errorCode(error), this.#loadedSrc ?? '', messageOf(error), error);
      }
    })();
    this.#strokesLoading = loading;
    this.#work = Promise.all([this.#work, loading]);
    if (rebuild) this.queueRebuild();
  }

  /**
   * Shows `source`; when `src` names nothing inside its content (no `#path`), the content's
   * first player or model that loads (as the page does: a pack's first player may lack what
   * the others have).
   * @throws the first failure, when nothing loads
   */
  async #showFirst(source: Source, src: string): Promise<void> {
    const stage = this.#host.stage;
    if (source.kind !== 'content' || src.includes('#')) {
      await stage.show(source);
      return;
    }
    let first: unknown;
    for (const candidate of sourcesToTry(source, this.#host.settings().skin)) {
      try {
        await stage.show(candidate);
        return;
      } catch (error) {
        if (!(error instanceof MD3ToonError)) throw error;
        first ??= error;
      }
    }
    throw first;
  }
}
