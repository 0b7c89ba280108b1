import { expect } from 'vitest';

/** Runs `fn`, asserts it throws an instance of `type`, and returns the error. */
export function caught<E extends Error>(fn: () => unknown, type: new (...args: never[]) => E): E {
  let error: unknown;
  try {
    fn();
  } catch (e) {
    error = e;
  }
  expect(error).toBeInstanceOf(type);
  return error as E;
}
