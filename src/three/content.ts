/**
 * Quake 3 content to three.js: the surfaces' looks (texture and average colour) found as the
 * engine finds them, from a skin or the model's own shader names, through shader scripts and
 * image extension fallbacks, over a VirtualFS.
 */
import type { Texture } from 'three';
import { type Catalogue, catalogue, resolveSurfaceShader } from '../formats/catalogue.js';
import { MD3ToonError, messageOf } from '../formats/error.js';
import { checkImageSize, type DecodedImage, imageDimensions, imageKind } from '../formats/image.js';
import type { MD3Surface } from '../formats/md3/types.js';
import {
  buildShaderLibrary,
  type ShaderFile,
  type ShaderLibrary,
  type SurfaceMaterial,
  surfaceMaterial,
} from '../formats/shader-script.js';
import type { Skin } from '../formats/skin.js';
import type { VirtualFS } from '../formats/vfs.js';
import { averageColor, type RGB } from '../toon/ramp.js';
import type { SurfaceLook } from './md3-object.js';
import { browserImageDecoder, decodeImage, type ImageDecoder, imageTexture } from './textures.js';

/** Something about the content that is not as the engine expects; it still loads. */
export interface ContentDiagnostic {
  code:
    | 'NO_SHADER'
    | 'MISSING_IMAGE'
    | 'BAD_IMAGE'
    | 'BAD_SKIN'
    | 'MISSING_SKIN'
    | 'NO_SKIN_FILES'
    | 'NO_ANIMATION_CFG'
    | 'BAD_ANIMATION_CFG'
    | 'BAD_LOD'
    | 'MISSING_TAG'
    /** A player's weapon (the weapon setting) or its barrel that does not load. */
    | 'BAD_WEAPON'
    | 'SHADER_SCRIPT';
  /** The file (or `file: surface`) concerned. */
  where: string;
  message: string;
}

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
      const paths = this.vfs.list('scripts/').filter((p) => p.endsWith('.shader'));
      const budget = this.vfs.budget;
      // A script that cannot be read (a bad CRC, say) or would pass the shader text budget is
      // left out with a diagnostic; the others stay, as the engine drops one file and carries on.
      // One at a time, each counted before it is read: past the budget nothing more is inflated.
      const files: ShaderFile[] = [];
      for (const path of paths) {
        try {
          const size = this.vfs.size(path);
          if (size !== undefined) budget.charge('shaderText', size, path);
          const text = await this.vfs.readText(path);
          if (size === undefined) budget.charge('shaderText', text.length, path);
          files.push({ path, text });
        } catch (error) {
          if (!(error instanceof MD3ToonError)) throw error;
          files.push({ path, unreadable: error.detail });
        }
      }
      return buildShaderLibrary(files);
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
        const where = `${file}: ${surface.name}`;
        const shader = resolveSurfaceShader(skin, surface.name, surface.shaders[0]?.name);
        if (shader === undefined) {
          diagnostics.push({
            code: 'NO_SHADER',
            where,
            message: `${where}: ${skin ? 'the skin has no shader for this surface' : 'no shader name'}; the engine draws its default shader`,
          });
          return;
        }
        const material = surfaceMaterial(library, shader);
        const path = this.#imageOf(material);
        if (path === undefined) {
          diagnostics.push({
            code: 'MISSING_IMAGE',
            where,
            message: `${where}: shader "${shader}"${material.defined ? ' (a shader script)' : ''}: no image ${material.imageCandidates.slice(0, 4).join(', ') || '(none named)'}`,
          });
          return;
        }
        try {
          const image = await this.image(path);
          looks.set(surface.name, lookOf(image, material, path));
        } catch (error) {
          diagnostics.push({
            code: 'BAD_IMAGE',
            where,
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
      const shader = resolveSurfaceShader(skin, surface.name, surface.shaders[0]?.name);
      const path =
        shader === undefined ? undefined : this.#imageOf(surfaceMaterial(library, shader));
      if (path !== undefined) paths.add(path);
    }
    return [...paths];
  }

  #imageOf(material: SurfaceMaterial): string | undefined {
    return material.imageCandidates.find((p) => this.vfs.has(p));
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
