import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { keySpan } from './keySpan.ts';

const keys = (...times: number[]) => times.map((time) => ({ time }));

describe('keySpan (which keys surround a time)', () => {
  it('is the only key of a one-key list, at any time', () => {
    for (const t of [-3, 4, 9]) expect(keySpan(keys(4), t)).toEqual({ at: 0 });
  });

  it('is the first key at or before it and the last at or after it', () => {
    expect(keySpan(keys(0, 8, 12), -5)).toEqual({ at: 0 });
    expect(keySpan(keys(0, 8, 12), 0)).toEqual({ at: 0 });
    expect(keySpan(keys(0, 8, 12), 12)).toEqual({ at: 2 });
    expect(keySpan(keys(0, 8, 12), 99)).toEqual({ at: 2 });
  });

  it('gives the span and the fraction along it between keys, starting a span on an inner key', () => {
    expect(keySpan(keys(0, 8, 12), 2)).toEqual({ from: 0, fraction: 0.25 });
    expect(keySpan(keys(0, 8, 12), 8)).toEqual({ from: 1, fraction: 0 });
    expect(keySpan(keys(0, 8, 12), 10)).toEqual({ from: 1, fraction: 0.5 });
  });

  it('refuses an empty list, naming it', () => {
    expect(() => keySpan([], 0)).toThrow("keySpan: no keys to find a time among (an empty list is the caller's to handle)");
  });

  it('refuses a time that is not a finite number, naming it, with one key or many', () => {
    for (const t of [NaN, Infinity, -Infinity]) {
      for (const list of [keys(0, 5), keys(4)]) expect(() => keySpan(list, t)).toThrow(`keySpan: time must be a finite number, got ${t}`);
    }
  });

  it('hands over to the later of two keys sharing a time', () => {
    expect(keySpan(keys(0, 5, 5, 10), 5)).toEqual({ from: 2, fraction: 0 });
    expect(keySpan(keys(0, 5, 5, 10), 4)).toEqual({ from: 0, fraction: 0.8 });
  });

  it('hands over to the later of keys sharing the first time as well, and holds the first before it', () => {
    expect(keySpan(keys(0, 0, 5), 0)).toEqual({ from: 1, fraction: 0 });
    expect(keySpan(keys(0, 0, 5), 1e-9)).toEqual({ from: 1, fraction: 2e-10 });
    expect(keySpan(keys(0, 0, 0, 5), 0)).toEqual({ from: 2, fraction: 0 });
    expect(keySpan(keys(0, 0, 5), -1)).toEqual({ at: 0 });
    expect(keySpan(keys(0, 0), 0)).toEqual({ at: 1 });
    expect(keySpan(keys(0, 0), -1)).toEqual({ at: 0 });
  });

  it('finds the same span as walking the keys one by one, with a fraction in [0, 1]', () => {
    const sortedTimes = fc.array(fc.integer({ min: -50, max: 50 }), { minLength: 2, maxLength: 40 }).map((ts) => ts.sort((a, b) => a - b));
    fc.assert(
      fc.property(sortedTimes, fc.double({ min: -60, max: 60, noNaN: true }), (times, time) => {
        const span = keySpan(keys(...times), time);
        const last = times.length - 1;
        if (time < times[0]) expect(span).toEqual({ at: 0 });
        else if (time >= times[last]) expect(span).toEqual({ at: last });
        else {
          let i = 0;
          while (times[i + 1] <= time) i++;
          if (i === 0 && time === times[0]) return expect(span).toEqual({ at: 0 });
          expect(span).toEqual({ from: i, fraction: (time - times[i]) / (times[i + 1] - times[i]) });
          expect('fraction' in span && span.fraction >= 0 && span.fraction <= 1).toBe(true);
        }
      }),
      { seed: 81 },
    );
  });
});
