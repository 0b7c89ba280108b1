import { MD3ToonError, type MD3ToonErrorCategory, type MD3ToonErrorOptions } from './error.js';

/** Stable codes of {@link Q3TextError}: match on these, not on messages. */
export type Q3TextErrorCode =
  /** A NUL anywhere (the engine would end the file there), or a non-ASCII character outside comments and quotes. */
  | 'INVALID_CHARACTER'
  /** A quoted token has no closing quote. */
  | 'UNTERMINATED_QUOTE'
  /** A block comment has no closing star-slash. */
  | 'UNTERMINATED_COMMENT'
  /** A quoted empty token where the engine would read it as the end of the file. */
  | 'EMPTY_TOKEN'
  /** A name of MAX_QPATH (64) characters or more, which the engine silently truncates. */
  | 'NAME_TOO_LONG'
  /** More skin entries than the engine keeps (MAX_SKIN_SURFACES, 256). */
  | 'TOO_MANY_SURFACES'
  /** A skin with no entries: the engine refuses to register it. */
  | 'NO_SURFACES'
  /** An animation.cfg the engine refuses for its size. */
  | 'FILE_TOO_LONG'
  /** A keyword whose value is missing from its line. */
  | 'MISSING_VALUE'
  /** A keyword value the engine would misread. */
  | 'BAD_VALUE'
  /** A token in an animation row that is not a number of the kind the column wants. */
  | 'BAD_NUMBER'
  /** An animation row starting with a token the engine does not take as the start of the rows. */
  | 'BAD_ROW_START'
  /** An animation row with fewer than four numbers on its line. */
  | 'TRUNCATED_ROW'
  /** More tokens on a row's line than the row takes, or tokens after the last row. */
  | 'EXTRA_TOKENS'
  /** Fewer than the 25 required animation rows. */
  | 'MISSING_ROWS'
  /** A number outside the range the engine's animation code handles. */
  | 'OUT_OF_RANGE';

/** Something the engine only prints and then ignores: kept so a caller can show it. */
export interface TextWarning {
  /** 1-based line of the token concerned. */
  readonly line: number;
  readonly message: string;
}

/** Where a {@link Q3TextError} happened: its constructor's options. */
export interface TextLocation extends MD3ToonErrorOptions {
  /** The file's path as the caller named it; undefined when the caller gave none. */
  readonly file: string | undefined;
  /** 1-based line. */
  readonly line: number;
  /** What to call the text in the message when `file` is undefined, e.g. "animation.cfg". */
  readonly label: string;
}

/**
 * The one error the Quake 3 text parsers (.skin, animation.cfg) throw. The message starts with
 * the file (or a label for it) and the line, then says what is wrong; `detail` is that last part.
 *
 * @example
 * try { parseAnimationCfg(text, 'models/players/sarge/animation.cfg') }
 * catch (e) { if (e instanceof Q3TextError && e.code === 'TRUNCATED_ROW') console.log(e.line) }
 * // e.message: "models/players/sarge/animation.cfg line 31: LEGS_TURN: expected 4 numbers
 * //             (first num loop fps), got 2"
 */
export class Q3TextError extends MD3ToonError<Q3TextErrorCode> {
  /** Each code's category: all `parse` (the engine's own limits included). */
  static readonly categories: Readonly<Record<Q3TextErrorCode, MD3ToonErrorCategory>> =
    Object.freeze({
      INVALID_CHARACTER: 'parse',
      UNTERMINATED_QUOTE: 'parse',
      UNTERMINATED_COMMENT: 'parse',
      EMPTY_TOKEN: 'parse',
      NAME_TOO_LONG: 'parse',
      TOO_MANY_SURFACES: 'parse',
      NO_SURFACES: 'parse',
      FILE_TOO_LONG: 'parse',
      MISSING_VALUE: 'parse',
      BAD_VALUE: 'parse',
      BAD_NUMBER: 'parse',
      BAD_ROW_START: 'parse',
      TRUNCATED_ROW: 'parse',
      EXTRA_TOKENS: 'parse',
      MISSING_ROWS: 'parse',
      OUT_OF_RANGE: 'parse',
    });

  override readonly name = 'Q3TextError';
  /** 1-based line. */
  readonly line: number;

  /** `message` is what is wrong, kept as `detail`; the file (or label) and line go before it. */
  constructor(code: Q3TextErrorCode, message: string, options: TextLocation) {
    super(
      code,
      Q3TextError.categories[code],
      `${options.file ?? options.label} line ${options.line}: ${message}`,
      message,
      options,
    );
    this.line = options.line;
  }
}
