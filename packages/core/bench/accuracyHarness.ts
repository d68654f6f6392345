/**
 * The accuracy benchmark's measurements on one clip and camera: the thesis' greedy conversion with
 * flips inherited, the same with a perfect user pressing every flip that matters, `auto`, and
 * optionally `auto` with a perfect user too.
 */
import type { Camera } from '../src/camera/camera.ts';
import { distance, type WorldPoint } from '../src/math/vec3.ts';
import type { Flip } from '../src/skeleton/pose.ts';
import { bipedPriors } from '../src/sequence/posePriors.ts';
import { solveAuto, type AutoOptions, type AutoResult } from '../src/sequence/solveAuto.ts';
import { greedyFrame } from '../src/solve/greedyFrame.ts';
import { makeProblem, type FrameInput, type PreviousFrame } from '../src/solve/problem.ts';
import { restFrame } from '../src/solve/solveSequence.ts';
import { drawMocap, mpjpe, pressGap, trueFlips, type MocapTruth, type NoiseModel } from '../test-support/mocapDrawings.ts';
import { heldOutExemplars } from '../test-support/mocapExemplars.ts';
import { pressUntilRight, type PressReach } from '../test-support/perfectUser.ts';

export interface RunScores {
  /** Metres, figure scaled to 1.7 m. */
  mpjpe: number;
  /** Share of (frame, segment) choices that matter (solutions > 3.4 cm apart) made right. */
  flipAccuracy: number;
  /**
   * Presses per 100 frames a perfect user still needs. For `auto` without presses, its wrong runs:
   * the presses if each fixed a whole run of wrong frames (frames that do not matter do not end a
   * run); the `perfect presses` rows count the presses made.
   */
  pressesPer100: number;
  /** Largest relative segment-length error over all frames. */
  lengthError: number;
  /** Microseconds per frame. */
  usPerFrame: number;
}

/** One line of the table: a mode (greedy, or `auto` with some options) and its scores. */
export interface RunRow {
  label: string;
  scores: RunScores;
}

/** `auto` run with extra options (stages switched on or off), under its own label. */
export interface AutoVariant {
  label: string;
  options: Partial<AutoOptions>;
}

/**
 * Which modes {@link runAccuracy} runs: both greedy rows unless `greedy` is false, then each
 * variant, each followed by the same with a perfect user pressing flips ({@link pressUntilRight})
 * if `presses`.
 */
export interface RunPlan {
  greedy: boolean;
  variants: AutoVariant[];
  presses: boolean;
  /** Also a perfect user flipping a limb over a whole wrong run at a time ({@link PressReach} `run`). */
  rangePresses: boolean;
  /** The root left unpinned, as in a drawing with nothing pinned (its depth is then the solver's to find). */
  freeRoot: boolean;
  /**
   * `auto` compares rough drawings with whole-pose exemplars, as the app and `lift` do with the
   * shipped table, here from the clips of every other performer ({@link heldOutExemplars}): the
   * shipped table holds the clip itself.
   */
  exemplars: boolean;
}

/** The bench's default plan: the two greedy rows and `auto` as it is by default. */
export const DEFAULT_PLAN: RunPlan = { greedy: true, variants: [{ label: 'auto, no presses', options: {} }], presses: false, rangePresses: false, freeRoot: false, exemplars: true };

function lengthError(truth: MocapTruth, solved: WorldPoint[][]): number {
  let worst = 0;
  for (const pts of solved) {
    for (const s of truth.skeleton.segments) worst = Math.max(worst, Math.abs(distance(pts[s.a], pts[s.b]) - s.length) / s.length);
  }
  return worst;
}

/** Scores of every mode in `plan` on one clip, camera and noise model (the same drawings for each). */
export function runAccuracy(truth: MocapTruth, camera: Camera, noise: NoiseModel, seed: number, plan: RunPlan = DEFAULT_PLAN): RunRow[] {
  const problem = makeProblem(truth.skeleton, camera);
  const pinned = drawMocap(truth, camera, noise, seed);
  const drawn = plan.freeRoot ? pinned.map((f) => ({ targets: f.targets })) : pinned;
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

  const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
  const exemplars = plan.exemplars ? { exemplars: heldOutExemplars(truth.clip), joints: truth.mapping.bipedJoint } : null;
  const autoOptions = (options: Partial<AutoOptions>): Partial<AutoOptions> => ({ fps: truth.fps, priors, rigidGroups: truth.mapping.rigidGroups, exemplars, ...options });
  /** Scores of an `auto` result: with `presses` made, or (null) counting its wrong runs. */
  const autoScores = (auto: AutoResult, pressesMade: number | null, us: number): RunScores => {
    const solved = auto.frames.map((s) => s.pose.positions);
    let right = 0;
    let counted = 0;
    let wrongRuns = 0;
    const wrongBefore = new Uint8Array(truth.skeleton.segments.length);
    auto.diagnostics.forEach((d, f) => {
      for (const fl of d.flips) {
        if (fl.rootGap <= gap) continue;
        counted++;
        const ok = auto.frames[f].pose.flips[fl.segment] === flips[f][fl.segment];
        if (ok) right++;
        if (!ok && !wrongBefore[fl.segment]) wrongRuns++;
        wrongBefore[fl.segment] = ok ? 0 : 1;
      }
    });
    return {
      mpjpe: mpjpe(truth, solved) * scale,
      flipAccuracy: counted ? right / counted : 1,
      pressesPer100: ((pressesMade ?? wrongRuns) * 100) / T,
      lengthError: lengthError(truth, solved),
      usPerFrame: us,
    };
  };
  const autoRun = (options: Partial<AutoOptions>): RunScores => {
    const t0 = performance.now();
    const auto = solveAuto(problem, drawn as FrameInput[], autoOptions(options));
    const us = ((performance.now() - t0) * 1000) / T;
    return autoScores(auto, null, us);
  };
  const pressedRun = (options: Partial<AutoOptions>, reach: PressReach): RunScores => {
    const t0 = performance.now();
    const { presses, result } = pressUntilRight(problem, drawn as FrameInput[], flips, gap, truth.root, autoOptions(options), reach);
    return autoScores(result, presses, ((performance.now() - t0) * 1000) / T);
  };
  const rows: RunRow[] = [];
  if (plan.greedy) {
    rows.push({ label: 'greedy, flips inherited', scores: greedyRun(false) });
    rows.push({ label: 'greedy, perfect presses', scores: greedyRun(true) });
  }
  for (const v of plan.variants) {
    rows.push({ label: v.label, scores: autoRun(v.options) });
    const name = v.label.replace(/, no presses$/, '');
    if (plan.presses) rows.push({ label: `${name}, perfect presses`, scores: pressedRun(v.options, 'frame') });
    if (plan.rangePresses) rows.push({ label: `${name}, range presses`, scores: pressedRun(v.options, 'run') });
  }
  return rows;
}
