import { describe, expect, it } from 'vitest';
import {
  chainSpans,
  nearestEdgeIds,
  type ScreenEdge,
  type VisibleSpan,
  visibleSpans,
} from '../../src/geometry/visible-lines.js';
import { drawIdPicture, idCoverage, screenEdge } from '../utils/id-picture.js';
import { compareMasks, rasterPolylines } from '../utils/raster-polylines.js';

const W = 160;
const H = 120;

/** The place along `edge` (device px from end 0) of pixel (x, y)'s centre, not clamped. */
function alongOf(edge: ScreenEdge, x: number, y: number): number {
  const dx = edge.x1 - edge.x0;
  const dy = edge.y1 - edge.y0;
  return ((x + 0.5 - edge.x0) * dx + (y + 0.5 - edge.y0) * dy) / Math.hypot(dx, dy);
}

function lengthOf(edge: ScreenEdge): number {
  return Math.hypot(edge.x1 - edge.x0, edge.y1 - edge.y0);
}

function spansOf(spans: VisibleSpan[], edge: number): VisibleSpan[] {
  return spans.filter((s) => s.edge === edge);
}

describe('visibleSpans', () => {
  it('gives a whole, visible edge as one span from end to end', () => {
    const edges = [screenEdge(20, 30, 120, 30, 0, 1)];
    const spans = visibleSpans(drawIdPicture(edges, W, H), W, H, edges);
    expect(spans).toEqual([{ edge: 0, t0: 0, t1: 1, side: 0 }]);
  });

  it('leaves out a hidden stretch, its ends right within a pixel, in any direction', () => {
    const edges = [
      screenEdge(20, 30, 120, 30, 0, 1),
      screenEdge(15, 110, 140, 20, 2, 3, { width: 3 }),
      screenEdge(100, 100, 30, 60, 4, 5, { width: 1.5 }),
    ];
    // An occluder over the stretch [35, 60] px along each edge.
    const hideFrom = 35;
    const hideTo = 60;
    const ids = drawIdPicture(edges, W, H, {
      hidden: (x, y, e) => {
        const a = alongOf(edges[e], x, y);
        return a >= hideFrom && a <= hideTo;
      },
    });
    const spans = visibleSpans(ids, W, H, edges);
    for (let e = 0; e < edges.length; e++) {
      const l = lengthOf(edges[e]);
      const [before, after, ...rest] = spansOf(spans, e);
      expect(rest).toEqual([]);
      expect(before.t0).toBe(0);
      expect(Math.abs(before.t1 * l - hideFrom)).toBeLessThanOrEqual(1);
      expect(Math.abs(after.t0 * l - hideTo)).toBeLessThanOrEqual(1);
      expect(after.t1).toBe(1);
      // Nothing of the hidden stretch is left.
      for (const s of spansOf(spans, e)) {
        expect(s.t1 * l <= hideFrom + 1 || s.t0 * l >= hideTo - 1).toBe(true);
      }
    }
  });

  it('reads rows bottom-up by default, and top-down with flipY false', () => {
    const edges = [screenEdge(20, 10, 90, 25, 0, 1), screenEdge(30, 100, 40, 50, 1, 2)];
    const hidden = (x: number) => x > 50 && x < 60;
    const bottomUp = visibleSpans(drawIdPicture(edges, W, H, { hidden }), W, H, edges);
    const topDown = visibleSpans(
      drawIdPicture(edges, W, H, { hidden, flipY: false }),
      W,
      H,
      edges,
      { flipY: false },
    );
    expect(topDown).toEqual(bottomUp);
    expect(spansOf(bottomUp, 0)).toHaveLength(2);
    // Read the wrong way up, the pixels lie far from their edges and the hidden stretch moves.
    const misread = visibleSpans(drawIdPicture(edges, W, H, { hidden }), W, H, edges, {
      flipY: false,
    });
    expect(misread).not.toEqual(bottomUp);
  });

  it('decodes 24-bit ids: r the low byte, b the high one', () => {
    const edges: ScreenEdge[] = [];
    for (let e = 0; e < 70_000; e++) edges.push(screenEdge(-50, -50, -40, -50, e, e + 1));
    edges[300] = screenEdge(10, 10, 60, 10, 300, 301);
    edges[69_999] = screenEdge(10, 60, 60, 60, 69_999, 70_000);
    const ids = drawIdPicture(edges, W, H);
    const pixel = ((H - 1 - 60) * W + 30) * 4;
    expect([...ids.subarray(pixel, pixel + 3)]).toEqual([0x70, 0x11, 0x01]);
    const spans = visibleSpans(ids, W, H, edges);
    expect(spans.map((s) => s.edge)).toEqual([300, 69_999]);
  });

  it('refuses a short picture and ids beyond the edge list', () => {
    const edges = [screenEdge(20, 30, 120, 30, 0, 1)];
    expect(() => visibleSpans(new Uint8Array(W * H * 4 - 1), W, H, edges)).toThrow(RangeError);
    const ids = drawIdPicture(edges, W, H);
    ids[0] = 2;
    expect(() => visibleSpans(ids, W, H, edges)).toThrow(/edge id 2, of 1 edges/);
  });

  it('closes gaps shorter than `gap` and keeps longer ones', () => {
    const edges = [screenEdge(20, 30, 120, 30, 0, 1)];
    const hide = (from: number, to: number) =>
      drawIdPicture(edges, W, H, {
        hidden: (x, y) => alongOf(edges[0], x, y) >= from && alongOf(edges[0], x, y) < to,
      });
    expect(visibleSpans(hide(40, 41), W, H, edges)).toHaveLength(1);
    expect(visibleSpans(hide(40, 43), W, H, edges)).toHaveLength(2);
    expect(visibleSpans(hide(40, 43), W, H, edges, { gap: 4 })).toHaveLength(1);
  });

  it('keeps an edge shorter than a pixel, or a point, as one whole span', () => {
    const edges = [
      screenEdge(50.2, 50.2, 50.6, 50.5, 0, 1),
      screenEdge(90, 40, 90, 40, 2, 3),
      screenEdge(-10, -10, -10.5, -10, 4, 5),
    ];
    const spans = visibleSpans(drawIdPicture(edges, W, H), W, H, edges);
    expect(spans).toEqual([
      { edge: 0, t0: 0, t1: 1, side: 0 },
      { edge: 1, t0: 0, t1: 1, side: 0 },
    ]);
  });

  it('tells the side: positive on the left going from end 0 to end 1, y down', () => {
    const rightwards = [screenEdge(20, 30, 120, 30, 0, 1, { width: 3 })];
    const leftwards = [screenEdge(120, 30, 20, 30, 0, 1, { width: 3 })];
    const above = (_x: number, y: number) => y >= 30;
    const below = (_x: number, y: number) => y < 30;
    const side = (edges: ScreenEdge[], hidden?: (x: number, y: number) => boolean) =>
      visibleSpans(drawIdPicture(edges, W, H, { hidden }), W, H, edges).map((s) => s.side);
    expect(side(rightwards, above)).toEqual([1]);
    expect(side(rightwards, below)).toEqual([-1]);
    expect(side(rightwards)).toEqual([0]);
    expect(side(leftwards, above)).toEqual([-1]);
    expect(side(leftwards, below)).toEqual([1]);
    // Downwards, the left is +x.
    const downwards = [screenEdge(60, 10, 60, 100, 0, 1, { width: 3 })];
    expect(side(downwards, (x) => x < 60)).toEqual([1]);
  });

  it('reaches a shared vertex even where the next capsule took the pixels there', () => {
    for (const firstWins of [false, true]) {
      const edges = [
        screenEdge(20, 30, 60, 30, 1, 2, { width: 3 }),
        screenEdge(60, 30, 100, 30, 2, 3, { width: 3 }),
        screenEdge(100, 30, 100, 90, 3, 4, { width: 3 }),
      ];
      const spans = visibleSpans(drawIdPicture(edges, W, H, { firstWins }), W, H, edges);
      expect(spans).toEqual([
        { edge: 0, t0: 0, t1: 1, side: 0 },
        { edge: 1, t0: 0, t1: 1, side: 0 },
        { edge: 2, t0: 0, t1: 1, side: 0 },
      ]);
      expect(chainSpans(spans, edges)).toHaveLength(1);
    }
  });

  it('does not reach an end hidden further than gap + width', () => {
    const edges = [screenEdge(20, 30, 60, 30, 1, 2, { width: 3 })];
    const ids = drawIdPicture(edges, W, H, { hidden: (x) => x >= 50 });
    const [span] = visibleSpans(ids, W, H, edges);
    expect(span.t0).toBe(0);
    expect(Math.abs(span.t1 * 40 - 30)).toBeLessThanOrEqual(1);
  });

  it('drops specks shorter than minLength inside an edge, not pieces at its ends', () => {
    const edges = [screenEdge(20, 30, 120, 30, 0, 1), screenEdge(20, 60, 22, 60, 2, 3)];
    const ids = drawIdPicture(edges, W, H, {
      hidden: (x, y, e) =>
        e === 0 && (alongOf(edges[0], x, y) < 50 || alongOf(edges[0], x, y) > 52),
    });
    expect(visibleSpans(ids, W, H, edges).map((s) => s.edge)).toEqual([0, 1]);
    expect(visibleSpans(ids, W, H, edges, { minLength: 3 }).map((s) => s.edge)).toEqual([1]);
  });

  it('agrees, stroked, with the ID pass pixels of a scene with occlusion and silhouettes', () => {
    // A square outlined on its outside only (a silhouette: positive side out, clockwise on
    // screen), a crease across it on both sides, and a disc hiding part of both.
    const edges = [
      screenEdge(30, 20, 110, 20, 0, 1, { width: 3 }),
      screenEdge(110, 20, 110, 100, 1, 2, { width: 3 }),
      screenEdge(110, 100, 30, 100, 2, 3, { width: 3 }),
      screenEdge(30, 100, 30, 20, 3, 0, { width: 3 }),
      screenEdge(30, 60, 70, 40, 0 + 10, 11, { width: 2 }),
      screenEdge(70, 40, 110, 60, 11, 12, { width: 2 }),
    ];
    const sides = [1, 1, 1, 1, 0, 0];
    const hidden = (x: number, y: number) => (x + 0.5 - 110) ** 2 + (y + 0.5 - 100) ** 2 < 15 ** 2;
    const ids = drawIdPicture(edges, W, H, { sides, hidden });
    const spans = visibleSpans(ids, W, H, edges);
    expect(spans.map((s) => s.side)).toEqual([1, 1, 1, 1, 0, 0]);
    const lines = chainSpans(spans, edges);
    // The square opens at the disc: one line round it; the crease's two edges make one more.
    expect(lines).toHaveLength(2);
    const stroked = rasterPolylines(lines, W, H);
    const { both, onlyA, onlyB } = compareMasks(idCoverage(ids, W, H), stroked);
    expect(both).toBeGreaterThan(1000);
    // Off by pixel-centre rounding at the corners and the round caps at the cuts only.
    expect(onlyA / both).toBeLessThan(0.01);
    expect(onlyB / both).toBeLessThan(0.02);
    // Nothing drawn under the disc beyond a cap's overhang.
    for (let y = 0; y < H; y++) {
      for (let x = 0; x < W; x++) {
        if ((x + 0.5 - 110) ** 2 + (y + 0.5 - 100) ** 2 < 12 ** 2)
          expect(stroked[y * W + x]).toBe(0);
      }
    }
  });
});

describe('nearestEdgeIds', () => {
  it("gives the rim back to the rim's edge where a line into the model drew its round end over it", () => {
    // A rim along y = 40 (visible above it only) and an edge from its middle down into the model,
    // drawn last: its round end takes rim pixels above y = 40.
    const rim = screenEdge(20, 40, 140, 40, 0, 1, { width: 3 });
    const spoke = screenEdge(80, 40, 80, 100, 2, 3, { width: 3 });
    const edges = [rim, spoke];
    const hidden = (_x: number, y: number) => y + 0.5 > 40; // the model's front faces hide y > 40
    const ids = drawIdPicture(edges, W, H, { hidden });
    const spokePixels = (picture: Uint8Array) => {
      let n = 0;
      for (let i = 0; i < W * H; i++) if (picture[i * 4] === 2) n++;
      return n;
    };
    expect(spokePixels(ids)).toBeGreaterThan(5);
    const nearest = nearestEdgeIds(ids, W, H, edges);
    // Every pixel is still inked, now by the rim (nearer: the spoke's end is a point).
    expect(idCoverage(nearest, W, H)).toEqual(idCoverage(ids, W, H));
    expect(spokePixels(nearest)).toBe(0);
    // So the rim is one piece on one side, and the spoke has nothing to stroke.
    const spans = visibleSpans(nearest, W, H, edges);
    expect(spans).toEqual([{ edge: 0, t0: 0, t1: 1, side: 1 }]);
  });

  it('keeps pixels of lines that are nearest themselves', () => {
    const edges = [screenEdge(10, 20, 150, 20, 0, 1), screenEdge(10, 80, 150, 80, 2, 3)];
    const ids = drawIdPicture(edges, W, H);
    expect(nearestEdgeIds(ids, W, H, edges)).toEqual(ids);
  });
});
