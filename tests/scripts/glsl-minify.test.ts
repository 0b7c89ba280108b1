import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ShaderChunk } from 'three';
import { describe, expect, it } from 'vitest';
import { minifyGLSL, threeGLSLMinify } from '../../scripts/glsl-minify.js';

const SHADERS = fileURLToPath(new URL('../../shaders', import.meta.url));
const files = readdirSync(SHADERS).filter((f) => /\.(vert|frag|glsl)$/.test(f));

/**
 * The source as the GLSL preprocessor sees it: comments dropped, one entry per directive line
 * (its tokens), and the tokens of everything else.
 */
function tokens(source: string): string[] {
  const text = source.replace(/\/\*[\s\S]*?\*\//g, ' ').replace(/\/\/.*$/gm, '');
  const out: string[] = [];
  for (const line of text.split('\n')) {
    const words = line.match(/[A-Za-z_]\w*|\d[\w.]*|\.\d\w*|[^\s\w]/g) ?? [];
    if (line.trim().startsWith('#')) out.push(`${words.join(' ')} <end of directive>`);
    else out.push(...words);
  }
  return out;
}

describe('minifyGLSL', () => {
  it.each(files)('keeps the tokens and directive lines of %s', (file) => {
    const source = readFileSync(join(SHADERS, file), 'utf8');
    const minified = minifyGLSL(source);
    expect(tokens(minified)).toEqual(tokens(source));
    expect(minified).not.toMatch(/\/\/|\/\*|\n\n|^\s|\s$/);
    expect(minified.length).toBeLessThan(source.length);
  });

  it('drops comments and layout but never the space a directive needs', () => {
    const source = [
      '// a comment',
      '#define SCALE (2.0)  // object-like: its body is (2.0)',
      '#define F(x) ((x) * SCALE)',
      '  uniform float  a ; /* block',
      '  comment */',
      'float f( float x ) {',
      '  return F( x ) + a;',
      '}',
      '',
    ].join('\n');
    expect(minifyGLSL(source)).toBe(
      [
        '#define SCALE (2.0)',
        '#define F(x) ((x) * SCALE)',
        'uniform float a;',
        'float f(float x){',
        'return F(x)+ a;',
        '}',
      ].join('\n'),
    );
  });
});

describe('threeGLSLMinify', () => {
  const id = fileURLToPath(import.meta.resolve('three'));
  const code = readFileSync(id, 'utf8');
  const transform = threeGLSLMinify().transform as (code: string, id: string) => { code: string };
  const out = transform(code, id).code;
  /** Each top-level string constant of a build, by its declaration. */
  const constants = (text: string) =>
    new Map(
      [...text.matchAll(/^((?:var|const) [\w$]+) = ("(?:[^"\\\n]|\\.)*");$/gm)].map((m) => [
        m[1],
        JSON.parse(m[2]) as string,
      ]),
    );

  it("minifies three.js's shader chunks in its build, keeping their tokens and directive lines", () => {
    expect(id).toMatch(/three\.module\.js$/);
    const before = constants(code);
    const after = constants(out);
    expect([...after.keys()]).toEqual([...before.keys()]);
    let changed = 0;
    for (const [name, value] of before) {
      expect(tokens(after.get(name)!), name).toEqual(tokens(value));
      if (after.get(name) !== value) changed++;
    }
    // Every shader chunk the renderer carries is one of them.
    const values = new Set(before.values());
    const chunks = Object.values(ShaderChunk as Record<string, string>);
    expect(chunks.filter((c) => c.includes('\n') && !values.has(c))).toEqual([]);
    expect(changed).toBeGreaterThan(100);
    expect(code.length - out.length).toBeGreaterThan(10_000);
  });

  it('leaves other files alone', () => {
    expect(transform('var a = "x\\n  y";', '/src/a.js')).toBeUndefined();
  });
});
