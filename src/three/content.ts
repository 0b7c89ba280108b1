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

/**
 * Images, shader scripts and textures read from one VirtualFS, each once: share one between
 * the parts (and players) shown from the same content, and dispose it with them.
 */
export class ContentCache {
  readonly vfs: VirtualFS;
  readonly #decoder: ImageDecoder;
  readonly #images = new Map<string, Promise<LoadedImage>>();
  #shaders: Promise<ShaderLibrary> | undefined;
  #catalogue: { generation: number; catalogue: Catalogue } | undefined;

  constructor(vfs: VirtualFS, options: ContentOptions = {}) {
    this.vfs = vfs;
    this.#decoder = options.decoder ?? browserImageDecoder;
  }

  /**
   * What the content holds (players, skins, models), built once for what is mounted now (again
   * only after the VFS mounts more).
   */
  catalogue(): Catalogue {
    const generation = this.vfs.generation;
    if (!this.#catalogue || this.#catalogue.generation !== generation) {
      this.#catalogue = { generation, catalogue: catalogue(this.vfs) };
    }
    return this.#catalogue.catalogue;
  }

  /**
   * Every `scripts/*.shader`, as the engine reads them all at start-up (ScanAndLoadShaderFiles):
   * a skin's path names a script's shader more often than an image.
   */
  shaders(): Promise<ShaderLibrary> {
    this.#shaders ??= (async () => {
      return buildShaderLibrary(await readShaderScripts(this.vfs));
    })();
    // A failure is not kept: the next call tries again.
    this.#shaders.catch(() => {
      this.#shaders = undefined;
    });
    return this.#shaders;
  }

  /**
   * The texture and average colour of an image file, its pixels counted against the budget's
   * `texturePixels` before it is decoded (rejects with ImageError, VFSError, PK3Error or
   * BudgetError; a failure is not kept, so a later call tries again).
   */
  image(path: string): Promise<LoadedImage> {
    let image = this.#images.get(path);
    if (!image) {
      image = (async () => {
        const bytes = await this.vfs.read(path);
        const kind = imageKind(path, bytes);
        let pixels = 0;
        if (kind !== undefined) {
          const { width, height } = imageDimensions(bytes, kind, path);
          checkImageSize({ width, height }, {}, path, kind);
          this.vfs.budget.charge('texturePixels', width * height, path);
          pixels = width * height;
        }
        let decoded: DecodedImage;
        try {
          decoded = await decodeImage(bytes, path, this.#decoder);
        } catch (error) {
          this.vfs.budget.release('texturePixels', pixels);
          throw error;
        }
        const { data, width, height } = decoded;
        return {
          texture: imageTexture(decoded, { name: path }),
          color: averageColor(data, width, height),
          opaqueColor: averageColor(data, width, height, { ignoreAlpha: true }),
        };
      })();
      this.#images.set(path, image);
      const kept = image;
      kept.catch(() => {
        if (this.#images.get(path) === kept) this.#images.delete(path);
      });
    }
    return image;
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
        try {
          const image = await this.image(path);
          looks.set(surface.name, lookOf(image, material, path));
        } catch (error) {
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
    const images = [...this.#images.values()];
    this.#images.clear();
    for (const result of await Promise.allSettled(images)) {
      if (result.status === 'fulfilled') result.value.texture.dispose();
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
