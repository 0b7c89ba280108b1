/** One surface of an MD3 file: its header checked (readSurface), then its blocks taken (fillSurface). */
import {
  MAX_QPATH,
  MD3_IDENT,
  MD3_MAX_TRIANGLES,
  MD3_MAX_VERTS,
  MD3_SHADER_SIZE,
  MD3_ST_SIZE,
  MD3_SURFACE_HEADER_SIZE,
  MD3_TRIANGLE_SIZE,
  MD3_XYZ_NORMAL_SIZE,
  SURFACE,
} from './constants.js';
import { checkCount, checkMaximum, hex, LITTLE_ENDIAN, type Reader } from './reader.js';
import { decodeAll, lazySurface } from './records.js';
import type { MD3Shader, MD3Surface } from './types.js';

/** A surface's header, checked: where its blocks are, and how many bytes they take. */
export interface SurfacePlan {
  name: string;
  /** `surface N "name"`, for error messages. */
  label: string;
  flags: number;
  numVerts: number;
  numTriangles: number;
  shaders: MD3Shader[];
  trianglesAt: number;
  stAt: number;
  xyzAt: number;
  /** Bytes of the model's block this surface takes: triangles, st, records. */
  bytes: number;
  /** The surface's extent in the file (its ofsEnd). */
  size: number;
}

export function readSurface(r: Reader, at: number, index: number, numFrames: number): SurfacePlan {
  const label0 = `surface ${index}`;
  r.require(at, MD3_SURFACE_HEADER_SIZE, `${label0}: header`);
  if (r.i32(at + SURFACE.ident) !== MD3_IDENT) {
    throw r.fail('BAD_SURFACE_IDENT', `${label0}: ident is not "IDP3"`, at + SURFACE.ident);
  }
  const name = r.string(at + SURFACE.name, MAX_QPATH, `${label0}: name`);
  const label = `${label0} "${name}"`;
  const surfaceFrames = r.i32(at + SURFACE.numFrames);
  const numShaders = r.i32(at + SURFACE.numShaders);
  const numVerts = r.i32(at + SURFACE.numVerts);
  const numTriangles = r.i32(at + SURFACE.numTriangles);
  const ofsTriangles = r.i32(at + SURFACE.ofsTriangles);
  const ofsShaders = r.i32(at + SURFACE.ofsShaders);
  const ofsSt = r.i32(at + SURFACE.ofsSt);
  const ofsXyzNormals = r.i32(at + SURFACE.ofsXyzNormals);
  const ofsEnd = r.i32(at + SURFACE.ofsEnd);

  if (surfaceFrames !== numFrames) {
    throw r.fail(
      'SURFACE_FRAME_COUNT',
      `${label}: numFrames is ${surfaceFrames}, the header says ${numFrames}`,
      at + SURFACE.numFrames,
    );
  }
  if (ofsEnd < MD3_SURFACE_HEADER_SIZE || at + ofsEnd > r.limit) {
    throw r.fail(
      'BAD_SURFACE_CHAIN',
      `${label}: ofsEnd is ${ofsEnd}, so the surface would end at ${hex(at + ofsEnd)}, outside ${hex(MD3_SURFACE_HEADER_SIZE + at)}..${hex(r.limit)}`,
      at + SURFACE.ofsEnd,
    );
  }
  checkCount(r, numShaders, MD3_SHADER_SIZE, at + SURFACE.numShaders, `${label}: numShaders`);
  checkCount(
    r,
    numVerts,
    MD3_ST_SIZE + numFrames * MD3_XYZ_NORMAL_SIZE,
    at + SURFACE.numVerts,
    `${label}: numVerts`,
  );
  checkCount(
    r,
    numTriangles,
    MD3_TRIANGLE_SIZE,
    at + SURFACE.numTriangles,
    `${label}: numTriangles`,
  );
  checkMaximum(r, numVerts, MD3_MAX_VERTS, at + SURFACE.numVerts, `${label}: numVerts`);
  checkMaximum(
    r,
    numTriangles,
    MD3_MAX_TRIANGLES,
    at + SURFACE.numTriangles,
    `${label}: numTriangles`,
  );

  // Every block lies inside the surface's own extent.
  const end = at + ofsEnd;
  const block = (ofs: number, length: number, what: string, field: number): number => {
    const start = at + ofs;
    if (ofs < 0 || start + length > end) {
      throw r.fail(
        ofs < 0 || ofs > ofsEnd ? 'BAD_OFFSET' : 'TRUNCATED',
        `${label}: ${what} at ${ofs} needs ${length} bytes, the surface is ${ofsEnd} bytes`,
        at + field,
      );
    }
    return start;
  };
  const trianglesAt = block(
    ofsTriangles,
    numTriangles * MD3_TRIANGLE_SIZE,
    `${numTriangles} triangles`,
    SURFACE.ofsTriangles,
  );
  const shadersAt = block(
    ofsShaders,
    numShaders * MD3_SHADER_SIZE,
    `${numShaders} shaders`,
    SURFACE.ofsShaders,
  );
  const stAt = block(
    ofsSt,
    numVerts * MD3_ST_SIZE,
    `${numVerts} texture coordinates`,
    SURFACE.ofsSt,
  );
  const xyzAt = block(
    ofsXyzNormals,
    numFrames * numVerts * MD3_XYZ_NORMAL_SIZE,
    `${numFrames} x ${numVerts} vertices`,
    SURFACE.ofsXyzNormals,
  );

  const shaders: MD3Shader[] = new Array(numShaders);
  for (let s = 0; s < numShaders; s++) {
    const o = shadersAt + s * MD3_SHADER_SIZE;
    const shader: MD3Shader = {
      name: r.string(o, MAX_QPATH, `${label}: shader ${s}: name`),
      index: r.i32(o + MAX_QPATH),
    };
    if (r.hasTrailingBytes(o, MAX_QPATH)) shader.nameField = r.bytes.slice(o, o + MAX_QPATH);
    shaders[s] = shader;
  }

  return {
    name,
    label,
    flags: r.i32(at + SURFACE.flags),
    numVerts,
    numTriangles,
    shaders,
    trianglesAt,
    stAt,
    xyzAt,
    bytes: numTriangles * MD3_TRIANGLE_SIZE + numVerts * MD3_ST_SIZE + numFrames * numVerts * 8,
    size: ofsEnd,
  };
}

/**
 * Takes a surface's triangles, texture coordinates and records: views of the file when `block`
 * is undefined, else copies into `block` at `offset` (memcpy, native byte order); checks every
 * index either way. Returns the surface, its floats decoded now when `eager`.
 */
export function fillSurface(
  r: Reader,
  plan: SurfacePlan,
  numFrames: number,
  block: ArrayBuffer | undefined,
  offset: number,
  eager: boolean,
): MD3Surface {
  const { numVerts, numTriangles, label } = plan;
  const count = numFrames * numVerts;
  let indices: Uint32Array;
  let st: Float32Array;
  let records: Int16Array;
  if (block === undefined) {
    const { buffer, byteOffset } = r.bytes;
    indices = new Uint32Array(buffer, byteOffset + plan.trianglesAt, numTriangles * 3);
    st = new Float32Array(buffer, byteOffset + plan.stAt, numVerts * 2);
    records = new Int16Array(buffer, byteOffset + plan.xyzAt, count * 4);
  } else {
    indices = new Uint32Array(block, offset, numTriangles * 3);
    st = new Float32Array(block, offset + indices.byteLength, numVerts * 2);
    records = new Int16Array(block, st.byteOffset + st.byteLength, count * 4);
    copyLE(r.bytes, plan.trianglesAt, indices);
    copyLE(r.bytes, plan.stAt, st);
    copyLE(r.bytes, plan.xyzAt, records);
  }
  // Read as unsigned, a negative index is past numVerts too.
  for (let i = 0; i < indices.length; i++) {
    if (indices[i] >= numVerts) {
      const t = Math.floor(i / 3);
      throw r.fail(
        'BAD_TRIANGLE_INDEX',
        `${label}: triangle ${t} has index ${indices[i] | 0}, numVerts is ${numVerts}`,
        plan.trianglesAt + i * 4,
      );
    }
  }
  const parts = {
    name: plan.name,
    flags: plan.flags,
    numFrames,
    numVerts,
    shaders: plan.shaders,
    indices,
    st,
    records,
  };
  return lazySurface(parts, eager ? decodeAll(records, allocate) : undefined);
}

/** Whether a surface's blocks can be typed-array views of `bytes`: little-endian, aligned. */
export function aligned(bytes: Uint8Array, plan: SurfacePlan): boolean {
  const at = bytes.byteOffset;
  return (
    LITTLE_ENDIAN &&
    (at + plan.trianglesAt) % 4 === 0 &&
    (at + plan.stAt) % 4 === 0 &&
    (at + plan.xyzAt) % 2 === 0
  );
}

/** Copies the file's bytes at `offset` into `target` and puts each word in native order. */
function copyLE(
  bytes: Uint8Array,
  offset: number,
  target: Int16Array | Uint32Array | Float32Array,
): void {
  const out = new Uint8Array(target.buffer, target.byteOffset, target.byteLength);
  out.set(bytes.subarray(offset, offset + out.length));
  if (!LITTLE_ENDIAN) {
    const size = target.BYTES_PER_ELEMENT;
    for (let i = 0; i < out.length; i += size) out.subarray(i, i + size).reverse();
  }
}

/**
 * Node's Buffer.allocUnsafeSlow skips the zero-fill of `new ArrayBuffer`: the arrays are over
 * three times the size of the file, and skipping it was measured 12-25% faster over the
 * OpenArena pack. Used only for memory that is written in full before anyone sees it (a parse
 * that throws drops it). Browsers have no Buffer and get a plain ArrayBuffer.
 */
const allocUnsafeSlow = (
  globalThis as { Buffer?: { allocUnsafeSlow?: (size: number) => Uint8Array } }
).Buffer?.allocUnsafeSlow;

export function allocate(size: number): ArrayBuffer {
  if (allocUnsafeSlow !== undefined) {
    const bytes = allocUnsafeSlow(size);
    if (
      bytes.byteOffset === 0 &&
      bytes.buffer.byteLength === size &&
      bytes.buffer instanceof ArrayBuffer
    ) {
      return bytes.buffer;
    }
  }
  return new ArrayBuffer(size);
}
