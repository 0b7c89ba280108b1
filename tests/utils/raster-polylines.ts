/**
 * A reference rasteriser for stroked polylines, to compare an SVG export with the outline
 * pass's own pixels without a browser: a pixel is covered when its centre lies within half the
 * stroke width of a segment, which is a stroke with round joins and caps.
 */

import type { Polyline } from '../../src/geometry/visible-lines.js';

/**
 * Strokes `lines` onto a `width` × `height` mask (1 covered, 0 not), one byte per pixel, rows
 * y down as the polylines' points are. A closed line has its closing segment; a line of one
 * repeated point is a dot.
 */
export function rasterPolylines(
  lines: readonly Polyline[],
  width: number,
  height: number,
): Uint8Array {
  const mask = new Uint8Array(width * height);
  for (const line of lines) {
    const r = line.width / 2;
    const p = line.points;
    const n = p.length / 2;
    const segments = line.closed && n > 2 ? n : n - 1;
    for (let k = 0; k < Math.max(1, segments); k++) {
      const j = Math.min((k + 1) % n, n - 1);
      strokeSegment(mask, width, height, p[2 * k], p[2 * k + 1], p[2 * j], p[2 * j + 1], r);
    }
  }
  return mask;
}

function strokeSegment(
  mask: Uint8Array,
  width: number,
  height: number,
  ax: number,
  ay: number,
  bx: number,
  by: number,
  r: number,
): void {
  // Pixel x has its centre at x + 0.5: those within [min - r, max + r].
  const xFrom = Math.max(0, Math.ceil(Math.min(ax, bx) - r - 0.5));
  const xTo = Math.min(width - 1, Math.floor(Math.max(ax, bx) + r - 0.5));
  const yFrom = Math.max(0, Math.ceil(Math.min(ay, by) - r - 0.5));
  const yTo = Math.min(height - 1, Math.floor(Math.max(ay, by) + r - 0.5));
  const dx = bx - ax;
  const dy = by - ay;
  const ll = dx * dx + dy * dy;
  const r2 = r * r + 1e-9;
  for (let y = yFrom; y <= yTo; y++) {
    for (let x = xFrom; x <= xTo; x++) {
      const px = x + 0.5 - ax;
      const py = y + 0.5 - ay;
      const t = ll > 0 ? Math.max(0, Math.min(1, (px * dx + py * dy) / ll)) : 0;
      const ex = px - t * dx;
      const ey = py - t * dy;
      if (ex * ex + ey * ey <= r2) mask[y * width + x] = 1;
    }
  }
}

/** Pixel counts of two masks of one size: covered in both, in `a` only, in `b` only. */
export function compareMasks(
  a: Uint8Array,
  b: Uint8Array,
): { both: number; onlyA: number; onlyB: number } {
  let both = 0;
  let onlyA = 0;
  let onlyB = 0;
  for (let i = 0; i < a.length; i++) {
    if (a[i] && b[i]) both++;
    else if (a[i]) onlyA++;
    else if (b[i]) onlyB++;
  }
  return { both, onlyA, onlyB };
}
