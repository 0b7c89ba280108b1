/**
 * Quake 3 content to three.js: the surfaces' looks (texture and average colour) found as the
 * engine finds them, from a skin or the model's own shader names, through shader scripts and
 * image extension fallbacks, over a VirtualFS.
 */
import type { Texture } from 'three';
import { type Catalogue, catalogue } from '../formats/catalogue.js';
import {
  type ContentDiagnostic,
  readShaderScripts,
  surfaceImage,
} from '../formats/content-check.js';
import { messageOf } from '../formats/error.js';
import { checkImageSize, type DecodedImage, imageDimensions, imageKind } from '../formats/image.js';
import type { MD3Surface } from '../formats/md3/types.js';
import {
  buildShaderLibrary,
  type ShaderLibrary,
  type SurfaceMaterial,
} from '../formats/shader-script.js';
import type { Skin } from '../formats/skin.js';
import type { VirtualFS } from '../formats/vfs.js';
import { averageColor, type RGB } from '../toon/ramp.js';
import type { SurfaceLook } from './md3-object.js';
import { browserImageDecoder, decodeImage, type ImageDecoder, imageTexture } from './textures.js';

export type { ContentDiagnostic };

export interface ContentOptions {
  /** Decodes JPG and PNG; default: the browser's (TGA is decoded by the format library). */
  decoder?: ImageDecoder;
}

interface LoadedImage {
  texture: Texture;
  /** Average colour, alpha-aware. */
  color: RGB;
  /** Average colour as if opaque (the engine ignores alpha without a shader that uses it). */
  opaqueColor: RGB;
}

/** One image of the cache: its load, and what it holds. */
interface CachedImage {
  readonly loading: Promise<LoadedImage>;
  /** Set once it has loaded: only then can it be let go of. */
  loaded?: LoadedImage;
  /** Its pixels counted against the budget's `texturePixels`. */
  pixels: number;
  /** Surfaces' looks that use it and are not released ({@link ContentCache.release}). */
  holds: number;
}

/** What a ContentCache and its loads' views ({@link ContentCache.forLoad}) share. */
interface CacheState {
  /** Least recently asked for first. */
  readonly images: Map<string, CachedImage>;
  shaders: Promise<ShaderLibrary> | undefined;
  catalogue: { generation: number; catalogue: Catalogue } | undefined;
}

/**
 * Images, shader scripts and textures read from one VirtualFS, each once: share one between
 * the parts (and players) shown from the same content, and dispose it with them.
 *
 * Textures are kept while the budget's `texturePixels` allows: one that no surface shown uses
 * any more (its looks released, as disposing a loaded model or player does) is let go of, least
 * recently asked for first, before a new one would be refused; so a viewer or a batch goes
 * through any number of players while the textures held at once stay within the budget.
 */
export class ContentCache {
  readonly vfs: VirtualFS;
  readonly #decoder: ImageDecoder;
  #s: CacheState = { images: new Map(), shaders: undefined, catalogue: undefined };

  constructor(vfs: VirtualFS, options: ContentOptions = {}) {
    this.vfs = vfs;
    this.#decoder = options.decoder ?? browserImageDecoder;
  }

  /**
   * This cache (its images, scripts and catalogue), reading through a view of its VFS for one
   * load ({@link VirtualFS.forLoad}): what one model or player inflates is counted on its own.
   * loadPlayer and loadModel load through one.
   */
  forLoad(): ContentCache {
    const view = new ContentCache(this.vfs.forLoad(), { decoder: this.#decoder });
    view.#s = this.#s;
    return view;
  }

  /**
   * What the content holds (players, skins, models), built once for what is mounted now (again
   * only after the VFS mounts more).
   */
  catalogue(): Catalogue {
    const generation = this.vfs.generation;
    let kept = this.#s.catalogue;
    if (!kept || kept.generation !== generation) {
      kept = { generation, catalogue: catalogue(this.vfs) };
      this.#s.catalogue = kept;
    }
    return kept.catalogue;
  }

  /**
   * Every `scripts/*.shader`, as the engine reads them all at start-up (ScanAndLoadShaderFiles):
   * a skin's path names a script's shader more often than an image.
   */
  shaders(): Promise<ShaderLibrary> {
    const state = this.#s;
    if (state.shaders === undefined) {
      state.shaders = (async () => buildShaderLibrary(await readShaderScripts(this.vfs)))();
    }
    const shaders = state.shaders;
    // A failure is not kept: the next call tries again.
    shaders.catch(() => {
      if (state.shaders === shaders) state.shaders = undefined;
    });
    return shaders;
  }

  /**
   * The texture and average colour of an image file, its pixels counted against the budget's
   * `texturePixels` before it is decoded (rejects with ImageError, VFSError, PK3Error or
   * BudgetError; a failure is not kept, so a later call tries again). Textures nothing holds
   * are let go of first to make room ({@link release}); the one given here is not held: use
   * it at once, or through {@link looks}.
   */
  image(path: string): Promise<LoadedImage> {
    return this.#entry(path).loading;
  }

  /** The cache's entry for `path`, loading it if it has none; marked as the latest asked for. */
  #entry(path: string): CachedImage {
    const { images } = this.#s;
    const kept = images.get(path);
    if (kept) {
      images.delete(path);
      images.set(path, kept);
      return kept;
    }
    const state: Omit<CachedImage, 'loading'> = { pixels: 0, holds: 0 };
    const entry: CachedImage = Object.assign(state, { loading: this.#load(path, state) });
    images.set(path, entry);
    entry.loading.catch(() => {
      if (images.get(path) === entry) images.delete(path);
    });
    return entry;
  }

  /** Reads and decodes the image at `path` for `entry`, its pixels charged first. */
  async #load(path: string, entry: Omit<CachedImage, 'loading'>): Promise<LoadedImage> {
    const bytes = await this.vfs.read(path);
    const kind = imageKind(path, bytes);
    if (kind !== undefined) {
      const { width, height } = imageDimensions(bytes, kind, path);
      checkImageSize({ width, height }, {}, path, kind);
      this.#makeRoom(width * height, path);
      entry.pixels = width * height;
    }
    let decoded: DecodedImage;
    try {
      decoded = await decodeImage(bytes, path, this.#decoder);
    } catch (error) {
      this.vfs.budget.release('texturePixels', entry.pixels);
      entry.pixels = 0;
      throw error;
    }
    const { data, width, height } = decoded;
    // Averaged before the texture takes the pixels (and turns their rows over).
    const color = averageColor(data, width, height);
    const opaqueColor = averageColor(data, width, height, { ignoreAlpha: true });
    entry.loaded = { texture: imageTexture(decoded, { name: path }), color, opaqueColor };
    return entry.loaded;
  }

  /**
   * Charges `pixels` against `texturePixels`, letting go of textures nothing holds (least
   * recently asked for first) while what is left would not take them.
   * @throws BudgetError when the textures held leave no room
   */
  #makeRoom(pixels: number, path: string): void {
    const { budget } = this.vfs;
    for (const [kept, entry] of this.#s.images) {
      if (budget.left('texturePixels') >= pixels) break;
      if (entry.holds > 0 || entry.loaded === undefined) continue;
      this.#s.images.delete(kept);
      entry.loaded.texture.dispose();
      budget.release('texturePixels', entry.pixels);
    }
    budget.charge('texturePixels', pixels, path);
  }

  /**
   * Lets go of the images these looks (from {@link looks}) hold: once no look holds a texture,
   * it may be freed to make room for others. Call it once for each `looks` result, when the
   * surfaces given them are disposed (loadPlayer and loadModel make their objects do it).
   */
  release(looks: ReadonlyMap<string, SurfaceLook>): void {
    for (const look of looks.values()) {
      if (look.image === undefined) continue;
      const entry = this.#s.images.get(look.image);
      if (entry) entry.holds = Math.max(0, entry.holds - 1);
    }
  }

  /** A disposer that calls {@link release} for `looks` once: for `MD3Object.own`. */
  holding(looks: ReadonlyMap<string, SurfaceLook>): { dispose(): void } {
    let held = true;
    return {
      dispose: () => {
        if (held) this.release(looks);
        held = false;
      },
    };
  }

  /**
   * The look of each surface of a model: the shader the skin (or, without one, the model) names,
   * resolved through the shader scripts to an image, as R_AddMD3Surfaces and R_FindShader do.
   * Surfaces whose image is missing get no look (MD3Object's fallback colour) and a diagnostic.
   */
  async looks(
    surfaces: readonly MD3Surface[],
    skin: Skin | undefined,
    file: string,
    diagnostics: ContentDiagnostic[],
  ): Promise<Map<string, SurfaceLook>> {
    const library = await this.shaders();
    const looks = new Map<string, SurfaceLook>();
    await Promise.all(
      surfaces.map(async (surface) => {
        const found = surfaceImage(library, skin, surface, file, (p) => this.vfs.has(p));
        if (!found.found) {
          diagnostics.push(found.diagnostic);
          return;
        }
        const { material, path } = found;
        // Held from the moment it is asked for: never let go of while this load waits for it.
        const entry = this.#entry(path);
        entry.holds++;
        try {
          const image = await entry.loading;
          looks.set(surface.name, lookOf(image, material, path));
        } catch (error) {
          entry.holds--;
          diagnostics.push({
            code: 'BAD_IMAGE',
            where: `${file}: ${surface.name}`,
            message: messageOf(error),
          });
        }
      }),
    );
    return looks;
  }

  /**
   * The image files {@link looks} would read for these surfaces (those that exist), without
   * reading them: what a reader by ranges fetches ahead.
   */
  async imagePaths(surfaces: readonly MD3Surface[], skin: Skin | undefined): Promise<string[]> {
    const library = await this.shaders();
    const paths = new Set<string>();
    for (const surface of surfaces) {
      const found = surfaceImage(library, skin, surface, '', (p) => this.vfs.has(p));
      if (found.found) paths.add(found.path);
    }
    return [...paths];
  }

  /** Frees every texture made (the players using them must be disposed, or not drawn again). */
  async dispose(): Promise<void> {
    const images = [...this.#s.images.values()];
    this.#s.images.clear();
    await Promise.allSettled(images.map((e) => e.loading));
    for (const entry of images) {
      if (entry.loaded === undefined) continue;
      entry.loaded.texture.dispose();
      this.vfs.budget.release('texturePixels', entry.pixels);
    }
  }
}

function lookOf(image: LoadedImage, material: SurfaceMaterial, path: string): SurfaceLook {
  const opaque = material.transparency === 'opaque';
  return {
    color: opaque ? image.opaqueColor : image.color,
    map: image.texture,
    image: path,
    transparency: material.transparency,
    ...(material.alphaTest === undefined ? {} : { alphaTest: material.alphaTest }),
    ...(material.alphaFunc === undefined ? {} : { alphaFunc: material.alphaFunc }),
    ...(material.blendFunc === undefined ? {} : { blendFunc: material.blendFunc }),
    doubleSided: material.cull === 'none',
  };
}
