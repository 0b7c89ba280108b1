import type { MD3Surface } from '../formats/md3/types.js';
import { faceNormals } from './normals.js';
import type { Weld } from './weld.js';

/** `faceB` of an edge that has a triangle on one side only. */
export const NO_FACE = -1;

/**
 * The edges of a surface between welded vertices, one entry per pair of adjacent triangles
 * (see {@link buildEdges} for non-manifold edges). Entry `e` joins welded vertices `a[e]` and
 * `b[e]` (`a[e] < b[e]`); `faceA[e]` and `faceB[e]` are triangle numbers (index `3 * face` in
 * `surface.indices`), `faceB[e] === NO_FACE` for a boundary edge.
 */
export interface EdgeList {
  a: Uint32Array;
  b: Uint32Array;
  faceA: Int32Array;
  faceB: Int32Array;
  /** Number of entries. */
  count: number;
  /** Entries with `faceB === NO_FACE`. */
  boundaryCount: number;
  /** Entries that share their endpoints with another entry: the edge has three or more faces. */
  nonManifoldCount: number;
  /** Triangles left out: two of their corners are one welded vertex, so they have no area. */
  degenerateFaces: number;
}

/**
 * Builds the edge list of `surface` over the welded vertices of `weld`, for outlines: an edge is
 * a silhouette when one face is front-facing and the other is not, a crease by its dihedral
 * angle ({@link creaseEdges}), and a boundary edge has one face.
 *
 * An edge with three or more triangles (non-manifold: fins, or two shells touching) is split
 * into pairs, each pairing a triangle that runs the edge one way with one that runs it the other
 * way where it can (as the two sides of a consistently wound surface do), then in file order; an
 * odd one out becomes a boundary entry. Each pair still behaves as a surface for the silhouette
 * test, and such entries are counted in `nonManifoldCount`.
 *
 * O(triangles): half-edges are bucketed by their lower endpoint, and buckets are tiny.
 *
 * @example
 * ```ts
 * const edges = buildEdges(surface, weldSurface(surface));
 * const creases = creaseEdges(edges, surface, 0, 60);
 * ```
 */
export function buildEdges(surface: MD3Surface, weld: Weld): EdgeList {
  const { indices } = surface;
  const { remap, count: numWelded } = weld;
  const numFaces = Math.floor(indices.length / 3);

  // Half-edges: three per non-degenerate face.
  const heLow = new Uint32Array(numFaces * 3);
  const heHigh = new Uint32Array(numFaces * 3);
  const heFace = new Int32Array(numFaces * 3);
  const heForward = new Uint8Array(numFaces * 3);
  let halfEdges = 0;
  let degenerateFaces = 0;
  for (let f = 0; f < numFaces; f++) {
    const p = remap[indices[f * 3]];
    const q = remap[indices[f * 3 + 1]];
    const r = remap[indices[f * 3 + 2]];
    if (p === q || q === r || r === p) {
      degenerateFaces++;
      continue;
    }
    halfEdges = addHalfEdge(heLow, heHigh, heFace, heForward, halfEdges, p, q, f);
    halfEdges = addHalfEdge(heLow, heHigh, heFace, heForward, halfEdges, q, r, f);
    halfEdges = addHalfEdge(heLow, heHigh, heFace, heForward, halfEdges, r, p, f);
  }

  // Counting sort by lower endpoint, then a stable insertion sort by higher endpoint per bucket.
  const start = new Uint32Array(numWelded + 1);
  for (let h = 0; h < halfEdges; h++) start[heLow[h] + 1]++;
  for (let v = 0; v < numWelded; v++) start[v + 1] += start[v];
  const cursor = start.slice(0, numWelded);
  const order = new Uint32Array(halfEdges);
  for (let h = 0; h < halfEdges; h++) order[cursor[heLow[h]]++] = h;
  for (let v = 0; v < numWelded; v++) {
    for (let i = start[v] + 1; i < start[v + 1]; i++) {
      const h = order[i];
      const key = heHigh[h];
      let j = i;
      while (j > start[v] && heHigh[order[j - 1]] > key) {
        order[j] = order[j - 1];
        j--;
      }
      order[j] = h;
    }
  }

  const a = new Uint32Array(halfEdges);
  const b = new Uint32Array(halfEdges);
  const faceA = new Int32Array(halfEdges);
  const faceB = new Int32Array(halfEdges);
  const used = new Uint8Array(halfEdges);
  let count = 0;
  let boundaryCount = 0;
  let nonManifoldCount = 0;
  let i = 0;
  while (i < halfEdges) {
    const first = order[i];
    let end = i + 1;
    while (
      end < halfEdges &&
      heLow[order[end]] === heLow[first] &&
      heHigh[order[end]] === heHigh[first]
    ) {
      end++;
    }
    const nonManifold = end - i > 2;
    for (let x = i; x < end; x++) {
      const hx = order[x];
      if (used[x]) continue;
      used[x] = 1;
      let partner = -1;
      for (let y = x + 1; y < end && partner < 0; y++) {
        if (!used[y] && heForward[order[y]] !== heForward[hx]) partner = y;
      }
      for (let y = x + 1; y < end && partner < 0; y++) {
        if (!used[y]) partner = y;
      }
      a[count] = heLow[hx];
      b[count] = heHigh[hx];
      faceA[count] = heFace[hx];
      if (partner < 0) {
        faceB[count] = NO_FACE;
        boundaryCount++;
      } else {
        used[partner] = 1;
        faceB[count] = heFace[order[partner]];
      }
      if (nonManifold) nonManifoldCount++;
      count++;
    }
    i = end;
  }

  return {
    a: a.slice(0, count),
    b: b.slice(0, count),
    faceA: faceA.slice(0, count),
    faceB: faceB.slice(0, count),
    count,
    boundaryCount,
    nonManifoldCount,
    degenerateFaces,
  };
}

function addHalfEdge(
  low: Uint32Array,
  high: Uint32Array,
  face: Int32Array,
  forward: Uint8Array,
  n: number,
  p: number,
  q: number,
  f: number,
): number {
  low[n] = Math.min(p, q);
  high[n] = Math.max(p, q);
  face[n] = f;
  forward[n] = p < q ? 1 : 0;
  return n + 1;
}

/**
 * Flags (1) the edges whose two faces meet at more than `angleDegrees` in `frame`: the angle
 * between the faces' normals, so 0 for a flat pair and 90 along a cube's edges. Boundary edges,
 * and edges with a zero-area face, are never creases (the angle is undefined there; boundaries
 * are outlined on their own).
 *
 * @throws RangeError when `frame` is not a frame of the surface.
 */
export function creaseEdges(
  edges: EdgeList,
  surface: MD3Surface,
  frame: number,
  angleDegrees: number,
  out: Uint8Array = new Uint8Array(edges.count),
): Uint8Array {
  const normals = faceNormals(surface, frame);
  const cosLimit = Math.cos((angleDegrees * Math.PI) / 180);
  const { faceA, faceB } = edges;
  for (let e = 0; e < edges.count; e++) {
    const g = faceB[e];
    if (g === NO_FACE) {
      out[e] = 0;
      continue;
    }
    const p = faceA[e] * 3;
    const q = g * 3;
    const px = normals[p];
    const py = normals[p + 1];
    const pz = normals[p + 2];
    const qx = normals[q];
    const qy = normals[q + 1];
    const qz = normals[q + 2];
    const lengths = Math.sqrt((px * px + py * py + pz * pz) * (qx * qx + qy * qy + qz * qz));
    // cos(angle) < cos(limit), without dividing by a length that may be zero.
    out[e] = lengths > 0 && px * qx + py * qy + pz * qz < cosLimit * lengths ? 1 : 0;
  }
  return out;
}
