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
  /** The model given to the writer is inconsistent. */
  | 'INVALID_MODEL';

/**
 * The one error the MD3 reader and writer throw. `offset` is the byte offset in the file of the
 * field at fault (-1 for the writer); the message names the surface, frame or field.
 *
 * @example
 * try { parseMD3(bytes) } catch (e) { if (e instanceof MD3Error && e.code === 'TRUNCATED') … }
 */
export class MD3Error extends Error {
  override readonly name = 'MD3Error';
  readonly code: MD3ErrorCode;
  readonly offset: number;

  constructor(code: MD3ErrorCode, message: string, offset: number) {
    super(offset >= 0 ? `${message} (offset 0x${offset.toString(16)})` : message);
    this.code = code;
    this.offset = offset;
  }
}
