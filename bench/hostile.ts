/**
 * Issue 14's hostile content, each case in its own plain `node` process (bench/hostile-case.ts,
 * the built library from dist/), with the default budgets (`after`, as users run it) and with
 * every budget lifted (`before`: what the same content cost before the budgets). Reports the
 * median time of what each case measures (fixture building left out) and the median peak RSS.
 */
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { median } from './stats.js';

interface CaseResult {
  ms: number;
  maxRssMB: number;
  outcome: string;
}

/** The cases, and the modes each runs in. */
export const HOSTILE_CASES: Record<string, readonly string[]> = {
  /** 60 surfaces, each its own 4096x4096 RLE TGA, in a 66 kB pk3. */
  textures60: ['after', 'before'],
  /** The same with 32 surfaces, within the format's maxima. */
  textures: ['after', 'before'],
  /** A 256 MB frames-only MD3, 250 kB in its pk3. */
  frames: ['after', 'before'],
  /** 4096 shader scripts of 2000 definitions each. */
  shaders: ['after', 'before'],
  /** A 200 MB entry with a bad CRC read ten times (`one`: read once). */
  badcrc: ['after', 'one'],
  /** parseSkin of 2e8 newlines and a NUL (before: out of memory). */
  skin: ['after'],
  /** The largest content the default budgets let through: a 32 MB model and 32 Mi pixels. */
  worst: ['after'],
};

const CASE = fileURLToPath(new URL('./hostile-case.ts', import.meta.url));

function runCase(name: string, mode: string): CaseResult {
  // Plain node, without the allocator settings npm run bench gives its own process.
  const env = { ...process.env };
  for (const k of ['MALLOC_MMAP_THRESHOLD_', 'MALLOC_TRIM_THRESHOLD_', 'MALLOC_TOP_PAD_']) {
    delete env[k];
  }
  const child = spawnSync(process.execPath, ['--import', 'tsx', CASE, name, mode], {
    encoding: 'utf8',
    env,
    maxBuffer: 1 << 20,
  });
  if (child.status !== 0) {
    throw new Error(`hostile ${name} ${mode}: exit ${child.status}\n${child.stderr.slice(-2000)}`);
  }
  return JSON.parse(child.stdout.trim().split('\n').pop() ?? '{}') as CaseResult;
}

export function runHostileBenchmark(
  options: {
    runs?: number;
    only?: readonly string[];
    /** Only the way users run it, default budgets (`after`): a smoke run's quick check. */
    afterOnly?: boolean;
  } = {},
) {
  const runs = options.runs ?? 3;
  const out: Record<string, Record<string, { ms: number; maxRssMB: number; outcome: string }>> = {};
  for (const [name, modes] of Object.entries(HOSTILE_CASES)) {
    if (options.only && !options.only.includes(name)) continue;
    out[name] = {};
    for (const mode of modes) {
      if (options.afterOnly && mode !== 'after') continue;
      const results = Array.from({ length: runs }, () => runCase(name, mode));
      out[name][mode] = {
        ms: median(results.map((r) => r.ms)),
        maxRssMB: median(results.map((r) => r.maxRssMB)),
        outcome: results[0].outcome,
      };
    }
  }
  return { runs, cases: out };
}
