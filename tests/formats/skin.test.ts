import { describe, expect, it } from 'vitest';
import {
  MAX_SKIN_SURFACES,
  normalizeSurfaceName,
  parseSkin,
  parseSkinFileName,
  skinShaderFor,
} from '../../src/formats/skin.js';
import { Q3TextError, type Q3TextErrorCode } from '../../src/formats/text-error.js';
import { caught } from '../utils/errors.js';

function pairs(text: string): [string, string][] {
  return parseSkin(text).entries.map((e) => [e.surface, e.shader]);
}

function expectError(
  text: string,
  code: Q3TextErrorCode,
  line: number,
  file?: string,
): Q3TextError {
  const error = caught(() => parseSkin(text, file), Q3TextError);
  expect(error.code).toBe(code);
  expect(error.line).toBe(line);
  expect(error.file).toBe(file);
  expect(error.name).toBe('Q3TextError');
  return error;
}

describe('parseSkin', () => {
  it('reads surface,shader lines and lowercases surface names only', () => {
    const skin = parseSkin('H_Head,Models/Players/Sarge/Band.TGA\nu_torso,models/x.tga\n');
    expect(skin.entries).toEqual([
      { surface: 'h_head', shader: 'Models/Players/Sarge/Band.TGA', line: 1 },
      { surface: 'u_torso', shader: 'models/x.tga', line: 2 },
    ]);
    expect(skin.surfaces.get('h_head')).toBe('Models/Players/Sarge/Band.TGA');
    expect(skin.warnings).toEqual([]);
  });

  it('accepts a missing final newline, CRLF and backslashes', () => {
    expect(pairs('a,x\\y.tga\r\nb,z.tga')).toEqual([
      ['a', 'x\\y.tga'],
      ['b', 'z.tga'],
    ]);
    expect(parseSkin('a,x\r\nb,y\r\n').entries.map((e) => e.line)).toEqual([1, 2]);
    expect(parseSkin('a,x\rb,y').entries.map((e) => e.line)).toEqual([1, 2]);
  });

  it('separates on white space as well as commas', () => {
    expect(pairs('a x.tga\n\tb\t  y.tga')).toEqual([
      ['a', 'x.tga'],
      ['b', 'y.tga'],
    ]);
  });

  it('skips // and block comments, across lines', () => {
    const skin = parseSkin('// head\na,x.tga // trailing\n/* b,y.tga\n c,z */ d,w.tga');
    expect(skin.entries).toEqual([
      { surface: 'a', shader: 'x.tga', line: 2 },
      { surface: 'd', shader: 'w.tga', line: 4 },
    ]);
  });

  it('does not start a comment inside a word', () => {
    expect(pairs('a,models//x.tga')).toEqual([['a', 'models//x.tga']]);
  });

  it('reads quoted tokens with commas and spaces in them', () => {
    expect(pairs('"My Surf","a b,c.tga"\nq,"x"')).toEqual([
      ['my surf', 'a b,c.tga'],
      ['q', 'x'],
    ]);
  });

  it('allows an empty shader path, quoted or at the end of the file', () => {
    expect(pairs('a,""\nb,x.tga\nc,')).toEqual([
      ['a', ''],
      ['b', 'x.tga'],
      ['c', ''],
    ]);
    expect(pairs('only')).toEqual([['only', '']]);
    expect(skinShaderFor(parseSkin('a,""'), 'a')).toBe('');
  });

  it('skips tag_ entries without reading a shader after them', () => {
    expect(pairs('tag_head,\nh_head,x.tga\ntag_torso')).toEqual([['h_head', 'x.tga']]);
    // The engine's strstr matches anywhere in the name.
    expect(pairs('mytag_x,\nb,y')).toEqual([['b', 'y']]);
  });

  it('reads the token after a tag_ entry as a surface name, as the engine does', () => {
    expect(pairs('tag_weapon,models/w.tga\nh_head,x.tga')).toEqual([
      ['models/w.tga', 'h_head'],
      [',x.tga', ''],
    ]);
  });

  it('matches tag_ case-sensitively, on the name before lowercasing', () => {
    expect(pairs('TAG_HEAD,\nh_head,x.tga')).toEqual([
      ['tag_head', 'h_head'],
      [',x.tga', ''],
    ]);
  });

  it('takes the shader from the next line when a line has none, and warns', () => {
    // beret/upper_cooldude.skin in the OpenArena pack has this shape.
    const skin = parseSkin('u_body,a.tga\r\nu_vest,\r\ntag_head,\r\ntag_weapon,\r\ntag_torso,');
    expect(skin.entries).toEqual([
      { surface: 'u_body', shader: 'a.tga', line: 1 },
      { surface: 'u_vest', shader: 'tag_head', line: 2 },
      { surface: ',', shader: 'tag_weapon', line: 3 },
      { surface: ',', shader: 'tag_torso', line: 4 },
      { surface: ',', shader: '', line: 5 },
    ]);
    expect(skin.warnings).toEqual([
      { line: 2, message: expect.stringContaining('u_vest: no shader path on its line') },
      { line: 3, message: expect.stringContaining("takes 'tag_weapon' from line 4") },
      { line: 4, message: expect.stringContaining("takes 'tag_torso' from line 5") },
    ]);
  });

  it('keeps a leading comma in a word, as CommaParse does', () => {
    expect(pairs('a,,b')).toEqual([['a', ',b']]);
    expect(pairs('a,b,c,d')).toEqual([
      ['a', 'b'],
      [',c', 'd'],
    ]);
  });

  it('keeps the first of duplicate surfaces in the map and all in entries', () => {
    const skin = parseSkin('a,first.tga\nA,second.tga');
    expect(skin.surfaces.get('a')).toBe('first.tga');
    expect(skin.entries).toHaveLength(2);
  });

  it('skips a byte order mark', () => {
    expect(pairs('\ufeffa,x.tga')).toEqual([['a', 'x.tga']]);
  });

  it('accepts non-ASCII characters in comments and quotes', () => {
    expect(pairs('// café\na,"é.tga"')).toEqual([['a', 'é.tga']]);
  });

  it('accepts exactly MAX_SKIN_SURFACES entries and names of 63 characters', () => {
    const lines = Array.from({ length: MAX_SKIN_SURFACES }, (_, i) => `s${i},x.tga`);
    expect(parseSkin(lines.join('\n')).entries).toHaveLength(MAX_SKIN_SURFACES);
    expect(pairs(`${'a'.repeat(63)},${'b'.repeat(63)}`)).toHaveLength(1);
  });

  describe('errors', () => {
    it('names the file and line in the message', () => {
      const error = expectError(
        'a,x\n"b,y',
        'UNTERMINATED_QUOTE',
        2,
        'models/players/x/head_default.skin',
      );
      expect(error.message).toBe(
        'models/players/x/head_default.skin line 2: quoted token never closed',
      );
      expect(error.detail).toBe('quoted token never closed');
      expect(expectError('"a', 'UNTERMINATED_QUOTE', 1).message).toMatch(/^skin line 1: /);
    });

    it('rejects an unterminated block comment', () => {
      expectError('a,x\n/* never\nclosed', 'UNTERMINATED_COMMENT', 2);
    });

    it('rejects NUL and non-ASCII outside comments and quotes', () => {
      expectError('a,x\nb\0,y', 'INVALID_CHARACTER', 2);
      expectError('a,x\nb,é.tga', 'INVALID_CHARACTER', 2);
      expectError('é,x', 'INVALID_CHARACTER', 1);
      expectError('a,x\ufeff', 'INVALID_CHARACTER', 1);
    });

    it('rejects an empty quoted surface name, where the engine stops', () => {
      expectError('a,x\n"",y\nb,z', 'EMPTY_TOKEN', 2);
    });

    it('rejects names of MAX_QPATH characters or more', () => {
      expectError(`a,x\n${'s'.repeat(64)},y`, 'NAME_TOO_LONG', 2);
      expectError(`a,x\nb,\n${'p'.repeat(64)}`, 'NAME_TOO_LONG', 3);
    });

    it('rejects more than MAX_SKIN_SURFACES entries', () => {
      const lines = Array.from({ length: MAX_SKIN_SURFACES + 1 }, (_, i) => `s${i},x.tga`);
      expectError(lines.join('\n'), 'TOO_MANY_SURFACES', MAX_SKIN_SURFACES + 1);
    });

    it('rejects a skin with no entries', () => {
      expectError('', 'NO_SURFACES', 1);
      expectError('// nothing\n\ntag_head,\ntag_torso,\n', 'NO_SURFACES', 5);
    });
  });
});

describe('normalizeSurfaceName', () => {
  it('lowercases and strips a trailing _N as R_LoadMD3 does', () => {
    expect(normalizeSurfaceName('H_Head_1')).toBe('h_head');
    expect(normalizeSurfaceName('u_torso_2')).toBe('u_torso');
    expect(normalizeSurfaceName('l_legs')).toBe('l_legs');
    // Any character after the "_", not only digits; names of two characters are kept.
    expect(normalizeSurfaceName('l_legs_x')).toBe('l_legs');
    expect(normalizeSurfaceName('a_b')).toBe('a');
    expect(normalizeSurfaceName('_1')).toBe('_1');
    expect(normalizeSurfaceName('h_head_10')).toBe('h_head_10');
    expect(normalizeSurfaceName('')).toBe('');
  });
});

describe('skinShaderFor', () => {
  it('looks up an MD3 surface name after the engine normalisation', () => {
    const skin = parseSkin('h_head,head.tga\nu_torso,torso.tga');
    expect(skinShaderFor(skin, 'H_HEAD_1')).toBe('head.tga');
    expect(skinShaderFor(skin, 'u_torso')).toBe('torso.tga');
    expect(skinShaderFor(skin, 'l_legs')).toBeUndefined();
  });
});

describe('parseSkinFileName', () => {
  it('splits part and skin name', () => {
    expect(parseSkinFileName('lower_default.skin')).toEqual({ part: 'lower', skin: 'default' });
    expect(parseSkinFileName('models/players/sarge/Upper_Red.SKIN')).toEqual({
      part: 'upper',
      skin: 'red',
    });
    expect(parseSkinFileName('models\\players\\x\\head_blue_team.skin')).toEqual({
      part: 'head',
      skin: 'blue_team',
    });
  });

  it('returns undefined for names that do not match', () => {
    for (const name of [
      'upper.skin',
      'upper_.skin',
      '_red.skin',
      'upper_red.tga',
      'upper_red.skin.bak',
      '',
    ]) {
      expect(parseSkinFileName(name)).toBeUndefined();
    }
  });
});
