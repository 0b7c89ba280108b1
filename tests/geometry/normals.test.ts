import { describe, expect, it } from 'vitest';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { fileRecords } from '../../src/formats/md3/records.js';
import type { MD3Surface } from '../../src/formats/md3/types.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { computeNormals, faceNormals } from '../../src/geometry/normals.js';
import { identityWeld, weldSurface } from '../../src/geometry/weld.js';
import { boxSurface } from '../utils/md3-fixtures.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';
import { BOX_SIDE_CORNERS, BOX_SIDE_FACES, splitSeam } from './seams.js';

function vec(a: Float32Array | Float64Array, i: number): number[] {
  return [a[i * 3], a[i * 3 + 1], a[i * 3 + 2]];
}

function dot(p: number[], q: number[]): number {
  return p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
}

describe('faceNormals', () => {
  it('points out of the box for the file clockwise winding, scaled by twice the area', () => {
    const box = boxSurface('box', 1);
    const faces = faceNormals(box, 0);
    for (let t = 0; t < 12; t++) {
      const n = vec(faces, t);
      const corner = vec(box.positions, box.indices[t * 3]);
      // Every face of the box is outward when its normal points the way its corners do.
      expect(dot(n, corner)).toBeGreaterThan(0);
      // Box side 8: half a face is 32 units^2, the cross product twice that.
      expect(Math.hypot(n[0], n[1], n[2])).toBe(64);
    }
  });

  it('throws a RangeError for a frame the surface does not have', () => {
    const box = boxSurface('box', 2);
    expect(() => faceNormals(box, 2)).toThrow(RangeError);
    expect(() => faceNormals(box, -1)).toThrow(/frame -1 .*"box"/);
  });
});

describe('computeNormals', () => {
  it('gives unit normals pointing away from the centre, agreeing with the stored ones', () => {
    const box = boxSurface('box', 3);
    const normals = computeNormals(box);
    expect(normals.length).toBe(box.normals.length);
    for (let i = 0; i < 3 * 8; i++) {
      const n = vec(normals, i);
      expect(Math.hypot(n[0], n[1], n[2])).toBeCloseTo(1, 6);
      expect(dot(n, vec(box.positions, i))).toBeGreaterThan(0);
      // Stored normals are the corner diagonals. A corner on a side's diagonal gets both of its
      // triangles, others one, so the weighted sum leans off the diagonal (cos 0.94 at worst).
      expect(dot(n, vec(box.normals, i))).toBeGreaterThan(0.94);
    }
  });

  it('gives split vertices of a seam the same normal when welded, different ones when not', () => {
    const split = splitSeam(boxSurface('box', 1), BOX_SIDE_CORNERS, BOX_SIDE_FACES);
    const welded = computeNormals(split, weldSurface(split));
    const unwelded = computeNormals(split, identityWeld(split.numVerts));
    BOX_SIDE_CORNERS.forEach((v, i) => {
      expect(vec(welded, 8 + i)).toEqual(vec(welded, v));
      // Unwelded, the copy sees only the y = -1 side: its normal is (0, -1, 0).
      expect(vec(unwelded, 8 + i)).toEqual([0, -1, 0]);
    });
  });

  it('falls back to the stored normal where the faces give none', () => {
    // Collapse the box to a point in frame 1: every face has zero area there.
    const box: MD3Surface = boxSurface('box', 2);
    box.positions.fill(0, 24, 48);
    const normals = computeNormals(box);
    for (let v = 0; v < 8; v++) {
      const stored = vec(box.normals, 8 + v);
      const len = Math.hypot(stored[0], stored[1], stored[2]);
      const got = vec(normals, 8 + v);
      stored.forEach((c, k) => {
        expect(got[k]).toBeCloseTo(c / len, 6);
      });
    }
  });

  it('gives (0, 0, 1) where neither the faces nor the file give a normal', () => {
    const box = boxSurface('box', 1);
    box.positions.fill(0);
    box.normals.fill(0);
    expect(vec(computeNormals(box), 5)).toEqual([0, 0, 1]);
  });

  it('writes into `out` when given one', () => {
    const box = boxSurface('box', 1);
    const out = new Float32Array(24);
    expect(computeNormals(box, undefined, out)).toBe(out);
  });

  it("gives face normals from a parsed surface's records equal to those from its floats", () => {
    const archive = PK3Archive.open(readOpenArenaPk3());
    for (const s of parseMD3(archive.read('models/players/sergei/upper.md3')).surfaces) {
      const frames = [0, s.numFrames - 1];
      const fromRecords = frames.map((f) => faceNormals(s, f));
      expect(fileRecords(s)).toBeDefined();
      void s.positions;
      expect(frames.map((f) => faceNormals(s, f))).toEqual(fromRecords);
    }
  });
});
