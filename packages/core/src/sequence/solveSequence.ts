import type { RigidGroup } from '../skeleton/rigidGroups.ts';
import { residualPx } from '../solve/frameDiagnostics.ts';
import type { FrameInput, FrameSolution, SolveProblem } from '../solve/problem.ts';
import { solveFrames, type FrameMode } from '../solve/solveSequence.ts';
import { freeRootStart } from './freeRoot.ts';
import { bipedKnowledge } from './bipedExemplars.ts';
import { AUTO_DEFAULTS, readDrawing, shortenedLongLimbs, solveAuto, type AutoFrameDiagnostics, type AutoOptions, type ProportionError } from './solveAuto.ts';

/** The lift modes: `auto` is the sequence-level solve (automatic flips, stabilising). */
export type LiftMode = FrameMode | 'auto';

export interface SolveSequenceOptions {
  mode: LiftMode;
  /** Called now and then with the number of frames done (in `auto`, its share of the work), for progress reports. */
  onProgress?: (done: number, total: number) => void;
  /** `auto` only: finish with the refinement over the whole sequence (see {@link AutoOptions}). */
  refineSequence?: boolean;
  /** `auto` only: estimate and divide out a drifting drawing scale (see {@link AutoOptions}). */
  drawingScale?: boolean;
  /** `auto` only: segments that move as one rigid body (see {@link AutoOptions}); a project from a capture stores them. */
  rigidGroups?: RigidGroup[];
  /** `auto`, and `refine`'s check for limbs drawn too long: the drawings' frame rate (see {@link AutoOptions}); a project knows it. */
  fps?: number;
}

/** A solved sequence: one solution per input frame, in order; `auto`'s per-frame diagnostics (null in the other modes). */
export interface SequenceSolve {
  frames: FrameSolution[];
  diagnostics: AutoFrameDiagnostics[] | null;
  /** `auto` and `refine`: the limbs drawn long throughout and divided out (see `AutoResult`); empty in `greedy`. */
  proportionErrors: ProportionError[];
}

/**
 * Solves a whole drawn sequence in the given mode. `auto` is {@link solveAuto}, with the biped's
 * plausibility priors where the joints carry biped names.
 */
export function solveSequence(problem: SolveProblem, frames: FrameInput[], options: SolveSequenceOptions): SequenceSolve {
  if (options.mode === 'auto') {
    const report = options.onProgress;
    const T = frames.length;
    // solveAuto counts passes over frames; scaled here to the frames this option promises.
    const onProgress = report ? (done: number, total: number) => report(total ? Math.floor((done * T) / total) : T, T) : null;
    // solveAuto takes its default for each of these left undefined.
    const { refineSequence, drawingScale, rigidGroups, fps } = options;
    const { frames: solved, diagnostics, proportionErrors } = solveAuto(problem, frames, { ...bipedKnowledge(problem.skeleton), onProgress, refineSequence, drawingScale, rigidGroups, fps });
    return { frames: solved, diagnostics, proportionErrors };
  }
  const out: FrameSolution[] = [];
  const mode = options.mode;
  // A limb drawn too long throughout, with the part's root free, set the depth of the whole figure
  // in refine as it did in auto: each frame's fit came nearer the lens to let it reach, every other
  // limb tipped out of the picture (QA's biped 5 m off, the shin drawn 4x, its flips alternating:
  // the hips from 1.2 m to the lens in 30 frames, the toe behind the camera in five). Refine takes
  // it as the proportion error auto does: solved shortened, reported against the drawing as drawn.
  const fps = options.fps ?? AUTO_DEFAULTS.fps;
  // Shortening a limb moves drawn points but no pin: the tree read off the drawing as drawn is the
  // shortened drawing's too.
  const read = mode === 'refine' && frames.length ? readDrawing(problem, frames, fps) : null;
  const long = read && shortenedLongLimbs(problem, frames, fps, AUTO_DEFAULTS.proportionTolerance, read);
  const drawings = long?.frames ?? frames;
  // Greedy is the thesis' conversion exactly, from the rest pose; refine starts a free part where
  // the first drawing's size puts it, as auto does.
  const start = read ? freeRootStart(problem, drawings[0], read.walk.tree.roots) : undefined;
  solveFrames(problem, drawings, mode, (s, i) => {
    out.push(long ? { ...s, residualPx: residualPx(problem.camera, s.pose.positions, frames[i].targets) } : s);
    if (options.onProgress && (i % 256 === 255 || i === frames.length - 1)) options.onProgress(i + 1, frames.length);
  }, start);
  return { frames: out, diagnostics: null, proportionErrors: long?.errors ?? [] };
}
