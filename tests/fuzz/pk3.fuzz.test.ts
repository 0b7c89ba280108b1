import { strToU8, zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { PK3Archive, PK3Error } from '../../src/formats/pk3.js';
import { prng, FUZZ_SEED as SEED } from '../utils/fuzz.js';

const CASES = 2000;
/** Generous for CI machines; a healthy case takes well under a millisecond. */
const MAX_CASE_MS = 250;
const LIMITS = { maxEntrySize: 1024 * 1024, maxTotalInflated: 4 * 1024 * 1024 };
const FIELD_VALUES = [0xffffffff, 0, 0x7fffffff, 1, 0x8000_0000];

function fixture(): Uint8Array {
  return zipSync({
    'scripts/Stored.shader': [strToU8('textures/x { nopicmip }\n'), { level: 0 }],
    'models\\players\\x\\lower.md3': strToU8('IDP3'.repeat(200)),
    'models/players/x': {},
    'models/players/x/animation.cfg': [strToU8('sex m\n0 30 0 25\n'.repeat(20)), { level: 0 }],
  });
}

/** Offsets of every structure's start, where mutations do the most damage. */
function structureOffsets(bytes: Uint8Array): number[] {
  const offsets: number[] = [];
  for (let i = 0; i + 4 <= bytes.length; i++) {
    if (bytes[i] === 0x50 && bytes[i + 1] === 0x4b && bytes[i + 2] < 8 && bytes[i + 3] < 8) {
      offsets.push(i);
    }
  }
  return offsets;
}

function mutate(source: Uint8Array, rand: () => number, log: string[]): Uint8Array {
  let bytes = source.slice();
  const targets = structureOffsets(source);
  const pick = (): number =>
    rand() < 0.6
      ? Math.min(
          bytes.length - 1,
          targets[Math.floor(rand() * targets.length)] + Math.floor(rand() * 46),
        )
      : Math.floor(rand() * bytes.length);
  const steps = 1 + Math.floor(rand() * 4);
  for (let s = 0; s < steps && bytes.length > 0; s++) {
    const kind = rand();
    if (kind < 0.4) {
      const at = pick();
      const bit = Math.floor(rand() * 8);
      bytes[at] ^= 1 << bit;
      log.push(`flip ${at}:${bit}`);
    } else if (kind < 0.8) {
      const at = Math.max(0, Math.min(pick(), bytes.length - 4));
      const value = FIELD_VALUES[Math.floor(rand() * FIELD_VALUES.length)];
      const span = Math.min(4, bytes.length - at);
      for (let k = 0; k < span; k++) bytes[at + k] = (value >>> (8 * k)) & 0xff;
      log.push(`set ${at}=0x${value.toString(16)}`);
    } else if (kind < 0.9) {
      const length = Math.floor(rand() * bytes.length);
      bytes = bytes.slice(0, length);
      log.push(`truncate ${length}`);
    } else {
      const from = Math.floor(rand() * bytes.length);
      bytes = bytes.slice(from);
      log.push(`drop first ${from}`);
    }
  }
  return bytes;
}

/** Opens and reads every entry, files and directories; returns the first non-PK3Error thrown. */
function exercise(bytes: Uint8Array): unknown {
  let archive: PK3Archive;
  try {
    archive = PK3Archive.open(bytes, LIMITS);
  } catch (e) {
    return e instanceof PK3Error ? undefined : e;
  }
  for (const entry of archive.entries) {
    try {
      archive.read(entry);
      archive.readText(entry.name);
    } catch (e) {
      if (!(e instanceof PK3Error)) return e;
    }
  }
  return undefined;
}

describe('PK3Archive fuzz', () => {
  it(`throws only PK3Error on ${CASES} mutated archives (FUZZ_SEED=${SEED})`, () => {
    console.log(`pk3 fuzz: FUZZ_SEED=${SEED}`);
    const source = fixture();
    expect(exercise(source)).toBeUndefined();
    const rand = prng(SEED);
    for (let i = 0; i < CASES; i++) {
      const log: string[] = [];
      const bytes = mutate(source, rand, log);
      const started = performance.now();
      const error = exercise(bytes);
      const elapsed = performance.now() - started;
      const context = `FUZZ_SEED=${SEED} case ${i}: ${log.join(', ')}`;
      expect(error, `${context}: ${String(error)}`).toBeUndefined();
      expect(elapsed, `${context}: took ${elapsed.toFixed(1)} ms`).toBeLessThan(MAX_CASE_MS);
    }
  });
});
