import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { distance, normalize, type Vec3 } from '../math/vec3.ts';
import { mirrorDirection, mirrorPoint, planeDistance, projectOntoPlane, rayPlane } from './mirror.ts';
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

describe('where a ray meets a plane', () => {
  it('meets the floor straight below at the known point and distance, whatever the normal length', () => {
    const floor: Plane = { point: [4, 0, -2], normal: [0, 2, 0] };
    expect(rayPlane({ origin: [0.5, 3, 1], direction: [0, -1, 0] }, floor)).toEqual({ point: [0.5, 0, 1], t: 3 });
  });

  it('meets a wall at 45° at the distance of the diagonal', () => {
    // From the origin along (1, 1, 0)/√2 to the wall x = 3: t = 3√2, at (3, 3, 0).
    const hit = rayPlane({ origin: [0, 0, 0], direction: normalize([1, 1, 0]) }, { point: [3, -7, 1], normal: [-1, 0, 0] });
    expect(hit).not.toBeNull();
    expectVecClose(hit!.point, [3, 3, 0], 1e-15);
    expect(hit!.t).toBeCloseTo(3 * Math.SQRT2, 14);
  });

  it('gives a plane behind the ray a negative distance, and its point', () => {
    expect(rayPlane({ origin: [0, 1, 5], direction: [0, 0, 1] }, { point: [0, 0, 0], normal: [0, 0, 1] })).toEqual({ point: [0, 1, 0], t: -5 });
  });

  it('finds nothing for a ray along the plane or within a cosine of 1e-12 of it, measured against the unit normal', () => {
    const wall: Plane = { point: [0, 0, 0], normal: [0, 0, 1] };
    expect(rayPlane({ origin: [0, 1, 5], direction: [1, 0, 0] }, wall)).toBeNull();
    expect(rayPlane({ origin: [0, 1, 5], direction: [1, 0, 0] }, { point: [0, 0, 5], normal: [0, 0, 1] })).toBeNull();
    expect(rayPlane({ origin: [0, 1, 5], direction: [0, 1, -1e-12] }, wall)).toBeNull();
    expect(rayPlane({ origin: [0, 1, 5], direction: [0, 1, -1e-12] }, { ...wall, normal: [0, 0, 1000] })).toBeNull();
    // Just steeper than the threshold: a real, very distant hit.
    const far = rayPlane({ origin: [0, 1, 5], direction: [0, 1, -2e-12] }, wall);
    expect(far?.t).toBeCloseTo(2.5e12, 0);
    expect(far?.point[2]).toBe(0);
  });

  it('lands on the plane and on the ray for any ray that is not nearly parallel', () => {
    const dir = vec.filter((d) => Math.hypot(...d) > 0.1).map((d) => normalize(d));
    fc.assert(
      fc.property(plane, vec, dir, (pl, origin, direction) => {
        const n = normalize(pl.normal);
        fc.pre(Math.abs(n[0] * direction[0] + n[1] * direction[1] + n[2] * direction[2]) > 0.05);
        const hit = rayPlane({ origin, direction }, pl);
        expect(hit).not.toBeNull();
        expect(planeDistance(pl, hit!.point)).toBeCloseTo(0, 9);
        expectVecClose(hit!.point, [origin[0] + direction[0] * hit!.t, origin[1] + direction[1] * hit!.t, origin[2] + direction[2] * hit!.t], 1e-12);
      }),
      { seed: 56 },
    );
  });
});
