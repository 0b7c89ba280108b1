import fc from 'fast-check';

/** A triangle mesh with a shade per vertex, as subdivide takes it. */
export interface ShadedMesh {
  numVerts: number;
  indices: Uint32Array;
  positions: Float32Array;
  uvs: Float32Array;
  shades: Float32Array;
  /** Welded ids, for meshes split at a seam. */
  key?: Uint32Array;
}

/** Dense values, exact in float32 (and, like real shading, rarely on a threshold). */
export const fine = fc
  .integer({ min: -130_000, max: 130_000 })
  .map((i) => Math.fround(i / 100_000));

export interface SoupOptions {
  /** Each vertex's shade. */
  shade: fc.Arbitrary<number>;
  /** Vertices: from 3 up to this. */
  maxVerts: number;
  /** Triangles: from 1 up to this. */
  maxTriangles: number;
  /** Whether a triangle may repeat a corner (one with no area). */
  repeatedCorners: boolean;
}

/**
 * Triangles over a few shared vertices, possibly non-manifold; positions on a 1/1000 grid in
 * [-10, 10], uvs the first two thirds of them.
 */
export function soup(options: SoupOptions): fc.Arbitrary<ShadedMesh> {
  const { shade, maxVerts, maxTriangles, repeatedCorners } = options;
  return fc.integer({ min: 3, max: maxVerts }).chain((numVerts) => {
    const corner = fc.nat(numVerts - 1);
    const triangle = fc
      .tuple(corner, corner, corner)
      .filter(([a, b, c]) => repeatedCorners || (a !== b && b !== c && c !== a));
    return fc
      .record({
        tris: fc.array(triangle, { minLength: 1, maxLength: maxTriangles }),
        positions: fc.array(
          fc.integer({ min: -10_000, max: 10_000 }).map((i) => i / 1000),
          { minLength: numVerts * 3, maxLength: numVerts * 3 },
        ),
        shades: fc.array(shade, { minLength: numVerts, maxLength: numVerts }),
      })
      .map(
        ({ tris, positions, shades }): ShadedMesh => ({
          numVerts,
          indices: new Uint32Array(tris.flat()),
          positions: new Float32Array(positions),
          uvs: new Float32Array(positions.slice(0, numVerts * 2)),
          shades: new Float32Array(shades),
        }),
      );
  });
}
