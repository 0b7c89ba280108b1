import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { PK3Archive } from '../../src/formats/pk3.js';
import { imageCandidates } from '../../src/formats/shader-path.js';
import {
  buildShaderLibrary,
  indexShaderScript,
  MAX_IMAGE_ANIMATIONS,
  MAX_SHADER_FILES,
  MAX_SHADER_STAGES,
  parseShaderScript,
  type ShaderDefinition,
  type ShaderDiagnosticCode,
  type ShaderScript,
  shaderLookupName,
  surfaceMaterial,
} from '../../src/formats/shader-script.js';
import { FUZZ_SEED, prng } from '../utils/fuzz.js';
import { OPENARENA_PK3, readOpenArenaPk3 } from '../utils/openarena.js';

const FILE = 'scripts/test.shader';

function parse(text: string): ShaderScript {
  return parseShaderScript(text, FILE);
}

/** The only definition of a one-shader script. */
function only(text: string): ShaderDefinition {
  const { shaders } = parse(text);
  expect(shaders).toHaveLength(1);
  return shaders[0];
}

function codes(script: { readonly diagnostics: readonly { code: ShaderDiagnosticCode }[] }) {
  return script.diagnostics.map((d) => d.code);
}

const HAIR = `// Sarge's hair
models/players/sarge/hair
{
\tcull disable
\t{
\t\tmap models/players/sarge/hair.tga
\t\talphaFunc GE128
\t\tdepthWrite
\t\trgbGen lightingDiffuse
\t}
}
`;

describe('parseShaderScript: the format', () => {
  it('reads a definition with its stage, file and line', () => {
    const script = parse(HAIR);
    expect(script).toMatchObject({ ignored: false, endsIndex: false, diagnostics: [] });
    expect(script.shaders[0]).toEqual({
      name: 'models/players/sarge/hair',
      file: FILE,
      line: 2,
      cull: 'none',
      surfaceParms: [],
      nopicmip: false,
      deforms: [],
      stages: [
        {
          map: 'models/players/sarge/hair.tga',
          alphaFunc: 'GE128',
          depthWrite: true,
          rgbGen: 'lightingDiffuse',
          tcMod: [],
        },
      ],
    });
  });

  it('skips // and block comments, braces in them included', () => {
    const def = only(
      '/* a { header\n } */ x // {\n{ // }\n /* { */ { map a.tga // }\n } /* } */\n}\n',
    );
    expect(def.line).toBe(2);
    expect(def.stages.map((s) => s.map)).toEqual(['a.tga']);
  });

  it('glues the words around a block comment, as COM_Compress does', () => {
    expect(only('x { { map tex/*c*/.tga } }').stages[0].map).toBe('tex.tga');
    // COM_Compress cuts a word at "//" too, where COM_ParseExt alone would not.
    expect(only('x { { map a.tga//b\n } }').stages[0].map).toBe('a.tga');
  });

  it('reads keywords and names case-insensitively, keeping map paths as written', () => {
    const def = only(
      'Models/X { CULL TwoSided SurfaceParm NoMarks NOPICMIP { MAP Models/X.TGA BLENDFUNC Add AlphaFunc gt0 RGBGEN LightingDiffuse } }',
    );
    expect(def).toMatchObject({
      name: 'models/x',
      cull: 'none',
      surfaceParms: ['nomarks'],
      nopicmip: true,
    });
    expect(def.stages[0]).toMatchObject({
      map: 'Models/X.TGA',
      blendFunc: ['GL_ONE', 'GL_ONE'],
      alphaFunc: 'GT0',
      rgbGen: 'lightingDiffuse',
    });
  });

  it('counts "\\r\\n" and a lone "\\r" as one line break each', () => {
    const { shaders } = parse('a\r\n{\r\n{ map x }\r\n}\r\nb\r{\r{ map y }\r}');
    expect(shaders.map((s) => [s.name, s.line])).toEqual([
      ['a', 1],
      ['b', 5],
    ]);
  });

  it('reads several stages in order, each with its own state', () => {
    const def = only(`x
{
  { map $lightmap
    rgbGen identity }
  { map textures/x.tga
    blendFunc filter }
  { clampMap textures/glow.tga
    blendFunc GL_SRC_ALPHA GL_ONE_MINUS_SRC_ALPHA
    tcMod scroll 0.5 0
    tcMod scale 2 2
    tcGen environment }
}`);
    expect(def.stages).toEqual([
      { map: '$lightmap', depthWrite: true, rgbGen: 'identity', tcMod: [] },
      {
        map: 'textures/x.tga',
        blendFunc: ['GL_DST_COLOR', 'GL_ZERO'],
        depthWrite: false,
        tcMod: [],
      },
      {
        map: 'textures/glow.tga',
        clampMap: true,
        blendFunc: ['GL_SRC_ALPHA', 'GL_ONE_MINUS_SRC_ALPHA'],
        depthWrite: false,
        tcGen: 'environment',
        tcMod: ['scroll 0.5 0', 'scale 2 2'],
      },
    ]);
  });

  it.each([
    ['add', ['GL_ONE', 'GL_ONE']],
    ['filter', ['GL_DST_COLOR', 'GL_ZERO']],
    ['BLEND', ['GL_SRC_ALPHA', 'GL_ONE_MINUS_SRC_ALPHA']],
    ['gl_dst_color gl_src_color', ['GL_DST_COLOR', 'GL_SRC_COLOR']],
    ['GL_ONE GL_ONE_MINUS_SRC_ALPHA', ['GL_ONE', 'GL_ONE_MINUS_SRC_ALPHA']],
  ])('normalises blendFunc %s', (value, factors) => {
    const stage = only(`x { { map a blendFunc ${value}\n } }`).stages[0];
    expect(stage.blendFunc).toEqual(factors);
    expect(stage.depthWrite).toBe(false);
  });

  it('takes GL_ONE GL_ZERO as no blending, and keeps an explicit depthWrite', () => {
    const stage = only('x { { map a\nblendFunc GL_ONE GL_ZERO\n } }').stages[0];
    expect(stage.blendFunc).toBeUndefined();
    expect(stage.depthWrite).toBe(true);
    expect(only('x { { map a\ndepthWrite\nblendFunc add\n } }').stages[0].depthWrite).toBe(true);
  });

  it('substitutes GL_ONE for an unknown blend factor, with a warning', () => {
    const script = parse('x { { map a\nblendFunc GL_FOO GL_BAR\n } }');
    expect(script.shaders[0].stages[0].blendFunc).toEqual(['GL_ONE', 'GL_ONE']);
    expect(codes(script)).toEqual(['BAD_VALUE', 'BAD_VALUE']);
    expect(script.shaders[0].failure).toBeUndefined();
  });

  it.each(['GT0', 'LT128', 'GE128'])('reads alphaFunc %s', (func) => {
    expect(only(`x { { map a\nalphaFunc ${func.toLowerCase()}\n } }`).stages[0].alphaFunc).toBe(
      func,
    );
  });

  it('drops an invalid alphaFunc with a warning, as NameToAFunc does', () => {
    const script = parse('x { { map a\nalphaFunc GE127\n } }');
    expect(script.shaders[0].stages[0].alphaFunc).toBeUndefined();
    expect(codes(script)).toEqual(['BAD_VALUE']);
  });

  it.each([
    ['none', 'none'],
    ['twosided', 'none'],
    ['Disable', 'none'],
    ['back', 'back'],
    ['backSide', 'back'],
    ['backsided', 'back'],
  ])('reads cull %s', (value, cull) => {
    expect(only(`x { cull ${value}\n{ map a } }`).cull).toBe(cull);
  });

  it('culls back faces by default, and has no "cull front" keyword', () => {
    expect(only('x { { map a } }').cull).toBe('front');
    const script = parse('x { cull front\n{ map a } }');
    expect(script.shaders[0].cull).toBe('front');
    expect(codes(script)).toEqual(['BAD_VALUE']);
  });

  it('reads animMap: its frequency, its images, the first as the map', () => {
    const stage = only('x { { animMap 10 a.tga b.tga c.tga\nblendFunc add } }').stages[0];
    expect(stage.animMap).toEqual({ frequency: 10, maps: ['a.tga', 'b.tga', 'c.tga'] });
    expect(stage.map).toBe('a.tga');
  });

  it(`keeps ${MAX_IMAGE_ANIMATIONS} animMap images and warns about the rest`, () => {
    const images = Array.from({ length: 10 }, (_, i) => `f${i}.tga`);
    const script = parse(`x { { animMap 2.5 ${images.join(' ')}\n } }`);
    expect(script.shaders[0].stages[0].animMap).toEqual({
      frequency: 2.5,
      maps: images.slice(0, MAX_IMAGE_ANIMATIONS),
    });
    expect(codes(script)).toEqual(['TOO_MANY_VALUES']);
  });

  it('skips editor and compiler lines, and records sort, surfaceParm and deforms', () => {
    const def = only(`x
{
  qer_editorimage textures/x.tga { } junk
  q3map_surfacelight 100 junk
  q3map_sun 1 1 1 100 45 60
  tessSize 64
  surfaceparm trans
  surfaceparm NONSOLID
  sort SeeThrough
  nomipmaps
  deformVertexes wave 100 sin 0 1 0 1 
  deformVertexes autosprite
  { map a }
}`);
    expect(def).toMatchObject({
      surfaceParms: ['trans', 'nonsolid'],
      sort: 'seeThrough',
      nopicmip: true,
      deforms: ['wave 100 sin 0 1 0 1', 'autosprite'],
    });
    expect(def.stages).toHaveLength(1);
    expect(def.failure).toBeUndefined();
  });

  it('still counts the braces of skipped lines when it checks a file', () => {
    expect(parse('x { qer_editorimage { \n{ map a } }').ignored).toBe(true);
  });

  it('keeps numeric sorts as numbers', () => {
    expect(only('x { sort 6\n{ map a } }').sort).toBe('6');
  });
});

describe('parseShaderScript: what the engine rejects', () => {
  it('fails a definition with an unknown keyword and reads on', () => {
    const script = parse('a { shinyness 5\n{ map a } }\nb { { map b\nglow } }\nc { { map c } }');
    expect(script.shaders.map((s) => [s.name, s.failure !== undefined])).toEqual([
      ['a', true],
      ['b', true],
      ['c', false],
    ]);
    expect(script.diagnostics.map((d) => [d.code, d.line])).toEqual([
      ['UNKNOWN_KEYWORD', 1],
      ['UNKNOWN_KEYWORD', 4],
    ]);
    expect(script.shaders[0].failure).toContain("'shinyness'");
  });

  it('reads keyword values from their own line only, as COM_ParseExt(qfalse) does', () => {
    // "cull none" takes one value: "x" is the next keyword.
    expect(only('a { cull none x\n{ map a } }').failure).toContain("'x'");
    // tcMod takes the rest of its line, braces and all: the Quake3e "mksteel" failure.
    const def = only('a { { map a\ntcMod scroll 1 0 }\n}\n');
    expect(def.stages[0].tcMod).toEqual(['scroll 1 0 }']);
    expect(def.failure).toContain("no concluding '}'");
    // A value on the next line is no value: map needs one.
    expect(only('a { { map\na.tga } }').failure).toContain("missing parameter for 'map'");
  });

  it(`accepts ${MAX_SHADER_STAGES} stages and fails the ninth`, () => {
    const stages = (n: number) => '{ map a }\n'.repeat(n);
    expect(only(`x {\n${stages(MAX_SHADER_STAGES)}}`).failure).toBeUndefined();
    const script = parse(`x {\n${stages(MAX_SHADER_STAGES + 1)}}\ny { { map b } }`);
    expect(script.shaders[0].failure).toContain('more than 8 stages');
    expect(script.shaders[0].stages).toHaveLength(MAX_SHADER_STAGES);
    expect(script.shaders[1].failure).toBeUndefined();
    expect(codes(script)).toEqual(['TOO_MANY_STAGES']);
  });

  it('fails a definition without stages, unless it is a sky or fog', () => {
    expect(only('x { surfaceparm nodraw }').failure).toContain('no stages');
    expect(only('x { skyparms env/sky 512 -\n}').failure).toBeUndefined();
    expect(only('x { surfaceparm fog\nfogparms ( 0.5 0 0 ) 256\n}').failure).toBeUndefined();
  });

  it('fails a fifth tcMod (an ERR_DROP in the engine) and a half blendFunc', () => {
    const tcMods = 'tcMod scroll 1 0\n'.repeat(5);
    expect(only(`x { { map a\n${tcMods} } }`).failure).toContain('tcMods');
    expect(only('x { { map a\nblendFunc GL_ONE\n } }').failure).toContain('destination');
  });

  it('ignores the whole file for a name without an opening brace', () => {
    const script = parse(`${HAIR}\nbroken\n  map x.tga\n}\n`);
    expect(script).toMatchObject({ ignored: true, shaders: [] });
    expect(script.diagnostics).toEqual([
      {
        code: 'MISSING_OPEN_BRACE',
        file: FILE,
        line: 13,
        message: expect.stringContaining("found 'map' on line 14"),
      },
    ]);
  });

  it('ignores the whole file for a block never closed', () => {
    const script = parse(`${HAIR}\nx\n{\n  { map a }\n`);
    expect(script).toMatchObject({ ignored: true, shaders: [] });
    expect(script.diagnostics.map((d) => [d.code, d.line])).toEqual([['MISSING_CLOSE_BRACE', 13]]);
  });

  it('ignores junk after the last block as the engine does: it is read as a name', () => {
    expect(parse(`${HAIR}\n}}}`).ignored).toBe(true);
    expect(parse(`${HAIR}\nzzz`).diagnostics.map((d) => d.code)).toEqual(['MISSING_OPEN_BRACE']);
  });

  it('reports a comment or quote left open, and reads what comes before it', () => {
    const comment = parse(`${HAIR}/* to be continued`);
    expect(comment.shaders).toHaveLength(1);
    expect(comment.diagnostics.map((d) => [d.code, d.line])).toEqual([['UNTERMINATED', 12]]);
    // A quote inside a word opens a quote for COM_Compress only.
    const quote = parse('x { { map a"b } }');
    expect(quote.shaders[0].stages[0].map).toBe('a"b');
    expect(codes(quote)).toEqual(['UNTERMINATED']);
    // Elsewhere an open quote swallows the closing braces: the file is ignored.
    expect(parse('x { { map "a.tga } }').ignored).toBe(true);
  });

  it('stops at a NUL and treats non-ASCII characters as white space', () => {
    const nul = parse(`${HAIR}\0garbage {`);
    expect(nul.shaders).toHaveLength(1);
    expect(codes(nul)).toEqual(['INVALID_CHARACTER']);
    const high = parse('x { { map\u00a0a.tga\u00e9 } }');
    expect(high.shaders[0].stages[0].map).toBe('a.tga');
    expect(codes(high)).toEqual(['INVALID_CHARACTER']);
  });

  it('ends the index at an empty quoted name', () => {
    const script = parse('a { { map a } }\n"" { { map b } }\nc { { map c } }');
    expect(script.shaders.map((s) => s.name)).toEqual(['a']);
    expect(script.endsIndex).toBe(true);
    expect(codes(script)).toEqual(['EMPTY_NAME']);
  });

  it('warns about names R_FindShader can never ask for', () => {
    const long = `models/${'x'.repeat(60)}`;
    const script = parse(`a.tga { { map a } }\n${long} { { map a } }\nok/a.b/c { { map a } }`);
    expect(script.diagnostics.map((d) => [d.code, d.line])).toEqual([
      ['UNREACHABLE_NAME', 1],
      ['UNREACHABLE_NAME', 2],
    ]);
  });

  it('bounds the input: length and definition count', () => {
    const long = parseShaderScript(HAIR, FILE, { maxLength: 20 });
    expect(long).toMatchObject({ ignored: true, shaders: [] });
    expect(codes(long)).toEqual(['FILE_TOO_LONG']);
    const many = parseShaderScript('a { { map a } }\n'.repeat(5), FILE, { maxShaders: 3 });
    expect(many.shaders).toHaveLength(3);
    expect(codes(many)).toEqual(['TOO_MANY_SHADERS']);
  });

  it('throws only for misuse', () => {
    expect(() => parseShaderScript(42 as unknown as string)).toThrow(TypeError);
    expect(() => parseShaderScript('', FILE, { maxLength: 0 })).toThrow(RangeError);
    expect(() => parseShaderScript('', FILE, { maxShaders: 1.5 })).toThrow(RangeError);
    expect(parseShaderScript('')).toEqual({
      shaders: [],
      diagnostics: [],
      ignored: false,
      endsIndex: false,
    });
  });
});

describe('shaderLookupName', () => {
  it('strips the extension after the last "/", cuts to 63 characters and lowercases', () => {
    expect(shaderLookupName('Models/Players/Sarge/Band.TGA')).toBe('models/players/sarge/band');
    expect(shaderLookupName('models/x.y/z')).toBe('models/x.y/z');
    expect(shaderLookupName('a'.repeat(80))).toBe('a'.repeat(63));
  });

  it('keeps backslashes: Q_stricmp tells them from slashes', () => {
    expect(shaderLookupName('Models\\X\\Y.tga')).toBe('models\\x\\y');
    expect(shaderLookupName('models\\x.y\\z')).toBe('models\\x');
  });
});

describe('buildShaderLibrary: the engine precedence', () => {
  const def = (name: string, image: string) => `${name}\n{\n  { map ${image} }\n}\n`;

  it('finds a name as R_FindShader does: any case, any extension', () => {
    const library = buildShaderLibrary([{ path: FILE, text: HAIR }]);
    expect(library.get('MODELS/players/sarge/hair.tga')?.line).toBe(2);
    expect(library.get('models/players/sarge/hair')?.line).toBe(2);
    expect(library.get('models\\players\\sarge\\hair.tga')).toBeUndefined();
    expect(library.get('')).toBeUndefined();
    expect(library.names()).toEqual(['models/players/sarge/hair']);
  });

  it('takes the first definition within one file', () => {
    const library = buildShaderLibrary([{ path: FILE, text: def('x', 'one') + def('X', 'two') }]);
    expect(library.get('x')?.stages[0].map).toBe('one');
    expect(library.diagnostics.map((d) => [d.code, d.line])).toEqual([['SHADOWED', 5]]);
  });

  it('takes the file listed last (the engine joins its list in reverse)', () => {
    const library = buildShaderLibrary([
      { path: 'scripts/mod.shader', text: def('x', 'mod') + def('only_mod', 'm') },
      { path: 'scripts/base.shader', text: def('x', 'base') },
    ]);
    expect(library.get('x')).toMatchObject({ file: 'scripts/base.shader' });
    expect(library.get('only_mod')?.file).toBe('scripts/mod.shader');
    expect(library.names()).toEqual(['x', 'only_mod']);
    expect(library.diagnostics).toEqual([
      {
        code: 'SHADOWED',
        file: 'scripts/mod.shader',
        line: 1,
        message: expect.stringContaining('scripts/base.shader line 1'),
      },
    ]);
  });

  it('reads only the first of two files with one path (the higher-priority pak)', () => {
    const library = buildShaderLibrary([
      { path: 'scripts/models.shader', text: def('x', 'new') },
      { path: 'Scripts/Models.shader', text: def('x', 'old') },
    ]);
    expect(library.get('x')?.stages[0].map).toBe('new');
    expect(codes(library)).toEqual(['IGNORED_FILE']);
  });

  it('lets a broken file lose all its definitions to the next', () => {
    const library = buildShaderLibrary([
      { path: 'scripts/good.shader', text: def('x', 'good') },
      { path: 'scripts/bad.shader', text: `${def('x', 'bad')}oops\n` },
    ]);
    expect(library.get('x')?.file).toBe('scripts/good.shader');
    expect(codes(library)).toEqual(['MISSING_OPEN_BRACE']);
  });

  it('keeps a failing definition: it still hides later ones', () => {
    const library = buildShaderLibrary([
      { path: 'scripts/a.shader', text: def('x', 'a') },
      { path: 'scripts/b.shader', text: 'x { bogus\n{ map b } }' },
    ]);
    expect(library.get('x')?.failure).toContain("'bogus'");
  });

  it('finds nothing after an empty quoted name, in later files of the joined text too', () => {
    const library = buildShaderLibrary([
      { path: 'scripts/a.shader', text: def('a', 'a') },
      { path: 'scripts/b.shader', text: `${def('b', 'b')}"" { }\n${def('c', 'c')}` },
    ]);
    expect(library.names()).toEqual(['b']);
  });

  it(`reads at most ${MAX_SHADER_FILES} files`, () => {
    const files = Array.from({ length: MAX_SHADER_FILES + 1 }, (_, i) => ({
      path: `scripts/f${i}.shader`,
      text: def(`s${i}`, 'a'),
    }));
    const library = buildShaderLibrary(files);
    expect(library.names()).toHaveLength(MAX_SHADER_FILES);
    expect(library.get(`s${MAX_SHADER_FILES}`)).toBeUndefined();
    expect(codes(library)).toEqual(['IGNORED_FILE']);
  });
});

describe('surfaceMaterial', () => {
  const library = buildShaderLibrary([
    {
      path: FILE,
      text: `${HAIR}
models/x/glow { cull back { map models/x/glow.jpg
  blendFunc add } }
models/x/lit { { map $whiteimage } { map models/x/lit.tga
  blendFunc filter } }
models/x/chrome {
  { map textures/effects/envmap.tga
    tcGen environment
    rgbGen lightingDiffuse }
  { map models/x/chrome.tga
    blendFunc blend
    rgbGen lightingDiffuse } }
models/x/grate { { map models/x/grate.tga
  alphaFunc GT0 } }
models/x/broken { { map models/x/broken.tga
  frobnicate } }
models/x/blank { { rgbGen identity } { map models/x/after.tga } }
`,
    },
  ]);

  it('gives the implicit shader for a name no script defines: the image at its name, opaque', () => {
    for (const lib of [undefined, library]) {
      expect(surfaceMaterial(lib, 'models\\players\\sarge\\band.tga')).toEqual({
        image: 'models/players/sarge/band.tga',
        imageCandidates: imageCandidates('models\\players\\sarge\\band.tga'),
        transparency: 'opaque',
        cull: 'front',
        defined: false,
      });
    }
    expect(surfaceMaterial(undefined, '')).toMatchObject({ image: undefined, imageCandidates: [] });
  });

  it('reads an alpha-tested, two-sided definition', () => {
    expect(surfaceMaterial(library, 'models/players/sarge/hair.tga')).toEqual({
      image: 'models/players/sarge/hair.tga',
      imageCandidates: imageCandidates('models/players/sarge/hair.tga'),
      transparency: 'alphaTest',
      alphaFunc: 'GE128',
      alphaTest: 0.5,
      cull: 'none',
      defined: true,
    });
    expect(surfaceMaterial(library, 'models/x/grate')).toMatchObject({
      transparency: 'alphaTest',
      alphaFunc: 'GT0',
      alphaTest: 0,
    });
  });

  it('blends when the first stage does', () => {
    expect(surfaceMaterial(library, 'models/x/glow')).toMatchObject({
      image: 'models/x/glow.jpg',
      transparency: 'blend',
      blendFunc: ['GL_ONE', 'GL_ONE'],
      cull: 'back',
    });
  });

  it('skips $whiteimage for the image, and takes transparency from the first stage', () => {
    const lit = surfaceMaterial(library, 'models/x/lit');
    expect(lit).toMatchObject({ image: 'models/x/lit.tga', transparency: 'opaque' });
    expect(lit).not.toHaveProperty('blendFunc');
  });

  it('prefers the lit skin on model coordinates to an environment map', () => {
    expect(surfaceMaterial(library, 'models/x/chrome')).toMatchObject({
      image: 'models/x/chrome.tga',
      transparency: 'opaque',
    });
  });

  it('draws a failing definition with the default image', () => {
    expect(surfaceMaterial(library, 'models/x/broken')).toMatchObject({
      image: undefined,
      imageCandidates: [],
      defined: true,
      failure: expect.stringContaining("'frobnicate'"),
    });
  });

  it('drops the stages after one without an image, as FinishShader does', () => {
    const blank = surfaceMaterial(library, 'models/x/blank');
    expect(blank).toMatchObject({ image: undefined, imageCandidates: [], defined: true });
    expect(blank).not.toHaveProperty('failure');
  });
});

describe(`shader scripts: robustness (FUZZ_SEED=${FUZZ_SEED})`, () => {
  const MAX_CASE_MS = 250;
  const PIECES = ['{', '}', '"', '//', '/*', '*/', '\n', '\r', ' ', '\0', '\u00e9', 'map', 'x'];
  const base = `${HAIR}\nmodels/x { deformVertexes wave 10 sin 0 1 0 1\n{ animMap 5 a b c\ntcMod turb 0 1 0 1\n}\n{ map $lightmap\nblendfunc filter } }\n`;

  const check = (text: string): boolean => {
    const start = performance.now();
    const script = parseShaderScript(text, FILE);
    const library = buildShaderLibrary([{ path: FILE, text }]);
    for (const name of library.names()) surfaceMaterial(library, name);
    expect(Array.isArray(script.shaders)).toBe(true);
    return performance.now() - start < MAX_CASE_MS;
  };

  it('never throws on random strings', () => {
    fc.assert(fc.property(fc.string({ unit: 'binary', maxLength: 400 }), check), {
      seed: FUZZ_SEED | 0,
      numRuns: 1000,
    });
    fc.assert(
      fc.property(fc.array(fc.constantFrom(...PIECES), { maxLength: 200 }), (parts) =>
        check(parts.join('')),
      ),
      { seed: FUZZ_SEED | 0, numRuns: 1000 },
    );
  });

  it('never throws on mutations of a valid script', () => {
    fc.assert(
      fc.property(
        fc.array(
          fc.record({
            at: fc.nat(base.length),
            cut: fc.nat(8),
            insert: fc.constantFrom('', ...PIECES),
          }),
          { minLength: 1, maxLength: 8 },
        ),
        (edits) => {
          let text = base;
          for (const e of edits) {
            const at = Math.min(e.at, text.length);
            text = text.slice(0, at) + e.insert + text.slice(at + e.cut);
          }
          return check(text);
        },
      ),
      { seed: FUZZ_SEED | 0, numRuns: 2000 },
    );
  });

  it('stays linear on hostile input', () => {
    const rand = prng(FUZZ_SEED);
    const nested = `a ${'{ '.repeat(20000)}${'} '.repeat(20000)}`;
    // Tokens that ParseShader takes for braces and SkipBracedSection does not: parses overlap.
    const overlapping = '{a {a }x nopicmip nopicmip '.repeat(20000);
    const names = Array.from({ length: 20000 }, () => `n${Math.floor(rand() * 1e6)} { }`).join(
      '\n',
    );
    // Linear in the input: each finishes well inside the test's time limit.
    for (const text of [nested, overlapping, names]) {
      expect(buildShaderLibrary([{ path: FILE, text }]).names().length).toBeGreaterThanOrEqual(0);
    }
  });
});

/**
 * The shader scripts of a pk3 in the order FS_ListFiles lists one pak: its central directory
 * order, first copy of each path.
 */
function pk3Scripts(bytes: Uint8Array = readOpenArenaPk3()): { path: string; text: string }[] {
  const archive = PK3Archive.open(bytes);
  return archive.entries
    .filter((e) => /^scripts\/[^/]+\.shader$/.test(e.path))
    .map((e) => ({ path: e.path, text: archive.readText(e) }));
}

// Real content tests fail, never skip, without the pack: .ci/run installs it.
describe('shader scripts: the OpenArena player pack', () => {
  const files = pk3Scripts();
  const library = buildShaderLibrary(files);

  it('reads all 17 scripts: no file ignored, no definition failing', () => {
    expect(files).toHaveLength(17);
    expect(library.names()).toHaveLength(177);
    expect(library.names().filter((n) => library.get(n)?.failure !== undefined)).toEqual([]);
    // ayumi's "cull front" is no keyword of the engine; angelyss defines hnt/hair twice.
    expect(library.diagnostics.map((d) => [d.file, d.line, d.code])).toEqual([
      ['scripts/player_ayumi.shader', 61, 'BAD_VALUE'],
      ['scripts/player_angelyss.shader', 255, 'SHADOWED'],
    ]);
  });

  it('gives the materials the skins name', () => {
    expect(surfaceMaterial(library, 'models/players/sergei/hairs.tga')).toMatchObject({
      image: 'models/players/sergei/hairs.tga',
      transparency: 'alphaTest',
      alphaTest: 0.5,
      cull: 'none',
    });
    expect(surfaceMaterial(library, 'models/players/gargoyle/membranecray.tga')).toMatchObject({
      image: 'models/players/gargoyle/wings.tga',
      transparency: 'blend',
      blendFunc: ['GL_SRC_ALPHA', 'GL_ONE_MINUS_SRC_ALPHA'],
    });
    expect(surfaceMaterial(library, 'models/players/ayumi/bodytrans')).toMatchObject({
      transparency: 'alphaTest',
      cull: 'front',
    });
    // Not every skin shader has a script: sarge's are implicit.
    expect(surfaceMaterial(library, 'models/players/sarge/band.tga').defined).toBe(false);
  });

  it('the lazy index gives each definition the full parse gives, for every script', () => {
    for (const { path, text } of files) {
      const parsed = parseShaderScript(text, path);
      const indexed = indexShaderScript(text, path);
      expect(indexed.ignored, path).toBe(parsed.ignored);
      expect(indexed.endsIndex, path).toBe(parsed.endsIndex);
      expect(
        indexed.shaders.map((s) => [s.name, s.line]),
        path,
      ).toEqual(parsed.shaders.map((s) => [s.name, s.line]));
      // Read in order, the definitions' diagnostics come in the full parse's order too.
      for (let i = 0; i < parsed.shaders.length; i++) {
        expect(indexed.define(i), `${path}: ${parsed.shaders[i].name}`).toEqual(parsed.shaders[i]);
      }
      expect(indexed.diagnostics, path).toEqual(parsed.diagnostics);
    }
    // And the library answers with the definition the engine finds (the first in the joined text).
    for (const name of library.names()) {
      const first = files
        .slice()
        .reverse()
        .flatMap(({ path, text }) => parseShaderScript(text, path).shaders)
        .find((s) => s.name === name);
      expect(library.get(name), name).toEqual(first);
    }
  });

  it('reads the other installed packs too, if any has scripts', () => {
    const dir = dirname(OPENARENA_PK3);
    for (const name of readdirSync(dir).filter((n) => /\.pk3$/i.test(n))) {
      const scripts = buildShaderLibrary(pk3Scripts(new Uint8Array(readFileSync(join(dir, name)))));
      const broken = scripts.names().filter((n) => scripts.get(n)?.failure !== undefined);
      expect(broken.length, name).toBeLessThanOrEqual(scripts.names().length / 4);
    }
  });
});
