import { describe, expect, it } from 'vitest';
import { type Polyline, polylinesToSVG } from '../../src/geometry/visible-lines.js';
import { findAll, parseXML } from '../utils/xml-check.js';

function line(points: number[], extra: Partial<Polyline> = {}): Polyline {
  return { points, width: 2, color: 0x000000, closed: false, edges: [], ...extra };
}

const LINES = [
  line([10, 20, 30.456, 40.004, 50, 60]),
  line([1, 1, 99, 1, 99, 79], { color: 0xff8000, width: 4.125, closed: true }),
  line([-0.001, 5, 7, 8]),
  line([12, 12, 12, 12], { color: 0xff8000, width: 4.125 }),
];

/** Every number in a path's data, checked to have at most 2 decimals. */
function pathNumbers(d: string): number[] {
  expect(d).toMatch(/^M[^MZ]*Z?$/);
  const tokens = d.split(/[MLZ ]/).filter((t) => t !== '');
  for (const t of tokens) expect(t).toMatch(/^-?\d+(\.\d{1,2})?$/);
  return tokens.map(Number);
}

describe('polylinesToSVG', () => {
  it('writes a well-formed SVG 1.1 document sized in CSS px over a device-px viewBox', () => {
    const root = parseXML(polylinesToSVG(LINES, { width: 200, height: 160, pixelRatio: 2 }));
    expect(root.name).toBe('svg');
    expect(root.attributes).toMatchObject({
      xmlns: 'http://www.w3.org/2000/svg',
      version: '1.1',
      width: '100',
      height: '80',
      viewBox: '0 0 200 160',
    });
  });

  it('writes one round-capped, unfilled path per line, grouped by colour and width', () => {
    const root = parseXML(polylinesToSVG(LINES, { width: 200, height: 160 }));
    const paths = findAll(root, 'path');
    expect(paths).toHaveLength(LINES.length);
    const [outer] = root.children;
    expect(outer.attributes).toEqual({
      fill: 'none',
      'stroke-linecap': 'round',
      'stroke-linejoin': 'round',
    });
    expect(outer.children.map((g) => g.attributes)).toEqual([
      { stroke: '#000000', 'stroke-width': '2' },
      { stroke: '#ff8000', 'stroke-width': '4.13' },
    ]);
    expect(outer.children.map((g) => g.children.length)).toEqual([2, 2]);
    const d = outer.children.flatMap((g) => g.children.map((p) => p.attributes.d));
    expect(d).toEqual(['M10 20L30.46 40L50 60', 'M0 5L7 8', 'M1 1L99 1L99 79Z', 'M12 12L12 12']);
    for (const path of d) expect(pathNumbers(path).every(Number.isFinite)).toBe(true);
  });

  it('escapes the title, and leaves out characters XML forbids', () => {
    const title = `<Sarge> & "Co" 'red'\u0001\ud800 é 🙂`;
    const svg = polylinesToSVG(LINES, { width: 20, height: 20, title });
    expect(svg).not.toContain('<Sarge>');
    const [titleElement] = findAll(parseXML(svg), 'title');
    expect(titleElement.text).toBe(`<Sarge> & "Co" 'red' é 🙂`);
  });

  it('paints a background under the lines when asked', () => {
    const root = parseXML(polylinesToSVG(LINES, { width: 20, height: 10, background: 0x0a0b0c }));
    expect(root.children[0]).toMatchObject({
      name: 'rect',
      attributes: { width: '20', height: '10', fill: '#0a0b0c' },
    });
    expect(findAll(parseXML(polylinesToSVG(LINES, { width: 20, height: 10 })), 'rect')).toEqual([]);
  });

  it('is deterministic, and well-formed with no lines', () => {
    const options = { width: 64, height: 48, title: 'x' };
    expect(polylinesToSVG(LINES, options)).toBe(
      polylinesToSVG(
        LINES.map((l) => ({ ...l })),
        options,
      ),
    );
    const empty = parseXML(polylinesToSVG([], options));
    expect(findAll(empty, 'path')).toEqual([]);
  });

  it('refuses coordinates that are not finite, odd coordinate counts and no size', () => {
    expect(() => polylinesToSVG([line([0, 0, Number.NaN, 1])], { width: 9, height: 9 })).toThrow(
      /NaN in line 0/,
    );
    expect(() => polylinesToSVG([line([0, 0, 1])], { width: 9, height: 9 })).toThrow(RangeError);
    expect(() => polylinesToSVG([], { width: 0, height: 9 })).toThrow(RangeError);
    expect(() => polylinesToSVG([], { width: 9, height: 9, pixelRatio: 0 })).toThrow(RangeError);
  });
});

describe('parseXML (the test check itself)', () => {
  it('rejects what is not well-formed', () => {
    const head = '<?xml version="1.0" encoding="UTF-8"?>\n';
    expect(() => parseXML(`${head}<a><b></a></b>`)).toThrow(/closes/);
    expect(() => parseXML(`${head}<a x=1/>`)).toThrow(/malformed/);
    expect(() => parseXML(`${head}<a>1 < 2</a>`)).toThrow(/malformed/);
    expect(() => parseXML(`${head}<a>R&D</a>`)).toThrow(/entity/);
    expect(() => parseXML(`${head}<a/><b/>`)).toThrow(/second root/);
    expect(() => parseXML(`${head}<a>\u0001</a>`)).toThrow(/U\+1/);
    expect(() => parseXML('<a/>')).toThrow(/declaration/);
    expect(parseXML(`${head}<a x="&lt;"><b/>t&amp;</a>\n`)).toEqual({
      name: 'a',
      attributes: { x: '<' },
      children: [{ name: 'b', attributes: {}, children: [], text: '' }],
      text: 't&',
    });
  });
});
