import { describe, expect, it } from 'vitest';
import {
  MD3ToonError,
  type MD3ToonErrorCategory,
  type MD3ToonErrorOptions,
  messageOf,
} from '../../src/formats/error.js';
import { ImageError } from '../../src/formats/image.js';
import { MD3Error } from '../../src/formats/md3/errors.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { PK3Error } from '../../src/formats/pk3-error.js';
import { Q3TextError } from '../../src/formats/text-error.js';
import { VFSError } from '../../src/formats/vfs.js';
import * as library from '../../src/index.js';
import { caught } from '../utils/errors.js';
import { makeBytes, setI32 } from '../utils/md3-fixtures.js';

const CATEGORIES: readonly MD3ToonErrorCategory[] = [
  'parse',
  'unsupported',
  'limit',
  'not-found',
  'io',
  'input',
];

/** One error class: its category table and a way to make it with the common options. */
interface ErrorClass {
  readonly type: abstract new (...args: never[]) => MD3ToonError;
  readonly categories: Readonly<Record<string, MD3ToonErrorCategory>>;
  readonly make: (code: string, message: string, options: MD3ToonErrorOptions) => MD3ToonError;
}

function errorClass<C extends string>(
  type: abstract new (...args: never[]) => MD3ToonError<C>,
  categories: Readonly<Record<C, MD3ToonErrorCategory>>,
  make: (
    code: C,
    message: string,
    options: MD3ToonErrorOptions & { file: string },
  ) => MD3ToonError<C>,
): [string, ErrorClass] {
  return [
    type.name,
    {
      type,
      categories,
      make: (code, message, options) =>
        make(code as C, message, { ...options, file: options.file ?? 'f' }),
    },
  ];
}

/** The format library's error classes (PlayerError and RemoteError: tests/element/error-code). */
const CLASSES = [
  errorClass(MD3Error, MD3Error.categories, (c, m, o) => new MD3Error(c, m, o)),
  errorClass(PK3Error, PK3Error.categories, (c, m, o) => new PK3Error(c, m, o)),
  errorClass(
    Q3TextError,
    Q3TextError.categories,
    (c, m, o) => new Q3TextError(c, m, { ...o, line: 3, label: 'text' }),
  ),
  errorClass(ImageError, ImageError.categories, (c, m, o) => new ImageError(c, m, o)),
  errorClass(VFSError, VFSError.categories, (c, m, o) => new VFSError(c, m, o)),
];

describe('MD3ToonError', () => {
  it('is exported by the library entry', () => {
    expect(library.MD3ToonError).toBe(MD3ToonError);
  });

  describe.each(CLASSES)('%s', (name, { type, categories, make }) => {
    const codes = Object.keys(categories);

    it('extends the base, with a known category for every code', () => {
      expect(Object.isFrozen(categories)).toBe(true);
      expect(codes.length).toBeGreaterThan(0);
      for (const code of codes) {
        const error = make(code, 'what is wrong', {});
        expect(error).toBeInstanceOf(MD3ToonError);
        expect(error).toBeInstanceOf(type);
        expect(error).toBeInstanceOf(Error);
        expect(error.name).toBe(name);
        expect(error.code).toBe(code);
        expect(CATEGORIES).toContain(error.category);
        expect(error.category).toBe(categories[code]);
      }
    });

    it('takes (code, message, { file, offset, cause })', () => {
      const cause = new Error('underneath');
      const error = make(codes[0], 'what is wrong', { file: 'a/b.x', offset: 0x1c, cause });
      expect(error.file).toBe('a/b.x');
      expect(error.offset).toBe(0x1c);
      expect(error.cause).toBe(cause);
      expect(error.detail).toBe('what is wrong');
      expect(error.message).toContain('a/b.x');
      expect(error.message).toContain('what is wrong');
      // Without a cause there is no `cause` property at all, as with a plain Error.
      expect('cause' in make(codes[0], 'x', {})).toBe(false);
      expect(make(codes[0], 'x', {}).offset).toBe(-1);
    });
  });

  it('keeps the messages, and the old property names as aliases of file', () => {
    const md3 = new MD3Error('TRUNCATED', 'header: too short', { file: 'a.md3', offset: 16 });
    expect(md3.message).toBe('a.md3: header: too short (offset 0x10)');
    expect(new MD3Error('INVALID_MODEL', 'writeMD3: no frames').message).toBe(
      'writeMD3: no frames',
    );

    const pk3 = new PK3Error('CRC_MISMATCH', 'CRC-32 differs', { file: 'x/y.md3', offset: 4 });
    expect(pk3.message).toBe('pk3: entry "x/y.md3": CRC-32 differs');
    expect(pk3.entry).toBe('x/y.md3');
    expect(new PK3Error('NOT_ZIP', 'not a zip archive').message).toBe('pk3: not a zip archive');
    expect(new PK3Error('NOT_ZIP', 'not a zip archive').entry).toBeUndefined();

    const text = new Q3TextError('TRUNCATED_ROW', 'LEGS_TURN: expected 4 numbers', {
      file: undefined,
      line: 31,
      label: 'animation.cfg',
    });
    expect(text.message).toBe('animation.cfg line 31: LEGS_TURN: expected 4 numbers');
    expect([text.file, text.line, text.detail]).toEqual([
      undefined,
      31,
      'LEGS_TURN: expected 4 numbers',
    ]);

    const image = new ImageError('TRUNCATED', 'ends early', {
      file: 'a.tga',
      label: 'tga',
      offset: 18,
    });
    expect(image.message).toBe('tga "a.tga": ends early (offset 0x12)');
    expect(new ImageError('UNKNOWN_FORMAT', 'cannot tell').message).toBe('image: cannot tell');

    const vfs = new VFSError('NOT_FOUND', 'not found in any source', { file: 'models/a.md3' });
    expect(vfs.message).toBe('vfs: "models/a.md3": not found in any source');
    expect(vfs.path).toBe('models/a.md3');
  });

  it('gives the categories the codes mean', () => {
    expect(MD3Error.categories.TRUNCATED).toBe('parse');
    expect(MD3Error.categories.BAD_INPUT).toBe('input');
    expect(PK3Error.categories.CRC_MISMATCH).toBe('parse');
    expect(PK3Error.categories.NOT_FOUND).toBe('not-found');
    expect(PK3Error.categories.ZIP64).toBe('unsupported');
    expect(PK3Error.categories.ENTRY_TOO_LARGE).toBe('limit');
    expect(ImageError.categories.TOO_LARGE).toBe('limit');
    expect(ImageError.categories.COLOR_MAP).toBe('unsupported');
    expect(VFSError.categories.NOT_FOUND).toBe('not-found');
    expect(VFSError.categories.READ_FAILED).toBe('io');
    expect(Object.values(Q3TextError.categories).every((c) => c === 'parse')).toBe(true);
  });
});

describe('parseMD3 with { file }', () => {
  const truncated = makeBytes(1).subarray(0, 64);

  it('puts the file on the MD3Error and at the start of its message', () => {
    const error = caught(() => parseMD3(truncated, { file: 'x.md3' }), MD3Error);
    expect(error.file).toBe('x.md3');
    expect(error.code).toBe('TRUNCATED');
    expect(error.category).toBe('parse');
    expect(error.message).toMatch(/^x\.md3: header: needs bytes .* \(offset 0x0\)$/);
    expect(error.detail).toMatch(/^header: needs bytes/);
  });

  it('names the file for faults deep in the file, and for input that is not bytes', () => {
    const bytes = setI32(makeBytes(2), 8 + 64 + 4, 0); // numFrames 0
    const error = caught(() => parseMD3(bytes, { file: 'models/a.md3' }), MD3Error);
    expect(error.code).toBe('NO_FRAMES');
    expect(error.message).toMatch(/^models\/a\.md3: header: numFrames is 0/);
    const input = caught(
      () => parseMD3('not bytes' as unknown as Uint8Array, { file: 'b.md3' }),
      MD3Error,
    );
    expect(input.message).toBe('b.md3: md3: expected an ArrayBuffer or Uint8Array');
    expect([input.file, input.category]).toEqual(['b.md3', 'input']);
  });

  it('without a file, starts the message with the field at fault', () => {
    const error = caught(() => parseMD3(truncated), MD3Error);
    expect(error.file).toBeUndefined();
    expect(error.message).toMatch(/^header: needs bytes/);
  });
});

describe('messageOf', () => {
  it("gives an Error's message, and anything else as a string", () => {
    expect(messageOf(new VFSError('NOT_FOUND', 'gone', { file: 'a' }))).toBe('vfs: "a": gone');
    expect(messageOf(new TypeError('Failed to fetch'))).toBe('Failed to fetch');
    expect(messageOf('plain')).toBe('plain');
    expect(messageOf(42)).toBe('42');
    expect(messageOf(undefined)).toBe('undefined');
  });
});
