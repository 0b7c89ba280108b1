/**
 * The package's shaders without their comments and layout, for the library builds
 * (vite.lib.config.ts): the GLSL in shaders/ is commented for readers, and those comments were
 * about a third of its bytes in every bundle. The page and the tests load the files as they are.
 */
import { readFileSync } from 'node:fs';
import type { Plugin } from 'vite';

/** Characters next to which a space is never needed between two tokens. */
const PUNCTUATION = /\s*([;,{}()[\]])\s*/g;

/**
 * `source` with its comments removed and each line trimmed, runs of blanks made one space and
 * blank lines dropped; outside preprocessor lines, no spaces around `; , { } ( ) [ ]` either.
 * The token stream and the preprocessor lines stay as they were (a directive ends at its line,
 * and a `#define NAME (x)` would change meaning without its space, so `#` lines keep theirs).
 */
export function minifyGLSL(source: string): string {
  const text = source
    .replace(/\/\*[\s\S]*?\*\//g, ' ')
    .replace(/\/\/.*$/gm, '')
    .replace(/\r\n?/g, '\n');
  const lines: string[] = [];
  for (const raw of text.split('\n')) {
    let line = raw.trim().replace(/[ \t]+/g, ' ');
    if (line === '') {
      // A line continuation needs its next line, even an empty one.
      if (lines.at(-1)?.endsWith('\\')) lines.push(line);
      continue;
    }
    const directive = line.startsWith('#') || lines.at(-1)?.endsWith('\\');
    if (!directive) line = line.replace(PUNCTUATION, '$1');
    lines.push(line);
  }
  return lines.join('\n');
}

/** A GLSL file of the package's, as imported with `?raw`. */
const SHADER_RAW = /\.(vert|frag|glsl)\?raw$/;

/**
 * Vite plugin: `import x from './a.frag?raw'` gives the minified source ({@link minifyGLSL}).
 */
export function glslMinify(): Plugin {
  return {
    name: 'md3-toon:glsl-minify',
    enforce: 'pre',
    load(id) {
      if (!SHADER_RAW.test(id)) return undefined;
      const file = id.slice(0, -'?raw'.length);
      this.addWatchFile(file);
      return `export default ${JSON.stringify(minifyGLSL(readFileSync(file, 'utf8')))};`;
    },
  };
}

/** three.js's bundled build, whose shader chunks and shader library are string constants. */
const THREE_BUILD = /\/node_modules\/three\/build\/three\.module\.js$/;
/** A top-level constant of one string literal, as three.js's build writes its GLSL. */
const STRING_CONSTANT = /^((?:var|const) [\w$]+ = )("(?:[^"\\\n]|\\.)*");$/gm;

/**
 * Vite plugin for a bundle with three.js inside (the standalone element): three.js's own GLSL,
 * the shader chunks and library its WebGLRenderer carries whole, minified as the package's
 * ({@link minifyGLSL}). Only top-level string constants of more than one line are touched: three's
 * build declares each chunk so (`var alphahash_fragment = "#ifdef ...";`).
 */
export function threeGLSLMinify(): Plugin {
  return {
    name: 'md3-toon:three-glsl-minify',
    transform(code, id) {
      if (!THREE_BUILD.test(id)) return undefined;
      // Each constant stays on its own line, so the lines map as they were.
      const out = code.replace(STRING_CONSTANT, (whole, head: string, literal: string) => {
        let value: unknown;
        try {
          value = JSON.parse(literal);
        } catch {
          return whole;
        }
        if (typeof value !== 'string' || !value.includes('\n')) return whole;
        return `${head}${JSON.stringify(minifyGLSL(value))};`;
      });
      return { code: out, map: null };
    },
  };
}
