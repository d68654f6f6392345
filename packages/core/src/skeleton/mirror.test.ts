import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { distance, type Vec3 } from '../math/vec3.ts';
import { mirrorDirection, mirrorPoint, planeDistance, projectOntoPlane } from './mirror.ts';
import type { Plane } from './skeleton.ts';

const coord = fc.double({ min: -10, max: 10, noNaN: true });
const vec = fc.tuple(coord, coord, coord);
const plane = fc.record({ point: vec, normal: vec.filter((n) => Math.hypot(...n) > 0.1) });

describe('mirroring across a plane', () => {
  it('mirrors across the body midline x = 0, whatever the normal length', () => {
    const mid: Plane = { point: [0, 5, 0], normal: [3, 0, 0] };
    expectVecClose(mirrorPoint(mid, [0.2, 1.4, 0.1]), [-0.2, 1.4, 0.1], 1e-15);
    expect(planeDistance(mid, [0.2, 1.4, 0.1])).toBeCloseTo(0.2, 15);
    expectVecClose(projectOntoPlane(mid, [0.2, 1.4, 0.1]), [0, 1.4, 0.1], 1e-15);
    expect(mirrorDirection(mid, [1, 1, 0])).toEqual([-1, 1, 0]);
  });

  it('mirrors across a tilted plane to the known point', () => {
    // The plane x = y: (2, 0, 1) mirrors to (0, 2, 1).
    expectVecClose(mirrorPoint({ point: [0, 0, 0], normal: [1, -1, 0] }, [2, 0, 1]), [0, 2, 1], 1e-15);
  });

  it('gives the point back when applied twice, keeps distances, and fixes the plane', () => {
    fc.assert(
      fc.property(plane, vec, vec, (pl, p, q) => {
        expectVecClose(mirrorPoint(pl, mirrorPoint(pl, p)), p, 1e-9);
        expect(distance(mirrorPoint(pl, p), mirrorPoint(pl, q))).toBeCloseTo(distance(p, q), 9);
        const on = projectOntoPlane(pl, p);
        expect(planeDistance(pl, on)).toBeCloseTo(0, 9);
        expectVecClose(mirrorPoint(pl, on), on, 1e-9);
        expect(planeDistance(pl, mirrorPoint(pl, p))).toBeCloseTo(-planeDistance(pl, p), 9);
      }),
      { seed: 54 },
    );
  });

  it('mirrors a direction like the difference of two mirrored points', () => {
    fc.assert(
      fc.property(plane, vec, vec, (pl, p, q) => {
        const d: Vec3 = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
        const a = mirrorPoint(pl, p);
        const b = mirrorPoint(pl, q);
        expectVecClose(mirrorDirection(pl, d), [b[0] - a[0], b[1] - a[1], b[2] - a[2]], 1e-9);
      }),
      { seed: 55 },
    );
  });
});
