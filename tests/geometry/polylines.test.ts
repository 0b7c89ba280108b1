import { describe, expect, it } from 'vitest';
import {
  chainSpans,
  type Polyline,
  type ScreenEdge,
  type Side,
  type VisibleSpan,
} from '../../src/geometry/visible-lines.js';
import { screenEdge } from '../utils/id-picture.js';

/** Whole spans of `edges`, with the given sides (0 where absent). */
function whole(edges: readonly ScreenEdge[], sides: readonly Side[] = []): VisibleSpan[] {
  return edges.map((_, edge) => ({ edge, t0: 0, t1: 1, side: sides[edge] ?? 0 }));
}

function pointsOf(line: Polyline): [number, number][] {
  const out: [number, number][] = [];
  for (let i = 0; i < line.points.length; i += 2) out.push([line.points[i], line.points[i + 1]]);
  return out;
}

/** Distance from (px, py) to the line through a and b. */
function lineDistance(px: number, py: number, a: number[], b: number[]): number {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  return Math.abs((px - a[0]) * dy - (py - a[1]) * dx) / Math.hypot(dx, dy);
}

const SQUARE = [
  screenEdge(20, 20, 80, 20, 0, 1),
  screenEdge(80, 20, 80, 80, 1, 2),
  screenEdge(80, 80, 20, 80, 2, 3),
  screenEdge(20, 80, 20, 20, 3, 0),
];

describe('chainSpans', () => {
  it('chains a square of 4 edges into 1 closed polyline, its first point not repeated', () => {
    const lines = chainSpans(whole(SQUARE), SQUARE);
    expect(lines).toHaveLength(1);
    const [line] = lines;
    expect(line.closed).toBe(true);
    expect(pointsOf(line)).toEqual([
      [20, 20],
      [80, 20],
      [80, 80],
      [20, 80],
    ]);
    expect(line.edges).toEqual([0, 1, 2, 3]);
    expect(line.width).toBe(4);
    // The loop's last edge ends on its first point, whatever rounding its projection had.
    const rounded = [...SQUARE.slice(0, 3), screenEdge(20, 80, 20.001, 19.999, 3, 0)];
    expect(pointsOf(chainSpans(whole(rounded), rounded)[0])).toHaveLength(4);
  });

  it('chains a square whatever its edges directions and order', () => {
    const edges = [
      screenEdge(80, 80, 80, 20, 2, 1),
      screenEdge(20, 20, 80, 20, 0, 1),
      screenEdge(20, 20, 20, 80, 0, 3),
      screenEdge(80, 80, 20, 80, 2, 3),
    ];
    const lines = chainSpans(whole(edges), edges);
    expect(lines).toHaveLength(1);
    expect(lines[0].closed).toBe(true);
    expect(new Set(pointsOf(lines[0]).map((p) => p.join()))).toEqual(
      new Set(['20,20', '80,20', '80,80', '20,80']),
    );
  });

  it('goes straight on through a T junction, the stem a line of its own', () => {
    const left = screenEdge(10, 50, 50, 50, 1, 2);
    const right = screenEdge(50, 50, 90, 50, 2, 3);
    const stem = screenEdge(50, 50, 50, 90, 2, 4);
    for (const edges of [
      [left, right, stem],
      [stem, left, right],
      [right, stem, left],
    ]) {
      const lines = chainSpans(whole(edges), edges);
      expect(lines).toHaveLength(2);
      const straight = lines.find((l) => l.edges.length === 2)!;
      expect(straight.edges.map((e) => edges[e])).toEqual(expect.arrayContaining([left, right]));
      expect(pointsOf(straight).every(([, y]) => y === 50)).toBe(true);
      expect(
        pointsOf(straight)
          .map(([x]) => x)
          .sort((a, b) => a - b),
      ).toEqual([10, 50, 90]);
      const other = lines.find((l) => l.edges.length === 1)!;
      expect(edges[other.edges[0]]).toBe(stem);
    }
  });

  it('goes straight on both ways through a crossing', () => {
    const edges = [
      screenEdge(50, 50, 90, 50, 0, 1),
      screenEdge(50, 50, 50, 10, 0, 2),
      screenEdge(10, 50, 50, 50, 3, 0),
      screenEdge(50, 90, 50, 50, 4, 0),
    ];
    const lines = chainSpans(whole(edges), edges);
    expect(lines.map((l) => [...l.edges].sort())).toEqual([
      [0, 2],
      [1, 3],
    ]);
  });

  it('breaks at a change of colour, and of width beyond the tolerance', () => {
    const row = (colors: number[], widths: number[]) =>
      colors.map((color, i) =>
        screenEdge(10 + 20 * i, 30, 30 + 20 * i, 30, i, i + 1, { color, width: widths[i] }),
      );
    const count = (edges: ScreenEdge[]) => chainSpans(whole(edges), edges).length;
    expect(count(row([0x112233, 0x112233, 0x112233], [2, 2, 2]))).toBe(1);
    expect(count(row([0x112233, 0xff0000, 0x112233], [2, 2, 2]))).toBe(3);
    expect(count(row([0x112233, 0x112233, 0x112233], [2, 2.15, 2.3]))).toBe(1);
    expect(count(row([0x112233, 0x112233, 0x112233], [2, 2.5, 2.5]))).toBe(2);
    expect(
      chainSpans(whole(row([1, 1], [2, 2.5])), row([1, 1], [2, 2.5]), { widthTolerance: 0.25 }),
    ).toHaveLength(1);
  });

  it('ends a chain at a cut inside an edge', () => {
    const edges = [screenEdge(10, 30, 50, 30, 1, 2), screenEdge(50, 30, 90, 30, 2, 3)];
    const spans: VisibleSpan[] = [
      { edge: 0, t0: 0, t1: 0.5, side: 0 },
      { edge: 1, t0: 0, t1: 1, side: 0 },
    ];
    const lines = chainSpans(spans, edges);
    expect(lines.map((l) => l.points)).toEqual([
      [10, 30, 30, 30],
      [50, 30, 90, 30],
    ]);
  });

  it('moves a one-sided line half its width to its side, stroked at its width', () => {
    const edges = [screenEdge(20, 30, 120, 30, 0, 1, { width: 4 })];
    const line = (side: Side) => chainSpans(whole(edges, [side]), edges)[0];
    // Rightwards, the positive side is above (y down).
    expect(line(1)).toMatchObject({ points: [20, 28, 120, 28], width: 4 });
    expect(line(-1)).toMatchObject({ points: [20, 32, 120, 32], width: 4 });
    expect(line(0)).toMatchObject({ points: [20, 30, 120, 30], width: 8 });
  });

  it('joins one-sided edges by their side along the chain, an edge walked 1 to 0 negated', () => {
    // The ink is above both: the rightwards edge has it on its positive side, the leftwards
    // one on its negative side.
    const a = screenEdge(20, 30, 60, 30, 0, 1, { width: 4 });
    const b = screenEdge(100, 30, 60, 30, 2, 1, { width: 4 });
    for (const [edges, sides] of [
      [
        [a, b],
        [1, -1],
      ],
      [
        [b, a],
        [-1, 1],
      ],
    ] as [ScreenEdge[], Side[]][]) {
      const lines = chainSpans(whole(edges, sides), edges);
      expect(lines).toHaveLength(1);
      expect(pointsOf(lines[0]).every(([, y]) => y === 28)).toBe(true);
    }
    // Ink above one and below the other: two lines.
    expect(chainSpans(whole([a, b], [1, 1]), [a, b])).toHaveLength(2);
    // Ink on both sides of one: two lines, one centred and twice as wide.
    expect(chainSpans(whole([a, b], [1, 0]), [a, b]).map((l) => l.width)).toEqual([4, 8]);
  });

  it('keeps a one-sided line parallel to its edges at a corner, by miter or by two points', () => {
    const corner = [
      screenEdge(20, 20, 80, 20, 0, 1, { width: 4 }),
      screenEdge(80, 20, 80, 80, 1, 2, { width: 4 }),
    ];
    expect(chainSpans(whole(corner, [1, 1]), corner)[0].points).toEqual([20, 18, 82, 18, 82, 80]);
    expect(chainSpans(whole(corner, [-1, -1]), corner)[0].points).toEqual([20, 22, 78, 22, 78, 80]);

    // A hairpin: the corner would move too far, so it becomes a point on each parallel.
    const hairpin = [
      screenEdge(20, 20, 80, 20, 0, 1, { width: 4 }),
      screenEdge(80, 20, 20, 30, 1, 2, { width: 4 }),
    ];
    const [line] = chainSpans(whole(hairpin, [1, 1]), hairpin);
    const p = pointsOf(line);
    expect(p).toHaveLength(4);
    const segments = [
      [0, 1, [20, 20], [80, 20]],
      [2, 3, [80, 20], [20, 30]],
    ] as const;
    for (const [i, j, a, b] of segments) {
      expect(lineDistance(p[i][0], p[i][1], [...a], [...b])).toBeCloseTo(2, 9);
      expect(lineDistance(p[j][0], p[j][1], [...a], [...b])).toBeCloseTo(2, 9);
    }
  });

  it('gives fewer lines than edges on a grid: each span once, straight through', () => {
    // 4 × 4 vertices, 24 edges: the rim is one loop, the 2 inner rows and columns a line each.
    const edges: ScreenEdge[] = [];
    const key = (i: number, j: number) => 4 * j + i;
    for (let j = 0; j < 4; j++) {
      for (let i = 0; i < 3; i++) {
        edges.push(
          screenEdge(10 + 20 * i, 10 + 20 * j, 30 + 20 * i, 10 + 20 * j, key(i, j), key(i + 1, j)),
        );
        edges.push(
          screenEdge(10 + 20 * j, 10 + 20 * i, 10 + 20 * j, 30 + 20 * i, key(j, i), key(j, i + 1)),
        );
      }
    }
    const spans = whole(edges);
    // Any order of the spans chains alike.
    for (const order of [
      spans,
      [...spans].reverse(),
      spans.filter((_, i) => i % 2).concat(spans.filter((_, i) => i % 2 === 0)),
    ]) {
      const lines = chainSpans(order, edges);
      expect(lines).toHaveLength(5);
      expect(lines.filter((l) => l.closed)).toHaveLength(1);
      expect(lines.flatMap((l) => l.edges).sort((a, b) => a - b)).toEqual(edges.map((_, e) => e));
      for (const line of lines.filter((l) => !l.closed)) {
        const p = pointsOf(line);
        expect(p.every(([x]) => x === p[0][0]) || p.every(([, y]) => y === p[0][1])).toBe(true);
      }
    }
  });

  it('draws a dot for a point edge, and refuses a span of no edge', () => {
    const edges = [screenEdge(40, 40, 40, 40, 0, 1)];
    expect(chainSpans(whole(edges, [1]), edges)[0].points).toEqual([40, 40, 40, 40]);
    expect(() => chainSpans([{ edge: 1, t0: 0, t1: 1, side: 0 }], edges)).toThrow(RangeError);
  });
});
