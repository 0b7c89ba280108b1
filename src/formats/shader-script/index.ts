/**
 * Quake 3 shader scripts (scripts/*.shader) as ioquake3's renderergl1 reads them
 * (code/renderergl1/tr_shader.c): ScanAndLoadShaderFiles checks each file's braces, joins the
 * files into one text and strips its comments (COM_Compress); R_FindShader takes the first
 * definition of a name in that text (FindShaderInShaderText), and ParseShader / ParseStage read
 * it. The engine never stops on bad content: it drops a whole file, or draws one shader with its
 * default shader, and prints a warning. So does this module, returning each warning as a
 * {@link ShaderDiagnostic}; it throws only when called wrongly.
 */
export { buildShaderLibrary, type ShaderFile, surfaceMaterial } from './library.js';
export {
  type IndexedScript,
  type IndexedShader,
  indexShaderScript,
  parseShaderScript,
  shaderLookupName,
} from './parse.js';
export type {
  AlphaFunc,
  BlendFactor,
  CullMode,
  ShaderDefinition,
  ShaderDiagnostic,
  ShaderDiagnosticCode,
  ShaderLibrary,
  ShaderScript,
  ShaderScriptOptions,
  ShaderStage,
  SurfaceMaterial,
} from './types.js';
export {
  MAX_IMAGE_ANIMATIONS,
  MAX_SHADER_DEFORMS,
  MAX_SHADER_FILES,
  MAX_SHADER_STAGES,
  MAX_TOKEN_CHARS,
  SHADER_SCRIPT_DEFAULTS,
  TR_MAX_TEXMODS,
} from './types.js';
