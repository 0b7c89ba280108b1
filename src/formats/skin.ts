/**
 * Quake 3 .skin files: which shader each model surface uses. The tokeniser is ioquake3's
 * `CommaParse` and the entry loop its `RE_RegisterSkin` (code/renderergl1/tr_image.c), quirks
 * included; where the engine silently truncates or drops input, this parser throws instead.
 */
import { asciiLower, MAX_QPATH } from './q3.js';
import {
  BYTE_ORDER_MARK,
  CHAR_NEWLINE,
  CHAR_QUOTE,
  CHAR_RETURN,
  CHAR_SLASH,
  CHAR_SPACE,
  CHAR_STAR,
  FIRST_NON_ASCII,
  lineAt,
  type Token,
} from './q3-tokens.js';
import { Q3TextError, type Q3TextErrorCode, type TextWarning } from './text-error.js';

/** ioquake3's MAX_SKIN_SURFACES (tr_local.h): entries past this many are dropped by the engine. */
export const MAX_SKIN_SURFACES = 256;

const LABEL = 'skin';
const CHAR_COMMA = 0x2c;

/** One surface line of a skin, in file order; duplicates kept. */
export interface SkinEntry {
  /** Surface name, lowercased as the engine does. */
  readonly surface: string;
  /** Shader path exactly as written; '' means the engine's default shader. */
  readonly shader: string;
  /** 1-based line of the surface name. */
  readonly line: number;
}

/** A parsed .skin file. */
export interface Skin {
  /** Lowercased surface name to shader path; the first entry wins, as in the engine's lookup. */
  readonly surfaces: ReadonlyMap<string, string>;
  /** Every entry the engine registers, in file order. */
  readonly entries: readonly SkinEntry[];
  /**
   * Entries whose shader the engine took from a later line (a "name," line with nothing after
   * the comma): parsed as the engine parses them, and reported here.
   */
  readonly warnings: readonly TextWarning[];
}

/** The parts of a player skin file name such as `upper_red.skin`. */
export interface SkinFileName {
  /** The model part, lowercased: 'lower', 'upper' or 'head' for players. */
  readonly part: 'lower' | 'upper' | 'head' | (string & {});
  /** The skin name, lowercased: everything after the first "_", e.g. 'default', 'red'. */
  readonly skin: string;
}

/** A cursor over skin text that reads tokens the way `CommaParse` does. */
class CommaScanner {
  readonly #text: string;
  readonly #file: string | undefined;
  #pos = 0;
  #line = 1;

  constructor(text: string, file: string | undefined) {
    this.#text = text;
    this.#file = file;
    const nul = text.indexOf('\0');
    if (nul >= 0) {
      this.#line = lineAt(text, nul);
      this.fail('INVALID_CHARACTER', 'NUL character (the engine would stop reading here)');
    }
    if (text.charCodeAt(0) === BYTE_ORDER_MARK) this.#pos = 1;
  }

  get line(): number {
    return this.#line;
  }

  fail(code: Q3TextErrorCode, detail: string, line = this.#line): never {
    throw new Q3TextError(code, detail, { file: this.#file, line, label: LABEL });
  }

  /** True when the next character is a comma (the engine's `*text_p == ','`). */
  atComma(): boolean {
    return this.#text.charCodeAt(this.#pos) === CHAR_COMMA;
  }

  skipOne(): void {
    this.#advance();
  }

  /** The next token, or undefined at the end of the text (the engine's empty unquoted token). */
  next(): Token | undefined {
    this.#skipSpaceAndComments();
    const text = this.#text;
    if (this.#pos >= text.length) return undefined;
    const line = this.#line;
    if (text.charCodeAt(this.#pos) === CHAR_QUOTE) {
      this.#advance();
      const start = this.#pos;
      while (this.#pos < text.length && text.charCodeAt(this.#pos) !== CHAR_QUOTE) this.#advance();
      if (this.#pos >= text.length)
        this.fail('UNTERMINATED_QUOTE', 'quoted token never closed', line);
      const value = text.slice(start, this.#pos);
      this.#advance();
      return { text: value, line };
    }
    // A word always takes its first character, even a comma: "a,,b" gives "a" then ",b".
    const start = this.#pos;
    do {
      this.#pos++;
      const c = text.charCodeAt(this.#pos);
      if (!(c > CHAR_SPACE && c !== CHAR_COMMA)) break;
      if (c >= FIRST_NON_ASCII) this.#nonAscii();
    } while (this.#pos < text.length);
    return { text: text.slice(start, this.#pos), line };
  }

  #skipSpaceAndComments(): void {
    const text = this.#text;
    for (;;) {
      while (this.#pos < text.length) {
        const c = text.charCodeAt(this.#pos);
        if (c > CHAR_SPACE) {
          if (c >= FIRST_NON_ASCII) this.#nonAscii();
          break;
        }
        this.#advance();
      }
      if (text.charCodeAt(this.#pos) !== CHAR_SLASH) return;
      const second = text.charCodeAt(this.#pos + 1);
      if (second === CHAR_SLASH) {
        while (this.#pos < text.length && text.charCodeAt(this.#pos) !== CHAR_NEWLINE) {
          this.#advance();
        }
      } else if (second === CHAR_STAR) {
        const line = this.#line;
        this.#pos += 2;
        while (!text.startsWith('*/', this.#pos)) {
          if (this.#pos >= text.length) this.fail('UNTERMINATED_COMMENT', '/* never closed', line);
          this.#advance();
        }
        this.#pos += 2;
      } else {
        return;
      }
    }
  }

  #nonAscii(): never {
    const c = this.#text.codePointAt(this.#pos) ?? 0;
    return this.fail(
      'INVALID_CHARACTER',
      `non-ASCII character U+${c.toString(16).toUpperCase().padStart(4, '0')} outside a comment or quotes`,
    );
  }

  /** Steps over one character, counting "\n", "\r\n" and a lone "\r" as line breaks. */
  #advance(): void {
    const c = this.#text.charCodeAt(this.#pos++);
    if (c === CHAR_NEWLINE) this.#line++;
    else if (c === CHAR_RETURN && this.#text.charCodeAt(this.#pos) !== CHAR_NEWLINE) this.#line++;
  }
}

/**
 * Parses a .skin file as ioquake3's RE_RegisterSkin does: commas and white space separate
 * tokens, newlines mean nothing to the tokeniser, // and block comments are skipped, quotes group,
 * surface names are lowercased, and any entry whose name contains "tag_" (case-sensitive, as the
 * engine's strstr) is skipped without reading a shader token after it.
 *
 * @param file - path used in error messages
 * @throws {@link Q3TextError} on an unterminated quote or comment, a NUL or stray non-ASCII
 *   character, a quoted empty surface name, a name of 64 characters or more, more than 256 entries,
 *   or a skin with no entries
 *
 * @example
 * const skin = parseSkin('h_head,models/players/sarge/band.tga\ntag_head,\n');
 * skin.surfaces.get('h_head') // 'models/players/sarge/band.tga'
 */
export function parseSkin(text: string, file?: string): Skin {
  const scanner = new CommaScanner(text, file);
  const entries: SkinEntry[] = [];
  const surfaces = new Map<string, string>();
  const warnings: TextWarning[] = [];

  for (;;) {
    const name = scanner.next();
    if (name === undefined) break;
    if (name.text === '') {
      scanner.fail('EMPTY_TOKEN', 'empty quoted surface name (the engine stops reading here)');
    }
    const surface = asciiLower(name.text);
    if (scanner.atComma()) scanner.skipOne();
    if (name.text.includes('tag_')) continue;

    const shaderToken = scanner.next();
    const shader = shaderToken?.text ?? '';
    if (surface.length >= MAX_QPATH) {
      scanner.fail(
        'NAME_TOO_LONG',
        `surface name '${surface}' has ${MAX_QPATH} characters or more`,
        name.line,
      );
    }
    if (shader.length >= MAX_QPATH) {
      scanner.fail(
        'NAME_TOO_LONG',
        `${surface}: shader path '${shader}' has ${MAX_QPATH} characters or more`,
        shaderToken?.line,
      );
    }
    if (shaderToken !== undefined && shaderToken.line !== name.line) {
      warnings.push({
        line: name.line,
        message: `${surface}: no shader path on its line, so the engine takes '${shader}' from line ${shaderToken.line}`,
      });
    }
    entries.push({ surface, shader, line: name.line });
    if (entries.length > MAX_SKIN_SURFACES) {
      scanner.fail('TOO_MANY_SURFACES', `more than ${MAX_SKIN_SURFACES} surfaces`, name.line);
    }
    if (!surfaces.has(surface)) surfaces.set(surface, shader);
  }

  if (entries.length === 0) {
    scanner.fail('NO_SURFACES', 'no surface entries (the engine refuses such a skin)');
  }
  return { surfaces, entries, warnings };
}

/**
 * The name the engine gives an MD3 surface when it loads the model (R_LoadMD3 in tr_model.c):
 * lowercased, and with its last two characters dropped when the second-to-last is "_" and the
 * name is longer than two, so LOD surfaces like "h_head_1" match the skin's "h_head".
 *
 * @example
 * normalizeSurfaceName('U_Torso_1') // 'u_torso'
 * normalizeSurfaceName('l_legs')    // 'l_legs'
 */
export function normalizeSurfaceName(name: string): string {
  const lower = asciiLower(name);
  const n = lower.length;
  return n > 2 && lower[n - 2] === '_' ? lower.slice(0, n - 2) : lower;
}

/**
 * The shader path a skin gives an MD3 surface (named as in the file), or undefined when the skin
 * has no entry for it, where the engine draws the surface with its default shader. '' also means
 * the default shader.
 *
 * @example
 * skinShaderFor(parseSkin('u_torso,a.tga'), 'U_TORSO_2') // 'a.tga'
 */
export function skinShaderFor(skin: Skin, surfaceName: string): string | undefined {
  return skin.surfaces.get(normalizeSurfaceName(surfaceName));
}

/**
 * Splits a skin file name, with or without folders, into part and skin name as cgame builds it
 * ("%s_%s.skin" from part and skin). Undefined unless the base name ends in ".skin" (any case)
 * and has a non-empty part before its first "_" and a non-empty skin name after it.
 *
 * @example
 * parseSkinFileName('models/players/sarge/upper_red.skin') // { part: 'upper', skin: 'red' }
 * parseSkinFileName('upper.skin')                          // undefined
 */
export function parseSkinFileName(path: string): SkinFileName | undefined {
  const base = asciiLower(path.slice(Math.max(path.lastIndexOf('/'), path.lastIndexOf('\\')) + 1));
  const match = /^([^_]+)_(.+)\.skin$/.exec(base);
  if (match === null) return undefined;
  return { part: match[1], skin: match[2] };
}
