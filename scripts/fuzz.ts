/**
 * `npm run fuzz`: the fuzz targets of tests/utils/mutators/ for a time budget, on every core.
 *
 *   npm run fuzz                                   # 60 s over all readers
 *   npm run fuzz -- --seconds 300 --seed 42        # longer, replayable
 *   npm run fuzz -- --reader md3,pk3               # some readers only
 *   npm run fuzz -- --reader md3 --seed 42 --case 1234   # replay one case, in this process
 *
 * The budget is split evenly between the readers, run one after another, each on `--workers`
 * worker threads (default: one per core) that take interleaved case indices. A case is a failure
 * when it throws anything but an MD3ToonError, breaks an invariant, takes over `--max-case-ms`
 * (default 2000) at best of three runs, or hangs (the main thread watches each worker's current
 * case and terminates a worker stuck on one). A failure's input is written to fuzz-failures/
 * with a .txt describing it. Prints JSON with the counts per reader; exits 1 on any failure.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { isMainThread, parentPort, Worker, workerData } from 'node:worker_threads';
import { loadCorpus } from '../tests/utils/mutators/corpus.js';
import {
  caseLabel,
  emptyStats,
  errorText,
  FuzzFailure,
  makeCase,
  mergeStats,
  type ReaderStats,
  runBatch,
  runCase,
} from '../tests/utils/mutators/run.js';
import { TARGETS, target } from '../tests/utils/mutators/targets.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const FAILURES = join(ROOT, 'fuzz-failures');
/** How often the main thread looks for a hung case. */
const WATCH_MS = 200;

interface Job {
  readonly reader: string;
  readonly seed: number;
  readonly worker: number;
  readonly workers: number;
  readonly deadline: number;
  readonly maxCaseMs: number;
}

interface Failure {
  readonly reader: string;
  readonly seed: number;
  readonly index: number;
  readonly stage: string;
  mutations: readonly string[];
  error: string;
  readonly replay: string;
  input?: string;
}

type WorkerReply =
  | { readonly kind: 'done'; readonly stats: ReaderStats }
  | { readonly kind: 'failure'; readonly stats: ReaderStats; readonly failure: Failure };

/** Wall-clock milliseconds, comparable between threads. */
const now = () => performance.timeOrigin + performance.now();

function replayCommand(reader: string, seed: number, index: number): string {
  return `npm run fuzz -- --reader ${reader} --seed ${seed} --case ${index}`;
}

// ------------------------------------------------------------------------------------- worker

function workerMain(): void {
  const port = parentPort!;
  // [case index, its start time]: read by the main thread's hang watch.
  const watch = new Float64Array(workerData as SharedArrayBuffer);
  const corpus = loadCorpus();
  port.postMessage('ready');
  port.on('message', (job: Job) => {
    const t = target(job.reader);
    const stats = emptyStats();
    let reply: WorkerReply;
    try {
      runBatch(
        t,
        corpus,
        {
          seed: job.seed,
          from: job.worker,
          step: job.workers,
          cases: Number.POSITIVE_INFINITY,
          maxCaseMs: job.maxCaseMs,
          stop: () => now() > job.deadline,
          onCase: (index) => {
            watch[0] = index;
            watch[1] = now();
          },
        },
        stats,
      );
      reply = { kind: 'done', stats };
    } catch (e) {
      if (!(e instanceof FuzzFailure)) throw e;
      reply = {
        kind: 'failure',
        stats,
        failure: {
          reader: e.reader,
          seed: e.seed,
          index: e.index,
          stage: e.stage,
          mutations: e.log,
          error: e.message,
          replay: replayCommand(e.reader, e.seed, e.index),
        },
      };
    }
    watch[1] = 0;
    port.postMessage(reply);
  });
}

// --------------------------------------------------------------------------------------- main

interface Args {
  seconds: number;
  seed: number;
  readers: string[];
  workers: number;
  maxCaseMs: number;
  replay: number | undefined;
}

function parseArgs(argv: string[]): Args {
  const args: Args = {
    seconds: 60,
    seed: Math.floor(Math.random() * 0x1_0000_0000),
    readers: TARGETS.map((t) => t.name),
    workers: availableParallelism(),
    maxCaseMs: 2000,
    replay: undefined,
  };
  for (let i = 0; i < argv.length; i++) {
    const flag = argv[i];
    const value = argv[++i];
    const number = () => {
      const n = Number(value);
      if (value === undefined || !Number.isFinite(n) || n < 0) {
        throw new Error(`fuzz: ${flag} needs a non-negative number, got ${value}`);
      }
      return n;
    };
    if (flag === '--seconds') args.seconds = number();
    else if (flag === '--seed') args.seed = number() >>> 0;
    else if (flag === '--workers') args.workers = Math.max(1, Math.floor(number()));
    else if (flag === '--max-case-ms') args.maxCaseMs = number();
    else if (flag === '--case') args.replay = Math.floor(number());
    else if (flag === '--reader') {
      args.readers = (value ?? '').split(',').filter(Boolean);
      for (const name of args.readers) target(name);
    } else {
      throw new Error(
        `fuzz: unknown argument ${flag}; use --seconds N, --seed S, --reader ${TARGETS.map((t) => t.name).join('|')}, --workers N, --max-case-ms N, --case I`,
      );
    }
  }
  return args;
}

/** Writes a failing case's input and description under fuzz-failures/. */
function saveFailure(failure: Failure): void {
  const corpus = loadCorpus();
  const fuzzCase = makeCase(target(failure.reader), corpus, failure.seed, failure.index);
  mkdirSync(FAILURES, { recursive: true });
  const base = `${failure.reader}-seed${failure.seed}-case${failure.index}`;
  writeFileSync(join(FAILURES, `${base}.bin`), fuzzCase.input);
  writeFileSync(join(FAILURES, `${base}.txt`), `${failure.error}\n\nreplay: ${failure.replay}\n`);
  failure.input = `fuzz-failures/${base}.bin`;
}

/** Runs one reader on every worker until the deadline; resolves with its stats and failures. */
async function runReader(
  workers: Worker[],
  watches: Float64Array[],
  respawn: (i: number) => void,
  ready: Promise<void>[],
  job: Omit<Job, 'worker' | 'workers'>,
): Promise<{ stats: ReaderStats; failures: Failure[] }> {
  const stats = emptyStats();
  const failures: Failure[] = [];
  // A hung case may run past the per-case limit three times over (it is retried), then some.
  const hangMs = job.maxCaseMs * 3 + 1000;
  await Promise.all(
    workers.map(
      (_, i) =>
        new Promise<void>((resolve) => {
          const w = workers[i];
          const watch = watches[i];
          const timer = setInterval(() => {
            const started = watch[1];
            if (started > 0 && now() - started > hangMs) {
              clearInterval(timer);
              w.removeAllListeners('message');
              const index = watch[0];
              void w.terminate();
              failures.push({
                reader: job.reader,
                seed: job.seed,
                index,
                stage: 'hang',
                mutations: [],
                error: `still running after ${hangMs} ms; terminated (its counts are lost)`,
                replay: replayCommand(job.reader, job.seed, index),
              });
              respawn(i);
              void ready[i].then(resolve);
            }
          }, WATCH_MS);
          w.once('message', (reply: WorkerReply) => {
            clearInterval(timer);
            mergeStats(stats, reply.stats);
            if (reply.kind === 'failure') failures.push(reply.failure);
            resolve();
          });
          w.postMessage({ ...job, worker: i, workers: workers.length });
        }),
    ),
  );
  for (const f of failures) {
    if (f.stage === 'hang') {
      // The worker is gone: the case is made again here to describe it.
      const fuzzCase = makeCase(target(f.reader), loadCorpus(), f.seed, f.index);
      f.mutations = fuzzCase.log;
      f.error = `${caseLabel(f.reader, f.seed, f.index, fuzzCase.log)}\n  failed at hang: ${f.error}`;
    }
    saveFailure(f);
  }
  return { stats, failures };
}

/** Replays one case in this process and prints what happened. */
function replay(args: Args, index: number): number {
  const name = args.readers.length === 1 ? args.readers[0] : undefined;
  if (name === undefined) throw new Error('fuzz: --case needs exactly one --reader');
  const t = target(name);
  const fuzzCase = makeCase(t, loadCorpus(), args.seed, index);
  const notes: string[] = [];
  const start = performance.now();
  const result = runCase(t, fuzzCase.input, (k) => notes.push(k));
  const ms = performance.now() - start;
  console.log(caseLabel(name, args.seed, index, fuzzCase.log));
  console.log(`${fuzzCase.input.length} bytes, ${ms.toFixed(2)} ms`);
  if (notes.length > 0) console.log(`notes: ${notes.join(', ')}`);
  mkdirSync(FAILURES, { recursive: true });
  const file = join(FAILURES, `${name}-seed${args.seed}-case${index}.bin`);
  writeFileSync(file, fuzzCase.input);
  console.log(`input written to fuzz-failures/${name}-seed${args.seed}-case${index}.bin`);
  if (result.ok) {
    console.log(`outcome: ${result.outcome}`);
    return 0;
  }
  console.log(`FAILED at ${result.stage}:\n${errorText(result.error)}`);
  return 1;
}

async function main(): Promise<number> {
  const args = parseArgs(process.argv.slice(2));
  if (args.replay !== undefined) return replay(args, args.replay);
  const watches: Float64Array[] = [];
  const workers: Worker[] = [];
  const ready: Promise<void>[] = [];
  const spawn = (i: number) => {
    const shared = new SharedArrayBuffer(16);
    watches[i] = new Float64Array(shared);
    // A worker does not inherit tsx's loader: it registers it, then imports this file.
    const boot =
      `import(${JSON.stringify(import.meta.resolve('tsx/esm/api'))})` +
      `.then((tsx) => { tsx.register(); return import(${JSON.stringify(import.meta.url)}); })`;
    workers[i] = new Worker(boot, { eval: true, workerData: shared });
    // The clock starts once every worker has its corpus (about 2 s).
    ready[i] = new Promise((resolve) => workers[i].once('message', () => resolve()));
  };
  for (let i = 0; i < args.workers; i++) spawn(i);
  console.error(
    `fuzz seed ${args.seed}: ${args.readers.join(', ')} for ${args.seconds} s on ${args.workers} workers`,
  );
  await Promise.all(ready);
  const perReader = (args.seconds * 1000) / args.readers.length;
  const readers: Record<string, ReaderStats & { seconds: number; casesPerSecond: number }> = {};
  const failures: Failure[] = [];
  for (const reader of args.readers) {
    const started = now();
    const result = await runReader(workers, watches, spawn, ready, {
      reader,
      seed: args.seed,
      deadline: started + perReader,
      maxCaseMs: args.maxCaseMs,
    });
    const seconds = (now() - started) / 1000;
    readers[reader] = {
      ...result.stats,
      seconds: Number(seconds.toFixed(1)),
      casesPerSecond: Math.round(result.stats.cases / seconds),
    };
    failures.push(...result.failures);
    const s = result.stats;
    console.error(
      `${reader}: ${s.cases} cases (${s.accepted} accepted, ${s.rejected} rejected) in ${seconds.toFixed(1)} s${result.failures.length ? `, ${result.failures.length} FAILED` : ''}`,
    );
  }
  await Promise.all(workers.map((w) => w.terminate()));
  const total = Object.values(readers).reduce((n, r) => n + r.cases, 0);
  console.log(
    JSON.stringify(
      { seed: args.seed, seconds: args.seconds, workers: args.workers, total, readers, failures },
      null,
      2,
    ),
  );
  return failures.length > 0 ? 1 : 0;
}

if (isMainThread) {
  main().then(
    (code) => {
      process.exitCode = code;
    },
    (e: unknown) => {
      console.error(errorText(e));
      process.exitCode = 2;
    },
  );
} else {
  workerMain();
}
