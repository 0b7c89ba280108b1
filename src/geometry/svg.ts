/**
 * Polylines ({@link chainSpans}) as a standalone SVG 1.1 document.
 */

import type { Polyline } from './polylines.js';

export interface SVGOptions {
  /** The picture's size in device px: the `viewBox`, in which the polylines' points lie. */
  width: number;
  height: number;
  /** Device px per CSS px: the document's `width` and `height` are CSS px. */
  pixelRatio?: number;
  /** A background colour, 0xrrggbb, under the lines; none when undefined. */
  background?: number | undefined;
  /** The document's `<title>`. */
  title?: string;
}

/**
 * Writes `lines` as a standalone SVG 1.1 document: an XML declaration, `width` and `height` in
 * CSS px (device px / `pixelRatio`), a `viewBox` of the device pixels, and one `<path>` per line
 * (`M`/`L`, `Z` when closed), stroked with round joins and caps and not filled. Paths of one
 * colour and stroke width share a `<g>` that carries them, groups in order of first appearance;
 * numbers have at most 2 decimals. The same input gives the same text.
 *
 * @throws RangeError when the size, the pixel ratio or a line's point or width is not finite, or
 * a line has an odd number of coordinates.
 *
 * @example
 * ```ts
 * const svg = polylinesToSVG(lines, { width: 1600, height: 1200, pixelRatio: 2, title: 'sarge' });
 * ```
 */
export function polylinesToSVG(lines: readonly Polyline[], options: SVGOptions): string {
  const { width, height, background, title } = options;
  const pixelRatio = options.pixelRatio ?? 1;
  if (!(width > 0 && height > 0 && Number.isFinite(width) && Number.isFinite(height))) {
    throw new RangeError(`polylinesToSVG: the picture must have a size, not ${width} × ${height}`);
  }
  if (!(pixelRatio > 0 && Number.isFinite(pixelRatio))) {
    throw new RangeError(`polylinesToSVG: the pixel ratio must be positive, not ${pixelRatio}`);
  }

  const groups = new Map<string, string[]>();
  lines.forEach((line, i) => {
    if (line.points.length < 2 || line.points.length % 2 !== 0) {
      throw new RangeError(`polylinesToSVG: line ${i} has ${line.points.length} coordinates`);
    }
    const attributes = `stroke="${hex(line.color)}" stroke-width="${number(line.width, i)}"`;
    let group = groups.get(attributes);
    if (group === undefined) {
      group = [];
      groups.set(attributes, group);
    }
    group.push(`<path d="${pathData(line, i)}"/>`);
  });

  const out = [
    '<?xml version="1.0" encoding="UTF-8"?>',
    `<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="${number(width / pixelRatio)}" height="${number(height / pixelRatio)}" viewBox="0 0 ${number(width)} ${number(height)}">`,
  ];
  if (title !== undefined) out.push(`<title>${escapeXML(title)}</title>`);
  if (background !== undefined) {
    out.push(
      `<rect width="${number(width)}" height="${number(height)}" fill="${hex(background)}"/>`,
    );
  }
  if (groups.size > 0) {
    out.push('<g fill="none" stroke-linecap="round" stroke-linejoin="round">');
    for (const [attributes, paths] of groups) out.push(`<g ${attributes}>`, ...paths, '</g>');
    out.push('</g>');
  }
  out.push('</svg>', '');
  return out.join('\n');
}

function pathData(line: Polyline, index: number): string {
  const { points } = line;
  let d = `M${number(points[0], index)} ${number(points[1], index)}`;
  // A dot: a zero-length segment, which round caps draw.
  if (points.length === 2) d += `L${number(points[0], index)} ${number(points[1], index)}`;
  for (let i = 2; i < points.length; i += 2) {
    d += `L${number(points[i], index)} ${number(points[i + 1], index)}`;
  }
  return line.closed ? `${d}Z` : d;
}

/** `v` with at most 2 decimals and no trailing zeros. */
function number(v: number, line?: number): string {
  if (!Number.isFinite(v)) {
    const where = line === undefined ? '' : ` in line ${line}`;
    throw new RangeError(`polylinesToSVG: ${v}${where} is not a finite number`);
  }
  const r = Math.round(v * 100) / 100;
  return r === 0 ? '0' : String(r);
}

function hex(color: number): string {
  return `#${((color >>> 0) & 0xffffff).toString(16).padStart(6, '0')}`;
}

const ENTITIES: Readonly<Record<string, string | undefined>> = Object.freeze({
  '&': '&amp;',
  '<': '&lt;',
  '>': '&gt;',
  '"': '&quot;',
  "'": '&apos;',
});

/**
 * `text` as XML character data or an attribute value: markup characters as entities, and the
 * characters XML 1.0 forbids (C0 controls but tab and line ends, U+FFFE, U+FFFF, lone
 * surrogates) left out, so that any string gives a well-formed document.
 */
function escapeXML(text: string): string {
  let out = '';
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (c >= 0xd800 && c <= 0xdbff) {
      const next = text.charCodeAt(i + 1);
      if (next >= 0xdc00 && next <= 0xdfff) out += text[i] + text[++i];
      continue;
    }
    const forbidden =
      (c < 0x20 && c !== 0x09 && c !== 0x0a && c !== 0x0d) ||
      (c >= 0xdc00 && c <= 0xdfff) ||
      c === 0xfffe ||
      c === 0xffff;
    if (!forbidden) out += ENTITIES[text[i]] ?? text[i];
  }
  return out;
}
