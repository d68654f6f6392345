import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import type { Camera } from '../camera/camera.ts';
import type { PixelPoint } from '../math/vec3.ts';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { makeProblem, type FrameInput } from '../solve/problem.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth } from '../../test-support/mocapDrawings.ts';
import { estimateDrawingScale, rescaleDrawing } from './drawingScale.ts';

const clip = listMocapClips()[0];
const truth = loadMocapTruth(clip, 30, 300);

/** The true relative scale of each frame of a drawing: its root-to-joint vectors against the exact drawing's. */
function trueScale(drawn: FrameInput[], exact: FrameInput[]): number[] {
  const r = truth.root;
  return drawn.map((f, t) => {
    const j = f.targets.findIndex((p, k) => k !== r && p && Math.hypot(p[0] - f.targets[r]![0], p[1] - f.targets[r]![1]) > 50);
    const d = f.targets[j]!;
    const e = exact[t].targets[j]!;
    const o = f.targets[r]!;
    return Math.hypot(d[0] - o[0], d[1] - o[1]) / Math.hypot(e[0] - o[0], e[1] - o[1]);
  });
}

const logRms = (xs: number[]) => {
  const logs = xs.map(Math.log);
  const mean = logs.reduce((a, b) => a + b, 0) / logs.length;
  return Math.sqrt(logs.reduce((a, b) => a + (b - mean) ** 2, 0) / logs.length);
};

describe('estimateDrawingScale (per-frame drawing scale over the sequence)', () => {
  it('leaves an exact drawing of a real capture at scale 1 in every frame, on every camera', () => {
    for (const { name, camera } of benchmarkCameras(truth)) {
      const problem = makeProblem(truth.skeleton, camera);
      const frames = drawMocap(truth, camera, { kind: 'exact' });
      const estimate = estimateDrawingScale(problem, frames, truth.frames);
      expect(estimate.applied, name).toBe(false);
      expect(Array.from(estimate.scale).every((s) => s === 1), name).toBe(true);
    }
  });

  it('finds a drawing whose size drifts from frame to frame, and removes at least a quarter of the drift where it applies', () => {
    let applied = 0;
    for (const { name, camera } of benchmarkCameras(truth)) {
      const problem = makeProblem(truth.skeleton, camera);
      const exact = drawMocap(truth, camera, { kind: 'exact' }, 3);
      const drifting = drawMocap(truth, camera, { kind: 'exact', scaleWalk: 0.004 }, 3);
      const real = trueScale(drifting, exact);
      const estimate = estimateDrawingScale(problem, drifting, truth.frames);
      if (!estimate.applied) continue;
      applied++;
      const error = real.map((s, t) => s / estimate.scale[t]);
      // Measured on this clip: 0.30 (side), 0.51 (three-quarter), 0.68 (orthographic) of the drift
      // left after the correction; the front view's drift (2.0%) is not told from the pose.
      expect(logRms(error), name).toBeLessThan(0.75 * logRms(real));
      expect(estimate.pValue, name).toBeLessThanOrEqual(0.05);
    }
    expect(applied).toBeGreaterThanOrEqual(3);
  });

  it('is not fooled by limbs drawn 5% off at random in every frame', () => {
    for (const { name, camera } of benchmarkCameras(truth)) {
      const problem = makeProblem(truth.skeleton, camera);
      const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 9);
      expect(estimateDrawingScale(problem, frames, truth.frames).applied, name).toBe(false);
    }
  });
});

describe('rescaleDrawing', () => {
  const stick = makeSkeleton({
    joints: [
      { name: 'a', rest: [0, 0, 0] },
      { name: 'b', rest: [1, 0, 0] },
      { name: 'c', rest: [2, 0, 0] },
      { name: 'lone', rest: [5, 0, 0] },
      { name: 'lone2', rest: [6, 0, 0] },
    ],
    segments: [
      ['a', 'b'],
      ['b', 'c'],
      ['lone', 'lone2'],
    ],
  });
  const camera: Camera = { projection: 'orthographic', position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], viewHeight: 10, width: 100, height: 100 };
  const problem = makeProblem(stick, camera);

  it('divides each part by the frame scale about the part root’s drawn point (or the part’s centroid where the root is not drawn)', () => {
    const frame: FrameInput = { targets: [[10, 10], [20, 10], [30, 14], undefined, [80, 40]] };
    const two: FrameInput = { targets: [[10, 10], [20, 10], [30, 14], [70, 40], [80, 40]] };
    const [out, out2] = rescaleDrawing(problem, [frame, two], [2, 0.5]);
    // Part 1 is rooted at b (its central joint): points move halfway towards b.
    expect(out.targets.slice(0, 3)).toEqual([[15, 10], [20, 10], [25, 12]]);
    // The lone part: root not drawn in frame 0, so about its only drawn point (unchanged).
    expect(out.targets[4]).toEqual([80, 40]);
    expect(out.targets[3]).toBeUndefined();
    // Scale 0.5 doubles the distances from the root.
    expect(out2.targets.slice(0, 3)).toEqual([[0, 10], [20, 10], [40, 18]]);
  });

  it('returns a frame of scale 1 as it is, and undoes itself with the inverse scale', () => {
    fc.assert(
      fc.property(
        fc.array(fc.tuple(fc.double({ min: -500, max: 500, noNaN: true }), fc.double({ min: -500, max: 500, noNaN: true })), { minLength: 5, maxLength: 5 }),
        fc.double({ min: 0.5, max: 2, noNaN: true }),
        (points, s) => {
          const frame: FrameInput = { targets: points as PixelPoint[] };
          expect(rescaleDrawing(problem, [frame], [1])[0]).toBe(frame);
          const back = rescaleDrawing(problem, rescaleDrawing(problem, [frame], [s]), [1 / s])[0];
          back.targets.forEach((p, j) => {
            expect(p![0]).toBeCloseTo(points[j][0], 9);
            expect(p![1]).toBeCloseTo(points[j][1], 9);
          });
        },
      ),
      { seed: 20261213, numRuns: 200 },
    );
  });
});
