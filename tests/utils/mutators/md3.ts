/**
 * Structure-aware mutations of MD3 files: every header and surface header field set to an
 * extreme, an engine limit or a neighbour's value; offsets and counts swapped; counts lowered
 * consistently (so the file still parses, with less in it); cuts at field and block boundaries,
 * with or without ofsEnd following the cut; and corrupted frames, tags, names, shader indices,
 * triangles, texture coordinates and vertices.
 */
import {
  FRAME,
  HEADER,
  MD3_FRAME_SIZE,
  MD3_HEADER_SIZE,
  MD3_MAX_FRAMES,
  MD3_MAX_SHADERS,
  MD3_MAX_SURFACES,
  MD3_MAX_TAGS,
  MD3_MAX_TRIANGLES,
  MD3_MAX_VERTS,
  MD3_SHADER_SIZE,
  MD3_SURFACE_HEADER_SIZE,
  MD3_TAG_SIZE,
  SURFACE,
  TAG,
} from '../../../src/formats/md3/constants.js';
import type { Random } from '../fuzz.js';
import {
  type Cut,
  type Field,
  fillRange,
  flipBits,
  type Layout,
  type Log,
  type Mutation,
  mutateSteps,
  randomRun,
  readField,
  setField,
  swapFields,
  truncateAtBoundary,
  writeField,
} from './bytes.js';

/** Where a surface's parts lie, as its header says (absolute offsets). */
interface SurfaceLayout {
  readonly index: number;
  readonly at: number;
  readonly fields: Record<keyof typeof SURFACE, Field>;
  readonly numFrames: number;
  readonly numShaders: number;
  readonly numVerts: number;
  readonly numTriangles: number;
  readonly triangles: number;
  readonly shaders: number;
  readonly st: number;
  readonly xyz: number;
  readonly end: number;
}

export interface MD3Layout extends Layout {
  readonly header: Record<keyof typeof HEADER, Field>;
  readonly numFrames: number;
  readonly numTags: number;
  readonly ofsFrames: number;
  readonly ofsTags: number;
  readonly surfaces: readonly SurfaceLayout[];
  /** Fixed-size string fields: [offset, size, name]. */
  readonly strings: readonly (readonly [number, number, string])[];
}

const MAX_LAYOUT_SURFACES = 64;

/** Engine limits and structure sizes, and counts whose products with a structure size overflow. */
const MD3_VALUES = [
  MD3_MAX_FRAMES,
  MD3_MAX_FRAMES + 1,
  MD3_MAX_SURFACES,
  MD3_MAX_SURFACES + 1,
  MD3_MAX_VERTS,
  MD3_MAX_VERTS + 1,
  MD3_MAX_TRIANGLES,
  MD3_MAX_TRIANGLES + 1,
  MD3_MAX_TAGS,
  MD3_MAX_TAGS + 1,
  MD3_MAX_SHADERS,
  MD3_MAX_SHADERS + 1,
  1000,
  1001,
  2000,
  2001,
  MD3_HEADER_SIZE,
  MD3_FRAME_SIZE,
  MD3_TAG_SIZE,
  MD3_SHADER_SIZE,
  12,
  8,
  0x1000000,
  0x2000000,
  0x20000000,
  0x3fffffff,
  38347923, // 0x7fffffff / 56 + 1
  19173962, // 0x7fffffff / 112 + 1
];

function i32(name: string, offset: number): Field {
  return { name, offset, size: 4, signed: true };
}

/** Reads the layout of an MD3 as far as its header and surface chain make sense. */
export function md3Layout(bytes: Uint8Array): MD3Layout {
  const ok = bytes.length >= MD3_HEADER_SIZE;
  const header = Object.fromEntries(
    Object.entries(HEADER).map(([k, o]) => [k, i32(`header.${k}`, o)]),
  ) as Record<keyof typeof HEADER, Field>;
  const get = (f: Field) => (ok ? readField(bytes, f) : 0);
  const numFrames = get(header.numFrames);
  const numTags = get(header.numTags);
  const ofsFrames = get(header.ofsFrames);
  const ofsTags = get(header.ofsTags);
  const fields: Field[] = Object.values(header).filter((f) => f.name !== 'header.name');
  const headerOffsets = [header.ofsFrames, header.ofsTags, header.ofsSurfaces, header.ofsEnd];
  const headerCounts = [header.numFrames, header.numTags, header.numSurfaces, header.numSkins];
  const groups: Field[][] = [headerOffsets, headerCounts];
  const allOffsets: Field[] = [...headerOffsets];
  const cuts: Cut[] = [{ at: MD3_HEADER_SIZE, name: 'end of header' }];
  const strings: [number, number, string][] = [[HEADER.name, 64, 'header.name']];
  const frameCount = Math.max(0, Math.min(numFrames, 64));
  for (let f = 0; f < frameCount; f++) {
    const o = ofsFrames + f * MD3_FRAME_SIZE;
    cuts.push({ at: o, name: `frame ${f}` });
    strings.push([o + FRAME.name, 16, `frame ${f}.name`]);
  }
  cuts.push({ at: ofsFrames + numFrames * MD3_FRAME_SIZE, name: 'end of frames' });
  const tagCount = Math.max(0, Math.min(numFrames * numTags, 64));
  for (let t = 0; t < tagCount; t++) {
    const o = ofsTags + t * MD3_TAG_SIZE;
    cuts.push({ at: o, name: `tag ${t}` });
    strings.push([o + TAG.name, 64, `tag ${t}.name`]);
  }
  cuts.push({ at: ofsTags + numFrames * numTags * MD3_TAG_SIZE, name: 'end of tags' });

  const surfaces: SurfaceLayout[] = [];
  let at = get(header.ofsSurfaces);
  const numSurfaces = Math.min(get(header.numSurfaces), MAX_LAYOUT_SURFACES);
  for (let s = 0; s < numSurfaces && at >= 0 && at + MD3_SURFACE_HEADER_SIZE <= bytes.length; s++) {
    const sf = Object.fromEntries(
      Object.entries(SURFACE).map(([k, o]) => [k, i32(`surface ${s}.${k}`, at + o)]),
    ) as Record<keyof typeof SURFACE, Field>;
    const v = (f: Field) => readField(bytes, f);
    const layout: SurfaceLayout = {
      index: s,
      at,
      fields: sf,
      numFrames: v(sf.numFrames),
      numShaders: v(sf.numShaders),
      numVerts: v(sf.numVerts),
      numTriangles: v(sf.numTriangles),
      triangles: at + v(sf.ofsTriangles),
      shaders: at + v(sf.ofsShaders),
      st: at + v(sf.ofsSt),
      xyz: at + v(sf.ofsXyzNormals),
      end: at + v(sf.ofsEnd),
    };
    surfaces.push(layout);
    fields.push(...Object.values(sf).filter((f) => !f.name.endsWith('.name')));
    const offsets = [sf.ofsTriangles, sf.ofsShaders, sf.ofsSt, sf.ofsXyzNormals, sf.ofsEnd];
    groups.push(offsets, [sf.numFrames, sf.numShaders, sf.numVerts, sf.numTriangles]);
    allOffsets.push(...offsets);
    strings.push([at + SURFACE.name, 64, `surface ${s}.name`]);
    const n = `surface ${s}`;
    cuts.push(
      { at, name: `${n} start` },
      { at: at + MD3_SURFACE_HEADER_SIZE, name: `${n} header end` },
      { at: layout.triangles, name: `${n} triangles` },
      { at: layout.triangles + layout.numTriangles * 12, name: `${n} triangles end` },
      { at: layout.shaders, name: `${n} shaders` },
      { at: layout.shaders + layout.numShaders * MD3_SHADER_SIZE, name: `${n} shaders end` },
      { at: layout.st, name: `${n} st` },
      { at: layout.st + layout.numVerts * 8, name: `${n} st end` },
      { at: layout.xyz, name: `${n} vertices` },
      { at: layout.end, name: `${n} end` },
    );
    for (let f = 1; f < Math.min(layout.numFrames, 8); f++) {
      cuts.push({ at: layout.xyz + f * layout.numVerts * 8, name: `${n} vertices of frame ${f}` });
    }
    for (let k = 0; k < Math.min(layout.numShaders, 8); k++) {
      const o = layout.shaders + k * MD3_SHADER_SIZE;
      fields.push(i32(`surface ${s}.shader ${k}.index`, o + 64));
      strings.push([o, 64, `surface ${s}.shader ${k}.name`]);
    }
    const step = readField(bytes, sf.ofsEnd);
    if (step <= 0) break;
    at += step;
  }
  groups.push(allOffsets);
  return {
    fields,
    groups,
    cuts,
    header,
    numFrames,
    numTags,
    ofsFrames,
    ofsTags,
    surfaces,
    strings,
  };
}

const SPECIAL_FLOATS = [
  Number.NaN,
  Number.POSITIVE_INFINITY,
  Number.NEGATIVE_INFINITY,
  -0,
  0,
  1e38,
  -3.4028234663852886e38,
  1.4e-45,
  1e-40,
  65536,
];

function setFloat(bytes: Uint8Array, at: number, value: number): boolean {
  if (at < 0 || at + 4 > bytes.length) return false;
  new DataView(bytes.buffer, bytes.byteOffset).setFloat32(at, value, true);
  return true;
}

/** Frame bounds, radius and origin, tag origins and axes, texture coordinates: special floats. */
function corruptFloats(bytes: Uint8Array, layout: MD3Layout, r: Random, log: Log): void {
  const value = r.pick(SPECIAL_FLOATS);
  const kind = r.int(3);
  if (kind === 0 && layout.numFrames > 0) {
    const f = r.int(Math.min(layout.numFrames, 64));
    const word = r.int(10);
    if (setFloat(bytes, layout.ofsFrames + f * MD3_FRAME_SIZE + word * 4, value)) {
      log.push(`frame ${f} float ${word} = ${value}`);
    }
  } else if (kind === 1 && layout.numTags > 0) {
    const t = r.int(Math.min(layout.numFrames * layout.numTags, 64));
    const o = layout.ofsTags + t * MD3_TAG_SIZE + TAG.origin;
    if (r.chance(0.3)) {
      // A zero axis row: lerpTag's normalisation must leave it zero, not divide by it.
      const row = r.int(3);
      for (let k = 0; k < 3; k++) setFloat(bytes, o + 12 + row * 12 + k * 4, 0);
      log.push(`tag ${t} axis row ${row} = 0`);
    } else {
      const word = r.int(12);
      if (setFloat(bytes, o + word * 4, value)) log.push(`tag ${t} float ${word} = ${value}`);
    }
  } else if (layout.surfaces.length > 0) {
    const s = r.pick(layout.surfaces);
    const k = r.int(Math.max(1, Math.min(s.numVerts * 2, 4096)));
    if (setFloat(bytes, s.st + k * 4, value)) log.push(`surface ${s.index} st ${k} = ${value}`);
  }
}

/** A name field with no NUL, high bytes, empty, or a "tag_"-like name. */
function corruptString(bytes: Uint8Array, layout: MD3Layout, r: Random, log: Log): void {
  const [at, size, name] = r.pick(layout.strings);
  const kind = r.int(4);
  if (kind === 0) fillRange(bytes, at, size, 0x41, log, `${name} (no NUL)`);
  else if (kind === 1)
    fillRange(bytes, at, r.range(1, size - 1), 0xe9, log, `${name} (high bytes)`);
  else if (kind === 2) fillRange(bytes, at, size, 0, log, `${name} (empty)`);
  else {
    const text = r.pick(['tag_torso', 'h_head_1', 'u_torso', '\\', 'models/players/x/y.tga']);
    for (let i = 0; i < size && at + i < bytes.length; i++) {
      bytes[at + i] = i < text.length ? text.charCodeAt(i) : 0;
    }
    log.push(`${name} = "${text}"`);
  }
}

/** Triangle indices: out of range, degenerate, duplicated (non-manifold) or reversed. */
function corruptTriangles(bytes: Uint8Array, layout: MD3Layout, r: Random, log: Log): void {
  const s = layout.surfaces.length > 0 ? r.pick(layout.surfaces) : undefined;
  if (s === undefined || s.numTriangles <= 0) return;
  const n = Math.min(s.numTriangles, 1 << 16);
  const t = r.int(n);
  const corner = (tri: number, k: number): Field =>
    i32(`surface ${s.index}.triangle ${tri}[${k}]`, s.triangles + tri * 12 + k * 4);
  const kind = r.int(5);
  if (kind === 0) {
    const f = corner(t, r.int(3));
    const value = r.pick([-1, s.numVerts, s.numVerts - 1, 0, 0x7fffffff, -0x80000000]);
    writeField(bytes, f, value);
    log.push(`${f.name} = ${value}`);
  } else if (kind === 1) {
    const a = readField(bytes, corner(t, 0));
    writeField(bytes, corner(t, 1), a);
    if (r.chance(0.5)) writeField(bytes, corner(t, 2), a);
    log.push(`surface ${s.index}.triangle ${t} made degenerate`);
  } else if (kind === 2 && n > 1) {
    const u = r.int(n);
    for (let k = 0; k < 3; k++) writeField(bytes, corner(u, k), readField(bytes, corner(t, k)));
    log.push(`surface ${s.index}.triangle ${u} = triangle ${t}`);
  } else if (kind === 3) {
    const b = readField(bytes, corner(t, 1));
    writeField(bytes, corner(t, 1), readField(bytes, corner(t, 2)));
    writeField(bytes, corner(t, 2), b);
    log.push(`surface ${s.index}.triangle ${t} reversed`);
  } else {
    const f = corner(t, r.int(3));
    const value = r.int(Math.max(1, s.numVerts));
    writeField(bytes, f, value);
    log.push(`${f.name} = ${value}`);
  }
}

/** Vertex positions at int16 extremes, collapsed onto another vertex, or random normal codes. */
function corruptVertices(bytes: Uint8Array, layout: MD3Layout, r: Random, log: Log): void {
  const s = layout.surfaces.length > 0 ? r.pick(layout.surfaces) : undefined;
  if (s === undefined || s.numVerts <= 0 || s.numFrames <= 0) return;
  const frames = Math.min(s.numFrames, 1024);
  const verts = Math.min(s.numVerts, 1 << 16);
  const v = r.int(verts);
  const f = r.int(frames);
  const at = s.xyz + (f * s.numVerts + v) * 8;
  const kind = r.int(4);
  const short = (o: number, value: number, what: string) =>
    writeField(bytes, { name: what, offset: o, size: 2, signed: true }, value);
  if (kind === 0) {
    const k = r.int(3);
    const value = r.pick([0x7fff, -0x8000, 0, -1]);
    short(at + k * 2, value, '');
    log.push(`surface ${s.index} frame ${f} vertex ${v} coordinate ${k} = ${value}`);
  } else if (kind === 1) {
    // Collapse onto another vertex in every frame: a weld, and maybe zero-area triangles.
    const w = r.int(verts);
    for (let g = 0; g < frames; g++) {
      const from = s.xyz + (g * s.numVerts + w) * 8;
      const to = s.xyz + (g * s.numVerts + v) * 8;
      if (from + 6 <= bytes.length && to + 6 <= bytes.length) {
        bytes.copyWithin(to, from, from + 6);
      }
    }
    log.push(`surface ${s.index} vertex ${v} moved onto vertex ${w} in every frame`);
  } else if (kind === 2) {
    // Every vertex of one frame at one point: all its triangles have zero area.
    for (let w = 0; w < verts; w++) {
      const o = s.xyz + (f * s.numVerts + w) * 8;
      if (o + 6 <= bytes.length) bytes.fill(0, o, o + 6);
    }
    log.push(`surface ${s.index} frame ${f}: every vertex at the origin`);
  } else {
    const code = r.int(0x10000);
    writeField(bytes, { name: '', offset: at + 6, size: 2 }, code);
    log.push(`surface ${s.index} frame ${f} vertex ${v} normal = 0x${code.toString(16)}`);
  }
}

/**
 * Lowers a count consistently, so that the file still parses with less in it: numFrames in the
 * header and every surface, numSurfaces, numTags, or one surface's numTriangles or numShaders.
 */
function shrinkCount(bytes: Uint8Array, layout: MD3Layout, r: Random, log: Log): void {
  const kind = r.int(5);
  if (kind === 0 && layout.numFrames > 1) {
    const n = r.range(1, layout.numFrames - 1);
    writeField(bytes, layout.header.numFrames, n);
    for (const s of layout.surfaces) writeField(bytes, s.fields.numFrames, n);
    log.push(`numFrames = ${n} in the header and every surface (was ${layout.numFrames})`);
  } else if (kind === 1 && layout.surfaces.length > 0) {
    const n = r.int(layout.surfaces.length);
    writeField(bytes, layout.header.numSurfaces, n);
    log.push(`header.numSurfaces = ${n} (was ${layout.surfaces.length})`);
  } else if (kind === 2 && layout.numTags > 0) {
    const n = r.int(layout.numTags);
    writeField(bytes, layout.header.numTags, n);
    log.push(`header.numTags = ${n} (was ${layout.numTags})`);
  } else if (layout.surfaces.length > 0) {
    const s = r.pick(layout.surfaces);
    const f = kind === 3 ? s.fields.numTriangles : s.fields.numShaders;
    const old = readField(bytes, f);
    const n = r.int(Math.max(1, old));
    writeField(bytes, f, n);
    log.push(`${f.name} = ${n} (was ${old})`);
  }
}

/** Cuts the file at a boundary and sets ofsEnd to match, so the cut is past the header check. */
function truncateWithOfsEnd(bytes: Uint8Array, layout: MD3Layout, r: Random, log: Log): Uint8Array {
  const cut = truncateAtBoundary(bytes, layout, r, log);
  writeField(cut, layout.header.ofsEnd, cut.length);
  log.push(`header.ofsEnd = ${cut.length}`);
  return cut;
}

/** Moves ofsEnd before the end (the bytes after it are not the model's) without cutting. */
function shortOfsEnd(bytes: Uint8Array, layout: MD3Layout, r: Random, log: Log): void {
  const cuts = layout.cuts.filter((c) => c.at >= MD3_HEADER_SIZE && c.at <= bytes.length);
  if (cuts.length === 0) return;
  const cut = r.pick(cuts);
  writeField(bytes, layout.header.ofsEnd, cut.at);
  log.push(`header.ofsEnd = ${cut.at} (${cut.name})`);
}

const OPS: readonly (readonly [number, Mutation<MD3Layout>])[] = [
  [25, (b, l, r, log) => void setField(b, l, r, log, MD3_VALUES)],
  [10, (b, l, r, log) => void swapFields(b, l, r, log)],
  [10, (b, l, r, log) => void shrinkCount(b, l, r, log)],
  [6, (b, l, r, log) => truncateWithOfsEnd(b, l, r, log)],
  [6, (b, l, r, log) => truncateAtBoundary(b, l, r, log)],
  [3, (b, l, r, log) => void shortOfsEnd(b, l, r, log)],
  [7, (b, l, r, log) => void corruptString(b, l, r, log)],
  [10, (b, l, r, log) => void corruptFloats(b, l, r, log)],
  [10, (b, l, r, log) => void corruptTriangles(b, l, r, log)],
  [8, (b, l, r, log) => void corruptVertices(b, l, r, log)],
  [3, (b, _l, r, log) => void flipBits(b, r, log)],
  [2, (b, _l, r, log) => void randomRun(b, r, log)],
];

/** One to four MD3 mutations of a copy of `source`, mostly one. */
export function mutateMD3(source: Uint8Array, r: Random, log: Log): Uint8Array {
  return mutateSteps(source, r, log, md3Layout, OPS, 4);
}
