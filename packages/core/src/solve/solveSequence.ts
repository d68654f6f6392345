import { projectPoint } from '../camera/camera.ts';
import type { PixelPoint } from '../math/vec3.ts';
import type { Flip } from '../skeleton/pose.ts';
import { restPositions } from '../skeleton/skeleton.ts';
import { flipOf } from './convertLine.ts';
import { flipTolerance } from './frameDiagnostics.ts';
import { greedyFrame } from './greedyFrame.ts';
import { heldCopy, repeatsFrame } from './holds.ts';
import type { FrameInput, FrameSolution, PreviousFrame, SolveProblem } from './problem.ts';
import { refineFrame } from './refineFrame.ts';

/** `greedy`: the thesis exactly. `refine`: plus a global solve per frame. */
export type FrameMode = 'greedy' | 'refine';

/**
 * The state before frame 0: the skeleton as built, the projection of its rest pose as the
 * "previous drawing", and each segment's toward/away state read off the rest pose (`toward` for
 * a segment lying in the screen plane).
 */
export function restFrame(problem: SolveProblem): PreviousFrame {
  const positions = restPositions(problem.skeleton);
  const tol = flipTolerance(problem);
  const flips: Flip[] = problem.skeleton.segments.map(
    (seg) => flipOf(problem.camera, positions[seg.a], positions[seg.b], tol) ?? 'toward',
  );
  const targets = positions.map((p) => projectPoint(problem.camera, p) ?? undefined) as (PixelPoint | undefined)[];
  return { pose: { positions, flips }, targets };
}

/** Solves one frame from the previous one in the given mode. */
export function solveFrame(problem: SolveProblem, previous: PreviousFrame, frame: FrameInput, mode: FrameMode): FrameSolution {
  const greedy = greedyFrame(problem, previous, frame);
  return mode === 'greedy' ? greedy : refineFrame(problem, frame, greedy);
}

/**
 * Frame-by-frame conversion of a drawn sequence, each frame inheriting the previous frame's pose
 * and flips (the thesis' workflow). `onFrame` receives each solution as it is made, so callers can
 * stream output and report progress without holding every frame.
 */
export function solveFrames(
  problem: SolveProblem,
  frames: Iterable<FrameInput>,
  mode: FrameMode,
  onFrame: (solution: FrameSolution, index: number) => void,
  start: PreviousFrame = restFrame(problem),
): void {
  let previous = start;
  let held: { frame: FrameInput; solution: FrameSolution } | null = null;
  let i = 0;
  for (const frame of frames) {
    const solution = solveFrame(problem, previous, frame, mode);
    // A held drawing keeps its pose: every point unmoved keeps its 3D position. A refine started
    // from that pose still moves it, a little less each frame, as it converges further; the
    // frames after the hold go on from there, as they would without it.
    if (!held || !repeatsFrame(held.frame, frame)) held = { frame, solution };
    onFrame(held.solution === solution ? solution : heldCopy(held.solution), i++);
    previous = { pose: solution.pose, targets: frame.targets };
  }
}
