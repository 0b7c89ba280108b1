/**
 * The engine's text readers: COM_Compress, COM_ParseExt (with SkipRestOfLine and
 * SkipBracedSection), and line numbers for diagnostics.
 */
import type { ShaderDiagnostic, ShaderDiagnosticCode } from './types.js';
import { MAX_TOKEN_CHARS } from './types.js';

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
export function floorIndex(values: readonly number[], value: number): number {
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
export function compress(text: string): Compressed {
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
export class Cursor {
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
export class Source {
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
