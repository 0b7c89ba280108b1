import { defineConfig } from 'vitest/config';

/**
 * One fuzz seed for the whole run (test files import it from tests/utils/fuzz.ts): FUZZ_SEED
 * when set, to replay a failure, else a fresh one.
 */
const FUZZ_SEED = process.env.FUZZ_SEED ?? String(Math.floor(Math.random() * 0x1_0000_0000));

export default defineConfig({
  test: {
    env: { FUZZ_SEED },
    include: ['tests/**/*.test.ts'],
    exclude: ['tests/browser/**', 'node_modules/**'],
    testTimeout: 60_000,
  },
});
