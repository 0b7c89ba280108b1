/**
 * Quake 3 player animation.cfg files, read as ioquake3's CG_ParseAnimationFile
 * (code/cgame/cg_players.c) reads them with COM_Parse (code/qcommon/q_shared.c), and the frame
 * stepping of its CG_RunLerpFrame. The engine reads a stream of tokens and lets rows run across
 * lines; this parser also wants one row per line and throws where the engine would misread.
 * The tokeniser is in q3-tokens.ts, the animation table in animation.ts and the frame stepping in
 * animation-time.ts; this module re-exports their public names.
 */

import {
  ANIMATION_INDEX,
  ANIMATION_NAMES,
  type Animation,
  type AnimationName,
  MAX_ANIMATIONS,
  REQUIRED_ANIMATIONS,
} from './animation.js';
import { asciiLower } from './q3.js';
import { type Fail, type Token, tokenize } from './q3-tokens.js';
import { Q3TextError, type TextWarning } from './text-error.js';

export * from './animation.js';
export { type FramePosition, frameForTime } from './animation-time.js';

/**
 * Largest animation.cfg in bytes the engine reads: CG_ParseAnimationFile refuses
 * `len >= sizeof(text) - 1` with a 20000-byte buffer.
 */
export const MAX_ANIMATION_CFG_BYTES = 19998;

const LABEL = 'animation.cfg';
const GESTURE = ANIMATION_INDEX.TORSO_GESTURE;
const LEGS_WALKCR = ANIMATION_INDEX.LEGS_WALKCR;
const TORSO_GETFLAG = ANIMATION_INDEX.TORSO_GETFLAG;
const INT32_MAX = 2 ** 31 - 1;
/** first num loop fps */
const ROW_TOKENS = 4;
const MS_PER_SECOND = 1000;
const INTEGER = /^[-+]?\d+$/;
const DECIMAL = /^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/;

/** cgame's gender_t, by the letter the engine looks at. */
export type Sex = 'm' | 'f' | 'n';
/** cgame's footstep_t; the file's "default" is 'normal'. */
export type Footsteps = 'normal' | 'boot' | 'flesh' | 'mech' | 'energy';

const FOOTSTEPS: Readonly<Record<string, Footsteps>> = {
  default: 'normal',
  normal: 'normal',
  boot: 'boot',
  flesh: 'flesh',
  mech: 'mech',
  energy: 'energy',
};

/** A parsed animation.cfg. */
export interface AnimationConfig {
  readonly sex: Sex;
  readonly headOffset: readonly [number, number, number];
  readonly footsteps: Footsteps;
  readonly fixedLegs: boolean;
  readonly fixedTorso: boolean;
  /** first(LEGS_WALKCR) - first(TORSO_GESTURE) as written: subtracted from every LEGS_ row. */
  readonly legsSkip: number;
  /** All 36 animations, indexed as {@link ANIMATION_NAMES}. */
  readonly animations: readonly Animation[];
  readonly byName: Readonly<Record<AnimationName, Animation>>;
  /**
   * Unknown tokens and footsteps values the engine prints and ignores, and rows with 0 frames
   * (accepted by the engine, which then shows frame first - 1).
   */
  readonly warnings: readonly TextWarning[];
}

function utf8Length(s: string): number {
  let bytes = 0;
  for (const ch of s) {
    const c = ch.codePointAt(0) ?? 0;
    bytes += c < 0x80 ? 1 : c < 0x800 ? 2 : c < 0x10000 ? 3 : 4;
  }
  return bytes;
}

/** The engine's `(int)(1000 / fps)` with fps a C float. */
function frameLerpFor(fps: number): number {
  return Math.trunc(Math.fround(MS_PER_SECOND / Math.fround(fps)));
}

interface Header {
  sex: Sex;
  headOffset: [number, number, number];
  footsteps: Footsteps;
  fixedLegs: boolean;
  fixedTorso: boolean;
}

/** Reads the optional keywords; returns the index of the first row token. */
function parseHeader(
  tokens: readonly Token[],
  header: Header,
  warnings: TextWarning[],
  fail: Fail,
): number {
  let i = 0;
  /** The `count` tokens after a keyword, all on its line. */
  const values = (keyword: Token, count: number): Token[] => {
    const found = tokens.slice(i + 1, i + 1 + count).filter((t) => t.line === keyword.line);
    if (found.length < count) {
      fail(
        'MISSING_VALUE',
        `${keyword.text}: expected ${count === 1 ? 'a value' : `${count} values`} on the same line, got ${found.length}`,
        keyword.line,
      );
    }
    i += 1 + count;
    return found;
  };

  while (i < tokens.length) {
    const token = tokens[i];
    switch (asciiLower(token.text)) {
      case 'footsteps': {
        const [value] = values(token, 1);
        const footsteps = FOOTSTEPS[asciiLower(value.text)];
        if (footsteps === undefined) {
          warnings.push({
            line: value.line,
            message: `unknown footsteps value '${value.text}' ignored`,
          });
        } else {
          header.footsteps = footsteps;
        }
        continue;
      }
      case 'headoffset': {
        const found = values(token, 3);
        found.forEach((value, axis) => {
          if (!DECIMAL.test(value.text)) {
            fail('BAD_VALUE', `headoffset: '${value.text}' is not a number`, value.line);
          }
          header.headOffset[axis] = Number(value.text);
        });
        continue;
      }
      case 'sex': {
        const [value] = values(token, 1);
        const letter = asciiLower(value.text[0]);
        if (letter !== 'm' && letter !== 'f' && letter !== 'n') {
          fail('BAD_VALUE', `sex: '${value.text}' is not m, f or n`, value.line);
        }
        header.sex = letter;
        continue;
      }
      case 'fixedlegs':
        header.fixedLegs = true;
        i++;
        continue;
      case 'fixedtorso':
        header.fixedTorso = true;
        i++;
        continue;
    }
    // The engine starts the rows at the first token whose first character is a digit.
    const first = token.text.charCodeAt(0);
    if (first >= 0x30 && first <= 0x39) return i;
    if (DECIMAL.test(token.text)) {
      fail(
        'BAD_ROW_START',
        `'${token.text}': the engine starts animation rows only at a token beginning with a digit`,
        token.line,
      );
    }
    warnings.push({ line: token.line, message: `unknown token '${token.text}' ignored` });
    i++;
  }
  return i;
}

interface RawRow {
  readonly line: number;
  readonly firstFrame: number;
  readonly num: number;
  readonly loopFrames: number;
  /** Kept as text for messages; a valid decimal. */
  readonly fps: string;
}

/** Reads the row starting at tokens[i]: four numbers, alone on their line. */
function readRow(tokens: readonly Token[], i: number, name: AnimationName, fail: Fail): RawRow {
  const line = tokens[i].line;
  let count = 0;
  while (i + count < tokens.length && tokens[i + count].line === line) count++;
  if (count !== ROW_TOKENS) {
    const extra = count > ROW_TOKENS ? ` ('${tokens[i + ROW_TOKENS].text}' ...)` : '';
    fail(
      count < ROW_TOKENS ? 'TRUNCATED_ROW' : 'EXTRA_TOKENS',
      `${name}: expected 4 numbers (first num loop fps), got ${count}${extra}`,
      line,
    );
  }
  const integer = (token: Token, column: string): number => {
    if (!INTEGER.test(token.text)) {
      fail('BAD_NUMBER', `${name}: ${column} '${token.text}' is not an integer`, line);
    }
    const n = Number(token.text);
    if (Math.abs(n) > INT32_MAX) {
      fail('OUT_OF_RANGE', `${name}: ${column} ${token.text} is too large`, line);
    }
    return n;
  };
  const firstFrame = integer(tokens[i], 'first frame');
  const num = integer(tokens[i + 1], 'frame count');
  const loopFrames = integer(tokens[i + 2], 'loop frame count');
  const fps = tokens[i + 3].text;
  if (!DECIMAL.test(fps)) fail('BAD_NUMBER', `${name}: fps '${fps}' is not a number`, line);
  return { line, firstFrame, num, loopFrames, fps };
}

/**
 * Parses an animation.cfg with the engine's semantics: optional keywords (sex, headoffset,
 * footsteps, fixedlegs, fixedtorso; any case) until the first token starting with a digit, then
 * rows "first num loop fps" for the 25 required animations and up to six Team Arena ones (absent
 * ones copy TORSO_GESTURE, not reversed). LEGS_ rows lose `legsSkip` from their first frame; a
 * negative num means reversed; fps 0 means 1. LEGS_BACKCR and LEGS_BACKWALK are reversed copies
 * of LEGS_WALKCR and LEGS_WALK; the FLAG_ animations are the engine's constants.
 *
 * @param file - path used in error messages
 * @throws {@link Q3TextError} where the engine would misread or refuse the file: a row not alone on
 *   its line or short of four numbers, a non-numeric or non-integer value, missing rows, a negative
 *   first frame (after the skip), a loop outside 0..num, a negative fps or one
 *   over 1000 (a 0 ms frame), a keyword without its value on its line, an over-long file
 *
 * @example
 * const cfg = parseAnimationCfg(text, 'models/players/sarge/animation.cfg');
 * cfg.byName.LEGS_RUN.firstFrame // already shifted down by cfg.legsSkip
 */
export function parseAnimationCfg(text: string, file?: string): AnimationConfig {
  const fail: Fail = (code, detail, line) => {
    throw new Q3TextError(code, detail, { file, line, label: LABEL });
  };
  const bytes = utf8Length(text);
  if (bytes > MAX_ANIMATION_CFG_BYTES) {
    fail('FILE_TOO_LONG', `${bytes} bytes; the engine reads at most ${MAX_ANIMATION_CFG_BYTES}`, 1);
  }
  const { tokens, lastLine } = tokenize(text, fail);
  const warnings: TextWarning[] = [];
  const header: Header = {
    sex: 'm',
    headOffset: [0, 0, 0],
    footsteps: 'normal',
    fixedLegs: false,
    fixedTorso: false,
  };
  let i = parseHeader(tokens, header, warnings, fail);

  const animations: Animation[] = [];
  let legsSkip = 0;
  for (let index = 0; index < MAX_ANIMATIONS; index++) {
    const name = ANIMATION_NAMES[index];
    if (i >= tokens.length) {
      if (index < TORSO_GETFLAG) {
        fail(
          'MISSING_ROWS',
          `${name}: missing; expected ${REQUIRED_ANIMATIONS} animation rows, got ${index}`,
          lastLine,
        );
      }
      animations.push({
        ...animations[GESTURE],
        name,
        reversed: false,
        flipflop: false,
        line: undefined,
      });
      continue;
    }
    const row = readRow(tokens, i, name, fail);
    const { line, num, loopFrames } = row;
    i += ROW_TOKENS;
    let firstFrame = row.firstFrame;
    if (index === LEGS_WALKCR) legsSkip = firstFrame - animations[GESTURE].firstFrame;
    const skipped = index >= LEGS_WALKCR && index < TORSO_GETFLAG;
    if (skipped) firstFrame -= legsSkip;
    if (firstFrame < 0) {
      const after = skipped ? ` after subtracting the leg skip ${legsSkip}` : '';
      fail('OUT_OF_RANGE', `${name}: first frame ${firstFrame}${after} is negative`, line);
    }
    const numFrames = Math.abs(num);
    if (numFrames === 0) {
      // merman's LEGS_TURN in the OpenArena pack is "192 0 0 0": the engine takes it.
      warnings.push({ line, message: `${name}: frame count 0; the engine shows frame first - 1` });
    }
    if (loopFrames < 0 || loopFrames > numFrames) {
      fail(
        'OUT_OF_RANGE',
        `${name}: loop frame count ${loopFrames} is outside 0..${numFrames}`,
        line,
      );
    }
    let fps = Number(row.fps);
    if (fps < 0) fail('OUT_OF_RANGE', `${name}: fps ${row.fps} is negative`, line);
    if (Math.fround(fps) === 0) fps = 1;
    const frameLerp = frameLerpFor(fps);
    if (!(frameLerp >= 1)) {
      fail('OUT_OF_RANGE', `${name}: fps ${row.fps} gives frames shorter than 1 ms`, line);
    }
    animations.push({
      name,
      firstFrame,
      numFrames,
      loopFrames,
      fps,
      frameLerp,
      reversed: num < 0,
      flipflop: false,
      line,
    });
  }
  if (i < tokens.length) {
    fail(
      'EXTRA_TOKENS',
      `'${tokens[i].text}' after the last animation row (${ANIMATION_NAMES[MAX_ANIMATIONS - 1]})`,
      tokens[i].line,
    );
  }

  animations.push(...engineAnimations(animations));
  const byName = Object.fromEntries(animations.map((a) => [a.name, a])) as Record<
    AnimationName,
    Animation
  >;
  return { ...header, legsSkip, animations, byName, warnings };
}

/** LEGS_BACKCR, LEGS_BACKWALK and the FLAG_ animations, as CG_ParseAnimationFile sets them. */
function engineAnimations(animations: readonly Animation[]): Animation[] {
  const derived = (name: AnimationName, from: Animation, reversed: boolean): Animation => ({
    ...from,
    name,
    reversed,
    line: undefined,
  });
  const flag = (
    name: AnimationName,
    firstFrame: number,
    numFrames: number,
    loopFrames: number,
    fps: number,
    reversed: boolean,
  ): Animation => ({
    name,
    firstFrame,
    numFrames,
    loopFrames,
    fps,
    // The engine writes these as integer divisions, 1000 / 15 and 1000 / 20.
    frameLerp: Math.trunc(MS_PER_SECOND / fps),
    reversed,
    flipflop: false,
    line: undefined,
  });
  return [
    derived('LEGS_BACKCR', animations[LEGS_WALKCR], true),
    derived('LEGS_BACKWALK', animations[ANIMATION_INDEX.LEGS_WALK], true),
    flag('FLAG_RUN', 0, 16, 16, 15, false),
    flag('FLAG_STAND', 16, 5, 0, 20, false),
    flag('FLAG_STAND2RUN', 16, 5, 1, 15, true),
  ];
}
