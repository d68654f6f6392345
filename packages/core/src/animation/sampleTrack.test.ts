import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { makeKey, sampleTrack } from './sampleTrack.ts';

const one = (track: Parameters<typeof sampleTrack>[0], time: number) => sampleTrack(track, time)![0];

describe('sampleTrack', () => {
  it('has no value without keys, and the one key\'s value with one', () => {
    expect(sampleTrack([], 3)).toBeNull();
    expect(sampleTrack([makeKey(5, [1, 2, 3])], -10)).toEqual([1, 2, 3]);
  });

  it('refuses a time that is not a finite number (NaN blended to [NaN])', () => {
    expect(() => sampleTrack([makeKey(0, [1]), makeKey(5, [2])], NaN)).toThrow('keySpan: time must be a finite number, got NaN');
    expect(sampleTrack([], NaN)).toBeNull();
  });

  it('holds the first key before it and the last key after it', () => {
    const track = [makeKey(2, [1]), makeKey(4, [9])];
    expect(one(track, 0)).toBe(1);
    expect(one(track, 100)).toBe(9);
  });

  it('blends linearly: a quarter of the way from 0 to 10 is 2.5, per component', () => {
    const track = [makeKey(0, [0, 10]), makeKey(10, [10, 0])];
    expect(sampleTrack(track, 2.5)).toEqual([2.5, 7.5]);
  });

  it('holds a step key\'s value until the very time of the next key', () => {
    const track = [makeKey(0, [1], { interpolation: 'step' }), makeKey(4, [5], { interpolation: 'step' })];
    expect(one(track, 3.999)).toBe(1);
    expect(one(track, 4)).toBe(5);
  });

  it('eases out of a key: half-way in time with full ease-out has gone 3/8 of the way (cubic Bézier timing 0, 2/3)', () => {
    // easeTiming(0.5) = 3·0.25·0.5·0 + 3·0.5·0.25·(2/3) + 0.125 = 0.375.
    const track = [makeKey(0, [0], { easeOut: 1 }), makeKey(2, [8])];
    expect(one(track, 1)).toBeCloseTo(3, 12);
  });

  it('follows Catmull–Rom for smooth keys with no tension, continuity or bias (0, 1, 3, 6 gives 1.875 half-way from 1 to 3)', () => {
    const track = [0, 1, 3, 6].map((v, t) => makeKey(t, [v], { interpolation: 'smooth' }));
    // Catmull–Rom, u = 0.5: 0.5·(2·1 + 3·0.5 + (0 − 5 + 12 − 6)·0.25 + (0 + 3 − 9 + 6)·0.125) = 1.875.
    expect(one(track, 1.5)).toBeCloseTo(1.875, 12);
  });

  it('flattens the tangents at full tension: half-way is the average, a quarter of the way is 1.3125', () => {
    const track = [0, 1, 3, 6].map((v, t) => makeKey(t, [v], { interpolation: 'smooth', tension: 1 }));
    expect(one(track, 1.5)).toBeCloseTo(2, 12);
    // h00(0.25) = 0.84375, h01(0.25) = 0.15625: 1·0.84375 + 3·0.15625.
    expect(one(track, 1.25)).toBeCloseTo(1.3125, 12);
  });

  it('leans a key\'s tangent to its incoming chord at full bias (1.8125 half-way)', () => {
    const track = [0, 1, 3, 6].map((v, t) => makeKey(t, [v], { interpolation: 'smooth', bias: t === 1 ? 1 : 0 }));
    // Tangent out of key 1 = incoming chord 1; into key 2 = (2 + 3)/2 = 2.5.
    // 0.5·1 + 0.125·1 + 0.5·3 − 0.125·2.5 = 1.8125.
    expect(one(track, 1.5)).toBeCloseTo(1.8125, 12);
  });

  it('breaks the curve at a key at continuity −1 (a corner: tangents become the chords on each side)', () => {
    const track = [0, 1, 3, 6].map((v, t) => makeKey(t, [v], { interpolation: 'smooth', continuity: t === 1 ? -1 : 0 }));
    // Out of key 1 at c = −1: weights (0, 1) → the outgoing chord 2. Into key 2: 2.5.
    // 0.5·1 + 0.125·2 + 0.5·3 − 0.125·2.5 = 1.9375.
    expect(one(track, 1.5)).toBeCloseTo(1.9375, 12);
  });

  it('reproduces values that grow linearly in time even when keys are unevenly spaced', () => {
    const track = [makeKey(0, [0], { interpolation: 'smooth' }), makeKey(1, [1], { interpolation: 'smooth' }), makeKey(3, [3], { interpolation: 'smooth' })];
    for (const t of [0.3, 1.5, 2, 2.9]) expect(one(track, t)).toBeCloseTo(t, 12);
  });

  it('makes two smooth keys alone a straight line', () => {
    const track = [makeKey(0, [2], { interpolation: 'smooth' }), makeKey(4, [6], { interpolation: 'smooth' })];
    expect(one(track, 1)).toBeCloseTo(3, 12);
  });

  it('passes through every key exactly, whatever the shaping numbers (seeded property)', () => {
    const key = fc.record({
      value: fc.double({ min: -100, max: 100, noNaN: true }),
      interpolation: fc.constantFrom('step' as const, 'linear' as const, 'smooth' as const),
      easeIn: fc.double({ min: 0, max: 1, noNaN: true }),
      easeOut: fc.double({ min: 0, max: 1, noNaN: true }),
      tension: fc.double({ min: -1, max: 1, noNaN: true }),
      continuity: fc.double({ min: -1, max: 1, noNaN: true }),
      bias: fc.double({ min: -1, max: 1, noNaN: true }),
      gap: fc.double({ min: 0.01, max: 10, noNaN: true }),
    });
    fc.assert(
      fc.property(fc.array(key, { minLength: 1, maxLength: 8 }), fc.double({ min: 0, max: 1, noNaN: true }), (specs, frac) => {
        let t = 0;
        const track = specs.map(({ value, gap, ...rest }) => makeKey((t += gap), [value], rest));
        for (const k of track) expect(one(track, k.time)).toBeCloseTo(k.value[0], 9);
        const at = track[0].time + frac * (track[track.length - 1].time - track[0].time);
        expect(Number.isFinite(one(track, at))).toBe(true);
      }),
      { seed: 8, numRuns: 300 },
    );
  });
});
