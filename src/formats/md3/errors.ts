import {
  MD3ToonError,
  type MD3ToonErrorCategory,
  type MD3ToonErrorOptions,
  offsetSuffix,
} from '../error.js';

/** Stable codes of {@link MD3Error}: match on these, not on messages. */
export type MD3ErrorCode =
  /** The input is not an ArrayBuffer or a typed array. */
  | 'BAD_INPUT'
  /** The buffer ends before a structure the file declares. */
  | 'TRUNCATED'
  /** The first four bytes are not "IDP3". */
  | 'BAD_IDENT'
  /** The version is not 15. */
  | 'BAD_VERSION'
  /** A count is negative or larger than the bytes that would hold it. */
  | 'BAD_COUNT'
  /** An offset points outside the file or the surface it belongs to. */
  | 'BAD_OFFSET'
  /** The model has no frames: the engine refuses it. */
  | 'NO_FRAMES'
  /** A fixed-size string field has no NUL terminator. */
  | 'UNTERMINATED_STRING'
  /** A surface does not start with "IDP3". */
  | 'BAD_SURFACE_IDENT'
  /** A surface's frame count differs from the header's. */
  | 'SURFACE_FRAME_COUNT'
  /** A surface's size does not chain to the next surface inside the file. */
  | 'BAD_SURFACE_CHAIN'
  /** A triangle refers to a vertex the surface does not have. */
  | 'BAD_TRIANGLE_INDEX'
  /**
   * A count is past the format's maximum (1024 frames, 32 surfaces, 4096 vertices or 8192
   * triangles a surface) and the parse did not allow large models.
   */
  | 'OVER_MAXIMUM'
  /** The model given to the writer is inconsistent. */
  | 'INVALID_MODEL';

/**
 * The one error the MD3 reader and writer throw. `offset` is the byte offset in the file of the
 * field at fault (-1 for the writer); `file` is the name given to {@link parseMD3}, which the
 * message starts with; the message then names the surface, frame or field.
 *
 * @example
 * try { parseMD3(bytes, { file: 'lower.md3' }) }
 * catch (e) { if (e instanceof MD3Error && e.code === 'TRUNCATED') console.log(e.offset) }
 * // e.message: 'lower.md3: header: ofsEnd is 9000, the file has 300 bytes (offset 0x68)'
 */
export class MD3Error extends MD3ToonError<MD3ErrorCode> {
  /**
   * Each code's category: every one `parse`, except the caller's mistakes, `input`, and a count
   * past the format's maxima, `limit`.
   */
  static readonly categories: Readonly<Record<MD3ErrorCode, MD3ToonErrorCategory>> = Object.freeze({
    BAD_INPUT: 'input',
    TRUNCATED: 'parse',
    BAD_IDENT: 'parse',
    BAD_VERSION: 'parse',
    BAD_COUNT: 'parse',
    BAD_OFFSET: 'parse',
    NO_FRAMES: 'parse',
    UNTERMINATED_STRING: 'parse',
    BAD_SURFACE_IDENT: 'parse',
    SURFACE_FRAME_COUNT: 'parse',
    BAD_SURFACE_CHAIN: 'parse',
    BAD_TRIANGLE_INDEX: 'parse',
    OVER_MAXIMUM: 'limit',
    INVALID_MODEL: 'input',
  });

  override readonly name = 'MD3Error';

  constructor(code: MD3ErrorCode, message: string, options: MD3ToonErrorOptions = {}) {
    const file = options.file === undefined ? '' : `${options.file}: `;
    super(
      code,
      MD3Error.categories[code],
      `${file}${message}${offsetSuffix(options.offset ?? -1)}`,
      message,
      options,
    );
  }
}
