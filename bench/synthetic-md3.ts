/**
 * Synthetic MD3 files of a chosen size, for the scale benchmark: a bumpy blob cut into latitude
 * bands, one surface per band, each a grid within the format's limits (MD3_MAX_VERTS 4096,
 * MD3_MAX_TRIANGLES 8192 a surface, MD3_MAX_SURFACES 32), its bumps rolling round it over the
 * frames. Larger than the engine draws (it refuses 1000 vertices a surface), as editors and
 * converters make them; the format's own limit is 32 x 8,192 triangles.
 */
import { decodeNormal, encodeNormal } from '../src/formats/md3/normals.js';
import type { MD3Frame, MD3Model, MD3Surface } from '../src/formats/md3/types.js';
import { writeMD3 } from '../src/formats/md3/write.js';

/** The most triangles one grid surface holds here: 63 x 63 cells, 64 x 64 = 4,096 vertices. */
const MAX_CELLS = 63 * 63;
const MAX_SURFACES = 32;
const RADIUS = 24;

/** The blob's point at latitude `v` in [0, 1] (pole to pole), longitude `u` in [0, 1), frame `f`. */
function point(u: number, v: number, phase: number): [number, number, number] {
  const lon = u * 2 * Math.PI;
  const lat = (v - 0.5) * Math.PI;
  const r = RADIUS * (1 + 0.08 * Math.sin(5 * lon + phase) * Math.cos(3 * lat));
  return [r * Math.cos(lat) * Math.cos(lon), r * Math.cos(lat) * Math.sin(lon), r * Math.sin(lat)];
}

function normalAt(u: number, v: number, phase: number): [number, number, number] {
  const e = 1e-4;
  const p = point(u, v, phase);
  const pu = point(u + e, v, phase);
  // Near the poles step towards the equator so the difference is not degenerate.
  const dv = v < 0.5 ? e : -e;
  const pv = point(u, v + dv, phase);
  const a = [pu[0] - p[0], pu[1] - p[1], pu[2] - p[2]];
  const b = [
    (pv[0] - p[0]) * Math.sign(dv),
    (pv[1] - p[1]) * Math.sign(dv),
    (pv[2] - p[2]) * Math.sign(dv),
  ];
  // Outward: u runs east, v north, so u x v points out.
  const n = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const len = Math.hypot(n[0], n[1], n[2]);
  if (len === 0) return [p[0] / RADIUS, p[1] / RADIUS, p[2] / RADIUS];
  return [n[0] / len, n[1] / len, n[2] / len];
}

/** One band's grid surface: `cols` x `rows` cells between latitudes v0 and v1. */
function band(
  index: number,
  cols: number,
  rows: number,
  v0: number,
  v1: number,
  numFrames: number,
): MD3Surface {
  const numVerts = (cols + 1) * (rows + 1);
  const indices = new Uint32Array(cols * rows * 6);
  let k = 0;
  for (let r = 0; r < rows; r++) {
    for (let c = 0; c < cols; c++) {
      const a = r * (cols + 1) + c;
      const b = a + 1;
      const d = a + cols + 1;
      const e = d + 1;
      // Clockwise seen from outside, as Quake 3 winds front faces.
      indices.set([a, d, b, b, d, e], k);
      k += 6;
    }
  }
  const st = new Float32Array(numVerts * 2);
  const positions = new Float32Array(numFrames * numVerts * 3);
  const packedNormals = new Uint16Array(numFrames * numVerts);
  const normals = new Float32Array(numFrames * numVerts * 3);
  for (let f = 0; f < numFrames; f++) {
    const phase = (f / numFrames) * 2 * Math.PI;
    for (let r = 0; r <= rows; r++) {
      const v = v0 + ((v1 - v0) * r) / rows;
      for (let c = 0; c <= cols; c++) {
        const u = c / cols;
        const i = r * (cols + 1) + c;
        const p = point(u, v, phase);
        // The file stores 1/64 units: round as the writer will.
        positions.set(
          p.map((x) => Math.round(x * 64) / 64),
          (f * numVerts + i) * 3,
        );
        const code = encodeNormal(...normalAt(u, v, phase));
        packedNormals[f * numVerts + i] = code;
        normals.set(decodeNormal(code), (f * numVerts + i) * 3);
        if (f === 0) st.set([u, 1 - v], i * 2);
      }
    }
  }
  return {
    name: `band${index}`,
    flags: 0,
    numFrames,
    numVerts,
    shaders: [{ name: `models/synthetic/band${index % 4}.tga`, index: 0 }],
    indices,
    st,
    positions,
    normals,
    packedNormals,
  };
}

/**
 * A model of about `triangles` triangles and `numFrames` frames, in `surfaces` surfaces (default:
 * the fewest that hold them; at most 32 x 7,938 = 254,016 triangles).
 */
export function syntheticModel(triangles: number, numFrames = 10, surfaces?: number): MD3Model {
  const cells = Math.max(1, Math.round(triangles / 2));
  surfaces ??= Math.ceil(cells / MAX_CELLS);
  if (surfaces > MAX_SURFACES || cells > surfaces * MAX_CELLS) {
    const most = Math.min(surfaces, MAX_SURFACES);
    throw new Error(
      `synthetic MD3: ${triangles} triangles is more than ${most} surfaces hold here`,
    );
  }
  const perSurface = Math.ceil(cells / surfaces);
  const cols = Math.min(63, Math.max(1, Math.ceil(Math.sqrt(perSurface))));
  const rows = Math.max(1, Math.round(perSurface / cols));
  const list: MD3Surface[] = [];
  for (let s = 0; s < surfaces; s++) {
    // Short of the poles, where a grid row would fold into one point (degenerate triangles).
    const v = (t: number) => 0.01 + 0.98 * t;
    list.push(band(s, cols, rows, v(s / surfaces), v((s + 1) / surfaces), numFrames));
  }
  const r = RADIUS * 1.09;
  const frames: MD3Frame[] = [];
  for (let f = 0; f < numFrames; f++) {
    frames.push({
      min: [-r, -r, -r],
      max: [r, r, r],
      localOrigin: [0, 0, 0],
      radius: r * Math.sqrt(3),
      name: `f${f}`,
    });
  }
  return {
    name: `synthetic${triangles}`,
    flags: 0,
    numSkins: 0,
    frames,
    tags: { names: [], origins: new Float32Array(0), axes: new Float32Array(0) },
    surfaces: list,
  };
}

/** {@link syntheticModel} as the bytes of an MD3 file. */
export function syntheticMD3(triangles: number, numFrames = 10, surfaces?: number): Uint8Array {
  return writeMD3(syntheticModel(triangles, numFrames, surfaces));
}
