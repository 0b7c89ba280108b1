import { MD3_XYZ_SCALE } from './constants.js';
import { normalTables } from './normals.js';
import type { MD3Shader, MD3Surface } from './types.js';

/**
 * A parsed surface keeps its frames as the file stores them: one `md3XyzNormal_t` record per
 * vertex per frame, four int16 (x, y, z in 1/64 units, the lat/lng normal code's bits),
 * frame-major. That is all the GPU frame texture needs, so parsing decodes no floats: the
 * allocation and page-faulting of float arrays three times the file's size was the parse's
 * cost. `positions`, `normals` and `packedNormals` are decoded on first read and cached.
 */

/**
 * Surfaces whose records still say all there is: no `positions` or `packedNormals` array has
 * been handed out or assigned (whoever holds one may change it in place, and the records would
 * then be stale). Kept outside the surface so that it stays a plain, cloneable object.
 */
const fresh = new WeakMap<MD3Surface, Int16Array>();

/**
 * The file's records of a parsed surface (`4 * (frame * numVerts + vertex)`: x, y, z, normal
 * code bits), or undefined once its `positions` or `packedNormals` have been read or assigned,
 * or for a surface that was not parsed (built by hand, spread, cloned). Consumers that can work
 * on int16 (the frame texture, the writer) use them and decode nothing; the others read floats.
 *
 * @example
 * const records = fileRecords(surface);
 * if (records) data.set(records); // the GPU texture's texels, as the file stores them
 */
export function fileRecords(surface: MD3Surface): Int16Array | undefined {
  return fresh.get(surface);
}

/** What {@link lazySurface} builds a surface from: everything but the decoded arrays. */
export interface SurfaceParts {
  name: string;
  flags: number;
  numFrames: number;
  numVerts: number;
  shaders: MD3Shader[];
  indices: Uint32Array;
  st: Float32Array;
  /** `4 * numFrames * numVerts` int16, the file's records. */
  records: Int16Array;
}

/** Decoded arrays of one surface, laid out as {@link MD3Surface}'s. */
export interface DecodedFrames {
  positions: Float32Array;
  normals: Float32Array;
  packedNormals: Uint16Array;
}

/**
 * A surface whose `positions`, `normals` and `packedNormals` are own enumerable accessors:
 * decoded on first read (or taken from `decoded`), cached, and assignable. Being own properties,
 * spreading, `structuredClone` and deep equality read them like data properties (and decode).
 */
export function lazySurface(parts: SurfaceParts, decoded?: Partial<DecodedFrames>): MD3Surface {
  const { records } = parts;
  let positions = decoded?.positions;
  let normals = decoded?.normals;
  let packedNormals = decoded?.packedNormals;
  const surface: MD3Surface = {
    name: parts.name,
    flags: parts.flags,
    numFrames: parts.numFrames,
    numVerts: parts.numVerts,
    shaders: parts.shaders,
    indices: parts.indices,
    st: parts.st,
    get positions(): Float32Array {
      fresh.delete(surface);
      if (positions === undefined) positions = decodePositions(records);
      return positions;
    },
    set positions(value: Float32Array) {
      fresh.delete(surface);
      positions = value;
    },
    get normals(): Float32Array {
      if (normals === undefined) normals = decodeNormals(records);
      return normals;
    },
    set normals(value: Float32Array) {
      normals = value;
    },
    get packedNormals(): Uint16Array {
      fresh.delete(surface);
      if (packedNormals === undefined) packedNormals = decodeCodes(records);
      return packedNormals;
    },
    set packedNormals(value: Uint16Array) {
      fresh.delete(surface);
      packedNormals = value;
    },
  };
  fresh.set(surface, records);
  return surface;
}

/** Positions in file units, 3 per record. */
export function decodePositions(records: Int16Array): Float32Array {
  const count = records.length >> 2;
  const positions = new Float32Array(count * 3);
  const scale = MD3_XYZ_SCALE;
  for (let v = 0, i = 0, o = 0; v < count; v++, i += 4, o += 3) {
    positions[o] = records[i] * scale;
    positions[o + 1] = records[i + 1] * scale;
    positions[o + 2] = records[i + 2] * scale;
  }
  return positions;
}

/** Normals decoded as the engine does (see normals.ts), 3 per record. */
export function decodeNormals(records: Int16Array): Float32Array {
  const { sin, cos } = normalTables();
  const count = records.length >> 2;
  const normals = new Float32Array(count * 3);
  for (let v = 0, i = 3, o = 0; v < count; v++, i += 4, o += 3) {
    const code = records[i] & 0xffff;
    const lat = code >> 8;
    const s = sin[code & 0xff];
    normals[o] = cos[lat] * s;
    normals[o + 1] = sin[lat] * s;
    normals[o + 2] = cos[code & 0xff];
  }
  return normals;
}

/** The normal codes (uint16), one per record. */
export function decodeCodes(records: Int16Array): Uint16Array {
  const count = records.length >> 2;
  const codes = new Uint16Array(count);
  for (let v = 0, i = 3; v < count; v++, i += 4) codes[v] = records[i];
  return codes;
}

/**
 * Positions and normals in one pass and one block (`decode: 'eager'`); the codes stay lazy (a
 * 2-byte copy each, rarely read). The loop reads each record once and writes through per-byte
 * tables.
 */
export function decodeAll(
  records: Int16Array,
  allocate: (bytes: number) => ArrayBuffer,
): Pick<DecodedFrames, 'positions' | 'normals'> {
  const count = records.length >> 2;
  const buffer = allocate(count * 24);
  const positions = new Float32Array(buffer, 0, count * 3);
  const normals = new Float32Array(buffer, count * 12, count * 3);
  const { sin, cos } = normalTables();
  const scale = MD3_XYZ_SCALE;
  for (let v = 0, i = 0, o = 0; v < count; v++, i += 4, o += 3) {
    positions[o] = records[i] * scale;
    positions[o + 1] = records[i + 1] * scale;
    positions[o + 2] = records[i + 2] * scale;
    const code = records[i + 3] & 0xffff;
    const lat = code >> 8;
    const lng = code & 0xff;
    const s = sin[lng];
    normals[o] = cos[lat] * s;
    normals[o + 1] = sin[lat] * s;
    normals[o + 2] = cos[lng];
  }
  return { positions, normals };
}
