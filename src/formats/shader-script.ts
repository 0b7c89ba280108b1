/**
 * Quake 3 shader scripts (scripts/*.shader) as ioquake3's renderergl1 reads them
 * (code/renderergl1/tr_shader.c): ScanAndLoadShaderFiles checks each file's braces, joins the
 * files into one text and strips its comments (COM_Compress); R_FindShader takes the first
 * definition of a name in that text (FindShaderInShaderText), and ParseShader / ParseStage read
 * it. The engine never stops on bad content: it drops a whole file, or draws one shader with its
 * default shader, and prints a warning. So does this module, returning each warning as a
 * {@link ShaderDiagnostic}; it throws only when called wrongly.
 */
import { asciiLower, MAX_QPATH } from './q3.js';
import { imageCandidates } from './shader-path.js';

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
  /** A script path given twice, or past the engine's MAX_SHADER_FILES: only the first is read. */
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

/** A case-insensitive keyword table (Q_stricmp) mapping to the engine's spelling. */
function keywords<T extends string>(spaced: string): ReadonlyMap<string, T> {
  return new Map(spaced.split(' ').map((w) => [asciiLower(w), w as T]));
}

const GL = 'GL_ONE GL_ZERO GL_SRC_ALPHA GL_ONE_MINUS_SRC_ALPHA GL_DST_ALPHA GL_ONE_MINUS_DST_ALPHA';
const SRC_FACTORS = keywords<BlendFactor>(
  `${GL} GL_DST_COLOR GL_ONE_MINUS_DST_COLOR GL_SRC_ALPHA_SATURATE`,
);
const DST_FACTORS = keywords<BlendFactor>(`${GL} GL_SRC_COLOR GL_ONE_MINUS_SRC_COLOR`);
const BLEND_SHORTHANDS: ReadonlyMap<string, readonly [BlendFactor, BlendFactor]> = new Map([
  ['add', ['GL_ONE', 'GL_ONE']],
  ['filter', ['GL_DST_COLOR', 'GL_ZERO']],
  ['blend', ['GL_SRC_ALPHA', 'GL_ONE_MINUS_SRC_ALPHA']],
]);
const ALPHA_FUNCS = keywords<AlphaFunc>('GT0 LT128 GE128');
const GEN_FUNCS = keywords('sin square triangle sawtooth inversesawtooth noise');
const COLOR_GENS = 'identity entity oneMinusEntity vertex oneMinusVertex';
const RGB_GENS = keywords(`${COLOR_GENS} identityLighting exactVertex lightingDiffuse`);
const ALPHA_GENS = keywords(`${COLOR_GENS} lightingSpecular`);
const SORTS = keywords('portal sky opaque decal seeThrough banner additive nearest underwater');
/** ParseTexMod's subtypes and how many values each takes (stretch: a function name and four). */
const TC_MODS: Readonly<Record<string, number>> = {
  turb: 4,
  scale: 2,
  scroll: 2,
  stretch: 5,
  transform: 6,
  rotate: 1,
  entitytranslate: 0,
};
/** Characters of ParseStage's tcMod buffer (char buffer[1024], Q_strcat). */
const TCMOD_BUFFER = 1023;
/** Token reads allowed per character of compressed text, against input that makes parses overlap. */
const READS_PER_CHAR = 4;
const READS_BASE = 65536;

/** Finds `word` in a {@link keywords} table as Q_stricmp does. */
function pick<T extends string>(table: ReadonlyMap<string, T>, word: string): T | undefined {
  return table.get(asciiLower(word));
}

/** C's atof, for the values the engine reads with it (0 where nothing parses). */
function atof(token: string): number {
  const v = Number.parseFloat(token);
  return Number.isNaN(v) ? 0 : v;
}

/** White space to COM_ParseExt: control characters, space, and (as a signed char) bytes >= 0x80. */
function isSpace(c: number): boolean {
  return c <= 0x20 || c >= 0x80;
}

/** Start offsets of each line of `text`. */
function lineStarts(text: string): number[] {
  const starts = [0];
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (c === 0x0a || (c === 0x0d && text.charCodeAt(i + 1) !== 0x0a)) starts.push(i + 1);
  }
  return starts;
}

/** The last index whose value is <= `value` in the ascending `values`. */
function floorIndex(values: readonly number[], value: number): number {
  let lo = 0;
  let hi = values.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (values[mid] <= value) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

interface Compressed {
  readonly text: string;
  /** Output offsets from which output offset + (segIn - segOut) is the input offset. */
  readonly segOut: number[];
  readonly segIn: number[];
  /** Input offset of a block comment or quote still open at the end, or -1. */
  readonly open: number;
  readonly openKind: 'comment' | 'quote' | undefined;
}

/** Characters that end a plain run in COM_Compress: white space, "/" and the quote. */
const SPECIAL = new Uint8Array(128);
for (const c of [0x09, 0x0a, 0x0d, 0x20, 0x22, 0x2f]) SPECIAL[c] = 1;

/**
 * COM_Compress: drops // and block comments (a block comment leaves no space behind, so
 * "a/&#42;x&#42;/b" is one word), turns each run of white space into one space or one newline, and
 * copies quoted text as it is. Keeps a map from output offsets back to input offsets.
 */
function compress(text: string): Compressed {
  const out = new Uint16Array(text.length);
  const segOut: number[] = [];
  const segIn: number[] = [];
  let n = 0;
  let delta = -1;
  let newline = false;
  let white = false;
  let open = -1;
  let openKind: Compressed['openKind'];
  const put = (code: number, from: number): void => {
    if (from - n !== delta) {
      delta = from - n;
      segOut.push(n);
      segIn.push(from);
    }
    out[n++] = code;
  };
  let i = 0;
  while (i < text.length) {
    const c = text.charCodeAt(i);
    const next = text.charCodeAt(i + 1);
    if (c === 0x2f && next === 0x2f) {
      while (i < text.length && text.charCodeAt(i) !== 0x0a) i++;
    } else if (c === 0x2f && next === 0x2a) {
      // As in the engine, the scan starts at the "/", so "/*/" is a whole comment.
      const start = i;
      while (i < text.length && !(text.charCodeAt(i) === 0x2a && text.charCodeAt(i + 1) === 0x2f))
        i++;
      if (i < text.length) i += 2;
      else [open, openKind] = [start, 'comment'];
    } else if (c === 0x0a || c === 0x0d || c === 0x20 || c === 0x09) {
      if (c === 0x0a || c === 0x0d) newline = true;
      else white = true;
      i++;
    } else {
      // The separator maps to the character before the token, so one space costs no segment.
      if (newline || white) put(newline ? 0x0a : 0x20, i - 1);
      newline = white = false;
      const at = i;
      put(c, i++);
      if (c === 0x22) {
        while (i < text.length && text.charCodeAt(i) !== 0x22) out[n++] = text.charCodeAt(i++);
        if (i < text.length) out[n++] = text.charCodeAt(i++);
        else [open, openKind] = [at, 'quote'];
      } else {
        for (let d = text.charCodeAt(i); i < text.length && !SPECIAL[d]; d = text.charCodeAt(++i)) {
          out[n++] = d;
        }
      }
    }
  }
  let packed = '';
  for (let k = 0; k < n; k += 8192) {
    packed += String.fromCharCode(...out.subarray(k, Math.min(n, k + 8192)));
  }
  return { text: packed, segOut, segIn, open, openKind };
}

/** A read position in a text, reading tokens as COM_ParseExt and lines as SkipRestOfLine. */
class Cursor {
  readonly text: string;
  /** Offset of the next character; -1 once a read ran off the end (the engine's NULL pointer). */
  pos = 0;
  /** Offset where the last token started. */
  tokenStart = 0;
  /** Token reads left before {@link exhausted}. */
  budget: number;

  constructor(text: string, budget = Number.POSITIVE_INFINITY) {
    this.text = text;
    this.budget = budget;
  }

  get ended(): boolean {
    return this.pos < 0;
  }

  get exhausted(): boolean {
    return this.budget <= 0;
  }

  /**
   * The next token, or '' at the end, at an empty quoted token, or (without `allowLineBreaks`) at
   * a line break, where the position still moves to the next token: a second such read takes
   * that token from the next line, as the engine's does.
   */
  next(allowLineBreaks: boolean): string {
    this.budget--;
    const t = this.text;
    let p = this.pos;
    if (p < 0) return '';
    let newlines = false;
    for (;;) {
      while (p < t.length && isSpace(t.charCodeAt(p))) {
        if (t.charCodeAt(p) === 0x0a) newlines = true;
        p++;
      }
      if (p >= t.length) {
        this.pos = -1;
        return '';
      }
      if (newlines && !allowLineBreaks) {
        this.pos = p;
        return '';
      }
      const c = t.charCodeAt(p);
      if (c === 0x2f && t.charCodeAt(p + 1) === 0x2f) {
        p += 2;
        while (p < t.length && t.charCodeAt(p) !== 0x0a) p++;
      } else if (c === 0x2f && t.charCodeAt(p + 1) === 0x2a) {
        p += 2;
        while (p < t.length && !(t.charCodeAt(p) === 0x2a && t.charCodeAt(p + 1) === 0x2f)) p++;
        if (p < t.length) p += 2;
      } else {
        break;
      }
    }
    this.tokenStart = p;
    let from = p;
    let to: number;
    if (t.charCodeAt(p) === 0x22) {
      from = ++p;
      while (p < t.length && t.charCodeAt(p) !== 0x22) p++;
      to = p;
      if (p < t.length) p++;
    } else {
      do p++;
      while (p < t.length && !isSpace(t.charCodeAt(p)));
      to = p;
    }
    this.pos = p;
    return t.slice(from, Math.min(to, from + MAX_TOKEN_CHARS - 1));
  }

  /** SkipRestOfLine: past the next newline character. */
  skipRestOfLine(): void {
    if (this.pos < 0 || this.pos >= this.text.length) return;
    const nl = this.text.indexOf('\n', this.pos);
    this.pos = nl < 0 ? this.text.length : nl + 1;
  }

  /** SkipBracedSection: false when the text ends first. Only one-character tokens count. */
  skipBracedSection(depth: number): boolean {
    do {
      const token = this.next(true);
      if (token === '{') depth++;
      else if (token === '}') depth--;
    } while (depth !== 0 && !this.ended);
    return depth === 0;
  }
}

/** Where the text of one script came from, to put lines on diagnostics. */
class Source {
  readonly file: string;
  readonly diagnostics: ShaderDiagnostic[] = [];
  readonly #starts: number[];

  constructor(text: string, file: string) {
    this.file = file;
    this.#starts = lineStarts(text);
  }

  line(offset: number): number {
    return floorIndex(this.#starts, offset) + 1;
  }

  report(code: ShaderDiagnosticCode, offset: number, message: string): void {
    this.diagnostics.push({ code, file: this.file, line: this.line(offset), message });
  }
}

interface StageDraft {
  map?: string;
  clampMap?: boolean;
  animMap?: { frequency: number; maps: string[] };
  videoMap?: string;
  blendFunc?: readonly [BlendFactor, BlendFactor];
  alphaFunc?: AlphaFunc;
  depthWrite: boolean;
  rgbGen?: string;
  alphaGen?: string;
  tcGen?: string;
  tcMod: string[];
}

interface ShaderDraft {
  name: string;
  file: string;
  line: number;
  cull: CullMode;
  sort?: string;
  surfaceParms: string[];
  nopicmip: boolean;
  stages: ShaderStage[];
  deforms: string[];
  failure?: string;
}

/** A shader's definition fails: the engine draws its default shader. */
class Reject {
  readonly code: ShaderDiagnosticCode;
  readonly message: string;
  constructor(code: ShaderDiagnosticCode, message: string) {
    this.code = code;
    this.message = message;
  }
}

/** ParseShader, ParseStage and their helpers, over compressed text. */
class DefinitionReader {
  readonly #cur: Cursor;
  readonly #source: Source;
  readonly #origin: (pos: number) => number;
  readonly #shader: ShaderDraft;
  #sky = false;

  constructor(cur: Cursor, source: Source, origin: (pos: number) => number, shader: ShaderDraft) {
    this.#cur = cur;
    this.#source = source;
    this.#origin = origin;
    this.#shader = shader;
  }

  /** Reads the definition; records a failure on the shader instead of throwing. */
  read(): void {
    try {
      this.#readShader();
    } catch (e) {
      if (!(e instanceof Reject)) throw e;
      this.#shader.failure = e.message;
      this.#report(e.code, `${e.message} (the engine draws its default shader)`);
    }
  }

  #report(code: ShaderDiagnosticCode, message: string): void {
    this.#source.report(code, this.#origin(this.#cur.tokenStart), message);
  }

  #warn(code: ShaderDiagnosticCode, message: string): void {
    this.#report(code, `shader '${this.#shader.name}': ${message}`);
  }

  #fail(code: ShaderDiagnosticCode, message: string): never {
    throw new Reject(code, `shader '${this.#shader.name}': ${message}`);
  }

  #token(allowLineBreaks: boolean): string {
    if (this.#cur.exhausted) this.#fail('TOO_MANY_SHADERS', 'too costly to read (tangled input)');
    return this.#cur.next(allowLineBreaks);
  }

  #arg(): string {
    return this.#token(false);
  }

  #readShader(): void {
    const shader = this.#shader;
    if (this.#token(true)[0] !== '{') this.#fail('MISSING_OPEN_BRACE', "expecting '{'");
    for (;;) {
      const token = this.#token(true);
      if (token === '') this.#fail('MISSING_CLOSE_BRACE', "no concluding '}'");
      if (token[0] === '}') break;
      if (token[0] === '{') {
        if (shader.stages.length >= MAX_SHADER_STAGES) {
          this.#fail('TOO_MANY_STAGES', `more than ${MAX_SHADER_STAGES} stages`);
        }
        shader.stages.push(this.#readStage());
        continue;
      }
      this.#globalKeyword(asciiLower(token), token);
    }
    if (shader.stages.length === 0 && !this.#sky && !shader.surfaceParms.includes('fog')) {
      this.#fail('NO_STAGES', 'no stages, and neither sky nor fog');
    }
  }

  #globalKeyword(key: string, token: string): void {
    const shader = this.#shader;
    if (key.startsWith('qer') || key === 'tesssize') {
      this.#cur.skipRestOfLine();
    } else if (key === 'q3map_sun' || key === 'q3map_sunext') {
      for (let i = 0; i < 6; i++) this.#arg();
      this.#cur.skipRestOfLine();
    } else if (key === 'deformvertexes') {
      this.#deform();
    } else if (key === 'clamptime' || key === 'light') {
      this.#arg();
    } else if (key.startsWith('q3map')) {
      this.#cur.skipRestOfLine();
    } else if (key === 'surfaceparm') {
      const parm = this.#arg();
      if (parm !== '') shader.surfaceParms.push(asciiLower(parm));
    } else if (key === 'nomipmaps' || key === 'nopicmip') {
      shader.nopicmip = true;
    } else if (key === 'polygonoffset' || key === 'entitymergable') {
      // Drawing details a toon renderer does without.
    } else if (key === 'fogparms') {
      if (!this.#vector(3)) this.#fail('BAD_VALUE', 'fogParms: expected ( r g b )');
      if (this.#arg() === '') this.#warn('MISSING_VALUE', "missing parm for 'fogParms'");
      else this.#cur.skipRestOfLine();
    } else if (key === 'portal') {
      shader.sort = 'portal';
    } else if (key === 'skyparms') {
      this.#sky = this.#arg() !== '' && this.#arg() !== '' && this.#arg() !== '';
      if (!this.#sky) this.#warn('MISSING_VALUE', "'skyParms' missing parameter");
    } else if (key === 'cull') {
      const value = this.#arg();
      const lower = asciiLower(value);
      if (value === '') this.#warn('MISSING_VALUE', 'missing cull parms');
      else if (lower === 'none' || lower === 'twosided' || lower === 'disable')
        shader.cull = 'none';
      else if (lower === 'back' || lower === 'backside' || lower === 'backsided')
        shader.cull = 'back';
      else this.#warn('BAD_VALUE', `invalid cull parm '${value}'`);
    } else if (key === 'sort') {
      const value = this.#arg();
      if (value === '') this.#warn('MISSING_VALUE', 'missing sort parameter');
      else shader.sort = pick(SORTS, value) ?? String(atof(value));
    } else {
      this.#fail('UNKNOWN_KEYWORD', `unknown general shader parameter '${token}'`);
    }
  }

  /** ParseDeform: records the subtype and the values the engine reads for it. */
  #deform(): void {
    const kind = this.#arg();
    if (kind === '') {
      this.#warn('MISSING_VALUE', 'missing deform parm');
      return;
    }
    if (this.#shader.deforms.length === MAX_SHADER_DEFORMS) {
      this.#warn('TOO_MANY_VALUES', `more than ${MAX_SHADER_DEFORMS} deformVertexes`);
      return;
    }
    const words = [kind];
    this.#shader.deforms.push(kind);
    const key = asciiLower(kind);
    const values = (n: number): boolean => {
      for (let i = 0; i < n; i++) {
        const v = this.#arg();
        if (v === '') {
          this.#warn('MISSING_VALUE', `missing deformVertexes ${kind} parm`);
          return false;
        }
        words.push(v);
      }
      return true;
    };
    if (key === 'bulge') values(3);
    else if (key === 'normal') values(2);
    else if (key === 'wave' || key === 'move') {
      if (values(key === 'wave' ? 1 : 3)) words.push(...this.#waveForm());
    } else if (
      key !== 'projectionshadow' &&
      key !== 'autosprite' &&
      key !== 'autosprite2' &&
      !key.startsWith('text')
    ) {
      this.#warn('BAD_VALUE', `unknown deformVertexes subtype '${kind}'`);
    }
    this.#shader.deforms[this.#shader.deforms.length - 1] = words.join(' ');
  }

  /** ParseWaveForm: function, base, amplitude, phase, frequency; stops at the first missing. */
  #waveForm(): string[] {
    const words: string[] = [];
    for (let i = 0; i < 5; i++) {
      const v = this.#arg();
      if (v === '') {
        this.#warn('MISSING_VALUE', 'missing waveform parm');
        break;
      }
      if (i === 0 && pick(GEN_FUNCS, v) === undefined) {
        this.#warn('BAD_VALUE', `invalid genfunc name '${v}' (the engine uses sin)`);
      }
      words.push(v);
    }
    return words;
  }

  /** ParseVector: "( a b c )" on one line, spaces required around the parentheses. */
  #vector(count: number): boolean {
    if (this.#arg() !== '(') return false;
    for (let i = 0; i < count; i++) if (this.#arg() === '') return false;
    return this.#arg() === ')';
  }

  #readStage(): ShaderStage {
    const stage: StageDraft = { depthWrite: true, tcMod: [] };
    let src: BlendFactor | undefined;
    let dst: BlendFactor | undefined;
    let depthExplicit = false;
    for (;;) {
      const token = this.#token(true);
      if (token === '') this.#fail('MISSING_CLOSE_BRACE', "no matching '}' for a stage");
      if (token[0] === '}') break;
      const key = asciiLower(token);
      if (key === 'map' || key === 'clampmap') {
        const path = this.#arg();
        if (path === '') this.#fail('MISSING_VALUE', `missing parameter for '${token}'`);
        const special = asciiLower(path);
        const builtin = key === 'map' && (special === '$whiteimage' || special === '$lightmap');
        stage.map = builtin ? special : path;
        stage.clampMap = key === 'clampmap' ? true : undefined;
      } else if (key === 'animmap') {
        this.#animMap(stage);
      } else if (key === 'videomap') {
        const name = this.#arg();
        if (name === '') this.#fail('MISSING_VALUE', "missing parameter for 'videoMap'");
        stage.videoMap = name;
      } else if (key === 'alphafunc') {
        const value = this.#arg();
        if (value === '') this.#fail('MISSING_VALUE', "missing parameter for 'alphaFunc'");
        stage.alphaFunc = pick(ALPHA_FUNCS, value);
        if (stage.alphaFunc === undefined) this.#warn('BAD_VALUE', `invalid alphaFunc '${value}'`);
      } else if (key === 'depthfunc') {
        const value = asciiLower(this.#arg());
        if (value === '') this.#fail('MISSING_VALUE', "missing parameter for 'depthfunc'");
        if (value !== 'lequal' && value !== 'equal') {
          this.#warn('BAD_VALUE', `unknown depthfunc '${value}'`);
        }
      } else if (key === 'detail') {
        // A detail stage stays unless r_detailTextures is 0 (its default is 1).
      } else if (key === 'blendfunc') {
        const first = this.#arg();
        if (first === '') {
          this.#warn('MISSING_VALUE', 'missing parm for blendFunc');
          continue;
        }
        const shorthand = BLEND_SHORTHANDS.get(asciiLower(first));
        if (shorthand !== undefined) {
          [src, dst] = shorthand;
        } else {
          src = this.#factor(SRC_FACTORS, first);
          const second = this.#arg();
          if (second === '') {
            this.#warn('MISSING_VALUE', 'missing parm for blendFunc');
            continue;
          }
          dst = this.#factor(DST_FACTORS, second);
        }
        if (!depthExplicit) stage.depthWrite = false;
      } else if (key === 'rgbgen' || key === 'alphagen') {
        this.#colorGen(stage, key === 'rgbgen');
      } else if (key === 'texgen' || key === 'tcgen') {
        this.#tcGen(stage);
      } else if (key === 'tcmod') {
        this.#tcMod(stage);
      } else if (key === 'depthwrite') {
        stage.depthWrite = true;
        depthExplicit = true;
      } else {
        this.#fail('UNKNOWN_KEYWORD', `unknown stage parameter '${token}'`);
      }
    }
    if (src === 'GL_ONE' && dst === 'GL_ZERO') {
      src = dst = undefined;
      stage.depthWrite = true;
    }
    if (src !== undefined && dst === undefined) {
      // GL_State raises ERR_DROP ("invalid dst blend state bits") when it draws this stage.
      this.#fail('MISSING_VALUE', 'blendFunc without a destination factor');
    }
    if (src !== undefined && dst !== undefined) stage.blendFunc = [src, dst];
    return stage;
  }

  #factor(table: ReadonlyMap<string, BlendFactor>, name: string): BlendFactor {
    const factor = pick(table, name);
    if (factor !== undefined) return factor;
    this.#warn('BAD_VALUE', `unknown blend mode '${name}', substituting GL_ONE`);
    return 'GL_ONE';
  }

  #animMap(stage: StageDraft): void {
    const frequency = this.#arg();
    if (frequency === '') this.#fail('MISSING_VALUE', "missing parameter for 'animMap'");
    const maps: string[] = [];
    let total = 0;
    for (let path = this.#arg(); path !== ''; path = this.#arg()) {
      if (maps.length < MAX_IMAGE_ANIMATIONS) maps.push(path);
      total++;
    }
    if (total > MAX_IMAGE_ANIMATIONS) {
      this.#warn('TOO_MANY_VALUES', `animMap has ${total} images; the engine keeps 8`);
    }
    stage.animMap = { frequency: atof(frequency), maps };
    if (maps.length > 0) {
      stage.map = maps[0];
      stage.clampMap = undefined;
    }
  }

  #colorGen(stage: StageDraft, rgb: boolean): void {
    const keyword = rgb ? 'rgbGen' : 'alphaGen';
    const value = this.#arg();
    if (value === '') {
      this.#warn('MISSING_VALUE', `missing parameters for ${keyword}`);
      return;
    }
    const lower = asciiLower(value);
    let gen: string | undefined;
    if (lower === 'wave') {
      this.#waveForm();
      gen = 'wave';
    } else if (lower === 'const') {
      if (rgb) this.#vector(3);
      else this.#arg();
      gen = 'const';
    } else if (!rgb && lower === 'portal') {
      this.#arg();
      gen = 'portal';
    } else {
      gen = pick(rgb ? RGB_GENS : ALPHA_GENS, value);
    }
    if (gen === undefined) this.#warn('BAD_VALUE', `unknown ${keyword} parameter '${value}'`);
    else if (rgb) stage.rgbGen = gen;
    else stage.alphaGen = gen;
  }

  #tcGen(stage: StageDraft): void {
    const value = this.#arg();
    const lower = asciiLower(value);
    if (value === '') this.#warn('MISSING_VALUE', 'missing texgen parm');
    else if (lower === 'environment' || lower === 'lightmap') stage.tcGen = lower;
    else if (lower === 'texture' || lower === 'base') stage.tcGen = 'texture';
    else if (lower === 'vector') {
      this.#vector(3);
      this.#vector(3);
      stage.tcGen = 'vector';
    } else this.#warn('BAD_VALUE', `unknown texgen parm '${value}'`);
  }

  #tcMod(stage: StageDraft): void {
    const words: string[] = [];
    for (let w = this.#arg(); w !== ''; w = this.#arg()) words.push(w);
    if (stage.tcMod.length === TR_MAX_TEXMODS) {
      this.#fail('TOO_MANY_VALUES', `more than ${TR_MAX_TEXMODS} tcMods in a stage (ERR_DROP)`);
    }
    const line = `${words.join(' ')} `.slice(0, TCMOD_BUFFER).trimEnd();
    stage.tcMod.push(line);
    const kind = line.split(' ')[0];
    const wants = TC_MODS[asciiLower(kind)];
    if (wants === undefined) this.#warn('BAD_VALUE', `unknown tcMod '${kind}'`);
    else if (line.split(' ').length - 1 < wants)
      this.#warn('MISSING_VALUE', `missing ${kind} parms`);
  }
}

/** R_FindShader's COM_StripExtension: up to the last "." after the last "/", at most 63 characters. */
function stripExtension(name: string): string {
  const dot = name.lastIndexOf('.');
  const base = dot >= 0 && dot > name.lastIndexOf('/') ? name.slice(0, dot) : name;
  return base.slice(0, MAX_QPATH - 1);
}

/**
 * The name R_FindShader looks for in the scripts for a shader name from an MD3 or skin: its
 * extension stripped (COM_StripExtension: after the last "/" only), cut to 63 characters, and
 * lowercased. Backslashes stay: Q_stricmp, unlike the file system, tells "\" from "/".
 *
 * @example
 * shaderLookupName('Models/Players/Sarge/Band.TGA') // 'models/players/sarge/band'
 */
export function shaderLookupName(name: string): string {
  return asciiLower(stripExtension(name));
}

function checkOptions(options: ShaderScriptOptions | undefined): Required<ShaderScriptOptions> {
  const o = { ...SHADER_SCRIPT_DEFAULTS, ...options };
  for (const [key, value] of Object.entries(o)) {
    if (!Number.isInteger(value) || value < 1) {
      throw new RangeError(`shader script: ${key} must be a positive integer, got ${value}`);
    }
  }
  return o;
}

/**
 * Reads one shader script as the engine does, tolerating what it tolerates: a file with a name
 * not followed by "{" or a block never closed is ignored whole (ScanAndLoadShaderFiles); a
 * definition with an unknown keyword, a ninth stage, no stage, or a value its parser cannot do
 * without gets a `failure` (the engine's default shader); smaller faults are diagnostics only.
 * Keyword values are read exactly as the engine reads them, so "cull none x" makes "x" a keyword.
 *
 * @param file - the script's path, for diagnostics and {@link ShaderDefinition.file}
 * @throws TypeError when `text` is not a string; RangeError for options that are not positive
 *   integers. Never for content.
 *
 * @example
 * const { shaders } = parseShaderScript(
 *   'models/players/x/hair\n{\n cull disable\n { map models/players/x/hair.tga\n alphaFunc GE128 }\n}',
 *   'scripts/x.shader',
 * );
 * shaders[0].stages[0].alphaFunc // 'GE128'
 */
export function parseShaderScript(
  text: string,
  file = '',
  options?: ShaderScriptOptions,
): ShaderScript {
  if (typeof text !== 'string') throw new TypeError('parseShaderScript: text must be a string');
  const limits = checkOptions(options);
  const tooLong = text.length > limits.maxLength;
  const nul = tooLong ? -1 : text.indexOf('\0');
  const source = new Source(tooLong ? '' : nul >= 0 ? text.slice(0, nul) : text, file);
  const ignore = (code: ShaderDiagnosticCode, at: number, message: string): ShaderScript => {
    source.report(code, at, `${message}: the engine ignores this file`);
    return { shaders: [], diagnostics: source.diagnostics, ignored: true, endsIndex: false };
  };
  if (tooLong) return ignore('FILE_TOO_LONG', 0, `longer than ${limits.maxLength} characters`);
  if (nul >= 0) {
    source.report('INVALID_CHARACTER', nul, 'NUL character: the engine reads no further');
    text = text.slice(0, nul);
  }
  const high = text.search(/[^\0-\x7f]/);
  if (high >= 0) {
    source.report('INVALID_CHARACTER', high, 'non-ASCII character: white space to the engine');
  }

  // ScanAndLoadShaderFiles' check of the raw file.
  const raw = new Cursor(text);
  for (;;) {
    const name = raw.next(true);
    if (name === '') break;
    const nameAt = raw.tokenStart;
    const brace = raw.next(true);
    if (brace !== '{') {
      const found =
        brace === '' ? '' : ` (found '${brace}' on line ${source.line(raw.tokenStart)})`;
      return ignore('MISSING_OPEN_BRACE', nameAt, `shader '${name}' has no opening brace${found}`);
    }
    if (!raw.skipBracedSection(1)) {
      return ignore('MISSING_CLOSE_BRACE', nameAt, `shader '${name}' has no closing brace`);
    }
  }
  const packed = compress(text);
  if (packed.openKind !== undefined) {
    const what = packed.openKind === 'comment' ? 'block comment' : 'quote';
    source.report(
      'UNTERMINATED',
      packed.open,
      `${what} never closed: in the engine's joined text it runs into the next file`,
    );
  }
  const origin = (pos: number): number => {
    const k = floorIndex(packed.segOut, pos);
    return (packed.segIn[k] ?? 0) + pos - (packed.segOut[k] ?? 0);
  };
  const budget = READS_PER_CHAR * packed.text.length + READS_BASE;
  const index = new Cursor(packed.text, budget);
  const shaders: ShaderDefinition[] = [];
  let endsIndex = false;
  for (;;) {
    const token = index.next(true);
    if (token === '') {
      if (!index.ended) {
        endsIndex = true;
        source.report(
          'EMPTY_NAME',
          origin(index.tokenStart),
          'empty quoted shader name: the engine finds no shader after it',
        );
      }
      break;
    }
    const at = origin(index.tokenStart);
    if (shaders.length === limits.maxShaders || index.exhausted) {
      const why = index.exhausted
        ? 'input too costly to read'
        : `more than ${limits.maxShaders} shaders`;
      source.report('TOO_MANY_SHADERS', at, `${why}: the rest are dropped`);
      break;
    }
    const name = asciiLower(token);
    const draft: ShaderDraft = {
      name,
      file,
      line: source.line(at),
      cull: 'front',
      surfaceParms: [],
      nopicmip: false,
      stages: [],
      deforms: [],
    };
    if (name.length >= MAX_QPATH || stripExtension(name) !== name) {
      source.report(
        'UNREACHABLE_NAME',
        at,
        `shader '${name}': R_FindShader never finds it (${name.length >= MAX_QPATH ? `it looks up at most ${MAX_QPATH - 1} characters` : 'it strips the extension of each name it is asked for'})`,
      );
    }
    const body = new Cursor(packed.text, index.budget);
    body.pos = index.pos;
    new DefinitionReader(body, source, origin, draft).read();
    index.budget = body.budget;
    shaders.push(draft);
    index.skipBracedSection(0);
  }
  return { shaders, diagnostics: source.diagnostics, ignored: false, endsIndex };
}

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
  files: Iterable<{ readonly path: string; readonly text: string }>,
  options?: ShaderScriptOptions,
): ShaderLibrary {
  checkOptions(options);
  const library = new Library();
  const seen = new Set<string>();
  const listed: { path: string; text: string }[] = [];
  for (const { path, text } of files) {
    const key = asciiLower(path);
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
  for (const script of scripts) library.diagnostics.push(...script.diagnostics);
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
