import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { cameraFrame, type Camera } from '@flipbook3d/core';
import { flipColour, foreshortening } from './flipColour.ts';

const camera: Camera = { projection: 'perspective', position: [0, 1, 5], target: [0, 1, 0], up: [0, 1, 0], fovY: 40, width: 1920, height: 1080 };
const parse = (c: string) => c.match(/^hsl\((\d+), (\d+)%, (\d+)%\)$/)!.slice(1).map(Number);

describe('toward/away colours', () => {
  it('colours toward red and away purple, brighter the more foreshortened', () => {
    expect(parse(flipColour('toward', 0))[0]).toBe(0);
    expect(parse(flipColour('away', 0))[0]).toBe(278);
    fc.assert(
      fc.property(fc.double({ min: 0, max: 1, noNaN: true }), fc.double({ min: 0, max: 1, noNaN: true }), (a, b) => {
        const [lo, hi] = a < b ? [a, b] : [b, a];
        expect(parse(flipColour('toward', lo))[2]).toBeLessThanOrEqual(parse(flipColour('toward', hi))[2]);
      }),
      { seed: 6 },
    );
    expect(parse(flipColour('away', 1))[2] - parse(flipColour('away', 0))[2]).toBe(32);
  });

  it('measures foreshortening as the share of the length along the line of sight', () => {
    const f = cameraFrame(camera);
    // Along the view ray through the segment's far end (the lift format's toward/away definition):
    // a segment across the picture still tilts against the ray from the eye 5 m away.
    expect(foreshortening(f, [0, 1, 0], [0.5, 1, 0], 0.5)).toBeCloseTo(0.5 / Math.hypot(0.5, 5), 12);
    expect(foreshortening(f, [0, 1, 0], [0, 1, 0.5], 0.5)).toBeCloseTo(1, 12);
    const d = Math.SQRT1_2 * 0.5;
    expect(foreshortening(f, [0, 1, 0], [d, 1, -d], 0.5)).toBeCloseTo((d * d + d * (d + 5)) / Math.hypot(d, d + 5) / 0.5, 12);
    expect(foreshortening(f, [0, 1, 0], [0, 1, 0], 0)).toBe(0);
  });
});
