import { describe, expect, it } from 'vitest';
import {
  IMAGE_EXTENSIONS,
  imageCandidates,
  isLoadableQ3Path,
  normalizeQ3Path,
} from '../../src/formats/shader-path.js';

describe('normalizeQ3Path', () => {
  it('lowercases ASCII and turns backslashes into slashes', () => {
    expect(normalizeQ3Path('Models\\Players\\Sarge\\Band.TGA')).toBe(
      'models/players/sarge/band.tga',
    );
    expect(normalizeQ3Path('models/players/sarge/band.tga')).toBe('models/players/sarge/band.tga');
  });

  it('strips one leading slash or backslash, as FS_FOpenFileRead does', () => {
    expect(normalizeQ3Path('/models/x.tga')).toBe('models/x.tga');
    expect(normalizeQ3Path('\\models\\x.tga')).toBe('models/x.tga');
    expect(normalizeQ3Path('//models/x.tga')).toBe('/models/x.tga');
  });

  it('leaves non-ASCII letters alone, as C tolower does', () => {
    expect(normalizeQ3Path('É/À.TGA')).toBe('É/À.tga');
  });
});

describe('isLoadableQ3Path', () => {
  it('refuses ".." and "::" anywhere', () => {
    expect(isLoadableQ3Path('models/players/x.tga')).toBe(true);
    expect(isLoadableQ3Path('models/../x.tga')).toBe(false);
    expect(isLoadableQ3Path('x..tga')).toBe(false);
    expect(isLoadableQ3Path('a::b')).toBe(false);
    expect(isLoadableQ3Path('a:b')).toBe(true);
  });
});

describe('imageCandidates', () => {
  it('lists the renderergl1 loader order', () => {
    expect(IMAGE_EXTENSIONS).toEqual(['tga', 'jpg', 'jpeg', 'png', 'pcx', 'bmp', 'pvr']);
  });

  it('appends every extension to a name without one', () => {
    expect(imageCandidates('models/players/sarge/band')).toEqual(
      IMAGE_EXTENSIONS.map((ext) => `models/players/sarge/band.${ext}`),
    );
  });

  it('tries a known extension first, then the others in order without repeating it', () => {
    expect(imageCandidates('Models\\Players\\Sarge\\Band.JPG')).toEqual([
      'models/players/sarge/band.jpg',
      'models/players/sarge/band.tga',
      'models/players/sarge/band.jpeg',
      'models/players/sarge/band.png',
      'models/players/sarge/band.pcx',
      'models/players/sarge/band.bmp',
      'models/players/sarge/band.pvr',
    ]);
    expect(imageCandidates('a/b.tga')).toEqual([
      'a/b.tga',
      'a/b.jpg',
      'a/b.jpeg',
      'a/b.png',
      'a/b.pcx',
      'a/b.bmp',
      'a/b.pvr',
    ]);
  });

  it('keeps an unknown extension and appends to it', () => {
    expect(imageCandidates('a/skin.v2').slice(0, 2)).toEqual(['a/skin.v2.tga', 'a/skin.v2.jpg']);
    expect(imageCandidates('a/skin.').slice(0, 1)).toEqual(['a/skin..tga']);
  });

  it('takes a dot only after the last slash as an extension', () => {
    expect(imageCandidates('a.b/skin').slice(0, 1)).toEqual(['a.b/skin.tga']);
    expect(imageCandidates('a.tga\\skin').slice(0, 1)).toEqual(['a.tga/skin.tga']);
  });

  it('strips a leading slash in every candidate', () => {
    expect(imageCandidates('/a/b.tga')[0]).toBe('a/b.tga');
    expect(imageCandidates('/a/b')[0]).toBe('a/b.tga');
  });

  it('gives nothing for the empty name (the default shader)', () => {
    expect(imageCandidates('')).toEqual([]);
  });

  it('cuts a name of 64 characters or more to 63, as R_LoadImage does', () => {
    const long = `${'d/'.repeat(31)}abcd`; // 66 characters, no extension
    expect(imageCandidates(long)[0]).toBe(`${long.slice(0, 63)}.tga`);
    // The truncated copy loses the extension: it is then unknown and kept.
    const withExt = `${'x'.repeat(61)}.tga`; // 65 characters
    expect(imageCandidates(withExt)[0]).toBe(`${'x'.repeat(61)}.t.tga`);
  });
});
