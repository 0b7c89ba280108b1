import { describe, expect, it } from 'vitest';
import type { MD3Surface } from '../../src/formats/md3/types.js';
import { buildEdges, creaseEdges, type EdgeList, NO_FACE } from '../../src/geometry/edges.js';
import { identityWeld, weldSurface } from '../../src/geometry/weld.js';
import { boxSurface } from '../utils/md3-fixtures.js';
import { BOX_SIDE_CORNERS, BOX_SIDE_FACES, splitSeam } from './seams.js';

function withoutFace(surface: MD3Surface, face: number): MD3Surface {
  const indices = new Uint32Array(surface.indices.length - 3);
  indices.set(surface.indices.subarray(0, face * 3));
  indices.set(surface.indices.subarray(face * 3 + 3), face * 3);
  return { ...surface, indices };
}

/** Whether edge e joins two corners that differ in one coordinate only (a cube edge). */
function isCubeEdge(surface: MD3Surface, edges: EdgeList, rep: Uint32Array, e: number): boolean {
  const va = rep[edges.a[e]];
  const vb = rep[edges.b[e]];
  let differ = 0;
  for (let k = 0; k < 3; k++) {
    if (surface.positions[va * 3 + k] !== surface.positions[vb * 3 + k]) differ++;
  }
  return differ === 1;
}

describe('buildEdges', () => {
  it('finds E = 3F/2 = 18 edges and no boundary on a closed box', () => {
    const box = boxSurface('box', 1);
    const edges = buildEdges(box, weldSurface(box));
    expect(edges.count).toBe(18);
    expect(edges.boundaryCount).toBe(0);
    expect(edges.nonManifoldCount).toBe(0);
    const seen = new Set<string>();
    for (let e = 0; e < edges.count; e++) {
      expect(edges.a[e]).toBeLessThan(edges.b[e]);
      expect(edges.faceB[e]).not.toBe(NO_FACE);
      expect(edges.faceA[e]).not.toBe(edges.faceB[e]);
      seen.add(`${edges.a[e]}-${edges.b[e]}`);
    }
    expect(seen.size).toBe(18);
  });

  it('finds 3 boundary edges when one triangle is removed', () => {
    const open = withoutFace(boxSurface('box', 1), 0);
    const edges = buildEdges(open, weldSurface(open));
    expect(edges.count).toBe(18);
    expect(edges.boundaryCount).toBe(3);
  });

  it('closes a seam when welded, and opens it when not', () => {
    const split = splitSeam(boxSurface('box', 1), BOX_SIDE_CORNERS, BOX_SIDE_FACES);
    const welded = buildEdges(split, weldSurface(split));
    expect(welded.count).toBe(18);
    expect(welded.boundaryCount).toBe(0);
    // Unwelded, the split side is a separate square: its 4 rim edges appear twice, all open.
    const unwelded = buildEdges(split, identityWeld(split.numVerts));
    expect(unwelded.count).toBe(22);
    expect(unwelded.boundaryCount).toBe(8);
  });

  it('pairs the faces of a non-manifold edge and leaves the odd one as a boundary', () => {
    // Box plus a fin: triangle 12 on the diagonal 0-3 of the bottom (faces 0 and 1), out to a
    // new vertex 8 below the box. Face 0 runs 0 -> 3, face 1 runs 3 -> 0, the fin 0 -> 3.
    const box = splitSeam(boxSurface('box', 1), [0], []);
    box.positions.set([0, 0, -10], 8 * 3);
    const fin = { ...box, indices: new Uint32Array([...box.indices, 0, 3, 8]) };
    const edges = buildEdges(fin, weldSurface(fin));
    // The diagonal gives one pair and one boundary entry; the fin's other two edges are open.
    expect(edges.nonManifoldCount).toBe(2);
    expect(edges.boundaryCount).toBe(3);
    expect(edges.count).toBe(18 + 3);
    const diagonal: number[][] = [];
    for (let e = 0; e < edges.count; e++) {
      if (edges.a[e] === 0 && edges.b[e] === 3) diagonal.push([edges.faceA[e], edges.faceB[e]]);
    }
    expect(diagonal).toEqual([
      [0, 1],
      [12, NO_FACE],
    ]);
  });

  it('leaves out triangles with two corners welded together', () => {
    const box = boxSurface('box', 1);
    const withSliver = { ...box, indices: new Uint32Array([...box.indices, 0, 0, 1]) };
    const edges = buildEdges(withSliver, weldSurface(withSliver));
    expect(edges.degenerateFaces).toBe(1);
    expect(edges.count).toBe(18);
  });
});

describe('creaseEdges', () => {
  it('flags the 12 cube edges at 80 degrees, not the 6 face diagonals', () => {
    const box = boxSurface('box', 2);
    const weld = weldSurface(box);
    const edges = buildEdges(box, weld);
    const creases = creaseEdges(edges, box, 1, 80);
    let flagged = 0;
    for (let e = 0; e < edges.count; e++) {
      expect(creases[e], `edge ${e}`).toBe(isCubeEdge(box, edges, weld.representative, e) ? 1 : 0);
      flagged += creases[e];
    }
    expect(flagged).toBe(12);
    expect(creaseEdges(edges, box, 0, 89).reduce((n, c) => n + c, 0)).toBe(12);
    expect(creaseEdges(edges, box, 0, 91).reduce((n, c) => n + c, 0)).toBe(0);
  });

  it('never flags a boundary edge, and throws a RangeError for a missing frame', () => {
    const open = withoutFace(boxSurface('box', 1), 0);
    const edges = buildEdges(open, weldSurface(open));
    const creases = creaseEdges(edges, open, 0, 0);
    for (let e = 0; e < edges.count; e++) {
      if (edges.faceB[e] === NO_FACE) expect(creases[e]).toBe(0);
    }
    expect(() => creaseEdges(edges, open, 1, 30)).toThrow(RangeError);
  });
});
