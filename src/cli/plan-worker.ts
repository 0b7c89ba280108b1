/**
 * A worker thread that checks a content's pictures ({@link planAll}) for `md3-toon render
 * --all`: reading and parsing every player's models takes a core for half a second or more,
 * which the main thread spends loading Playwright and starting the browser meanwhile.
 */
import { parentPort, workerData } from 'node:worker_threads';
import { messageOf } from '../formats/error.js';
import { UsageError, userMessage } from './common.js';
import { type FlagValues, type PlannedAll, planAll, type ReadAllOptions } from './render-input.js';

/** What the main thread asks. */
export interface PlanRequest {
  arg: string;
  values: FlagValues;
  paks: readonly string[];
  options: ReadAllOptions;
}

/** What this thread answers: the plan, or the failure's one line (a UsageError's, or not). */
export type PlanAnswer = { plan: PlannedAll } | { error: string; usage: boolean };

const { arg, values, paks, options } = workerData as PlanRequest;
planAll(arg, values, paks, options).then(
  (plan) => parentPort?.postMessage({ plan } satisfies PlanAnswer),
  (error: unknown) =>
    parentPort?.postMessage({
      error: userMessage(error) ?? messageOf(error),
      usage: error instanceof UsageError,
    } satisfies PlanAnswer),
);
