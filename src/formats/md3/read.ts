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
  MD3_SURFACE_HEADER_SIZE,
  MD3_TAG_SIZE,
  MD3_VERSION,
  TAG,
} from './constants.js';
import { MD3Error } from './errors.js';
import { aligned, allocate, fillSurface, readSurface, type SurfacePlan } from './read-surface.js';
import { checkCount, checkMaximum, Reader } from './reader.js';
import type { MD3Frame, MD3Model, MD3Surface, MD3Tags } from './types.js';

function toBytes(input: ArrayBuffer | ArrayBufferView, file: string | undefined): Uint8Array {
  if (input instanceof Uint8Array) return input;
  if (ArrayBuffer.isView(input)) {
    return new Uint8Array(input.buffer, input.byteOffset, input.byteLength);
  }
  if (input instanceof ArrayBuffer) return new Uint8Array(input);
  throw new MD3Error('BAD_INPUT', 'md3: expected an ArrayBuffer or Uint8Array', { file });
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
   * which the GPU frame texture takes as they are (`fileRecords`). `eager`: positions and
   * normals during the parse, in one block a surface (the codes stay lazy), for callers that
   * read every float anyway.
   */
  decode?: 'lazy' | 'eager';
  /**
   * Copy the surfaces' triangles, texture coordinates and records out of `input` (one block a
   * model). Default false: they are views of `input`'s buffer where its alignment allows (every
   * file the Quake 3 tools write, given from offset 0 or any multiple of 4), so parsing
   * allocates nothing that size; the model then shares the file's bytes, so don't change,
   * reuse or transfer `input` afterwards. Set it when `input` is reused (a read buffer, a pool).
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
