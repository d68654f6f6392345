import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { listMocapClips, readMocapClip } from '../../test-support/mocapClips.ts';
import { straightArm } from '../../test-support/skeletonFixtures.ts';
import { bvhSkeletonPositions, bvhToSkeleton } from '../formats/bvh/bvhToSkeleton.ts';
import { parseBvh } from '../formats/bvh/parseBvh.ts';
import { quatDot, quatFromAxisAngle, quatRotate, type Quat } from '../math/quat.ts';
import { cross, direction, dot, length, normalize, sub, type WorldPoint } from '../math/vec3.ts';
import { segmentFrames } from './segmentFrames.ts';
import { makeSkeleton, type Skeleton } from './skeleton.ts';
import { spanningTree } from './spanningTree.ts';

/** Angle in radians between two rotations. */
const angleBetween = (a: Quat, b: Quat) => 2 * Math.acos(Math.min(1, Math.abs(quatDot(a, b))));

const biped = (): Skeleton =>
  makeSkeleton({
    joints: [
      { name: 'hips', rest: [0, 1, 0] },
      { name: 'spine', rest: [0, 1.3, 0] },
      { name: 'leftHip', rest: [0.1, 0.95, 0] },
      { name: 'leftKnee', rest: [0.1, 0.5, 0] },
      { name: 'rightHip', rest: [-0.1, 0.95, 0] },
      { name: 'rightKnee', rest: [-0.1, 0.5, 0] },
    ],
    segments: [
      ['hips', 'spine'],
      ['hips', 'leftHip'],
      ['leftHip', 'leftKnee'],
      ['hips', 'rightHip'],
      ['rightHip', 'rightKnee'],
    ],
  });

describe('segmentFrames', () => {
  it('is the identity for every joint at the rest pose', () => {
    const s = biped();
    const q = segmentFrames(s, spanningTree(s, 0), [s.joints.map((j) => j.rest)]);
    for (const r of q[0]) expectVecClose(r, [0, 0, 0, 1], 1e-15);
  });

  it('does not spin a limb that swings in a plane: every rotation is about the plane normal', () => {
    const s = straightArm();
    const frames: WorldPoint[][] = [0.3, 1.1, 2.0].map((a) => [
      [0, 0, 0],
      [Math.cos(a), Math.sin(a), 0],
      [Math.cos(a) + Math.cos(2 * a), Math.sin(a) + Math.sin(2 * a), 0],
    ]);
    const q = segmentFrames(s, spanningTree(s, 0), frames);
    q.forEach((frame, f) => {
      const a = [0.3, 1.1, 2.0][f];
      expectVecClose(frame[1], quatFromAxisAngle([0, 0, 1], a), 1e-12, `elbow, frame ${f}`);
      expectVecClose(frame[2], quatFromAxisAngle([0, 0, 1], 2 * a), 1e-12, `wrist, frame ${f}`);
    });
  });

  it('turns a hips root with its legs: a quarter turn of the whole figure is a quarter turn of every joint', () => {
    const s = biped();
    const turn = quatFromAxisAngle([0, 1, 0], Math.PI / 2);
    const frames = [s.joints.map((j) => quatRotate(turn, j.rest))];
    const q = segmentFrames(s, spanningTree(s, 0), frames);
    for (const r of q[0]) expect(angleBetween(r, turn)).toBeLessThan(1e-7);
  });

  it('turns each bone\'s rest segment onto its current direction, for any motion of a random tree (property)', () => {
    const vec = fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }));
    fc.assert(
      fc.property(fc.array(fc.nat(), { minLength: 1, maxLength: 9 }), fc.array(vec, { minLength: 10, maxLength: 10 }), fc.array(fc.array(vec, { minLength: 10, maxLength: 10 }), { minLength: 1, maxLength: 5 }), (parents, rest, motion) => {
        const n = parents.length + 1;
        const parent = [-1, ...parents.map((p, i) => p % (i + 1))];
        const s = makeSkeleton({
          joints: rest.slice(0, n).map((r, j) => ({ name: `j${j}`, rest: r as WorldPoint })),
          segments: parent.slice(1).map((p, i) => [`j${p}`, `j${i + 1}`]),
        });
        const frames = motion.map((m) => m.slice(0, n) as WorldPoint[]);
        const q = segmentFrames(s, spanningTree(s, 0), frames);
        q.forEach((frame, f) => {
          for (let j = 1; j < n; j++) {
            const r = sub(s.joints[j].rest, s.joints[parent[j]].rest);
            const c = sub(frames[f][j], frames[f][parent[j]]);
            if (length(r) < 1e-6 || length(c) < 1e-6) continue;
            expect(length(cross(normalize(quatRotate(frame[j], r)), normalize(c)))).toBeLessThan(1e-9);
            expect(Math.abs(Math.hypot(...frame[j]) - 1)).toBeLessThan(1e-12);
          }
          if (f > 0) for (let j = 0; j < n; j++) expect(quatDot(frame[j], q[f - 1][j])).toBeGreaterThanOrEqual(0);
        });
      }),
      { seed: 11, numRuns: 200 },
    );
  });

  it('keeps a forearm folding back past its upper arm from flipping its twist in one frame', () => {
    // The wrist sweeps around a path passing 0.5° from straight back along the upper arm,
    // where the swing axis relative to the parent turns half a circle within a few frames.
    const s = straightArm();
    const frames: WorldPoint[][] = [];
    for (let k = 0; k <= 200; k++) {
      const t = -1 + k / 100;
      const dir = normalize([-Math.cos(t * 0.3), Math.sin(t * 0.3), 0.0087]);
      frames.push([
        [0, 0, 0],
        [1, 0, 0],
        [1 + dir[0], dir[1], dir[2]],
      ]);
    }
    const q = segmentFrames(s, spanningTree(s, 0), frames);
    let worstStep = 0;
    for (let f = 1; f < q.length; f++) worstStep = Math.max(worstStep, angleBetween(q[f][2], q[f - 1][2]));
    // The wrist direction itself moves 0.003 rad per frame; allow a modest twist on top.
    expect(worstStep).toBeLessThan(0.2);
  });

  it('never spins a bone on real mocap: each frame it turns at most its parent\'s turn + its own swing + 15° of twist catch-up', () => {
    // A spinning joint would turn far more than its segment moves; the 15° is the most the
    // twist may catch up per frame after a fold (see segmentFrames). Every clip, every frame.
    const deg = (r: number) => (r * 180) / Math.PI;
    for (const info of listMocapClips()) {
      const parsed = parseBvh(readMocapClip(info));
      if (!parsed.ok) throw new Error(parsed.error);
      for (const majorLimbs of [true, false]) {
        const made = bvhToSkeleton(parsed.clip, { majorLimbs });
        if (!made.ok) throw new Error(made.error);
        const frames = Array.from({ length: parsed.clip.frameCount }, (_, f) => bvhSkeletonPositions(parsed.clip, made.mapping, f));
        const tree = spanningTree(made.skeleton);
        const q = segmentFrames(made.skeleton, tree, frames);
        for (let f = 1; f < q.length; f++) {
          for (const j of tree.order) {
            const p = tree.parent[j];
            if (p < 0) continue;
            const swingStep = Math.acos(Math.max(-1, Math.min(1, dot(direction(frames[f - 1][p], frames[f - 1][j]), direction(frames[f][p], frames[f][j])))));
            const excess = deg(angleBetween(q[f][j], q[f - 1][j])) - deg(angleBetween(q[f][p], q[f - 1][p])) - deg(swingStep);
            if (excess > 15 + 1e-6) throw new Error(`${info.file}: ${made.skeleton.joints[j].name} turned ${excess.toFixed(1)}° too far at frame ${f}`);
          }
        }
      }
    }
  });
});
