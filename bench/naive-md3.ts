/**
 * A reference MD3 reader written the way public JavaScript loaders write it: a DataView read per
 * field (getInt16 per coordinate, getUint8 for the normal's latitude and longitude), Math.sin and
 * Math.cos per normal, no validation. It builds the same outputs as parseMD3 (positions and
 * normals of every frame, st, triangles, tags, frames) into preallocated typed arrays: an honest
 * baseline, not a slowed-down one. Benchmark use only.
 */

export interface NaiveFrame {
  min: [number, number, number];
  max: [number, number, number];
  localOrigin: [number, number, number];
  radius: number;
  name: string;
}

export interface NaiveSurface {
  name: string;
  numVerts: number;
  shaders: string[];
  indices: Uint32Array;
  st: Float32Array;
  positions: Float32Array;
  normals: Float32Array;
}

export interface NaiveModel {
  name: string;
  frames: NaiveFrame[];
  tagNames: string[];
  tagOrigins: Float32Array;
  tagAxes: Float32Array;
  surfaces: NaiveSurface[];
}

function readString(view: DataView, offset: number, length: number): string {
  let s = '';
  for (let i = 0; i < length; i++) {
    const c = view.getUint8(offset + i);
    if (c === 0) break;
    s += String.fromCharCode(c);
  }
  return s;
}

function readVec3(view: DataView, offset: number): [number, number, number] {
  return [
    view.getFloat32(offset, true),
    view.getFloat32(offset + 4, true),
    view.getFloat32(offset + 8, true),
  ];
}

export function parseNaiveMD3(bytes: Uint8Array): NaiveModel {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (readString(view, 0, 4) !== 'IDP3') throw new Error('not an MD3 file');
  const name = readString(view, 8, 64);
  const numFrames = view.getInt32(76, true);
  const numTags = view.getInt32(80, true);
  const numSurfaces = view.getInt32(84, true);
  const ofsFrames = view.getInt32(92, true);
  const ofsTags = view.getInt32(96, true);
  const ofsSurfaces = view.getInt32(100, true);

  const frames: NaiveFrame[] = [];
  for (let f = 0; f < numFrames; f++) {
    const o = ofsFrames + f * 56;
    frames.push({
      min: readVec3(view, o),
      max: readVec3(view, o + 12),
      localOrigin: readVec3(view, o + 24),
      radius: view.getFloat32(o + 36, true),
      name: readString(view, o + 40, 16),
    });
  }

  const tagNames: string[] = [];
  for (let t = 0; t < numTags; t++) tagNames.push(readString(view, ofsTags + t * 112, 64));
  const tagOrigins = new Float32Array(numFrames * numTags * 3);
  const tagAxes = new Float32Array(numFrames * numTags * 9);
  for (let i = 0; i < numFrames * numTags; i++) {
    const o = ofsTags + i * 112;
    for (let k = 0; k < 3; k++) tagOrigins[i * 3 + k] = view.getFloat32(o + 64 + k * 4, true);
    for (let k = 0; k < 9; k++) tagAxes[i * 9 + k] = view.getFloat32(o + 76 + k * 4, true);
  }

  const surfaces: NaiveSurface[] = [];
  let at = ofsSurfaces;
  for (let i = 0; i < numSurfaces; i++) {
    const surfaceName = readString(view, at + 4, 64);
    const numShaders = view.getInt32(at + 76, true);
    const numVerts = view.getInt32(at + 80, true);
    const numTriangles = view.getInt32(at + 84, true);
    const ofsTriangles = at + view.getInt32(at + 88, true);
    const ofsShaders = at + view.getInt32(at + 92, true);
    const ofsSt = at + view.getInt32(at + 96, true);
    const ofsXyzNormals = at + view.getInt32(at + 100, true);

    const shaders: string[] = [];
    for (let s = 0; s < numShaders; s++) shaders.push(readString(view, ofsShaders + s * 68, 64));

    const indices = new Uint32Array(numTriangles * 3);
    for (let k = 0; k < numTriangles * 3; k++) {
      indices[k] = view.getInt32(ofsTriangles + k * 4, true);
    }

    const st = new Float32Array(numVerts * 2);
    for (let k = 0; k < numVerts * 2; k++) st[k] = view.getFloat32(ofsSt + k * 4, true);

    const count = numFrames * numVerts;
    const positions = new Float32Array(count * 3);
    const normals = new Float32Array(count * 3);
    for (let v = 0; v < count; v++) {
      const o = ofsXyzNormals + v * 8;
      positions[v * 3] = view.getInt16(o, true) / 64;
      positions[v * 3 + 1] = view.getInt16(o + 2, true) / 64;
      positions[v * 3 + 2] = view.getInt16(o + 4, true) / 64;
      // The uint16 normal is lng in its low byte, lat in its high byte, each a 1/256 turn.
      const lng = (view.getUint8(o + 6) * 2 * Math.PI) / 256;
      const lat = (view.getUint8(o + 7) * 2 * Math.PI) / 256;
      normals[v * 3] = Math.cos(lat) * Math.sin(lng);
      normals[v * 3 + 1] = Math.sin(lat) * Math.sin(lng);
      normals[v * 3 + 2] = Math.cos(lng);
    }

    surfaces.push({ name: surfaceName, numVerts, shaders, indices, st, positions, normals });
    at += view.getInt32(at + 104, true);
  }

  return { name, frames, tagNames, tagOrigins, tagAxes, surfaces };
}
