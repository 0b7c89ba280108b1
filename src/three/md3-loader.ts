import { FileLoader, Loader, type LoadingManager } from 'three';
import type { MD3Error } from '../formats/md3/errors.js';
import { parseMD3 } from '../formats/md3/read.js';
import { MD3Object, type MD3ObjectOptions } from './md3-object.js';

/**
 * Loads an MD3 file as an {@link MD3Object}, the three.js way (like GLTFLoader or MD2Loader):
 * `load` with callbacks, `loadAsync` from {@link Loader}, `parse` for bytes already in hand.
 * Fetching goes through three's {@link FileLoader} with this loader's path, request headers,
 * credentials, priority and cache mode, and through `manager`, so `manager.setURLModifier` can map
 * the names a model refers to onto drag-and-drop blob URLs.
 *
 * Errors: a file that does not parse is reported (to `onError`, or as the rejection of
 * `loadAsync`) as the {@link MD3Error} itself, its `file` the requested URL (`path + url`,
 * before the URL modifier), which its message starts with. The manager's
 * `itemError` is then called with the resolved URL, the one FileLoader passed to `itemStart`, so a
 * manager sees one URL per item. Fetch failures are FileLoader's (an HTTP error, a TypeError).
 *
 * @example
 * const manager = new LoadingManager();
 * manager.setURLModifier((url) => droppedFiles.get(url) ?? url); // name -> blob: URL
 * const loader = new MD3Loader(manager).setPath('models/players/sarge/');
 * const lower = await loader.loadAsync('lower.md3');
 * scene.add(lower);
 * // …
 * lower.dispose();
 */
export class MD3Loader extends Loader<MD3Object> {
  #options: MD3ObjectOptions = {};
  readonly #files: FileLoader<ArrayBuffer>;

  constructor(manager?: LoadingManager) {
    super(manager);
    this.#files = new FileLoader<ArrayBuffer>(this.manager).setResponseType('arraybuffer');
  }

  /** Options given to every {@link MD3Object} this loader makes (kept by reference). */
  setObjectOptions(options: MD3ObjectOptions): this {
    this.#options = options;
    return this;
  }

  /**
   * Fetches `path + url` and calls `onLoad` with the model. Without `onError` a failure is
   * logged with `console.error`, as three.js's loaders do; prefer `loadAsync`.
   */
  override load(
    url: string,
    onLoad: (object: MD3Object) => void,
    onProgress?: (event: ProgressEvent) => void,
    onError?: (error: unknown) => void,
  ): void {
    const requested = this.path + url;
    const files = this.#files;
    // The manager may have been replaced since construction. Plain assignments, not
    // setPriority/setCache: those are newer than the oldest three.js of the peer range.
    files.manager = this.manager;
    files
      .setPath(this.path)
      .setRequestHeader(this.requestHeader)
      .setWithCredentials(this.withCredentials);
    files.priority = this.priority;
    files.cache = this.cache;
    files.load(
      url,
      (data) => {
        let object: MD3Object;
        try {
          object = this.#build(data, requested);
        } catch (error) {
          if (onError) onError(error);
          else console.error(error);
          this.manager.itemError(this.manager.resolveURL(requested));
          return;
        }
        onLoad(object);
      },
      onProgress,
      onError,
    );
  }

  /**
   * Builds an {@link MD3Object} from the bytes of an MD3 file, with the options of
   * {@link setObjectOptions}. The object owns GPU resources: call its `dispose()`.
   *
   * @throws {@link MD3Error} for a broken file
   */
  parse(buffer: ArrayBuffer | Uint8Array): MD3Object {
    return this.#build(buffer, undefined);
  }

  #build(buffer: ArrayBuffer | Uint8Array, file: string | undefined): MD3Object {
    return new MD3Object(parseMD3(buffer, { file }), this.#options);
  }

  /** Aborts this loader's pending requests. */
  override abort(): this {
    this.#files.abort();
    return this;
  }
}
