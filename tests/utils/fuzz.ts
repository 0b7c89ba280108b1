/** The fuzz seed: FUZZ_SEED when set (to replay a failure), else a fresh random one. */
export const FUZZ_SEED = process.env.FUZZ_SEED
  ? Number(process.env.FUZZ_SEED) >>> 0
  : Math.floor(Math.random() * 0x1_0000_0000);

/** mulberry32: small, fast and good enough to pick mutations. */
export function prng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 0x1_0000_0000;
  };
}

/** A 32-bit finaliser (murmur3's fmix32): nearby inputs give unrelated outputs. */
function mix32(h: number): number {
  h ^= h >>> 16;
  h = Math.imul(h, 0x85ebca6b);
  h ^= h >>> 13;
  h = Math.imul(h, 0xc2b2ae35);
  h ^= h >>> 16;
  return h >>> 0;
}

/**
 * The seed of one fuzz case: a function of the run's seed, the reader's name and the case's
 * index only, so that any case replays on its own, in any order, on any worker.
 */
export function caseSeed(seed: number, reader: string, index: number): number {
  let h = mix32(seed ^ 0x9e3779b9);
  for (let i = 0; i < reader.length; i++) h = mix32(h ^ reader.charCodeAt(i));
  return mix32(h ^ mix32(index >>> 0) ^ Math.floor(index / 0x1_0000_0000));
}

/** {@link prng} with the helpers mutators need. */
export class Random {
  readonly next: () => number;

  constructor(seed: number) {
    this.next = prng(seed);
  }

  /** An integer in [0, n). */
  int(n: number): number {
    return Math.floor(this.next() * n);
  }

  /** An integer in [lo, hi]. */
  range(lo: number, hi: number): number {
    return lo + Math.floor(this.next() * (hi - lo + 1));
  }

  chance(p: number): boolean {
    return this.next() < p;
  }

  pick<T>(xs: readonly T[]): T {
    return xs[Math.floor(this.next() * xs.length)];
  }

  u32(): number {
    return Math.floor(this.next() * 0x1_0000_0000);
  }
}
