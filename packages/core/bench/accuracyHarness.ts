/**
 * The accuracy benchmark's measurements on one clip and camera: the thesis' greedy conversion with
 * flips inherited, the same with a perfect user pressing every flip that matters, and `auto`.
 */
import type { Camera } from '../src/camera/camera.ts';
import { distance, type WorldPoint } from '../src/math/vec3.ts';
import type { Flip } from '../src/skeleton/pose.ts';
import { bipedPriors } from '../src/sequence/posePriors.ts';
import { solveAuto } from '../src/sequence/solveAuto.ts';
import { greedyFrame } from '../src/solve/greedyFrame.ts';
import { makeProblem, type FrameInput, type PreviousFrame } from '../src/solve/problem.ts';
import { restFrame } from '../src/solve/solveSequence.ts';
import { drawMocap, mpjpe, trueFlips, type MocapTruth, type NoiseModel } from '../test-support/mocapDrawings.ts';

export interface RunScores {
  /** Metres, figure scaled to 1.7 m. */
  mpjpe: number;
  /** Share of (frame, segment) choices that matter (solutions > 3.4 cm apart) made right. */
  flipAccuracy: number;
  /** Presses per 100 frames a perfect user still needs. */
  pressesPer100: number;
  /** Largest relative segment-length error over all frames. */
  lengthError: number;
  /** Microseconds per frame. */
  usPerFrame: number;
}

export interface RunResult {
  greedyInherited: RunScores;
  greedyPressed: RunScores;
  auto: RunScores;
}

/** The gap between the two solutions above which a wrong flip counts: 3.4 cm on a 1.7 m figure. */
const pressGap = (truth: MocapTruth) => 0.034 * (truth.mapping.figureHeight / 1.7);

function lengthError(truth: MocapTruth, solved: WorldPoint[][]): number {
  let worst = 0;
  for (const pts of solved) {
    for (const s of truth.skeleton.segments) worst = Math.max(worst, Math.abs(distance(pts[s.a], pts[s.b]) - s.length) / s.length);
  }
  return worst;
}

export function runAccuracy(truth: MocapTruth, camera: Camera, noise: NoiseModel, seed: number): RunResult {
  const problem = makeProblem(truth.skeleton, camera);
  const drawn = drawMocap(truth, camera, noise, seed);
  const flips = trueFlips(truth, camera);
  const gap = pressGap(truth);
  const scale = 1.7 / truth.mapping.figureHeight;
  const T = drawn.length;

  const greedyRun = (pressing: boolean) => {
    const t0 = performance.now();
    let previous: PreviousFrame = restFrame(problem);
    const solved: WorldPoint[][] = [];
    let presses = 0;
    let right = 0;
    let counted = 0;
    for (let f = 0; f < T; f++) {
      const explicit: (Flip | undefined)[] = [];
      let sol = greedyFrame(problem, previous, { ...drawn[f], flips: explicit });
      // A perfect user presses the flip of every wrong limb whose two solutions are far apart,
      // outermost last: pressing a limb re-solves what hangs off it.
      for (let round = 0; pressing && round < truth.skeleton.segments.length; round++) {
        const wrong = sol.rootGap.findIndex((g, s) => g > gap && explicit[s] === undefined && sol.pose.flips[s] !== flips[f][s]);
        if (wrong < 0) break;
        explicit[wrong] = flips[f][wrong];
        presses++;
        sol = greedyFrame(problem, previous, { ...drawn[f], flips: explicit });
      }
      sol.rootGap.forEach((g, s) => {
        if (g <= gap) return;
        counted++;
        if (sol.pose.flips[s] === flips[f][s]) right++;
      });
      solved.push(sol.pose.positions);
      previous = { pose: sol.pose, targets: drawn[f].targets };
    }
    const us = ((performance.now() - t0) * 1000) / T;
    return {
      mpjpe: mpjpe(truth, solved) * scale,
      flipAccuracy: counted ? right / counted : 1,
      pressesPer100: (presses * 100) / T,
      lengthError: lengthError(truth, solved),
      usPerFrame: us,
    };
  };

  const t0 = performance.now();
  const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
  const auto = solveAuto(problem, drawn as FrameInput[], { fps: truth.fps, priors });
  const us = ((performance.now() - t0) * 1000) / T;
  const solved = auto.frames.map((s) => s.pose.positions);
  let right = 0;
  let counted = 0;
  let presses = 0;
  const wrongBefore = new Uint8Array(truth.skeleton.segments.length);
  auto.diagnostics.forEach((d, f) => {
    for (const fl of d.flips) {
      if (fl.rootGap <= gap) continue;
      counted++;
      const ok = auto.frames[f].pose.flips[fl.segment] === flips[f][fl.segment];
      if (ok) right++;
      // One press fixes a run of wrong frames: the flip is a hard constraint and the run re-solves.
      if (!ok && !wrongBefore[fl.segment]) presses++;
      wrongBefore[fl.segment] = ok ? 0 : 1;
    }
  });
  return {
    greedyInherited: greedyRun(false),
    greedyPressed: greedyRun(true),
    auto: {
      mpjpe: mpjpe(truth, solved) * scale,
      flipAccuracy: counted ? right / counted : 1,
      pressesPer100: (presses * 100) / T,
      lengthError: lengthError(truth, solved),
      usPerFrame: us,
    },
  };
}
