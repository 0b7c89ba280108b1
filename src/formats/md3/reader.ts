/** The bounds-checked reading of an MD3 file that parseMD3 (read.ts, read-surface.ts) shares. */
import { MD3Error, type MD3ErrorCode } from './errors.js';
import type { Vec3 } from './types.js';

/** Whether this machine's typed arrays are little-endian, as MD3 files are. */
export const LITTLE_ENDIAN = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

/** Where in the file a field is, for error messages. */
export function hex(n: number): string {
  return n < 0 ? `-0x${(-n).toString(16)}` : `0x${n.toString(16)}`;
}

/** A bounds-checked little-endian view of the file. Every read is checked by its caller's range. */
export class Reader {
  readonly bytes: Uint8Array;
  readonly view: DataView;
  /** The file's name for error messages, as the caller gave it. */
  readonly file: string | undefined;
  /** Reads must end at or before this offset: the header's ofsEnd once it is known. */
  limit: number;
  /** Counts past the format's maxima are read (else refused). */
  readonly largeModels: boolean;

  constructor(bytes: Uint8Array, file: string | undefined, largeModels: boolean) {
    this.bytes = bytes;
    this.file = file;
    this.largeModels = largeModels;
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.limit = bytes.byteLength;
  }

  /** The error for a fault at `offset`, naming the file. */
  fail(code: MD3ErrorCode, message: string, offset: number): MD3Error {
    return new MD3Error(code, message, { file: this.file, offset });
  }

  i32(offset: number): number {
    return this.view.getInt32(offset, true);
  }

  f32(offset: number): number {
    return this.view.getFloat32(offset, true);
  }

  vec3(offset: number): Vec3 {
    return [this.f32(offset), this.f32(offset + 4), this.f32(offset + 8)];
  }

  /**
   * Throws unless [offset, offset + length) lies inside the file (up to ofsEnd). `field` is where
   * the offset was read from, reported when the offset itself points nowhere.
   */
  require(offset: number, length: number, what: string, field = offset): void {
    if (offset < 0 || length < 0 || offset + length > this.limit) {
      const end = this.limit === this.bytes.byteLength ? 'the file' : 'ofsEnd';
      const code = offset < 0 || offset > this.limit ? 'BAD_OFFSET' : 'TRUNCATED';
      throw this.fail(
        code,
        `${what}: needs bytes ${hex(offset)}..${hex(offset + length)}, but ${end} ends at ${hex(this.limit)}`,
        code === 'BAD_OFFSET' ? field : offset,
      );
    }
  }

  /** A NUL-terminated string in a fixed field; throws if the field has no NUL. */
  string(offset: number, size: number, what: string): string {
    const bytes = this.bytes;
    let end = offset;
    const stop = offset + size;
    while (end < stop && bytes[end] !== 0) end++;
    if (end === stop) {
      throw this.fail('UNTERMINATED_STRING', `${what}: no NUL in its ${size}-byte field`, offset);
    }
    let s = '';
    for (let i = offset; i < end; i++) s += String.fromCharCode(bytes[i]);
    return s;
  }

  /** True when the field holds non-zero bytes after its terminator. */
  hasTrailingBytes(offset: number, size: number): boolean {
    const bytes = this.bytes;
    let i = offset;
    const stop = offset + size;
    while (i < stop && bytes[i] !== 0) i++;
    for (; i < stop; i++) if (bytes[i] !== 0) return true;
    return false;
  }
}

/**
 * Throws `OVER_MAXIMUM` for a count past the format's maximum (qfiles.h), unless the caller
 * allows large models.
 */
export function checkMaximum(
  r: Reader,
  count: number,
  max: number,
  at: number,
  what: string,
): void {
  if (count > max && !r.largeModels) {
    throw r.fail(
      'OVER_MAXIMUM',
      `${what} is ${count}, over the format's maximum of ${max}; the large-models setting (parse option largeModels) reads it`,
      at,
    );
  }
}

/** Throws unless 0 <= count and count * size bytes fit in what is left of the file. */
export function checkCount(r: Reader, count: number, size: number, at: number, what: string): void {
  if (count < 0 || count * size > r.limit) {
    throw r.fail('BAD_COUNT', `${what} is ${count}, more than ${r.limit} bytes can hold`, at);
  }
}
