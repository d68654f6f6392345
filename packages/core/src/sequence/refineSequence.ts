import { projectPoint } from '../camera/camera.ts';
import { differenceNoise } from '../math/differenceNoise.ts';
import type { WorldPoint } from '../math/vec3.ts';
import { spanningTree } from '../skeleton/spanningTree.ts';
import type { FrameInput, FrameSolution, SolveProblem } from '../solve/problem.ts';
import { refineFrame } from '../solve/refineFrame.ts';

/** Options for {@link refineSequence}; every field has a default in {@link SEQUENCE_REFINE_DEFAULTS}. */
export interface SequenceRefineOptions {
  /** Frames per second of the drawings. */
  fps: number;
  /**
   * Plausible angular acceleration of a limb, rad/s²: times a joint's distance from its part's
   * root it is the joint's plausible acceleration, the unit of the smoothness term.
   */
  angularAcceleration: number;
  /** Passes over the frames at most (alternately forwards and backwards). */
  sweeps: number;
  /** Stop when a pass lowers the total cost by less than this fraction. */
  tolerance: number;
  /**
   * A drawing whose estimated noise is below this fraction of its drawn limbs' lengths (median
   * over joints) counts as exact and is returned unchanged: smoothing could only blur true motion.
   * On the shared clips exact drawings measure at most 0.015 (fast motion at 30 fps) and drawings
   * with 5% limb noise or our hand model at least 0.043.
   */
  exactBelow: number;
}

/** Defaults for {@link SequenceRefineOptions}. */
export const SEQUENCE_REFINE_DEFAULTS: SequenceRefineOptions = { fps: 24, angularAcceleration: 60, sweeps: 4, tolerance: 1e-3, exactBelow: 0.02 };

/** The result of {@link refineSequence}: the frames and the cost they end at. */
export interface SequenceRefinement {
  frames: FrameSolution[];
  /** Total cost (noise-weighted reprojection + smoothness) of the start and of the result. */
  cost: { start: number; end: number };
  /** Its two parts at the end; equal to the start's where nothing changed. */
  reprojection: number;
  smoothness: number;
  /** Passes made (0: the drawing is exact, or too short to smooth). */
  sweeps: number;
  /** The drawing's noise relative to its limbs' drawn lengths: what `exactBelow` is compared with. */
  relativeNoise: number;
}

/**
 * Global refinement over the sequence (beyond the thesis), with every segment length exact.
 *
 * Minimises, over every joint's 3D position in every frame,
 *   Σ_t Σ_j w_tj |π(x_tj) − drawn_tj|² / σ_j²  +  Σ_t Σ_j |x_{t−1,j} − 2 x_tj + x_{t+1,j}|² / a_j²
 * subject to every segment length, plane lock and pin in every frame: the reprojection to the
 * drawing from the drawing camera, weighted by each joint's drawing noise σ_j (pixels, read off the
 * drawn track's third differences), plus the joints' accelerations in 3D, weighted by a plausible
 * acceleration a_j (the angular-acceleration prior times the joint's lever arm from its part's
 * root, per frame²). That is the maximum a-posteriori motion for white drawing noise and a
 * Gaussian acceleration prior.
 *
 * Method: block coordinate descent (Gauss–Seidel over frames). With its neighbours fixed, one
 * frame's share of the cost is its reprojection plus Σ_j W_j |x_tj − m_tj|², where m_tj is the
 * position its neighbours predict and W_j the combined weight of the second differences it
 * appears in — exactly {@link refineFrame}'s problem with an anchor, which keeps every length exact
 * to rounding. A frame's new pose is kept only if its share of the cost falls, so the total never
 * rises; passes alternate direction and stop when they gain less than `tolerance`. Frames are
 * coupled only to their neighbours, so a pass costs one refine per frame.
 *
 * Starts from `start` (normally `auto`'s result, toward/away choices made) and never ends with a
 * higher total cost; an exact drawing (noise below `exactBelow`) comes back unchanged. The pose
 * priors are not part of the cost: they choose between mirror images, which this continuous
 * refinement never swaps.
 */
export function refineSequence(
  problem: SolveProblem,
  frames: FrameInput[],
  start: FrameSolution[],
  options: Partial<SequenceRefineOptions> = {},
): SequenceRefinement {
  const opts = { ...SEQUENCE_REFINE_DEFAULTS, ...options };
  const T = frames.length;
  const noise = jointNoise(problem, frames);
  const accel = jointAcceleration(problem, opts);
  const pixelWeight = noise.sigma.map((s) => 1 / (s * s));
  const accelWeight = accel.map((a) => 1 / (a * a));
  const positions = start.map((s) => s.pose.positions);
  const terms = () => costTerms(problem, frames, positions, pixelWeight, accelWeight);
  const initial = terms();
  const unchanged: SequenceRefinement = {
    frames: start,
    cost: { start: initial.reprojection + initial.smoothness, end: initial.reprojection + initial.smoothness },
    ...initial,
    sweeps: 0,
    relativeNoise: noise.relative,
  };
  if (T < 3 || noise.relative <= opts.exactBelow) return unchanged;

  const solutions = start.slice();
  let total = initial.reprojection + initial.smoothness;
  let sweeps = 0;
  for (let sweep = 0; sweep < opts.sweeps; sweep++) {
    sweeps++;
    for (let k = 0; k < T; k++) {
      const t = sweep % 2 === 0 ? k : T - 1 - k;
      const frame = frames[t];
      const { anchor, weights } = temporalAnchor(positions, t, accelWeight);
      const weighted: FrameInput = { ...frame, weights: frame.targets.map((_, j) => (frame.weights?.[j] ?? 1) * pixelWeight[j]) };
      const local = (pts: WorldPoint[]) => frameCost(problem, weighted, pts, anchor, weights);
      const before = local(positions[t]);
      const next = refineFrame(problem, weighted, solutions[t], { anchor: { positions: anchor, weights }, neverWorse: false });
      if (next.strained.length > solutions[t].strained.length) continue;
      if (!(local(next.pose.positions) < before)) continue;
      positions[t] = next.pose.positions;
      // refineFrame's residual is unweighted already: the weights only shape the solve.
      solutions[t] = next;
    }
    const now = terms();
    const after = now.reprojection + now.smoothness;
    const gain = total - after;
    total = after;
    if (gain <= opts.tolerance * Math.max(total, 1e-300)) break;
  }
  const end = terms();
  return { frames: solutions, cost: { start: unchanged.cost.start, end: end.reprojection + end.smoothness }, ...end, sweeps, relativeNoise: noise.relative };
}

/**
 * Each joint's drawing noise, pixels: the third-difference noise of its drawn track (x and y
 * pooled); and, deciding whether the drawing is exact, the median over the joints not pinned of
 * the noise of their drawn limbs' lengths relative to those lengths.
 */
function jointNoise(problem: SolveProblem, frames: FrameInput[]): { sigma: number[]; relative: number } {
  const { skeleton } = problem;
  const tree = spanningTree(skeleton);
  const T = frames.length;
  const raw: (number | null)[] = [];
  const relative: number[] = [];
  for (let j = 0; j < skeleton.joints.length; j++) {
    const p = tree.parent[j];
    const track = trackNoise(frames, j);
    raw.push(track);
    let pinned = 0;
    const lengths = new Float64Array(T);
    const drawn = new Uint8Array(T);
    for (let t = 0; t < T; t++) {
      if (frames[t].pins?.[j]) pinned++;
      const a = frames[t].targets[j];
      const b = p >= 0 ? frames[t].targets[p] : undefined;
      if (!a || !b) continue;
      lengths[t] = Math.hypot(a[0] - b[0], a[1] - b[1]);
      drawn[t] = 1;
    }
    // Exactness is judged as solveAuto judges it, on the drawn limb's length: smooth under any
    // true motion (only foreshortening changes it), where the joint's track carries the figure's
    // travel and swing. A joint pinned in most frames is placed, not drawn.
    const limb = differenceNoise(lengths, drawn);
    const typicalLength = median(Array.from(lengths).filter((_, t) => drawn[t]));
    if (limb !== null && 2 * pinned < T) relative.push(limb / Math.max(typicalLength, 1e-12));
  }
  const known = raw.filter((s): s is number => s !== null);
  const typical = known.length ? median(known) : 1;
  // A joint too rarely drawn to measure gets the figure's typical noise; none is taken as exact
  // (a zero would make its reprojection a hard constraint and stall the smoothing).
  const floor = Math.max(1e-3 * typical, 1e-6);
  return { sigma: raw.map((s) => Math.max(s ?? typical, floor)), relative: relative.length ? median(relative) : 0 };
}

/** Third-difference noise of joint j's drawn point, x and y pooled, pixels. */
function trackNoise(frames: FrameInput[], j: number): number | null {
  const T = frames.length;
  const present = new Uint8Array(T);
  const xs = new Float64Array(T);
  const ys = new Float64Array(T);
  for (let t = 0; t < T; t++) {
    const a = frames[t].targets[j];
    if (!a) continue;
    present[t] = 1;
    xs[t] = a[0];
    ys[t] = a[1];
  }
  const nx = differenceNoise(xs, present);
  const ny = differenceNoise(ys, present);
  return nx === null || ny === null ? null : Math.sqrt((nx * nx + ny * ny) / 2);
}

/**
 * Each joint's plausible acceleration per frame², scene units: the angular-acceleration prior
 * times its lever arm — the length of the tree path from its part's root, plus a quarter of the
 * longest segment so the root itself may move.
 */
function jointAcceleration(problem: SolveProblem, opts: SequenceRefineOptions): number[] {
  const { skeleton } = problem;
  const tree = spanningTree(skeleton);
  const reach = new Float64Array(skeleton.joints.length);
  let longest = 0;
  for (const s of skeleton.segments) longest = Math.max(longest, s.length);
  for (const j of tree.order) {
    const p = tree.parent[j];
    reach[j] = p < 0 ? 0 : reach[p] + skeleton.segments[tree.parentSegment[j]].length;
  }
  const dt = 1 / opts.fps;
  return Array.from(reach, (r) => Math.max(opts.angularAcceleration * dt * dt * (r + 0.25 * longest), 1e-12));
}

/**
 * Frame t's share of the smoothness term as Σ_j W_j |x_tj − m_tj|² (+ a constant): each second
 * difference c·x_t + R it appears in (c = 1, −2 or 1) contributes weight a·c² towards −R/c.
 */
function temporalAnchor(positions: WorldPoint[][], t: number, accelWeight: number[]): { anchor: WorldPoint[]; weights: number[] } {
  const T = positions.length;
  const n = accelWeight.length;
  const anchor: WorldPoint[] = [];
  const weights: number[] = [];
  for (let j = 0; j < n; j++) {
    let w = 0;
    const m: WorldPoint = [0, 0, 0];
    for (let centre = t - 1; centre <= t + 1; centre++) {
      if (centre < 1 || centre > T - 2) continue;
      const c = centre === t ? -2 : 1;
      // R: the other two terms of x_{centre−1} − 2 x_centre + x_{centre+1}.
      for (let i = 0; i < 3; i++) {
        let R = 0;
        for (const [frame, coef] of [[centre - 1, 1], [centre, -2], [centre + 1, 1]] as const) if (frame !== t) R += coef * positions[frame][j][i];
        m[i] += c * c * (-R / c);
      }
      w += c * c;
    }
    anchor.push(w > 0 ? [m[0] / w, m[1] / w, m[2] / w] : positions[t][j]);
    weights.push(w * accelWeight[j]);
  }
  return { anchor, weights };
}

/** One frame's share of the cost: weighted reprojection plus its anchored smoothness. */
function frameCost(problem: SolveProblem, frame: FrameInput, pts: WorldPoint[], anchor: WorldPoint[], weights: number[]): number {
  let f = 0;
  const diag2 = problem.camera.camera.width ** 2 + problem.camera.camera.height ** 2;
  pts.forEach((p, j) => {
    if (!frame.pins?.[j]) f += weights[j] * ((p[0] - anchor[j][0]) ** 2 + (p[1] - anchor[j][1]) ** 2 + (p[2] - anchor[j][2]) ** 2);
    const target = frame.targets[j];
    if (!target) return;
    const q = projectPoint(problem.camera, p);
    const w = frame.weights?.[j] ?? 1;
    f += q ? w * ((q[0] - target[0]) ** 2 + (q[1] - target[1]) ** 2) : w * diag2;
  });
  return f;
}

/** The two parts of the total cost of a whole motion. */
function costTerms(problem: SolveProblem, frames: FrameInput[], positions: WorldPoint[][], pixelWeight: number[], accelWeight: number[]) {
  let reprojection = 0;
  let smoothness = 0;
  const diag2 = problem.camera.camera.width ** 2 + problem.camera.camera.height ** 2;
  positions.forEach((pts, t) => {
    const frame = frames[t];
    pts.forEach((p, j) => {
      const target = frame.targets[j];
      if (target) {
        const q = projectPoint(problem.camera, p);
        const w = (frame.weights?.[j] ?? 1) * pixelWeight[j];
        reprojection += q ? w * ((q[0] - target[0]) ** 2 + (q[1] - target[1]) ** 2) : w * diag2;
      }
      if (t >= 1 && t + 1 < positions.length) {
        const a = positions[t - 1][j];
        const b = positions[t + 1][j];
        smoothness += accelWeight[j] * ((a[0] - 2 * p[0] + b[0]) ** 2 + (a[1] - 2 * p[1] + b[1]) ** 2 + (a[2] - 2 * p[2] + b[2]) ** 2);
      }
    });
  });
  return { reprojection, smoothness };
}

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}
