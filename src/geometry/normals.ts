import { MD3_XYZ_SCALE } from '../formats/md3/constants.js';
import { fileRecords } from '../formats/md3/records.js';
import type { MD3Surface } from '../formats/md3/types.js';
import { type Weld, weldSurface } from './weld.js';

/**
 * The outward normal of every triangle of one frame, scaled by twice the triangle's area
 * (`out[3 * t .. 3 * t + 2]`), in file coordinates.
 *
 * The file winds front faces clockwise as seen from outside, so for a triangle (a, b, c) the
 * outward normal is (c - a) x (b - a), the reverse of the usual counter-clockwise cross product.
 *
 * @throws RangeError when `frame` is not a frame of the surface (a caller's mistake).
 */
export function faceNormals(
  surface: MD3Surface,
  frame: number,
  out: Float64Array = new Float64Array(surface.indices.length),
): Float64Array {
  checkFrame(surface, frame);
  // A parsed surface's records give one frame without decoding every frame's floats: int16
  // differences times 1/64 are exactly the floats' differences, so the result is the same.
  const records = fileRecords(surface);
  const { indices } = surface;
  const size = records === undefined ? 3 : 4;
  const scale = records === undefined ? 1 : MD3_XYZ_SCALE;
  const positions = records ?? surface.positions;
  const base = frame * surface.numVerts * size;
  for (let i = 0; i + 2 < indices.length; i += 3) {
    const a = base + indices[i] * size;
    const b = base + indices[i + 1] * size;
    const c = base + indices[i + 2] * size;
    const ax = positions[a];
    const ay = positions[a + 1];
    const az = positions[a + 2];
    const ux = (positions[c] - ax) * scale;
    const uy = (positions[c + 1] - ay) * scale;
    const uz = (positions[c + 2] - az) * scale;
    const vx = (positions[b] - ax) * scale;
    const vy = (positions[b + 1] - ay) * scale;
    const vz = (positions[b + 2] - az) * scale;
    out[i] = uy * vz - uz * vy;
    out[i + 1] = uz * vx - ux * vz;
    out[i + 2] = ux * vy - uy * vx;
  }
  return out;
}

/**
 * Smooth vertex normals for every frame, computed from the geometry: each triangle's outward
 * normal, weighted by its area (summed before normalising), is added to its three welded
 * vertices, and each original vertex gets its welded vertex's normalised sum. The result has the
 * layout of `surface.normals` (`3 * (frame * numVerts + vertex)`), file coordinates.
 *
 * Welding (by default {@link weldSurface}) is what keeps the normals continuous across UV seams;
 * pass `identityWeld(numVerts)` for per-split-vertex normals.
 *
 * A vertex whose sum is zero or not finite (used by no triangle, or only by triangles collapsed to
 * nothing in that frame: exporters hide parts by shrinking them to a point) keeps its stored
 * normal, renormalised; (0, 0, 1), file up, if that is zero too. The stored normal is the file's
 * own answer and the nearest thing to the author's intent.
 *
 * @example
 * ```ts
 * const weld = weldSurface(surface);
 * const normals = computeNormals(surface, weld); // same layout as surface.normals
 * ```
 */
export function computeNormals(
  surface: MD3Surface,
  weld: Weld = weldSurface(surface),
  out: Float32Array = new Float32Array(surface.numFrames * surface.numVerts * 3),
): Float32Array {
  const { indices, numVerts, numFrames } = surface;
  const { remap, count } = weld;
  const faces = new Float64Array(indices.length);
  const sums = new Float64Array(count * 3);
  const stored = surface.normals;
  // Triangle corners as offsets into `sums`, computed once for all frames.
  const corners = new Uint32Array(indices.length);
  for (let i = 0; i < indices.length; i++) corners[i] = remap[indices[i]] * 3;

  for (let f = 0; f < numFrames; f++) {
    faceNormals(surface, f, faces);
    sums.fill(0);
    for (let i = 0; i + 2 < indices.length; i += 3) {
      const nx = faces[i];
      const ny = faces[i + 1];
      const nz = faces[i + 2];
      let w = corners[i];
      sums[w] += nx;
      sums[w + 1] += ny;
      sums[w + 2] += nz;
      w = corners[i + 1];
      sums[w] += nx;
      sums[w + 1] += ny;
      sums[w + 2] += nz;
      w = corners[i + 2];
      sums[w] += nx;
      sums[w + 1] += ny;
      sums[w + 2] += nz;
    }
    const base = f * numVerts * 3;
    for (let v = 0; v < numVerts; v++) {
      const w = remap[v] * 3;
      const o = base + v * 3;
      let x = sums[w];
      let y = sums[w + 1];
      let z = sums[w + 2];
      let len2 = x * x + y * y + z * z;
      if (!(len2 > 0 && len2 < Number.POSITIVE_INFINITY)) {
        x = stored[o];
        y = stored[o + 1];
        z = stored[o + 2];
        len2 = x * x + y * y + z * z;
        if (!(len2 > 0 && len2 < Number.POSITIVE_INFINITY)) {
          x = 0;
          y = 0;
          z = 1;
          len2 = 1;
        }
      }
      const inv = 1 / Math.sqrt(len2);
      out[o] = x * inv;
      out[o + 1] = y * inv;
      out[o + 2] = z * inv;
    }
  }
  return out;
}

/** @internal Shared by the per-frame geometry functions. */
export function checkFrame(surface: MD3Surface, frame: number): void {
  if (!Number.isInteger(frame) || frame < 0 || frame >= surface.numFrames) {
    throw new RangeError(
      `geometry: frame ${frame} is not a frame of surface "${surface.name}" ` +
        `(it has ${surface.numFrames})`,
    );
  }
}
