import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { cross, direction, distance, dot, length, normalize, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { quatFromAxisAngle, quatRotate } from '../math/quat.ts';
import { makeSkeleton, type Skeleton } from '../skeleton/skeleton.ts';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { arbSkeleton } from '../../test-support/randomScenes.ts';
import { straightArm } from '../../test-support/skeletonFixtures.ts';
import { easeTiming, inbetweenRig, sampleInbetween, type PoseKey } from './inbetween.ts';

const arm = straightArm();
/** The angle between two vectors, radians (atan2 keeps it exact near 0 and π). */
const angle = (u: Vec3, v: Vec3) => Math.atan2(length(cross(u, v)), dot(u, v));
const rig = inbetweenRig(arm, 0);
const at = (deg: number, shift = 0): WorldPoint[] => {
  const r = (deg * Math.PI) / 180;
  return [[shift, 0, 0], [shift + Math.cos(r), Math.sin(r), 0], [shift + 2 * Math.cos(r), 2 * Math.sin(r), 0]];
};

describe('sampleInbetween (splines through the joint nodes)', () => {
  it('passes through every key and holds the first and last pose outside them', () => {
    const keys: PoseKey[] = [{ time: 0, positions: at(0) }, { time: 8, positions: at(60) }, { time: 12, positions: at(90, 1) }];
    for (const k of keys) sampleInbetween(rig, keys, k.time).forEach((p, j) => expectVecClose(p, k.positions[j], 1e-12, `t=${k.time}`));
    sampleInbetween(rig, keys, -5).forEach((p, j) => expectVecClose(p, keys[0].positions[j], 0));
    sampleInbetween(rig, keys, 99).forEach((p, j) => expectVecClose(p, keys[2].positions[j], 0));
  });

  it('turns a limb halfway between two keys to exactly the middle angle', () => {
    const keys: PoseKey[] = [{ time: 0, positions: at(0) }, { time: 10, positions: at(90) }];
    sampleInbetween(rig, keys, 5).forEach((p, j) => expectVecClose(p, at(45)[j], 1e-12, `joint ${j}`));
  });

  it('holds a hold key until the next key', () => {
    const keys: PoseKey[] = [{ time: 0, positions: at(0), hold: true }, { time: 4, positions: at(90) }];
    sampleInbetween(rig, keys, 3.99).forEach((p, j) => expectVecClose(p, at(0)[j], 0));
  });

  it('eases: full slow-out leaves the key at rest, no ease keeps linear timing', () => {
    expect(easeTiming(0.5, 0, 0)).toBeCloseTo(0.5, 15);
    expect(easeTiming(0.25, 0, 0)).toBeCloseTo(0.25, 15);
    // Full ease on both sides is the smoothstep-like Bézier 3u² - 2u³.
    expect(easeTiming(0.25, 1, 1)).toBeCloseTo(3 * 0.0625 - 2 * 0.015625, 15);
    const slope = (e: number) => easeTiming(1e-6, e, 0) / 1e-6;
    expect(slope(1)).toBeLessThan(1e-5);
    expect(slope(0)).toBeCloseTo(1, 4);
  });

  it('keeps every segment length exact at any time, over random keys', () => {
    const angle = fc.double({ min: -180, max: 180, noNaN: true });
    fc.assert(
      fc.property(fc.array(fc.tuple(angle, fc.double({ min: -2, max: 2, noNaN: true })), { minLength: 2, maxLength: 6 }), fc.double({ min: 0, max: 1, noNaN: true }), (poses, f) => {
        const keys: PoseKey[] = poses.map(([a, s], i) => ({ time: i * 3 + (i % 2), positions: at(a, s), easeIn: (i % 3) / 2, easeOut: (i % 2) / 2 }));
        const t = f * keys[keys.length - 1].time;
        const pts = sampleInbetween(rig, keys, t);
        for (const s of arm.segments) expect(Math.abs(distance(pts[s.a], pts[s.b]) - s.length)).toBeLessThan(1e-12);
      }),
      { seed: 11, numRuns: 300 },
    );
  });

  it('refuses a time that is not a finite number', () => {
    const keys: PoseKey[] = [{ time: 0, positions: at(0) }, { time: 4, positions: at(90) }];
    for (const t of [NaN, Infinity, -Infinity]) expect(() => sampleInbetween(rig, keys, t)).toThrow(`sampleInbetween: time must be a finite number of frames, got ${t}`);
  });
});

describe('sampleInbetween: turns on the sphere', () => {
  const limb = makeSkeleton({ joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [0, 1, 0] }], segments: [['a', 'b']] });
  const limbRig = inbetweenRig(limb, 0);
  const pointing = (d: Vec3): WorldPoint[] => [[0, 0, 0], d];
  const deg = (r: number) => (r * 180) / Math.PI;

  it('turns a limb reversed between two keys at an even pace, at its full length', () => {
    const keys: PoseKey[] = [{ time: 0, positions: pointing([0, 1, 0]) }, { time: 10, positions: pointing([0, -1, 0]) }];
    for (let t = 0; t <= 10; t += 0.25) {
      const p = sampleInbetween(limbRig, keys, t);
      expect(Math.abs(distance(p[0], p[1]) - 1)).toBeLessThan(1e-9);
      expect(deg(angle([0, 1, 0], p[1]))).toBeCloseTo(18 * t, 9);
    }
  });

  it('turns a limb 170° at an even pace: 85° at the middle, 17° a frame', () => {
    const th = (170 * Math.PI) / 180;
    const keys: PoseKey[] = [{ time: 0, positions: pointing([0, 1, 0]) }, { time: 10, positions: pointing([Math.sin(th), Math.cos(th), 0]) }];
    for (let t = 0; t <= 10; t++) {
      const p = sampleInbetween(limbRig, keys, t);
      expect(Math.abs(distance(p[0], p[1]) - 1)).toBeLessThan(1e-9);
      expect(deg(Math.atan2(p[1][0], p[1][1]))).toBeCloseTo(17 * t, 9);
      expect(p[1][2]).toBe(0);
    }
  });

  it('turns an exactly reversed limb the way it was already turning, in the plane of its keys', () => {
    // Turning anticlockwise about z: in from +x of +y, through −x, out towards +x of −y.
    const s = Math.SQRT1_2;
    const keys: PoseKey[] = [
      { time: -10, positions: pointing([s, s, 0]) },
      { time: 0, positions: pointing([0, 1, 0]) },
      { time: 10, positions: pointing([0, -1, 0]) },
      { time: 20, positions: pointing([s, -s, 0]) },
    ];
    expectVecClose(sampleInbetween(limbRig, keys, 5)[1], [-1, 0, 0], 1e-12);
    for (let t = 0; t <= 10; t += 0.5) expect(sampleInbetween(limbRig, keys, t)[1][2]).toBe(0);
  });

  it('holds still between two keys with the same pose, for the root and for a limb, then moves on without overshoot', () => {
    const place = (x: number, deg: number): WorldPoint[] => [[x, 0, 0], [x + Math.sin((deg * Math.PI) / 180), Math.cos((deg * Math.PI) / 180), 0]];
    const keys: PoseKey[] = [{ time: 0, positions: place(0, 0) }, { time: 10, positions: place(0, 0) }, { time: 12, positions: place(1, 90) }, { time: 22, positions: place(1, 90) }];
    for (let t = 0; t <= 22; t += 0.125) {
      const p = sampleInbetween(limbRig, keys, t);
      const x = p[0][0];
      const angle = deg(Math.atan2(p[1][0] - x, p[1][1]));
      if (t <= 10) expect([x, angle]).toEqual([0, 0]);
      else if (t >= 12) {
        expect(x).toBeCloseTo(1, 14);
        expect(angle).toBeCloseTo(90, 12);
      } else {
        expect(x).toBeGreaterThanOrEqual(0);
        expect(x).toBeLessThanOrEqual(1);
      }
    }
    // The move between the pauses starts and ends at rest: the Hermite basis with both tangents zero.
    expect(sampleInbetween(limbRig, keys, 10.5)[0][0]).toBeCloseTo(3 * 0.0625 - 2 * 0.015625, 14);
  });
});

describe('sampleInbetween: cycles and plane locks', () => {
  const lengthError = (skeleton: Skeleton, pts: WorldPoint[]) => Math.max(...skeleton.segments.map((s) => Math.abs(distance(pts[s.a], pts[s.b]) - s.length) / s.length));

  it('keeps a four-bar linkage closed between its keys', () => {
    // Ground a–b fixed, crank a–c turning: each key solves the linkage exactly for the crank angle.
    const A: WorldPoint = [0, 0, 0];
    const B: WorldPoint = [2, 0, 0];
    const [l1, l2, l3] = [1, 1.6, 1.3];
    const linkage = (phi: number): WorldPoint[] => {
      const c: WorldPoint = [l1 * Math.cos(phi), l1 * Math.sin(phi), 0];
      const dx = B[0] - c[0];
      const dy = B[1] - c[1];
      const D = Math.hypot(dx, dy);
      const along = (l2 * l2 - l3 * l3 + D * D) / (2 * D);
      const h = Math.sqrt(l2 * l2 - along * along);
      return [A, B, c, [c[0] + (along * dx) / D - (h * dy) / D, c[1] + (along * dy) / D + (h * dx) / D, 0]];
    };
    const rest = linkage(1.2);
    const fourBar = makeSkeleton({ joints: ['a', 'b', 'c', 'd'].map((name, i) => ({ name, rest: rest[i] })), segments: [['a', 'b'], ['a', 'c'], ['c', 'd'], ['d', 'b']] });
    const r = inbetweenRig(fourBar);
    expect(r.tree.brokenSegmentIds.length).toBe(1);
    const keys: PoseKey[] = [0.6, 1.2, 1.9, 2.4].map((phi, i) => ({ time: i * 8, positions: linkage(phi), easeIn: i === 2 ? 1 : 0 }));
    for (let t = 0.35; t < 24; t += 0.7) expect(lengthError(fourBar, sampleInbetween(r, keys, t))).toBeLessThan(1e-9);
  });

  it('turns a rigid triangle turned right round about one axis, rigid all the way', () => {
    const tri = makeSkeleton({ joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [1, 0, 0] }, { name: 'c', rest: [0.5, 0.8, 0] }], segments: [['a', 'b'], ['b', 'c'], ['c', 'a']] });
    const r = inbetweenRig(tri, 0);
    const turned = (th: number): WorldPoint[] => tri.joints.map((j) => [j.rest[0] * Math.cos(th) - j.rest[1] * Math.sin(th), j.rest[0] * Math.sin(th) + j.rest[1] * Math.cos(th), 0]);
    // Both limbs from a reverse exactly: each on its own would turn about its own perpendicular.
    const keys: PoseKey[] = [{ time: 0, positions: turned(0) }, { time: 10, positions: turned(Math.PI) }];
    for (let t = 0.5; t < 10; t += 0.5) {
      const p = sampleInbetween(r, keys, t);
      expect(lengthError(tri, p)).toBeLessThan(1e-9);
      p.forEach((q, j) => expectVecClose(q, turned((Math.PI * t) / 10)[j], 1e-12, `t=${t} joint ${j}`));
    }
  });

  it('keeps a plane-locked joint on its plane between keys, at exact lengths', () => {
    const locked = makeSkeleton({
      joints: [{ name: 'a', rest: [0, 1, 0] }, { name: 'b', rest: [0, 0, 0], lock: { point: [0, 0, 0], normal: [0, 2, 0] } }, { name: 'c', rest: [0, 2, 0] }],
      segments: [['a', 'b'], ['a', 'c']],
    });
    const r = inbetweenRig(locked);
    expect(r.tree.roots[0]).toBe(0);
    const pose = (x: number, ang: number): WorldPoint[] => {
      const a: WorldPoint = [x + Math.sin(ang), Math.cos(ang), 0];
      return [a, [x, 0, 0], [a[0], a[1] + 1, 0]];
    };
    const keys: PoseKey[] = [{ time: 0, positions: pose(0, 0) }, { time: 10, positions: pose(1, 0.8) }, { time: 20, positions: pose(2, 0) }];
    for (let t = 0.25; t < 20; t += 0.5) {
      const p = sampleInbetween(r, keys, t);
      expect(Math.abs(p[1][1])).toBeLessThan(1e-12);
      expect(lengthError(locked, p)).toBeLessThan(1e-9);
    }
  });
});

describe('sampleInbetween: lengths over random skeletons', () => {
  /** A pose of `skeleton`'s tree from a root position and a direction per joint (its parent segment's). */
  const posed = (skeleton: Skeleton, root: WorldPoint, dirs: Vec3[]): WorldPoint[] => {
    const { tree } = inbetweenRig(skeleton, 0);
    const out: WorldPoint[] = new Array(skeleton.joints.length);
    for (const j of tree.order) {
      const p = tree.parent[j];
      if (p < 0) out[j] = root;
      else {
        const d = normalize(dirs[j]);
        const L = skeleton.segments[tree.parentSegment[j]].length;
        out[j] = [out[p][0] + L * d[0], out[p][1] + L * d[1], out[p][2] + L * d[2]];
      }
    }
    return out;
  };
  const c = fc.double({ min: -2, max: 2, noNaN: true });
  const v3 = fc.tuple(c, c, c).filter((v) => Math.hypot(...v) > 1e-3) as fc.Arbitrary<Vec3>;

  it('keeps every length exact at random times, with eases, holds, uneven spacing and exactly reversed limbs', () => {
    fc.assert(
      fc.property(
        arbSkeleton({ cycles: false, maxJoints: 8 }),
        fc.array(fc.record({ gap: fc.double({ min: 0.1, max: 10, noNaN: true }), root: v3, dirs: fc.array(v3, { minLength: 8, maxLength: 8 }), reverse: fc.array(fc.boolean(), { minLength: 8, maxLength: 8 }), ease: fc.tuple(fc.double({ min: 0, max: 1, noNaN: true }), fc.double({ min: 0, max: 1, noNaN: true })), hold: fc.boolean() }), { minLength: 2, maxLength: 5 }),
        fc.double({ min: -0.1, max: 1.1, noNaN: true }),
        (skeleton, raw, f) => {
          let time = 0;
          let prev: Vec3[] = [];
          const keys: PoseKey[] = raw.map((k, i) => {
            // Some limbs turn exactly round from the key before: the case with no one plane to turn in.
            const dirs = k.dirs.map((d, j): Vec3 => (i > 0 && k.reverse[j] ? [-prev[j][0], -prev[j][1], -prev[j][2]] : d));
            prev = dirs;
            time += k.gap;
            return { time, positions: posed(skeleton, k.root, dirs), easeOut: k.ease[0], easeIn: k.ease[1], hold: k.hold && i % 2 === 1 };
          });
          const t = keys[0].time + f * (keys[keys.length - 1].time - keys[0].time);
          const pts = sampleInbetween(inbetweenRig(skeleton, 0), keys, t);
          for (const p of pts) expect(p.every(Number.isFinite)).toBe(true);
          for (const s of skeleton.segments) expect(Math.abs(distance(pts[s.a], pts[s.b]) - s.length)).toBeLessThanOrEqual(1e-9 * s.length + 1e-12);
        },
      ),
      { seed: 15, numRuns: 300 },
    );
  });

  it('turns every limb at an even pace between two plain keys: its angle from each key in proportion to the time', () => {
    fc.assert(
      fc.property(arbSkeleton({ cycles: false, maxJoints: 8 }), fc.array(v3, { minLength: 16, maxLength: 16 }), fc.array(fc.boolean(), { minLength: 8, maxLength: 8 }), fc.double({ min: 0, max: 1, noNaN: true }), (skeleton, dirs, reverse, f) => {
        const first = dirs.slice(0, 8).map((d) => normalize(d));
        const second = dirs.slice(8).map((d, j): Vec3 => (reverse[j] ? [-first[j][0], -first[j][1], -first[j][2]] : normalize(d)));
        const keys: PoseKey[] = [{ time: 2, positions: posed(skeleton, [0, 0, 0], first) }, { time: 7, positions: posed(skeleton, [1, 2, 3], second) }];
        const r = inbetweenRig(skeleton, 0);
        const pts = sampleInbetween(r, keys, 2 + 5 * f);
        expectVecClose(pts[0], [f, 2 * f, 3 * f], 1e-12, 'root');
        for (const j of r.tree.order) {
          const p = r.tree.parent[j];
          if (p < 0 || skeleton.segments[r.tree.parentSegment[j]].length < 1e-9) continue;
          const d = direction(pts[p], pts[j]);
          const total = angle(first[j], second[j]);
          expect(angle(first[j], d)).toBeCloseTo(f * total, 9);
          expect(angle(d, second[j])).toBeCloseTo((1 - f) * total, 9);
        }
      }),
      { seed: 16, numRuns: 300 },
    );
  });

  /** A random tree of 3..8 joints with one to three more segments, each closing a cycle. */
  const arbCyclic = fc
    .integer({ min: 3, max: 8 })
    .chain((n) =>
      fc.record({
        rest: fc.array(v3, { minLength: n, maxLength: n }),
        parents: fc.array(fc.double({ min: 0, max: 0.999, noNaN: true }), { minLength: n - 1, maxLength: n - 1 }),
        extra: fc.array(fc.tuple(fc.integer({ min: 0, max: n - 1 }), fc.integer({ min: 0, max: n - 1 })), { minLength: 1, maxLength: 3 }),
      }),
    )
    .map(({ rest, parents, extra }) => {
      const pairs = parents.map((x, i): [number, number] => [Math.floor(x * (i + 1)), i + 1]);
      const has = (a: number, b: number) => a === b || pairs.some(([p, q]) => (p === a && q === b) || (p === b && q === a));
      for (const [a, b] of extra) if (!has(a, b)) pairs.push([a, b]);
      return makeSkeleton({ joints: rest.map((p, i) => ({ name: `j${i}`, rest: p })), segments: pairs.map(([a, b]): [string, string] => [`j${a}`, `j${b}`]) });
    })
    // No limb so short that rounding alone is a sizeable share of it.
    .filter((sk) => sk.segments.length >= sk.joints.length && sk.segments.every((seg) => seg.length > 0.05));

  it('keeps every length exact at random times in skeletons with cycles, each key the rest pose turned rigidly', () => {
    const axisAngle = fc.tuple(v3, fc.double({ min: -3.1, max: 3.1, noNaN: true }));
    fc.assert(
      fc.property(arbCyclic, fc.array(axisAngle, { minLength: 2, maxLength: 4 }), fc.double({ min: 0, max: 1, noNaN: true }), (skeleton, turns, f) => {
        const keys: PoseKey[] = turns.map(([axis, a], i) => {
          const q = quatFromAxisAngle(normalize(axis), a);
          return { time: i * 5, positions: skeleton.joints.map((j) => quatRotate(q, j.rest)), easeIn: (i % 2) / 2 };
        });
        const pts = sampleInbetween(inbetweenRig(skeleton), keys, f * keys[keys.length - 1].time);
        for (const s of skeleton.segments) expect(Math.abs(distance(pts[s.a], pts[s.b]) - s.length)).toBeLessThanOrEqual(1e-9 * s.length);
      }),
      { seed: 17, numRuns: 300 },
    );
  });
});
