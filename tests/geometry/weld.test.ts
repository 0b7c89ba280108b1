import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { fileRecords } from '../../src/formats/md3/records.js';
import type { MD3Surface } from '../../src/formats/md3/types.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { identityWeld, weldSurface } from '../../src/geometry/weld.js';
import { FUZZ_SEED } from '../utils/fuzz.js';
import { boxSurface, makeModel } from '../utils/md3-fixtures.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';
import { BOX_SIDE_CORNERS, BOX_SIDE_FACES, splitSeam } from './seams.js';

/** The definition, by brute force: same position in every frame. */
function bruteForce(surface: MD3Surface): number[] {
  const { numVerts, numFrames, positions } = surface;
  const ids: number[] = [];
  const reps: number[] = [];
  for (let v = 0; v < numVerts; v++) {
    let id = reps.findIndex((r) => {
      for (let f = 0; f < numFrames; f++) {
        for (let k = 0; k < 3; k++) {
          const o = f * numVerts * 3 + k;
          if (positions[o + r * 3] !== positions[o + v * 3]) return false;
        }
      }
      return true;
    });
    if (id < 0) {
      id = reps.length;
      reps.push(v);
    }
    ids.push(id);
  }
  return ids;
}

describe('weldSurface', () => {
  it('leaves a surface without duplicates as it is', () => {
    const weld = weldSurface(boxSurface('box', 3));
    expect(weld.count).toBe(8);
    expect(Array.from(weld.remap)).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
    expect(Array.from(weld.representative)).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
  });

  it('welds a box split at a UV seam back to its 8 corners', () => {
    const split = splitSeam(boxSurface('box', 3), BOX_SIDE_CORNERS, BOX_SIDE_FACES);
    expect(split.numVerts).toBe(12);
    const weld = weldSurface(split);
    expect(weld.count).toBe(8);
    BOX_SIDE_CORNERS.forEach((v, i) => {
      expect(weld.remap[8 + i]).toBe(weld.remap[v]);
    });
    expect(Array.from(weld.representative)).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
  });

  it('keeps apart vertices that meet in one frame only', () => {
    const split = splitSeam(boxSurface('box', 2), [0], BOX_SIDE_FACES);
    split.positions[(1 * split.numVerts + 8) * 3 + 2] += 1 / 64;
    const weld = weldSurface(split);
    expect(weld.count).toBe(9);
    expect(weld.remap[8]).toBe(8);
  });

  it('welds -0 with 0, as === does', () => {
    const split = splitSeam(boxSurface('box', 1), [0], BOX_SIDE_FACES);
    split.positions.fill(0, 0, 3);
    split.positions.fill(-0, 24, 27);
    expect(weldSurface(split).remap[8]).toBe(0);
  });

  it('identityWeld merges nothing', () => {
    const weld = identityWeld(4);
    expect(weld.count).toBe(4);
    expect(Array.from(weld.remap)).toEqual([0, 1, 2, 3]);
  });

  it(`agrees with the brute-force definition (FUZZ_SEED=${FUZZ_SEED})`, () => {
    // Few distinct values, so that many vertices coincide in some frames but not in all.
    const surface = fc
      .tuple(fc.integer({ min: 1, max: 40 }), fc.integer({ min: 1, max: 4 }))
      .chain(([numVerts, numFrames]) =>
        fc
          .array(fc.constantFrom(0, 1, -1, 0.5), {
            minLength: numVerts * numFrames * 3,
            maxLength: numVerts * numFrames * 3,
          })
          .map((values): MD3Surface => {
            const s = boxSurface('random', 1);
            return { ...s, numVerts, numFrames, positions: new Float32Array(values) };
          }),
      );
    fc.assert(
      fc.property(surface, (s) => {
        expect(Array.from(weldSurface(s).remap)).toEqual(bruteForce(s));
      }),
      { seed: FUZZ_SEED | 0, numRuns: 300 },
    );
  });

  it('is linear: 1000 vertices x 200 frames weld in well under a second', () => {
    const numVerts = 1000;
    const numFrames = 200;
    const positions = new Float32Array(numVerts * numFrames * 3);
    for (let f = 0; f < numFrames; f++) {
      for (let v = 0; v < numVerts; v++) {
        // Pairs of vertices 2k, 2k + 1 coincide in every frame.
        const o = (f * numVerts + v) * 3;
        positions[o] = (v >> 1) / 64;
        positions[o + 1] = f / 64;
        positions[o + 2] = ((v >> 1) * f) / 64;
      }
    }
    const s: MD3Surface = { ...boxSurface('big', 1), numVerts, numFrames, positions };
    const started = performance.now();
    const weld = weldSurface(s);
    const ms = performance.now() - started;
    expect(weld.count).toBe(500);
    expect(ms).toBeLessThan(500);
  });

  it('welds a parsed surface on its int16 records, as on its floats, decoding none', () => {
    const model = makeModel(3);
    model.surfaces[1] = splitSeam(model.surfaces[1], BOX_SIDE_CORNERS, BOX_SIDE_FACES);
    const parsed = parseMD3(writeMD3(model)).surfaces[1];
    const weld = weldSurface(parsed);
    expect(fileRecords(parsed)).toBeDefined();
    expect(weld.count).toBe(8);
    expect(Array.from(weld.remap)).toEqual(bruteForce(parsed));

    const archive = PK3Archive.open(readOpenArenaPk3());
    for (const path of ['models/players/sergei/upper.md3', 'models/players/gargoyle/lower.md3']) {
      for (const s of parseMD3(archive.read(path)).surfaces) {
        const fromRecords = weldSurface(s);
        expect(fileRecords(s)).toBeDefined();
        void s.positions;
        expect(fileRecords(s)).toBeUndefined();
        expect(weldSurface(s)).toEqual(fromRecords);
      }
    }
  });
});
