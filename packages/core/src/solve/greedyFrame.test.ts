import { describe, expect, it } from 'vitest';
import { projectPoint, type Camera } from '../camera/camera.ts';
import { distance, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { drawnTooLong } from './frameDiagnostics.ts';
import { greedyFrame } from './greedyFrame.ts';
import { makeProblem, type FrameInput } from './problem.ts';
import { refineFrame } from './refineFrame.ts';
import { restFrame } from './solveSequence.ts';

const ortho: Camera = {
  projection: 'orthographic',
  position: [0, 1, 10],
  target: [0, 1, 0],
  up: [0, 1, 0],
  viewHeight: 3,
  width: 900,
  height: 900,
};

const chain = makeSkeleton({
  joints: [
    { name: 'root', rest: [0, 1, 0] },
    { name: 'a', rest: [0.5, 1, 0] },
    { name: 'b', rest: [1, 1, 0] },
    { name: 'c', rest: [1.5, 1, 0] },
  ],
  segments: [
    ['root', 'a'],
    ['a', 'b'],
    ['b', 'c'],
  ],
});

const project = (problem: ReturnType<typeof makeProblem>, pts: WorldPoint[]): PixelPoint[] =>
  pts.map((p) => projectPoint(problem.camera, p)!);

describe('greedyFrame (the thesis InstantConversion)', () => {
  it('converts a chain segment by segment from its unmoved root, each limb tilting by its foreshortening (Figure 13)', () => {
    const problem = makeProblem(chain, ortho);
    const prev = restFrame(problem);
    // Root stays put in 2D; each later segment is drawn shorter: 0.5 * cos(30°), cos(60°), cos(0°).
    const truth: WorldPoint[] = [[0, 1, 0]];
    const angles = [Math.PI / 6, -Math.PI / 3, 0];
    for (const [i, t] of angles.entries()) {
      const p = truth[i];
      truth.push([p[0] + 0.5 * Math.cos(t), 1, p[2] + 0.5 * Math.sin(t)]);
    }
    const targets = project(problem, truth);
    const flips = [ 'toward', 'away', undefined ] as FrameInput['flips'];
    const sol = greedyFrame(problem, prev, { targets, flips });
    // The last limb lies in the screen plane, where depth is only good to sqrt(rounding).
    truth.forEach((p, j) => expectVecClose(sol.pose.positions[j], p, j === 3 ? 1e-7 : 1e-12, `joint ${j}`));
    expect(sol.placedBy).toEqual(['two-roots', 'two-roots', 'tangent']);
    expect(sol.pose.flips.slice(0, 2)).toEqual(['toward', 'away']);
    expect(sol.residualPx).toBeLessThan(1e-9);
    expect(sol.strained).toEqual([]);
  });

  it('inherits each segment state from the previous frame unless the frame overrides it', () => {
    const problem = makeProblem(chain, ortho);
    const prev = restFrame(problem);
    prev.pose.flips = ['away', 'away', 'away'];
    const truth: WorldPoint[] = [[0, 1, 0], [0.4, 1, -0.3], [0.8, 1, -0.6], [1.2, 1, -0.9]];
    const sol = greedyFrame(problem, prev, { targets: project(problem, truth) });
    truth.forEach((p, j) => expectVecClose(sol.pose.positions[j], p, 1e-12, `joint ${j}`));
    const flipped = greedyFrame(problem, prev, { targets: project(problem, truth), flips: [undefined, 'toward'] });
    expectVecClose(flipped.pose.positions[2], [0.8, 1, 0], 1e-12, 'b mirrored toward');
    expect(flipped.pose.flips).toEqual(['away', 'toward', 'away']);
  });

  it('keeps a segment whose ends are both plane-locked as placed and reports its strain (Figure 15)', () => {
    const locked = makeSkeleton({
      joints: [
        { name: 'l', rest: [0, 1, 0], lock: { point: [0, 0, 0], normal: [0, 0, 1] } },
        { name: 'r', rest: [1, 1, 0], lock: { point: [0, 0, 0.5], normal: [0, 0, 1] } },
      ],
      segments: [['l', 'r']],
    });
    const problem = makeProblem(locked, ortho);
    const targets = project(problem, [[0, 1, 0], [0.6, 1.2, 0]]);
    const sol = greedyFrame(problem, restFrame(problem), { targets });
    expectVecClose(sol.pose.positions[0], [0, 1, 0], 1e-12, 'l on its plane');
    expectVecClose(sol.pose.positions[1], [0.6, 1.2, 0.5], 1e-12, 'r on its plane');
    expect(sol.strained).toHaveLength(1);
    expect(sol.strained[0].length).toBeCloseTo(Math.hypot(0.6, 0.2, 0.5), 12);
    // The global solve keeps the length and both locks, landing as near the drawing as it can.
    const refined = refineFrame(problem, { targets }, sol);
    expect(refined.strained).toEqual([]);
    expect(refined.pose.positions[0][2]).toBeCloseTo(0, 12);
    expect(refined.pose.positions[1][2]).toBeCloseTo(0.5, 12);
    expect(Math.abs(distance(refined.pose.positions[0], refined.pose.positions[1]) - 1)).toBeLessThan(1e-12);
  });

  it('stops an over-long limb at its full length pointing at the cursor', () => {
    const problem = makeProblem(chain, ortho);
    const truth: WorldPoint[] = [[0, 1, 0], [0.5, 1, 0], [1, 1, 0], [1.5, 1, 0]];
    const targets = project(problem, truth);
    targets[3] = projectPoint(problem.camera, [2.5, 1, 0])!; // drawn a full length too far
    const sol = greedyFrame(problem, restFrame(problem), { targets });
    expect(sol.placedBy[2]).toBe('too-long');
    expectVecClose(sol.pose.positions[3], [1.5, 1, 0], 1e-12, 'c stops');
    expect(sol.residualPx).toBeGreaterThan(0);
    // The stored pose says the same of its drawing later, without the conversion's record.
    expect(drawnTooLong(problem, sol.pose.positions, targets)).toEqual([2]);
    expect(drawnTooLong(problem, truth, project(problem, truth))).toEqual([]);
    // A fraction of a pixel past the length is rounding in the drawing, not a limb drawn too long.
    const past = (px: number) => {
      const at = project(problem, truth);
      at[3] = [at[3]![0] + px, at[3]![1]];
      return drawnTooLong(problem, truth, at);
    };
    expect(past(0.3)).toEqual([]);
    expect(past(1)).toEqual([2]);
  });

  it('carries an undrawn joint rigidly with its placed neighbour', () => {
    const problem = makeProblem(chain, ortho);
    const targets: (PixelPoint | undefined)[] = project(problem, [[0, 1, 0], [0.5, 1, 0], [1, 1.2, 0.3], [0, 0, 0]]);
    targets[2] = undefined;
    targets[3] = undefined;
    const sol = greedyFrame(problem, restFrame(problem), { targets });
    expectVecClose(sol.pose.positions[2], [1, 1, 0], 1e-12, 'b rigid');
    expectVecClose(sol.pose.positions[3], [1.5, 1, 0], 1e-12, 'c rigid');
  });

  it('keeps the central joint depth and says so when nothing anchors a part', () => {
    const problem = makeProblem(chain, ortho);
    const truth: WorldPoint[] = [[0.2, 1.1, 0], [0.7, 1.1, 0], [1.2, 1.1, 0], [1.7, 1.1, 0]];
    const sol = greedyFrame(problem, restFrame(problem), { targets: project(problem, truth) });
    expect(sol.depthKeptAt).toEqual([1]);
    truth.forEach((p, j) => expectVecClose(sol.pose.positions[j], p, 1e-7, `joint ${j}`));
    expect(sol.pose.positions[1][2]).toBe(0);
  });

  it('places pinned joints at their pin and converts outwards from them', () => {
    const problem = makeProblem(chain, ortho);
    const truth: WorldPoint[] = [[0.1, 1, 0.2], [0.5, 1.2, 0.45], [0.9, 1.1, 0.2], [1.3, 1.3, 0]];
    const fixed = greedyFrame(problem, restFrame(problem), { targets: project(problem, truth), pins: [undefined, truth[1]] });
    // Lengths are not the rest lengths here, so only the pin and the segment lengths are checked.
    expectVecClose(fixed.pose.positions[1], truth[1], 0, 'pinned');
    for (const [s, seg] of chain.segments.entries()) {
      const l = distance(fixed.pose.positions[seg.a], fixed.pose.positions[seg.b]);
      expect(Math.abs(l - seg.length), `segment ${s}`).toBeLessThan(1e-12);
    }
  });

  it('never places a drawn joint behind a perspective camera where the other root is in front, in greedy or refine', () => {
    // A limb reaching from 5 cm in front of the eye: its sphere holds the eye, so the near
    // ("toward") root of its end's ray lies behind it. Before, that root was taken: the end the
    // image's diagonal off, 1000 px RMS, in greedy and in refine, whose cost is flat behind the eye.
    const stick = makeSkeleton({ joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [0, 0, -0.2] }], segments: [['a', 'b']] });
    const lens: Camera = { projection: 'perspective', position: [0, 0, 0], target: [0, 0, -1], up: [0, 1, 0], fovY: 60, width: 1000, height: 1000 };
    const problem = makeProblem(stick, lens);
    const truth: WorldPoint[] = [[0, 0, -0.05], [0.1, 0, -0.05 - Math.sqrt(0.03)]];
    const frame: FrameInput = { targets: project(problem, truth), pins: [truth[0], undefined], flips: ['toward'] };
    const greedy = greedyFrame(problem, restFrame(problem), frame);
    const refined = refineFrame(problem, frame, greedy);
    for (const sol of [greedy, refined]) {
      expectVecClose(sol.pose.positions[1], truth[1], 1e-12, 'b');
      expect(sol.residualPx).toBeLessThan(1e-9);
      // The flip asked cannot be kept in front of the eye: the pose says where the limb is.
      expect(sol.pose.flips).toEqual(['away']);
    }
  });
});
