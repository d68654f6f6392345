import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { pointGravity, type ScreenPoint } from './pointGravity.ts';

describe('point gravity', () => {
  it('finds nothing with no points, only off-screen points, or none within the radius', () => {
    expect(pointGravity([], [0, 0], 10)).toBeNull();
    expect(pointGravity([{ pixel: null }], [0, 0], 10)).toBeNull();
    expect(pointGravity([{ pixel: [20, 0] }], [0, 0], 10)).toBeNull();
  });

  it('locks onto the nearest point within the radius, including one exactly at the radius', () => {
    const points: ScreenPoint[] = [{ pixel: [100, 100] }, { pixel: [106, 100] }, { pixel: [103, 110] }];
    expect(pointGravity(points, [104, 101], 12)).toBe(1);
    expect(pointGravity(points, [100, 90], 10)).toBe(0);
  });

  it('skips excluded points (the segment being drawn from)', () => {
    const points: ScreenPoint[] = [{ pixel: [0, 0] }, { pixel: [5, 0] }];
    expect(pointGravity(points, [1, 0], 10, new Set([0]))).toBe(1);
    expect(pointGravity(points, [1, 0], 10, new Set([0, 1]))).toBeNull();
  });

  it('prefers the point nearer the viewer when two are drawn on top of each other, then the lower index', () => {
    expect(pointGravity([{ pixel: [0, 0], depth: 5 }, { pixel: [0, 0], depth: 3 }], [1, 1], 10)).toBe(1);
    expect(pointGravity([{ pixel: [0, 0], depth: 3 }, { pixel: [0, 0], depth: 3 }], [1, 1], 10)).toBe(0);
  });

  it('always answers a point within the radius that no other point beats', () => {
    const pt = fc.record({ pixel: fc.tuple(fc.integer({ min: 0, max: 200 }), fc.integer({ min: 0, max: 200 })), depth: fc.double({ min: 0, max: 10, noNaN: true }) });
    fc.assert(
      fc.property(fc.array(pt, { maxLength: 30 }), fc.tuple(fc.integer({ min: 0, max: 200 }), fc.integer({ min: 0, max: 200 })), fc.integer({ min: 1, max: 60 }), (points, cursor, radius) => {
        const got = pointGravity(points, cursor, radius);
        const d = points.map((p) => Math.hypot(p.pixel[0] - cursor[0], p.pixel[1] - cursor[1]));
        const inRange = d.filter((x) => x <= radius);
        if (got === null) expect(inRange).toEqual([]);
        else {
          expect(d[got]).toBeLessThanOrEqual(radius);
          expect(d[got]).toBe(Math.min(...inRange));
        }
      }),
      { seed: 53 },
    );
  });
});
