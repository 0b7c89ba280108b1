import type { MD3Surface } from '../../src/formats/md3/types.js';

/**
 * Splits `vertices` of `surface` as an exporter does at a UV seam: each gets a copy (same
 * positions and normals in every frame, texture s moved by 0.5) appended after the originals,
 * and the triangles numbered in `faces` use the copies instead.
 */
export function splitSeam(surface: MD3Surface, vertices: number[], faces: number[]): MD3Surface {
  const { numVerts, numFrames } = surface;
  const n = numVerts + vertices.length;
  const positions = new Float32Array(numFrames * n * 3);
  const normals = new Float32Array(numFrames * n * 3);
  const packedNormals = new Uint16Array(numFrames * n);
  for (let f = 0; f < numFrames; f++) {
    const src = f * numVerts;
    const dst = f * n;
    positions.set(surface.positions.subarray(src * 3, (src + numVerts) * 3), dst * 3);
    normals.set(surface.normals.subarray(src * 3, (src + numVerts) * 3), dst * 3);
    packedNormals.set(surface.packedNormals.subarray(src, src + numVerts), dst);
    vertices.forEach((v, i) => {
      const to = dst + numVerts + i;
      positions.copyWithin(to * 3, (dst + v) * 3, (dst + v) * 3 + 3);
      normals.copyWithin(to * 3, (dst + v) * 3, (dst + v) * 3 + 3);
      packedNormals[to] = packedNormals[dst + v];
    });
  }
  const st = new Float32Array(n * 2);
  st.set(surface.st);
  vertices.forEach((v, i) => {
    st[(numVerts + i) * 2] = surface.st[v * 2] + 0.5;
    st[(numVerts + i) * 2 + 1] = surface.st[v * 2 + 1];
  });
  const indices = surface.indices.slice();
  for (const face of faces) {
    for (let k = 0; k < 3; k++) {
      const at = vertices.indexOf(indices[face * 3 + k]);
      if (at >= 0) indices[face * 3 + k] = numVerts + at;
    }
  }
  return { ...surface, numVerts: n, positions, normals, packedNormals, st, indices };
}

/** The triangles of {@link boxSurface} on its y = -1 side, and that side's corners. */
export const BOX_SIDE_FACES = [4, 5];
export const BOX_SIDE_CORNERS = [0, 1, 4, 5];
