/**
 * {@link readAll} with its checks on a worker thread (plan-worker.ts), for `md3-toon render
 * --all`: started before the browser, they take the other core while the main thread loads
 * Playwright (about 0.6 s, synchronously) and starts Chromium, instead of slowing its start.
 */
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { Worker } from 'node:worker_threads';
import { UsageError } from './common.js';
import type { PlanAnswer, PlanRequest } from './plan-worker.js';
import { type ReadAll, readAll, servePlan } from './render-input.js';

/** The built worker, beside this module (dist/cli). */
const WORKER = new URL('./plan-worker.js', import.meta.url);

/**
 * What {@link readAll} gives for `request`, its plan made on a worker thread and served here;
 * readAll itself where there is no built worker (run from the TypeScript sources).
 * @throws what readAll throws: a UsageError, or an Error of one line
 */
export async function readAllAside(request: PlanRequest): Promise<ReadAll> {
  const { arg, values, paks, options } = request;
  if (!existsSync(fileURLToPath(WORKER))) return readAll(arg, values, paks, options);
  const answer = await new Promise<PlanAnswer>((resolve, reject) => {
    const worker = new Worker(WORKER, { workerData: request });
    worker.once('message', resolve);
    worker.once('error', reject);
    worker.once('exit', (code) => {
      reject(new Error(`the check of ${arg} stopped before it answered (exit code ${code})`));
    });
  });
  if ('error' in answer) {
    throw answer.usage ? new UsageError(answer.error) : new Error(answer.error);
  }
  return servePlan(answer.plan, arg, values, paks, options.prefix);
}
