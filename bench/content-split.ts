/**
 * Where the content benchmark's time goes: CPU profiles of lazy repetitions (Chromium's CDP
 * Profiler), each sample put in a category by the source file of its function (the page's
 * source maps) or, for the browser's own functions, by name. bench/content.ts reports the
 * medians over the profiled repetitions.
 */

/** The categories of {@link splitProfile}, in report order. */
export const SPLIT_CATEGORIES = [
  /** PK3 central directory, local headers, inflating (fflate or native), CRC-32, the VFS. */
  'inflate',
  /** Shader scripts: their checks, index and the definitions read. */
  'shaderScripts',
  /** TGA decoding, the browser's JPG and PNG decoding, average colours, texture objects. */
  'images',
  /** MD3 parsing and validation. */
  'md3',
  /** Welding, edge lists, computed normals. */
  'weldEdges',
  /** The rest of this project's three.js layer: geometry, materials, frame textures, outlines. */
  'objects',
  /** three.js itself (render lists, programs, uniforms, uploads as JS). */
  'three',
  /**
   * The browser's functions the page's JS calls, readPixels and image decoding apart: WebGL
   * calls mostly (uploads, shader sources, program checks), streams (native inflating) too.
   */
  'webgl',
  /**
   * The frame's 1-pixel readPixels: waiting for the GPU process, which compiles and links the
   * programs, builds their pipelines (SwiftShader JIT-compiles them at the first draw) and draws.
   */
  'gpuWait',
  /** Garbage collection. */
  'gc',
  /** The renderer process outside JS: V8 compiling, Blink, what no JS frame owns. */
  'native',
  /** The main thread waiting (for image decoding off the thread, for timers). */
  'idle',
  /** The rest (the benchmark's own code). */
  'other',
] as const;

export type SplitCategory = (typeof SPLIT_CATEGORIES)[number];

/** What a CDP `Profiler.stop` returns, the parts used here. */
export interface CpuProfile {
  nodes: {
    id: number;
    callFrame: { functionName: string; url: string; lineNumber: number; columnNumber: number };
  }[];
  samples?: number[];
  timeDeltas?: number[];
}

/** A script's source map: its sources and, per generated line, [column, source index] pairs. */
export interface ScriptMap {
  sources: string[];
  lines: [number, number][][];
}

const BASE64 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';

/** A source map v3's `mappings`, decoded to what {@link ScriptMap} keeps. */
export function decodeScriptMap(map: { sources: string[]; mappings: string }): ScriptMap {
  const digits = new Int8Array(128).fill(-1);
  for (let i = 0; i < BASE64.length; i++) digits[BASE64.charCodeAt(i)] = i;
  const lines: [number, number][][] = [];
  let source = 0;
  for (const line of map.mappings.split(';')) {
    const segments: [number, number][] = [];
    let column = 0;
    for (const segment of line.split(',')) {
      if (segment === '') continue;
      const fields: number[] = [];
      let value = 0;
      let shift = 0;
      for (let i = 0; i < segment.length; i++) {
        const digit = digits[segment.charCodeAt(i)];
        value += (digit & 31) << shift;
        if (digit & 32) {
          shift += 5;
        } else {
          fields.push(value & 1 ? -(value >>> 1) : value >>> 1);
          value = 0;
          shift = 0;
        }
      }
      column += fields[0];
      // Source, line, column and name are relative to the previous segment's; only the source is kept.
      if (fields.length > 1) source += fields[1];
      segments.push([column, fields.length > 1 ? source : -1]);
    }
    lines.push(segments);
  }
  return { sources: map.sources, lines };
}

function sourceAt(map: ScriptMap, line: number, column: number): string | undefined {
  const segments = map.lines[line];
  if (segments === undefined) return undefined;
  let found = -1;
  for (const [c, s] of segments) {
    if (c > column) break;
    found = s;
  }
  return found < 0 ? undefined : map.sources[found];
}

function categoryOfSource(path: string): SplitCategory {
  const p = path.replace(/\\/g, '/');
  if (p.includes('node_modules/fflate/')) return 'inflate';
  if (p.includes('node_modules/three/')) return 'three';
  if (/src\/formats\/(pk3|pk3-error|zip|inflate|crc32|vfs|mount|budget)\.ts$/.test(p)) {
    return 'inflate';
  }
  if (/src\/formats\/(shader-script\/|q3-tokens|q3\.ts|content-check|shader-path)/.test(p)) {
    return 'shaderScripts';
  }
  if (/src\/formats\/(tga|image)\.ts$|src\/three\/(textures|content)\.ts$|src\/toon\//.test(p)) {
    return 'images';
  }
  if (/src\/formats\/md3\//.test(p)) return 'md3';
  if (/src\/geometry\/(weld|edges|normals)\.ts$/.test(p)) return 'weldEdges';
  if (/src\/(three|geometry)\//.test(p)) return 'objects';
  return 'other';
}

/** The browser's own functions (no script URL) by name. */
function categoryOfNative(name: string): SplitCategory {
  if (name === '(idle)') return 'idle';
  if (name === '(garbage collector)') return 'gc';
  if (name === 'readPixels') return 'gpuWait';
  if (name === 'createImageBitmap' || name === 'getImageData' || name === 'drawImage') {
    return 'images';
  }
  if (name.startsWith('(')) return 'native';
  // WebGL2RenderingContext's methods, and what else the page's JS called into.
  return 'webgl';
}

/**
 * Milliseconds of `profile` per category: each sample's time goes to the function it was in.
 * `maps` holds the source map of each script URL; a frame of a script without one is `other`.
 */
export function splitProfile(
  profile: CpuProfile,
  maps: ReadonlyMap<string, ScriptMap>,
): Record<SplitCategory, number> {
  const split = Object.fromEntries(SPLIT_CATEGORIES.map((c) => [c, 0])) as Record<
    SplitCategory,
    number
  >;
  const categoryOf = new Map<number, SplitCategory>();
  for (const node of profile.nodes) {
    const { functionName, url, lineNumber, columnNumber } = node.callFrame;
    let category: SplitCategory;
    if (url === '') {
      category = categoryOfNative(functionName || '(anonymous)');
    } else {
      const map = maps.get(url);
      const source = map && sourceAt(map, lineNumber, columnNumber);
      category = source === undefined ? 'other' : categoryOfSource(source);
    }
    categoryOf.set(node.id, category);
  }
  const samples = profile.samples ?? [];
  const deltas = profile.timeDeltas ?? [];
  // A sample's time is the delta to the next sample (the last one's is unknown: none).
  for (let i = 0; i + 1 < samples.length; i++) {
    split[categoryOf.get(samples[i]) ?? 'other'] += (deltas[i + 1] ?? 0) / 1000;
  }
  return split;
}
