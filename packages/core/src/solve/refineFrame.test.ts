import { describe, expect, it } from 'vitest';
import { projectPoint, type Camera } from '../camera/camera.ts';
import { distance, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import { makeSkeleton, type Skeleton } from '../skeleton/skeleton.ts';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { closedQuad } from '../../test-support/skeletonFixtures.ts';
import { flipOf } from './convertLine.ts';
import { greedyFrame } from './greedyFrame.ts';
import { makeProblem, type FrameInput, type SolveProblem } from './problem.ts';
import { refineFrame, restoreConstraints } from './refineFrame.ts';
import { restFrame } from './solveSequence.ts';

const persp: Camera = {
  projection: 'perspective',
  position: [0.5, 1.2, 6],
  target: [0, 1, 0],
  up: [0, 1, 0],
  fovY: 35,
  width: 1920,
  height: 1080,
};

const leg = makeSkeleton({
  joints: [
    { name: 'hip', rest: [0, 1, 0], lock: { point: [0, 1, 0], normal: [0, 0, 1] } },
    { name: 'knee', rest: [0, 0.55, 0.05] },
    { name: 'ankle', rest: [0, 0.1, 0] },
    { name: 'toe', rest: [0, 0.05, 0.2] },
  ],
  segments: [
    ['hip', 'knee'],
    ['knee', 'ankle'],
    ['ankle', 'toe'],
  ],
});

const project = (problem: SolveProblem, pts: WorldPoint[]): PixelPoint[] => pts.map((p) => projectPoint(problem.camera, p)!);
const lengthsKept = (skeleton: Skeleton, pts: WorldPoint[]) =>
  skeleton.segments.every((s) => Math.abs(distance(pts[s.a], pts[s.b]) - s.length) <= 1e-9 * s.length);

describe('refineFrame (the global solve of one frame)', () => {
  it('returns an exact drawing unchanged', () => {
    const problem = makeProblem(leg, persp);
    const truth: WorldPoint[] = [[0.05, 1, 0], [0.1, 0.56, 0.12], [0.02, 0.13, 0.02], [0.05, 0.07, 0.22]];
    // Put the truth at the rest lengths by converting it once.
    const exact = greedyFrame(problem, restFrame(problem), { targets: project(problem, truth) }).pose.positions;
    const frame: FrameInput = { targets: project(problem, exact) };
    const greedy = greedyFrame(problem, restFrame(problem), frame);
    const refined = refineFrame(problem, frame, greedy);
    exact.forEach((p, j) => expectVecClose(refined.pose.positions[j], p, 1e-9, `joint ${j}`));
    expect(refined.residualPx).toBeLessThan(1e-6);
  });

  it('lets the ankle and foot slide with a knee dragged beyond reach, keeping every length', () => {
    const problem = makeProblem(leg, persp);
    const rest = restFrame(problem);
    const targets = [...rest.targets] as PixelPoint[];
    // Drag the knee far to the side: further than the thigh can reach from the locked hip.
    targets[1] = [targets[1][0] + 400, targets[1][1]];
    const frame: FrameInput = { targets, weights: [1, 50, 1, 1] };
    const greedy = greedyFrame(problem, rest, frame);
    const refined = refineFrame(problem, frame, greedy);
    expect(lengthsKept(leg, refined.pose.positions)).toBe(true);
    expect(refined.pose.positions[0][2]).toBeCloseTo(0, 12); // the hip stays on its lock plane
    const kneeError = (pts: WorldPoint[]) => distance([...projectPoint(problem.camera, pts[1])!, 0], [...targets[1], 0]);
    expect(kneeError(refined.pose.positions)).toBeLessThan(kneeError(greedy.pose.positions) / 2);
    const ankleMoved = distance(refined.pose.positions[2], rest.pose.positions[2]);
    const toeMoved = distance(refined.pose.positions[3], rest.pose.positions[3]);
    expect(ankleMoved).toBeGreaterThan(0.05);
    expect(toeMoved).toBeGreaterThan(0.05);
    // The knee goes as far toward the cursor as the thigh allows.
  });

  it('closes a cycle the greedy pass leaves strained', () => {
    const quad = closedQuad();
    const problem = makeProblem(quad, { ...persp, target: [0.5, 0.5, 0], position: [1, 1.5, 5] });
    // The square turned 40° about its vertical mid-line, drawn a few pixels off.
    const c = Math.cos((40 * Math.PI) / 180);
    const s = Math.sin((40 * Math.PI) / 180);
    const truth: WorldPoint[] = [[0.5 - 0.5 * c, 0, 0.5 * s], [0.5 + 0.5 * c, 0, -0.5 * s], [0.5 + 0.5 * c, 1, -0.5 * s], [0.5 - 0.5 * c, 1, 0.5 * s]];
    const targets = project(problem, truth).map(([u, v], j): PixelPoint => [u + 3 * Math.sin(j * 2.1), v + 3 * Math.cos(j * 1.3)]);
    const flips = quad.segments.map((s) => flipOf(problem.camera, truth[s.a], truth[s.b], 0)!);
    const frame: FrameInput = { targets, pins: [truth[0]], flips };
    const greedy = greedyFrame(problem, restFrame(problem), frame);
    expect(greedy.strained.map((s) => s.segment)).toEqual([2]);
    const refined = refineFrame(problem, frame, greedy);
    expect(refined.strained).toEqual([]);
    expect(lengthsKept(quad, refined.pose.positions)).toBe(true);
    expect(refined.residualPx).toBeLessThan(4);
    truth.forEach((p, j) => expect(distance(refined.pose.positions[j], p), `joint ${j}`).toBeLessThan(0.1));
  });

  it('keeps a segment between two plane-locked joints at its length on both planes (Figure 15)', () => {
    const bar = makeSkeleton({
      joints: [
        { name: 'l', rest: [0, 0, 0], lock: { point: [0, 0, 0], normal: [0, 1, 0] } },
        { name: 'r', rest: [1, 0, 0], lock: { point: [0, 0, 0], normal: [0, 1, 0] } },
      ],
      segments: [['l', 'r']],
    });
    const problem = makeProblem(bar, persp);
    // Both feet on the ground plane, the drawing a little too wide for the bar.
    const targets = project(problem, [[-0.1, 0, 0.1], [1.1, 0, -0.2]]);
    const greedy = greedyFrame(problem, restFrame(problem), { targets });
    expect(greedy.strained).toHaveLength(1);
    const refined = refineFrame(problem, { targets }, greedy);
    expect(refined.strained).toEqual([]);
    expect(refined.pose.positions[0][1]).toBeCloseTo(0, 12);
    expect(refined.pose.positions[1][1]).toBeCloseTo(0, 12);
    expect(Math.abs(distance(refined.pose.positions[0], refined.pose.positions[1]) - 1)).toBeLessThan(1e-12);
  });

  it('reports contradictory pins as strained instead of bending the truth', () => {
    const problem = makeProblem(leg, persp);
    const targets = restFrame(problem).targets as PixelPoint[];
    const frame: FrameInput = { targets, pins: [[0, 1, 0], [0, 0, 0]] };
    const refined = refineFrame(problem, frame, greedyFrame(problem, restFrame(problem), frame));
    expect(refined.strained.map((s) => s.segment)).toEqual([0]);
    expect(refined.strained[0].length).toBeCloseTo(1, 12);
  });
});

describe('restoreConstraints (the final projection, without a camera)', () => {
  it('closes a bent quad back to its lengths, a pinned corner staying put, each corner moving a little', () => {
    const quad = closedQuad();
    const bent: WorldPoint[] = [[0, 0, 0], [1.02, 0.01, 0], [1.03, 0.98, 0.02], [-0.01, 1.01, 0]];
    const out = restoreConstraints(quad, bent, [[0, 0, 0]]);
    expect(lengthsKept(quad, out)).toBe(true);
    expect(out[0]).toEqual([0, 0, 0]);
    out.forEach((p, j) => expect(distance(p, bent[j])).toBeLessThan(0.05));
  });

  it('puts a locked joint back on its plane and leaves an exact pose alone', () => {
    const rest = leg.joints.map((j) => j.rest);
    expect(restoreConstraints(leg, rest)).toEqual(rest);
    const off: WorldPoint[] = rest.map((p, j): WorldPoint => (j === 0 ? [p[0], p[1], p[2] + 0.03] : p));
    const out = restoreConstraints(leg, off);
    expect(Math.abs(out[0][2])).toBeLessThan(1e-12);
    expect(lengthsKept(leg, out)).toBe(true);
  });
});
