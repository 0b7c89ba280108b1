import { diagnoseMD3, type MD3Diagnostic } from '../formats/md3/diagnostics.js';
import type { MD3Model, MD3Surface, Vec3 } from '../formats/md3/types.js';
import { printable } from './common.js';

/** One vertex of frame 0, in file coordinates (Z up, units). */
export interface VertexSample {
  position: Vec3;
  normal: Vec3;
  st: [number, number];
}

export interface SurfaceSummary {
  name: string;
  /** Shader names as stored (backslashes and extensions kept). */
  shaders: string[];
  vertices: number;
  triangles: number;
  frames: number;
  /** The first vertices of frame 0; present only when asked for (`--vertices N`). */
  firstVertices?: VertexSample[];
}

/**
 * What `md3-toon inspect` reports about one model: with `--json`, one of these per line.
 * Non-finite numbers (a broken exporter's NaN bounds) come out as `null`, as JSON.stringify does.
 */
export interface ModelSummary {
  /** The path given on the command line; `archive.pk3:stored/name.md3` for a pk3 member. */
  file: string;
  name: string;
  frames: number;
  tags: string[];
  surfaces: SurfaceSummary[];
  /** Frame 0's stored bounds, file coordinates. */
  bounds: { min: Vec3; max: Vec3 };
  /** diagnoseMD3's findings, then (for the base model of a LOD group) diagnoseLODs's. */
  diagnostics: MD3Diagnostic[];
}

export interface SummaryOptions {
  /** How many vertices of frame 0 to list per surface; 0 lists none. */
  vertices?: number;
}

/** Defaults of {@link SummaryOptions}. */
export const SUMMARY_DEFAULTS: Required<SummaryOptions> = Object.freeze({ vertices: 0 });

/**
 * The summary of a parsed model. `lodDiagnostics` are appended after the model's own findings.
 *
 * @example
 * summarizeModel('lower.md3', parseMD3(bytes), { vertices: 2 }).surfaces[0].firstVertices;
 */
export function summarizeModel(
  file: string,
  model: MD3Model,
  options: SummaryOptions = {},
  lodDiagnostics: readonly MD3Diagnostic[] = [],
): ModelSummary {
  const { vertices } = { ...SUMMARY_DEFAULTS, ...options };
  const frame0 = model.frames[0];
  return {
    file,
    name: model.name,
    frames: model.frames.length,
    tags: [...model.tags.names],
    surfaces: model.surfaces.map((s) => summarizeSurface(s, vertices)),
    bounds: { min: [...frame0.min], max: [...frame0.max] },
    diagnostics: [...diagnoseMD3(model), ...lodDiagnostics],
  };
}

function summarizeSurface(s: MD3Surface, vertices: number): SurfaceSummary {
  const summary: SurfaceSummary = {
    name: s.name,
    shaders: s.shaders.map((sh) => sh.name),
    vertices: s.numVerts,
    triangles: s.indices.length / 3,
    frames: s.numFrames,
  };
  if (vertices > 0) {
    const count = Math.min(vertices, s.numVerts);
    summary.firstVertices = Array.from({ length: count }, (_, v) => ({
      position: [s.positions[v * 3], s.positions[v * 3 + 1], s.positions[v * 3 + 2]],
      normal: [s.normals[v * 3], s.normals[v * 3 + 1], s.normals[v * 3 + 2]],
      st: [s.st[v * 2], s.st[v * 2 + 1]],
    }));
  }
  return summary;
}

/** A base model path and its LODs' paths, in LOD order (`_1` first). */
export interface LODGroup {
  base: string;
  lods: string[];
}

const LOD_SUFFIX = /^(.*)_([1-9][0-9]*)\.md3$/i;

/**
 * Groups `NAME.md3`, `NAME_1.md3`, `NAME_2.md3`… as the engine's R_RegisterMD3 finds LODs.
 * Paths are compared as given (normalise them first); a `_N` file whose base is absent is a base
 * of its own. Every path is the base of exactly one group or a LOD of one.
 *
 * @example
 * groupLODs(['a/lower.md3', 'a/lower_1.md3']) // [{ base: 'a/lower.md3', lods: ['a/lower_1.md3'] }]
 */
export function groupLODs(paths: readonly string[]): LODGroup[] {
  const present = new Set(paths);
  const lodsOf = new Map<string, { lod: number; path: string }[]>();
  const bases: string[] = [];
  for (const path of paths) {
    const m = LOD_SUFFIX.exec(path);
    const base = m === null ? undefined : `${m[1]}.md3`;
    if (m !== null && base !== undefined && present.has(base)) {
      const list = lodsOf.get(base) ?? [];
      list.push({ lod: Number(m[2]), path });
      lodsOf.set(base, list);
    } else {
      bases.push(path);
    }
  }
  return bases.map((base) => ({
    base,
    lods: (lodsOf.get(base) ?? []).sort((a, b) => a.lod - b.lod).map((l) => l.path),
  }));
}

/** A number for people: up to three decimals, no trailing zeros. */
function num(v: number): string {
  return Number.isFinite(v) ? String(Math.round(v * 1000) / 1000) : String(v);
}

function vec(v: readonly number[]): string {
  return `(${v.map(num).join(', ')})`;
}

/**
 * The human-readable form of a summary: several lines, each ending in "\n".
 *
 * @example
 * io.stdout(formatSummary(summarizeModel('head.md3', model)));
 */
export function formatSummary(s: ModelSummary): string {
  const lines = [
    s.file,
    `  name         ${s.name === '' ? '(empty)' : s.name}`,
    `  frames       ${s.frames}`,
    `  tags         ${s.tags.length === 0 ? '(none)' : s.tags.join(', ')}`,
    `  bounds       min ${vec(s.bounds.min)} max ${vec(s.bounds.max)} (frame 0)`,
    `  surfaces     ${s.surfaces.length}`,
  ];
  s.surfaces.forEach((surface, i) => {
    lines.push(
      `    ${i} "${surface.name}": ${surface.vertices} vertices, ${surface.triangles} triangles, ${surface.frames} frames`,
    );
    const shaders = surface.shaders.length === 0 ? '(none)' : surface.shaders.join(', ');
    lines.push(`      shaders    ${shaders}`);
    surface.firstVertices?.forEach((v, j) => {
      lines.push(
        `      vertex ${j}   position ${vec(v.position)} normal ${vec(v.normal)} st ${vec(v.st)}`,
      );
    });
  });
  if (s.diagnostics.length === 0) {
    lines.push('  diagnostics  (none)');
  } else {
    lines.push(`  diagnostics  ${s.diagnostics.length}`);
    for (const d of s.diagnostics) lines.push(`    ${d.severity} ${d.code}: ${d.message}`);
  }
  return `${lines.map(printable).join('\n')}\n`;
}

/** The `--json` form of a summary: one line, ending in "\n" (JSON Lines). */
export function formatSummaryJSON(s: ModelSummary): string {
  return `${JSON.stringify(s)}\n`;
}
