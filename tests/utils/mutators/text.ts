/**
 * Token-level mutations of Quake 3 text (.skin, animation.cfg, shader scripts): a token replaced,
 * inserted, deleted, duplicated or swapped; braces, quotes, commas, NULs, comment openers and
 * closers, huge and odd numbers, names at MAX_QPATH and tokens at MAX_TOKEN_CHARS, non-ASCII and
 * a byte-order mark, the format's own keywords; newlines dropped or added; the text cut at a token
 * boundary; a line or the whole text repeated past the formats' limits.
 */
import type { Random } from '../fuzz.js';
import { type Log, weighted } from './bytes.js';

/** The pieces of a text: tokens, white space and comments, each with its start. */
interface Piece {
  readonly text: string;
  readonly at: number;
  readonly space: boolean;
}

const PIECES = /\/\/[^\n]*|\/\*[\s\S]*?(\*\/|$)|"[^"\n]*"?|[{}(),]|[^\s{}(),"]+|\s+/g;

function pieces(text: string): Piece[] {
  const out: Piece[] = [];
  for (const m of text.matchAll(PIECES)) {
    out.push({ text: m[0], at: m.index, space: /^\s/.test(m[0]) });
  }
  return out;
}

const long = (n: number) => 'x'.repeat(n);

/** Tokens every Quake 3 text format trips on. */
const COMMON = [
  '{',
  '}',
  '"',
  '""',
  '" "',
  ',',
  ',,',
  '\0',
  '//',
  '/*',
  '*/',
  '/* x',
  '\r',
  '\r\n',
  '\t',
  '\uFEFF',
  'é',
  '\u00ff',
  '\u2028',
  '0',
  '-1',
  '-0',
  '+5',
  '1e309',
  '-1e309',
  '1e-400',
  'NaN',
  'Infinity',
  '0x10',
  '2147483647',
  '2147483648',
  '-2147483649',
  '99999999999999999999',
  '1.5',
  '.5',
  '5.',
  long(63),
  long(64),
  long(1023),
  long(1024),
  long(1025),
];

export const SKIN_WORDS = [
  'tag_head',
  'tag_torso',
  'tag_',
  'h_head',
  'u_torso',
  'l_legs',
  'models/players/x/skin.tga',
  'models\\players\\x\\skin',
  '"quoted name"',
];

export const ANIMATION_WORDS = [
  'sex',
  'm',
  'f',
  'n',
  'x',
  'headoffset',
  'footsteps',
  'default',
  'boot',
  'flesh',
  'mech',
  'energy',
  'bogus',
  'fixedlegs',
  'fixedtorso',
  '25',
  '30',
  '1000',
  '1001',
  '0 0 0 0',
  '10 5 0 20',
  '100 0 10 15',
];

export const SHADER_WORDS = [
  'models/players/x/skin',
  'textures/x.tga',
  'map',
  'clampmap',
  '$lightmap',
  '$whiteimage',
  '*white',
  'animMap',
  '10',
  'videoMap',
  'blendFunc',
  'add',
  'filter',
  'blend',
  'GL_ONE',
  'GL_ZERO',
  'GL_SRC_ALPHA',
  'GL_ONE_MINUS_SRC_ALPHA',
  'alphaFunc',
  'GT0',
  'GE128',
  'LT128',
  'cull',
  'none',
  'disable',
  'twosided',
  'back',
  'deformVertexes',
  'wave',
  'sin',
  'noise',
  'autosprite',
  'tcMod',
  'scroll',
  'turb',
  'scale',
  'stretch',
  'transform',
  'rotate',
  'tcGen',
  'environment',
  'vector',
  '( 1 0 0 )',
  'rgbGen',
  'alphaGen',
  'identity',
  'lightingDiffuse',
  'entity',
  'const',
  'surfaceparm',
  'nomarks',
  'trans',
  'nopicmip',
  'nomipmaps',
  'sort',
  'additive',
  'depthWrite',
  'depthFunc',
  'equal',
  'fogparms',
  'skyparms',
  'q3map_surfacelight',
  'qer_editorimage',
  '{ map $lightmap }',
  '{\n}',
];

function insertAt(text: string, at: number, insert: string): string {
  return text.slice(0, at) + insert + text.slice(at);
}

/** Longest text a mutation may grow to: past every format's limit, small enough to stay fast. */
const MAX_TEXT = 1 << 17;

type Op = (text: string, ps: Piece[], words: readonly string[], r: Random, log: Log) => string;

const show = (s: string) =>
  s.length > 24 ? `${JSON.stringify(s.slice(0, 12))}… (${s.length} chars)` : JSON.stringify(s);

const token = (ps: Piece[], r: Random): Piece | undefined => {
  const tokens = ps.filter((p) => !p.space);
  return tokens.length === 0 ? undefined : r.pick(tokens);
};

const word = (words: readonly string[], r: Random) =>
  r.chance(0.5) ? r.pick(words) : r.pick(COMMON);

const OPS: readonly (readonly [number, Op])[] = [
  [
    20,
    (text, ps, words, r, log) => {
      const p = token(ps, r);
      if (p === undefined) return text;
      const w = word(words, r);
      log.push(`replace token ${show(p.text)} at ${p.at} with ${show(w)}`);
      return text.slice(0, p.at) + w + text.slice(p.at + p.text.length);
    },
  ],
  [
    20,
    (text, ps, words, r, log) => {
      const at = ps.length === 0 ? 0 : r.pick(ps).at;
      const w = word(words, r);
      const sep = r.pick(['', ' ', '\n']);
      log.push(`insert ${show(w + sep)} at ${at}`);
      return insertAt(text, at, w + sep);
    },
  ],
  [
    8,
    (text, ps, _w, r, log) => {
      const p = token(ps, r);
      if (p === undefined) return text;
      log.push(`delete token ${show(p.text)} at ${p.at}`);
      return text.slice(0, p.at) + text.slice(p.at + p.text.length);
    },
  ],
  [
    5,
    (text, ps, _w, r, log) => {
      const p = token(ps, r);
      if (p === undefined) return text;
      log.push(`duplicate token ${show(p.text)} at ${p.at}`);
      return insertAt(text, p.at, `${p.text} `);
    },
  ],
  [
    5,
    (text, ps, _w, r, log) => {
      const a = token(ps, r);
      const b = token(ps, r);
      if (a === undefined || b === undefined || a === b) return text;
      const [x, y] = a.at < b.at ? [a, b] : [b, a];
      log.push(`swap tokens ${show(x.text)} at ${x.at} and ${show(y.text)} at ${y.at}`);
      return (
        text.slice(0, x.at) +
        y.text +
        text.slice(x.at + x.text.length, y.at) +
        x.text +
        text.slice(y.at + y.text.length)
      );
    },
  ],
  [
    6,
    (text, ps, _w, r, log) => {
      const spaces = ps.filter((p) => p.space && p.text.includes('\n'));
      if (spaces.length === 0 || r.chance(0.3)) {
        const p = token(ps, r);
        if (p === undefined) return text;
        log.push(`newline before ${show(p.text)} at ${p.at}`);
        return insertAt(text, p.at, '\n');
      }
      const p = r.pick(spaces);
      log.push(`join lines at ${p.at}`);
      return `${text.slice(0, p.at)} ${text.slice(p.at + p.text.length)}`;
    },
  ],
  [
    6,
    (text, ps, _w, r, log) => {
      const at = ps.length === 0 ? 0 : r.pick(ps).at + r.pick([0, 0, 1]);
      log.push(`truncate to ${at} chars`);
      return text.slice(0, at);
    },
  ],
  [
    3,
    (text, _ps, _w, r, log) => {
      const lines = text.split('\n');
      const i = r.int(lines.length);
      const n = r.pick([2, 10, 300, 3000]);
      log.push(`repeat line ${i + 1} ${n} times`);
      lines.splice(i, 0, ...Array.from({ length: n - 1 }, () => lines[i]));
      return lines.join('\n');
    },
  ],
  [
    2,
    (text, _ps, _w, r, log) => {
      const n = r.pick([2, 3, 20]);
      log.push(`whole text ${n} times`);
      return text.repeat(n);
    },
  ],
  [
    4,
    (text, _ps, _w, r, log) => {
      if (text.length === 0) return text;
      const at = r.int(text.length);
      const c = r.pick(['\0', '"', '{', '}', '/', '*', ',', '\n', ' ', '\x7f', '\x01', 'ÿ']);
      log.push(`char ${at} = ${show(c)}`);
      return text.slice(0, at) + c + text.slice(at + 1);
    },
  ],
];

/** One to four token-level mutations of `source`, mostly one. */
export function mutateText(source: string, words: readonly string[], r: Random, log: Log): string {
  let text = source;
  const steps = r.chance(0.6) ? 1 : r.range(2, 4);
  for (let i = 0; i < steps; i++) {
    const before = log.length;
    text = weighted(r, OPS)(text, pieces(text), words, r, log);
    if (log.length === before) {
      // Nothing to change (no token to delete in an empty text): insert a token instead.
      const w = word(words, r);
      log.push(`insert ${show(w)} at 0`);
      text = w + text;
    }
    if (text.length > MAX_TEXT) {
      text = text.slice(0, MAX_TEXT);
      log.push(`cut to ${MAX_TEXT} chars`);
    }
  }
  return text;
}
