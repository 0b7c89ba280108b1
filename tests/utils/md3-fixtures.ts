import { decodeNormal, encodeNormal } from '../../src/formats/md3/normals.js';
import type { MD3Model, MD3Surface } from '../../src/formats/md3/types.js';
import { writeMD3 } from '../../src/formats/md3/write.js';

/**
 * A closed box surface (8 corners, 12 triangles wound clockwise as seen from outside, as Quake 3
 * wants) whose frames grow by `step` units each.
 */
export function boxSurface(name: string, numFrames: number, size = 8, step = 1): MD3Surface {
  const corners: [number, number, number][] = [];
  for (let i = 0; i < 8; i++) corners.push([i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1]);
  // Counter-clockwise from outside, then reversed to the file's clockwise order.
  const ccw = [
    [0, 2, 3],
    [0, 3, 1],
    [4, 5, 7],
    [4, 7, 6],
    [0, 1, 5],
    [0, 5, 4],
    [2, 6, 7],
    [2, 7, 3],
    [0, 4, 6],
    [0, 6, 2],
    [1, 3, 7],
    [1, 7, 5],
  ];
  const indices = new Uint32Array(ccw.flatMap(([a, b, c]) => [a, c, b]));
  const numVerts = 8;
  const positions = new Float32Array(numFrames * numVerts * 3);
  const packedNormals = new Uint16Array(numFrames * numVerts);
  for (let f = 0; f < numFrames; f++) {
    const half = size / 2 + f * step;
    corners.forEach(([x, y, z], v) => {
      const o = (f * numVerts + v) * 3;
      positions[o] = x * half;
      positions[o + 1] = y * half;
      positions[o + 2] = z * half;
      packedNormals[f * numVerts + v] = encodeNormal(x, y, z);
    });
  }
  const normals = new Float32Array(numFrames * numVerts * 3);
  packedNormals.forEach((code, i) => {
    normals.set(decodeNormal(code), i * 3);
  });
  const st = new Float32Array(corners.flatMap(([x, y]) => [(x + 1) / 2, (y + 1) / 2]));
  return {
    name,
    flags: 0,
    numFrames,
    numVerts,
    shaders: [{ name: `models/test/${name}.tga`, index: 0 }],
    indices,
    st,
    positions,
    normals,
    packedNormals,
  };
}

/** A small valid model: `numFrames` frames, tags tag_a and tag_b, two box surfaces. */
export function makeModel(numFrames = 2): MD3Model {
  const numTags = 2;
  const origins = new Float32Array(numFrames * numTags * 3);
  const axes = new Float32Array(numFrames * numTags * 9);
  for (let i = 0; i < numFrames * numTags; i++) {
    origins.set([i, 0, 10], i * 3);
    axes.set([1, 0, 0, 0, 1, 0, 0, 0, 1], i * 9);
  }
  return {
    name: 'models/test/box.md3',
    flags: 0,
    numSkins: 0,
    frames: Array.from({ length: numFrames }, (_, f) => ({
      min: [-4 - f, -4 - f, -4 - f],
      max: [4 + f, 4 + f, 4 + f],
      localOrigin: [0, 0, 0],
      radius: Math.fround(Math.sqrt(3) * (4 + f)),
      name: `frame${f}`,
    })),
    tags: { names: ['tag_a', 'tag_b'], origins, axes },
    surfaces: [boxSurface('box_a', numFrames), boxSurface('box_b', numFrames, 4, 2)],
  };
}

export function makeBytes(numFrames = 2): Uint8Array {
  return writeMD3(makeModel(numFrames));
}

/** Layout of {@link makeBytes}, read back from its own header. */
export function layout(bytes: Uint8Array) {
  const v = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const ofsSurfaces = v.getInt32(100, true);
  const surface0 = ofsSurfaces;
  const surface1 = surface0 + v.getInt32(surface0 + 104, true);
  return {
    ofsFrames: v.getInt32(92, true),
    ofsTags: v.getInt32(96, true),
    ofsSurfaces,
    surfaces: [surface0, surface1],
    ofsEnd: v.getInt32(104, true),
  };
}

export function setI32(bytes: Uint8Array, offset: number, value: number): Uint8Array {
  const copy = bytes.slice();
  new DataView(copy.buffer).setInt32(offset, value, true);
  return copy;
}

export function fill(bytes: Uint8Array, offset: number, length: number, value: number): Uint8Array {
  const copy = bytes.slice();
  copy.fill(value, offset, offset + length);
  return copy;
}
