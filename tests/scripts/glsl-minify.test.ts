import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { minifyGLSL } from '../../scripts/glsl-minify.js';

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
