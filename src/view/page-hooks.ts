/**
 * What the page's hooks take and give (`window.md3toon.showPick`, src/app/main.ts; `showView`,
 * `sheet`, `timing`, src/app/views.ts): shared by the page and `md3-toon render`, which calls
 * them from Node, so that neither face declares the other's types.
 */

/** One view: the camera's angles (degrees) and the pose (a model's frame, a player's time). */
export interface ViewRequest {
  yaw?: number;
  pitch?: number;
  /** A model's frame (fractions blend). */
  frame?: number;
  /** A player's animation time in ms. */
  time?: number;
}

/** How a set of views is framed. */
export interface FramingRequest {
  /** The margin to fit with, over the settings' own. */
  margin?: number;
  /** `head`: a player's head alone, framed on its bounds (an icon). */
  only?: 'head';
}

/** A sheet of views: cells left to right, top to bottom, `columns` to a row. */
export interface SheetRequest extends FramingRequest {
  views: ViewRequest[];
  columns: number;
  /** Also an animated GIF of the cells, each shown this many ms. */
  gif?: { delay: number };
}

/** A sheet drawn: the PNG (and the GIF) base64, and the share of pixels not background. */
export interface SheetPicture {
  png: string;
  gif?: string;
  width: number;
  height: number;
  cellWidth: number;
  cellHeight: number;
  /** The share of the cells' pixels unlike the first (the background): 0 is a blank sheet. */
  coverage: number;
}

/** What the shown model's poses are timed by. */
export type Timing =
  | {
      kind: 'player';
      /** The animation's row of animation.cfg, if it has one. */
      animation?: {
        firstFrame: number;
        numFrames: number;
        loopFrames: number;
        fps: number;
        frameLerp: number;
      };
    }
  | { kind: 'model'; frames: number };

/** Another player (with its skin) or model of the content to show in place (`showPick`). */
export interface PickRequest extends PictureRequest {
  player?: string;
  model?: string;
  skin?: string;
  /** A model's frame (0 unless given) or a player's legs' and torso's. */
  frame?: number;
}

/** A pick asked for next: what its showPick will ask for, less what that call adds. */
export type NextPick = Omit<PickRequest, keyof PictureRequest>;

/** What `picture` (and `showPick`, after showing) hands back of the drawing. */
export interface PictureRequest {
  /**
   * The picture as a PNG too ({@link PickShown.png}): the canvas's own pixels, encoded by the
   * browser while the caller waits for nothing else (a screenshot is another round trip).
   */
  png?: boolean;
  /**
   * The picks asked for next, in order (a batch gives two): built one after another while the
   * GPU draws this one and the caller takes it, so that the page is always building one.
   */
  next?: readonly NextPick[];
  /**
   * The caller takes nothing more of this picture than what it is given (its PNG): the first of
   * `next` is then shown and drawn once this picture is back from the GPU, while it is encoded
   * and taken, and the showPick that asks for that pick gets that drawing (the GPU does not wait
   * on the caller's round trip between two pictures).
   */
  drawNext?: boolean;
  /**
   * From now on, the content's reads (a still picture's page, `render=1`) are made by a shared
   * worker: off the main thread, and unseen by the automation's network watch and routes (the
   * CLI's batches, whose own server answers them).
   */
  readAside?: boolean;
}

/**
 * The path of the socket the CLI's server answers the read-aside GETs on (the page's shared
 * worker, src/app/fetch-worker.ts; the server, src/cli/render-page.ts): Chromium's WebSocket
 * costs a third of the CPU per MB of its fetch.
 */
export const ASIDE_PATH = '/__aside';

/** A GET over that socket, as a JSON text message: its path (and query) and Range header. */
export interface AsideAsk {
  id: number;
  path: string;
  range?: string;
}

/**
 * The server's answer: this, as a JSON text message, then (where `body` is true) the body as
 * the next binary message; the two are sent together.
 */
export interface AsideHead {
  id: number;
  status: number;
  headers: [string, string][];
  body: boolean;
}

/** What `showPick` drew: its diagnostics, and the share of the picture unlike its background. */
export interface PickShown {
  diagnostics: PageDiagnostic[];
  coverage: number;
  /** The view's rectangle on the page, CSS pixels: what a screenshot of it clips. */
  view: { x: number; y: number; width: number; height: number };
  /** The canvas as a PNG, base64, when {@link PickRequest.png} asked for it. */
  png?: string;
}

/** A diagnostic as the page hands it to the CLI: its code and line. */
export interface PageDiagnostic {
  code: string;
  message: string;
}
