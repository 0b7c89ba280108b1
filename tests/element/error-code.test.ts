import { describe, expect, it } from 'vitest';
import { errorCode, type MD3ViewerErrorCode } from '../../src/element/md3-viewer.js';
import { BudgetError } from '../../src/formats/budget.js';
import { MD3ToonError, type MD3ToonErrorCategory } from '../../src/formats/error.js';
import { ImageError } from '../../src/formats/image.js';
import { MD3Error } from '../../src/formats/md3/errors.js';
import { PK3Error } from '../../src/formats/pk3-error.js';
import { Q3TextError } from '../../src/formats/text-error.js';
import { VFSError } from '../../src/formats/vfs.js';
import { PlayerError } from '../../src/three/player.js';
import { RemoteError } from '../../src/view/remote.js';

/** Every code of all eight error classes, as an error. */
function everyError(): MD3ToonError[] {
  const all = <C extends string>(
    categories: Readonly<Record<C, MD3ToonErrorCategory>>,
    make: (code: C) => MD3ToonError<C>,
  ) => (Object.keys(categories) as C[]).map(make);
  return [
    ...all(MD3Error.categories, (c) => new MD3Error(c, 'x', { file: 'a.md3', offset: 0 })),
    ...all(PK3Error.categories, (c) => new PK3Error(c, 'x', { file: 'a.md3', offset: 0 })),
    ...all(
      Q3TextError.categories,
      (c) => new Q3TextError(c, 'x', { file: 'a', line: 1, label: 'a' }),
    ),
    ...all(ImageError.categories, (c) => new ImageError(c, 'x', { file: 'a.tga' })),
    ...all(VFSError.categories, (c) => new VFSError(c, 'x', { file: 'a.md3' })),
    ...all(PlayerError.categories, (c) => new PlayerError(c, 'x')),
    ...all(RemoteError.categories, (c) => new RemoteError(c, 'x', { file: 'http://x/a.md3' })),
    ...all(
      BudgetError.categories,
      (c) =>
        new BudgetError(c, 'x', {
          file: 'a.tga',
          limit: 'texturePixels',
          max: 1,
          used: 0,
          requested: 2,
        }),
    ),
  ];
}

/** errorCode as it was, by a list of classes, before the errors had categories. */
function byClass(error: unknown): MD3ViewerErrorCode {
  if (error instanceof RemoteError) return error.code === 'NOT_FOUND' ? 'NOT_FOUND' : 'LOAD_FAILED';
  if (error instanceof PlayerError) return error.code === 'BAD_LOD' ? 'PARSE_ERROR' : 'NOT_FOUND';
  if (error instanceof VFSError) return error.code === 'NOT_FOUND' ? 'NOT_FOUND' : 'LOAD_FAILED';
  if (
    error instanceof MD3Error ||
    error instanceof PK3Error ||
    error instanceof Q3TextError ||
    error instanceof ImageError
  ) {
    return 'PARSE_ERROR';
  }
  return 'LOAD_FAILED';
}

/**
 * Where mapping by category differs from the list of classes: codes loading never produces (the
 * element hands parseMD3 bytes and writes no models; VirtualFS reads only files it lists), and
 * every limit, TOO_LARGE since the content budgets.
 */
const CHANGED: Record<string, MD3ViewerErrorCode> = {
  'MD3Error BAD_INPUT': 'LOAD_FAILED',
  'MD3Error INVALID_MODEL': 'LOAD_FAILED',
  'PK3Error NOT_FOUND': 'NOT_FOUND',
  'PK3Error IS_DIRECTORY': 'NOT_FOUND',
};

describe('errorCode', () => {
  it('maps every code of every error class by its category', () => {
    const errors = everyError();
    expect(errors.length).toBe(
      [MD3Error, PK3Error, Q3TextError, ImageError, VFSError, PlayerError, RemoteError, BudgetError]
        .map((type) => Object.keys(type.categories).length)
        .reduce((a, b) => a + b),
    );
    for (const error of errors) {
      expect(error).toBeInstanceOf(MD3ToonError);
      const key = `${error.name} ${error.code}`;
      const expected = error.category === 'limit' ? 'TOO_LARGE' : (CHANGED[key] ?? byClass(error));
      expect([key, errorCode(error)]).toEqual([key, expected]);
    }
  });

  it('gives the same code to every error of a category', () => {
    const codes = new Map<MD3ToonErrorCategory, Set<MD3ViewerErrorCode>>();
    for (const error of everyError()) {
      const set = codes.get(error.category) ?? new Set();
      set.add(errorCode(error));
      codes.set(error.category, set);
    }
    expect(Object.fromEntries([...codes].map(([k, v]) => [k, [...v]]))).toEqual({
      parse: ['PARSE_ERROR'],
      unsupported: ['PARSE_ERROR'],
      limit: ['TOO_LARGE'],
      'not-found': ['NOT_FOUND'],
      io: ['LOAD_FAILED'],
      input: ['LOAD_FAILED'],
    });
  });

  it('gives LOAD_FAILED for anything that is not the library’s', () => {
    expect(errorCode(new TypeError('Failed to fetch'))).toBe('LOAD_FAILED');
    expect(errorCode(new Error('x'))).toBe('LOAD_FAILED');
    expect(errorCode('thrown string')).toBe('LOAD_FAILED');
    expect(errorCode(undefined)).toBe('LOAD_FAILED');
  });
});

describe('PlayerError and RemoteError', () => {
  it('extend the base with one constructor shape, keeping url, status and missing', () => {
    const player = new PlayerError('NO_SKIN', 'player sarge has no skin "x": default');
    expect(player).toBeInstanceOf(MD3ToonError);
    expect([player.message, player.category, player.file]).toEqual([
      'player sarge has no skin "x": default',
      'not-found',
      undefined,
    ]);

    const cause = new TypeError('Failed to fetch');
    const remote = new RemoteError('HTTP', 'HTTP 404', { file: 'http://x/a.md3', status: 404 });
    expect(remote).toBeInstanceOf(MD3ToonError);
    expect(remote.message).toBe('http://x/a.md3: HTTP 404');
    expect([remote.url, remote.file, remote.status, remote.missing]).toEqual([
      'http://x/a.md3',
      'http://x/a.md3',
      404,
      true,
    ]);
    expect(remote.category).toBe('io');
    const failed = new RemoteError('HTTP', 'request failed', { file: 'http://x/', cause });
    expect([failed.cause, failed.missing, failed.status]).toEqual([cause, false, undefined]);
    const html = new RemoteError('HTTP', 'an HTML page', { file: 'u', status: 200, missing: true });
    expect(html.missing).toBe(true);
  });
});
