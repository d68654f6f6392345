import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { selectKth } from './selectKth.ts';

describe('selectKth', () => {
  it('returns what a full sort puts at index k, for any list and k', () => {
    fc.assert(
      fc.property(fc.array(fc.double({ noNaN: true, noDefaultInfinity: true }), { minLength: 1, maxLength: 200 }), fc.nat(), (raw, r) => {
        // −0 and 0 compare equal, so either may be selected; a sort orders them.
        const xs = raw.map((x) => x + 0);
        const k = r % xs.length;
        const sorted = Float64Array.from(xs).sort();
        expect(selectKth(Float64Array.from(xs), k)).toBe(sorted[k]);
      }),
      { seed: 20261213, numRuns: 300 },
    );
  });

  it('leaves no larger value before k and no smaller one after it', () => {
    fc.assert(
      fc.property(fc.array(fc.integer({ min: -5, max: 5 }), { minLength: 1, maxLength: 100 }), fc.nat(), (xs, r) => {
        const k = r % xs.length;
        const values = Float64Array.from(xs);
        const v = selectKth(values, k);
        expect(values.subarray(0, k).every((x) => x <= v)).toBe(true);
        expect(values.subarray(k + 1).every((x) => x >= v)).toBe(true);
        expect(Array.from(values).sort()).toEqual([...xs].sort());
      }),
      { seed: 7, numRuns: 300 },
    );
  });

  it('selects from sorted and reversed runs of a million values (the median-of-three pivot)', () => {
    const n = 1 << 20;
    const sorted = Float64Array.from({ length: n }, (_, i) => i);
    expect(selectKth(sorted, n >> 1)).toBe(n >> 1);
    const reversed = Float64Array.from({ length: n }, (_, i) => n - 1 - i);
    expect(selectKth(reversed, 10)).toBe(10);
  });

  it('names a k that is not an index', () => {
    expect(() => selectKth(new Float64Array(3), 3)).toThrow('selectKth: k 3 is not an index (length 3)');
    expect(() => selectKth(new Float64Array(0), 0)).toThrow('selectKth: k 0');
  });
});
