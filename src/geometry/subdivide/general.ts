/**
 * The general cutting passes of `subdivide`, after it has checked its arguments, found each
 * vertex's bucket and copied the input vertices into `out`: for an update in which two
 * thresholds are equal or a shade is exactly on one, so that a cut may be a corner or another
 * cut. Other updates take the quicker way of fast.ts, with the same output.
 *
 * @module
 */

import type { SubdivisionBuffers, SubdivisionTopology } from './types.js';

/**
 * Makes every cut of an update with a repeated threshold or a shade on one: lists the edges whose
 * endpoints are in different buckets, then cuts each at every threshold between them, in edge
 * order, numbering the new vertices from `numVerts` on. Returns the output vertex count.
 *
 * Listing all edges first, without a branch, measured 8-13% faster on the OpenArena players than
 * cutting each edge when its first triangle needs it (with a per-edge stamp), whose checks went
 * either way at random: nothing needs clearing between updates either way.
 */
export function cutEdges(topology: SubdivisionTopology, out: SubdivisionBuffers): number {
  const { numVerts, numEdges, edgeFrom, edgeTo } = topology;
  const { positions, uvs, shades, scratch } = out;
  const { vertexBuckets, cutEdges: list, edgeCuts, thresholds } = scratch;
  const stride = out.maxBuckets - 1;
  let count = 0;
  for (let e = 0; e < numEdges; e++) {
    list[count] = e;
    count += +(vertexBuckets[edgeFrom[e]] !== vertexBuckets[edgeTo[e]]);
  }

  let vertexCount = numVerts;
  for (let q = 0; q < count; q++) {
    const e = list[q];
    const from = edgeFrom[e];
    const to = edgeTo[e];
    const kFrom = vertexBuckets[from];
    const kTo = vertexBuckets[to];
    const sFrom = shades[from];
    const sTo = shades[to];
    const ds = sTo - sFrom;
    const up = kFrom < kTo ? to : from;
    const sUp = kFrom < kTo ? sTo : sFrom;
    const pf = from * 3;
    const pt = to * 3;
    const xf = positions[pf];
    const yf = positions[pf + 1];
    const zf = positions[pf + 2];
    const xt = positions[pt];
    const yt = positions[pt + 1];
    const zt = positions[pt + 2];
    const uf = uvs[from * 2];
    const vf = uvs[from * 2 + 1];
    const ut = uvs[to * 2];
    const vt = uvs[to * 2 + 1];
    const base = e * stride - 1;
    let previous = up;
    let tPrevious = Number.NaN;
    for (let k = Math.min(kFrom, kTo) + 1, hi = Math.max(kFrom, kTo); k <= hi; k++) {
      const t = thresholds[k - 1];
      let v = previous;
      if (t === sUp) {
        v = up;
      } else if (t !== tPrevious) {
        v = vertexCount++;
        const l = (t - sFrom) / ds;
        const m = 1 - l;
        positions[v * 3] = xf * m + xt * l;
        positions[v * 3 + 1] = yf * m + yt * l;
        positions[v * 3 + 2] = zf * m + zt * l;
        uvs[v * 2] = uf * m + ut * l;
        uvs[v * 2 + 1] = vf * m + vt * l;
        shades[v] = t;
      }
      edgeCuts[base + k] = v;
      previous = v;
      tPrevious = t;
    }
  }
  scratch.cutCount = count;
  return vertexCount;
}

/** Sorts each triangle, or its pieces, into the bucket regions of `out`, after {@link cutEdges}. */
export function cutTriangles(topology: SubdivisionTopology, out: SubdivisionBuffers): void {
  const { numTriangles, indices, triEdges } = topology;
  const { sources, scratch } = out;
  const outIndices = out.indices;
  const { vertexBuckets, edgeCuts, cursors } = scratch;
  const stride = out.maxBuckets - 1;

  for (let t = 0, i = 0; t < numTriangles; t++, i += 3) {
    const i0 = indices[i];
    const i1 = indices[i + 1];
    const i2 = indices[i + 2];
    const b0 = vertexBuckets[i0];
    const b1 = vertexBuckets[i1];
    const b2 = vertexBuckets[i2];
    if (b0 === b1 && b1 === b2) {
      const c = cursors[b0];
      outIndices[c] = i0;
      outIndices[c + 1] = i1;
      outIndices[c + 2] = i2;
      cursors[b0] = c + 3;
      if (sources !== null) sources[c / 3] = t;
      continue;
    }

    const e0 = triEdges[i];
    const e1 = triEdges[i + 1];
    const e2 = triEdges[i + 2];
    // Rotated (keeping the winding) so that corner a is in the lowest bucket.
    let a = i0;
    let b = i1;
    let c = i2;
    let ka = b0;
    let kb = b1;
    let kc = b2;
    let ab = e0;
    let bc = e1;
    let ca = e2;
    if (b1 < b0 && b1 <= b2) {
      a = i1;
      b = i2;
      c = i0;
      ka = b1;
      kb = b2;
      kc = b0;
      ab = e1;
      bc = e2;
      ca = e0;
    } else if (b2 < b0 && b2 < b1) {
      a = i2;
      b = i0;
      c = i1;
      ka = b2;
      kb = b0;
      kc = b1;
      ab = e2;
      bc = e0;
      ca = e1;
    }
    // The boundary rises from a to the top corner and falls back: through b then c when
    // kb <= kc, else through b, then down through c. The other corner, x, is in one piece.
    // Edge ab's cut at threshold j is edgeCuts[ab + j] from here on, and so on.
    ab = ab * stride - 1;
    bc = bc * stride - 1;
    ca = ca * stride - 1;
    const rising = kb <= kc;
    const top = rising ? c : b;
    const x = rising ? b : c;
    const kx = rising ? kb : kc;
    const hi = rising ? kc : kb;
    // Piece k is the convex polygon [al, x?, au, du, x?, dl], fanned from al: al/au its lower and
    // upper cuts on the rising side, du/dl on the falling side (a alone at the bottom, the top
    // corner alone at the top), x on its side if x is in bucket k.
    let al = a;
    let dl = a;
    for (let k = ka; k <= hi; k++) {
      const start = cursors[k];
      let at = start;
      if (k < hi) {
        // The cut at threshold k + 1 is on edge ab up to bucket kb, then on bc; falling side
        // likewise on ca up to kc, then on bc.
        const au = edgeCuts[(k < kb ? ab : bc) + k + 1];
        const du = edgeCuts[(k < kc ? ca : bc) + k + 1];
        if (k === kx) {
          if (rising) {
            at = emit(outIndices, at, al, x, au);
            at = emit(outIndices, at, al, au, du);
          } else {
            at = emit(outIndices, at, al, au, du);
            at = emit(outIndices, at, al, du, x);
          }
          if (k !== ka) at = emit(outIndices, at, al, rising ? du : x, dl);
        } else {
          at = emit(outIndices, at, al, au, du);
          if (k !== ka) at = emit(outIndices, at, al, du, dl);
        }
        al = au;
        dl = du;
      } else if (k === kx) {
        // x shares the top bucket (so the boundary was rising, kb = kc).
        at = emit(outIndices, at, al, x, top);
        at = emit(outIndices, at, al, top, dl);
      } else {
        at = emit(outIndices, at, al, top, dl);
      }
      cursors[k] = at;
      if (sources !== null) {
        for (let j = start; j < at; j += 3) sources[j / 3] = t;
      }
    }
  }
}

/**
 * Writes triangle (p, q, r) at `at`; returns the next slot. Skips it if two of its corners are
 * one vertex: a cut that is a corner (a threshold equal to its shade) or another cut (equal
 * thresholds) repeats a vertex of its piece, and the fan of the piece without the repeat is the
 * fan with the triangles that have it left out.
 */
function emit(indices: Uint32Array, at: number, p: number, q: number, r: number): number {
  indices[at] = p;
  indices[at + 1] = q;
  indices[at + 2] = r;
  return p === q || q === r || r === p ? at : at + 3;
}
