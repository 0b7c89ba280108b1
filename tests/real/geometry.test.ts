import { describe, expect, it } from 'vitest';
import { parseMD3 } from '../../src/formats/md3/read.js';
import type { MD3Model } from '../../src/formats/md3/types.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { buildEdges } from '../../src/geometry/edges.js';
import { computeNormals } from '../../src/geometry/normals.js';
import { weldSurface } from '../../src/geometry/weld.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

/** Players whose files store normals that disagree with their own geometry (see md3.test.ts). */
const POOR_NORMALS = new Set(['assassin', 'beret', 'skelebot']);

describe('geometry on every surface of the OpenArena player pack', () => {
  const archive = PK3Archive.open(readOpenArenaPk3());
  const models: { path: string; player: string; model: MD3Model }[] = archive
    .list('.md3')
    .map((e) => ({ path: e.path, player: e.path.split('/')[2], model: parseMD3(archive.read(e)) }));

  it('welds, computes normals and builds edges for all of them', () => {
    let surfaces = 0;
    let welded = 0;
    let vertices = 0;
    let weldedVertices = 0;
    let vertexFrames = 0;
    let edgeCount = 0;
    let boundaries = 0;
    let nonManifold = 0;
    const times = { weld: 0, normals: 0, edges: 0 };
    let goodAgree = 0;
    let goodTotal = 0;

    for (const { path, player, model } of models) {
      let agree = 0;
      let total = 0;
      for (const s of model.surfaces) {
        let t0 = performance.now();
        const weld = weldSurface(s);
        let t1 = performance.now();
        times.weld += t1 - t0;
        t0 = t1;
        const normals = computeNormals(s, weld);
        t1 = performance.now();
        times.normals += t1 - t0;
        t0 = t1;
        const edges = buildEdges(s, weld);
        times.edges += performance.now() - t0;

        surfaces++;
        if (weld.count < s.numVerts) welded++;
        vertices += s.numVerts;
        weldedVertices += weld.count;
        vertexFrames += s.numVerts * s.numFrames;
        edgeCount += edges.count;
        boundaries += edges.boundaryCount;
        nonManifold += edges.nonManifoldCount;
        if (s.indices.length > 0) expect(edges.count, `${path} ${s.name}`).toBeGreaterThan(0);
        for (let i = 0; i < normals.length; i += 3) {
          const d =
            normals[i] * s.normals[i] +
            normals[i + 1] * s.normals[i + 1] +
            normals[i + 2] * s.normals[i + 2];
          if (d > 0) agree++;
          total++;
        }
      }
      // Good models agree on 95-100% of vertex-frames (smarine lowest, 0.948); the three with
      // poor stored normals on 64-83%. A flipped winding would give close to 0 on all.
      expect(agree / total, path).toBeGreaterThan(POOR_NORMALS.has(player) ? 0.6 : 0.9);
      if (!POOR_NORMALS.has(player)) {
        goodAgree += agree;
        goodTotal += total;
      }
    }
    console.log(
      `geometry: ${models.length} models, ${surfaces} surfaces (${welded} welded), ` +
        `${vertices} -> ${weldedVertices} vertices, ${vertexFrames} vertex-frames, ${edgeCount} edges ` +
        `(${boundaries} boundary, ${nonManifold} non-manifold), normals agreeing with the file on ` +
        `${((100 * goodAgree) / goodTotal).toFixed(1)}% of good models' vertex-frames; weld ${times.weld.toFixed(1)} ms, ` +
        `normals ${times.normals.toFixed(1)} ms, edges ${times.edges.toFixed(1)} ms`,
    );
    // 84 of 108 surfaces have seams (two are empty); welding merges 27% of the vertices.
    expect(welded / surfaces).toBeGreaterThan(0.7);
    expect(weldedVertices).toBeLessThan(vertices * 0.85);
    expect(goodAgree / goodTotal).toBeGreaterThan(0.98);
  });
});
