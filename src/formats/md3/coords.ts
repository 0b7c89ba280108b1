/**
 * Quake 3 is Z up (X forward, Y left) with clockwise front faces; three.js is Y up with
 * counter-clockwise front faces. The basis change is a proper rotation, three = (q.y, q.z, q.x):
 * a model facing Quake +X faces three.js +Z (towards the default camera), its left hand on the
 * viewer's right. Being a rotation it keeps handedness, so only the winding needs reversing.
 */

/** Index of the Quake axis that feeds three.js axis i. */
const FROM_QUAKE = [1, 2, 0] as const;

/** Converts packed xyz triples from Quake to three.js axes. `out` may be `src`. */
export function positionsToYUp(
  src: Float32Array,
  out: Float32Array = new Float32Array(src.length),
): Float32Array {
  for (let i = 0; i < src.length; i += 3) {
    const x = src[i];
    const y = src[i + 1];
    const z = src[i + 2];
    out[i] = y;
    out[i + 1] = z;
    out[i + 2] = x;
  }
  return out;
}

/** Reverses each triangle's winding (a, b, c) -> (a, c, b): clockwise to counter-clockwise. */
export function indicesToCCW(
  src: Uint32Array,
  out: Uint32Array = new Uint32Array(src.length),
): Uint32Array {
  for (let i = 0; i + 2 < src.length; i += 3) {
    const b = src[i + 1];
    out[i] = src[i];
    out[i + 1] = src[i + 2];
    out[i + 2] = b;
  }
  return out;
}

/**
 * A tag of one frame as a column-major 4x4 matrix in three.js axes (`Matrix4.fromArray`),
 * mapping the child's local space into the parent's: [axis rows as basis columns | origin].
 */
export function tagMatrixYUp(
  origins: Float32Array,
  axes: Float32Array,
  index: number,
  out: Float32Array = new Float32Array(16),
): Float32Array {
  const o = index * 3;
  const a = index * 9;
  for (let col = 0; col < 3; col++) {
    for (let row = 0; row < 3; row++) {
      // Quake matrix R[r][c] = axis[c][r]; three's R' = P R P^T.
      out[col * 4 + row] = axes[a + FROM_QUAKE[col] * 3 + FROM_QUAKE[row]];
    }
    out[col * 4 + 3] = 0;
  }
  out[12] = origins[o + FROM_QUAKE[0]];
  out[13] = origins[o + FROM_QUAKE[1]];
  out[14] = origins[o + FROM_QUAKE[2]];
  out[15] = 1;
  return out;
}

/**
 * Texture coordinates as three.js wants them: Quake's t = 0 is the top of the image, three.js's
 * v = 0 the bottom, so v = 1 - t.
 */
export function stToUV(
  st: Float32Array,
  out: Float32Array = new Float32Array(st.length),
): Float32Array {
  for (let i = 0; i < st.length; i += 2) {
    out[i] = st[i];
    out[i + 1] = 1 - st[i + 1];
  }
  return out;
}
