/** `<md3-viewer>`'s events: their details, and the `error` event's stable codes. */

import { MD3ToonError, type MD3ToonErrorCategory } from '../formats/error.js';
import type { ContentDiagnostic } from '../three/content.js';

/** Stable codes of the `error` event. */
export type MD3ViewerErrorCode =
  /** The file could not be fetched: a network error or an error status; or `src` is no URL. */
  | 'LOAD_FAILED'
  /** A file was fetched but does not parse (MD3, pk3, skin, animation.cfg, image). */
  | 'PARSE_ERROR'
  /** The content holds no such player, skin or model. */
  | 'NOT_FOUND'
  /**
   * Over a limit: one of the content's budgets (`max-download` and the others), an MD3 past the
   * format's maxima without `large-models`, an image or archive entry over its size limit.
   */
  | 'TOO_LARGE'
  /** The shared WebGL context was lost; the element draws again when it is restored. */
  | 'CONTEXT_LOST'
  /** The browser gives no WebGL2 context. */
  | 'NO_WEBGL';

export interface MD3ViewerErrorDetail {
  code: MD3ViewerErrorCode;
  /** The library's message, naming the file and what is wrong. */
  message: string;
  /** The `src` being loaded ('' for context errors). */
  src: string;
  /** What was thrown. */
  error: unknown;
}

export interface MD3ViewerProgressDetail {
  /** Fraction of the bytes read, 0..1 (1 once everything is read, before `load`). */
  progress: number;
  src: string;
}

export interface MD3ViewerLoadDetail {
  src: string;
  /** What is shown, e.g. `sergei (default)`. */
  label: string;
  surfaces: number;
  triangles: number;
  /** What the loader noticed (missing textures and the like); the model still shows. */
  diagnostics: readonly ContentDiagnostic[];
}

/** The element's own events, for `addEventListener` types. */
export interface MD3ViewerEventMap {
  progress: CustomEvent<MD3ViewerProgressDetail>;
  load: CustomEvent<MD3ViewerLoadDetail>;
  error: CustomEvent<MD3ViewerErrorDetail>;
  /** The camera moved: by the user (a drag, the wheel, keys) or by auto-rotation. */
  'camera-change': CustomEvent<{ source: 'user-interaction' | 'automatic' }>;
  /** The animation started or resumed: play(), or `paused` removed. */
  play: CustomEvent<null>;
  /** The animation stopped where it is: pause(), or `paused` set. */
  pause: CustomEvent<null>;
  /** A play that ends (an animation that does not loop, or `play({ repetitions })`) ended. */
  finished: CustomEvent<null>;
  /** The poster went: the model is on show. */
  'poster-dismissed': CustomEvent<null>;
}

/** The `error` event's code for each category of the library's errors. */
const CATEGORY_CODES: Readonly<Record<MD3ToonErrorCategory, MD3ViewerErrorCode>> = Object.freeze({
  parse: 'PARSE_ERROR',
  unsupported: 'PARSE_ERROR',
  limit: 'TOO_LARGE',
  'not-found': 'NOT_FOUND',
  io: 'LOAD_FAILED',
  input: 'LOAD_FAILED',
});

/** The error code for what loading threw: by its category, LOAD_FAILED for anything else. */
export function errorCode(error: unknown): MD3ViewerErrorCode {
  return error instanceof MD3ToonError ? CATEGORY_CODES[error.category] : 'LOAD_FAILED';
}
