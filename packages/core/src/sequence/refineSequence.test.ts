import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { projectPoint, type Camera } from '../camera/camera.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth, mpjpe, seededNormal } from '../../test-support/mocapDrawings.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { arbCamera, arbSkeleton } from '../../test-support/randomScenes.ts';
import { FRONT_ORTHO as ortho } from '../../test-support/cameraFixtures.ts';
import { distance, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import { makeSkeleton, type Skeleton } from '../skeleton/skeleton.ts';
import { flipOf } from '../solve/convertLine.ts';
import { makeProblem, type FrameInput, type FrameSolution, type SolveProblem } from '../solve/problem.ts';
import { restFrame, solveFrames } from '../solve/solveSequence.ts';
import { bipedPriors } from './posePriors.ts';
import { refineSequence, SEQUENCE_REFINE_DEFAULTS } from './refineSequence.ts';
import { solveAuto } from './solveAuto.ts';

const persp: Camera = { projection: 'perspective', position: [1, 1.4, 6], target: [0, 1, 0], up: [0, 1, 0], fovY: 40, width: 1280, height: 720 };

// A shoulder–elbow–wrist arm whose shoulder is pinned; the elbow turns about the vertical and the
// forearm bends, both smoothly, so the true motion has small accelerations.
const arm = makeSkeleton({
  joints: [
    { name: 'shoulder', rest: [0, 1, 0] },
    { name: 'elbow', rest: [0.3, 1, 0] },
    { name: 'wrist', rest: [0.6, 1, 0] },
  ],
  segments: [
    ['shoulder', 'elbow'],
    ['elbow', 'wrist'],
  ],
});
function armAt(t: number): WorldPoint[] {
  const a = 0.6 + 0.5 * Math.sin(t * 0.08);
  const b = 0.9 + 0.4 * Math.cos(t * 0.06);
  const elbow: WorldPoint = [0.3 * Math.cos(a), 1, 0.3 * Math.sin(a)];
  return [[0, 1, 0], elbow, [elbow[0] + 0.3 * Math.cos(a + b) * 0.8, 1 - 0.3 * 0.6, elbow[2] + 0.3 * Math.sin(a + b) * 0.8]];
}
const truth = Array.from({ length: 60 }, (_, t) => armAt(t));

/**
 * The motion drawn with jitter, shoulder pinned, and the true toward/away states given as the
 * animator's flips: the start then has every limb on its true side, and what is left to refine
 * is depth noise.
 */
function draw(problem: SolveProblem, motion: WorldPoint[][], jitterPx: number, seed: number): FrameInput[] {
  const randn = seededNormal(seed);
  return motion.map((pts) => ({
    targets: pts.map((p, j) => {
      const q = projectPoint(problem.camera, p)!;
      return (j === 0 ? q : [q[0] + jitterPx * randn(), q[1] + jitterPx * randn()]) as PixelPoint;
    }),
    pins: [pts[0]],
    flips: problem.skeleton.segments.map((s) => flipOf(problem.camera, pts[s.a], pts[s.b], 0) ?? undefined),
  }));
}

/** Mean pixel distance between the true motion's projection and the drawing (drawn joints only). */
function trueResidual(problem: SolveProblem, motion: WorldPoint[][], frames: FrameInput[]): number {
  let sum = 0;
  motion.forEach((pts, t) =>
    pts.forEach((p, j) => {
      const drawn = frames[t].targets[j];
      const q = projectPoint(problem.camera, p);
      if (drawn && q) sum += Math.hypot(q[0] - drawn[0], q[1] - drawn[1]);
    }),
  );
  return sum / (motion.length * motion[0].length);
}

const error = (motion: WorldPoint[][], solved: FrameSolution[]) =>
  motion.reduce((sum, pts, t) => sum + pts.reduce((s, p, j) => s + distance(p, solved[t].pose.positions[j]), 0), 0) / (motion.length * motion[0].length);
const worstLength = (skeleton: Skeleton, solved: FrameSolution[]) =>
  Math.max(...solved.flatMap((f) => skeleton.segments.map((s) => Math.abs(distance(f.pose.positions[s.a], f.pose.positions[s.b]) - s.length) / s.length)));

describe('refineSequence (global refinement over the sequence)', () => {
  it('leaves an exact drawing exactly as it was', () => {
    const problem = makeProblem(arm, ortho);
    const frames = draw(problem, truth, 0, 1);
    const start = solveAuto(problem, frames, { fps: 30, refineSequence: false }).frames;
    const refined = refineSequence(problem, frames, start, { fps: 30 });
    expect(refined.sweeps).toBe(0);
    expect(refined.frames).toEqual(start);
    expect(refined.cost.end).toBe(refined.cost.start);
  });

  it('returns a sequence too short to measure its noise as it is, and refines the shortest that can be (8 frames) without NaN', () => {
    for (const camera of [ortho, persp]) {
      const problem = makeProblem(arm, camera);
      const tiny = draw(problem, truth.slice(0, 4), 12, 3);
      const tinyStart = solveAuto(problem, tiny, { fps: 30, refineSequence: false }).frames;
      expect(refineSequence(problem, tiny, tinyStart, { fps: 30 }).frames).toEqual(tinyStart);
      for (const T of [8, 9]) {
        const motion = truth.slice(0, T);
        const frames = draw(problem, motion, 12, 3 + T);
        const start = solveAuto(problem, frames, { fps: 30, refineSequence: false }).frames;
        const refined = refineSequence(problem, frames, start, { fps: 30 });
        expect(refined.sweeps).toBeGreaterThan(0);
        expect(refined.cost.end).toBeLessThan(refined.cost.start);
        refined.frames.forEach((f) => expect(f.pose.positions.flat().every(Number.isFinite)).toBe(true));
        expect(worstLength(arm, refined.frames)).toBeLessThan(1e-9);
      }
    }
  });

  it('brings a jittery drawing of a smooth motion closer to the truth, its projection as near the drawing as the truth’s, every length exact', () => {
    for (const camera of [ortho, persp]) {
      const problem = makeProblem(arm, camera);
      const frames = draw(problem, truth, 3, 11);
      const start = solveAuto(problem, frames, { fps: 30, refineSequence: false }).frames;
      const refined = refineSequence(problem, frames, start, { fps: 30 });
      expect(refined.sweeps).toBeGreaterThan(0);
      expect(refined.cost.end).toBeLessThan(refined.cost.start);
      // Measured: 0.63 (orthographic) and 0.62 (perspective) of the start's error; 0.51 and 0.48
      // without the planted-foot term, for which the wrist, the drawing's lowest point and slow
      // in the picture, passes as a foot on the ground at times (its known false alarm).
      expect(error(truth, refined.frames)).toBeLessThan(0.7 * error(truth, start));
      expect(error(truth, refineSequence(problem, frames, start, { fps: 30, stillWeight: 0 }).frames)).toBeLessThan(0.55 * error(truth, start));
      // The projection stays about as close to the drawing as the true motion's own (measured 1.10
      // and 1.11 times it): the jitter is not drawn into 3D, nor the drawing given up for smoothness.
      const meanResidual = (fs: FrameSolution[]) => fs.reduce((s, f) => s + f.residualPx, 0) / fs.length;
      expect(meanResidual(refined.frames)).toBeLessThan(1.2 * trueResidual(problem, truth, frames));
      expect(worstLength(arm, refined.frames)).toBeLessThan(1e-9);
      refined.frames.forEach((f, t) => expect(f.pose.positions[0]).toEqual(truth[t][0]));
    }
  });

  it('holds a planted foot still: on a real walk drawn roughly, the ankles drift less where the capture holds them still, and the motion ends closer to it', () => {
    const clip = listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk_cc.bvh'))!;
    const walk = loadMocapTruth(clip, 30, 200);
    const scale = 1.7 / walk.mapping.figureHeight;
    const ankles = [walk.mapping.bipedJoint.leftAnkle!, walk.mapping.bipedJoint.rightAnkle!];
    for (const { name, camera } of benchmarkCameras(walk)) {
      const problem = makeProblem(walk.skeleton, camera);
      const frames = drawMocap(walk, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 7);
      const start = solveAuto(problem, frames, { fps: 30, priors: bipedPriors(walk.skeleton, walk.mapping.bipedJoint), rigidGroups: walk.mapping.rigidGroups, refineSequence: false }).frames;
      /** MPJPE (1.7 m figure) and the ankles' mean speed (m/s) in the frames where the capture's ankle moves under 0.2 m/s. */
      const measure = (stillWeight: number) => {
        const out = refineSequence(problem, frames, start, { fps: 30, stillWeight }).frames;
        let drift = 0;
        let n = 0;
        for (const j of ankles) {
          for (let t = 1; t < walk.frames.length; t++) {
            if (distance(walk.frames[t][j], walk.frames[t - 1][j]) * scale * 30 > 0.2) continue;
            drift += distance(out[t].pose.positions[j], out[t - 1].pose.positions[j]) * scale * 30;
            n++;
          }
        }
        return { error: mpjpe(walk, out.map((f) => f.pose.positions)) * scale, drift: drift / n };
      };
      const off = measure(0);
      const on = measure(SEQUENCE_REFINE_DEFAULTS.stillWeight);
      // Measured (side, three-quarter, front, orthographic): drift 0.30 / 0.59 / 0.64 / 0.75 m/s
      // without the term, 0.21 / 0.37 / 0.46 / 0.45 with it (the capture's: under 0.2);
      // error 28.0 / 52.5 / 52.7 / 64.0 mm without, 27.2 / 48.6 / 48.8 / 60.8 with.
      expect(on.drift, name).toBeLessThan(0.8 * off.drift);
      expect(on.error, name).toBeLessThan(off.error);
    }
  });

  it('the segment passes (a segment over the whole sequence at once) end lower and closer to the truth than as many frame passes', () => {
    const long = Array.from({ length: 240 }, (_, t) => armAt(t));
    for (const camera of [ortho, persp]) {
      const problem = makeProblem(arm, camera);
      const frames = draw(problem, long, 3, 23);
      const start = solveAuto(problem, frames, { fps: 30, refineSequence: false }).frames;
      const bySegment = refineSequence(problem, frames, start, { fps: 30, segmentSweeps: 3, sweeps: 0 });
      const byFrame = refineSequence(problem, frames, start, { fps: 30, segmentSweeps: 0, sweeps: 3 });
      // Measured: cost 0.31 (orthographic) and 0.28 (perspective) of the frame passes'; error 0.59 both.
      expect(bySegment.cost.end).toBeLessThan(0.5 * byFrame.cost.end);
      expect(error(long, bySegment.frames)).toBeLessThan(0.8 * error(long, byFrame.frames));
      expect(worstLength(arm, bySegment.frames)).toBeLessThan(1e-9);
      bySegment.frames.forEach((f, t) => expect(f.pose.positions[0]).toEqual(long[t][0]));
    }
  });

  it('on a motion with a sudden swing, the Cauchy loss on accelerations ends closer to the truth than the best quadratic', () => {
    // The elbow swings at a steady rate and turns back at once at frame 40 (a kick), otherwise smooth.
    const kick = Array.from({ length: 80 }, (_, t) => {
      const a = 0.3 + 0.03 * (40 - Math.abs(t - 40));
      const elbow: WorldPoint = [0.3 * Math.cos(a), 1, 0.3 * Math.sin(a)];
      return [[0, 1, 0], elbow, [elbow[0] + 0.24 * Math.cos(a + 1), 0.82, elbow[2] + 0.24 * Math.sin(a + 1)]] as WorldPoint[];
    });
    for (const camera of [ortho, persp]) {
      const problem = makeProblem(arm, camera);
      let robust = 0;
      let quadratic = 0;
      for (let seed = 1; seed <= 8; seed++) {
        const frames = draw(problem, kick, 2, seed);
        const start = solveAuto(problem, frames, { fps: 30, refineSequence: false }).frames;
        const cauchy = refineSequence(problem, frames, start, { fps: 30 });
        // The quadratic at its own best prior on the shared clips (30 rad/s²).
        const plain = refineSequence(problem, frames, start, { fps: 30, robustScale: Infinity, angularAcceleration: 30 });
        robust += error(kick, cauchy.frames);
        quadratic += error(kick, plain.frames);
        expect(cauchy.cost.end).toBeLessThanOrEqual(cauchy.cost.start);
        expect(worstLength(arm, cauchy.frames)).toBeLessThan(1e-9);
      }
      // Measured: 0.90 (orthographic) and 0.94 (perspective) of the quadratic's error. (Near the
      // kick itself it is 0.93 and 1.10: the gain is not only there.)
      expect(robust).toBeLessThan(0.97 * quadratic);
    }
  });

  it('never moves a limb through the picture plane: every toward/away state stays the start’s, or the animator’s where they gave one', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 1e6 }), fc.double({ min: 2, max: 12, noNaN: true }), fc.boolean(), fc.boolean(), (seed, jitter, perspective, given) => {
        const problem = makeProblem(arm, perspective ? persp : ortho);
        const frames = draw(problem, truth, jitter, seed).map((f) => (given ? f : { ...f, flips: undefined }));
        const start = solveAuto(problem, frames, { fps: 30, refineSequence: false }).frames;
        const refined = refineSequence(problem, frames, start, { fps: 30 });
        refined.frames.forEach((f, t) => expect(f.pose.flips).toEqual(start[t].pose.flips.map((flip, s) => frames[t].flips?.[s] ?? flip)));
      }),
      { seed: 20261214, numRuns: 40 },
    );
  });

  it('keeps a plane-locked joint on its plane in every frame', () => {
    const locked = makeSkeleton({
      joints: [
        { name: 'shoulder', rest: [0, 1, 0] },
        { name: 'elbow', rest: [0.3, 1, 0], lock: { point: [0, 1, 0], normal: [0, 1, 0] } },
        { name: 'wrist', rest: [0.6, 1, 0] },
      ],
      segments: [
        ['shoulder', 'elbow'],
        ['elbow', 'wrist'],
      ],
    });
    const problem = makeProblem(locked, persp);
    const frames = draw(problem, truth, 2, 5);
    const start = solveAuto(problem, frames, { fps: 30, refineSequence: false }).frames;
    const refined = refineSequence(problem, frames, start, { fps: 30 });
    for (const f of refined.frames) expect(Math.abs(f.pose.positions[1][1] - 1)).toBeLessThan(1e-9);
    expect(worstLength(locked, refined.frames)).toBeLessThan(1e-9);
  });

  it('never raises the total cost, keeps every length and pin, over random noise and seeds', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 1e6 }), fc.double({ min: 0.5, max: 8, noNaN: true }), fc.boolean(), (seed, jitter, perspective) => {
        const problem = makeProblem(arm, perspective ? persp : ortho);
        const motion = truth.slice(0, 24);
        const frames = draw(problem, motion, jitter, seed);
        const start = solveAuto(problem, frames, { fps: 30, refineSequence: false }).frames;
        const refined = refineSequence(problem, frames, start, { fps: 30, sweeps: 2 });
        expect(refined.cost.end).toBeLessThanOrEqual(refined.cost.start);
        expect(refined.reprojection + refined.smoothness).toBe(refined.cost.end);
        expect(worstLength(arm, refined.frames)).toBeLessThan(1e-9);
        refined.frames.forEach((f, t) => expect(f.pose.positions[0]).toEqual(motion[t][0]));
      }),
      { seed: 20261213, numRuns: 40 },
    );
  });

  it('on random skeletons (cycles too), cameras and wild drawings: finite, never costlier, no new strain', () => {
    let refinedRuns = 0;
    let runs = 0;
    fc.assert(
      fc.property(arbSkeleton({ cycles: true, maxJoints: 9 }), arbCamera, fc.integer({ min: 1, max: 1e6 }), (skeleton, camera, seed) => {
        const problem = makeProblem(skeleton, camera);
        const n = skeleton.joints.length;
        const rest = restFrame(problem).targets;
        const randn = seededNormal(seed);
        // A drawing that wanders around the rest pose's, with a joint now and then undrawn.
        const frames: FrameInput[] = Array.from({ length: 30 }, (_, t) => ({
          targets: rest.map((p, j) => (p && (t + j) % 11 !== 3 ? ([p[0] + 6 * t + 8 * randn(), p[1] + 8 * randn()] as PixelPoint) : undefined)),
        }));
        const start: FrameSolution[] = [];
        solveFrames(problem, frames, 'greedy', (sol) => start.push(sol));
        const refined = refineSequence(problem, frames, start, { fps: 24, sweeps: 2 });
        runs++;
        if (refined.sweeps > 0) refinedRuns++;
        expect(refined.cost.end).toBeLessThanOrEqual(refined.cost.start);
        refined.frames.forEach((f, t) => {
          expect(f.pose.positions.length).toBe(n);
          expect(f.pose.positions.every((p) => p.every(Number.isFinite))).toBe(true);
          expect(f.strained.length).toBeLessThanOrEqual(start[t].strained.length);
        });
      }),
      { seed: 7, numRuns: 150 },
    );
    // Most of these drawings are noisy enough to be refined, so the property is not vacuous.
    expect(refinedRuns).toBeGreaterThan(runs / 2);
  });
});
