/**
 * `md3-toon render`'s pictures of one model from many sides: `--turntable N` (a sprite sheet
 * and a GIF of N views around it), `--animation NAME --frames N --directions D` (an animation
 * baked from D directions, rows the directions and columns the frames, with a JSON atlas) and
 * `--icon` (the head alone, framed tight). The page draws the views in place and composes the
 * sheet and its GIF (src/app/views.ts, src/app/gif.ts); here the flags are read and the files
 * written.
 */
import { mkdir, writeFile } from 'node:fs/promises';
import { basename, dirname } from 'node:path';
import { messageOf } from '../formats/error.js';
import type {
  FramingRequest,
  SheetPicture,
  SheetRequest,
  Timing,
  ViewRequest,
} from '../view/page-hooks.js';
import { DEFAULT_PITCH } from '../view/view-angles.js';
import { type Atlas, buildAtlas, gridColumns, sampleTimes, yawsAround } from './atlas.js';
import type { BatchItem } from './batch.js';
import { UsageError } from './common.js';
import { capture, firstLine, type PageSession } from './render-page.js';

/** What a render call makes of each model, besides one picture. */
export type SheetMode =
  | { kind: 'turntable'; views: number; columns: number; yaw: number; pitch?: number }
  | {
      kind: 'bake';
      animation?: string;
      frames?: number;
      directions: number;
      yaw: number;
      pitch?: number;
    }
  | { kind: 'icon'; yaw: number; pitch?: number; margin: number };

/** The flags that take a value. */
export const SHEET_STRING_OPTIONS = [
  'turntable',
  'columns',
  'animation',
  'frames',
  'directions',
] as const;

/** The `--help` lines of the flags. */
export const SHEET_USAGE = `  --turntable N                 N views around the model (yaw = --yaw, default 0, + 360k/N):
                                one sprite sheet FILE.png and an animated FILE.gif beside it;
                                every view at one scale (with --margin, the one all views fit)
  --columns C                   with --turntable: C cells to a row (default: a near-square grid)
  --animation NAME              bake an animation.cfg animation: LEGS_* on the legs (the torso
                                stands), TORSO_* on the torso (the legs idle), BOTH_* on both;
                                a sprite sheet FILE.png (rows: directions, columns: frames) and
                                its atlas FILE.json; a model bakes its own frames without NAME
  --frames N                    samples over the animation (default: each of its frames)
  --directions D                views around the model, 360/D degrees apart from --yaw (default
                                8, the classic sprite; yaw 0 is the model's front)
  --icon                        the player's head alone, facing the viewer (--yaw 0), framed
                                tight (--margin 0.04), as the game's icon_*.tga; 64 x 64 unless
                                --width/--height say
`;

/** A sheet's side may not pass this (browsers' canvas limit, and a sane file). */
export const MAX_SHEET_SIDE = 16384;

/** The margin an icon leaves (of its width and height, each side) unless --margin says. */
export const ICON_MARGIN = 0.04;

/** A whole number in `min..max` given as `--name`, or undefined when the flag is absent. */
function count(
  values: Record<string, unknown>,
  name: string,
  min: number,
  max: number,
): number | undefined {
  const text = values[name];
  if (typeof text !== 'string') return undefined;
  if (!/^[0-9]+$/.test(text) || Number(text) < min || Number(text) > max) {
    throw new UsageError(`render: --${name} wants a whole number in ${min}..${max}, got "${text}"`);
  }
  return Number(text);
}

/** A number flag already checked by the settings (`--yaw`, `--pitch`, `--margin`). */
function number(values: Record<string, unknown>, name: string): number | undefined {
  const text = values[name];
  return typeof text === 'string' ? Number(text) : undefined;
}

/**
 * The sheet the flags ask for, or undefined for one picture per model.
 * @throws UsageError for flags that do not go together or a count out of range
 */
export function sheetMode(values: Record<string, unknown>): SheetMode | undefined {
  const turntable = count(values, 'turntable', 1, 360);
  const columns = count(values, 'columns', 1, 360);
  const frames = count(values, 'frames', 1, 1024);
  const directions = count(values, 'directions', 1, 360);
  const animation = typeof values.animation === 'string' ? values.animation.trim() : undefined;
  const icon = values.icon === true;
  const bake = animation !== undefined || frames !== undefined || directions !== undefined;
  const modes = [turntable !== undefined && '--turntable', bake && '--animation', icon && '--icon'];
  const given = modes.filter((m): m is string => m !== false);
  if (given.length > 1) throw new UsageError(`render: ${given.join(' and ')} do not go together`);
  if (columns !== undefined && turntable === undefined) {
    throw new UsageError('render: --columns goes with --turntable');
  }
  if (animation !== undefined && !/^(BOTH|LEGS|TORSO)_[A-Z0-9]+$/.test(animation)) {
    throw new UsageError(
      `render: --animation "${animation}": expected an animation.cfg name such as LEGS_RUN, TORSO_ATTACK or BOTH_DEATH1`,
    );
  }
  if (given.length > 0 && typeof values.out === 'string' && !/\.png$/i.test(values.out)) {
    throw new UsageError(`render: ${given[0]} writes a .png (and its companions): --out FILE.png`);
  }
  const yaw = number(values, 'yaw');
  const pitch = number(values, 'pitch');
  const angles = { yaw: yaw ?? 0, ...(pitch !== undefined ? { pitch } : {}) };
  if (turntable !== undefined) {
    return {
      kind: 'turntable',
      views: turntable,
      columns: columns ?? gridColumns(turntable),
      ...angles,
    };
  }
  if (bake) {
    for (const flag of ['time', 'frame', 'legs-animation', 'legs', 'torso-animation', 'torso']) {
      if (values[flag] !== undefined) {
        throw new UsageError(`render: --${flag} is set per cell by --animation; give one of them`);
      }
    }
    return {
      kind: 'bake',
      ...(animation !== undefined ? { animation } : {}),
      ...(frames !== undefined ? { frames } : {}),
      directions: directions ?? 8,
      ...angles,
    };
  }
  if (icon) return { kind: 'icon', ...angles, margin: number(values, 'margin') ?? ICON_MARGIN };
  return undefined;
}

/**
 * The settings flags a bake sets: the animation on the legs (LEGS_*, BOTH_*: the player plays
 * BOTH_ on both) or on the torso (TORSO_*); the other part keeps its default (LEGS_IDLE,
 * TORSO_STAND).
 */
export function animationFlags(mode: SheetMode | undefined): Record<string, string> {
  if (mode?.kind !== 'bake' || mode.animation === undefined) return {};
  return mode.animation.startsWith('TORSO_')
    ? { 'torso-animation': mode.animation }
    : { 'legs-animation': mode.animation };
}

/** The files written beside the sheet `out` (a .png): the turntable's GIF, the bake's atlas. */
export function companions(out: string, mode: SheetMode | undefined): string[] {
  if (mode?.kind === 'turntable') return [`${out.replace(/\.png$/i, '')}.gif`];
  if (mode?.kind === 'bake') return [`${out.replace(/\.png$/i, '')}.json`];
  return [];
}

type Views = {
  md3toon?: {
    showView(view: ViewRequest, framing?: FramingRequest): void;
    sheet(request: SheetRequest): Promise<SheetPicture>;
    timing(animation?: string): Timing;
  };
};

type ViewList = Parameters<NonNullable<Views['md3toon']>['sheet']>[0]['views'];

/** The page's error as one line (without Playwright's prefix). */
function pageError(error: unknown): string {
  return firstLine(error).replace(/^page\.evaluate: (Error: )?/, '');
}

/**
 * Draws `views` on the page into a sheet of `columns` (and a GIF of them, each `gif.delay` ms),
 * or says why not: a blank sheet too.
 */
async function drawSheet(
  session: PageSession,
  views: ViewList,
  columns: number,
  gif?: { delay: number },
) {
  let sheet: Awaited<ReturnType<NonNullable<Views['md3toon']>['sheet']>>;
  try {
    sheet = await session.page.evaluate(
      (request) => {
        const hooks = (window as unknown as Views).md3toon;
        if (!hooks) throw new Error('the page has no sheet hook');
        return hooks.sheet(request);
      },
      { views, columns, ...(gif ? { gif } : {}) },
    );
  } catch (error) {
    return pageError(error);
  }
  if (sheet.coverage < 0.001) return 'the rendered sheet is blank (nothing in view)';
  return {
    ...sheet,
    png: Buffer.from(sheet.png, 'base64'),
    gif: sheet.gif !== undefined ? Buffer.from(sheet.gif, 'base64') : undefined,
  };
}

/** Why a sheet of `columns` x `rows` cells of the page's size cannot be drawn, or undefined. */
function tooLarge(
  columns: number,
  rows: number,
  size: { width: number; height: number },
): string | undefined {
  const w = columns * size.width;
  const h = rows * size.height;
  return w > MAX_SHEET_SIDE || h > MAX_SHEET_SIDE
    ? `the sheet would be ${w} x ${h} pixels, over ${MAX_SHEET_SIDE} a side: fewer cells or a smaller --width/--height`
    : undefined;
}

async function write(path: string, bytes: Uint8Array | string): Promise<string | undefined> {
  try {
    await mkdir(dirname(path), { recursive: true });
    await writeFile(path, bytes);
    return undefined;
  } catch (error) {
    return `cannot write ${path}: ${messageOf(error)}`;
  }
}

/**
 * Makes `mode`'s files for the item the page shows now: their `wrote` lines, or one line
 * saying why not. Never throws for what the page or a file does.
 */
export async function writeSheet(
  session: PageSession,
  item: BatchItem,
  mode: SheetMode,
  size: { width: number; height: number },
): Promise<string[] | string> {
  if (mode.kind === 'icon') return writeIcon(session, item, mode, size);
  if (mode.kind === 'turntable') {
    const rows = Math.ceil(mode.views / mode.columns);
    const large = tooLarge(mode.columns, rows, size);
    if (large) return large;
    const views = yawsAround(mode.views, mode.yaw).map((yaw) => ({ yaw, pitch: mode.pitch }));
    // One turn in about 3 s; GIF keeps hundredths, and players slow frames under 20 ms.
    const delay = Math.max(20, Math.round(300 / mode.views) * 10);
    const sheet = await drawSheet(session, views, mode.columns, { delay });
    if (typeof sheet === 'string') return sheet;
    if (!sheet.gif) return 'the page made no GIF';
    const [gifPath] = companions(item.out, mode);
    const failed = (await write(item.out, sheet.png)) ?? (await write(gifPath, sheet.gif));
    if (failed) return failed;
    return [
      `${item.out} (${sheet.width}x${sheet.height}: ${mode.views} views of ${sheet.cellWidth}x${sheet.cellHeight})`,
      `${gifPath} (${mode.views} frames of ${sheet.cellWidth}x${sheet.cellHeight}, ${delay} ms each)`,
    ];
  }
  return writeBake(session, item, mode, size);
}

async function writeIcon(
  session: PageSession,
  item: BatchItem,
  mode: Extract<SheetMode, { kind: 'icon' }>,
  size: { width: number; height: number },
): Promise<string[] | string> {
  const shot = await capture(session.page, async () => {
    try {
      await session.page.evaluate(
        ({ view, margin }) => {
          const hooks = (window as unknown as Views).md3toon;
          if (!hooks) throw new Error('the page has no view hook');
          hooks.showView(view, { only: 'head', margin });
        },
        { view: { yaw: mode.yaw, pitch: mode.pitch }, margin: mode.margin },
      );
      return undefined;
    } catch (error) {
      return pageError(error);
    }
  });
  if (typeof shot === 'string') return shot;
  const failed = await write(item.out, shot);
  return failed ?? [`${item.out} (${size.width}x${size.height}, the head)`];
}

async function writeBake(
  session: PageSession,
  item: BatchItem,
  mode: Extract<SheetMode, { kind: 'bake' }>,
  size: { width: number; height: number },
): Promise<string[] | string> {
  let timing: ReturnType<NonNullable<Views['md3toon']>['timing']>;
  try {
    timing = await session.page.evaluate((name) => {
      const hooks = (window as unknown as Views).md3toon;
      if (!hooks) throw new Error('the page has no timing hook');
      return hooks.timing(name);
    }, mode.animation);
  } catch (error) {
    return pageError(error);
  }
  const directions = yawsAround(mode.directions, mode.yaw);
  let spec: Omit<Parameters<typeof buildAtlas>[0], 'image' | 'cellWidth' | 'cellHeight'>;
  let views: ViewList;
  if (timing.kind === 'player') {
    if (mode.animation === undefined) {
      return 'a player bakes an animation: give --animation NAME (LEGS_RUN, TORSO_ATTACK, BOTH_DEATH1...)';
    }
    const row = timing.animation;
    if (!row) return `the player has no animation ${mode.animation} in its animation.cfg`;
    const frames = mode.frames ?? Math.max(1, row.numFrames);
    const times = sampleTimes(frames, Math.max(1, row.numFrames), row.frameLerp);
    const part = mode.animation.startsWith('TORSO_')
      ? { legs: 'LEGS_IDLE', torso: mode.animation }
      : mode.animation.startsWith('LEGS_')
        ? { legs: mode.animation, torso: 'TORSO_STAND' }
        : { legs: mode.animation, torso: mode.animation };
    spec = {
      animation: mode.animation,
      ...part,
      fps: row.fps,
      frameMs: row.frameLerp,
      sourceFrames: Math.max(1, row.numFrames),
      loopFrames: row.loopFrames,
      frames,
      directions,
      pitch: mode.pitch ?? DEFAULT_PITCH,
    };
    views = directions.flatMap((yaw) => times.map((time) => ({ yaw, pitch: mode.pitch, time })));
  } else {
    if (mode.animation !== undefined) {
      return `--animation ${mode.animation} is a player's: a model bakes its own frames (leave it out)`;
    }
    // A model has no animation.cfg: the viewer plays it at 10 frames a second.
    const frames = mode.frames ?? Math.max(1, timing.frames);
    const times = sampleTimes(frames, Math.max(1, timing.frames), 100);
    spec = {
      animation: null,
      fps: 10,
      frameMs: 100,
      sourceFrames: Math.max(1, timing.frames),
      frames,
      directions,
      pitch: mode.pitch ?? DEFAULT_PITCH,
    };
    views = directions.flatMap((yaw) =>
      times.map((time) => ({ yaw, pitch: mode.pitch, frame: time / 100 })),
    );
  }
  const large = tooLarge(spec.frames, directions.length, size);
  if (large) return large;
  const sheet = await drawSheet(session, views, spec.frames);
  if (typeof sheet === 'string') return sheet;
  const atlas: Atlas = buildAtlas({
    ...spec,
    image: basename(item.out),
    cellWidth: sheet.cellWidth,
    cellHeight: sheet.cellHeight,
  });
  const [json] = companions(item.out, mode);
  const failed =
    (await write(item.out, sheet.png)) ??
    (await write(json, `${JSON.stringify(atlas, null, 2)}\n`));
  if (failed) return failed;
  return [
    `${item.out} (${sheet.width}x${sheet.height}: ${directions.length} directions x ${spec.frames} frames of ${sheet.cellWidth}x${sheet.cellHeight})`,
    `${json} (the atlas)`,
  ];
}
