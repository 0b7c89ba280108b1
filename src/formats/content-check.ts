/**
 * What the renderer and `md3-toon inspect` both check of some content, without drawing it: the
 * image each surface is drawn with (the skin's or the model's shader, through the shader
 * scripts, as R_AddMD3Surfaces and R_FindShader find it), and the tags a player's parts are
 * joined on. Pure: a file test (`has`) stands for the content.
 */
import { type PlayerPart, resolveSurfaceShader } from './catalogue.js';
import { MD3ToonError } from './error.js';
import type { MD3Model, MD3Surface } from './md3/types.js';
import {
  type ShaderFile,
  type ShaderLibrary,
  type SurfaceMaterial,
  surfaceMaterial,
} from './shader-script.js';
import type { Skin } from './skin.js';
import type { VirtualFS } from './vfs.js';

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

/** A surface's image as found: its shader, how it draws, and the file; or why there is none. */
export type SurfaceImage =
  | { found: true; shader: string; material: SurfaceMaterial; path: string }
  | { found: false; diagnostic: ContentDiagnostic };

/**
 * The image file `surface` of `file` is drawn with under `skin` (or its own shader without one):
 * the first of the material's candidates that `has` says exists. Where there is none, the
 * engine draws its default shader, and the diagnostic says why: `NO_SHADER` (no skin entry or no
 * name) or `MISSING_IMAGE` (naming the first candidates looked for).
 *
 * @example
 * const image = surfaceImage(library, skin, model.surfaces[0], 'models/players/sarge/upper.md3', (p) => vfs.has(p));
 * if (!image.found) console.warn(image.diagnostic.message);
 */
export function surfaceImage(
  library: ShaderLibrary | undefined,
  skin: Skin | undefined,
  surface: Pick<MD3Surface, 'name' | 'shaders'>,
  file: string,
  has: (path: string) => boolean,
): SurfaceImage {
  const where = `${file}: ${surface.name}`;
  const shader = resolveSurfaceShader(skin, surface.name, surface.shaders[0]?.name);
  if (shader === undefined) {
    return {
      found: false,
      diagnostic: {
        code: 'NO_SHADER',
        where,
        message: `${where}: ${skin ? 'the skin has no shader for this surface' : 'no shader name'}; the engine draws its default shader`,
      },
    };
  }
  const material = surfaceMaterial(library, shader);
  const path = material.imageCandidates.find(has);
  if (path === undefined) {
    return {
      found: false,
      diagnostic: {
        code: 'MISSING_IMAGE',
        where,
        message: `${where}: shader "${shader}"${material.defined ? ' (a shader script)' : ''}: no image ${material.imageCandidates.slice(0, 4).join(', ') || '(none named)'}`,
      },
    };
  }
  return { found: true, shader, material, path };
}

/** The tags each part of a player must have: what the next part, and the weapon, sit on. */
export const PLAYER_PART_TAGS: Readonly<Record<PlayerPart, readonly string[]>> = {
  lower: ['tag_torso'],
  upper: ['tag_head', 'tag_weapon'],
  head: [],
};

/**
 * The attachment tags `models` (a part's level 0 and LODs, read from `files`) lack, compared
 * case and all as R_GetTag does with strcmp.
 */
export function missingPartTags(
  part: PlayerPart,
  files: readonly string[],
  models: readonly MD3Model[],
): ContentDiagnostic[] {
  const found: ContentDiagnostic[] = [];
  models.forEach((model, i) => {
    for (const tag of PLAYER_PART_TAGS[part]) {
      if (!model.tags.names.includes(tag)) {
        found.push({
          code: 'MISSING_TAG',
          where: files[i],
          message: `${files[i]}: no ${tag}; what sits on it stays at the part's origin`,
        });
      }
    }
  });
  return found;
}

/**
 * Every `scripts/*.shader` of the content, as the engine reads them all at start-up
 * (ScanAndLoadShaderFiles), for `buildShaderLibrary`. A script that cannot be read (a bad CRC,
 * say) or would pass the budget's shader text is listed as unreadable, and the others stay, as
 * the engine drops one file and carries on. One at a time, each counted before it is read: past
 * the budget nothing more is inflated.
 */
export async function readShaderScripts(vfs: VirtualFS): Promise<ShaderFile[]> {
  const paths = vfs.list('scripts/').filter((p) => p.endsWith('.shader'));
  const budget = vfs.budget;
  const files: ShaderFile[] = [];
  for (const path of paths) {
    try {
      const size = vfs.size(path);
      if (size !== undefined) budget.charge('shaderText', size, path);
      const text = await vfs.readText(path);
      if (size === undefined) budget.charge('shaderText', text.length, path);
      files.push({ path, text });
    } catch (error) {
      if (!(error instanceof MD3ToonError)) throw error;
      files.push({ path, unreadable: error.detail });
    }
  }
  return files;
}
