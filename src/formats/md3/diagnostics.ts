import {
  ENGINE_MAX_SURFACE_TRIANGLES,
  ENGINE_MAX_SURFACE_VERTS,
  MD3_MAX_FRAMES,
  MD3_MAX_LODS,
  MD3_MAX_SHADERS,
  MD3_MAX_SURFACES,
  MD3_MAX_TAGS,
  MD3_MAX_TRIANGLES,
  MD3_MAX_VERTS,
} from './constants.js';
import type { MD3Model } from './types.js';

/** `warning`: the engine refuses or mis-draws it; `info`: legal but worth knowing. */
export type MD3DiagnosticSeverity = 'warning' | 'info';

export type MD3DiagnosticCode =
  | 'ENGINE_VERTEX_LIMIT'
  | 'ENGINE_TRIANGLE_LIMIT'
  | 'FORMAT_LIMIT'
  | 'NO_SURFACES'
  | 'EMPTY_SURFACE'
  | 'NO_SHADERS'
  | 'TAG_AXIS_NOT_UNIT'
  | 'DEGENERATE_TRIANGLES'
  | 'NON_FINITE'
  | 'DUPLICATE_SURFACE_NAME'
  | 'LOD_FRAME_COUNT'
  | 'LOD_SURFACES'
  | 'LOD_TAGS'
  | 'TOO_MANY_LODS';

/** A finding about a file that loads but may misbehave. */
export interface MD3Diagnostic {
  severity: MD3DiagnosticSeverity;
  code: MD3DiagnosticCode;
  message: string;
}

/** How far a tag axis row's length may be from 1. */
const UNIT_TOLERANCE = 1e-3;

function label(model: MD3Model, i: number): string {
  return `surface ${i} "${model.surfaces[i].name}"`;
}

/**
 * Checks a parsed model against the engine's real limits and for data that draws wrongly.
 * One diagnostic per finding and place (not one per triangle).
 */
export function diagnoseMD3(model: MD3Model): MD3Diagnostic[] {
  const out: MD3Diagnostic[] = [];
  const add = (severity: MD3DiagnosticSeverity, code: MD3DiagnosticCode, message: string) => {
    out.push({ severity, code, message });
  };
  const numFrames = model.frames.length;
  const numTags = model.tags.names.length;

  if (model.surfaces.length === 0)
    add('warning', 'NO_SURFACES', 'the model has no surfaces: nothing is drawn');
  const limits: [number, number, string][] = [
    [numFrames, MD3_MAX_FRAMES, 'frames'],
    [numTags, MD3_MAX_TAGS, 'tags'],
    [model.surfaces.length, MD3_MAX_SURFACES, 'surfaces'],
  ];
  for (const [n, max, what] of limits) {
    if (n > max)
      add(
        'warning',
        'FORMAT_LIMIT',
        `${n} ${what}, over the format's maximum of ${max} (qfiles.h)`,
      );
  }

  const names = new Map<string, number>();
  model.surfaces.forEach((s, i) => {
    const where = label(model, i);
    const numTriangles = s.indices.length / 3;
    if (s.numVerts >= ENGINE_MAX_SURFACE_VERTS) {
      add(
        'warning',
        'ENGINE_VERTEX_LIMIT',
        `${where}: ${s.numVerts} vertices; Quake 3 refuses a surface with ${ENGINE_MAX_SURFACE_VERTS} or more (SHADER_MAX_VERTEXES)`,
      );
    }
    if (numTriangles >= ENGINE_MAX_SURFACE_TRIANGLES) {
      add(
        'warning',
        'ENGINE_TRIANGLE_LIMIT',
        `${where}: ${numTriangles} triangles; Quake 3 refuses a surface with ${ENGINE_MAX_SURFACE_TRIANGLES} or more (SHADER_MAX_INDEXES)`,
      );
    }
    if (s.numVerts > MD3_MAX_VERTS)
      add(
        'warning',
        'FORMAT_LIMIT',
        `${where}: ${s.numVerts} vertices, over the format's maximum of ${MD3_MAX_VERTS}`,
      );
    if (numTriangles > MD3_MAX_TRIANGLES)
      add(
        'warning',
        'FORMAT_LIMIT',
        `${where}: ${numTriangles} triangles, over the format's maximum of ${MD3_MAX_TRIANGLES}`,
      );
    if (s.shaders.length > MD3_MAX_SHADERS)
      add(
        'warning',
        'FORMAT_LIMIT',
        `${where}: ${s.shaders.length} shaders, over the format's maximum of ${MD3_MAX_SHADERS}`,
      );
    if (s.numVerts === 0 || numTriangles === 0)
      add(
        'info',
        'EMPTY_SURFACE',
        `${where}: ${s.numVerts} vertices and ${numTriangles} triangles: nothing to draw`,
      );
    if (s.shaders.length === 0)
      add('info', 'NO_SHADERS', `${where}: no shaders; it needs a skin to be textured`);

    const key = s.name.toLowerCase();
    const first = names.get(key);
    if (first !== undefined) {
      add(
        'warning',
        'DUPLICATE_SURFACE_NAME',
        `${where}: same name as surface ${first}; a skin cannot tell them apart`,
      );
    } else {
      names.set(key, i);
    }

    const degenerate = countDegenerate(s.indices, s.positions);
    if (degenerate.count > 0) {
      add(
        'info',
        'DEGENERATE_TRIANGLES',
        `${where}: ${degenerate.count} degenerate triangle(s) in frame 0 (first: triangle ${degenerate.first})`,
      );
    }
    const bad = firstNonFinite(s.st);
    if (bad >= 0)
      add(
        'warning',
        'NON_FINITE',
        `${where}: texture coordinate of vertex ${bad >> 1} is not finite`,
      );
  });

  model.frames.forEach((f, i) => {
    const values = [...f.min, ...f.max, ...f.localOrigin, f.radius];
    if (values.some((v) => !Number.isFinite(v)))
      add(
        'warning',
        'NON_FINITE',
        `frame ${i} "${f.name}": bounds, origin or radius is not finite`,
      );
  });

  const { origins, axes } = model.tags;
  for (let t = 0; t < numTags; t++) {
    let nonUnit = -1;
    let nonFinite = -1;
    for (let f = 0; f < numFrames; f++) {
      const i = f * numTags + t;
      if (
        nonFinite < 0 &&
        (firstNonFinite(origins, i * 3, 3) >= 0 || firstNonFinite(axes, i * 9, 9) >= 0)
      )
        nonFinite = f;
      for (let row = 0; row < 3 && nonUnit < 0; row++) {
        const a = i * 9 + row * 3;
        const length = Math.hypot(axes[a], axes[a + 1], axes[a + 2]);
        if (Math.abs(length - 1) > UNIT_TOLERANCE) nonUnit = f;
      }
    }
    const where = `tag ${t} "${model.tags.names[t]}"`;
    if (nonFinite >= 0) add('warning', 'NON_FINITE', `${where}: not finite in frame ${nonFinite}`);
    else if (nonUnit >= 0)
      add(
        'warning',
        'TAG_AXIS_NOT_UNIT',
        `${where}: an axis row is not unit length in frame ${nonUnit}; attached parts are scaled`,
      );
  }
  return out;
}

function firstNonFinite(a: Float32Array, start = 0, count = a.length - start): number {
  for (let i = start; i < start + count; i++) if (!Number.isFinite(a[i])) return i;
  return -1;
}

function countDegenerate(
  indices: Uint32Array,
  positions: Float32Array,
): { count: number; first: number } {
  let count = 0;
  let first = -1;
  for (let t = 0; t < indices.length; t += 3) {
    const a = indices[t] * 3;
    const b = indices[t + 1] * 3;
    const c = indices[t + 2] * 3;
    let degenerate = a === b || b === c || a === c;
    if (!degenerate) {
      const ux = positions[b] - positions[a];
      const uy = positions[b + 1] - positions[a + 1];
      const uz = positions[b + 2] - positions[a + 2];
      const vx = positions[c] - positions[a];
      const vy = positions[c + 1] - positions[a + 1];
      const vz = positions[c + 2] - positions[a + 2];
      const cx = uy * vz - uz * vy;
      const cy = uz * vx - ux * vz;
      const cz = ux * vy - uy * vx;
      degenerate = cx === 0 && cy === 0 && cz === 0;
    }
    if (degenerate) {
      if (first < 0) first = t / 3;
      count++;
    }
  }
  return { count, first };
}

/**
 * Checks a base model against its LODs (`NAME.md3`, `NAME_1.md3`, `NAME_2.md3`): the engine
 * animates every LOD with the base model's frame numbers and reads tags from the base model.
 */
export function diagnoseLODs(base: MD3Model, lods: readonly MD3Model[]): MD3Diagnostic[] {
  const out: MD3Diagnostic[] = [];
  if (lods.length + 1 > MD3_MAX_LODS) {
    out.push({
      severity: 'warning',
      code: 'TOO_MANY_LODS',
      message: `${lods.length + 1} levels of detail; the engine loads at most ${MD3_MAX_LODS}`,
    });
  }
  lods.forEach((lod, i) => {
    const where = `LOD ${i + 1}`;
    if (lod.frames.length !== base.frames.length) {
      out.push({
        severity: 'warning',
        code: 'LOD_FRAME_COUNT',
        message: `${where}: ${lod.frames.length} frames, the base model has ${base.frames.length}; animations pop when the LOD switches`,
      });
    }
    const a = base.surfaces.map((s) => s.name.toLowerCase()).join(',');
    const b = lod.surfaces.map((s) => s.name.toLowerCase()).join(',');
    if (a !== b)
      out.push({
        severity: 'info',
        code: 'LOD_SURFACES',
        message: `${where}: surfaces [${b}] differ from the base model's [${a}]`,
      });
    if (lod.tags.names.join(',') !== base.tags.names.join(',')) {
      out.push({
        severity: 'info',
        code: 'LOD_TAGS',
        message: `${where}: tags [${lod.tags.names.join(',')}] differ from the base model's [${base.tags.names.join(',')}]; the engine uses the base model's`,
      });
    }
  });
  return out;
}
