/**
 * Making and running fuzz cases, shared by the CI tests (tests/fuzz/) and `npm run fuzz`
 * (scripts/fuzz.ts). Case `index` of reader `name` under seed `seed` is always the same input,
 * so a failure replays from those three numbers alone.
 */
import { MD3ToonError } from '../../../src/formats/error.js';
import { caseSeed, Random } from '../fuzz.js';
import type { Log } from './bytes.js';
import type { Corpus } from './corpus.js';
import type { Context, Target } from './targets.js';

export interface FuzzCase {
  readonly input: Uint8Array;
  /** The corpus file and the mutations, in order. */
  readonly log: Log;
}

export function makeCase(t: Target, corpus: Corpus, seed: number, index: number): FuzzCase {
  const r = new Random(caseSeed(seed, t.name, index));
  const log: Log = [];
  const input = t.generate(corpus, r, log);
  return { input, log };
}

export type CaseResult =
  | { readonly ok: true; readonly outcome: string }
  | { readonly ok: false; readonly stage: string; readonly error: unknown };

/**
 * Runs one input through its target. `outcome` is 'accepted', or the refusal as
 * "ErrorClass:CODE", prefixed by the stage when it came after the parse.
 */
export function runCase(t: Target, input: Uint8Array, note: (key: string) => void): CaseResult {
  const ctx: Context = { stage: 'parse', note };
  try {
    t.exercise(input, ctx);
    return { ok: true, outcome: 'accepted' };
  } catch (error) {
    if (error instanceof MD3ToonError) {
      const prefix = ctx.stage === 'parse' ? '' : `${ctx.stage}:`;
      return { ok: true, outcome: `${prefix}${error.name}:${error.code}` };
    }
    return { ok: false, stage: ctx.stage, error };
  }
}

/** Counts of one reader's cases. */
export interface ReaderStats {
  cases: number;
  accepted: number;
  rejected: number;
  /** Refusals by "ErrorClass:CODE". */
  rejectedBy: Record<string, number>;
  /** What the exercises noted: entries read, nested readers' outcomes, writer refusals. */
  notes: Record<string, number>;
  slowestMs: number;
  slowestCase: number;
}

export function emptyStats(): ReaderStats {
  return {
    cases: 0,
    accepted: 0,
    rejected: 0,
    rejectedBy: {},
    notes: {},
    slowestMs: 0,
    slowestCase: -1,
  };
}

export function count(record: Record<string, number>, key: string, n = 1): void {
  record[key] = (record[key] ?? 0) + n;
}

/** Adds `b` into `a`. */
export function mergeStats(a: ReaderStats, b: ReaderStats): void {
  a.cases += b.cases;
  a.accepted += b.accepted;
  a.rejected += b.rejected;
  for (const [k, n] of Object.entries(b.rejectedBy)) count(a.rejectedBy, k, n);
  for (const [k, n] of Object.entries(b.notes)) count(a.notes, k, n);
  if (b.slowestMs > a.slowestMs) {
    a.slowestMs = b.slowestMs;
    a.slowestCase = b.slowestCase;
  }
}

/** The replay command and what the case did: the start of every failure message. */
export function caseLabel(reader: string, seed: number, index: number, log: Log): string {
  return (
    `${reader} case ${index}, FUZZ_SEED=${seed} ` +
    `(npm run fuzz -- --reader ${reader} --seed ${seed} --case ${index}): ${log.join('; ')}`
  );
}

export function errorText(error: unknown): string {
  return error instanceof Error
    ? (error.stack ?? `${error.name}: ${error.message}`)
    : String(error);
}

/** A case that failed, with everything needed to replay it. */
export class FuzzFailure extends Error {
  override readonly name = 'FuzzFailure';
  readonly reader: string;
  readonly seed: number;
  readonly index: number;
  readonly log: Log;
  readonly stage: string;
  readonly input: Uint8Array;

  constructor(
    reader: string,
    seed: number,
    index: number,
    fuzzCase: FuzzCase,
    stage: string,
    what: string,
    cause?: unknown,
  ) {
    super(`${caseLabel(reader, seed, index, fuzzCase.log)}\n  failed at ${stage}: ${what}`, {
      cause,
    });
    this.reader = reader;
    this.seed = seed;
    this.index = index;
    this.log = fuzzCase.log;
    this.stage = stage;
    this.input = fuzzCase.input;
  }
}

/**
 * Times one case; one over `maxCaseMs` is run twice more and judged by its fastest run, so a
 * garbage collection or a busy machine does not fail a case that is not itself slow.
 */
function timedCase(
  t: Target,
  input: Uint8Array,
  maxCaseMs: number,
  note: (key: string) => void,
): { result: CaseResult; ms: number } {
  let start = performance.now();
  const result = runCase(t, input, note);
  let ms = performance.now() - start;
  for (let retry = 0; retry < 2 && ms > maxCaseMs && result.ok; retry++) {
    start = performance.now();
    runCase(t, input, () => {});
    ms = Math.min(ms, performance.now() - start);
  }
  return { result, ms };
}

export interface BatchOptions {
  readonly seed: number;
  /** First case index and how many. */
  readonly from: number;
  readonly cases: number;
  readonly maxCaseMs: number;
  /** Stop early when this returns true (checked every 64 cases). */
  readonly stop?: () => boolean;
  /** Called before each case: the fuzz script's hang watch. */
  readonly onCase?: (index: number) => void;
  /** Index step between cases (workers interleave). Default 1. */
  readonly step?: number;
}

/**
 * Runs a batch of cases, counting them into `stats`; throws a {@link FuzzFailure} at the first
 * failure (the cases before it are counted).
 */
export function runBatch(
  t: Target,
  corpus: Corpus,
  options: BatchOptions,
  stats: ReaderStats = emptyStats(),
): ReaderStats {
  const note = (key: string) => count(stats.notes, key);
  const step = options.step ?? 1;
  for (let k = 0; k < options.cases; k++) {
    if (k % 64 === 0 && options.stop?.()) break;
    const index = options.from + k * step;
    options.onCase?.(index);
    const fuzzCase = makeCase(t, corpus, options.seed, index);
    const { result, ms } = timedCase(t, fuzzCase.input, options.maxCaseMs, note);
    if (!result.ok) {
      throw new FuzzFailure(
        t.name,
        options.seed,
        index,
        fuzzCase,
        result.stage,
        errorText(result.error),
        result.error,
      );
    }
    if (ms > options.maxCaseMs) {
      throw new FuzzFailure(
        t.name,
        options.seed,
        index,
        fuzzCase,
        'timing',
        `took ${ms.toFixed(1)} ms at best of 3 runs, over the ${options.maxCaseMs} ms limit`,
      );
    }
    stats.cases++;
    if (result.outcome === 'accepted') stats.accepted++;
    else {
      stats.rejected++;
      count(stats.rejectedBy, result.outcome);
    }
    if (ms > stats.slowestMs) {
      stats.slowestMs = ms;
      stats.slowestCase = index;
    }
  }
  return stats;
}
