import { FileLoader, Loader, type LoadingManager } from 'three';
import { resolveSurfaceShader } from '../formats/catalogue.js';
import { MD3ToonError, messageOf } from '../formats/error.js';
import { gameFileURL, imageFiles } from '../formats/game-url.js';
import type { MD3Error } from '../formats/md3/errors.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import { normalizeQ3Path } from '../formats/shader-path.js';
import { parseSkin, type Skin } from '../formats/skin.js';
import { type VFSFile, VirtualFS } from '../formats/vfs.js';
import { decodeLatin1 } from '../formats/zip.js';
import { ContentCache, type ContentDiagnostic } from './content.js';
import { MD3Object, type MD3ObjectOptions } from './md3-object.js';
import { fetchResource, ResourceError } from './resource-fetch.js';
import type { ImageDecoder } from './textures.js';

/**
 * Loads an MD3 file as an {@link MD3Object}, the three.js way (like GLTFLoader or MD2Loader):
 * `load` with callbacks, `loadAsync` from {@link Loader}, `parse` for bytes already in hand.
 * Fetching goes through three's {@link FileLoader} with this loader's path, request headers,
 * credentials, priority and cache mode, and through `manager`, so `manager.setURLModifier` can map
 * the names a model refers to onto drag-and-drop blob URLs.
 *
 * **Textures** are found as the engine finds them and as GLTFLoader finds its resources: each
 * surface's shader name (or, with {@link setSkin}, the skin's) is a path from the game folder,
 * which is `resourcePath` when set, else the part of the model's URL above its `models/`, else
 * (a URL without `models/`) the model's own folder, where the image is looked for by file name.
 * The name's own extension is tried first, then tga, jpg and png: a miss (404) is not an error
 * to the manager. Every request goes through the manager (URL modifier, `itemStart`/`itemEnd`),
 * and `onLoad` is called once the textures are in, as GLTFLoader does; the model's URL is an item
 * of the manager until then. A surface whose image is found nowhere is drawn in its fallback
 * colour, and the object's `userData.diagnostics` (ContentDiagnostic[]) says why.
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
 * const loader = new MD3Loader(manager).setPath('models/players/sarge/').setSkin('default');
 * const lower = await loader.loadAsync('lower.md3'); // textured by lower_default.skin
 * scene.add(lower);
 * // …
 * lower.dispose(); // its textures too
 */
export class MD3Loader extends Loader<MD3Object> {
  #options: MD3ObjectOptions = {};
  #skin: string | undefined;
  #textures = true;
  #decoder: ImageDecoder | undefined;
  #abort = new AbortController();
  readonly #files: FileLoader<ArrayBuffer>;

  constructor(manager?: LoadingManager) {
    super(manager);
    this.#files = new FileLoader<ArrayBuffer>(this.manager).setResponseType('arraybuffer');
  }

  /**
   * Options given to every {@link MD3Object} this loader makes (kept by reference). A `look`
   * given here replaces the textures this loader would find.
   */
  setObjectOptions(options: MD3ObjectOptions): this {
    this.#options = options;
    return this;
  }

  /**
   * The skin whose shaders texture the model, as a player part is textured: a variant name
   * (`default`, `red`: `lower_red.skin` beside `lower.md3`) or a `.skin` file's URL (relative to
   * the model's); undefined (default) for the model's own shader names. A skin that is not
   * there leaves the model its own shaders, with a `MISSING_SKIN` diagnostic.
   */
  setSkin(skin: string | undefined): this {
    this.#skin = skin;
    return this;
  }

  /** `false`: no textures are looked for (each surface in the fallback colour). Default true. */
  setTextures(enabled: boolean): this {
    this.#textures = enabled;
    return this;
  }

  /** Decodes JPG and PNG textures (default: the browser's; TGA is decoded by md3-toon). */
  setImageDecoder(decoder: ImageDecoder | undefined): this {
    this.#decoder = decoder;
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
    const manager = this.manager;
    const files = this.#files;
    const signal = this.#abort.signal;
    // The model's URL stays an item of the manager until its textures are in (GLTFLoader's way),
    // so the manager's onLoad waits for them.
    const item = manager.resolveURL(requested);
    manager.itemStart(item);
    const fail = (error: unknown): void => {
      if (onError) onError(error);
      else console.error(error);
      manager.itemError(item);
      manager.itemEnd(item);
    };
    // The manager may have been replaced since construction. Plain assignments, not
    // setPriority/setCache: those are newer than the oldest three.js of the peer range.
    files.manager = manager;
    files
      .setPath(this.path)
      .setRequestHeader(this.requestHeader)
      .setWithCredentials(this.withCredentials);
    files.priority = this.priority;
    files.cache = this.cache;
    files.load(
      url,
      (data) => {
        this.#build(data, requested, signal).then((object) => {
          onLoad(object);
          manager.itemEnd(item);
        }, fail);
      },
      onProgress,
      (error) => {
        if (onError) onError(error);
        else console.error(error);
        manager.itemEnd(item);
      },
    );
  }

  /**
   * Builds an {@link MD3Object} from the bytes of an MD3 file and finds its textures as
   * {@link load} does, relative to `url` (the file's URL, or its name for a URL modifier).
   *
   * @throws {@link MD3Error} for a broken file
   */
  async parseAsync(buffer: ArrayBuffer | Uint8Array, url: string): Promise<MD3Object> {
    return this.#build(buffer, url, this.#abort.signal);
  }

  /**
   * Builds an {@link MD3Object} from the bytes of an MD3 file, with the options of
   * {@link setObjectOptions}, untextured (there is no URL to find textures from: see
   * {@link parseAsync}). The object owns GPU resources: call its `dispose()`.
   *
   * @throws {@link MD3Error} for a broken file
   */
  parse(buffer: ArrayBuffer | Uint8Array): MD3Object {
    return new MD3Object(parseMD3(buffer), this.#options);
  }

  /**
   * The model with its textures. Runs without a pause up to its first request, so the manager
   * counts those before FileLoader ends the model's own item.
   */
  async #build(
    buffer: ArrayBuffer | Uint8Array,
    file: string,
    signal: AbortSignal,
  ): Promise<MD3Object> {
    const model = parseMD3(buffer, { file });
    if (!this.#textures || this.#options.look !== undefined) {
      return new MD3Object(model, this.#options);
    }
    const diagnostics: ContentDiagnostic[] = [];
    const models = /(^|\/)models\//i.exec(file);
    const root =
      this.resourcePath ||
      (models === null ? undefined : file.slice(0, models.index + models[1].length));
    // LoaderUtils.extractUrlBase, without its './' for a bare name: '' + name is the same URL.
    const folder = file.slice(0, file.lastIndexOf('/') + 1);
    const skin = await this.#readSkin(model, file, folder, signal, diagnostics);
    const names = new Set<string>();
    for (const surface of model.surfaces) {
      const shader = resolveSurfaceShader(skin, surface.name, surface.shaders[0]?.name);
      if (shader !== undefined) names.add(shader);
    }
    const found: VFSFile[] = [];
    await Promise.all(
      [...names].map(async (name) => {
        for (const image of imageFiles(name)) {
          let bytes: Uint8Array | undefined;
          try {
            bytes = await fetchResource(this, gameFileURL(image, root, folder), signal);
          } catch (error) {
            // An image that cannot be had (the manager heard of it) leaves its surface the
            // fallback colour, as a missing one does; an abort stops the load.
            if (!(error instanceof ResourceError)) throw error;
            diagnostics.push({ code: 'BAD_IMAGE', where: error.url, message: error.message });
            return;
          }
          if (bytes !== undefined) {
            found.push({ path: normalizeQ3Path(image), bytes });
            return;
          }
        }
      }),
    );
    const vfs = new VirtualFS();
    await vfs.addFiles(found, file);
    const content = new ContentCache(vfs, this.#decoder ? { decoder: this.#decoder } : {});
    const looks = await content.looks(model.surfaces, skin, file, diagnostics);
    const object = new MD3Object(model, { ...this.#options, look: (s) => looks.get(s.name) });
    object.own({ dispose: () => void content.dispose() });
    object.userData.diagnostics = diagnostics;
    if (diagnostics.length > 0) {
      console.warn(`MD3Loader: ${file}:\n${diagnostics.map((d) => `  ${d.message}`).join('\n')}`);
    }
    return object;
  }

  async #readSkin(
    model: MD3Model,
    file: string,
    folder: string,
    signal: AbortSignal,
    diagnostics: ContentDiagnostic[],
  ): Promise<Skin | undefined> {
    const skin = this.#skin;
    if (skin === undefined) return undefined;
    const stem = file.slice(file.lastIndexOf('/') + 1).replace(/\.md3$/i, '');
    const url = /\.skin$/i.test(skin)
      ? skin.includes('://') || skin.startsWith('/')
        ? skin
        : folder + skin
      : `${folder}${encodeURIComponent(`${stem}_${skin}.skin`)}`;
    const bytes = await fetchResource(this, url, signal);
    if (bytes === undefined) {
      diagnostics.push({
        code: 'MISSING_SKIN',
        where: url,
        message: `${url}: no such skin; ${model.name || file} uses its own shaders`,
      });
      return undefined;
    }
    try {
      return parseSkin(decodeLatin1(bytes), url);
    } catch (error) {
      if (!(error instanceof MD3ToonError)) throw error;
      diagnostics.push({ code: 'BAD_SKIN', where: url, message: messageOf(error) });
      return undefined;
    }
  }

  /** Aborts this loader's pending requests, textures included. */
  override abort(): this {
    this.#files.abort();
    this.#abort.abort(new DOMException('MD3Loader.abort()', 'AbortError'));
    this.#abort = new AbortController();
    return this;
  }
}
