import type { WorldPoint } from '../math/vec3.ts';
import type { FrameInput, FrameSolution } from './problem.ts';
import { unmoved } from './greedyFrame.ts';

/**
 * Runs of frames that repeat the frame before them: a drawing held for several frames. `keys` are
 * the frames that start a run (the first frame always does), and `keyOf[t]` is the index in
 * `keys` of the run frame t belongs to.
 */
export interface Holds {
  keys: number[];
  keyOf: Int32Array;
}

/**
 * Whether frame `b` repeats frame `a` for the solver: every joint drawn in one is drawn in the
 * other at the same pixel (to {@link unmoved}'s tolerance), and its pins, flips and point weights
 * are the same. Each such joint keeps its 3D position (the lift format's rule for an unmoved
 * point), so the whole pose does: a held drawing is a held pose.
 */
export function repeatsFrame(a: FrameInput, b: FrameInput): boolean {
  const n = Math.max(a.targets.length, b.targets.length);
  for (let j = 0; j < n; j++) {
    const p = a.targets[j], q = b.targets[j];
    if (p ? !q || !unmoved(q, p) : q) return false;
  }
  return sameList(a.pins, b.pins, (p, q) => p[0] === q[0] && p[1] === q[1] && p[2] === q[2]) && sameList(a.flips, b.flips, (f, g) => f === g) && sameList(a.weights, b.weights, (v, w) => v === w);
}

/** Entry by entry, an absent list reading as all entries absent. */
function sameList<T>(a: readonly (T | undefined)[] | undefined, b: readonly (T | undefined)[] | undefined, same: (x: T, y: T) => boolean): boolean {
  const n = Math.max(a?.length ?? 0, b?.length ?? 0);
  for (let i = 0; i < n; i++) {
    const x = a?.[i], y = b?.[i];
    if (x === undefined || y === undefined ? x !== y : !same(x, y)) return false;
  }
  return true;
}

/** The held runs of `frames` (see {@link Holds}). */
export function findHolds(frames: FrameInput[]): Holds {
  const keys: number[] = [];
  const keyOf = new Int32Array(frames.length);
  for (let t = 0; t < frames.length; t++) {
    if (t === 0 || !repeatsFrame(frames[t - 1], frames[t])) keys.push(t);
    keyOf[t] = keys.length - 1;
  }
  return { keys, keyOf };
}

/**
 * Drawings per second of drawings that start at the frames `starts` (in order) of a sequence shown
 * at `fps`: the rate over the mean number of frames from one to the next. A flipbook on twos at
 * 24 fps has 12. With fewer than two drawings, `fps`.
 */
export function drawingRate(fps: number, starts: readonly number[]): number {
  const span = starts.length > 1 ? starts[starts.length - 1] - starts[0] : 0;
  // Divided by the mean run, so that drawings on ones keep `fps` to the last digit.
  return span > 0 ? fps / (span / (starts.length - 1)) : fps;
}

/** A copy of a solved frame for another frame of its hold, its own positions to change. */
export function heldCopy(solution: FrameSolution): FrameSolution {
  return { ...solution, pose: { ...solution.pose, positions: solution.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]) } };
}
