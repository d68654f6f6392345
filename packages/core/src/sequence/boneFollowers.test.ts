import { describe, expect, it } from 'vitest';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { spanningTree } from '../skeleton/spanningTree.ts';
import { boneFollowers, followerOrder, followSigns } from './boneFollowers.ts';
import type { SegmentTrack } from './segmentTrack.ts';

// An upper arm with a twist bone 0.3% off its line halfway along, a duplicate of the forearm's
// end, and a sleeve point off at 30°.
const arm = makeSkeleton({
  joints: [
    { name: 'shoulder', rest: [0, 0, 0] },
    { name: 'twist', rest: [0.15, 0.0005, 0] },
    { name: 'sleeve', rest: [0.1 * Math.cos(Math.PI / 6), 0.1 * Math.sin(Math.PI / 6), 0] },
    { name: 'elbow', rest: [0.3, 0, 0] },
    { name: 'elbowCopy', rest: [0.3, 0, 0] },
    { name: 'wrist', rest: [0.55, 0, 0] },
  ],
  segments: [
    ['shoulder', 'twist'],
    ['shoulder', 'sleeve'],
    ['shoulder', 'elbowCopy'],
    ['shoulder', 'elbow'],
    ['elbow', 'wrist'],
  ],
});
const rest = arm.joints.map((j) => j.rest);
const tree = spanningTree(arm, undefined, [0]);
const id = (name: string) => arm.joints.findIndex((j) => j.name === name);

describe('boneFollowers', () => {
  it('makes a twist bone along a longer bone, and a duplicate of it, follow that bone, but not a limb off its line', () => {
    const followers = boneFollowers(tree, arm, new Map(), rest);
    // elbow and elbowCopy are equally long and at one point: the first by id leads.
    expect([...followers].sort()).toEqual([
      [id('twist'), id('elbow')],
      [id('elbowCopy'), id('elbow')],
    ].sort());
  });

  it('leaves rigid units\' members to their unit', () => {
    const units = new Map([[id('twist'), { members: [id('twist'), id('sleeve')], anchors: [] }]]);
    expect(boneFollowers(tree, arm, units, rest).has(id('twist'))).toBe(false);
  });

  it('walks every follower right after its leader, keeping the rest of the order', () => {
    const followers = boneFollowers(tree, arm, new Map(), rest);
    const order = followerOrder(tree.order, followers);
    expect([...order].sort()).toEqual([...tree.order].sort());
    expect(order.indexOf(id('twist'))).toBeGreaterThan(order.indexOf(id('elbow')));
    expect(order.indexOf(id('elbowCopy'))).toBeGreaterThan(order.indexOf(id('elbow')));
    const others = order.filter((j) => !followers.has(j));
    expect(others).toEqual(tree.order.filter((j) => !followers.has(j)));
  });
});

/** A twist bone's track from a parent at the origin, one frame: in-picture length h along x, depth half along the view (z). */
const twistTrack = (h: number, half: number, allowed = 0): SegmentTrack => ({
  segment: 0,
  parent: 0,
  child: 1,
  length: Math.hypot(h, half),
  h: Float64Array.of(h),
  half: Float64Array.of(half),
  drawn: Uint8Array.of(1),
  e: Float64Array.of(1, 0, 0),
  d: Float64Array.of(0, 0, 1),
  allowed: Int8Array.of(allowed),
  accScale: 1,
  residual: 0,
  priors: [],
  hingesBelow: [],
  bodyFrame: null,
  exemplarAway: null,
});

describe('followSigns', () => {
  it('puts a twist bone on its bone\'s side of the picture plane', () => {
    const track = twistTrack(0.15, 0.05);
    expect(followSigns(track, 2, [[[0, 0, 0], [0, 0, 0], [0.3, 0, 0.1]]]).signs[0][0]).toBe(1);
    expect(followSigns(track, 2, [[[0, 0, 0], [0, 0, 0], [0.3, 0, -0.1]]]).signs[0][0]).toBe(-1);
  });

  it('tells the sides apart where the bone points along the viewing ray and its mirror lies on the same line', () => {
    const track = twistTrack(0.001, 0.11);
    expect(followSigns(track, 2, [[[0, 0, 0], [0, 0, 0], [-0.002, 0, 0.22]]]).signs[0][0]).toBe(1);
    expect(followSigns(track, 2, [[[0, 0, 0], [0, 0, 0], [-0.002, 0, -0.22]]]).signs[0][0]).toBe(-1);
  });

  it('keeps the animator\'s flip', () => {
    const { signs, margins } = followSigns(twistTrack(0.15, 0.05, -1), 2, [[[0, 0, 0], [0, 0, 0], [0.3, 0, 0.1]]]);
    expect(signs[0][0]).toBe(-1);
    expect(margins[0][0]).toBeGreaterThan(1e6);
  });
});
