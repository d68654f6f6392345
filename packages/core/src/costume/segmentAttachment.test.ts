import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { listMocapClips, readMocapClip, type MocapClip } from '../../test-support/mocapClips.ts';
import { bvhSkeletonPositions, bvhToSkeleton } from '../formats/bvh/bvhToSkeleton.ts';
import { parseBvh } from '../formats/bvh/parseBvh.ts';
import { mat4TransformPoint, mat4TransformVector } from '../math/mat4.ts';
import { quatFromTo, quatRotate } from '../math/quat.ts';
import { add, anyPerpendicular, cross, direction, dot, length, scale, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { spanningTree } from '../skeleton/spanningTree.ts';
import { attachmentMatrix, segmentMotion } from './segmentAttachment.ts';

const leg = () =>
  makeSkeleton({
    joints: [
      { name: 'hip', rest: [0, 1, 0] },
      { name: 'knee', rest: [0, 0.5, 0] },
    ],
    segments: [['hip', 'knee']],
  });

/** Signed angle from u to v about unit axis n, both first projected onto the plane normal to n. */
function angleAbout(u: Vec3, v: Vec3, n: Vec3): number {
  const pu = sub(u, scale(n, dot(u, n)));
  const pv = sub(v, scale(n, dot(v, n)));
  return Math.atan2(dot(cross(pu, pv), n), dot(pu, pv));
}

/** A shared clip's major limbs, every captured frame, and their segment motion. */
function clipMotion(info: MocapClip) {
  const parsed = parseBvh(readMocapClip(info));
  if (!parsed.ok) throw new Error(parsed.error);
  const made = bvhToSkeleton(parsed.clip, { majorLimbs: true });
  if (!made.ok) throw new Error(made.error);
  const frames = Array.from({ length: parsed.clip.frameCount }, (_, f) => bvhSkeletonPositions(parsed.clip, made.mapping, f));
  return { made, frames, m: segmentMotion(made.skeleton, frames) };
}

describe('segment hookup', () => {
  it('leaves an object where it is in the rest pose', () => {
    const s = leg();
    const m = segmentMotion(s, [s.joints.map((j) => j.rest)], spanningTree(s, 0));
    expectVecClose(mat4TransformPoint(attachmentMatrix(m, 0, 0), [0.1, 0.7, 0.2]), [0.1, 0.7, 0.2], 1e-15);
  });

  it('carries a point on a thigh swung forward by a quarter turn to exactly where the limb takes it', () => {
    const s = leg();
    // Hip stays, knee swings from straight down to straight forward (+z): a +90° turn about +x... of −y onto +z.
    const m = segmentMotion(s, [[[0, 1, 0], [0, 1, 0.5]]], spanningTree(s, 0));
    const M = attachmentMatrix(m, 0, 0);
    // A point 0.3 m down the thigh and 0.1 m to the side (+x) keeps its side and goes 0.3 m forward.
    expectVecClose(mat4TransformPoint(M, [0.1, 0.7, 0]), [0.1, 1, 0.3], 1e-12);
    // The point in front of the thigh (+z) ends up above it (+y).
    expectVecClose(mat4TransformPoint(M, [0, 0.7, 0.1]), [0, 1.1, 0.3], 1e-12);
  });

  it('adds the animator\'s twist about the limb from anchor to tip (right-handed)', () => {
    const s = leg();
    const m = segmentMotion(s, [s.joints.map((j) => j.rest)], spanningTree(s, 0));
    // Limb points down (−y); a +90° twist about −y turns +x into +z.
    expectVecClose(mat4TransformVector(attachmentMatrix(m, 0, 0, Math.PI / 2), [1, 0, 0]), [0, 0, 1], 1e-12);
    expectVecClose(mat4TransformPoint(attachmentMatrix(m, 0, 0, Math.PI / 2), [0.1, 0.7, 0]), [0, 0.7, 0.1], 1e-12);
  });

  it('swings a segment left out of the tree (it closes a loop) minimally from its anchor', () => {
    const tri = makeSkeleton({
      joints: [
        { name: 'a', rest: [0, 0, 0] },
        { name: 'b', rest: [1, 0, 0] },
        { name: 'c', rest: [0, 1, 0] },
      ],
      segments: [['a', 'b'], ['a', 'c'], ['b', 'c']],
    });
    const tree = spanningTree(tri, 0);
    expect(tree.brokenSegmentIds).toEqual([2]);
    const frame: WorldPoint[] = [[0, 0, 0], [0, 1, 0], [-1, 0, 0]]; // turned 90° about +z
    const m = segmentMotion(tri, [frame], tree);
    const M = attachmentMatrix(m, 0, 2);
    expectVecClose(mat4TransformPoint(M, [0.5, 0.5, 0]), [-0.5, 0.5, 0], 1e-12);
    expectVecClose(mat4TransformPoint(M, [0.5, 0.5, 0.2]), [-0.5, 0.5, 0.2], 1e-12);
  });

  it('keeps an object attached in the rest pose fixed to its limb in every frame of every shared mocap clip, to 1e-9', () => {
    for (const info of listMocapClips()) {
      const { made, frames, m } = clipMotion(info);
      made.skeleton.segments.forEach((_, s) => {
        const a = m.anchor[s];
        const b = m.tip[s];
        const rest = m.rest;
        const axis = m.restAxis[s];
        // A point a third of the way down the limb, 0.05 m off it.
        const p = add(add(rest[a], scale(sub(rest[b], rest[a]), 1 / 3)), scale(anyPerpendicular(axis), 0.05));
        const along = dot(sub(p, rest[a]), axis);
        const off = length(sub(sub(p, rest[a]), scale(axis, along)));
        frames.forEach((pos, f) => {
          const q = mat4TransformPoint(attachmentMatrix(m, f, s), p);
          const cur = direction(pos[a], pos[b]);
          const rel = sub(q, pos[a]);
          const nowAlong = dot(rel, cur);
          const nowOff = length(sub(rel, scale(cur, nowAlong)));
          if (Math.abs(nowAlong - along) > 1e-9 || Math.abs(nowOff - off) > 1e-9) {
            throw new Error(`${info.file} segment ${s} frame ${f}: along ${nowAlong} vs ${along}, off ${nowOff} vs ${off}`);
          }
        });
      });
    }
  });

  it('never flips an attached object about its limb by more than 90° between consecutive frames on any shared mocap clip', () => {
    // Twist about a limb is only defined against the limb's own swing. Where the limb itself
    // turns past 90° in one frame (capture glitches: an iClone toe reverses within 1/120 s),
    // there is no twist to measure; those frames are counted and must stay rare.
    let worst = 0;
    let measured = 0;
    let glitches = 0;
    for (const info of listMocapClips()) {
      const { made, frames, m } = clipMotion(info);
      made.skeleton.segments.forEach((_, s) => {
        const side = anyPerpendicular(m.restAxis[s]);
        for (let f = 1; f < frames.length; f++) {
          const axisBefore = quatRotate(m.rotations[f - 1][s], m.restAxis[s]);
          const axisNow = quatRotate(m.rotations[f][s], m.restAxis[s]);
          if (dot(axisBefore, axisNow) < 0) {
            glitches++;
            continue;
          }
          measured++;
          // The twist: the side vector's turn about the limb beyond what the limb's own swing carries.
          const carried = quatRotate(quatFromTo(axisBefore, axisNow, anyPerpendicular(axisBefore)), quatRotate(m.rotations[f - 1][s], side));
          const twist = Math.abs(angleAbout(carried, quatRotate(m.rotations[f][s], side), axisNow));
          worst = Math.max(worst, twist);
          if (twist > Math.PI / 2) throw new Error(`${info.file} segment ${s}: twist flipped ${((twist * 180) / Math.PI).toFixed(1)}° at frame ${f}`);
        }
      });
    }
    expect(worst).toBeLessThan(Math.PI / 2);
    expect(glitches / measured).toBeLessThan(1e-4);
  });
});
