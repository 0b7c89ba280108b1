/**
 * The usual update of `subdivide` (no two thresholds equal, no shade on one) in WebAssembly,
 * written in AssemblyScript and compiled by `npm run build:wasm`: the same cuts and pieces, in
 * the same order, bit for bit, as src/geometry/subdivide/fast.ts, which is the fallback where
 * WebAssembly is missing (and which tests/geometry/subdivide/wasm.test.ts compares it with).
 *
 * The caller (src/geometry/subdivide/wasm.ts) lays the memory out and writes, once, a block of
 * int32 parameters (see `Param`) that the exports read: sizes, and the byte offsets of the
 * arrays (int32 and float32 arrays of the topology and output, a byte per vertex for its bucket,
 * float64 thresholds padded with +Infinity to 8). Two calls an update of one surface
 * (findBuckets, then cut), or one for a batch of surfaces in one memory (cutAll), not one per
 * pass with its arguments: calls into a different instance per surface each went through V8's
 * generic wrapper, 0.3 us a call.
 *
 * Why it is built the way it is (measured on the OpenArena players at 8 buckets, 2-core VM):
 * the JavaScript passes ported as they are ran only 1.2 times quicker, as their time goes to
 * work per cut and per output triangle, not to checks or branches. What made the difference is
 * less work per item: the cuts listed one per entry without a branch, then made in one loop of
 * equal steps, two coordinates at a time in float64x2 lanes (0.70 ms before, 0.46 after). The
 * pieces are the JavaScript's branches: reading them from a table of every bucket combination
 * (no branch) took as long on one memory, and longer with a memory (and table) per surface.
 */

/** The parameter block: int32 slot numbers. */
enum Param {
  numVerts,
  numEdges,
  numTriangles,
  maxBuckets,
  bucketCapacity,
  edgeFrom,
  edgeTo,
  indices,
  triEdges,
  buckets,
  flat,
  edgeStart,
  thresholds,
  positions,
  uvs,
  shades,
  shadeSource,
  out,
  cursors,
  bucketCounts,
  bounds,
  result,
}

function param(block: usize, p: Param): i32 {
  return load<i32>(block + ((<usize>p) << 2));
}

/**
 * Writes the bucket of each vertex's shade (read from `shadeSource`) as findBuckets of
 * src/geometry/subdivide/subdivide.ts does, and returns the same: the first vertex whose shade
 * is not finite, else -2 if a shade equals a threshold, else -1.
 *
 * Four shades a step, compared in float32 with `bounds`, which the caller writes from the
 * thresholds t: first, per t, the least float32 not below it, which a float32 shade is at least
 * exactly when it is at least t; then t itself where it is a float32, else NaN, which a shade
 * equals exactly when it equals t. (A float64 binary search, a shade a step, took 4.9 ns a
 * vertex; this, 1.5.)
 */
export function findBuckets(block: usize): i32 {
  const count = param(block, Param.numVerts);
  const shades = <usize>param(block, Param.shadeSource);
  const buckets = <usize>param(block, Param.buckets);
  const bounds = <usize>param(block, Param.bounds);
  const zero = i32x4.splat(0);
  const t0 = v128.load32_splat(bounds);
  const t1 = v128.load32_splat(bounds, 4);
  const t2 = v128.load32_splat(bounds, 8);
  const t3 = v128.load32_splat(bounds, 12);
  const t4 = v128.load32_splat(bounds, 16);
  const t5 = v128.load32_splat(bounds, 20);
  const t6 = v128.load32_splat(bounds, 24);
  const q0 = v128.load32_splat(bounds, 32);
  const q1 = v128.load32_splat(bounds, 36);
  const q2 = v128.load32_splat(bounds, 40);
  const q3 = v128.load32_splat(bounds, 44);
  const q4 = v128.load32_splat(bounds, 48);
  const q5 = v128.load32_splat(bounds, 52);
  const q6 = v128.load32_splat(bounds, 56);
  let on = zero;
  let v = 0;
  for (; v + 4 <= count; v += 4) {
    const s = v128.load(shades + ((<usize>v) << 2));
    // s - s is 0 for finite s, NaN otherwise: the loop below finds which.
    if (!i32x4.all_true(f32x4.eq(f32x4.sub(s, s), zero))) break;
    let k = i32x4.sub(zero, f32x4.le(t0, s));
    k = i32x4.sub(k, f32x4.le(t1, s));
    k = i32x4.sub(k, f32x4.le(t2, s));
    k = i32x4.sub(k, f32x4.le(t3, s));
    k = i32x4.sub(k, f32x4.le(t4, s));
    k = i32x4.sub(k, f32x4.le(t5, s));
    k = i32x4.sub(k, f32x4.le(t6, s));
    const wide = i16x8.narrow_i32x4_u(k, k);
    v128.store32_lane(buckets + <usize>v, i8x16.narrow_i16x8_u(wide, wide), 0);
    on = v128.or(on, v128.or(f32x4.eq(q0, s), f32x4.eq(q1, s)));
    on = v128.or(on, v128.or(f32x4.eq(q2, s), f32x4.eq(q3, s)));
    on = v128.or(on, v128.or(f32x4.eq(q4, s), v128.or(f32x4.eq(q5, s), f32x4.eq(q6, s))));
  }
  let found = v128.any_true(on);
  for (; v < count; v++) {
    const s = load<f32>(shades + ((<usize>v) << 2));
    if (!(s - s === 0)) return v;
    let k: u32 = 0;
    for (let j = 0; j < 7; j++) {
      k += u32(load<f32>(bounds + ((<usize>j) << 2)) <= s);
      found = found || load<f32>(bounds + ((<usize>(8 + j)) << 2)) === s;
    }
    store<u8>(buckets + <usize>v, <u8>k);
  }
  return found ? -2 : -1;
}

/**
 * The rest of an update whose buckets {@link findBuckets} found clean: the shades copied from
 * `shadeSource` if it is not `shades`, every cut, every piece, and each bucket's index count in
 * `bucketCounts`. Returns the output vertex count.
 */
export function cut(block: usize): i32 {
  const numVerts = param(block, Param.numVerts);
  const shades = <usize>param(block, Param.shades);
  const source = <usize>param(block, Param.shadeSource);
  if (source !== shades) memory.copy(shades, source, (<usize>numVerts) << 2);
  const maxBuckets = param(block, Param.maxBuckets);
  const capacity = param(block, Param.bucketCapacity);
  const cursors = <usize>param(block, Param.cursors);
  for (let k = 0; k < maxBuckets; k++) store<i32>(cursors + ((<usize>k) << 2), k * capacity);
  const buckets = <usize>param(block, Param.buckets);
  const edgeStart = <usize>param(block, Param.edgeStart);
  const vertexCount = cutEdges(
    numVerts,
    param(block, Param.numEdges),
    <usize>param(block, Param.edgeFrom),
    <usize>param(block, Param.edgeTo),
    buckets,
    <usize>param(block, Param.flat),
    edgeStart,
    <usize>param(block, Param.thresholds),
    <usize>param(block, Param.positions),
    <usize>param(block, Param.uvs),
    shades,
  );
  cutTriangles(
    param(block, Param.numTriangles),
    <usize>param(block, Param.indices),
    <usize>param(block, Param.triEdges),
    buckets,
    edgeStart,
    cursors,
    <usize>param(block, Param.out),
  );
  const counts = <usize>param(block, Param.bucketCounts);
  for (let k = 0; k < maxBuckets; k++) {
    const at = (<usize>k) << 2;
    store<i32>(counts + at, load<i32>(cursors + at) - k * capacity);
  }
  return vertexCount;
}

/**
 * Every surface of a batch in one call: `list` holds the offsets of `count` parameter blocks
 * (one per surface, laid out in one memory by src/geometry/subdivide/wasm.ts). First the buckets
 * of every surface, so that a shade that is not finite stops the update before any output
 * changes (each surface's read in place, from its output's `shades`): then it returns that surface's number, with the vertex in its block's `result`. Else
 * each surface with a shade on a threshold is left for the caller (`result` -2), every other one
 * is cut (`result` its output vertex count), and it returns -1. One call per update instead of
 * two per surface: each call from JavaScript cost about 0.4 us, 0.09 ms over the 108 surfaces of
 * the OpenArena players.
 */
export function cutAll(list: usize, count: i32): i32 {
  for (let i = 0; i < count; i++) {
    const block = <usize>load<i32>(list + ((<usize>i) << 2));
    // The shades in place: the caller writes each surface's into its output.
    store<i32>(block + ((<usize>Param.shadeSource) << 2), param(block, Param.shades));
    const found = findBuckets(block);
    store<i32>(block + ((<usize>Param.result) << 2), found);
    if (found >= 0) return i;
  }
  for (let i = 0; i < count; i++) {
    const block = <usize>load<i32>(list + ((<usize>i) << 2));
    const at = block + ((<usize>Param.result) << 2);
    if (load<i32>(at) === -1) store<i32>(at, cut(block));
  }
  return -1;
}

/** The cut `k` of the lowest threshold an edge crosses is its entry `(edge << 3) | k`. */
const EDGE_SHIFT = 3;

/**
 * Makes every cut of the update and returns the output vertex count. Each edge whose ends are
 * in buckets `lo < hi` has a new vertex at each threshold `k = lo + 1 .. hi`, numbered in edge
 * order and then by threshold from `numVerts` on, so that it is vertex `edgeStart[e] + k`.
 *
 * First, per edge, without a branch: its `edgeStart`, and eight entries written from the next
 * free place in `flat`, which moves on by its span (`hi - lo`), so that the entries of an edge
 * that has fewer cuts (none, most often) are overwritten by the next edge's. `flat` must have
 * room for every cut and 8 more. Then each cut `c` in turn is vertex `numVerts + c`.
 */
function cutEdges(
  numVerts: i32,
  numEdges: i32,
  edgeFrom: usize,
  edgeTo: usize,
  buckets: usize,
  flat: usize,
  edgeStart: usize,
  thresholds: usize,
  positions: usize,
  uvs: usize,
  shades: usize,
): i32 {
  const low = i32x4(0, 1, 2, 3);
  const high = i32x4(4, 5, 6, 7);
  let total = 0;
  for (let e = 0; e < numEdges; e++) {
    const from = load<u32>(edgeFrom + ((<usize>e) << 2));
    const to = load<u32>(edgeTo + ((<usize>e) << 2));
    const kFrom = <i32>load<u8>(buckets + <usize>from);
    const d = kFrom - <i32>load<u8>(buckets + <usize>to);
    const sign = d >> 31;
    const lo = kFrom - (d & ~sign);
    store<i32>(edgeStart + ((<usize>e) << 2), numVerts + total - lo - 1);
    const first = i32x4.splat((e << EDGE_SHIFT) | (lo + 1));
    const at = flat + ((<usize>total) << 2);
    v128.store(at, i32x4.add(first, low));
    v128.store(at, i32x4.add(first, high), 16);
    total += (d ^ sign) - sign;
  }

  for (let c = 0; c < total; c++) {
    const entry = load<u32>(flat + ((<usize>c) << 2));
    const e = (<usize>(entry >> EDGE_SHIFT)) << 2;
    const from = <usize>load<u32>(edgeFrom + e);
    const to = <usize>load<u32>(edgeTo + e);
    const sFrom = <f64>load<f32>(shades + (from << 2));
    const t = load<f64>(thresholds + ((<usize>((entry & 7) - 1)) << 3));
    const l = (t - sFrom) / (<f64>load<f32>(shades + (to << 2)) - sFrom);
    const m = 1 - l;
    const ml = f64x2.splat(m);
    const ll = f64x2.splat(l);
    const v = <usize>(numVerts + c);
    // x and y, then z; u and v: as the JavaScript computes them, in float64, rounded once.
    const pFrom = positions + from * 12;
    const pTo = positions + to * 12;
    const xyFrom = f64x2.promote_low_f32x4(v128.load64_zero(pFrom));
    const xyTo = f64x2.promote_low_f32x4(v128.load64_zero(pTo));
    const p = positions + v * 12;
    v128.store64_lane(
      p,
      f32x4.demote_f64x2_zero(f64x2.add(f64x2.mul(xyFrom, ml), f64x2.mul(xyTo, ll))),
      0,
    );
    store<f32>(p, <f32>(<f64>load<f32>(pFrom, 8) * m + <f64>load<f32>(pTo, 8) * l), 8);
    const uvFrom = f64x2.promote_low_f32x4(v128.load64_zero(uvs + from * 8));
    const uvTo = f64x2.promote_low_f32x4(v128.load64_zero(uvs + to * 8));
    v128.store64_lane(
      uvs + v * 8,
      f32x4.demote_f64x2_zero(f64x2.add(f64x2.mul(uvFrom, ml), f64x2.mul(uvTo, ll))),
      0,
    );
    store<f32>(shades + (v << 2), <f32>t);
  }
  return numVerts + total;
}

/** Writes triangle (p, q, r) at index slot `at` of `out`. */
function emit(out: usize, at: u32, p: u32, q: u32, r: u32): void {
  const o = out + ((<usize>at) << 2);
  store<u32>(o, p);
  store<u32>(o, q, 4);
  store<u32>(o, r, 8);
}

/** Index slot `at` of bucket `k`'s region, and then `at + n`. */
function advance(cursors: usize, k: u32, n: u32): u32 {
  const cursor = cursors + ((<usize>k) << 2);
  const at = load<u32>(cursor);
  store<u32>(cursor, at + n);
  return at;
}

/**
 * Sorts each triangle, or its pieces, into the bucket regions of `out`, after {@link cutEdges}:
 * cutTrianglesClean of src/geometry/subdivide/fast.ts, step for step (see there), with
 * `cursors` each bucket's next index slot.
 */
function cutTriangles(
  numTriangles: i32,
  indices: usize,
  triEdges: usize,
  buckets: usize,
  edgeStart: usize,
  cursors: usize,
  out: usize,
): void {
  const end = indices + <usize>numTriangles * 12;
  for (let i = indices, j = triEdges; i < end; i += 12, j += 12) {
    const i0 = load<u32>(i);
    const i1 = load<u32>(i, 4);
    const i2 = load<u32>(i, 8);
    const b0 = <u32>load<u8>(buckets + <usize>i0);
    const b1 = <u32>load<u8>(buckets + <usize>i1);
    const b2 = <u32>load<u8>(buckets + <usize>i2);
    if (b0 === b1 && b1 === b2) {
      emit(out, advance(cursors, b0, 3), i0, i1, i2);
      continue;
    }
    if (i0 === i1 || i1 === i2 || i2 === i0) continue;
    const e0 = load<u32>(edgeStart + ((<usize>load<u32>(j)) << 2));
    const e1 = load<u32>(edgeStart + ((<usize>load<u32>(j, 4)) << 2));
    const e2 = load<u32>(edgeStart + ((<usize>load<u32>(j, 8)) << 2));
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
    const rising = kb <= kc;
    const x = rising ? b : c;
    const top = rising ? c : b;
    const kx = rising ? kb : kc;
    const hi = rising ? kc : kb;
    const l2 = rising ? bc : ab;
    const r2 = rising ? ca : bc;
    let al = a;
    let dl = a;
    if (ka < kx) {
      emit(out, advance(cursors, ka, 3), a, ab + ka + 1, ca + ka + 1);
      for (let k = ka + 1; k < kx; k++) {
        const at = advance(cursors, k, 6);
        emit(out, at, ab + k, ab + k + 1, ca + k + 1);
        emit(out, at + 3, ab + k, ca + k + 1, ca + k);
      }
      al = ab + kx;
      dl = ca + kx;
    }
    if (kx < hi) {
      const au = l2 + kx + 1;
      const du = r2 + kx + 1;
      const at = advance(cursors, kx, ka < kx ? 9 : 6);
      if (rising) {
        emit(out, at, al, x, au);
        emit(out, at + 3, al, au, du);
        emit(out, at + 6, al, du, dl);
      } else {
        emit(out, at, al, au, du);
        emit(out, at + 3, al, du, x);
        emit(out, at + 6, al, x, dl);
      }
      for (let k = kx + 1; k < hi; k++) {
        const at = advance(cursors, k, 6);
        emit(out, at, l2 + k, l2 + k + 1, r2 + k + 1);
        emit(out, at + 3, l2 + k, r2 + k + 1, r2 + k);
      }
      emit(out, advance(cursors, hi, 3), l2 + hi, top, r2 + hi);
    } else {
      const at = advance(cursors, kx, 6);
      emit(out, at, al, x, top);
      emit(out, at + 3, al, top, dl);
    }
  }
}
