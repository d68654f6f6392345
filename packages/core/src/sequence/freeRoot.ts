import { pixelRay, projectPoint, toCameraSpace } from '../camera/camera.ts';
import { differenceNoise } from '../math/differenceNoise.ts';
import { selectKth } from '../math/selectKth.ts';
import { dot, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import { smoothToNoise } from '../math/whittakerSmooth.ts';
import type { JointId } from '../skeleton/skeleton.ts';
import { flipOf } from '../solve/convertLine.ts';
import { flipTolerance } from '../solve/frameDiagnostics.ts';
import type { FrameInput, FrameSolution, PreviousFrame, SolveProblem } from '../solve/problem.ts';
import { restFrame, solveFrame } from '../solve/solveSequence.ts';

/** How far (a ratio) the first drawing's size may be from the rest pose's before a free part is moved to match it. */
const SIZE_TOLERANCE = 1.3;
/** Shortest drawn length (pixels) of a limb read for the size. */
const MIN_DRAWN_PX = 40;

/**
 * Where a sequence solve starts when parts' roots are free (`roots`, neither pinned nor
 * plane-locked): the rest pose, each such part moved along its root's viewing ray in the first
 * drawing `frame` to the depth at which its limbs are drawn their size — under perspective a
 * figure drawn twice as large stands at half the distance, which the rest pose (a template at
 * the origin, say) knows nothing of. A limb drawn shorter than it is may be foreshortened, never
 * longer, so the size is read off the limbs drawn longest: the second largest of drawn pixels
 * per unit of length over limbs drawn at least {@link MIN_DRAWN_PX} long, against the rest pose's
 * own projection. A part already within
 * {@link SIZE_TOLERANCE} of it stays where it was built (the app builds the skeleton over the
 * first drawing); so does every part under an orthographic camera, which shows no depth.
 */
export function freeRootStart(problem: SolveProblem, frame: FrameInput, roots: readonly JointId[]): PreviousFrame {
  const rest = restFrame(problem);
  const { skeleton, camera, topology } = problem;
  if (camera.camera.projection === 'orthographic') return rest;
  const positions = rest.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]);
  let moved = false;
  for (const r of roots) {
    const drawnRoot = frame.targets[r];
    if (!drawnRoot || frame.pins?.[r] || skeleton.joints[r].lock) continue;
    const ratio = drawnSize(problem, frame.targets, topology.part[r]) / drawnSize(problem, rest.targets, topology.part[r]);
    if (!(ratio > 0) || Math.abs(Math.log(ratio)) < Math.log(SIZE_TOLERANCE)) continue;
    movePartTo(problem, positions, r, drawnRoot, toCameraSpace(camera, positions[r])[2] / ratio);
    moved = true;
  }
  if (!moved) return rest;
  const tol = flipTolerance(problem);
  return {
    pose: { positions, flips: skeleton.segments.map((seg) => flipOf(camera, positions[seg.a], positions[seg.b], tol) ?? 'toward') },
    targets: positions.map((p) => projectPoint(camera, p) ?? undefined),
  };
}

/** Moves the part of root `r` in `positions` so that the root sits on the ray through `drawnRoot` at camera depth `depth`. */
function movePartTo(problem: SolveProblem, positions: WorldPoint[], r: JointId, drawnRoot: PixelPoint, depth: number): void {
  const { camera, topology } = problem;
  const ray = pixelRay(camera, drawnRoot);
  // The ray runs from the eye; its points' depth grows by direction · forward per unit along it.
  const along = depth / dot(ray.direction, camera.forward);
  const by = [ray.origin[0] + along * ray.direction[0] - positions[r][0], ray.origin[1] + along * ray.direction[1] - positions[r][1], ray.origin[2] + along * ray.direction[2] - positions[r][2]];
  positions.forEach((p, j) => {
    if (topology.part[j] !== topology.part[r]) return;
    p[0] += by[0];
    p[1] += by[1];
    p[2] += by[2];
  });
}

/** Drawn pixels per unit of length of each limb of part `part` drawn at least {@link MIN_DRAWN_PX} long in `targets`. */
function limbSizes(problem: SolveProblem, targets: readonly (PixelPoint | undefined)[], part: number): number[] {
  const out: number[] = [];
  for (const s of problem.skeleton.segments) {
    if (problem.topology.part[s.a] !== part || !(s.length > 0)) continue;
    const a = targets[s.a], b = targets[s.b];
    if (!a || !b) continue;
    // A bone drawn a few pixels long (a finger's, a twist bone's) is as much jitter as length.
    const px = Math.hypot(b[0] - a[0], b[1] - a[1]);
    if (px >= MIN_DRAWN_PX) out.push(px / s.length);
  }
  return out;
}

/**
 * How large part `part` is drawn in `targets`: the second largest of its {@link limbSizes} (a limb
 * drawn shorter than it is may be foreshortened, never longer); NaN with fewer than three.
 */
function drawnSize(problem: SolveProblem, targets: readonly (PixelPoint | undefined)[], part: number): number {
  const sizes = limbSizes(problem, targets, part);
  return sizes.length >= 3 ? sizes.sort((a, b) => b - a)[1] : NaN;
}

/** Frames either side, in seconds, over which the limbs' drawn sizes are pooled for a free root's depth. */
const SIZE_WINDOW_S = 0.5;
/**
 * The share of the pooled sizes below the one read as the part's size: the limbs drawn largest
 * are the least foreshortened, but the very largest are the noisiest. Every third clip with the
 * root free, 5% / 2 px, medians: 0.6 → 145 mm, 0.8 → 134, 0.95 → 148; the second largest of each
 * frame's own limbs, 227.
 */
const SIZE_QUANTILE = 0.8;
/**
 * Least change of the part's drawn size over the sequence (the range of its log) taken as depth.
 * A figure at one depth is drawn 2–11% larger or smaller as its pose turns its limbs (the shared
 * clips' side views, 5% / 2 px), a walk towards the camera 22–60%. Every third clip with the root
 * free, 5% / 2 px, against the depth kept: 0 → 20 runs better by over 1 mm, 10 worse; 0.06 → 19
 * and 2; 0.08 → 18 and 1.
 */
const MIN_SIZE_CHANGE = 0.08;

/**
 * Each free root's camera depth in every frame: its depth in `first` (the first frame's
 * positions) in the first frame, and in the others that depth scaled by how much smaller its part
 * is drawn there — under perspective a figure drawn half as large stands twice as far. A limb
 * drawn shorter than it is may be foreshortened, never longer, so the size is read off the limbs
 * drawn largest. On an `exact` drawing, each frame's largest {@link limbSizes}: never more than the
 * true size, so the depth comes out at or beyond the true one, where a refine of the frame finds
 * it — at a nearer depth the limbs reach the drawing as well, tilted more (all 116 runs of the
 * shared clips drawn exactly with the root free, median 145 mm; 181 with the second largest). On a rough
 * drawing, pooled over the frames around ({@link SIZE_WINDOW_S} either side at `fps`, within
 * which most limbs cross the picture plane) as their {@link SIZE_QUANTILE} quantile: one frame's
 * few largest limbs are mostly noise there. The log size is then denoised over the sequence
 * (Whittaker, to the noise its third differences show). Read as ratios: whatever the estimate's
 * bias, it is much the same from frame to frame. Null for a root pinned or plane-locked in any
 * frame, one whose size cannot be read or changes by less than {@link MIN_SIZE_CHANGE}, and every
 * root under an orthographic camera, which shows no depth.
 */
export function freeRootDepths(problem: SolveProblem, frames: FrameInput[], roots: readonly JointId[], first: readonly WorldPoint[], fps: number, exact: boolean): (Float64Array | null)[] {
  const { skeleton, camera, topology } = problem;
  const T = frames.length;
  return roots.map((r) => {
    if (camera.camera.projection === 'orthographic' || skeleton.joints[r].lock || frames.some((f) => f.pins?.[r])) return null;
    const logSize = new Float64Array(T);
    const present = new Uint8Array(T);
    if (exact) {
      for (let t = 0; t < T; t++) {
        const size = Math.max(...limbSizes(problem, frames[t].targets, topology.part[r]));
        if (size > 0) (logSize[t] = Math.log(size)), (present[t] = 1);
      }
    } else pooledLogSizes(problem, frames, topology.part[r], Math.max(1, Math.round(SIZE_WINDOW_S * fps)), logSize, present);
    const noise = differenceNoise(logSize, present);
    if (noise === null || !present[0]) return null;
    const smooth = smoothToNoise(logSize, present, noise);
    // A frame whose size cannot be read keeps the last one read: the smoother's bridge runs on as
    // a straight line past the last reading, and its exponential went to millions of metres.
    let lo = Infinity, hi = -Infinity;
    for (let t = 0; t < T; t++) {
      if (!present[t]) smooth[t] = smooth[t - 1];
      else (lo = Math.min(lo, smooth[t])), (hi = Math.max(hi, smooth[t]));
    }
    if (hi - lo < MIN_SIZE_CHANGE) return null;
    const depth0 = toCameraSpace(camera, first[r])[2];
    return Float64Array.from(smooth, (v) => depth0 * Math.exp(smooth[0] - v));
  });
}

/**
 * The log of part `part`'s drawn size in every frame into `out` (`present` set where read), read
 * over `w` frames either side: the {@link SIZE_QUANTILE} quantile of its {@link limbSizes} there.
 */
function pooledLogSizes(problem: SolveProblem, frames: FrameInput[], part: number, w: number, out: Float64Array, present: Uint8Array): void {
  const T = frames.length;
  const sizes = frames.map((f) => limbSizes(problem, f.targets, part));
  for (let t = 0; t < T; t++) {
    const from = Math.max(0, t - w), to = Math.min(T - 1, t + w);
    let count = 0;
    for (let u = from; u <= to; u++) count += sizes[u].length;
    if (count < 3) continue;
    const pool = new Float64Array(count);
    count = 0;
    for (let u = from; u <= to; u++) for (const v of sizes[u]) pool[count++] = v;
    out[t] = Math.log(selectKth(pool, Math.floor(SIZE_QUANTILE * (count - 1))));
    present[t] = 1;
  }
}

/** Moves each free root's part in `positions`, one frame's, to that frame's depth in `depths` ({@link freeRootDepths}, by root). */
export function placeFreeRoots(problem: SolveProblem, roots: readonly JointId[], depths: (Float64Array | null)[], positions: WorldPoint[], frame: FrameInput, t: number): void {
  roots.forEach((r, i) => {
    const drawn = frame.targets[r];
    if (depths[i] && drawn) movePartTo(problem, positions, r, drawn, depths[i]![t]);
  });
}

/**
 * Each frame of an exact drawing whose parts' roots are free, solved on its own (refine), so that
 * the drawing fits and the root's depth with it: the first from `start`, each later one from the
 * frame before with the roots moved to the depths the drawing's size says ({@link
 * freeRootDepths}, read against the first frame as solved). Started from the frame before alone,
 * the fit drifted as the figure moved (every third clip drawn exactly with the root free: 233 mm
 * against 168, median).
 */
export function fitFreeRoots(problem: SolveProblem, frames: FrameInput[], roots: readonly JointId[], start: PreviousFrame, fps: number): FrameSolution[] {
  const out: FrameSolution[] = [];
  let depths: (Float64Array | null)[] = [];
  let previous = start;
  frames.forEach((frame, t) => {
    const positions = previous.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]);
    if (t > 0) placeFreeRoots(problem, roots, depths, positions, frame, t);
    const solution = solveFrame(problem, { ...previous, pose: { ...previous.pose, positions } }, frame, 'refine');
    if (t === 0) depths = freeRootDepths(problem, frames, roots, solution.pose.positions, fps, true);
    out.push(solution);
    previous = { pose: solution.pose, targets: frame.targets };
  });
  return out;
}

