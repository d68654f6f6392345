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
 * Whether frame `b` repeats frame `a` for the solver: it shows the same drawing
 * ({@link sameDrawing}) with the same pins and flips. Each drawn joint keeps its 3D position (the
 * lift format's rule for an unmoved point), so the whole pose does: a held drawing is a held pose.
 */
export function repeatsFrame(a: FrameInput, b: FrameInput): boolean {
  return sameDrawing(a, b) && sameList(a.pins, b.pins, samePin) && sameList(a.flips, b.flips, (f, g) => f === g);
}

/**
 * Whether frame `b` shows the drawing of frame `a`, whatever its pins and flips: every joint drawn
 * in one is drawn in the other at the same pixel (to {@link unmoved}'s tolerance), with the same
 * point weights.
 */
export function sameDrawing(a: FrameInput, b: FrameInput): boolean {
  const n = Math.max(a.targets.length, b.targets.length);
  for (let j = 0; j < n; j++) {
    const p = a.targets[j], q = b.targets[j];
    if (p ? !q || !unmoved(q, p) : q) return false;
  }
  return sameList(a.weights, b.weights, (v, w) => v === w);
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

/** The held runs of `frames` (see {@link Holds}): frames that `repeats` the one before ({@link repeatsFrame}, or {@link sameDrawing}). */
export function findHolds(frames: FrameInput[], repeats: (a: FrameInput, b: FrameInput) => boolean = repeatsFrame): Holds {
  const keys: number[] = [];
  const keyOf = new Int32Array(frames.length);
  for (let t = 0; t < frames.length; t++) {
    if (t === 0 || !repeats(frames[t - 1], frames[t])) keys.push(t);
    keyOf[t] = keys.length - 1;
  }
  return { keys, keyOf };
}

/**
 * Drawings per second of drawings that start at the frames `starts` (in order) of a sequence shown
 * at `fps`, the last one shown until frame `end` (exclusive): the rate over the mean run, the
 * last run counted like the others. A flipbook on twos at 24 fps has 12. Counted from one start to
 * the next alone, a hold at the end of a clip left the rate as it was and the same hold at its
 * start re-timed every drawing (QA17: 24 frames held before 24 drawings on ones solved them at
 * 12.26 a second, after them at 24); now both are 12.5. With no drawing, or none shown, `fps`.
 */
export function drawingRate(fps: number, starts: readonly number[], end: number): number {
  const span = starts.length ? end - starts[0] : 0;
  // Divided by the mean run, so that drawings on ones keep `fps` to the last digit.
  return span > 0 ? fps / (span / starts.length) : fps;
}

/**
 * The drawing that `frames[from..to)` all show ({@link sameDrawing}) with the constraints they all
 * give it: a flip given to some of them only is theirs, not the drawing's, and so is a pin, but a
 * joint pinned in all of them keeps the first one's pin (a root pinned throughout stays the
 * walk's root; the frames pinning it elsewhere are fitted to theirs).
 */
export function sharedDrawing(frames: FrameInput[], from: number, to: number): FrameInput {
  // A frame alone gives its drawing every constraint it has: no copy for a drawing on ones.
  if (to - from === 1) return frames[from];
  const run = frames.slice(from, to);
  const inEvery = <T>(list: (f: FrameInput) => readonly (T | undefined)[] | undefined, same: (x: T, y: T) => boolean): (T | undefined)[] | undefined =>
    list(run[0])?.map((x, i) => (x !== undefined && run.every((f) => { const y = list(f)?.[i]; return y !== undefined && same(x, y); }) ? x : undefined));
  return { ...run[0], pins: inEvery((f) => f.pins, () => true), flips: inEvery((f) => f.flips, (f, g) => f === g) };
}

const samePin = (p: WorldPoint, q: WorldPoint) => p[0] === q[0] && p[1] === q[1] && p[2] === q[2];

/** A copy of a solved frame for another frame of its hold, its own positions to change. */
export function heldCopy(solution: FrameSolution): FrameSolution {
  return { ...solution, pose: { ...solution.pose, positions: solution.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]) } };
}
