import {
  FRAME,
  HEADER,
  MAX_QPATH,
  MD3_FRAME_NAME_SIZE,
  MD3_FRAME_SIZE,
  MD3_HEADER_SIZE,
  MD3_IDENT,
  MD3_MAX_FRAMES,
  MD3_MAX_SURFACES,
  MD3_MAX_TRIANGLES,
  MD3_MAX_VERTS,
  MD3_SHADER_SIZE,
  MD3_ST_SIZE,
  MD3_SURFACE_HEADER_SIZE,
  MD3_TAG_SIZE,
  MD3_TRIANGLE_SIZE,
  MD3_VERSION,
  MD3_XYZ_NORMAL_SIZE,
  SURFACE,
  TAG,
} from './constants.js';
import { MD3Error, type MD3ErrorCode } from './errors.js';
import { decodeAll, lazySurface } from './records.js';
import type { MD3Frame, MD3Model, MD3Shader, MD3Surface, MD3Tags, Vec3 } from './types.js';

const LITTLE_ENDIAN = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

/** Where in the file a field is, for error messages. */
function hex(n: number): string {
  return n < 0 ? `-0x${(-n).toString(16)}` : `0x${n.toString(16)}`;
}

/** A bounds-checked little-endian view of the file. Every read is checked by its caller's range. */
class Reader {
  readonly bytes: Uint8Array;
  readonly view: DataView;
  /** The file's name for error messages, as the caller gave it. */
  readonly file: string | undefined;
  /** Reads must end at or before this offset: the header's ofsEnd once it is known. */
  limit: number;
  /** Counts past the format's maxima are read (else refused). */
  readonly largeModels: boolean;

  constructor(bytes: Uint8Array, file: string | undefined, largeModels: boolean) {
    this.bytes = bytes;
    this.file = file;
    this.largeModels = largeModels;
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.limit = bytes.byteLength;
  }

  /** The error for a fault at `offset`, naming the file. */
  fail(code: MD3ErrorCode, message: string, offset: number): MD3Error {
    return new MD3Error(code, message, { file: this.file, offset });
  }

  i32(offset: number): number {
    return this.view.getInt32(offset, true);
  }

  f32(offset: number): number {
    return this.view.getFloat32(offset, true);
  }

  vec3(offset: number): Vec3 {
    return [this.f32(offset), this.f32(offset + 4), this.f32(offset + 8)];
  }

  /**
   * Throws unless [offset, offset + length) lies inside the file (up to ofsEnd). `field` is where
   * the offset was read from, reported when the offset itself points nowhere.
   */
  require(offset: number, length: number, what: string, field = offset): void {
    if (offset < 0 || length < 0 || offset + length > this.limit) {
      const end = this.limit === this.bytes.byteLength ? 'the file' : 'ofsEnd';
      const code = offset < 0 || offset > this.limit ? 'BAD_OFFSET' : 'TRUNCATED';
      throw this.fail(
        code,
        `${what}: needs bytes ${hex(offset)}..${hex(offset + length)}, but ${end} ends at ${hex(this.limit)}`,
        code === 'BAD_OFFSET' ? field : offset,
      );
    }
  }

  /** A NUL-terminated string in a fixed field; throws if the field has no NUL. */
  string(offset: number, size: number, what: string): string {
    const bytes = this.bytes;
    let end = offset;
    const stop = offset + size;
    while (end < stop && bytes[end] !== 0) end++;
    if (end === stop) {
      throw this.fail('UNTERMINATED_STRING', `${what}: no NUL in its ${size}-byte field`, offset);
    }
    let s = '';
    for (let i = offset; i < end; i++) s += String.fromCharCode(bytes[i]);
    return s;
  }

  /** True when the field holds non-zero bytes after its terminator. */
  hasTrailingBytes(offset: number, size: number): boolean {
    const bytes = this.bytes;
    let i = offset;
    const stop = offset + size;
    while (i < stop && bytes[i] !== 0) i++;
    for (; i < stop; i++) if (bytes[i] !== 0) return true;
    return false;
  }
}

function toBytes(input: ArrayBuffer | ArrayBufferView, file: string | undefined): Uint8Array {
  if (input instanceof Uint8Array) return input;
  if (ArrayBuffer.isView(input)) {
    return new Uint8Array(input.buffer, input.byteOffset, input.byteLength);
  }
  if (input instanceof ArrayBuffer) return new Uint8Array(input);
  throw new MD3Error('BAD_INPUT', 'md3: expected an ArrayBuffer or Uint8Array', { file });
}

/**
 * Throws `OVER_MAXIMUM` for a count past the format's maximum (qfiles.h), unless the caller
 * allows large models.
 */
function checkMaximum(r: Reader, count: number, max: number, at: number, what: string): void {
  if (count > max && !r.largeModels) {
    throw r.fail(
      'OVER_MAXIMUM',
      `${what} is ${count}, over the format's maximum of ${max}; the large-models setting (parse option largeModels) reads it`,
      at,
    );
  }
}

/** Throws unless 0 <= count and count * size bytes fit in what is left of the file. */
function checkCount(r: Reader, count: number, size: number, at: number, what: string): void {
  if (count < 0 || count * size > r.limit) {
    throw r.fail('BAD_COUNT', `${what} is ${count}, more than ${r.limit} bytes can hold`, at);
  }
}

/** Options of {@link parseMD3}. */
export interface MD3ParseOptions {
  /**
   * The file's name (a path, an archive entry, a URL), put on an {@link MD3Error} as `file` and
   * at the start of its message. Default: none, and the message starts with the field at fault.
   */
  file?: string;
  /**
   * Read counts past the format's maxima (qfiles.h: 1024 frames, 32 surfaces, 4096 vertices and
   * 8192 triangles a surface). Default false: such a file is refused with `OVER_MAXIMUM` before
   * anything is allocated, as a model made for the game never has them and a hostile one uses
   * them to exhaust memory.
   */
  largeModels?: boolean;
  /**
   * When the surfaces' `positions`, `normals` and `packedNormals` are decoded. `lazy` (the
   * default): on first read of each, per surface; the frames stay the file's int16 records,
   * which the GPU frame texture takes as they are ({@link fileRecords}). `eager`: all of them
   * during the parse, in one block a surface, for callers that read every float anyway.
   */
  decode?: 'lazy' | 'eager';
  /**
   * Copy the surfaces' triangles, texture coordinates and records out of `input` (one block a
   * model). Default false: they are views of `input`'s buffer where its alignment allows (every
   * file the Quake 3 tools write, given from offset 0 or any multiple of 4), so parsing
   * allocates nothing that size; the model then shares the file's bytes, so change neither
   * afterwards. Set it when `input` is reused (a read buffer, a pool).
   */
  copy?: boolean;
}

/**
 * Parses an MD3 file. Every count and offset is checked against the buffer before anything is
 * read or allocated; a broken file throws {@link MD3Error} and nothing else. The surfaces'
 * triangles, texture coordinates and the file's int16 vertex records are views of `input`
 * (or one copy a model: {@link MD3ParseOptions.copy}); the float `positions` and `normals`
 * are decoded from the records on first read (see {@link MD3ParseOptions.decode}).
 *
 * @example
 * const model = parseMD3(await (await fetch('lower.md3')).arrayBuffer());
 * model.surfaces[0].positions; // Float32Array, frame-major, file units (decoded now, cached)
 * parseMD3(bytes, { decode: 'eager' }); // every surface's floats decoded during the parse
 * parseMD3(bytes, { file: 'models/players/sarge/lower.md3' }); // errors name the file
 */
export function parseMD3(
  input: ArrayBuffer | ArrayBufferView,
  options: MD3ParseOptions = {},
): MD3Model {
  const r = new Reader(toBytes(input, options.file), options.file, options.largeModels === true);
  const size = r.bytes.byteLength;
  r.require(0, MD3_HEADER_SIZE, 'header');

  const ident = r.i32(HEADER.ident);
  if (ident !== MD3_IDENT) {
    const seen = Array.from(r.bytes.subarray(0, 4), (b) => b.toString(16).padStart(2, '0'));
    throw r.fail(
      'BAD_IDENT',
      `header: ident is ${seen.join(' ')}, expected "IDP3" (49 44 50 33)`,
      HEADER.ident,
    );
  }
  const version = r.i32(HEADER.version);
  if (version !== MD3_VERSION) {
    throw r.fail(
      'BAD_VERSION',
      `header: version is ${version}, expected ${MD3_VERSION}`,
      HEADER.version,
    );
  }
  const name = r.string(HEADER.name, MAX_QPATH, 'header: name');
  const numFrames = r.i32(HEADER.numFrames);
  const numTags = r.i32(HEADER.numTags);
  const numSurfaces = r.i32(HEADER.numSurfaces);
  const ofsFrames = r.i32(HEADER.ofsFrames);
  const ofsTags = r.i32(HEADER.ofsTags);
  const ofsSurfaces = r.i32(HEADER.ofsSurfaces);
  const ofsEnd = r.i32(HEADER.ofsEnd);

  // R_LoadMD3 copies ofsEnd bytes: whatever lies beyond is not part of the model.
  if (ofsEnd < MD3_HEADER_SIZE || ofsEnd > size) {
    throw r.fail(
      ofsEnd > size ? 'TRUNCATED' : 'BAD_OFFSET',
      `header: ofsEnd is ${ofsEnd}, the file has ${size} bytes`,
      HEADER.ofsEnd,
    );
  }
  r.limit = ofsEnd;

  if (numFrames === 0) {
    throw r.fail(
      'NO_FRAMES',
      'header: numFrames is 0; the engine refuses a model with no frames',
      HEADER.numFrames,
    );
  }
  checkCount(r, numFrames, MD3_FRAME_SIZE, HEADER.numFrames, 'header: numFrames');
  checkCount(r, numTags, MD3_TAG_SIZE * numFrames, HEADER.numTags, 'header: numTags');
  checkCount(r, numSurfaces, MD3_SURFACE_HEADER_SIZE, HEADER.numSurfaces, 'header: numSurfaces');
  checkMaximum(r, numFrames, MD3_MAX_FRAMES, HEADER.numFrames, 'header: numFrames');
  checkMaximum(r, numSurfaces, MD3_MAX_SURFACES, HEADER.numSurfaces, 'header: numSurfaces');
  r.require(
    ofsFrames,
    numFrames * MD3_FRAME_SIZE,
    `header: ${numFrames} frames at ofsFrames ${ofsFrames}`,
    HEADER.ofsFrames,
  );
  r.require(
    ofsTags,
    numFrames * numTags * MD3_TAG_SIZE,
    `header: ${numFrames} x ${numTags} tags at ofsTags ${ofsTags}`,
    HEADER.ofsTags,
  );
  if (numSurfaces > 0) {
    r.require(
      ofsSurfaces,
      MD3_SURFACE_HEADER_SIZE,
      `header: surfaces at ofsSurfaces ${ofsSurfaces}`,
      HEADER.ofsSurfaces,
    );
  }

  const frames = readFrames(r, ofsFrames, numFrames);
  const tags = readTags(r, ofsTags, numFrames, numTags);
  const plans: SurfacePlan[] = new Array(numSurfaces);
  let at = ofsSurfaces;
  let total = 0;
  for (let i = 0; i < numSurfaces; i++) {
    plans[i] = readSurface(r, at, i, numFrames);
    at += plans[i].size;
    total += plans[i].bytes;
  }
  // The frames stay the file's records: views of the input where its alignment allows (no
  // allocation at all: fresh memory, page-faulted in, was the parse's cost), else one block for
  // every surface's triangles, st and records (all multiples of 4 bytes), each byte of it
  // copied from the file below.
  const share = options.copy !== true && plans.every((p) => aligned(r.bytes, p));
  const block = share ? undefined : allocate(total);
  const eager = options.decode === 'eager';
  const surfaces: MD3Surface[] = new Array(numSurfaces);
  let offset = 0;
  for (let i = 0; i < numSurfaces; i++) {
    surfaces[i] = fillSurface(r, plans[i], numFrames, block, offset, eager);
    offset += plans[i].bytes;
  }

  return {
    name,
    flags: r.i32(HEADER.flags),
    numSkins: r.i32(HEADER.numSkins),
    frames,
    tags,
    surfaces,
  };
}

function readFrames(r: Reader, ofsFrames: number, numFrames: number): MD3Frame[] {
  const frames: MD3Frame[] = new Array(numFrames);
  for (let f = 0; f < numFrames; f++) {
    const o = ofsFrames + f * MD3_FRAME_SIZE;
    frames[f] = {
      min: r.vec3(o + FRAME.min),
      max: r.vec3(o + FRAME.max),
      localOrigin: r.vec3(o + FRAME.localOrigin),
      radius: r.f32(o + FRAME.radius),
      name: r.string(o + FRAME.name, MD3_FRAME_NAME_SIZE, `frame ${f}: name`),
    };
  }
  return frames;
}

function readTags(r: Reader, ofsTags: number, numFrames: number, numTags: number): MD3Tags {
  const names: string[] = new Array(numTags);
  for (let t = 0; t < numTags; t++) {
    names[t] = r.string(
      ofsTags + t * MD3_TAG_SIZE + TAG.name,
      MAX_QPATH,
      `tag ${t} of frame 0: name`,
    );
  }
  const count = numFrames * numTags;
  const origins = new Float32Array(count * 3);
  const axes = new Float32Array(count * 9);
  for (let i = 0; i < count; i++) {
    const o = ofsTags + i * MD3_TAG_SIZE;
    for (let k = 0; k < 3; k++) origins[i * 3 + k] = r.f32(o + TAG.origin + k * 4);
    for (let k = 0; k < 9; k++) axes[i * 9 + k] = r.f32(o + TAG.axis + k * 4);
  }
  // Later frames' names must terminate too; differing names are a diagnostic, not an error.
  for (let i = numTags; i < count; i++) {
    const f = Math.floor(i / numTags);
    r.string(
      ofsTags + i * MD3_TAG_SIZE + TAG.name,
      MAX_QPATH,
      `tag ${i % numTags} of frame ${f}: name`,
    );
  }
  return { names, origins, axes };
}

/** A surface's header, checked: where its blocks are, and how many bytes they take. */
interface SurfacePlan {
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

function readSurface(r: Reader, at: number, index: number, numFrames: number): SurfacePlan {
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
 * Copies a surface's triangles, texture coordinates and records out of the file into `buffer`
 * at `offset` (memcpy, native byte order), checking every index. Returns the surface.
 */
function fillSurface(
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
function aligned(bytes: Uint8Array, plan: SurfacePlan): boolean {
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

function allocate(size: number): ArrayBuffer {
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
