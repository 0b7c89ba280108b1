import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { diagnoseMD3 } from '../../src/formats/md3/diagnostics.js';
import { MD3Error } from '../../src/formats/md3/errors.js';
import { parseMD3 } from '../../src/formats/md3/read.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import { FUZZ_SEED, prng } from '../utils/fuzz.js';
import { makeBytes } from '../utils/md3-fixtures.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

const CASES = 20_000;
/** Generous for CI; a healthy case takes well under a millisecond. */
const MAX_CASE_MS = 250;
const EXTREMES = [0, -1, 1, 0x7fffffff, -0x80000000, 1_000_000_000, 108, 0xffff];

/** Parses, and when that works, diagnoses and writes back: only MD3Error may come out. */
function exercise(bytes: Uint8Array): 'ok' | 'rejected' {
  try {
    const model = parseMD3(bytes);
    diagnoseMD3(model);
    writeMD3(model);
    return 'ok';
  } catch (e) {
    if (e instanceof MD3Error) return 'rejected';
    throw e;
  }
}

/** Small real files (every frame decoded each case) plus the fixture. */
function corpus(): Uint8Array[] {
  const archive = PK3Archive.open(readOpenArenaPk3());
  const real = archive
    .list('.md3')
    .sort((a, b) => a.size - b.size)
    .slice(0, 6)
    .map((e) => archive.read(e));
  return [makeBytes(3), ...real];
}

/** Offsets of header and surface-header fields, where overwrites do the most damage. */
function fieldOffsets(bytes: Uint8Array): number[] {
  const v = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out: number[] = [];
  for (let o = 0; o < 108; o += 4) out.push(o);
  let at = v.getInt32(100, true);
  for (let s = 0; s < v.getInt32(84, true) && at + 108 <= bytes.length; s++) {
    for (let o = 68; o < 108; o += 4) out.push(at + o);
    at += v.getInt32(at + 104, true);
  }
  return out;
}

function mutate(source: Uint8Array, random: () => number): Uint8Array {
  const bytes = source.slice();
  const view = new DataView(bytes.buffer);
  const pick = <T>(xs: readonly T[]) => xs[Math.floor(random() * xs.length)];
  const kind = Math.floor(random() * 4);
  if (kind === 0) {
    for (let n = 1 + Math.floor(random() * 8); n > 0; n--) {
      const i = Math.floor(random() * bytes.length);
      bytes[i] ^= 1 << Math.floor(random() * 8);
    }
    return bytes;
  }
  if (kind === 1) return bytes.subarray(0, Math.floor(random() * bytes.length));
  if (kind === 2) {
    const o = pick(fieldOffsets(source));
    view.setInt32(o, random() < 0.7 ? pick(EXTREMES) : Math.floor(random() * 2 ** 32) | 0, true);
    return bytes;
  }
  // A run of random bytes anywhere, triangles and vertices included.
  const start = Math.floor(random() * bytes.length);
  for (let i = start; i < Math.min(bytes.length, start + 1 + random() * 64); i++) {
    bytes[i] = Math.floor(random() * 256);
  }
  return bytes;
}

describe(`MD3 fuzz (FUZZ_SEED=${FUZZ_SEED})`, () => {
  const files = corpus();

  it(`throws only MD3Error on ${CASES} mutated real files, each fast`, () => {
    const random = prng(FUZZ_SEED);
    const outcomes = { ok: 0, rejected: 0 };
    let slowest = 0;
    for (let c = 0; c < CASES; c++) {
      const input = mutate(files[c % files.length], random);
      const start = performance.now();
      let outcome: 'ok' | 'rejected';
      try {
        outcome = exercise(input);
      } catch (e) {
        throw new Error(`case ${c} (FUZZ_SEED=${FUZZ_SEED}): ${String(e)}`);
      }
      slowest = Math.max(slowest, performance.now() - start);
      outcomes[outcome]++;
    }
    console.log(`md3 fuzz FUZZ_SEED=${FUZZ_SEED}:`, outcomes, `slowest ${slowest.toFixed(1)} ms`);
    expect(slowest).toBeLessThan(MAX_CASE_MS);
    // The mutations reach both sides: some still parse, most are caught.
    expect(outcomes.ok).toBeGreaterThan(0);
    expect(outcomes.rejected).toBeGreaterThan(CASES / 4);
  });

  it('fast-check: overwriting any int32 of a valid file never escapes MD3Error', () => {
    const base = makeBytes(2);
    fc.assert(
      fc.property(
        fc.array(fc.record({ at: fc.nat(base.length - 4), value: fc.integer() }), { maxLength: 6 }),
        fc.nat(base.length),
        (writes, cut) => {
          const bytes = base.slice();
          const view = new DataView(bytes.buffer);
          for (const w of writes) view.setInt32(w.at, w.value, true);
          const start = performance.now();
          exercise(bytes.subarray(0, cut));
          exercise(bytes);
          return performance.now() - start < MAX_CASE_MS;
        },
      ),
      { seed: FUZZ_SEED | 0, numRuns: 2000 },
    );
  });
});
