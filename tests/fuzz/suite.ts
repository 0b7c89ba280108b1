/**
 * The CI half of the fuzzer: a bounded sample of cases per reader, from the seed FUZZ_SEED (one
 * per `vitest run`, see vitest.config.ts), printed once per file. A failure's message names the
 * reader, seed, case index and mutations, and the command that replays it alone. `npm run fuzz`
 * runs the same cases by the million.
 */
import { afterAll, describe, expect, it } from 'vitest';
import { FUZZ_SEED } from '../utils/fuzz.js';
import { loadCorpus } from '../utils/mutators/corpus.js';
import { type ReaderStats, runBatch, runCase } from '../utils/mutators/run.js';
import { target } from '../utils/mutators/targets.js';

/**
 * Generous, because CI machines are busy (the old single-shot 250 ms limit failed a run now and
 * then on a loaded two-core machine): a slow case is also re-timed twice and judged by its
 * fastest run. A healthy case takes well under 10 ms; this catches the quadratic and the hung.
 */
export const MAX_CASE_MS = 1000;

/** Fuzzes each reader for its number of cases. */
export function fuzzReaders(title: string, readers: readonly (readonly [string, number])[]): void {
  describe(`${title} fuzz (FUZZ_SEED=${FUZZ_SEED})`, () => {
    const corpus = loadCorpus();
    const summary: string[] = [];
    afterAll(() => {
      console.log(
        `fuzz seed ${FUZZ_SEED} (FUZZ_SEED=${FUZZ_SEED} to replay): ${summary.join('; ')}`,
      );
    });

    for (const [name, cases] of readers) {
      const t = target(name);

      it(`${name}: every corpus file is accepted as it is`, () => {
        for (const [i, input] of t.seeds(corpus).entries()) {
          expect(
            runCase(t, input, () => {}),
            `${name} #${i}`,
          ).toEqual({
            ok: true,
            outcome: 'accepted',
          });
        }
      });

      it(`${name}: ${cases} mutated inputs, refused only with MD3ToonError, each fast`, () => {
        let stats: ReaderStats;
        try {
          stats = runBatch(t, corpus, { seed: FUZZ_SEED, from: 0, cases, maxCaseMs: MAX_CASE_MS });
        } catch (e) {
          summary.push(`${name} FAILED`);
          throw e;
        }
        summary.push(
          `${name} ${stats.cases} cases, ${stats.accepted} accepted, slowest ${stats.slowestMs.toFixed(1)} ms`,
        );
        // The mutations reach both sides: some inputs still read, and (but for the shader
        // scripts, which the engine never refuses) some are refused.
        expect(stats.accepted).toBeGreaterThan(0);
        if (name !== 'shader') expect(stats.rejected).toBeGreaterThan(cases / 20);
      });
    }
  });
}
