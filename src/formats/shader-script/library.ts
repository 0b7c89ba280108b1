/** Several scripts joined with the engine's precedence, and what a surface draws from them. */
import { asciiLower } from '../q3.js';
import { imageCandidates } from '../shader-path.js';
import { checkOptions, type IndexedScript, indexShaderScript, shaderLookupName } from './parse.js';
import type {
  ShaderDefinition,
  ShaderDiagnostic,
  ShaderLibrary,
  ShaderScriptOptions,
  ShaderStage,
  SurfaceMaterial,
} from './types.js';
import { MAX_SHADER_FILES } from './types.js';

/** SHADOWED diagnostics kept; past this, one more says how many there were. */
const MAX_SHADOWED = 1000;

class Library implements ShaderLibrary {
  /** The library's own diagnostics (files left out), before the scripts'. */
  readonly #own: ShaderDiagnostic[] = [];
  readonly #shadowed: ShaderDiagnostic[] = [];
  #moreShadowed = 0;
  readonly #scripts: IndexedScript[] = [];
  readonly #byName = new Map<string, { script: IndexedScript; index: number }>();

  report(diagnostic: ShaderDiagnostic): void {
    this.#own.push(diagnostic);
  }

  addScript(script: IndexedScript): void {
    this.#scripts.push(script);
  }

  add(script: IndexedScript, index: number): void {
    const shader = script.shaders[index];
    const winner = this.#byName.get(shader.name);
    if (winner === undefined) {
      this.#byName.set(shader.name, { script, index });
      return;
    }
    if (this.#shadowed.length === MAX_SHADOWED) {
      this.#moreShadowed++;
      return;
    }
    const first = winner.script.shaders[winner.index];
    this.#shadowed.push({
      code: 'SHADOWED',
      file: shader.file,
      line: shader.line,
      message: `shader '${shader.name}' is hidden by its definition in ${first.file || 'the same text'} line ${first.line}`,
    });
  }

  get(name: string): ShaderDefinition | undefined {
    if (name === '') return undefined;
    const found = this.#byName.get(shaderLookupName(name));
    return found?.script.define(found.index);
  }

  names(): string[] {
    return [...this.#byName.keys()];
  }

  /** The files left out, each script's (its definitions' as they are read), then the shadowed. */
  get diagnostics(): readonly ShaderDiagnostic[] {
    const all = [...this.#own];
    for (const script of this.#scripts) for (const d of script.diagnostics) all.push(d);
    for (const d of this.#shadowed) all.push(d);
    if (this.#moreShadowed > 0) {
      const last = this.#shadowed[this.#shadowed.length - 1];
      all.push({
        code: 'SHADOWED',
        file: last.file,
        line: last.line,
        message: `and ${this.#moreShadowed} more shaders hidden by earlier definitions (not listed)`,
      });
    }
    return all;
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
      library.report({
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
      library.report({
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
  // Each script's names are indexed now; a definition is read when a surface asks for it.
  const scripts = listed.map(({ path, text }) => indexShaderScript(text, path, options));
  for (const script of scripts) library.addScript(script);
  for (let i = scripts.length - 1; i >= 0; i--) {
    const script = scripts[i];
    for (let k = 0; k < script.shaders.length; k++) library.add(script, k);
    if (script.endsIndex) break;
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
