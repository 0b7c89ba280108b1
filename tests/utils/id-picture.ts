/**
 * A CPU stand-in for the outline's ID pass: each edge drawn as a capsule of radius `width`
 * around it, writing `e + 1` into RGBA8 pixels (r low byte, b high), rows bottom-up as
 * `readPixels` gives them unless told otherwise.
 */

import type { ScreenEdge } from '../../src/geometry/visible-lines.js';

export interface IdPictureOptions {
  /** Rows bottom-up, as `readPixels` gives them. Default true. */
  flipY?: boolean;
  /**
   * Per edge, the side it is drawn on only (+1 positive, -1 negative, the other half hidden as
   * the surface hides a silhouette's inner half); 0 or absent for both.
   */
  sides?: readonly number[];
  /** Whether an occluder hides edge `e` at pixel (x, y), y down. */
  hidden?: (x: number, y: number, e: number) => boolean;
  /** Edges drawn earlier keep the pixels they share with later ones (a LESS depth test). */
  firstWins?: boolean;
}

/** Draws `edges` into a `width` × `height` ID picture. */
export function drawIdPicture(
  edges: readonly ScreenEdge[],
  width: number,
  height: number,
  options: IdPictureOptions = {},
): Uint8Array {
  const { flipY = true, sides = [], hidden, firstWins = false } = options;
  const ids = new Uint8Array(width * height * 4);
  edges.forEach((edge, e) => {
    const { x0, y0, x1, y1, width: r } = edge;
    const dx = x1 - x0;
    const dy = y1 - y0;
    const l = Math.hypot(dx, dy);
    const side = sides[e] ?? 0;
    const yTo = Math.min(height - 1, Math.floor(Math.max(y0, y1) + r));
    const xTo = Math.min(width - 1, Math.floor(Math.max(x0, x1) + r));
    for (let y = Math.max(0, Math.floor(Math.min(y0, y1) - r)); y <= yTo; y++) {
      for (let x = Math.max(0, Math.floor(Math.min(x0, x1) - r)); x <= xTo; x++) {
        const px = x + 0.5 - x0;
        const py = y + 0.5 - y0;
        const t = l > 0 ? Math.max(0, Math.min(1, (px * dx + py * dy) / (l * l))) : 0;
        if ((px - t * dx) ** 2 + (py - t * dy) ** 2 > r * r) continue;
        const s = l > 0 ? (px * dy - py * dx) / l : 0;
        if (side * s < 0) continue;
        if (hidden?.(x, y, e)) continue;
        const i = ((flipY ? height - 1 - y : y) * width + x) * 4;
        if (firstWins && (ids[i] | ids[i + 1] | ids[i + 2]) !== 0) continue;
        const id = e + 1;
        ids[i] = id & 0xff;
        ids[i + 1] = (id >> 8) & 0xff;
        ids[i + 2] = (id >> 16) & 0xff;
        ids[i + 3] = 255;
      }
    }
  });
  return ids;
}

/** The pixels of an ID picture that hold any edge, one byte each, rows y down. */
export function idCoverage(
  ids: Uint8Array,
  width: number,
  height: number,
  flipY = true,
): Uint8Array {
  const mask = new Uint8Array(width * height);
  for (let row = 0; row < height; row++) {
    const y = flipY ? height - 1 - row : row;
    for (let x = 0; x < width; x++) {
      const i = (row * width + x) * 4;
      if ((ids[i] | ids[i + 1] | ids[i + 2]) !== 0) mask[y * width + x] = 1;
    }
  }
  return mask;
}

/** A ScreenEdge with width 2 and black, unless told otherwise. */
export function screenEdge(
  x0: number,
  y0: number,
  x1: number,
  y1: number,
  k0: number,
  k1: number,
  extra: Partial<Pick<ScreenEdge, 'width' | 'color'>> = {},
): ScreenEdge {
  return { x0, y0, x1, y1, k0, k1, width: extra.width ?? 2, color: extra.color ?? 0 };
}
