/**
 * The page's hooks for pictures of one model from many sides (`md3-toon render --turntable`,
 * `--animation`, `--icon`): each view drawn in place, no reload, and a sheet of views composed
 * here on an OffscreenCanvas, so that the command needs no PNG library. The CLI calls them
 * through `window.md3toon` (their types: src/view/page-hooks.ts).
 */
import { Box3 } from 'three';
import type { DrawnPixels } from '../three/readback.js';
import type {
  FramingRequest,
  SheetPicture,
  SheetRequest,
  Timing,
  ViewRequest,
} from '../view/page-hooks.js';
import type { Settings } from '../view/settings.js';
import { base64 } from './base64.js';
import type { Viewer } from './viewer.js';

/** The share of the cells' pixels unlike the first pixel (the background). */
function coverage(
  rgba: Uint8ClampedArray | Uint8Array,
  width: number,
  cell: { width: number; height: number; columns: number; count: number },
): number {
  let differ = 0;
  for (let i = 0; i < cell.count; i++) {
    const x0 = (i % cell.columns) * cell.width;
    const y0 = Math.floor(i / cell.columns) * cell.height;
    for (let y = y0; y < y0 + cell.height; y++) {
      for (let x = x0; x < x0 + cell.width; x++) {
        const p = (y * width + x) * 4;
        const d =
          Math.abs(rgba[p] - rgba[0]) +
          Math.abs(rgba[p + 1] - rgba[1]) +
          Math.abs(rgba[p + 2] - rgba[2]);
        if (d > 24 || rgba[p + 3] !== rgba[3]) differ++;
      }
    }
  }
  return differ / Math.max(1, cell.count * cell.width * cell.height);
}

/**
 * The share of the canvas's pixels unlike its corner (the background) as last drawn: read in the
 * same task as the draw, while the drawing buffer still holds it. A picture with none is blank.
 */
export function drawnCoverage(viewer: Viewer): number {
  const gl = viewer.renderer.getContext();
  const width = gl.drawingBufferWidth;
  const height = gl.drawingBufferHeight;
  const pixels = new Uint8Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  return pixelCoverage({ pixels, width, height });
}

/** {@link drawnCoverage} of pixels read already (rows bottom to top, as readPixels gives). */
export function pixelCoverage({ pixels, width, height }: DrawnPixels): number {
  return coverage(pixels, width, { width, height, columns: 1, count: 1 });
}

/** Shows or hides a player's legs and torso (and weapon): the head alone for an icon. */
function headOnly(viewer: Viewer, only: boolean): void {
  const shown = viewer.shown;
  if (!shown?.player) {
    if (only) throw new Error('an icon is of a player (its head): this is a model');
    return;
  }
  const { lower, upper } = shown.player.parts;
  lower.visible = !only;
  upper.visible = !only;
  if (shown.weapon) shown.weapon.visible = !only;
}

/**
 * Frames what is shown for `views` (on the first frame of its animation, as on load): from the
 * first view's angles, at a distance every view fits (with a margin), on the head's bounds for
 * `only: 'head'`.
 */
function frameViews(viewer: Viewer, views: readonly ViewRequest[], framing: FramingRequest): void {
  const params: Settings = viewer.params;
  headOnly(viewer, framing.only === 'head');
  if (framing.margin !== undefined) params.margin = framing.margin;
  const first = views[0] ?? {};
  params.yaw = first.yaw;
  params.pitch = first.pitch;
  const player = viewer.shown?.player;
  const box =
    framing.only === 'head' && player
      ? () => new Box3().setFromObject(player.parts.head)
      : undefined;
  viewer.resize();
  viewer.reframe(
    box,
    views.map((v) => ({ yaw: v.yaw, pitch: v.pitch })),
  );
}

/** Poses what is shown for `view`, turns the camera to it and draws it. */
function drawView(viewer: Viewer, view: ViewRequest): void {
  const params = viewer.params;
  viewer.aim({ yaw: view.yaw, pitch: view.pitch });
  params.yaw = view.yaw;
  params.pitch = view.pitch;
  if (viewer.shown?.player) {
    if (view.time !== undefined) params.time = view.time;
  } else if (view.frame !== undefined) {
    params.frame = view.frame;
  }
  viewer.update(performance.now());
  viewer.render();
}

/**
 * Shows one view of what is shown, framed as {@link sheet} frames its views (`fit`: the other
 * views the framing must hold), and draws it.
 */
export function showView(
  viewer: Viewer,
  view: ViewRequest,
  framing: FramingRequest & { fit?: ViewRequest[] } = {},
): void {
  frameViews(viewer, [view, ...(framing.fit ?? [])], framing);
  drawView(viewer, view);
}

/**
 * Draws every view of `request` into one sheet, each cell the canvas's size, and returns it.
 * @throws when nothing is shown
 */
export async function sheet(viewer: Viewer, request: SheetRequest): Promise<SheetPicture> {
  if (!viewer.shown) throw new Error('nothing is shown');
  const params = viewer.params;
  // The settings the views change, as they were: the next picture of a batch is framed by them.
  const kept = {
    yaw: params.yaw,
    pitch: params.pitch,
    margin: params.margin,
    time: params.time,
    frame: params.frame,
  };
  try {
    return await drawSheet(viewer, request);
  } finally {
    Object.assign(params, kept);
  }
}

async function drawSheet(viewer: Viewer, request: SheetRequest): Promise<SheetPicture> {
  const canvas = viewer.renderer.domElement;
  frameViews(viewer, request.views, request);
  const { width: cellWidth, height: cellHeight } = canvas;
  const columns = Math.max(1, request.columns);
  const rows = Math.ceil(request.views.length / columns);
  const out = new OffscreenCanvas(cellWidth * columns, cellHeight * rows);
  const context = out.getContext('2d');
  if (!context) throw new Error('no 2D canvas for the sheet');
  for (const [i, view] of request.views.entries()) {
    drawView(viewer, view);
    // Read in the same task as the draw: the drawing buffer is still this view's.
    context.drawImage(canvas, (i % columns) * cellWidth, Math.floor(i / columns) * cellHeight);
  }
  const blob = await out.convertToBlob({ type: 'image/png' });
  const pixels = context.getImageData(0, 0, out.width, out.height).data;
  const cell = { width: cellWidth, height: cellHeight, columns, count: request.views.length };
  let gif: string | undefined;
  if (request.gif) {
    // A chunk of its own: only turntables load the encoder.
    const { cellsOf, encodeGIF } = await import('./gif.js');
    const frames = cellsOf(pixels, out.width, cell);
    gif = base64(encodeGIF(frames, cellWidth, cellHeight, request.gif));
  }
  return {
    png: base64(new Uint8Array(await blob.arrayBuffer())),
    ...(gif !== undefined ? { gif } : {}),
    width: out.width,
    height: out.height,
    cellWidth,
    cellHeight,
    coverage: coverage(pixels, out.width, cell),
  };
}

/** How the shown model's poses are timed: a player's animation's row, or a model's frames. */
export function timing(viewer: Viewer, animation?: string): Timing {
  const shown = viewer.shown;
  if (shown?.player) {
    const row = animation
      ? shown.player.animationConfig?.animations.find((a) => a.name === animation)
      : undefined;
    if (!row) return { kind: 'player' };
    const { firstFrame, numFrames, loopFrames, fps, frameLerp } = row;
    return { kind: 'player', animation: { firstFrame, numFrames, loopFrames, fps, frameLerp } };
  }
  return { kind: 'model', frames: viewer.info().frames };
}
