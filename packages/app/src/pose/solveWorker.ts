/// <reference lib="webworker" />
import { bipedKnowledge, drawnTooLong, flipsToCheck, makeProblem, solveAuto, type AutoResult, type Camera, type FrameInput, type RigidGroup, type SegmentId, type Skeleton } from '@flipbook3d/core';

/** What the app asks the worker to solve: one sequence of posed drawings. */
export interface SolveRequest {
  skeleton: Skeleton;
  camera: Camera;
  frames: FrameInput[];
  fps: number;
  /** The skeleton's rigid bodies, stored in the project (`documentSkeleton(...).rigidGroups`). */
  rigidGroups: RigidGroup[];
  /**
   * The last solve of the same drawings and the limbs whose flips the animator changed since: only
   * those and what hangs off them are solved again (`AutoOptions.reuse`).
   */
  reuse: { result: AutoResult; segments: SegmentId[] } | null;
}

/**
 * Per frame: automatic flips worth a look, riskiest first (see `flipsToCheck`), and the limbs the
 * solved pose cannot reach the drawing with (`drawnTooLong`, as the pose panel reads a stored pose).
 */
export interface FrameNotes {
  uncertain: { segment: number; confidence: number }[];
  drawnTooLong: number[];
}

/** Sent while the solve runs: work done of the total, in the core's units (see `AutoOptions.onProgress`). */
export interface SolveProgress {
  progress: { done: number; total: number };
}

export type SolveReply =
  | { ok: true; result: AutoResult; notes: FrameNotes[] }
  | { ok: false; message: string };

/** Progress is posted at most this often (ms), and always at the end, so a long solve does not flood the page with messages. */
const PROGRESS_MS = 50;

/**
 * The sequence solve off the main thread, so the editor stays responsive and the solve can be
 * cancelled (by terminating the worker; otherwise the app keeps it for the next solve). For each
 * request it posts {@link SolveProgress} as the core reports it (limb by limb, then frames in
 * chunks), then one {@link SolveReply} with the whole result, for the next solve to reuse.
 */
self.onmessage = (e: MessageEvent<SolveRequest>) => {
  const { skeleton, camera, frames, fps, rigidGroups, reuse } = e.data;
  try {
    const problem = makeProblem(skeleton, camera);
    let last = -Infinity;
    const onProgress = (done: number, total: number) => {
      const now = performance.now();
      if (done < total && now - last < PROGRESS_MS) return;
      last = now;
      postMessage({ progress: { done, total } } satisfies SolveProgress);
    };
    const r = solveAuto(problem, frames, { fps, ...bipedKnowledge(skeleton), rigidGroups, onProgress, reuse });
    const reply: SolveReply = {
      ok: true,
      result: r,
      notes: flipsToCheck(skeleton, r.diagnostics).map((check, t) => ({
        uncertain: check.map(({ segment, confidence }) => ({ segment, confidence })),
        // Read off the result, not the walk's tracks, which are taken before the refinement: the
        // demo, drawn exactly and solved to within 0.06 px, was said to have limbs drawn too long.
        drawnTooLong: drawnTooLong(problem, r.frames[t].pose.positions, frames[t].targets),
      })),
    };
    postMessage(reply);
  } catch (err) {
    postMessage({ ok: false, message: err instanceof Error ? err.message : String(err) } satisfies SolveReply);
  }
};
