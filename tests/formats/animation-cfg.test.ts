import { describe, expect, it } from 'vitest';
import {
  ANIMATION_INDEX,
  ANIMATION_NAMES,
  type Animation,
  type AnimationName,
  frameForTime,
  MAX_ANIMATION_CFG_BYTES,
  MAX_ANIMATIONS,
  parseAnimationCfg,
  REQUIRED_ANIMATIONS,
} from '../../src/formats/animation-cfg.js';
import { Q3TextError, type Q3TextErrorCode } from '../../src/formats/text-error.js';
import { caught } from '../utils/errors.js';

type Row = readonly [number | string, number | string, number | string, number | string];

/** The 25 required rows in the layout of id's player configs: skip = 153 - 90 = 63. */
const ROWS: readonly Row[] = [
  [0, 30, 0, 25], // BOTH_DEATH1
  [29, 1, 1, 25], // BOTH_DEAD1
  [30, 30, 0, 25], // BOTH_DEATH2
  [59, 1, 1, 25], // BOTH_DEAD2
  [60, 30, 0, 25], // BOTH_DEATH3
  [89, 1, 1, 25], // BOTH_DEAD3
  [90, 40, 0, 20], // TORSO_GESTURE
  [130, 6, 0, 15], // TORSO_ATTACK
  [136, 6, 0, 15], // TORSO_ATTACK2
  [142, 5, 0, 20], // TORSO_DROP
  [147, 4, 0, 20], // TORSO_RAISE
  [151, 1, 0, 15], // TORSO_STAND
  [152, 1, 0, 15], // TORSO_STAND2
  [153, 8, 8, 20], // LEGS_WALKCR
  [161, 12, 12, 20], // LEGS_WALK
  [173, 11, 11, 21], // LEGS_RUN
  [184, 10, 10, 20], // LEGS_BACK
  [194, 10, 10, 15], // LEGS_SWIM
  [204, 8, 0, 15], // LEGS_JUMP
  [212, 1, 0, 15], // LEGS_LAND
  [213, 8, 0, 15], // LEGS_JUMPB
  [221, 1, 0, 15], // LEGS_LANDB
  [222, 10, 10, 15], // LEGS_IDLE
  [232, 10, 10, 15], // LEGS_IDLECR
  [242, 7, 7, 15], // LEGS_TURN
];
const SKIP = 63;

/** A cfg with `header` lines, then one row per line with its name in a trailing comment. */
function cfg(rows: readonly Row[] = ROWS, header = 'sex m', eol = '\n'): string {
  const body = rows.map((r, i) => `${r.join('\t')}\t\t// ${ANIMATION_NAMES[i]}`);
  return [header, ...body].join(eol) + eol;
}

function withRow(index: number, row: Row, rows: readonly Row[] = ROWS): Row[] {
  const copy = [...rows];
  copy[index] = row;
  return copy;
}

function expectError(
  text: string,
  code: Q3TextErrorCode,
  line: number,
  detail?: RegExp,
): Q3TextError {
  const error = caught(() => parseAnimationCfg(text), Q3TextError);
  expect(error.code).toBe(code);
  expect(error.line).toBe(line);
  if (detail) expect(error.detail).toMatch(detail);
  return error;
}

/** Line of the row for animation `index` in {@link cfg} output with a one-line header. */
const rowLine = (index: number): number => index + 2;

describe('parseAnimationCfg', () => {
  it('reads the keywords, with their defaults', () => {
    const plain = parseAnimationCfg(cfg(ROWS, ''));
    expect(plain).toMatchObject({
      sex: 'm',
      headOffset: [0, 0, 0],
      footsteps: 'normal',
      fixedLegs: false,
      fixedTorso: false,
    });
    const set = parseAnimationCfg(
      cfg(ROWS, 'SEX Female\nHeadOffset -8 0.5 -1e1\nfootsteps BOOT\nfixedlegs\nFixedTorso'),
    );
    expect(set).toMatchObject({
      sex: 'f',
      headOffset: [-8, 0.5, -10],
      footsteps: 'boot',
      fixedLegs: true,
      fixedTorso: true,
    });
    expect(parseAnimationCfg(cfg(ROWS, 'sex n')).sex).toBe('n');
    expect(parseAnimationCfg(cfg(ROWS, 'footsteps default')).footsteps).toBe('normal');
    expect(parseAnimationCfg(cfg(ROWS, 'footsteps energy\nfootsteps flesh')).footsteps).toBe(
      'flesh',
    );
  });

  it('subtracts the leg skip from LEGS_ rows only', () => {
    const parsed = parseAnimationCfg(cfg());
    expect(parsed.legsSkip).toBe(SKIP);
    ROWS.forEach((row, i) => {
      const anim = parsed.animations[i];
      expect(anim.name).toBe(ANIMATION_NAMES[i]);
      const legs = i >= ANIMATION_INDEX.LEGS_WALKCR;
      expect(anim.firstFrame).toBe(Number(row[0]) - (legs ? SKIP : 0));
      expect(anim.line).toBe(rowLine(i));
    });
    expect(parsed.byName.LEGS_WALKCR.firstFrame).toBe(90);
    expect(parsed.byName.LEGS_TURN).toMatchObject({ firstFrame: 179, numFrames: 7, loopFrames: 7 });
    expect(parsed.byName.TORSO_GESTURE.firstFrame).toBe(90);
  });

  it('computes frameLerp as the engine does, in single precision and truncated', () => {
    const parsed = parseAnimationCfg(cfg());
    expect(parsed.byName.BOTH_DEATH1).toMatchObject({ fps: 25, frameLerp: 40 });
    expect(parsed.byName.TORSO_ATTACK).toMatchObject({ fps: 15, frameLerp: 66 });
    expect(parsed.byName.LEGS_RUN).toMatchObject({ fps: 21, frameLerp: 47 });
    const fractional = parseAnimationCfg(cfg(withRow(0, [0, 30, 0, '7.5'])));
    expect(fractional.byName.BOTH_DEATH1).toMatchObject({ fps: 7.5, frameLerp: 133 });
  });

  it('reads a negative frame count as reversed, and fps 0 as 1', () => {
    const parsed = parseAnimationCfg(cfg(withRow(ANIMATION_INDEX.LEGS_BACK, [184, -10, 10, 0])));
    expect(parsed.byName.LEGS_BACK).toMatchObject({
      numFrames: 10,
      reversed: true,
      fps: 1,
      frameLerp: 1000,
    });
    // A float that rounds to 0 is 0 to the engine too.
    const tiny = parseAnimationCfg(cfg(withRow(0, [0, 30, 0, '1e-50'])));
    expect(tiny.byName.BOTH_DEATH1.fps).toBe(1);
  });

  it('copies TORSO_GESTURE, not reversed, into absent Team Arena rows', () => {
    const rows = withRow(ANIMATION_INDEX.TORSO_GESTURE, [90, -40, 0, 20]);
    const parsed = parseAnimationCfg(cfg(rows));
    expect(parsed.animations).toHaveLength(ANIMATION_NAMES.length);
    for (let i = REQUIRED_ANIMATIONS; i < MAX_ANIMATIONS; i++) {
      expect(parsed.animations[i]).toEqual({
        name: ANIMATION_NAMES[i],
        firstFrame: 90,
        numFrames: 40,
        loopFrames: 0,
        fps: 20,
        frameLerp: 50,
        reversed: false,
        flipflop: false,
        line: undefined,
      });
    }
  });

  it('reads Team Arena rows without the leg skip, copying only the missing ones', () => {
    const rows: Row[] = [...ROWS, [300, 10, 0, 15], [310, 20, 0, 15]];
    const parsed = parseAnimationCfg(cfg(rows));
    expect(parsed.byName.TORSO_GETFLAG).toMatchObject({ firstFrame: 300, numFrames: 10, line: 27 });
    expect(parsed.byName.TORSO_GUARDBASE).toMatchObject({ firstFrame: 310, line: 28 });
    expect(parsed.byName.TORSO_PATROL).toMatchObject({
      firstFrame: 90,
      numFrames: 40,
      line: undefined,
    });

    const all: Row[] = [...ROWS, ...Array.from({ length: 6 }, (_, k): Row => [300 + k, 1, 0, 10])];
    const full = parseAnimationCfg(cfg(all));
    expect(full.byName.TORSO_NEGATIVE).toMatchObject({ firstFrame: 305, line: 32 });
  });

  it('derives LEGS_BACKCR, LEGS_BACKWALK and the FLAG_ animations', () => {
    const parsed = parseAnimationCfg(cfg());
    expect(parsed.byName.LEGS_BACKCR).toEqual({
      ...parsed.byName.LEGS_WALKCR,
      name: 'LEGS_BACKCR',
      reversed: true,
      line: undefined,
    });
    expect(parsed.byName.LEGS_BACKWALK).toEqual({
      ...parsed.byName.LEGS_WALK,
      name: 'LEGS_BACKWALK',
      reversed: true,
      line: undefined,
    });
    const flag = (name: AnimationName): Partial<Animation> => parsed.byName[name];
    expect(flag('FLAG_RUN')).toMatchObject({
      firstFrame: 0,
      numFrames: 16,
      loopFrames: 16,
      frameLerp: 66,
      reversed: false,
    });
    expect(flag('FLAG_STAND')).toMatchObject({
      firstFrame: 16,
      numFrames: 5,
      loopFrames: 0,
      frameLerp: 50,
      reversed: false,
    });
    expect(flag('FLAG_STAND2RUN')).toMatchObject({
      firstFrame: 16,
      numFrames: 5,
      loopFrames: 1,
      frameLerp: 66,
      reversed: true,
    });
    ANIMATION_NAMES.forEach((name, i) => {
      expect(parsed.byName[name]).toBe(parsed.animations[i]);
      expect(ANIMATION_INDEX[name]).toBe(i);
    });
  });

  it('keeps a derived reversed copy of an already reversed walk reversed', () => {
    const parsed = parseAnimationCfg(cfg(withRow(ANIMATION_INDEX.LEGS_WALK, [161, -12, 12, 20])));
    expect(parsed.byName.LEGS_BACKWALK.reversed).toBe(true);
  });

  it('accepts CRLF, lone CR, tabs, // and block comments, quotes, a BOM and no final newline', () => {
    const crlf = parseAnimationCfg(cfg(ROWS, 'sex f', '\r\n'));
    expect(crlf.sex).toBe('f');
    expect(crlf.byName.LEGS_TURN.line).toBe(rowLine(24));
    const loneCr = ['sex f', ...ROWS.map((r) => r.join(' '))].join('\r');
    expect(parseAnimationCfg(loneCr).byName.LEGS_TURN.line).toBe(rowLine(24));
    // A // comment runs to "\n" only, in the engine too: here it swallows every later row.
    expectError(cfg(ROWS, 'sex f', '\r'), 'MISSING_ROWS', rowLine(24) + 1, /BOTH_DEAD1: missing/);
    const text = `\ufeff/* header\n comment */ sex "f" // x\n${cfg(ROWS, '').trimEnd().replace('0\t30', '"0"\t30')}`;
    const parsed = parseAnimationCfg(text);
    expect(parsed.sex).toBe('f');
    expect(parsed.byName.BOTH_DEATH1.firstFrame).toBe(0);
    expect(parsed.byName.LEGS_TURN.line).toBe(rowLine(24) + 2);
  });

  it('warns about unknown tokens and footsteps values, as the engine prints them', () => {
    const parsed = parseAnimationCfg(cfg(ROWS, 'sex m\nnonsense here\nfootsteps slippers'));
    expect(parsed.warnings).toEqual([
      { line: 2, message: "unknown token 'nonsense' ignored" },
      { line: 2, message: "unknown token 'here' ignored" },
      { line: 3, message: "unknown footsteps value 'slippers' ignored" },
    ]);
    expect(parsed.footsteps).toBe('normal');
    expect(parseAnimationCfg(cfg()).warnings).toEqual([]);
  });

  it('accepts a 0-frame row, as the engine does, and warns', () => {
    const parsed = parseAnimationCfg(cfg(withRow(ANIMATION_INDEX.LEGS_TURN, [242, 0, 0, 0])));
    expect(parsed.byName.LEGS_TURN).toMatchObject({ numFrames: 0, fps: 1 });
    expect(parsed.warnings).toEqual([
      { line: rowLine(24), message: expect.stringContaining('LEGS_TURN: frame count 0') },
    ]);
  });

  it('accepts a file of the largest size the engine reads', () => {
    const text = cfg();
    const padded = text + ' '.repeat(MAX_ANIMATION_CFG_BYTES - text.length);
    expect(parseAnimationCfg(padded).animations).toHaveLength(ANIMATION_NAMES.length);
  });

  describe('errors', () => {
    it('names the file, line and animation', () => {
      const rows = ROWS.slice(0, 24);
      const text = `${cfg(rows)}242 7\n`;
      let caught: unknown;
      try {
        parseAnimationCfg(text, 'models/players/x/animation.cfg');
      } catch (e) {
        caught = e;
      }
      expect(caught).toBeInstanceOf(Q3TextError);
      expect((caught as Q3TextError).file).toBe('models/players/x/animation.cfg');
      expect((caught as Q3TextError).message).toBe(
        'models/players/x/animation.cfg line 26: LEGS_TURN: expected 4 numbers (first num loop fps), got 2',
      );
      expect(expectError(text, 'TRUNCATED_ROW', 26).message).toMatch(/^animation\.cfg line 26: /);
    });

    it('rejects a row split across lines', () => {
      const text = cfg().replace('30\t0\t25\t\t// BOTH_DEATH1', '30\n0 25');
      expectError(text, 'TRUNCATED_ROW', 2, /BOTH_DEATH1: expected 4 numbers .*got 2/);
    });

    it('rejects more than four numbers on a row line', () => {
      expectError(
        cfg(withRow(3, [59, 1, 1, '25 7'])),
        'EXTRA_TOKENS',
        rowLine(3),
        /BOTH_DEAD2: .*got 5/,
      );
    });

    it('rejects tokens after the last Team Arena row', () => {
      const all: Row[] = [...ROWS, ...Array.from({ length: 6 }, (): Row => [300, 1, 0, 10])];
      expectError(`${cfg(all)}1 2 3 4\n`, 'EXTRA_TOKENS', 33, /after the last animation row/);
    });

    it('rejects missing rows', () => {
      expectError(cfg(ROWS.slice(0, 20)), 'MISSING_ROWS', 22, /LEGS_JUMPB: missing; .* got 20/);
      expectError('sex m\n', 'MISSING_ROWS', 2, /BOTH_DEATH1: missing/);
    });

    it('rejects non-numbers and non-integers in rows', () => {
      expectError(
        cfg(withRow(7, [130, 'six', 0, 15])),
        'BAD_NUMBER',
        rowLine(7),
        /TORSO_ATTACK: frame count 'six'/,
      );
      expectError(
        cfg(withRow(7, [130, 6, '0.5', 15])),
        'BAD_NUMBER',
        rowLine(7),
        /loop frame count/,
      );
      expectError(cfg(withRow(7, [130, 6, 0, '15fps'])), 'BAD_NUMBER', rowLine(7), /fps '15fps'/);
      expectError(
        cfg(withRow(7, ['130x', 6, 0, 15])),
        'BAD_NUMBER',
        rowLine(7),
        /first frame '130x'/,
      );
      // A comment glued to a number is part of the token for COM_Parse.
      expectError(cfg(withRow(7, [130, 6, 0, '15//x'])), 'BAD_NUMBER', rowLine(7));
      // A keyword after the rows have started is not a keyword any more.
      expectError(cfg(withRow(7, ['sex', 'm', 0, 15])), 'BAD_NUMBER', rowLine(7));
    });

    it('rejects a row start the engine does not recognise', () => {
      expectError(cfg(withRow(0, [-1, 30, 0, 25])), 'BAD_ROW_START', 2, /beginning with a digit/);
      expectError(cfg(withRow(0, ['.5', 30, 0, 25])), 'BAD_ROW_START', 2);
    });

    it('rejects negative first frames, before and after the skip', () => {
      // Later rows may start with "-": the engine looks at the digit only to leave the keywords.
      expectError(
        cfg(withRow(7, [-5, 6, 0, 15])),
        'OUT_OF_RANGE',
        rowLine(7),
        /TORSO_ATTACK: first frame -5 is negative/,
      );
      expectError(
        cfg(withRow(ANIMATION_INDEX.LEGS_IDLE, [50, 10, 10, 15])),
        'OUT_OF_RANGE',
        rowLine(ANIMATION_INDEX.LEGS_IDLE),
        /LEGS_IDLE: first frame -13 after subtracting the leg skip 63 is negative/,
      );
    });

    it('rejects loop counts outside 0..num', () => {
      expectError(
        cfg(withRow(14, [161, 12, 13, 20])),
        'OUT_OF_RANGE',
        rowLine(14),
        /outside 0\.\.12/,
      );
      expectError(cfg(withRow(14, [161, 12, -1, 20])), 'OUT_OF_RANGE', rowLine(14));
      expectError(cfg(withRow(14, [161, -12, 13, 20])), 'OUT_OF_RANGE', rowLine(14));
    });

    it('rejects negative fps and fps giving frames under 1 ms', () => {
      expectError(cfg(withRow(14, [161, 12, 12, -20])), 'OUT_OF_RANGE', rowLine(14), /negative/);
      expectError(
        cfg(withRow(14, [161, 12, 12, 1001])),
        'OUT_OF_RANGE',
        rowLine(14),
        /shorter than 1 ms/,
      );
      expectError(cfg(withRow(14, [161, 12, 12, '1e400'])), 'OUT_OF_RANGE', rowLine(14));
      expect(
        parseAnimationCfg(cfg(withRow(14, [161, 12, 12, 1000]))).byName.LEGS_WALK.frameLerp,
      ).toBe(1);
    });

    it('rejects integers past int32', () => {
      expectError(cfg(withRow(0, ['99999999999', 30, 0, 25])), 'OUT_OF_RANGE', 2, /too large/);
    });

    it('rejects keywords without their values on the same line', () => {
      expectError(cfg(ROWS, 'sex\nm'), 'MISSING_VALUE', 1, /sex: expected a value/);
      expectError(cfg(ROWS, 'headoffset 0 0'), 'MISSING_VALUE', 1, /expected 3 values .* got 2/);
      expectError(cfg(ROWS, 'footsteps'), 'MISSING_VALUE', 1);
      expectError('footsteps', 'MISSING_VALUE', 1);
    });

    it('rejects bad keyword values', () => {
      expectError(cfg(ROWS, 'sex x'), 'BAD_VALUE', 1, /sex: 'x'/);
      expectError(cfg(ROWS, 'headoffset 0 up 0'), 'BAD_VALUE', 1, /headoffset: 'up'/);
    });

    it('rejects tokenizer faults', () => {
      expectError(`${cfg()}"open`, 'UNTERMINATED_QUOTE', 27);
      expectError(`sex m\n/* open\n${cfg(ROWS, '')}`, 'UNTERMINATED_COMMENT', 2);
      expectError(`sex m\n""\n${cfg(ROWS, '')}`, 'EMPTY_TOKEN', 2);
      expectError(`sex m\n// \0\n${cfg(ROWS, '')}`, 'INVALID_CHARACTER', 2);
      expectError(`sex mé\n${cfg(ROWS, '')}`, 'INVALID_CHARACTER', 1);
      expect(parseAnimationCfg(`// café\n${cfg()}`).sex).toBe('m');
    });

    it('rejects a file larger than the engine reads', () => {
      const text = cfg();
      expectError(text + ' '.repeat(MAX_ANIMATION_CFG_BYTES - text.length + 1), 'FILE_TOO_LONG', 1);
      // Counted in UTF-8 bytes, as the engine counts the file.
      const comment = `// ${'é'.repeat(Math.floor((MAX_ANIMATION_CFG_BYTES - text.length) / 2))}\n`;
      expect(comment.length + text.length).toBeLessThanOrEqual(MAX_ANIMATION_CFG_BYTES);
      expectError(comment + text, 'FILE_TOO_LONG', 1);
    });
  });
});

describe('frameForTime', () => {
  const anim = (over: Partial<Animation>): Animation => ({
    name: 'LEGS_RUN',
    firstFrame: 100,
    numFrames: 4,
    loopFrames: 0,
    fps: 10,
    frameLerp: 100,
    reversed: false,
    flipflop: false,
    line: undefined,
    ...over,
  });
  const frames = (a: Animation, count: number): number[] =>
    Array.from({ length: count }, (_, k) => frameForTime(a, k * a.frameLerp).frame);

  it('steps one frame per frameLerp and interpolates towards the next', () => {
    expect(frameForTime(anim({}), 0)).toEqual({ frame: 100, nextFrame: 101, t: 0 });
    expect(frameForTime(anim({}), 250)).toEqual({ frame: 102, nextFrame: 103, t: 0.5 });
  });

  it('holds the last frame without a loop', () => {
    expect(frames(anim({}), 7)).toEqual([100, 101, 102, 103, 103, 103, 103]);
    expect(frameForTime(anim({}), 350)).toEqual({ frame: 103, nextFrame: 103, t: 0 });
  });

  it('repeats the last loopFrames frames', () => {
    expect(frames(anim({ loopFrames: 4 }), 9)).toEqual([
      100, 101, 102, 103, 100, 101, 102, 103, 100,
    ]);
    expect(frames(anim({ loopFrames: 2 }), 8)).toEqual([100, 101, 102, 103, 102, 103, 102, 103]);
    expect(frameForTime(anim({ loopFrames: 4 }), 350)).toEqual({
      frame: 103,
      nextFrame: 100,
      t: 0.5,
    });
    expect(frameForTime(anim({ loopFrames: 1 }), 1000)).toEqual({
      frame: 103,
      nextFrame: 103,
      t: 0,
    });
  });

  it('plays reversed animations from the last frame down', () => {
    expect(frames(anim({ reversed: true }), 6)).toEqual([103, 102, 101, 100, 100, 100]);
    expect(frames(anim({ reversed: true, loopFrames: 2 }), 8)).toEqual([
      103, 102, 101, 100, 101, 100, 101, 100,
    ]);
  });

  it('plays flipflop animations forward then back', () => {
    expect(frames(anim({ flipflop: true }), 10)).toEqual([
      100, 101, 102, 103, 103, 102, 101, 100, 100, 100,
    ]);
  });

  it('counts negative times as 0 and rejects NaN and +Infinity', () => {
    expect(frameForTime(anim({}), -50)).toEqual({ frame: 100, nextFrame: 101, t: 0 });
    expect(() => frameForTime(anim({}), Number.NaN)).toThrow(RangeError);
    expect(() => frameForTime(anim({}), Number.POSITIVE_INFINITY)).toThrow(RangeError);
  });

  it('gives firstFrame - 1 for a 0-frame animation, as the engine computes it', () => {
    expect(frameForTime(anim({ numFrames: 0 }), 500)).toEqual({ frame: 99, nextFrame: 99, t: 0 });
    expect(frameForTime(anim({ numFrames: 0, reversed: true }), 500).frame).toBe(100);
  });

  it('runs a parsed walk at its fps', () => {
    const walk = parseAnimationCfg(cfg()).byName.LEGS_WALK; // first 98, 12 frames, loop 12, 50 ms
    expect(frameForTime(walk, 12 * 50 + 25)).toEqual({ frame: 98, nextFrame: 99, t: 0.5 });
  });
});
