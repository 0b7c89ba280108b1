/**
 * The token stream of ioquake3's COM_Parse (code/qcommon/q_shared.c), as the text formats read
 * it, with a fault for each input the engine would silently misread.
 */

import type { Q3TextErrorCode } from './text-error.js';

/** Characters the Quake 3 tokenisers (COM_Parse, CommaParse) treat specially. */
export const BYTE_ORDER_MARK = 0xfeff;
export const CHAR_SPACE = 0x20;
export const CHAR_NEWLINE = 0x0a;
export const CHAR_RETURN = 0x0d;
export const CHAR_QUOTE = 0x22;
export const CHAR_SLASH = 0x2f;
export const CHAR_STAR = 0x2a;
export const FIRST_NON_ASCII = 0x80;

/** One token and the 1-based line it starts on. */
export interface Token {
  readonly text: string;
  readonly line: number;
}

/** Throws the caller's error for a fault at a line. */
export type Fail = (code: Q3TextErrorCode, detail: string, line: number) => never;

/**
 * Splits the text as repeated COM_Parse calls do: white space separates, // and block comments
 * are skipped, a quoted token runs to the next quote. Lines count "\n", "\r\n" and a lone "\r".
 */
export function tokenize(text: string, fail: Fail): { tokens: Token[]; lastLine: number } {
  const tokens: Token[] = [];
  let pos = text.charCodeAt(0) === BYTE_ORDER_MARK ? 1 : 0;
  let line = 1;
  const advance = (): void => {
    const c = text.charCodeAt(pos++);
    if (c === CHAR_NEWLINE) line++;
    else if (c === CHAR_RETURN && text.charCodeAt(pos) !== CHAR_NEWLINE) line++;
  };
  const nonAscii = (): never => {
    const c = text.codePointAt(pos) ?? 0;
    const hex = c.toString(16).toUpperCase().padStart(4, '0');
    return fail(
      'INVALID_CHARACTER',
      `non-ASCII character U+${hex} outside a comment or quotes`,
      line,
    );
  };

  const nul = text.indexOf('\0');
  if (nul >= 0) {
    const nulLine = lineAt(text, nul);
    fail('INVALID_CHARACTER', 'NUL character (the engine would stop reading here)', nulLine);
  }

  while (pos < text.length) {
    const c = text.charCodeAt(pos);
    if (c <= CHAR_SPACE) {
      advance();
      continue;
    }
    if (c >= FIRST_NON_ASCII) nonAscii();
    if (c === CHAR_SLASH && text.charCodeAt(pos + 1) === CHAR_SLASH) {
      while (pos < text.length && text.charCodeAt(pos) !== CHAR_NEWLINE) advance();
      continue;
    }
    if (c === CHAR_SLASH && text.charCodeAt(pos + 1) === CHAR_STAR) {
      const start = line;
      pos += 2;
      while (!text.startsWith('*/', pos)) {
        if (pos >= text.length) fail('UNTERMINATED_COMMENT', '/* never closed', start);
        advance();
      }
      pos += 2;
      continue;
    }
    const start = line;
    if (c === CHAR_QUOTE) {
      advance();
      const from = pos;
      while (pos < text.length && text.charCodeAt(pos) !== CHAR_QUOTE) advance();
      if (pos >= text.length) fail('UNTERMINATED_QUOTE', 'quoted token never closed', start);
      const value = text.slice(from, pos);
      advance();
      if (value === '') {
        fail(
          'EMPTY_TOKEN',
          'empty quoted token (the engine reads it as the end of the file)',
          start,
        );
      }
      tokens.push({ text: value, line: start });
      continue;
    }
    // A word runs to white space only: "0//x" is one token, as in COM_ParseExt.
    const from = pos;
    while (pos < text.length) {
      const w = text.charCodeAt(pos);
      if (w <= CHAR_SPACE) break;
      if (w >= FIRST_NON_ASCII) nonAscii();
      pos++;
    }
    tokens.push({ text: text.slice(from, pos), line: start });
  }
  return { tokens, lastLine: line };
}

/**
 * The 1-based line of `text[index]` ("\n", "\r\n" and a lone "\r" each end one), counted
 * without making a string per line: a text of 2e8 newlines is no reason to run out of memory.
 */
export function lineAt(text: string, index: number): number {
  let line = 1;
  const end = Math.min(index, text.length);
  for (let i = 0; i < end; i++) {
    const c = text.charCodeAt(i);
    if (c === CHAR_NEWLINE) line++;
    else if (c === CHAR_RETURN && text.charCodeAt(i + 1) !== CHAR_NEWLINE) line++;
  }
  return line;
}
