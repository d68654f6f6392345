import { expect } from 'vitest';

/** Asserts two vectors agree component-wise within `tol`, naming the first component that does not. */
export function expectVecClose(actual: readonly number[], expected: readonly number[], tol: number, label = 'vector'): void {
  expect(actual.length, `${label} length`).toBe(expected.length);
  for (let i = 0; i < expected.length; i++) {
    const err = Math.abs(actual[i] - expected[i]);
    if (!(err <= tol)) {
      throw new Error(`${label}[${i}]: expected ${expected[i]} ± ${tol}, got ${actual[i]} (off by ${err})`);
    }
  }
}
