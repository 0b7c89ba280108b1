/** Several scripts joined with the engine's precedence, and what a surface draws from them. */
import { asciiLower } from '../q3.js';
import { imageCandidates } from '../shader-path.js';
import { checkOptions, parseShaderScript, shaderLookupName } from './parse.js';
import type {
  ShaderDefinition,
  ShaderDiagnostic,
  ShaderLibrary,
  ShaderScriptOptions,
  ShaderStage,
  SurfaceMaterial,
} from './types.js';
import { MAX_SHADER_FILES } from './types.js';

class Library implements ShaderLibrary {
  readonly diagnostics: ShaderDiagnostic[] = [];
  readonly #byName = new Map<string, ShaderDefinition>();

  add(definition: ShaderDefinition): void {
    const winner = this.#byName.get(definition.name);
    if (winner === undefined) {
      this.#byName.set(definition.name, definition);
      return;
    }
    this.diagnostics.push({
      code: 'SHADOWED',
      file: definition.file,
      line: definition.line,
      message: `shader '${definition.name}' is hidden by its definition in ${winner.file || 'the same text'} line ${winner.line}`,
    });
  }

  get(name: string): ShaderDefinition | undefined {
    return name === '' ? undefined : this.#byName.get(shaderLookupName(name));
  }

  names(): string[] {
    return [...this.#byName.keys()];
  }
}

/** A script for {@link buildShaderLibrary}: its text, or why it could not be read. */
export type ShaderFile =
  | { readonly path: string; readonly text: string }
  | { readonly path: string; readonly unreadable: string };

/**
 * The shaders the engine can find among several scripts, with its precedence. Give the files in
 * the order the engine's FS_ListFiles("scripts", ".shader") lists them: the search path from
 * its highest priority down (the last pk3 in pak order first), each pk3's entries in its central
 * directory order. That list holds each path once, its first copy (FS_AddFileToList);
 * ScanAndLoadShaderFiles reads at most MAX_SHADER_FILES of it, joins them in reverse order, and
 * FindShaderInShaderText takes the first definition of a name in that text. So within one file
 * the first definition wins, and across files the one listed last: a lower-priority pak's
 * definition beats a higher one's, unless the higher pak replaces the whole file (same path).
 *
 * @example
 * const library = buildShaderLibrary([{ path: 'scripts/b.shader', text: b }, { path: 'scripts/a.shader', text: a }]);
 * library.get('models/players/x/hair.tga')?.file // 'scripts/a.shader' when both define it
 */
export function buildShaderLibrary(
  files: Iterable<ShaderFile>,
  options?: ShaderScriptOptions,
): ShaderLibrary {
  checkOptions(options);
  const library = new Library();
  const seen = new Set<string>();
  const listed: { path: string; text: string }[] = [];
  for (const file of files) {
    const { path } = file;
    const key = asciiLower(path);
    if ('unreadable' in file) {
      // The engine lists the file, fails to read it and goes on without it.
      seen.add(key);
      library.diagnostics.push({
        code: 'IGNORED_FILE',
        file: path,
        line: 1,
        message: `${path}: not read: ${file.unreadable}`,
      });
      continue;
    }
    const { text } = file;
    const reason = seen.has(key)
      ? 'listed twice: only the first is read'
      : listed.length === MAX_SHADER_FILES
        ? `past the engine's ${MAX_SHADER_FILES} shader files`
        : undefined;
    if (reason !== undefined) {
      library.diagnostics.push({
        code: 'IGNORED_FILE',
        file: path,
        line: 1,
        message: `${path}: ${reason}`,
      });
      continue;
    }
    seen.add(key);
    listed.push({ path, text });
  }
  const scripts = listed.map(({ path, text }) => parseShaderScript(text, path, options));
  // One push per diagnostic: a spread of ~150k arguments overflows the call stack.
  for (const script of scripts) for (const d of script.diagnostics) library.diagnostics.push(d);
  for (let i = scripts.length - 1; i >= 0; i--) {
    for (const definition of scripts[i].shaders) library.add(definition);
    if (scripts[i].endsIndex) break;
  }
  return library;
}

/** True for a stage image that is no file: $whiteimage, $lightmap, and internal "*" images. */
function isBuiltinImage(map: string): boolean {
  return map.startsWith('$') || map.startsWith('*');
}

/**
 * How the engine draws a surface with this shader, reduced to what a toon renderer needs: an
 * image, and from the first stage its blending or alpha test. The image is that of the first
 * stage drawn like a model skin: on the model's texture coordinates (no tcGen but texture) and
 * lit (rgbGen lightingDiffuse, as the implicit shader is); failing that, the first on the model's
 * coordinates, then the first that draws an image file at all. $lightmap (white on a model),
 * $whiteimage, "*" internal images and videoMap stages never count. Many Quake 3 player shaders
 * put an effect (an environment map, scrolling fire) in stage 0 and the skin above it: the skin
 * is what a toon renderer wants. With no definition, the implicit shader R_FindShader makes for a model: the image
 * at the shader's own name (extension fallbacks), opaque, back faces culled. '' and a failing
 * definition give the engine's default shader: no image. Where none of `imageCandidates` exists,
 * the engine draws the default shader too (R_FindImageFile fails, and with it ParseStage or the
 * implicit shader): this module sees no files, so that check is the caller's.
 *
 * @example
 * surfaceMaterial(undefined, 'models\\players\\sarge\\band.tga')
 * // { image: 'models/players/sarge/band.tga', transparency: 'opaque', cull: 'front', defined: false, ... }
 */
export function surfaceMaterial(
  library: ShaderLibrary | undefined,
  shaderName: string,
): SurfaceMaterial {
  const definition = library?.get(shaderName);
  if (definition === undefined) {
    const candidates = imageCandidates(shaderName);
    return {
      image: candidates[0],
      imageCandidates: candidates,
      transparency: 'opaque',
      cull: 'front',
      defined: false,
    };
  }
  if (definition.failure !== undefined) {
    return {
      image: undefined,
      imageCandidates: [],
      transparency: 'opaque',
      cull: 'front',
      defined: true,
      failure: definition.failure,
    };
  }
  // FinishShader keeps stages up to the first without an image.
  const end = definition.stages.findIndex((s) => s.map === undefined && s.videoMap === undefined);
  const stages = end < 0 ? definition.stages : definition.stages.slice(0, end);
  const drawn = stages.filter(
    (s) => s.map !== undefined && s.videoMap === undefined && !isBuiltinImage(s.map),
  );
  const rank = (s: ShaderStage): number =>
    (s.tcGen === undefined || s.tcGen === 'texture' ? 2 : 0) +
    (s.rgbGen === 'lightingDiffuse' ? 1 : 0);
  const shown = drawn.reduce<ShaderStage | undefined>(
    (best, s) => (best === undefined || rank(s) > rank(best) ? s : best),
    undefined,
  );
  const candidates = shown?.map === undefined ? [] : imageCandidates(shown.map);
  const first = stages[0];
  const alpha = first?.alphaFunc;
  return {
    image: candidates[0],
    imageCandidates: candidates,
    transparency: first?.blendFunc ? 'blend' : alpha ? 'alphaTest' : 'opaque',
    ...(alpha && { alphaFunc: alpha, alphaTest: alpha === 'GT0' ? 0 : 0.5 }),
    ...(first?.blendFunc && { blendFunc: first.blendFunc }),
    cull: definition.cull,
    defined: true,
  };
}
