import fc from 'fast-check';
import { describe, it } from 'vitest';
import { FUZZ_SEED } from '../utils/fuzz.js';
import { makeBytes } from '../utils/md3-fixtures.js';
import { runCase } from '../utils/mutators/run.js';
import { target } from '../utils/mutators/targets.js';
import { fuzzReaders } from './suite.js';

fuzzReaders('md3', [['md3', 10000]]);

describe(`MD3 properties (FUZZ_SEED=${FUZZ_SEED})`, () => {
  it('fast-check: overwriting any int32 of a valid file never escapes MD3ToonError', () => {
    const md3 = target('md3');
    const base = makeBytes(2);
    const fails = (bytes: Uint8Array) => {
      const result = runCase(md3, bytes, () => {});
      return result.ok ? '' : `${result.stage}: ${String(result.error)}`;
    };
    fc.assert(
      fc.property(
        fc.array(fc.record({ at: fc.nat(base.length - 4), value: fc.integer() }), { maxLength: 6 }),
        fc.nat(base.length),
        (writes, cut) => {
          const bytes = base.slice();
          const view = new DataView(bytes.buffer);
          for (const w of writes) view.setInt32(w.at, w.value, true);
          return fails(bytes.subarray(0, cut)) === '' && fails(bytes) === '';
        },
      ),
      { seed: FUZZ_SEED | 0, numRuns: 2000 },
    );
  });
});
