import { pixelRay, projectPoint, toCameraSpace } from '../camera/camera.ts';
import { differenceNoise } from '../math/differenceNoise.ts';
import { selectKth } from '../math/selectKth.ts';
import { dot, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import { smoothToNoise } from '../math/whittakerSmooth.ts';
import type { JointId } from '../skeleton/skeleton.ts';
import { flipOf } from '../solve/convertLine.ts';
import { flipTolerance } from '../solve/frameDiagnostics.ts';
import type { FrameInput, FrameSolution, PreviousFrame, SolveProblem } from '../solve/problem.ts';
import { greedyFrame } from '../solve/greedyFrame.ts';
import { restFrame, solveFrame } from '../solve/solveSequence.ts';
import { drawnExtentsPx } from './drawnExtent.ts';

/** How far (a ratio) the first drawing's size may be from the rest pose's before a free part is moved to match it. */
const SIZE_TOLERANCE = 1.3;
/**
 * Shortest drawn length of a limb read for the size, in a figure drawn large enough (see {@link
 * leastReadPx}), as a share of the image's diagonal: 40 px on a 1920x1080 picture. Of the image,
 * not the figure: what it keeps out is a hand's jitter, which is the same on a figure drawn small
 * in the picture as on one drawn large; the same picture at four times the resolution has four
 * times its pixels of it (in pixels, the shared walk seen from the front, its figure drawn small,
 * came out up to 0.25 m apart from itself drawn exactly at 1920x1080 and at 5760x3240).
 */
const MIN_DRAWN_SHARE = 40 / Math.hypot(1920, 1080);
/** In a figure drawn small, limbs this share of the longest drawn are read instead. */
const SMALL_FIGURE_SHARE = 0.5;

/**
 * The shortest limb (drawn pixels) read for the size in these drawings: {@link MIN_DRAWN_SHARE}
 * of the image's diagonal, or {@link SMALL_FIGURE_SHARE} of the longest limb drawn where that is
 * less. A figure drawn far off, its longest limb under 40 px, read nothing and kept its first
 * depth (1.9 m off, 15 m back).
 */
function leastReadPx(problem: SolveProblem, drawings: readonly (readonly (PixelPoint | undefined)[])[]): number {
  let longest = 0;
  for (const targets of drawings) {
    for (const { a, b } of problem.skeleton.segments) {
      const p = targets[a], q = targets[b];
      if (p && q) longest = Math.max(longest, Math.hypot(q[0] - p[0], q[1] - p[1]));
    }
  }
  const { width, height } = problem.camera.camera;
  return Math.min(MIN_DRAWN_SHARE * Math.hypot(width, height), SMALL_FIGURE_SHARE * longest);
}

/**
 * Where a sequence solve starts when parts' roots are free (`roots`, neither pinned nor
 * plane-locked): the rest pose, each such part moved along its root's viewing ray in the first
 * drawing `frame` to the depth at which its limbs are drawn their size — under perspective a
 * figure drawn twice as large stands at half the distance, which the rest pose (a template at
 * the origin, say) knows nothing of. A limb drawn shorter than it is may be foreshortened, never
 * longer, so the size is read off the limbs drawn longest: the second largest of drawn pixels
 * per unit of length over limbs drawn at least {@link leastReadPx} long, against the rest pose's
 * own projection. A part already within
 * {@link SIZE_TOLERANCE} of it stays where it was built (the app builds the skeleton over the
 * first drawing); so does every part under an orthographic camera, which shows no depth. A part
 * built behind the camera is put in front, at the depth where its size is drawn at the focal
 * length (its limbs' foreshortening aside).
 */
export function freeRootStart(problem: SolveProblem, frame: FrameInput, roots: readonly JointId[]): PreviousFrame {
  const rest = restFrame(problem);
  const { skeleton, camera, topology } = problem;
  if (camera.camera.projection === 'orthographic') return rest;
  const positions = rest.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]);
  let moved = false;
  for (const r of roots) {
    // An undrawn root moves along its own ray.
    const drawnRoot = frame.targets[r] ?? rest.targets[r];
    if (!drawnRoot || frame.pins?.[r] || skeleton.joints[r].lock) continue;
    const size = drawnSize(problem, frame.targets, topology.part[r]);
    const depth = toCameraSpace(camera, positions[r])[2];
    if (!(depth > 0)) {
      // A part built behind the camera (its rest pose, say, where the camera looks away from it)
      // shows no size to compare with: it is put where a limb of its length is drawn its size at
      // the focal length, in front. Left there, every frame came out the image's diagonal off.
      if (size > 0) movePartTo(problem, positions, r, drawnRoot, camera.pixelScale / size);
      moved ||= size > 0;
      continue;
    }
    const ratio = size / drawnSize(problem, rest.targets, topology.part[r]);
    if (!(ratio > 0) || Math.abs(Math.log(ratio)) < Math.log(SIZE_TOLERANCE)) continue;
    movePartTo(problem, positions, r, drawnRoot, depth / ratio);
    moved = true;
  }
  if (!moved) return rest;
  const tol = flipTolerance(problem);
  return {
    pose: { positions, flips: skeleton.segments.map((seg) => flipOf(camera, positions[seg.a], positions[seg.b], tol) ?? 'toward') },
    targets: positions.map((p) => projectPoint(camera, p) ?? undefined),
  };
}

/** Moves the part of root `r` in `positions` so that the root sits on the ray through `pixel` (where it is drawn, or seen) at camera depth `depth`. */
function movePartTo(problem: SolveProblem, positions: WorldPoint[], r: JointId, pixel: PixelPoint, depth: number): void {
  const { camera, topology } = problem;
  const ray = pixelRay(camera, pixel);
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

/**
 * Drawn pixels per unit of length of the limbs of part `part` in `targets`: those flagged in
 * `read`, else each drawn at least {@link leastReadPx} long there.
 */
function limbSizes(problem: SolveProblem, targets: readonly (PixelPoint | undefined)[], part: number, read?: boolean[]): number[] {
  const out: number[] = [];
  const least = read ? 0 : leastReadPx(problem, [targets]);
  problem.skeleton.segments.forEach((s, i) => {
    if (problem.topology.part[s.a] !== part || !(s.length > 0) || (read && !read[i])) return;
    const a = targets[s.a], b = targets[s.b];
    if (!a || !b) return;
    // A bone drawn a few pixels long (a finger's, a twist bone's) is as much jitter as length.
    const px = Math.hypot(b[0] - a[0], b[1] - a[1]);
    if (read || px >= least) out.push(px / s.length);
  });
  return out;
}

/**
 * The limbs to read a sequence's size off: those drawn at least {@link leastReadPx} long in half
 * the frames they are drawn in, chosen once for every frame, so that the quantile is always of
 * the same limbs. With the trend taken out of the pooled frames ({@link pooledLogSizes}), every
 * third clip with the root free, medians: 5% 134 → 125 mm, 10% 173 → 167 (with the trend alone,
 * each frame reading its own long limbs: 149 and 180).
 */
export function limbsToRead(problem: SolveProblem, frames: FrameInput[]): boolean[] {
  const least = leastReadPx(problem, frames.map((f) => f.targets));
  return problem.skeleton.segments.map((s) => {
    let drawn = 0, long = 0;
    for (const f of frames) {
      const a = f.targets[s.a], b = f.targets[s.b];
      if (!a || !b) continue;
      drawn++;
      if (Math.hypot(b[0] - a[0], b[1] - a[1]) >= least) long++;
    }
    return s.length > 0 && drawn > 0 && 2 * long >= drawn;
  });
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
export const SIZE_WINDOW_S = 0.5;
/**
 * The share of the pooled sizes below the one read as the part's size: the limbs drawn largest
 * are the least foreshortened, but the very largest are the noisiest. Every third clip with the
 * root free, 5% / 2 px, medians: 0.6 → 145 mm, 0.8 → 134, 0.95 → 148; the second largest of each
 * frame's own limbs, 227 (before the limbs read were fixed and the trend taken out).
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
 * drawn largest, pooled over the frames around ({@link SIZE_WINDOW_S} either side at `fps`, within
 * which most limbs cross the picture plane) as their {@link SIZE_QUANTILE} quantile: one frame's
 * few largest limbs are mostly noise on a rough drawing, and on an exact one they change as the
 * limb drawn longest does (each frame's largest limb as its size: all 116 runs of the shared
 * clips drawn exactly with the root free, median 141 mm against 135, and a walk towards the
 * camera without its flips 0.23 m off against 0.13, its root jumping by up to 0.45 m). The log
 * size is read twice, the second time with the first reading's trend taken out of each window
 * ({@link pooledLogSizes}), and denoised over the sequence (Whittaker, to the noise its third
 * differences show). Read as ratios: whatever the estimate's bias, it is much the same from frame
 * to frame. A size that changes by less than {@link MIN_SIZE_CHANGE} keeps the first depth. Frames
 * where the root is pinned correct the rest ({@link pinnedAt}). Null for a plane-locked root, one
 * whose size cannot be read, one whose depth comes out the same in every frame, and every root
 * under an orthographic camera, which shows no depth.
 */
export function freeRootDepths(problem: SolveProblem, frames: FrameInput[], roots: readonly JointId[], first: readonly WorldPoint[], fps: number): (Float64Array | null)[] {
  const { skeleton, camera, topology } = problem;
  const T = frames.length;
  const read = limbsToRead(problem, frames);
  const w = Math.max(1, Math.round(SIZE_WINDOW_S * fps));
  return roots.map((r) => {
    if (camera.camera.projection === 'orthographic' || skeleton.joints[r].lock) return null;
    const logSize = new Float64Array(T);
    const present = new Uint8Array(T);
    const sizes = frames.map((f) => limbSizes(problem, f.targets, topology.part[r], read).map(Math.log));
    pooledLogSizes(sizes, w, null, logSize, present);
    let noise = differenceNoise(logSize, present);
    if (noise === null || !present[0]) return null;
    // Once more with the trend the first reading found taken out of each window.
    pooledLogSizes(sizes, w, smoothToNoise(logSize, present, noise), logSize, present);
    noise = differenceNoise(logSize, present) ?? noise;
    const smooth = smoothToNoise(logSize, present, noise);
    // A frame whose size cannot be read keeps the last one read: the smoother's bridge runs on as
    // a straight line past the last reading, and its exponential went to millions of metres.
    let lo = Infinity, hi = -Infinity;
    for (let t = 0; t < T; t++) {
      if (!present[t]) smooth[t] = smooth[t - 1];
      else (lo = Math.min(lo, smooth[t])), (hi = Math.max(hi, smooth[t]));
    }
    const depth0 = toCameraSpace(camera, first[r])[2];
    // A start behind the camera has no size to scale.
    if (!(depth0 > 0)) return null;
    const changes = hi - lo >= MIN_SIZE_CHANGE;
    const depths = Float64Array.from(smooth, (v) => (changes ? depth0 * Math.exp(smooth[0] - v) : depth0));
    return pinnedAt(problem, frames, r, depths) ?? (changes ? depths : null);
  });
}

/**
 * `depths` (a root's, by frame) made to meet the frames where the root is pinned: each pinned
 * frame's log ratio of pinned to estimated depth, interpolated between pinned frames and held
 * beyond them, corrects the estimate. Null where the root is pinned in front of the camera
 * nowhere.
 */
function pinnedAt(problem: SolveProblem, frames: FrameInput[], r: JointId, depths: Float64Array): Float64Array | null {
  const T = frames.length;
  const at: number[] = [];
  const ratio: number[] = [];
  for (let t = 0; t < T; t++) {
    const pin = frames[t].pins?.[r];
    const depth = pin ? toCameraSpace(problem.camera, pin)[2] : 0;
    // A pin behind the camera corrects nothing (the frame itself is placed by it).
    if (!(depth > 0)) continue;
    at.push(t);
    ratio.push(Math.log(depth / depths[t]));
  }
  if (!at.length) return null;
  let k = 0;
  return depths.map((d, t) => {
    while (k + 1 < at.length && at[k + 1] <= t) k++;
    const c = t <= at[0] ? ratio[0] : k + 1 >= at.length ? ratio[k] : ratio[k] + ((ratio[k + 1] - ratio[k]) * (t - at[k])) / (at[k + 1] - at[k]);
    return d * Math.exp(c);
  });
}

/**
 * The log of a part's drawn size in every frame into `out` (`present` set where read), from the
 * log drawn sizes of its limbs by frame (`logSizes`, pixels per unit of length) over `w` frames
 * either side: their {@link SIZE_QUANTILE} quantile, each frame's moved to frame t's scale by
 * `trend` (a log size by frame) where given: a figure coming nearer is drawn larger in the frames
 * after than in those before, and at the sequence's ends, where only one side is there, that
 * would bias it.
 */
export function pooledLogSizes(logSizes: number[][], w: number, trend: Float64Array | null, out: Float64Array, present: Uint8Array): void {
  const T = logSizes.length;
  for (let t = 0; t < T; t++) {
    const from = Math.max(0, t - w), to = Math.min(T - 1, t + w);
    let count = 0;
    for (let u = from; u <= to; u++) count += logSizes[u].length;
    if (count < 3) continue;
    const pool = new Float64Array(count);
    count = 0;
    for (let u = from; u <= to; u++) for (const v of logSizes[u]) pool[count++] = v + (trend ? trend[t] - trend[u] : 0);
    out[t] = selectKth(pool, Math.floor(SIZE_QUANTILE * (count - 1)));
    present[t] = 1;
  }
}

/** Moves each free root's part in `positions`, one frame's, to that frame's depth in `depths` ({@link freeRootDepths}, by root). */
export function placeFreeRoots(problem: SolveProblem, roots: readonly JointId[], depths: (Float64Array | null)[], positions: WorldPoint[], frame: FrameInput, t: number): void {
  roots.forEach((r, i) => {
    // A pinned frame's root is where its pin puts it. An undrawn one moves along its own ray: left
    // where the frame before had it, a walk towards the camera with only an arm drawn kept its
    // first depth, 2.1 m off.
    if (!depths[i] || frame.pins?.[r]) return;
    const drawn = frame.targets[r] ?? projectPoint(problem.camera, positions[r]);
    if (drawn) movePartTo(problem, positions, r, drawn, depths[i]![t]);
  });
}

/**
 * Each frame of an exact drawing whose parts' roots are free, solved on its own (refine), so that
 * the drawing fits and the root's depth with it: the first from `start`, each later one from the
 * frame before with the roots moved to the depths the drawing's size says ({@link
 * freeRootDepths}, read against the first frame as solved), then moved out to the farthest depth
 * that still fits ({@link farthestFit}); pins but the roots' are left to the walk
 * ({@link withRootPinsOnly}). Started from the frame before alone, the fit drifted as
 * the figure moved (every third clip drawn exactly with the root free: 233 mm against 128,
 * median); the farthest fit then took all 116 runs from 135 mm to 89.
 */
export function fitFreeRoots(problem: SolveProblem, frames: FrameInput[], roots: readonly JointId[], start: PreviousFrame, fps: number): FrameSolution[] {
  const out: FrameSolution[] = [];
  let depths: (Float64Array | null)[] = [];
  let previous = start;
  frames.forEach((drawn, t) => {
    const frame = withRootPinsOnly(drawn, roots);
    const positions = previous.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]);
    if (t > 0) placeFreeRoots(problem, roots, depths, positions, frame, t);
    const solution = farthestFit(problem, roots, solveFrame(problem, { ...previous, pose: { ...previous.pose, positions } }, frame, 'refine'), frame);
    if (t === 0) depths = freeRootDepths(problem, frames, roots, solution.pose.positions, fps);
    out.push(solution);
    previous = { pose: solution.pose, targets: frame.targets };
  });
  return out;
}

/**
 * `frame` without its pins but those of `roots`: a free root's fit (and the greedy start of a
 * rough drawing's walk) places the figure from its root and the drawing; a pin further out,
 * placed first, turned the limbs between to whichever side its inherited flips gave and left the
 * frames after at that depth (the biped's left ankle pinned every third frame: frames 24-29 9-14
 * px off). The walk's finishing refine meets those pins.
 */
export function withRootPinsOnly(frame: FrameInput, roots: readonly JointId[]): FrameInput {
  return frame.pins ? { ...frame, pins: frame.pins.map((p, j) => (roots.includes(j) ? p : undefined)) } : frame;
}

/** Bisection steps of {@link farthestFit}: the depth to a part in 30,000 (0.2 mm at 5 m). */
const FARTHEST_STEPS = 14;
/** How much farther than fitted {@link farthestFit} looks, at most. */
const FARTHEST_RATIO = 1.5;
/**
 * Residual (RMS pixels) above the fit's own, as a share of its part's drawn size ({@link
 * drawnExtentsPx}), at which a farther placement no longer fits: about 1e-3 px on the accuracy
 * bench's figures (270 px across, median), as it was in pixels. The trial starts at the fit's own
 * depth and may miss a little more than the refine did where that converged only to a thousandth
 * of its cost, so the slack decides which frames move out at all, and the flips chosen from them.
 * In pixels, QA's exact walk with its root free came out 19 mm off at 480x270, 57 at 1920x1080
 * and 155 at 7680x4320 (now 32 at each).
 */
const FIT_SLACK = 4e-6;

/**
 * `solution` (a frame of an exact drawing) with each free root's part moved out along the viewing
 * rays to the farthest depth at which the drawing still fits, to within `fitPx` (RMS pixels, by
 * default its own residual) and {@link FIT_SLACK}. A figure drawn exactly fits at every depth
 * nearer than its own, its limbs tilted further out of the picture, and at none farther, where
 * the limb drawn least foreshortened no longer reaches: so the farthest fit is the figure's
 * depth, to the foreshortening of that limb, while a fit started nearer stays nearer. Each trial places the
 * frame with the thesis' conversion (greedy) from the root, with the frame's flips; a frame that
 * does not fit so where it is stays as it is.
 */
export function farthestFit(problem: SolveProblem, roots: readonly JointId[], solution: FrameSolution, frame: FrameInput, fitPx = solution.residualPx): FrameSolution {
  if (problem.camera.camera.projection === 'orthographic') return solution;
  const eye = problem.camera.camera.position;
  const previous: PreviousFrame = { pose: solution.pose, targets: [] };
  let best = solution;
  // The animator's flips over the solution's: a limb it left in the picture plane reads either way.
  const flipsOf = (pose: FrameSolution['pose']) => pose.flips.map((f, s) => frame.flips?.[s] ?? f);
  const extents = drawnExtentsPx(problem, frame.targets);
  for (const r of roots) {
    if (!frame.targets[r] || frame.pins?.[r] || problem.skeleton.joints[r].lock) continue;
    const limit = fitPx + FIT_SLACK * extents[problem.topology.part[r]];
    const from = best.pose.positions;
    const pins = from.map((p, j): WorldPoint | undefined => frame.pins?.[j] ?? (roots.includes(j) ? p : undefined));
    const strained = best.strained.length;
    const place = (s: number) => {
      const p = from[r];
      pins[r] = [eye[0] + s * (p[0] - eye[0]), eye[1] + s * (p[1] - eye[1]), eye[2] + s * (p[2] - eye[2])];
      const trial = greedyFrame(problem, previous, { ...frame, pins, flips: flipsOf(best.pose) });
      return trial.residualPx <= limit && trial.strained.length <= strained ? trial : null;
    };
    let fits = place(1);
    if (!fits) continue;
    let lo = 1, hi = FARTHEST_RATIO;
    for (let i = 0; i < FARTHEST_STEPS; i++) {
      const mid = (lo + hi) / 2;
      const trial = place(mid);
      if (trial) (lo = mid), (fits = trial);
      else hi = mid;
    }
    best = { pose: fits.pose, residualPx: fits.residualPx, strained: fits.strained, depthKeptAt: solution.depthKeptAt };
  }
  return best;
}
