/** Limits, options, diagnostic codes and the shapes a shader script is read into. */
/** tr_local.h: stages one shader may have; the ninth makes ParseShader fail. */
export const MAX_SHADER_STAGES = 8;
/** tr_local.h: deformVertexes lines kept per shader; later ones are skipped with a warning. */
export const MAX_SHADER_DEFORMS = 3;
/** tr_local.h: tcMod lines per stage; the fifth is an ERR_DROP in the engine. */
export const TR_MAX_TEXMODS = 4;
/** tr_local.h: images one animMap keeps; the rest are ignored with a warning. */
export const MAX_IMAGE_ANIMATIONS = 8;
/** tr_shader.c: shader files ScanAndLoadShaderFiles reads; later ones in its list are ignored. */
export const MAX_SHADER_FILES = 4096;
/** q_shared.h: COM_ParseExt keeps the first MAX_TOKEN_CHARS - 1 characters of a token. */
export const MAX_TOKEN_CHARS = 1024;

/** Limits that keep hostile input bounded. The engine has none of these. */
export interface ShaderScriptOptions {
  /** Longest script read, in characters; a longer one is ignored (FILE_TOO_LONG). */
  maxLength?: number;
  /** Most definitions read from one script; later ones are dropped (TOO_MANY_SHADERS). */
  maxShaders?: number;
}

/** Defaults of {@link ShaderScriptOptions}: far above any real script (Quake 3's largest, sfx.shader, is ~120 KB). */
export const SHADER_SCRIPT_DEFAULTS: Required<ShaderScriptOptions> = Object.freeze({
  maxLength: 8 * 1024 * 1024,
  maxShaders: 16384,
});

/** Stable codes of {@link ShaderDiagnostic}: match on these, not on messages. */
export type ShaderDiagnosticCode =
  /** A name not followed by a lone "{": the engine ignores the whole file. */
  | 'MISSING_OPEN_BRACE'
  /** A block never closed: the engine ignores the whole file. */
  | 'MISSING_CLOSE_BRACE'
  /** A keyword ParseShader or ParseStage does not know: the shader becomes the default shader. */
  | 'UNKNOWN_KEYWORD'
  /** A ninth stage: the shader becomes the default shader. */
  | 'TOO_MANY_STAGES'
  /** No stage and neither sky nor fog: the shader becomes the default shader. */
  | 'NO_STAGES'
  /** A value missing from its line; fatal to the shader where the engine's parser says so. */
  | 'MISSING_VALUE'
  /** A value the engine rejects or replaces (blend mode, alphaFunc, cull, waveform...). */
  | 'BAD_VALUE'
  /** More than the engine keeps (animMap images, deforms, tcMods): ignored or fatal. */
  | 'TOO_MANY_VALUES'
  /** A NUL (the engine's text ends there) or a non-ASCII character (white space to the engine). */
  | 'INVALID_CHARACTER'
  /** A comment or quote open at the end of the file, which the engine's joined text runs past. */
  | 'UNTERMINATED'
  /** An empty quoted shader name, where the engine's index of names (all files) stops. */
  | 'EMPTY_NAME'
  /** A name R_FindShader can never ask for: 64 characters or more, or with an extension. */
  | 'UNREACHABLE_NAME'
  /** A definition hidden by an earlier one of the same name in the engine's text. */
  | 'SHADOWED'
  /**
   * A script path given twice, or past the engine's MAX_SHADER_FILES (only the first is read), or
   * one that could not be read (a bad CRC, say): its shaders are left out, the others stay.
   */
  | 'IGNORED_FILE'
  /** Past {@link ShaderScriptOptions.maxLength}: the file is ignored. */
  | 'FILE_TOO_LONG'
  /** Past {@link ShaderScriptOptions.maxShaders}, or input so tangled it costs too much to read. */
  | 'TOO_MANY_SHADERS';

/** A warning the engine would print (or a limit of this reader), and where. */
export interface ShaderDiagnostic {
  readonly code: ShaderDiagnosticCode;
  /** The script's path as given; '' when none was. */
  readonly file: string;
  /** 1-based line ("\n", "\r\n" and a lone "\r" each end one). */
  readonly line: number;
  readonly message: string;
}

/** The blend factors ParseStage accepts (NameToSrcBlendMode, NameToDstBlendMode). */
export type BlendFactor =
  | 'GL_ONE'
  | 'GL_ZERO'
  | 'GL_DST_COLOR'
  | 'GL_ONE_MINUS_DST_COLOR'
  | 'GL_SRC_ALPHA'
  | 'GL_ONE_MINUS_SRC_ALPHA'
  | 'GL_DST_ALPHA'
  | 'GL_ONE_MINUS_DST_ALPHA'
  | 'GL_SRC_ALPHA_SATURATE'
  | 'GL_SRC_COLOR'
  | 'GL_ONE_MINUS_SRC_COLOR';

export type AlphaFunc = 'GT0' | 'LT128' | 'GE128';
export type CullMode = 'front' | 'back' | 'none';

/** One `{ ... }` stage of a shader, as the engine ends up with it. */
export interface ShaderStage {
  /**
   * The stage's first image as written: from `map`, `clampMap` or the first of `animMap`
   * (the last of them wins, as each overwrites the engine's image[0]). '$whiteimage' and
   * '$lightmap' are lowercased; a model's $lightmap is white (LIGHTMAP_NONE).
   */
  readonly map?: string;
  /** True when `map` came from `clampMap`. */
  readonly clampMap?: boolean;
  readonly animMap?: { readonly frequency: number; readonly maps: readonly string[] };
  /** A cinematic name; the stage then draws no image file. */
  readonly videoMap?: string;
  /**
   * Blend factors after the engine's rules: add = GL_ONE GL_ONE, filter = GL_DST_COLOR GL_ZERO,
   * blend = GL_SRC_ALPHA GL_ONE_MINUS_SRC_ALPHA, unknown names become GL_ONE, and GL_ONE GL_ZERO
   * means no blending (undefined here).
   */
  readonly blendFunc?: readonly [src: BlendFactor, dst: BlendFactor];
  readonly alphaFunc?: AlphaFunc;
  /** Whether the stage writes depth: true unless blended without an explicit `depthWrite`. */
  readonly depthWrite: boolean;
  /**
   * rgbGen as the engine spells it ('lightingDiffuse', 'identity', 'wave', 'const'...); undefined
   * when absent, where the engine uses identityLighting, or identity for a blend whose source
   * factor is not GL_ONE or GL_SRC_ALPHA.
   */
  readonly rgbGen?: string;
  readonly alphaGen?: string;
  /** 'environment', 'lightmap', 'texture' or 'vector'. */
  readonly tcGen?: string;
  /** Each tcMod line's tokens after the keyword, joined by one space. */
  readonly tcMod: readonly string[];
}

/** One shader definition of a script. */
export interface ShaderDefinition {
  /** The name as written, ASCII-lowercased: what R_FindShader compares (Q_stricmp). */
  readonly name: string;
  readonly file: string;
  /** 1-based line of the name. */
  readonly line: number;
  /** 'front' (the default: back faces culled), 'back', or 'none' (two-sided). */
  readonly cull: CullMode;
  /** The `sort` value: a keyword as the engine spells it ('seeThrough', 'additive'...) or a number. */
  readonly sort?: string;
  /** surfaceParm values, lowercased, in order. */
  readonly surfaceParms: readonly string[];
  /** `nopicmip` or `nomipmaps`. */
  readonly nopicmip: boolean;
  readonly stages: readonly ShaderStage[];
  /** Each deformVertexes line's tokens the engine read, joined by one space. */
  readonly deforms: readonly string[];
  /**
   * Why ParseShader fails on this definition, where the engine draws its default shader instead;
   * undefined when it succeeds. The fields above hold what was read up to the failure.
   */
  readonly failure?: string;
}

/** What {@link parseShaderScript} read from one file. */
export interface ShaderScript {
  /** Definitions in file order, duplicates kept; empty when the engine ignores the file. */
  readonly shaders: readonly ShaderDefinition[];
  readonly diagnostics: readonly ShaderDiagnostic[];
  /** True when ScanAndLoadShaderFiles drops the whole file (brace errors, or FILE_TOO_LONG here). */
  readonly ignored: boolean;
  /**
   * True when an empty quoted name ends the engine's index of names here: no definition after it,
   * in this file or any later in the engine's text, is ever found.
   */
  readonly endsIndex: boolean;
}

/** Every definition the engine can find, by name. */
export interface ShaderLibrary {
  /**
   * The definition R_FindShader uses for a shader name as an MD3 or skin gives it (see
   * {@link shaderLookupName}), or undefined when no script defines it, where the engine uses
   * the implicit shader.
   */
  get(name: string): ShaderDefinition | undefined;
  /** The names found, lowercased, in the order of the engine's joined text. */
  names(): string[];
  readonly diagnostics: readonly ShaderDiagnostic[];
}

/** How a surface with a shader should be drawn, simplified for a toon renderer. */
export interface SurfaceMaterial {
  /** The image to draw, normalised: `imageCandidates[0]`; undefined for the default image or none. */
  readonly image: string | undefined;
  /** The paths the engine tries for that image, in order ({@link imageCandidates}). */
  readonly imageCandidates: readonly string[];
  /** From the first stage: blended when it has a blendFunc, else alpha-tested with an alphaFunc. */
  readonly transparency: 'opaque' | 'alphaTest' | 'blend';
  /** The first stage's alphaFunc: GT0 keeps alpha > 0, GE128 alpha >= 0.5, LT128 alpha < 0.5. */
  readonly alphaFunc?: AlphaFunc;
  /** The threshold of `alphaFunc`: 0 for GT0, 0.5 otherwise (qglAlphaFunc's reference values). */
  readonly alphaTest?: number;
  readonly blendFunc?: readonly [src: BlendFactor, dst: BlendFactor];
  readonly cull: CullMode;
  /** Whether a script defines the shader (true also when it fails and draws the default shader). */
  readonly defined: boolean;
  /** The definition's {@link ShaderDefinition.failure}, where the engine draws its default image. */
  readonly failure?: string;
}
