import { describe, expect, it } from 'vitest';
import { diagnoseLODs, diagnoseMD3 } from '../../../src/formats/md3/diagnostics.js';
import type { MD3Model } from '../../../src/formats/md3/types.js';
import { boxSurface, makeModel } from '../../utils/md3-fixtures.js';

const codes = (m: MD3Model) => diagnoseMD3(m).map((d) => d.code);

function bigSurface(numVerts: number, numTriangles: number) {
  const s = boxSurface('big', 1);
  s.numVerts = numVerts;
  s.positions = new Float32Array(numVerts * 3).map((_, i) => i % 97);
  s.normals = new Float32Array(numVerts * 3);
  s.packedNormals = new Uint16Array(numVerts);
  s.st = new Float32Array(numVerts * 2);
  s.indices = new Uint32Array(numTriangles * 3).map((_, i) => (i * 7) % numVerts);
  return s;
}

describe('diagnoseMD3', () => {
  it('finds nothing on a clean model', () => {
    expect(diagnoseMD3(makeModel(2))).toEqual([]);
  });

  it('reports the engine limits of 1000 vertices and 2000 triangles per surface', () => {
    const m = makeModel(1);
    m.surfaces = [bigSurface(999, 1999)];
    expect(codes(m)).not.toContain('ENGINE_VERTEX_LIMIT');
    m.surfaces = [bigSurface(1000, 2000)];
    const d = diagnoseMD3(m);
    expect(d.map((x) => x.code)).toEqual(
      expect.arrayContaining(['ENGINE_VERTEX_LIMIT', 'ENGINE_TRIANGLE_LIMIT']),
    );
    expect(d.find((x) => x.code === 'ENGINE_VERTEX_LIMIT')?.message).toMatch(
      /surface 0 "big": 1000 vertices/,
    );
    m.surfaces = [bigSurface(4097, 8193)];
    expect(codes(m).filter((c) => c === 'FORMAT_LIMIT')).toHaveLength(2);
  });

  it('reports zero surfaces, empty surfaces and surfaces without shaders', () => {
    const m = makeModel(1);
    m.surfaces = [];
    expect(codes(m)).toEqual(['NO_SURFACES']);
    const n = makeModel(1);
    n.surfaces[0].indices = new Uint32Array(0);
    n.surfaces[1].shaders = [];
    expect(codes(n)).toEqual(['EMPTY_SURFACE', 'NO_SHADERS']);
  });

  it('reports non-unit and non-finite tag axes once per tag', () => {
    const m = makeModel(3);
    m.tags.axes[9 * 3 + 4] = 2; // frame 1, tag 1, second row
    m.tags.origins[0] = Number.NaN; // frame 0, tag 0
    const d = diagnoseMD3(m);
    expect(d.map((x) => x.code)).toEqual(['NON_FINITE', 'TAG_AXIS_NOT_UNIT']);
    expect(d[1].message).toMatch(/tag 1 "tag_b".*frame 1/);
  });

  it('reports degenerate triangles, non-finite values and duplicate names', () => {
    const m = makeModel(1);
    m.surfaces[0].indices[3] = m.surfaces[0].indices[4];
    m.surfaces[1].name = 'BOX_A';
    m.surfaces[1].st[3] = Number.POSITIVE_INFINITY;
    m.frames[0].radius = Number.NaN;
    const d = diagnoseMD3(m);
    expect(d.map((x) => x.code)).toEqual([
      'DEGENERATE_TRIANGLES',
      'DUPLICATE_SURFACE_NAME',
      'NON_FINITE',
      'NON_FINITE',
    ]);
    expect(d[0].message).toMatch(/1 degenerate triangle\(s\) in frame 0 \(first: triangle 1\)/);
    // Zero area with distinct indexes counts too.
    const z = makeModel(1);
    z.surfaces[0].positions.fill(0);
    expect(diagnoseMD3(z)[0].message).toMatch(/12 degenerate/);
  });
});

describe('diagnoseLODs', () => {
  it('reports frame-count, surface and tag mismatches', () => {
    const base = makeModel(3);
    expect(diagnoseLODs(base, [makeModel(3), makeModel(3)])).toEqual([]);
    const lod = makeModel(2);
    lod.surfaces.pop();
    lod.tags.names[1] = 'tag_c';
    expect(diagnoseLODs(base, [lod]).map((d) => d.code)).toEqual([
      'LOD_FRAME_COUNT',
      'LOD_SURFACES',
      'LOD_TAGS',
    ]);
    expect(
      diagnoseLODs(base, [makeModel(3), makeModel(3), makeModel(3)]).map((d) => d.code),
    ).toEqual(['TOO_MANY_LODS']);
  });
});
