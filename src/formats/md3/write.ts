import {
  HEADER,
  MAX_QPATH,
  MD3_FRAME_NAME_SIZE,
  MD3_FRAME_SIZE,
  MD3_HEADER_SIZE,
  MD3_IDENT,
  MD3_SHADER_SIZE,
  MD3_ST_SIZE,
  MD3_SURFACE_HEADER_SIZE,
  MD3_TAG_SIZE,
  MD3_VERSION,
  MD3_XYZ_NORMAL_SIZE,
  SURFACE,
  TAG,
} from './constants.js';
import { MD3Error } from './errors.js';
import { fileRecords } from './records.js';
import type { MD3Model, MD3Surface, Vec3 } from './types.js';

function invalid(message: string): MD3Error {
  return new MD3Error('INVALID_MODEL', `writeMD3: ${message}`);
}

function surfaceSize(s: MD3Surface): number {
  return (
    MD3_SURFACE_HEADER_SIZE +
    s.indices.length * 4 +
    s.shaders.length * MD3_SHADER_SIZE +
    s.numVerts * MD3_ST_SIZE +
    s.numFrames * s.numVerts * MD3_XYZ_NORMAL_SIZE
  );
}

function checkName(name: string, size: number, what: string): void {
  if (name.length >= size) throw invalid(`${what} "${name}" is longer than ${size - 1} characters`);
  for (let i = 0; i < name.length; i++) {
    const c = name.charCodeAt(i);
    if (c === 0 || c > 0xff) throw invalid(`${what} "${name}" has character ${c} at ${i}`);
  }
}

function checkModel(model: MD3Model): void {
  const numFrames = model.frames.length;
  if (numFrames < 1) throw invalid('the model has no frames');
  checkName(model.name, MAX_QPATH, 'model name');
  model.frames.forEach((f, i) => {
    checkName(f.name, MD3_FRAME_NAME_SIZE, `frame ${i} name`);
  });
  const numTags = model.tags.names.length;
  model.tags.names.forEach((n, i) => {
    checkName(n, MAX_QPATH, `tag ${i} name`);
  });
  if (model.tags.origins.length !== numFrames * numTags * 3) {
    throw invalid(
      `tags.origins has ${model.tags.origins.length} floats, expected ${numFrames * numTags * 3}`,
    );
  }
  if (model.tags.axes.length !== numFrames * numTags * 9) {
    throw invalid(
      `tags.axes has ${model.tags.axes.length} floats, expected ${numFrames * numTags * 9}`,
    );
  }
  model.surfaces.forEach((s, i) => {
    const label = `surface ${i} "${s.name}"`;
    checkName(s.name, MAX_QPATH, `${label}: name`);
    s.shaders.forEach((sh, j) => {
      checkName(sh.name, MAX_QPATH, `${label}: shader ${j}`);
    });
    if (s.numFrames !== numFrames) {
      throw invalid(`${label}: numFrames is ${s.numFrames}, the model has ${numFrames} frames`);
    }
    const count = s.numFrames * s.numVerts;
    // A parsed surface nobody changed writes its records back: int16 by construction.
    const records = fileRecords(s);
    if (records !== undefined) {
      if (records.length !== count * 4) {
        throw invalid(`${label}: ${records.length / 4} vertex records, expected ${count}`);
      }
    } else checkFrames(s, label, count);
    if (s.st.length !== s.numVerts * 2) {
      throw invalid(`${label}: st has ${s.st.length} floats, expected ${s.numVerts * 2}`);
    }
    if (s.indices.length % 3 !== 0) throw invalid(`${label}: indices is not a multiple of 3`);
    for (let k = 0; k < s.indices.length; k++) {
      if (s.indices[k] >= s.numVerts) {
        throw invalid(
          `${label}: triangle ${Math.floor(k / 3)} has index ${s.indices[k]}, numVerts is ${s.numVerts}`,
        );
      }
    }
  });
}

/** Throws unless a surface's float positions and codes fit the format. */
function checkFrames(s: MD3Surface, label: string, count: number): void {
  // Read once: on a parsed surface these are accessors.
  const positions = s.positions;
  if (positions.length !== count * 3) {
    throw invalid(`${label}: positions has ${s.positions.length} floats, expected ${count * 3}`);
  }
  if (s.packedNormals.length !== count) {
    throw invalid(`${label}: packedNormals has ${s.packedNormals.length} codes, expected ${count}`);
  }
  for (let k = 0; k < positions.length; k++) {
    const q = Math.round(positions[k] * 64);
    if (!(q >= -32768 && q <= 32767)) {
      const v = Math.floor(k / 3) % s.numVerts;
      const f = Math.floor(k / 3 / s.numVerts);
      throw invalid(`${label}: vertex ${v} of frame ${f} is outside the int16 range (+-512 units)`);
    }
  }
}

class Writer {
  readonly bytes: Uint8Array;
  readonly view: DataView;

  constructor(size: number) {
    this.bytes = new Uint8Array(size);
    this.view = new DataView(this.bytes.buffer);
  }

  i32(offset: number, value: number): void {
    this.view.setInt32(offset, value, true);
  }

  f32(offset: number, value: number): void {
    this.view.setFloat32(offset, value, true);
  }

  vec3(offset: number, v: Vec3): void {
    this.f32(offset, v[0]);
    this.f32(offset + 4, v[1]);
    this.f32(offset + 8, v[2]);
  }

  /** Writes `name` NUL-padded, or the raw field when it still holds the same name. */
  string(offset: number, name: string, field?: Uint8Array): void {
    if (field !== undefined && field.length === MAX_QPATH && decodesTo(field, name)) {
      this.bytes.set(field, offset);
      return;
    }
    for (let i = 0; i < name.length; i++) this.bytes[offset + i] = name.charCodeAt(i);
  }
}

function decodesTo(field: Uint8Array, name: string): boolean {
  for (let i = 0; i < name.length; i++) if (field[i] !== name.charCodeAt(i)) return false;
  return field[name.length] === 0;
}

/**
 * Writes a model as an MD3 file in the canonical layout (header, frames, tags, then each
 * surface: header, triangles, shaders, texture coordinates, vertices), the layout the Quake 3
 * tools write. Positions are rounded to 1/64 units; normals are written from `packedNormals`
 * (use {@link encodeNormal} to make them). Throws {@link MD3Error} `INVALID_MODEL` on
 * inconsistent input.
 *
 * @example
 * const bytes = writeMD3(parseMD3(original)); // same bytes for a canonical file
 */
export function writeMD3(model: MD3Model): Uint8Array {
  checkModel(model);
  const numFrames = model.frames.length;
  const numTags = model.tags.names.length;
  const ofsFrames = MD3_HEADER_SIZE;
  const ofsTags = ofsFrames + numFrames * MD3_FRAME_SIZE;
  const ofsSurfaces = ofsTags + numFrames * numTags * MD3_TAG_SIZE;
  let ofsEnd = ofsSurfaces;
  for (const s of model.surfaces) ofsEnd += surfaceSize(s);

  const w = new Writer(ofsEnd);
  w.i32(HEADER.ident, MD3_IDENT);
  w.i32(HEADER.version, MD3_VERSION);
  w.string(HEADER.name, model.name);
  w.i32(HEADER.flags, model.flags);
  w.i32(HEADER.numFrames, numFrames);
  w.i32(HEADER.numTags, numTags);
  w.i32(HEADER.numSurfaces, model.surfaces.length);
  w.i32(HEADER.numSkins, model.numSkins);
  w.i32(HEADER.ofsFrames, ofsFrames);
  w.i32(HEADER.ofsTags, ofsTags);
  w.i32(HEADER.ofsSurfaces, ofsSurfaces);
  w.i32(HEADER.ofsEnd, ofsEnd);

  model.frames.forEach((f, i) => {
    const o = ofsFrames + i * MD3_FRAME_SIZE;
    w.vec3(o, f.min);
    w.vec3(o + 12, f.max);
    w.vec3(o + 24, f.localOrigin);
    w.f32(o + 36, f.radius);
    w.string(o + 40, f.name);
  });

  const { names, origins, axes } = model.tags;
  for (let i = 0; i < numFrames * numTags; i++) {
    const o = ofsTags + i * MD3_TAG_SIZE;
    w.string(o + TAG.name, names[i % numTags]);
    for (let k = 0; k < 3; k++) w.f32(o + TAG.origin + k * 4, origins[i * 3 + k]);
    for (let k = 0; k < 9; k++) w.f32(o + TAG.axis + k * 4, axes[i * 9 + k]);
  }

  let at = ofsSurfaces;
  for (const s of model.surfaces) {
    writeSurface(w, at, s);
    at += surfaceSize(s);
  }
  return w.bytes;
}

function writeSurface(w: Writer, at: number, s: MD3Surface): void {
  const ofsTriangles = MD3_SURFACE_HEADER_SIZE;
  const ofsShaders = ofsTriangles + s.indices.length * 4;
  const ofsSt = ofsShaders + s.shaders.length * MD3_SHADER_SIZE;
  const ofsXyz = ofsSt + s.numVerts * MD3_ST_SIZE;
  w.i32(at + SURFACE.ident, MD3_IDENT);
  w.string(at + SURFACE.name, s.name);
  w.i32(at + SURFACE.flags, s.flags);
  w.i32(at + SURFACE.numFrames, s.numFrames);
  w.i32(at + SURFACE.numShaders, s.shaders.length);
  w.i32(at + SURFACE.numVerts, s.numVerts);
  w.i32(at + SURFACE.numTriangles, s.indices.length / 3);
  w.i32(at + SURFACE.ofsTriangles, ofsTriangles);
  w.i32(at + SURFACE.ofsShaders, ofsShaders);
  w.i32(at + SURFACE.ofsSt, ofsSt);
  w.i32(at + SURFACE.ofsXyzNormals, ofsXyz);
  w.i32(at + SURFACE.ofsEnd, surfaceSize(s));

  for (let k = 0; k < s.indices.length; k++) w.i32(at + ofsTriangles + k * 4, s.indices[k]);
  s.shaders.forEach((sh, j) => {
    const o = at + ofsShaders + j * MD3_SHADER_SIZE;
    w.string(o, sh.name, sh.nameField);
    w.i32(o + MAX_QPATH, sh.index);
  });
  for (let k = 0; k < s.st.length; k++) w.f32(at + ofsSt + k * 4, s.st[k]);
  const count = s.numFrames * s.numVerts;
  const view = w.view;
  const records = fileRecords(s);
  if (records !== undefined) {
    for (let i = 0; i < count * 4; i++) view.setInt16(at + ofsXyz + i * 2, records[i], true);
    return;
  }
  const { positions, packedNormals } = s;
  for (let v = 0; v < count; v++) {
    const o = at + ofsXyz + v * MD3_XYZ_NORMAL_SIZE;
    view.setInt16(o, Math.round(positions[v * 3] * 64), true);
    view.setInt16(o + 2, Math.round(positions[v * 3 + 1] * 64), true);
    view.setInt16(o + 4, Math.round(positions[v * 3 + 2] * 64), true);
    view.setUint16(o + 6, packedNormals[v], true);
  }
}
