/**
 * The cutting passes of `subdivide` for the usual update, in which no two thresholds are
 * equal and no shade is exactly on one: every cut is then a new vertex, the cut of edge `e` at
 * threshold `k` is vertex `edgeStart[e] + k`, and no piece repeats a vertex, so that there is
 * nothing to look up or check. Same output as general.ts, which does any update (and which
 * tests/geometry/subdivide/fast.test.ts compares it with).
 *
 * @module
 */

import type { SubdivisionBuffers, SubdivisionTopology } from './types.js';

/**
 * The cuts of cutEdges (general.ts) when no two thresholds are equal and no shade is on
 * one. Every edge whose endpoints are in buckets `lo < hi` has a new vertex at each threshold
 * `k = lo + 1 .. hi`, numbered in edge order and then by threshold as there, so that it is vertex
 * `edgeStart[e] + k`. The cut edges are listed (in `cutEdges`), then by span (`hi - lo`, in
 * `edgeCuts`, which this way has no other use), and cut span by span. Returns the output vertex
 * count.
 *
 * Measured on the OpenArena players at 8 buckets, whose cut edges have every span from 1 to 7 in
 * no order: cut in edge order, the loop over an edge's cuts ended at random; cut by span (so that
 * it runs as often many times in a row), the cutting took a third less time. Listing every edge
 * by span in one step cost as much as the two lists on the players, and a fifth of the update on
 * the 100k-triangle sphere, most of whose edges are not cut.
 */
export function cutEdgesClean(topology: SubdivisionTopology, out: SubdivisionBuffers): number {
  const { numVerts, numEdges, edgeFrom, edgeTo } = topology;
  const { positions, uvs, shades, scratch } = out;
  const { vertexBuckets: buckets, cutEdges: cutList, edgeCuts: lists } = scratch;
  const { edgeStart, spanEnds: ends } = scratch;
  const thresholds = scratch.thresholds;
  const stride = out.maxBuckets - 1;
  // The edges whose endpoints are in different buckets, in edge order, as cutEdges lists them
  // but four a step: in a loop, each array's checks (its type, where its data is) are made again
  // each step, and for so little work per edge they took half the time.
  let count = 0;
  let e = 0;
  for (; e + 4 <= numEdges; e += 4) {
    const k0 = buckets[edgeFrom[e]] ^ buckets[edgeTo[e]];
    const k1 = buckets[edgeFrom[e + 1]] ^ buckets[edgeTo[e + 1]];
    const k2 = buckets[edgeFrom[e + 2]] ^ buckets[edgeTo[e + 2]];
    const k3 = buckets[edgeFrom[e + 3]] ^ buckets[edgeTo[e + 3]];
    cutList[count] = e;
    count += +(k0 !== 0);
    cutList[count] = e + 1;
    count += +(k1 !== 0);
    cutList[count] = e + 2;
    count += +(k2 !== 0);
    cutList[count] = e + 3;
    count += +(k3 !== 0);
  }
  for (; e < numEdges; e++) {
    cutList[count] = e;
    count += +(buckets[edgeFrom[e]] !== buckets[edgeTo[e]]);
  }
  // Then, without a branch, each one's edgeStart (total is the next free vertex) and its place
  // in the list of its span, |d|: those of span g from (g - 1) * numEdges on, up to ends[g].
  for (let g = 1; g < ends.length; g++) ends[g] = (g - 1) * numEdges;
  let total = numVerts | 0;
  let q = 0;
  for (; q + 4 <= count; q += 4) {
    const e0 = cutList[q] | 0;
    const e1 = cutList[q + 1] | 0;
    const e2 = cutList[q + 2] | 0;
    const e3 = cutList[q + 3] | 0;
    const kFrom0 = buckets[edgeFrom[e0]];
    const kTo0 = buckets[edgeTo[e0]];
    const kFrom1 = buckets[edgeFrom[e1]];
    const kTo1 = buckets[edgeTo[e1]];
    const kFrom2 = buckets[edgeFrom[e2]];
    const kTo2 = buckets[edgeTo[e2]];
    const kFrom3 = buckets[edgeFrom[e3]];
    const kTo3 = buckets[edgeTo[e3]];
    let d = kFrom0 - kTo0;
    let sign = d >> 31;
    let span = (d ^ sign) - sign;
    let at = ends[span];
    edgeStart[e0] = total - (kFrom0 - (d & ~sign)) - 1;
    total += span;
    lists[at] = e0;
    ends[span] = at + 1;
    d = kFrom1 - kTo1;
    sign = d >> 31;
    span = (d ^ sign) - sign;
    at = ends[span];
    edgeStart[e1] = total - (kFrom1 - (d & ~sign)) - 1;
    total += span;
    lists[at] = e1;
    ends[span] = at + 1;
    d = kFrom2 - kTo2;
    sign = d >> 31;
    span = (d ^ sign) - sign;
    at = ends[span];
    edgeStart[e2] = total - (kFrom2 - (d & ~sign)) - 1;
    total += span;
    lists[at] = e2;
    ends[span] = at + 1;
    d = kFrom3 - kTo3;
    sign = d >> 31;
    span = (d ^ sign) - sign;
    at = ends[span];
    edgeStart[e3] = total - (kFrom3 - (d & ~sign)) - 1;
    total += span;
    lists[at] = e3;
    ends[span] = at + 1;
  }
  for (; q < count; q++) {
    const e = cutList[q] | 0;
    const kFrom = buckets[edgeFrom[e]];
    const d = kFrom - buckets[edgeTo[e]];
    const sign = d >> 31;
    const span = (d ^ sign) - sign;
    const at = ends[span];
    edgeStart[e] = total - (kFrom - (d & ~sign)) - 1;
    total += span;
    lists[at] = e;
    ends[span] = at + 1;
  }

  for (let g = 1; g <= stride; g++) {
    const first = (g - 1) * numEdges;
    const end = ends[g];
    for (let q = first; q < end; q++) {
      const e = lists[q] | 0;
      const from = edgeFrom[e] | 0;
      const to = edgeTo[e] | 0;
      const kFrom = buckets[from];
      const kTo = buckets[to];
      const lo = kTo ^ ((kTo ^ kFrom) & (0 - +(kFrom < kTo)));
      const sFrom = shades[from];
      const ds = shades[to] - sFrom;
      const pf = (from * 3) | 0;
      const pt = (to * 3) | 0;
      const xf = positions[pf];
      const yf = positions[(pf + 1) | 0];
      const zf = positions[(pf + 2) | 0];
      const xt = positions[pt];
      const yt = positions[(pt + 1) | 0];
      const zt = positions[(pt + 2) | 0];
      const uf = uvs[(from * 2) | 0];
      const vf = uvs[(from * 2 + 1) | 0];
      const ut = uvs[(to * 2) | 0];
      const vt = uvs[(to * 2 + 1) | 0];
      // The cut at threshold lo + 1, then the others: most edges have one or two, and written
      // out, the arrays' checks are made once for those. (`| 0`, and no branch for lo, kept the
      // numbers integers and made it quicker.)
      const v = (edgeStart[e] + lo + 1) | 0;
      let p = (v * 3) | 0;
      let w = (v * 2) | 0;
      let t = thresholds[lo];
      let l = (t - sFrom) / ds;
      let m = 1 - l;
      positions[p] = xf * m + xt * l;
      positions[(p + 1) | 0] = yf * m + yt * l;
      positions[(p + 2) | 0] = zf * m + zt * l;
      uvs[w] = uf * m + ut * l;
      uvs[(w + 1) | 0] = vf * m + vt * l;
      shades[v] = t;
      if (g === 1) continue;
      t = thresholds[(lo + 1) | 0];
      l = (t - sFrom) / ds;
      m = 1 - l;
      positions[(p + 3) | 0] = xf * m + xt * l;
      positions[(p + 4) | 0] = yf * m + yt * l;
      positions[(p + 5) | 0] = zf * m + zt * l;
      uvs[(w + 2) | 0] = uf * m + ut * l;
      uvs[(w + 3) | 0] = vf * m + vt * l;
      shades[(v + 1) | 0] = t;
      for (let j = 2; j < g; j++) {
        p = (p + 3) | 0;
        w = (w + 2) | 0;
        t = thresholds[(lo + j) | 0];
        l = (t - sFrom) / ds;
        m = 1 - l;
        positions[(p + 3) | 0] = xf * m + xt * l;
        positions[(p + 4) | 0] = yf * m + yt * l;
        positions[(p + 5) | 0] = zf * m + zt * l;
        uvs[(w + 2) | 0] = uf * m + ut * l;
        uvs[(w + 3) | 0] = vf * m + vt * l;
        shades[(v + j) | 0] = t;
      }
    }
  }
  scratch.cutCount = count;
  return total;
}

/**
 * The pieces of cutTriangles (general.ts), after {@link cutEdgesClean}: the same pieces in
 * the same order, with the cuts found by adding (on the two edges each side of the corner that is
 * neither lowest nor highest, below and above it), and no check for repeated vertices (there are
 * none). Measured 5% quicker per update than the same loop over the pieces as cutTriangles, with
 * the cuts looked up.
 */
export function cutTrianglesClean(topology: SubdivisionTopology, out: SubdivisionBuffers): void {
  const { numTriangles, indices, triEdges } = topology;
  const { sources, scratch } = out;
  const o = out.indices;
  const { vertexBuckets, edgeStart, cursors } = scratch;

  for (let t = 0, i = 0; t < numTriangles; t++, i += 3) {
    const i0 = indices[i] | 0;
    const i1 = indices[i + 1] | 0;
    const i2 = indices[i + 2] | 0;
    const b0 = vertexBuckets[i0];
    const b1 = vertexBuckets[i1];
    const b2 = vertexBuckets[i2];
    if (b0 === b1 && b1 === b2) {
      const c = cursors[b0] | 0;
      o[c] = i0;
      o[c + 1] = i1;
      o[c + 2] = i2;
      cursors[b0] = c + 3;
      if (sources !== null) sources[c / 3] = t;
      continue;
    }
    // A triangle with a repeated corner has no area: each of its pieces would repeat a vertex.
    if (i0 === i1 || i1 === i2 || i2 === i0) continue;

    const e0 = edgeStart[triEdges[i]];
    const e1 = edgeStart[triEdges[i + 1]];
    const e2 = edgeStart[triEdges[i + 2]];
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
    // As in cutTriangles: the top corner is c when the boundary rises through b to c, else b,
    // and the other corner x (in bucket kx) is in one piece. Up to kx, the cut at threshold j is
    // vertex ab + j on the side through b and ca + j on the side through c; above kx, l2 + j
    // and r2 + j, on the edge that leaves x and the one that goes on.
    const rising = kb <= kc;
    const x = rising ? b : c;
    const top = rising ? c : b;
    const kx = rising ? kb : kc;
    const hi = rising ? kc : kb;
    const l2 = rising ? bc : ab;
    const r2 = rising ? ca : bc;
    // The pieces below x's: a triangle at the bottom, then quads, fanned from their left cut.
    let al = a;
    let dl = a;
    if (ka < kx) {
      let at = cursors[ka] | 0;
      o[at] = a;
      o[at + 1] = ab + ka + 1;
      o[at + 2] = ca + ka + 1;
      cursors[ka] = at + 3;
      if (sources !== null) sources[at / 3] = t;
      for (let k = ka + 1; k < kx; k++) {
        at = cursors[k] | 0;
        const p = ab + k;
        const q = ca + k;
        o[at] = p;
        o[at + 1] = p + 1;
        o[at + 2] = q + 1;
        o[at + 3] = p;
        o[at + 4] = q + 1;
        o[at + 5] = q;
        cursors[k] = at + 6;
        if (sources !== null) sources[at / 3] = sources[at / 3 + 1] = t;
      }
      al = ab + kx;
      dl = ca + kx;
    }
    // x's piece, [al, x?, au, du, x?, dl] (al = dl = a at the bottom).
    let at = cursors[kx] | 0;
    if (kx < hi) {
      const start = at;
      const au = l2 + kx + 1;
      const du = r2 + kx + 1;
      if (rising) {
        o[at] = al;
        o[at + 1] = x;
        o[at + 2] = au;
        o[at + 3] = al;
        o[at + 4] = au;
        o[at + 5] = du;
        o[at + 7] = du;
      } else {
        o[at] = al;
        o[at + 1] = au;
        o[at + 2] = du;
        o[at + 3] = al;
        o[at + 4] = du;
        o[at + 5] = x;
        o[at + 7] = x;
      }
      // The third triangle, (al, du or x, dl), only above the bottom (written either way).
      o[at + 6] = al;
      o[at + 8] = dl;
      at += ka < kx ? 9 : 6;
      cursors[kx] = at;
      if (sources !== null) {
        for (let j = start; j < at; j += 3) sources[j / 3] = t;
      }
      // The quads above it, then the top triangle.
      for (let k = kx + 1; k < hi; k++) {
        at = cursors[k] | 0;
        const p = l2 + k;
        const q = r2 + k;
        o[at] = p;
        o[at + 1] = p + 1;
        o[at + 2] = q + 1;
        o[at + 3] = p;
        o[at + 4] = q + 1;
        o[at + 5] = q;
        cursors[k] = at + 6;
        if (sources !== null) sources[at / 3] = sources[at / 3 + 1] = t;
      }
      at = cursors[hi] | 0;
      o[at] = l2 + hi;
      o[at + 1] = top;
      o[at + 2] = r2 + hi;
      cursors[hi] = at + 3;
      if (sources !== null) sources[at / 3] = t;
    } else {
      // x shares the top bucket (so the boundary was rising, kb = kc).
      o[at] = al;
      o[at + 1] = x;
      o[at + 2] = top;
      o[at + 3] = al;
      o[at + 4] = top;
      o[at + 5] = dl;
      cursors[kx] = at + 6;
      if (sources !== null) sources[at / 3] = sources[at / 3 + 1] = t;
    }
  }
}
