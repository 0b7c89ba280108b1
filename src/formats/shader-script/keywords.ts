/** Keyword tables and value readers ParseShader and ParseStage share. */
import { asciiLower } from '../q3.js';
import type { AlphaFunc, BlendFactor } from './types.js';

/** A case-insensitive keyword table (Q_stricmp) mapping to the engine's spelling. */
function keywords<T extends string>(spaced: string): ReadonlyMap<string, T> {
  return new Map(spaced.split(' ').map((w) => [asciiLower(w), w as T]));
}

const GL = 'GL_ONE GL_ZERO GL_SRC_ALPHA GL_ONE_MINUS_SRC_ALPHA GL_DST_ALPHA GL_ONE_MINUS_DST_ALPHA';
export const SRC_FACTORS = keywords<BlendFactor>(
  `${GL} GL_DST_COLOR GL_ONE_MINUS_DST_COLOR GL_SRC_ALPHA_SATURATE`,
);
export const DST_FACTORS = keywords<BlendFactor>(`${GL} GL_SRC_COLOR GL_ONE_MINUS_SRC_COLOR`);
export const BLEND_SHORTHANDS: ReadonlyMap<string, readonly [BlendFactor, BlendFactor]> = new Map([
  ['add', ['GL_ONE', 'GL_ONE']],
  ['filter', ['GL_DST_COLOR', 'GL_ZERO']],
  ['blend', ['GL_SRC_ALPHA', 'GL_ONE_MINUS_SRC_ALPHA']],
]);
export const ALPHA_FUNCS = keywords<AlphaFunc>('GT0 LT128 GE128');
export const GEN_FUNCS = keywords('sin square triangle sawtooth inversesawtooth noise');
const COLOR_GENS = 'identity entity oneMinusEntity vertex oneMinusVertex';
export const RGB_GENS = keywords(`${COLOR_GENS} identityLighting exactVertex lightingDiffuse`);
export const ALPHA_GENS = keywords(`${COLOR_GENS} lightingSpecular`);
export const SORTS = keywords(
  'portal sky opaque decal seeThrough banner additive nearest underwater',
);
/** ParseTexMod's subtypes and how many values each takes (stretch: a function name and four). */
export const TC_MODS: Readonly<Record<string, number>> = {
  turb: 4,
  scale: 2,
  scroll: 2,
  stretch: 5,
  transform: 6,
  rotate: 1,
  entitytranslate: 0,
};
/** Characters of ParseStage's tcMod buffer (char buffer[1024], Q_strcat). */
export const TCMOD_BUFFER = 1023;

/** Finds `word` in a {@link keywords} table as Q_stricmp does. */
export function pick<T extends string>(table: ReadonlyMap<string, T>, word: string): T | undefined {
  return table.get(asciiLower(word));
}

/** C's atof, for the values the engine reads with it (0 where nothing parses). */
export function atof(token: string): number {
  const v = Number.parseFloat(token);
  return Number.isNaN(v) ? 0 : v;
}
