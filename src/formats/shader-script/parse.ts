/** parseShaderScript: one script file checked, compressed and split into definitions. */
import { asciiLower, MAX_QPATH } from '../q3.js';
import { DefinitionReader, type ShaderDraft } from './definition.js';
import { Cursor, compress, floorIndex, Source } from './tokens.js';
import type {
  ShaderDefinition,
  ShaderDiagnostic,
  ShaderDiagnosticCode,
  ShaderScript,
  ShaderScriptOptions,
} from './types.js';
import { SHADER_SCRIPT_DEFAULTS } from './types.js';

/** Token reads allowed per character of compressed text, against input that makes parses overlap. */
const READS_PER_CHAR = 4;
const READS_BASE = 65536;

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

export function checkOptions(
  options: ShaderScriptOptions | undefined,
): Required<ShaderScriptOptions> {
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
  const prepared = prepare(text, file, options);
  if ('ignored' in prepared) return prepared.ignored;
  const { source, packed, origin, limits } = prepared;
  const budget = READS_PER_CHAR * packed.text.length + READS_BASE;
  const index = new Cursor(packed.text, budget);
  const shaders: ShaderDefinition[] = [];
  let endsIndex = false;
  for (;;) {
    const found = nextName(index, source, origin, limits, shaders.length);
    if (found === 'end' || found === 'ends-index') {
      endsIndex = found === 'ends-index';
      break;
    }
    const draft = newDraft(found.name, file, found.line);
    const body = new Cursor(packed.text, index.budget);
    body.pos = index.pos;
    new DefinitionReader(body, source, origin, draft).read();
    index.budget = body.budget;
    shaders.push(draft);
    index.skipBracedSection(0);
  }
  return { shaders, diagnostics: source.diagnostics, ignored: false, endsIndex };
}

/** One name of an {@link IndexedScript}: where its definition is, read when first asked for. */
export interface IndexedShader {
  /** Lowercased, as R_FindShader compares it. */
  readonly name: string;
  readonly file: string;
  /** 1-based line of the name. */
  readonly line: number;
}

/**
 * A script's names found as the engine's index finds them, each definition read only when
 * {@link IndexedScript.define} asks for it: what a library of thousands of shaders needs, where
 * a model names a few. The diagnostics grow as definitions are read.
 */
export interface IndexedScript {
  readonly shaders: readonly IndexedShader[];
  /** The file's diagnostics, then those of each definition read so far. */
  readonly diagnostics: readonly ShaderDiagnostic[];
  readonly ignored: boolean;
  readonly endsIndex: boolean;
  /** The definition of `shaders[i]`, read now or the first time (then kept). */
  define(i: number): ShaderDefinition;
}

/**
 * {@link parseShaderScript}'s checks of the whole file (braces, NUL, quotes and comments, the
 * number of shaders), and an index of its names; each definition is read on demand, with the
 * same result parseShaderScript gives it.
 */
export function indexShaderScript(
  text: string,
  file = '',
  options?: ShaderScriptOptions,
): IndexedScript {
  const prepared = prepare(text, file, options);
  if ('ignored' in prepared) {
    const { ignored } = prepared;
    return {
      ...ignored,
      shaders: [],
      define: () => {
        throw new RangeError('indexShaderScript: no such shader');
      },
    };
  }
  const { source, packed, origin, limits } = prepared;
  const index = new Cursor(packed.text, READS_PER_CHAR * packed.text.length + READS_BASE);
  const shaders: IndexedShader[] = [];
  const spans: { start: number; end: number }[] = [];
  let endsIndex = false;
  for (;;) {
    const found = nextName(index, source, origin, limits, shaders.length);
    if (found === 'end' || found === 'ends-index') {
      endsIndex = found === 'ends-index';
      break;
    }
    const start = index.pos;
    index.skipBracedSection(0);
    shaders.push({ name: found.name, file, line: found.line });
    spans.push({ start, end: index.pos });
  }
  const defined = new Map<number, ShaderDefinition>();
  return {
    shaders,
    diagnostics: source.diagnostics,
    ignored: false,
    endsIndex,
    define(i) {
      const done = defined.get(i);
      if (done !== undefined) return done;
      const shader = shaders[i];
      const span = spans[i];
      if (shader === undefined || span === undefined) {
        throw new RangeError(`indexShaderScript: no shader ${i}`);
      }
      const draft = newDraft(shader.name, file, shader.line);
      const body = new Cursor(packed.text, READS_PER_CHAR * (span.end - span.start) + READS_BASE);
      body.pos = span.start;
      new DefinitionReader(body, source, origin, draft).read();
      defined.set(i, draft);
      return draft;
    },
  };
}

function newDraft(name: string, file: string, line: number): ShaderDraft {
  return {
    name,
    file,
    line,
    cull: 'front',
    surfaceParms: [],
    nopicmip: false,
    stages: [],
    deforms: [],
  };
}

interface Prepared {
  readonly source: Source;
  readonly packed: ReturnType<typeof compress>;
  readonly origin: (pos: number) => number;
  readonly limits: Required<ShaderScriptOptions>;
}

/** The checks of the whole file: the file as the engine ignores it, or its compressed text. */
function prepare(
  text: string,
  file: string,
  options: ShaderScriptOptions | undefined,
): Prepared | { readonly ignored: ShaderScript } {
  if (typeof text !== 'string') throw new TypeError('parseShaderScript: text must be a string');
  const limits = checkOptions(options);
  const tooLong = text.length > limits.maxLength;
  const nul = tooLong ? -1 : text.indexOf('\0');
  const source = new Source(tooLong ? '' : nul >= 0 ? text.slice(0, nul) : text, file);
  const ignore = (code: ShaderDiagnosticCode, at: number, message: string) => {
    source.report(code, at, `${message}: the engine ignores this file`);
    return {
      ignored: { shaders: [], diagnostics: source.diagnostics, ignored: true, endsIndex: false },
    };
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
  return { source, packed, origin, limits };
}

/**
 * The next name of the engine's index of the compressed text (FindShaderInShaderText reads a
 * name, then skips its braced section), with the diagnostics of the name itself; `end` at the
 * end or when too many were read, `ends-index` at an empty quoted name.
 */
function nextName(
  index: Cursor,
  source: Source,
  origin: (pos: number) => number,
  limits: Required<ShaderScriptOptions>,
  count: number,
): { name: string; line: number } | 'end' | 'ends-index' {
  const token = index.next(true);
  if (token === '') {
    if (index.ended) return 'end';
    source.report(
      'EMPTY_NAME',
      origin(index.tokenStart),
      'empty quoted shader name: the engine finds no shader after it',
    );
    return 'ends-index';
  }
  const at = origin(index.tokenStart);
  if (count === limits.maxShaders || index.exhausted) {
    const why = index.exhausted
      ? 'input too costly to read'
      : `more than ${limits.maxShaders} shaders`;
    source.report('TOO_MANY_SHADERS', at, `${why}: the rest are dropped`);
    return 'end';
  }
  const name = asciiLower(token);
  if (name.length >= MAX_QPATH || stripExtension(name) !== name) {
    source.report(
      'UNREACHABLE_NAME',
      at,
      `shader '${name}': R_FindShader never finds it (${name.length >= MAX_QPATH ? `it looks up at most ${MAX_QPATH - 1} characters` : 'it strips the extension of each name it is asked for'})`,
    );
  }
  return { name, line: source.line(at) };
}
