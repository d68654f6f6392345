import fc from 'fast-check';
import type { Camera } from '../src/camera/camera.ts';
import type { PixelPoint, Vec3, WorldPoint } from '../src/math/vec3.ts';
import { makeSkeleton, type Joint, type Skeleton } from '../src/skeleton/skeleton.ts';

const coord = fc.double({ min: -3, max: 3, noNaN: true, noDefaultInfinity: true });
const vec = fc.tuple(coord, coord, coord) as fc.Arbitrary<Vec3>;

/** A random point skeleton: a random tree, optionally closed into cycles, with some coincident joints. */
export const arbSkeleton = (opts: { cycles: boolean; maxJoints?: number }): fc.Arbitrary<Skeleton> =>
  fc
    .integer({ min: 2, max: opts.maxJoints ?? 12 })
    .chain((n) =>
      fc.record({
        rest: fc.array(vec, { minLength: n, maxLength: n }),
        parents: fc.array(fc.nat(), { minLength: n - 1, maxLength: n - 1 }),
        extra: opts.cycles ? fc.array(fc.tuple(fc.nat(), fc.nat()), { maxLength: 3 }) : fc.constant([]),
        coincide: fc.array(fc.boolean(), { minLength: n, maxLength: n }),
      }),
    )
    .map(({ rest, parents, extra, coincide }) => {
      const n = rest.length;
      const parentOf = (i: number) => parents[i - 1] % i;
      // Coincident joints make zero-length segments, a degenerate case the solver must survive.
      const pts = rest.map((p, i): WorldPoint => (i > 0 && coincide[i] && coincide[0] ? [...rest[parentOf(i)]] : p));
      const joints: Joint[] = pts.map((p, i) => ({ name: `j${i}`, rest: p }));
      const segments: [string, string][] = [];
      const seen = new Set<string>();
      const addSeg = (a: number, b: number) => {
        const key = a < b ? `${a}-${b}` : `${b}-${a}`;
        if (a === b || seen.has(key)) return;
        seen.add(key);
        segments.push([`j${a}`, `j${b}`]);
      };
      for (let i = 1; i < n; i++) addSeg(parentOf(i), i);
      for (const [a, b] of extra) addSeg(a % n, b % n);
      return makeSkeleton({ joints, segments });
    });

/** A random camera looking roughly at the origin from a few metres, perspective or orthographic. */
export const arbCamera: fc.Arbitrary<Camera> = fc
  .record({
    persp: fc.boolean(),
    az: fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }),
    el: fc.double({ min: -1.2, max: 1.2, noNaN: true }),
    dist: fc.double({ min: 2, max: 20, noNaN: true }),
    fov: fc.double({ min: 10, max: 90, noNaN: true }),
  })
  .map(({ persp, az, el, dist, fov }): Camera => {
    const position: WorldPoint = [dist * Math.cos(el) * Math.sin(az), dist * Math.sin(el), dist * Math.cos(el) * Math.cos(az)];
    const base = { position, target: [0, 0, 0] as WorldPoint, up: [0, 1, 0] as Vec3, width: 1280, height: 720 };
    return persp ? { ...base, projection: 'perspective', fovY: fov } : { ...base, projection: 'orthographic', viewHeight: dist };
  });

/** Random drawn points: ordinary, missing, or absurdly far off the image. */
export const arbTargets = (n: number): fc.Arbitrary<(PixelPoint | undefined)[]> =>
  fc.array(
    fc.oneof(
      { weight: 6, arbitrary: fc.tuple(fc.double({ min: -200, max: 1500, noNaN: true }), fc.double({ min: -200, max: 900, noNaN: true })) },
      { weight: 1, arbitrary: fc.constant(undefined) },
      { weight: 1, arbitrary: fc.tuple(fc.double({ min: -1e9, max: 1e9, noNaN: true }), fc.double({ min: -1e9, max: 1e9, noNaN: true })) },
    ),
    { minLength: n, maxLength: n },
  ) as fc.Arbitrary<(PixelPoint | undefined)[]>;
