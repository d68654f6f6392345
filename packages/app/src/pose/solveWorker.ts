/// <reference lib="webworker" />
import { bipedPriorsByName, makeProblem, solveAuto, type Camera, type FrameInput, type Skeleton, type WorldPoint } from '@flipbook3d/core';

/** What the app asks the worker to solve: one sequence of posed drawings. */
export interface SolveRequest {
  skeleton: Skeleton;
  camera: Camera;
  frames: FrameInput[];
  fps: number;
}

/** Per frame: automatic flips the solve was unsure of (confidence < 0.5) and limbs drawn too long. */
export interface FrameNotes {
  uncertain: { segment: number; confidence: number }[];
  drawnTooLong: number[];
}

export type SolveReply =
  | { ok: true; positions: WorldPoint[][]; notes: FrameNotes[]; proportionErrors: { segment: number; factor: number }[] }
  | { ok: false; message: string };

/**
 * The sequence solve off the main thread, so the editor stays responsive and the solve can be
 * cancelled (by terminating the worker). `solveAuto` is one synchronous call over the whole
 * range, so there is no finer progress to report than "started" and "done".
 */
self.onmessage = (e: MessageEvent<SolveRequest>) => {
  const { skeleton, camera, frames, fps } = e.data;
  try {
    const problem = makeProblem(skeleton, camera);
    const r = solveAuto(problem, frames, { fps, priors: bipedPriorsByName(skeleton) });
    const reply: SolveReply = {
      ok: true,
      positions: r.frames.map((f) => f.pose.positions),
      notes: r.diagnostics.map((d) => ({
        uncertain: d.flips.filter((f) => f.automatic && f.confidence < 0.5).map((f) => ({ segment: f.segment, confidence: f.confidence })),
        drawnTooLong: d.drawnTooLong,
      })),
      proportionErrors: r.proportionErrors,
    };
    postMessage(reply);
  } catch (err) {
    postMessage({ ok: false, message: err instanceof Error ? err.message : String(err) } satisfies SolveReply);
  }
};
