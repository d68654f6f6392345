import { bandedCholesky } from '../math/bandedCholesky.ts';
import { differenceNoise } from '../math/differenceNoise.ts';
import { selectKth } from '../math/selectKth.ts';
import type { WorldPoint } from '../math/vec3.ts';
import { spanningTree, type SpanningTree } from '../skeleton/spanningTree.ts';
import { lengthFloor, poseFlips, residualPx, strainedSegments } from '../solve/frameDiagnostics.ts';
import type { FrameInput, FrameSolution, SolveProblem } from '../solve/problem.ts';
import { refineFrame } from '../solve/refineFrame.ts';

/** Options for {@link refineSequence}; every field has a default in {@link SEQUENCE_REFINE_DEFAULTS}. */
export interface SequenceRefineOptions {
  /** Frames per second of the drawings. */
  fps: number;
  /**
   * Plausible angular acceleration of a limb, rad/s²: times a joint's distance from its part's
   * root it is the joint's plausible acceleration, the unit of the smoothness term. The default
   * (15, with `robustScale` 3) measured best on the shared clips' 5% and 10% drawings (true flips
   * given, every third clip): 27.6 / 42.6 mm MPJPE, where the quadratic loss did best at 30
   * (29.0 / 43.8; at 60, 31.9 / 46.1).
   */
  angularAcceleration: number;
  /** Passes over the frames at most (alternately forwards and backwards), after the segment passes. */
  sweeps: number;
  /**
   * Passes over the segments at most, before the frame passes: each segment's direction solved
   * over the whole sequence at once (see {@link refineSequence}). Only where every frame is a
   * plain tree (no cycle, no plane lock, no pin but at a part's root); elsewhere frame passes alone.
   */
  segmentSweeps: number;
  /**
   * Scale of the acceleration term's Cauchy loss, in plausible accelerations: a joint's term is
   * κ² log(1 + (|Δ²x| / a)² / κ²), quadratic for accelerations well under κ·a and growing only
   * logarithmically beyond, so sudden moves (a kick, a foot planted) are not smoothed like noise.
   * Infinity: the plain quadratic. Real motion is mostly smooth with bursts, which a quadratic can
   * only allow for by smoothing everything less.
   */
  robustScale: number;
  /**
   * Weight of the planted-foot term, in units of a joint's acceleration term: a joint drawn near
   * the drawing's lowest point and holding still there over five frames either side pays for
   * moving in 3D from one frame to the next, |x_{t+1} − x_t|² / a² times this (see `stillWeights`).
   * A foot on the ground is still, but the drawing does not show its depth, which the rest of the
   * cost would leave free to drift. 0 turns it off. The default measured best of 1, 3.3 and 11 on
   * the shared clips (every third clip, 5% / 2 px and 10% / 4 px).
   */
  stillWeight: number;
  /** Stop when a pass lowers the total cost by less than this fraction. */
  tolerance: number;
  /**
   * A drawing whose estimated noise is below this fraction of its drawn limbs' lengths (median
   * over joints) counts as exact and is returned unchanged: smoothing could only blur true motion.
   * On the shared clips exact drawings measure at most 0.015 (fast motion at 30 fps) and drawings
   * with 5% limb noise or our hand model at least 0.043.
   */
  exactBelow: number;
  /**
   * Called after each pass with the work done and the total, in passes of one frame: every pass
   * counted at its most (`(segmentSweeps + sweeps)` times the frames); passes not needed (an exact
   * drawing, an early stop) count as done where they are skipped. Monotone, ending at the total.
   */
  onProgress: ((done: number, total: number) => void) | null;
}

/** Defaults for {@link SequenceRefineOptions}. */
export const SEQUENCE_REFINE_DEFAULTS: SequenceRefineOptions = { fps: 24, angularAcceleration: 15, sweeps: 1, segmentSweeps: 3, robustScale: 3, stillWeight: 3.3, tolerance: 1e-3, exactBelow: 0.02, onProgress: null };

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
 *     + Σ_t Σ_j s_tj |x_{t+1,j} − x_tj|² / a_j²
 * subject to every segment length, plane lock and pin in every frame: the reprojection to the
 * drawing from the drawing camera, weighted by each joint's drawing noise σ_j (pixels, read off the
 * drawn track's third differences), plus the joints' accelerations in 3D, weighted by a plausible
 * acceleration a_j (the angular-acceleration prior times the joint's lever arm from its part's
 * root, per frame²). That is the maximum a-posteriori motion for white drawing noise and a
 * Gaussian acceleration prior. The last term holds a planted foot still: s_tj is `stillWeight`
 * where joint j is drawn on the ground and still in the picture around frame t, fading to 0 as it
 * lifts or moves (see `stillWeights`).
 *
 * Method, two kinds of block coordinate descent, each step kept only if the cost falls, so the
 * total never rises; passes stop when they gain less than `tolerance`:
 * 1. Segment passes (`segmentSweeps`): one segment's direction in every frame at once, its subtree
 *    carried along — a block-pentadiagonal least-squares problem over time solved exactly, which
 *    moves slow errors over long stretches of frames in one pass (see `segmentSweep`).
 * 2. Frame passes (`sweeps`, Gauss–Seidel over frames, alternately forwards and backwards). With
 *    its neighbours fixed, one frame's share of the cost is its reprojection plus
 *    Σ_j W_j |x_tj − m_tj|², where m_tj is the position its neighbours predict and W_j the combined
 *    weight of the second differences it appears in — exactly {@link refineFrame}'s problem with an
 *    anchor, which keeps every length exact to rounding (a plain tree takes a cheaper step of
 *    its own). They polish what the segment passes leave frame by frame.
 * Lengths are exact by construction in both. Neither moves a limb through the picture plane (a
 * step that would goes half way to it): the toward/away choices are the start's, since a mirror
 * image can fit the drawing about as well and the cost, without the pose priors, cannot tell.
 *
 * Starts from `start` (normally `auto`'s result, toward/away choices made) and never ends with a
 * higher total cost; an exact drawing (noise below `exactBelow`) comes back unchanged. The pose
 * priors are not part of the cost: they choose between mirror images, which this continuous
 * refinement never swaps (on plain-tree frames; the general per-frame refine of other frames may).
 */
export function refineSequence(
  problem: SolveProblem,
  frames: FrameInput[],
  start: FrameSolution[],
  options: Partial<SequenceRefineOptions> = {},
): SequenceRefinement {
  const opts = { ...SEQUENCE_REFINE_DEFAULTS, ...options };
  const T = frames.length;
  const n = problem.skeleton.joints.length;
  const plain = spanningTree(problem.skeleton);
  const drawing = packDrawing(frames, n);
  const noise = jointNoise(problem, plain, drawing, T);
  const accelWeight = Float64Array.from(jointAcceleration(problem, plain, opts), (a) => 1 / (a * a));
  const pixelWeight = noise.sigma.map((s) => 1 / (s * s));
  const tree = frameTree(problem, frames);
  const motion = packMotion(problem, frames, start, pixelWeight, tree.tree, drawing);
  motion.kappa2 = opts.robustScale * opts.robustScale;
  stillWeights(drawing, noise.sigma, accelWeight, opts.stillWeight, motion.still, T, n);
  const { x } = motion;
  // Each frame's weighted reprojection at its current pose, kept up to date as poses are accepted:
  // a frame's share of the cost then needs only its smoothness recomputed, and the total's
  // reprojection is their sum.
  const reprojection = new Float64Array(T);
  reprojectAll(motion, reprojection);
  const initial = costTerms(motion, accelWeight, reprojection);
  const unchanged: SequenceRefinement = {
    frames: start,
    cost: { start: initial.reprojection + initial.smoothness, end: initial.reprojection + initial.smoothness },
    ...initial,
    sweeps: 0,
    relativeNoise: noise.relative,
  };
  const planned = T * (opts.segmentSweeps + opts.sweeps);
  const report = (done: number) => opts.onProgress?.(done, planned);
  if (T < 3 || noise.relative <= opts.exactBelow) {
    report(planned);
    return unchanged;
  }

  const solutions = start.slice();
  // The drawing weighted by each joint's noise, as the per-frame refine sees it (made when needed).
  const weighted: FrameInput[] = [];
  // Scratch rewritten for every frame: its anchor, the anchor's weights, the candidate pose.
  const anchor = new Float64Array(n * 3);
  const weights = new Float64Array(n);
  const candidate = new Float64Array(n * 3);
  // Frames moved by the tree step, whose solutions are made once at the end.
  const moved = new Uint8Array(T);
  let total = initial.reprojection + initial.smoothness;
  let sweeps = 0;
  if (tree.solvable.every((ok) => ok === 1)) {
    const scratch = segmentScratch(T, n);
    for (let pass = 0; pass < opts.segmentSweeps; pass++) {
      const gain = segmentSweep(motion, tree.tree, accelWeight, scratch, reprojection, total, pass + 1 < opts.segmentSweeps);
      if (gain > 0) moved.fill(1);
      total -= gain;
      if (gain <= opts.tolerance * Math.max(total, 1e-300)) break;
      if (pass + 1 < opts.segmentSweeps) report(T * (pass + 1));
    }
  }
  if (opts.segmentSweeps > 0) report(T * opts.segmentSweeps);
  for (let sweep = 0; sweep < opts.sweeps; sweep++) {
    sweeps++;
    // A frame's share of the cost differs from the total by terms it does not touch, so the total
    // falls by exactly the sum of what the kept frame steps gained.
    let gain = 0;
    for (let k = 0; k < T; k++) {
      const t = sweep % 2 === 0 ? k : T - 1 - k;
      const at = t * n * 3;
      temporalAnchor(motion, t, accelWeight, anchor, weights);
      const before = frameSmoothness(motion, t, x, at, anchor, weights) + reprojection[t];
      if (tree.solvable[t]) {
        treeStep(motion, tree.tree, t, anchor, weights, candidate);
        const rep = frameReprojection(motion, t, candidate, 0);
        const after = frameSmoothness(motion, t, candidate, 0, anchor, weights) + rep;
        if (!(after < before)) continue;
        x.set(candidate, at);
        reprojection[t] = rep;
        moved[t] = 1;
        gain += before - after;
        continue;
      }
      weighted[t] ??= { ...frames[t], weights: frames[t].targets.map((_, j) => (frames[t].weights?.[j] ?? 1) * pixelWeight[j]) };
      const pull = { positions: Array.from({ length: n }, (_, j): WorldPoint => [anchor[3 * j], anchor[3 * j + 1], anchor[3 * j + 2]]), weights: Array.from(weights) };
      const next = refineFrame(problem, weighted[t], solutions[t], { anchor: pull, neverWorse: false });
      if (next.strained.length > solutions[t].strained.length) continue;
      next.pose.positions.forEach((p, j) => candidate.set(p, 3 * j));
      const rep = frameReprojection(motion, t, candidate, 0);
      const after = frameSmoothness(motion, t, candidate, 0, anchor, weights) + rep;
      if (!(after < before)) continue;
      x.set(candidate, at);
      reprojection[t] = rep;
      // refineFrame's residual is unweighted already: the weights only shape the solve.
      solutions[t] = next;
      moved[t] = 0;
      gain += before - after;
    }
    total -= gain;
    if (gain <= opts.tolerance * Math.max(total, 1e-300)) break;
    if (sweep + 1 < opts.sweeps) report(T * (opts.segmentSweeps + sweep + 1));
  }
  for (let t = 0; t < T; t++) {
    if (!tree.solvable[t] || !frames[t].flips?.some(Boolean) || !restoreFixedSides(motion, tree.tree, frames[t], t)) continue;
    moved[t] = 1;
    reprojection[t] = frameReprojection(motion, t, x, t * n * 3);
  }
  const floor = lengthFloor(problem);
  const { skeleton, camera } = problem;
  for (let t = 0; t < T; t++) {
    if (!moved[t]) continue;
    const pts: WorldPoint[] = [];
    for (let j = 0; j < n; j++) pts.push([x[(t * n + j) * 3], x[(t * n + j) * 3 + 1], x[(t * n + j) * 3 + 2]]);
    solutions[t] = {
      pose: { positions: pts, flips: poseFlips(problem, pts, frames[t].flips, start[t].pose.flips) },
      residualPx: residualPx(camera, pts, frames[t].targets),
      strained: strainedSegments(skeleton, pts, floor),
      depthKeptAt: start[t].depthKeptAt,
    };
  }
  const end = costTerms(motion, accelWeight, reprojection);
  report(planned);
  return { frames: solutions, cost: { start: unchanged.cost.start, end: end.reprojection + end.smoothness }, ...end, sweeps, relativeNoise: noise.relative };
}
/**
 * The motion and its drawing as flat arrays, the form the frame loop reads without allocating:
 * joint j of frame t at index t·n + j (times 3 for points, times 2 for pixels).
 */
interface Motion {
  T: number;
  n: number;
  camera: Projector;
  /** 3D positions, rewritten as frame steps are kept. */
  x: Float64Array;
  /** Drawn points, and whether each joint is drawn. */
  target: Float64Array;
  drawn: Uint8Array;
  /** Each drawn point's weight times its joint's noise weight 1/σ². */
  weight: Float64Array;
  /** Pins, and whether each joint is pinned. */
  pin: Float64Array;
  pinned: Uint8Array;
  /**
   * Per frame and joint, the side of the picture plane its tree segment keeps (its toward/away
   * state in the start): +1 where the joint lies farther from the eye than its tree parent, −1
   * nearer, 0 for a root.
   */
  side: Int8Array;
  /**
   * Per joint, whether its tree segment's flip is judged at it (the segment's b end, 1) or at its
   * parent (0): where the view ray is taken, which moves the plane's boundary (see keepSide).
   */
  atChild: Uint8Array;
  /** κ² of the acceleration term's Cauchy loss (Infinity: quadratic). */
  kappa2: number;
  /** Per frame t and joint j (t·n + j): the planted-foot term's weight s_tj on the step t → t+1 (0 off the ground, moving in the picture, and at the last frame). */
  still: Float64Array;
}

/** The drawing camera as plain numbers. */
interface Projector {
  orthographic: boolean;
  /** Pixels per unit (orthographic) or focal length in pixels, and the image centre. */
  s: number;
  cx: number;
  cy: number;
  /** Squared image diagonal: the cost of a point behind the eye. */
  diag2: number;
  /** Eye position and the right, up and forward axes. */
  e: Float64Array;
  r: Float64Array;
  u: Float64Array;
  f: Float64Array;
}

/** The drawn points and pins as flat arrays (joint j of frame t at t·n + j, as in {@link Motion}). */
type Drawing = Pick<Motion, 'target' | 'drawn' | 'pin' | 'pinned'>;

/** Packs the drawing once: the noise estimate and the motion both read it, a joint at a time or a frame at a time. */
function packDrawing(frames: FrameInput[], n: number): Drawing {
  const T = frames.length;
  const target = new Float64Array(T * n * 2);
  const drawn = new Uint8Array(T * n);
  const pin = new Float64Array(T * n * 3);
  const pinned = new Uint8Array(T * n);
  for (let t = 0; t < T; t++) {
    const { targets, pins } = frames[t];
    for (let j = 0; j < n; j++) {
      const i = t * n + j;
      const q = targets[j];
      if (q) {
        target[2 * i] = q[0];
        target[2 * i + 1] = q[1];
        drawn[i] = 1;
      }
      const fixed = pins?.[j];
      if (fixed) {
        pin[3 * i] = fixed[0];
        pin[3 * i + 1] = fixed[1];
        pin[3 * i + 2] = fixed[2];
        pinned[i] = 1;
      }
    }
  }
  return { target, drawn, pin, pinned };
}

/** Packs the start motion and the drawing's weights (its points' times their joints' noise weights). */
function packMotion(problem: SolveProblem, frames: FrameInput[], start: FrameSolution[], pixelWeight: number[], tree: FrameTree, drawing: Drawing): Motion {
  const T = frames.length;
  const n = problem.skeleton.joints.length;
  const cam = problem.camera;
  const { width, height } = cam.camera;
  const camera: Projector = {
    orthographic: cam.camera.projection === 'orthographic',
    s: cam.pixelScale,
    cx: width / 2,
    cy: height / 2,
    diag2: width ** 2 + height ** 2,
    e: Float64Array.from(cam.camera.position),
    r: Float64Array.from(cam.right),
    u: Float64Array.from(cam.up),
    f: Float64Array.from(cam.forward),
  };
  const { target, drawn, pin, pinned } = drawing;
  const x = new Float64Array(T * n * 3);
  const weight = new Float64Array(T * n);
  const side = new Int8Array(T * n);
  for (let t = 0; t < T; t++) {
    const { weights } = frames[t];
    const { positions, flips } = start[t].pose;
    for (let j = 0; j < n; j++) {
      const i = t * n + j;
      const p = positions[j];
      x[3 * i] = p[0];
      x[3 * i + 1] = p[1];
      x[3 * i + 2] = p[2];
      if (drawn[i]) weight[i] = (weights?.[j] ?? 1) * pixelWeight[j];
      const seg = tree.parentSegment[j];
      if (seg < 0) continue;
      // A segment's flip is about its own direction a → b: 'away' means b is the farther end. The
      // animator's flip holds even where the start left the limb across the plane.
      const sense = problem.skeleton.segments[seg].b === j ? 1 : -1;
      side[i] = ((frames[t].flips?.[seg] ?? flips[seg]) === 'away' ? 1 : -1) * sense;
    }
  }
  const atChild = Uint8Array.from(tree.parentSegment, (seg, j) => (seg >= 0 && problem.skeleton.segments[seg].b === j ? 1 : 0));
  return { T, n, camera, x, target, drawn, weight, pin, pinned, side, atChild, kappa2: Infinity, still: new Float64Array(T * n) };
}

/** The tree the fast frame step walks, as flat arrays. */
interface FrameTree {
  /** Joints, parents first; each joint's parent (−1 at a root) and its segment's length. */
  order: Int32Array;
  parent: Int32Array;
  /** Each joint's tree segment (−1 at a root). */
  parentSegment: Int32Array;
  length: Float64Array;
}

/**
 * The spanning tree the fast frame step walks (each part rooted at its joint pinned in most
 * frames), and which frames it can solve alone: no cycle, no plane lock, no pin but at a root.
 */
function frameTree(problem: SolveProblem, frames: FrameInput[]): { tree: FrameTree; solvable: Uint8Array } {
  const { skeleton, topology } = problem;
  const pinCount = new Array<number>(skeleton.joints.length).fill(0);
  for (const f of frames) f.pins?.forEach((p, j) => p && pinCount[j]++);
  const partRoots = topology.partCenter.map((centre, part) => {
    let best = centre;
    for (let j = 0; j < skeleton.joints.length; j++) if (topology.part[j] === part && pinCount[j] > pinCount[best]) best = j;
    return best;
  });
  const tree = spanningTree(skeleton, undefined, partRoots);
  const roots = new Set(tree.roots);
  const treeOnly = tree.brokenSegmentIds.length === 0 && !skeleton.joints.some((j) => j.lock);
  const solvable = Uint8Array.from(frames, (frame) => (treeOnly && !frame.pins?.some((p, j) => p && !roots.has(j)) ? 1 : 0));
  const length = Float64Array.from(tree.parentSegment, (s) => (s < 0 ? 0 : skeleton.segments[s].length));
  return { tree: { order: Int32Array.from(tree.order), parent: Int32Array.from(tree.parent), parentSegment: Int32Array.from(tree.parentSegment), length }, solvable };
}

/**
 * Inner Gauss–Newton passes of {@link treeStep}: a third (the earlier choice) changed no median
 * on the shared clips (5% and 10% drawings, true flips given, every third clip) and cost 6 ms on
 * the speed bench's 1,000 frames.
 */
const TREE_PASSES = 2;

/**
 * One frame's share of the cost minimised on the tree, fast: each joint's own Gauss–Newton step
 * (its weighted pixel residual and its pull to the anchor touch it alone, a 3x3 system), then
 * put back at its segment's length from its already placed parent along the direction to the
 * stepped point — so every length is exact by construction. Not the exact constrained minimum
 * that {@link refineFrame} finds, but a descent step the caller keeps only if the cost falls.
 * Starts from frame t's pose and writes the result into `out`.
 */
function treeStep(motion: Motion, tree: FrameTree, t: number, anchor: Float64Array, weights: Float64Array, out: Float64Array): void {
  const { n, target, drawn, weight, pin, pinned, x, camera } = motion;
  const base = t * n;
  out.set(x.subarray(3 * base, 3 * (base + n)));
  const P = PROJECTION;
  for (let pass = 0; pass < TREE_PASSES; pass++) {
    for (let k = 0; k < n; k++) {
      const j = tree.order[k];
      const p = tree.parent[j];
      const i = base + j;
      const o = 3 * j;
      if (p < 0 && pinned[i]) {
        out[o] = pin[3 * i];
        out[o + 1] = pin[3 * i + 1];
        out[o + 2] = pin[3 * i + 2];
        continue;
      }
      const x0 = out[o], x1 = out[o + 1], x2 = out[o + 2];
      const W = weights[j];
      let h00 = W, h01 = 0, h02 = 0, h11 = W, h12 = 0, h22 = W;
      let g0 = W * (x0 - anchor[o]), g1 = W * (x1 - anchor[o + 1]), g2 = W * (x2 - anchor[o + 2]);
      if (drawn[i] && project(motion.camera, out, o, P)) {
        const w = weight[i];
        const eu = P[0] - target[2 * i];
        const ev = P[1] - target[2 * i + 1];
        h00 += w * (P[2] * P[2] + P[5] * P[5]);
        h01 += w * (P[2] * P[3] + P[5] * P[6]);
        h02 += w * (P[2] * P[4] + P[5] * P[7]);
        h11 += w * (P[3] * P[3] + P[6] * P[6]);
        h12 += w * (P[3] * P[4] + P[6] * P[7]);
        h22 += w * (P[4] * P[4] + P[7] * P[7]);
        g0 += w * (P[2] * eu + P[5] * ev);
        g1 += w * (P[3] * eu + P[6] * ev);
        g2 += w * (P[4] * eu + P[7] * ev);
      }
      SYSTEM[0] = h00;
      SYSTEM[1] = h01;
      SYSTEM[2] = h02;
      SYSTEM[3] = h11;
      SYSTEM[4] = h12;
      SYSTEM[5] = h22;
      SYSTEM[6] = g0;
      SYSTEM[7] = g1;
      SYSTEM[8] = g2;
      const step = solveSymmetric3(SYSTEM, STEP);
      const mx = step ? x0 - STEP[0] : x0;
      const my = step ? x1 - STEP[1] : x1;
      const mz = step ? x2 - STEP[2] : x2;
      if (p < 0) {
        out[o] = mx;
        out[o + 1] = my;
        out[o + 2] = mz;
        continue;
      }
      const L = tree.length[j];
      const q = 3 * p;
      let dx = mx - out[q], dy = my - out[q + 1], dz = mz - out[q + 2];
      // Not Math.hypot: no overflow is possible at scene scale, and it is several times slower.
      let len = Math.sqrt(dx * dx + dy * dy + dz * dz);
      if (!(len > 1e-12 * L)) {
        dx = x0 - out[q];
        dy = x1 - out[q + 1];
        dz = x2 - out[q + 2];
        len = Math.sqrt(dx * dx + dy * dy + dz * dz);
      }
      // Never through the picture plane (see segmentSweep): the side now is that of the
      // accepted pose, the new one is judged from the parent where it is placed.
      if (motion.side[i] !== 0 && len > 0) {
        const a = 3 * (base + j), b = 3 * (base + p);
        const atChild = motion.atChild[j];
        viewAt(camera, x, b, VIEW);
        const from = VIEW[3];
        const lift = atChild ? L / from : 0;
        const now = ((x[a] - x[b]) * VIEW[0] + (x[a + 1] - x[b + 1]) * VIEW[1] + (x[a + 2] - x[b + 2]) * VIEW[2]) / L + lift;
        UNIT[0] = dx / len;
        UNIT[1] = dy / len;
        UNIT[2] = dz / len;
        viewAt(camera, out, q, VIEW);
        const placed = VIEW[3];
        const placedLift = atChild ? L / placed : 0;
        if (keepSide(motion.side[i], now, UNIT, VIEW, placedLift)) {
          dx = UNIT[0];
          dy = UNIT[1];
          dz = UNIT[2];
          len = 1;
        }
      }
      const scale = len > 0 ? L / len : 0;
      out[o] = out[q] + scale * dx;
      out[o + 1] = out[q + 1] + scale * dy;
      out[o + 2] = out[q + 2] + scale * dz;
    }
  }
}

/** Scratch for {@link segmentSweep}: per frame and joint, and per frame for the segment being solved. */
interface SegmentScratch {
  /** The motion at the pass's start (restored if the pass does not lower the cost). */
  x0: Float64Array;
  /**
   * Per joint and frame — joint-major, joint j of frame t at j·T + t (times 6 or 3), so that a
   * segment's solve over time reads its run in order rather than a cache line per frame —
   * over the joint's subtree at the pass's start: the reprojection's
   * Gauss–Newton model in 3D, Σ w JᵀJ (6: xx xy xz yy yz zz) and Σ w Jᵀr; and, for the second
   * difference centred at that frame, Σ ω_k Δ²x_k and Σ ω_k (ω the acceleration term's weights,
   * the loss's slope times a_k).
   */
  hess: Float64Array;
  grad: Float64Array;
  accel: Float64Array;
  rowWeight: Float64Array;
  /** The same for the planted-foot term's step from that frame to the next: Σ s_k (x_k,t+1 − x_k,t) and Σ s_k. */
  vel: Float64Array;
  velWeight: Float64Array;
  /** Per joint and frame (joint-major, as above): how far the joint has moved in this pass so far. */
  moved: Float64Array;
  /** The segment's unit direction and an orthonormal tangent basis (e1, e2) at it, per frame. */
  dir: Float64Array;
  basis: Float64Array;
  /** The subtree's acceleration-weighted mean second difference (frames 1..T−2). */
  mean: Float64Array;
  /** The subtree's planted-foot-weighted mean first difference (steps 0..T−2), plus how far it has moved since. */
  meanVel: Float64Array;
  /** The normal equations' lower band (half-bandwidth 5) and right side, then the step. */
  bands: Float64Array;
  rhs: Float64Array;
  /** The subtree's model gradient where it is now, G + H·moved, per frame. */
  gradNow: Float64Array;
  /** The candidate displacement of the segment's subtree, per frame. */
  shift: Float64Array;
  /** The segment's weighted second-difference operator DᵀWD as three bands (lag 0, 1, 2), per frame. */
  dd: Float64Array;
  /** Whether the subtree sums are of the motion as it is; each frame's reprojection with them. */
  fresh: boolean;
  frame: Float64Array;
}

/** Half-bandwidth of a segment's normal equations over time: 2 unknowns per frame, coupled to 2 frames either side. */
const SEGMENT_BAND = 5;

/** Levenberg–Marquardt damping of a segment's solve over time, relative to the normal equations' diagonal. */
const SEGMENT_DAMPING = 1e-3;

function segmentScratch(T: number, n: number): SegmentScratch {
  const f = (k: number) => new Float64Array(k * T);
  return {
    x0: f(3 * n),
    hess: f(6 * n),
    grad: f(3 * n),
    accel: f(3 * n),
    rowWeight: f(n),
    vel: f(3 * n),
    velWeight: f(n),
    moved: f(3 * n),
    dir: f(3),
    basis: f(6),
    mean: f(3),
    meanVel: f(3),
    bands: f(2 * (SEGMENT_BAND + 1)),
    rhs: f(2),
    gradNow: f(3),
    shift: f(3),
    dd: f(3),
    fresh: false,
    frame: f(1),
  };
}

/**
 * Every subtree's reprojection model and Σ a_k x_k at the motion's current pose, per frame (for
 * {@link segmentSweep}): each joint's own terms, then summed from the leaves up. Also writes each
 * frame's exact reprojection into `perFrame` (the same projections) and returns their sum.
 */
function subtreeModel(motion: Motion, tree: FrameTree, accelWeight: Float64Array, s: SegmentScratch, perFrame: Float64Array): number {
  const { T, n, x, drawn, weight, target, camera } = motion;
  const { hess, grad, accel, rowWeight, vel, velWeight } = s;
  const { kappa2, still } = motion;
  const stride = 3 * n;
  const P = PROJECTION;
  let total = 0;
  for (let t = 0; t < T; t++) {
    let rep = 0;
    for (let j = 0; j < n; j++) {
      const i = t * n + j;
      // x is frame-major (i), the sums joint-major (m: see SegmentScratch).
      const m = j * T + t;
      const h = 6 * m, g = 3 * m, xi = 3 * i;
      if (t >= 1 && t + 1 < T) {
        const q0 = x[xi - stride] - 2 * x[xi] + x[xi + stride];
        const q1 = x[xi - stride + 1] - 2 * x[xi + 1] + x[xi + stride + 1];
        const q2 = x[xi - stride + 2] - 2 * x[xi + 2] + x[xi + stride + 2];
        const a = accelWeight[j];
        const w = a * accelSlope(a * (q0 * q0 + q1 * q1 + q2 * q2), kappa2);
        rowWeight[m] = w;
        accel[g] = w * q0;
        accel[g + 1] = w * q1;
        accel[g + 2] = w * q2;
      } else {
        rowWeight[m] = 0;
        accel[g] = accel[g + 1] = accel[g + 2] = 0;
      }
      const sv = t + 1 < T ? still[i] : 0;
      velWeight[m] = sv;
      vel[g] = sv === 0 ? 0 : sv * (x[xi + stride] - x[xi]);
      vel[g + 1] = sv === 0 ? 0 : sv * (x[xi + stride + 1] - x[xi + 1]);
      vel[g + 2] = sv === 0 ? 0 : sv * (x[xi + stride + 2] - x[xi + 2]);
      const front = drawn[i] && project(camera, x, xi, P);
      if (!front) {
        for (let e = 0; e < 6; e++) hess[h + e] = 0;
        for (let e = 0; e < 3; e++) grad[g + e] = 0;
        if (drawn[i]) rep += weight[i] * camera.diag2;
        continue;
      }
      const w = weight[i];
      const ru = P[0] - target[2 * i];
      const rv = P[1] - target[2 * i + 1];
      rep += w * (ru * ru + rv * rv);
      hess[h] = w * (P[2] * P[2] + P[5] * P[5]);
      hess[h + 1] = w * (P[2] * P[3] + P[5] * P[6]);
      hess[h + 2] = w * (P[2] * P[4] + P[5] * P[7]);
      hess[h + 3] = w * (P[3] * P[3] + P[6] * P[6]);
      hess[h + 4] = w * (P[3] * P[4] + P[6] * P[7]);
      hess[h + 5] = w * (P[4] * P[4] + P[7] * P[7]);
      grad[g] = w * (P[2] * ru + P[5] * rv);
      grad[g + 1] = w * (P[3] * ru + P[6] * rv);
      grad[g + 2] = w * (P[4] * ru + P[7] * rv);
    }
    perFrame[t] = rep;
    total += rep;
  }
  // Summed from the leaves up, a joint's whole run of frames at a time (each frame's sums are
  // independent of the others', so this adds the same terms in the same order as frame by frame).
  for (let k = n - 1; k >= 0; k--) {
    const j = tree.order[k];
    const p = tree.parent[j];
    if (p < 0) continue;
    const mj = j * T, mp = p * T;
    for (let e = 0; e < 6 * T; e++) hess[6 * mp + e] += hess[6 * mj + e];
    for (let e = 0; e < 3 * T; e++) {
      grad[3 * mp + e] += grad[3 * mj + e];
      accel[3 * mp + e] += accel[3 * mj + e];
      vel[3 * mp + e] += vel[3 * mj + e];
    }
    for (let t = 0; t < T; t++) {
      rowWeight[mp + t] += rowWeight[mj + t];
      velWeight[mp + t] += velWeight[mj + t];
    }
  }
  s.fresh = true;
  return total;
}

/** Each frame's reprojection into `s.frame`, and their sum, without the subtree model (which is then stale). */
function reprojectionOnly(motion: Motion, s: SegmentScratch): number {
  s.fresh = false;
  return reprojectAll(motion, s.frame);
}

/** Each frame's weighted reprojection at the motion's current pose into `out`; returns their sum. */
function reprojectAll(motion: Motion, out: Float64Array): number {
  let total = 0;
  for (let t = 0; t < motion.T; t++) {
    out[t] = frameReprojection(motion, t, motion.x, 3 * t * motion.n);
    total += out[t];
  }
  return total;
}

/**
 * One pass over the segments, parents first: each segment's direction in every frame solved at
 * once, its subtree carried along (translated: the directions below it are kept), so every length
 * stays exact by construction. With the rest fixed, the segment's share of the cost is its
 * subtree's reprojection plus the subtree's accelerations Σ_k a_k |Δ²x_k + Δ²d|² for the common
 * displacement d = L(u' − u); Gauss–Newton in the tangent plane of each frame's direction makes
 * it a block-pentadiagonal least-squares problem over time (2 unknowns per frame, coupled two
 * frames either side), solved exactly by banded Cholesky in O(T). Where the frame-by-frame
 * Gauss–Seidel needs many passes to move a slow error over a long stretch of frames, this moves
 * it in one.
 *
 * Cheap: every subtree's reprojection model and Σ a_k x_k are summed once per pass, bottom up,
 * and a subtree moved by its ancestors' steps since is accounted for by the translation alone
 * (exact for the accelerations; for the reprojection, the model moved along its own gradient).
 * A segment's step is kept where that model says the cost falls, and the whole pass is kept only
 * if the exact cost falls: otherwise the motion is put back and the pass gains nothing.
 * Returns the total cost's decrease; `reprojection` (per frame) is kept up to date. `another`: whether
 * a further pass may follow, which needs the model at the result (the last pass skips it).
 */
function segmentSweep(motion: Motion, tree: FrameTree, accelWeight: Float64Array, s: SegmentScratch, reprojection: Float64Array, total: number, another: boolean): number {
  const { T, n, x } = motion;
  const { x0, moved } = s;
  x0.set(x);
  moved.fill(0);
  if (!s.fresh) subtreeModel(motion, tree, accelWeight, s, s.frame);
  for (let k = 0; k < n; k++) {
    const j = tree.order[k];
    const p = tree.parent[j];
    const L = tree.length[j];
    if (p < 0) continue;
    // The subtree moves with its parent so far: same displacement, same direction.
    for (let t = 0; t < T; t++) {
      const o = 3 * (j * T + t), q = 3 * (p * T + t);
      moved[o] = moved[q];
      moved[o + 1] = moved[q + 1];
      moved[o + 2] = moved[q + 2];
    }
    if (!(L > 0)) continue;
    segmentStep(motion, s, j, p, L);
  }
  for (let j = 0; j < n; j++) {
    for (let t = 0; t < T; t++) {
      const i = 3 * (t * n + j), m = 3 * (j * T + t);
      x[i] = x0[i] + moved[m];
      x[i + 1] = x0[i + 1] + moved[m + 1];
      x[i + 2] = x0[i + 2] + moved[m + 2];
    }
  }
  // Kept only if the exact cost fell; its projections are the next pass's model, if `another`
  // pass may follow (else the reprojection alone: the same per-frame sums).
  const end = smoothnessTerm(motion, accelWeight) + (another ? subtreeModel(motion, tree, accelWeight, s, s.frame) : reprojectionOnly(motion, s));
  const gain = total - end;
  if (!(gain > 0)) {
    x.set(x0);
    s.fresh = false;
    return 0;
  }
  reprojection.set(s.frame);
  return gain;
}

/**
 * One segment's step in {@link segmentSweep}: segment parent p → joint j (length L > 0) solved
 * over every frame at once, its subtree's displacement added to `s.moved` where the model says
 * the cost falls. A function of its own, so that the optimiser compiles it (and the pass around
 * it) as smaller units, without bailing out at branches a first long run had not reached yet.
 */
function segmentStep(motion: Motion, s: SegmentScratch, j: number, p: number, L: number): void {
  const { T, n, camera } = motion;
  const { x0, hess, grad, accel, rowWeight, vel, velWeight, moved, dir, basis, mean, meanVel, bands, rhs, gradNow, shift, dd } = s;
  const row = SEGMENT_BAND + 1;
  // The weighted DᵀWD of the subtree's second differences (row c of D is (1, −2, 1) at frames c−1, c, c+1).
  dd.fill(0);
  let scale = 0;
  for (let c = 1; c + 1 < T; c++) {
    const w = rowWeight[j * T + c];
    scale += w;
    dd[3 * (c - 1)] += w;
    dd[3 * c] += 4 * w;
    dd[3 * (c + 1)] += w;
    dd[3 * (c - 1) + 1] -= 2 * w;
    dd[3 * c + 1] -= 2 * w;
    dd[3 * (c - 1) + 2] += w;
  }
  // The planted-foot term's first differences (row c of D is (−1, 1) at frames c, c+1).
  for (let c = 0; c + 1 < T; c++) {
    const w = velWeight[j * T + c];
    if (w === 0) continue;
    scale += w;
    dd[3 * c] += w;
    dd[3 * (c + 1)] += w;
    dd[3 * c + 1] -= w;
  }
  scale /= T;
  for (let t = 0; t < T; t++) {
    const oj = 3 * (t * n + j);
    const op = 3 * (t * n + p);
    let ux = x0[oj] - x0[op], uy = x0[oj + 1] - x0[op + 1], uz = x0[oj + 2] - x0[op + 2];
    const len = Math.sqrt(ux * ux + uy * uy + uz * uz);
    ux /= len;
    uy /= len;
    uz /= len;
    dir[3 * t] = ux;
    dir[3 * t + 1] = uy;
    dir[3 * t + 2] = uz;
    // e1 from the axis least along u, e2 = u × e1.
    const ax = Math.abs(ux) < 0.6 ? 1 : 0;
    const ay = 1 - ax;
    const dot = ax * ux + ay * uy;
    let e0 = ax - dot * ux, e1 = ay - dot * uy, e2 = -dot * uz;
    const el = Math.sqrt(e0 * e0 + e1 * e1 + e2 * e2);
    e0 /= el;
    e1 /= el;
    e2 /= el;
    const b = 6 * t;
    basis[b] = e0;
    basis[b + 1] = e1;
    basis[b + 2] = e2;
    basis[b + 3] = uy * e2 - uz * e1;
    basis[b + 4] = uz * e0 - ux * e2;
    basis[b + 5] = ux * e1 - uy * e0;
  }
  // mean_c = Σ ω_k Δ²x_k / Σ ω_k at the pass's start, plus the second difference of how far
  // the subtree has moved since (the same for all of it).
  mean.fill(0);
  for (let c = 1; c + 1 < T; c++) {
    const o = 3 * (j * T + c);
    const w = rowWeight[j * T + c];
    for (let e = 0; e < 3; e++) {
      mean[3 * c + e] = (w > 0 ? accel[o + e] / w : 0) + (moved[o - 3 + e] - 2 * moved[o + e] + moved[o + 3 + e]);
    }
  }
  meanVel.fill(0);
  for (let c = 0; c + 1 < T; c++) {
    const o = 3 * (j * T + c);
    const w = velWeight[j * T + c];
    if (w === 0) continue;
    for (let e = 0; e < 3; e++) meanVel[3 * c + e] = vel[o + e] / w + (moved[o + 3 + e] - moved[o + e]);
  }
  // The normal equations in the tangent coordinates δ_t (Δx_t = L B_t δ_t):
  // L² [Bᵀ H B on the diagonal blocks + (DᵀWD)_{tt'} B_tᵀ B_t'] δ = −L Bᵀ (G + DᵀW mean),
  // G the subtree's gradient where it is now (the model's, moved by H·moved).
  const L2 = L * L;
  for (let t = 0; t < T; t++) {
    const h = 6 * (j * T + t);
    const o = 3 * (j * T + t);
    const H0 = hess[h], H1 = hess[h + 1], H2 = hess[h + 2], H3 = hess[h + 3], H4 = hess[h + 4], H5 = hess[h + 5];
    const m0 = moved[o], m1 = moved[o + 1], m2 = moved[o + 2];
    const g0 = grad[o] + H0 * m0 + H1 * m1 + H2 * m2;
    const g1 = grad[o + 1] + H1 * m0 + H3 * m1 + H4 * m2;
    const g2 = grad[o + 2] + H2 * m0 + H4 * m1 + H5 * m2;
    // Kept for the model's change below: nothing moves the subtree before then.
    gradNow[3 * t] = g0;
    gradNow[3 * t + 1] = g1;
    gradNow[3 * t + 2] = g2;
    let r0 = g0, r1 = g1, r2 = g2;
    for (let c = t - 1; c <= t + 1; c++) {
      if (c < 1 || c + 1 >= T) continue;
      const coef = (c === t ? -2 : 1) * rowWeight[j * T + c];
      r0 += coef * mean[3 * c];
      r1 += coef * mean[3 * c + 1];
      r2 += coef * mean[3 * c + 2];
    }
    for (let c = t - 1; c <= t; c++) {
      if (c < 0 || c + 1 >= T) continue;
      const w = velWeight[j * T + c];
      if (w === 0) continue;
      const coef = c === t ? -w : w;
      r0 += coef * meanVel[3 * c];
      r1 += coef * meanVel[3 * c + 1];
      r2 += coef * meanVel[3 * c + 2];
    }
    const b = 6 * t;
    const p0 = basis[b], p1 = basis[b + 1], p2 = basis[b + 2];
    const q0 = basis[b + 3], q1 = basis[b + 4], q2 = basis[b + 5];
    rhs[2 * t] = -L * (p0 * r0 + p1 * r1 + p2 * r2);
    rhs[2 * t + 1] = -L * (q0 * r0 + q1 * r1 + q2 * r2);
    // Diagonal block Bᵀ H B + (DᵀWD)_tt I; off-diagonal blocks (DᵀWD)_{t,t−lag} B_tᵀ B_{t−lag}.
    const hp0 = H0 * p0 + H1 * p1 + H2 * p2, hp1 = H1 * p0 + H3 * p1 + H4 * p2, hp2 = H2 * p0 + H4 * p1 + H5 * p2;
    const hq0 = H0 * q0 + H1 * q1 + H2 * q2, hq1 = H1 * q0 + H3 * q1 + H4 * q2, hq2 = H2 * q0 + H4 * q1 + H5 * q2;
    const wd = dd[3 * t];
    const i0 = 2 * t * row, i1 = i0 + row;
    bands[i0] = L2 * (p0 * hp0 + p1 * hp1 + p2 * hp2 + wd);
    bands[i1] = L2 * (q0 * hq0 + q1 * hq1 + q2 * hq2 + wd);
    bands[i1 + 1] = L2 * (q0 * hp0 + q1 * hp1 + q2 * hp2);
    bands[i0 + 5] = 0;
    for (let lag = 1; lag <= 2; lag++) {
      const t2 = t - lag;
      if (t2 < 0) {
        for (let kk = 2 * lag - 1; kk <= 2 * lag; kk++) bands[i0 + kk] = 0;
        for (let kk = 2 * lag; kk <= 2 * lag + 1; kk++) bands[i1 + kk] = 0;
        continue;
      }
      const c = L2 * dd[3 * t2 + lag];
      const b2 = 6 * t2;
      const P0 = basis[b2], P1 = basis[b2 + 1], P2 = basis[b2 + 2];
      const Q0 = basis[b2 + 3], Q1 = basis[b2 + 4], Q2 = basis[b2 + 5];
      // Row 2t reaches frame t2's second unknown at kk = 2·lag − 1 and its first at 2·lag; row 2t+1 one further.
      bands[i0 + 2 * lag - 1] = c * (p0 * Q0 + p1 * Q1 + p2 * Q2);
      bands[i0 + 2 * lag] = c * (p0 * P0 + p1 * P1 + p2 * P2);
      bands[i1 + 2 * lag] = c * (q0 * Q0 + q1 * Q1 + q2 * Q2);
      bands[i1 + 2 * lag + 1] = c * (q0 * P0 + q1 * P1 + q2 * P2);
    }
  }
  for (let i = 0; i < 2 * T; i++) bands[i * row] += SEGMENT_DAMPING * bands[i * row] + 1e-12 * L2 * scale;
  if (!bandedCholesky(bands, SEGMENT_BAND, rhs)) return;
  // The step as a displacement, and the model's change of the cost for it.
  let change = 0;
  for (let t = 0; t < T; t++) {
    const b = 6 * t;
    const d0 = rhs[2 * t], d1 = rhs[2 * t + 1];
    let v0 = dir[3 * t] + d0 * basis[b] + d1 * basis[b + 3];
    let v1 = dir[3 * t + 1] + d0 * basis[b + 1] + d1 * basis[b + 4];
    let v2 = dir[3 * t + 2] + d0 * basis[b + 2] + d1 * basis[b + 5];
    const len = Math.sqrt(v0 * v0 + v1 * v1 + v2 * v2);
    v0 /= len;
    v1 /= len;
    v2 /= len;
    // Never through the picture plane: the toward/away choice is not this refinement's to
    // make (a mirror image can fit the drawing as well). Judged from the parent where it is
    // now: its own step is final, as the subtree only moved with it.
    const side = motion.side[t * n + j];
    if (side !== 0) {
      const q = 3 * (t * n + p), mq = 3 * (p * T + t);
      PARENT[0] = x0[q] + moved[mq];
      PARENT[1] = x0[q + 1] + moved[mq + 1];
      PARENT[2] = x0[q + 2] + moved[mq + 2];
      viewAt(camera, PARENT, 0, VIEW);
      const from = VIEW[3];
      const lift = motion.atChild[j] ? L / from : 0;
      UNIT[0] = v0;
      UNIT[1] = v1;
      UNIT[2] = v2;
      const now = dir[3 * t] * VIEW[0] + dir[3 * t + 1] * VIEW[1] + dir[3 * t + 2] * VIEW[2] + lift;
      if (keepSide(side, now, UNIT, VIEW, lift)) {
        v0 = UNIT[0];
        v1 = UNIT[1];
        v2 = UNIT[2];
      }
    }
    const s0 = L * (v0 - dir[3 * t]), s1 = L * (v1 - dir[3 * t + 1]), s2 = L * (v2 - dir[3 * t + 2]);
    shift[3 * t] = s0;
    shift[3 * t + 1] = s1;
    shift[3 * t + 2] = s2;
    const h = 6 * (j * T + t);
    const H0 = hess[h], H1 = hess[h + 1], H2 = hess[h + 2], H3 = hess[h + 3], H4 = hess[h + 4], H5 = hess[h + 5];
    // At the subtree's current place m, the model's change for a further step s is 2 (G + H m)·s + sᵀ H s.
    const g0 = gradNow[3 * t], g1 = gradNow[3 * t + 1], g2 = gradNow[3 * t + 2];
    change += 2 * (g0 * s0 + g1 * s1 + g2 * s2) + s0 * (H0 * s0 + H1 * s1 + H2 * s2) + s1 * (H1 * s0 + H3 * s1 + H4 * s2) + s2 * (H2 * s0 + H4 * s1 + H5 * s2);
  }
  // The subtree's (majorising) acceleration change from the common displacement: Σ_c W_c (2 e_c·mean_c + |e_c|²).
  for (let c = 1; c + 1 < T; c++) {
    const e0 = shift[3 * c - 3] - 2 * shift[3 * c] + shift[3 * c + 3];
    const e1 = shift[3 * c - 2] - 2 * shift[3 * c + 1] + shift[3 * c + 4];
    const e2 = shift[3 * c - 1] - 2 * shift[3 * c + 2] + shift[3 * c + 5];
    change += rowWeight[j * T + c] * (2 * (e0 * mean[3 * c] + e1 * mean[3 * c + 1] + e2 * mean[3 * c + 2]) + e0 * e0 + e1 * e1 + e2 * e2);
  }
  // And the planted-foot term's (exact: it is quadratic): Σ_c s_c (2 e_c·meanVel_c + |e_c|²).
  for (let c = 0; c + 1 < T; c++) {
    const w = velWeight[j * T + c];
    if (w === 0) continue;
    const e0 = shift[3 * c + 3] - shift[3 * c], e1 = shift[3 * c + 4] - shift[3 * c + 1], e2 = shift[3 * c + 5] - shift[3 * c + 2];
    change += w * (2 * (e0 * meanVel[3 * c] + e1 * meanVel[3 * c + 1] + e2 * meanVel[3 * c + 2]) + e0 * e0 + e1 * e1 + e2 * e2);
  }
  if (!(change < 0)) return;
  for (let t = 0; t < T; t++) {
    const o = 3 * (j * T + t);
    moved[o] += shift[3 * t];
    moved[o + 1] += shift[3 * t + 1];
    moved[o + 2] += shift[3 * t + 2];
  }
}

/**
 * Puts a tree segment's new unit direction `u` (parent a to child b = a + L·u, rewritten in place)
 * back on its `side` of the picture plane (+1: b farther, −1: nearer) if it left it; true if it
 * did. Judged at b (the segment's own b end): (b − a)·(b − e) = L·D·(u·w + L/D) (e the eye, w the
 * unit view direction at a, D its distance), so `lift` = L/D; judged at a: (a − b)·(a − e) =
 * −L·D·u·w, `lift` 0 (and 0 orthographic). Either way the side is the sign of u·w + lift, linear
 * in u. A direction that crossed keeps its part across w and takes the
 * depth half way from `now` (the current u·w + lift) to the boundary — or the boundary itself if
 * `now` is not on the side.
 */
function keepSide(side: number, now: number, u: Float64Array, w: Float64Array, lift: number): boolean {
  const depth = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  if (side * (depth + lift) >= 0) return false;
  const c = Math.max(-1, Math.min(1, (side * now > 0 ? 0.5 * now : 0) - lift));
  let t0 = u[0] - depth * w[0], t1 = u[1] - depth * w[1], t2 = u[2] - depth * w[2];
  const across = Math.sqrt(t0 * t0 + t1 * t1 + t2 * t2);
  // Along the view ray there is no across part to keep: leave the step as it is, the cost decides.
  if (!(across > 1e-12)) return false;
  const k = Math.sqrt(1 - c * c) / across;
  t0 *= k;
  t1 *= k;
  t2 *= k;
  u[0] = c * w[0] + t0;
  u[1] = c * w[1] + t1;
  u[2] = c * w[2] + t2;
  return true;
}

/**
 * Frame t's limbs the animator fixed put back on their side where the passes left them across
 * the picture plane (each step keeps the side of the limb it moves, but a later step that moves a
 * parent turns the view of its children): each such limb turned onto the plane, what hangs off it
 * moved with it. The animator's flips are hard constraints; the drawing gives way. True if any moved.
 */
function restoreFixedSides(motion: Motion, tree: FrameTree, frame: FrameInput, t: number): boolean {
  const { n, x, side, atChild, camera } = motion;
  const shift = new Float64Array(3 * n);
  let any = false;
  for (const j of tree.order) {
    const p = tree.parent[j];
    if (p < 0) continue;
    const o = 3 * (t * n + j), q = 3 * (t * n + p);
    for (let k = 0; k < 3; k++) {
      x[o + k] += shift[3 * p + k];
      shift[3 * j + k] = shift[3 * p + k];
    }
    const L = tree.length[j];
    if (!frame.flips?.[tree.parentSegment[j]] || side[t * n + j] === 0 || !(L > 0)) continue;
    viewAt(camera, x, q, VIEW);
    const lift = atChild[j] ? L / VIEW[3] : 0;
    for (let k = 0; k < 3; k++) UNIT[k] = (x[o + k] - x[q + k]) / L;
    const now = UNIT[0] * VIEW[0] + UNIT[1] * VIEW[1] + UNIT[2] * VIEW[2] + lift;
    if (!keepSide(side[t * n + j], now, UNIT, VIEW, lift)) continue;
    for (let k = 0; k < 3; k++) {
      const placed = x[q + k] + L * UNIT[k];
      shift[3 * j + k] += placed - x[o + k];
      x[o + k] = placed;
    }
    any = true;
  }
  return any;
}

/** Scratch: a view direction and its point's distance (see {@link viewAt}), a unit direction, a parent's position. */
const VIEW = new Float64Array(4);
const UNIT = new Float64Array(3);
const PARENT = new Float64Array(3);

/**
 * The unit viewing direction at the point `pts[o..o+2]` (the camera's forward axis if
 * orthographic) into `out[0..2]`, and the point's distance from the eye into `out[3]` (Infinity
 * if orthographic) — written, not returned, as a returned number would be boxed where the call
 * is not inlined.
 */
function viewAt(cam: Projector, pts: Float64Array, o: number, out: Float64Array): void {
  if (cam.orthographic) {
    out.set(cam.f);
    out[3] = Infinity;
    return;
  }
  const dx = pts[o] - cam.e[0], dy = pts[o + 1] - cam.e[1], dz = pts[o + 2] - cam.e[2];
  const len = Math.sqrt(dx * dx + dy * dy + dz * dz) || 1;
  out[0] = dx / len;
  out[1] = dy / len;
  out[2] = dz / len;
  out[3] = len;
}

/**
 * Projects the point at `pts[o..o+2]`: writes its pixel to `out[0..1]` and its 2x3 Jacobian
 * (row-major) to `out[2..7]`; false behind the eye.
 */
function project(cam: Projector, pts: Float64Array, o: number, out: Float64Array): boolean {
  const { r, u, f, e, s } = cam;
  const dx = pts[o] - e[0];
  const dy = pts[o + 1] - e[1];
  const dz = pts[o + 2] - e[2];
  const X = dx * r[0] + dy * r[1] + dz * r[2];
  const Y = dx * u[0] + dy * u[1] + dz * u[2];
  if (cam.orthographic) {
    for (let i = 0; i < 3; i++) {
      out[2 + i] = s * r[i];
      out[5 + i] = -s * u[i];
    }
    out[0] = cam.cx + s * X;
    out[1] = cam.cy - s * Y;
    return true;
  }
  const Z = dx * f[0] + dy * f[1] + dz * f[2];
  if (!(Z > 0)) return false;
  const iz = 1 / Z;
  for (let i = 0; i < 3; i++) {
    out[2 + i] = s * (r[i] - X * iz * f[i]) * iz;
    out[5 + i] = -s * (u[i] - Y * iz * f[i]) * iz;
  }
  out[0] = cam.cx + s * X * iz;
  out[1] = cam.cy - s * Y * iz;
  return true;
}

/** Scratch for {@link project}'s answer: a pixel and its Jacobian. */
const PROJECTION = new Float64Array(8);

/** Scratch for {@link solveSymmetric3}'s answer: the tree step solves one 3x3 system per joint. */
const STEP = new Float64Array(3);

/**
 * Scratch for {@link solveSymmetric3}'s system: a typed array rather than nine number arguments,
 * which a call that is not inlined would box, one heap number each, for every joint and frame.
 */
const SYSTEM = new Float64Array(9);

/**
 * Solves a symmetric 3x3 system by Cramer's rule into `out`; false if singular. `m` holds the
 * matrix's upper triangle row by row (a b c / d e / f) and then the right side g0 g1 g2.
 */
function solveSymmetric3(m: Float64Array, out: Float64Array): boolean {
  const a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], g0 = m[6], g1 = m[7], g2 = m[8];
  const A = d * f - e * e;
  const B = c * e - b * f;
  const C = b * e - c * d;
  const det = a * A + b * B + c * C;
  if (!(Math.abs(det) > 0) || !Number.isFinite(det)) return false;
  const D = a * f - c * c;
  const E = b * c - a * e;
  const F = a * d - b * b;
  out[0] = (A * g0 + B * g1 + C * g2) / det;
  out[1] = (B * g0 + D * g1 + E * g2) / det;
  out[2] = (C * g0 + E * g1 + F * g2) / det;
  return true;
}

/**
 * Each joint's drawing noise, pixels: the third-difference noise of its drawn track (x and y
 * pooled); and, deciding whether the drawing is exact, the median over the joints not pinned of
 * the noise of their drawn limbs' lengths relative to those lengths.
 */
function jointNoise(problem: SolveProblem, tree: SpanningTree, drawing: Drawing, T: number): { sigma: number[]; relative: number } {
  const { skeleton } = problem;
  const n = skeleton.joints.length;
  const { target, drawn: isDrawn, pinned: isPinned } = drawing;
  const raw: (number | null)[] = [];
  const relative: number[] = [];
  const lengths = new Float64Array(T);
  const drawn = new Uint8Array(T);
  for (let j = 0; j < n; j++) {
    const p = tree.parent[j];
    const track = trackNoise(drawing, T, n, j);
    raw.push(track);
    let pinned = 0;
    lengths.fill(0);
    drawn.fill(0);
    for (let t = 0; t < T; t++) {
      const a = t * n + j;
      if (isPinned[a]) pinned++;
      const b = t * n + p;
      if (!isDrawn[a] || p < 0 || !isDrawn[b]) continue;
      lengths[t] = Math.hypot(target[2 * a] - target[2 * b], target[2 * a + 1] - target[2 * b + 1]);
      drawn[t] = 1;
    }
    // Exactness is judged as solveAuto judges it, on the drawn limb's length: smooth under any
    // true motion (only foreshortening changes it), where the joint's track carries the figure's
    // travel and swing. A joint pinned in most frames is placed, not drawn.
    const limb = differenceNoise(lengths, drawn);
    if (limb !== null && 2 * pinned < T) relative.push(limb / Math.max(median(lengths.filter((_, t) => drawn[t])), 1e-12));
  }
  const known = raw.filter((s): s is number => s !== null);
  const typical = known.length ? median(known) : 1;
  // A joint too rarely drawn to measure gets the figure's typical noise; none is taken as exact
  // (a zero would make its reprojection a hard constraint and stall the smoothing).
  const floor = Math.max(1e-3 * typical, 1e-6);
  return { sigma: raw.map((s) => Math.max(s ?? typical, floor)), relative: relative.length ? median(relative) : 0 };
}

/** Third-difference noise of joint j's drawn point, x and y pooled, pixels. */
function trackNoise(drawing: Drawing, T: number, n: number, j: number): number | null {
  const present = new Uint8Array(T);
  const xs = new Float64Array(T);
  const ys = new Float64Array(T);
  for (let t = 0; t < T; t++) {
    const i = t * n + j;
    if (!drawing.drawn[i]) continue;
    present[t] = 1;
    xs[t] = drawing.target[2 * i];
    ys[t] = drawing.target[2 * i + 1];
  }
  const nx = differenceNoise(xs, present);
  const ny = differenceNoise(ys, present);
  return nx === null || ny === null ? null : Math.sqrt((nx * nx + ny * ny) / 2);
}

/** Frames either side over which a drawn point's mean position must hold still for the planted-foot term. */
const STILL_WINDOW = 5;
/** Speed (drawing noise per frame) at which a drawn point's mean has moved a step's worth from still: e^−1 of the weight. */
const STILL_SPEED = 0.25;
/** Height (a share of the drawing's) above its lowest drawn point within which a point may stand on the ground. */
const GROUND_SHARE = 0.1;

/**
 * The planted-foot term's weights (see {@link SequenceRefineOptions.stillWeight}) into `out`, per
 * frame and joint, for the step to the next frame: `stillWeight` times the joint's acceleration
 * weight `accelWeight`, times how near the ground its drawn point is (1 at the drawing's lowest
 * point, 0 from {@link GROUND_SHARE} of its height above) and how still it holds (e^−(v/v₀)², v the
 * speed between its means over {@link STILL_WINDOW} frames before the step and after, v₀
 * {@link STILL_SPEED} of its drawing noise `sigma` a frame). Pixels grow downwards.
 */
function stillWeights(drawing: Drawing, sigma: number[], accelWeight: Float64Array, stillWeight: number, out: Float64Array, T: number, n: number): void {
  if (!(stillWeight > 0)) return;
  const { target, drawn } = drawing;
  const ground = new Float64Array(T).fill(-Infinity);
  const top = new Float64Array(T).fill(Infinity);
  for (let t = 0; t < T; t++) {
    for (let j = 0; j < n; j++) {
      const i = t * n + j;
      if (!drawn[i]) continue;
      ground[t] = Math.max(ground[t], target[2 * i + 1]);
      top[t] = Math.min(top[t], target[2 * i + 1]);
    }
  }
  for (let j = 0; j < n; j++) {
    for (let t = 0; t + 1 < T; t++) {
      const i = t * n + j;
      const height = ground[t] - top[t];
      if (!drawn[i] || !(height > 0)) continue;
      const low = 1 - (ground[t] - target[2 * i + 1]) / (GROUND_SHARE * height);
      if (low <= 0) continue;
      let bx = 0, by = 0, nb = 0, ax = 0, ay = 0, na = 0;
      for (let k = Math.max(0, t - STILL_WINDOW + 1); k <= t; k++) {
        const q = k * n + j;
        if (!drawn[q]) continue;
        bx += target[2 * q];
        by += target[2 * q + 1];
        nb++;
      }
      for (let k = t + 1; k <= Math.min(T - 1, t + STILL_WINDOW); k++) {
        const q = k * n + j;
        if (!drawn[q]) continue;
        ax += target[2 * q];
        ay += target[2 * q + 1];
        na++;
      }
      if (!nb || !na) continue;
      // The two means sit (nb + na) / 2 frames apart.
      const speed = Math.hypot(ax / na - bx / nb, ay / na - by / nb) / ((nb + na) / 2);
      const r = speed / (STILL_SPEED * sigma[j]);
      out[i] = stillWeight * accelWeight[j] * Math.min(1, low) * Math.exp(-r * r);
    }
  }
}

/**
 * Each joint's plausible acceleration per frame², scene units: the angular-acceleration prior
 * times its lever arm — the length of the tree path from its part's root, plus a quarter of the
 * longest segment so the root itself may move.
 */
function jointAcceleration(problem: SolveProblem, tree: SpanningTree, opts: SequenceRefineOptions): number[] {
  const { skeleton } = problem;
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
 * difference c·x_t + R it appears in (c = 1, −2 or 1) contributes weight a·c² towards −R/c, and
 * each planted-foot step into or out of t its weight towards the neighbouring frame.
 * Written into `anchor` (m, 3 per joint) and `weights` (W), which the caller reuses.
 */
function temporalAnchor(motion: Motion, t: number, accelWeight: Float64Array, anchor: Float64Array, weights: Float64Array): void {
  const { T, n, x, kappa2 } = motion;
  // The rows centred at t−1, t and t+1, where they exist: x_{t−2} − 2x_{t−1} + x_t (c = 1, towards
  // 2x_{t−1} − x_{t−2}), x_{t−1} − 2x_t + x_{t+1} (c = −2, weight 4, towards the midpoint) and
  // x_t − 2x_{t+1} + x_{t+2} (c = 1, towards 2x_{t+1} − x_{t+2}); each row weighted by the loss's
  // slope where it is now.
  const before = t >= 2;
  const centre = t >= 1 && t + 1 < T;
  const after = t + 2 < T;
  const row = 3 * n;
  const at = t * row;
  if (!before && !centre && !after) {
    anchor.set(x.subarray(at, at + row));
    weights.fill(0);
    return;
  }
  const slope = (c: number, o: number, a: number) => {
    if (kappa2 === Infinity) return a;
    const k = c * row + o;
    const q0 = x[k - row] - 2 * x[k] + x[k + row];
    const q1 = x[k - row + 1] - 2 * x[k + 1] + x[k + row + 1];
    const q2 = x[k - row + 2] - 2 * x[k + 2] + x[k + row + 2];
    return a * accelSlope(a * (q0 * q0 + q1 * q1 + q2 * q2), kappa2);
  };
  const { still } = motion;
  for (let j = 0; j < n; j++) {
    const o = 3 * j;
    const a = accelWeight[j];
    const wb = before ? slope(t - 1, o, a) : 0;
    const wc = centre ? 4 * slope(t, o, a) : 0;
    const wa = after ? slope(t + 1, o, a) : 0;
    // The planted-foot steps into and out of t pull towards the frame before and after.
    const vb = t >= 1 ? still[(t - 1) * n + j] : 0;
    const va = t + 1 < T ? still[t * n + j] : 0;
    const w = wb + wc + wa + vb + va;
    weights[j] = w;
    for (let e = 0; e < 3; e++) {
      const k = at + o + e;
      let sum = 0;
      if (before) sum += wb * (2 * x[k - row] - x[k - 2 * row]);
      if (centre) sum += wc * 0.5 * (x[k - row] + x[k + row]);
      if (after) sum += wa * (2 * x[k + row] - x[k + 2 * row]);
      if (vb) sum += vb * x[k - row];
      if (va) sum += va * x[k + row];
      anchor[o + e] = w > 0 ? sum / w : x[k];
    }
  }
}

/** Frame t's anchored smoothness at the pose `pts[o..]`; pinned joints do not move and add nothing. */
function frameSmoothness(motion: Motion, t: number, pts: Float64Array, o: number, anchor: Float64Array, weights: Float64Array): number {
  const { n, pinned } = motion;
  let f = 0;
  for (let j = 0; j < n; j++) {
    if (pinned[t * n + j]) continue;
    const d0 = pts[o + 3 * j] - anchor[3 * j];
    const d1 = pts[o + 3 * j + 1] - anchor[3 * j + 1];
    const d2 = pts[o + 3 * j + 2] - anchor[3 * j + 2];
    f += weights[j] * (d0 * d0 + d1 * d1 + d2 * d2);
  }
  return f;
}

/** Frame t's noise-weighted reprojection at the pose `pts[o..]`. */
function frameReprojection(motion: Motion, t: number, pts: Float64Array, o: number): number {
  const { n, drawn, weight, target, camera } = motion;
  let f = 0;
  for (let j = 0; j < n; j++) {
    const i = t * n + j;
    if (!drawn[i]) continue;
    if (!project(camera, pts, o + 3 * j, PROJECTION)) {
      f += weight[i] * camera.diag2;
      continue;
    }
    const du = PROJECTION[0] - target[2 * i];
    const dv = PROJECTION[1] - target[2 * i + 1];
    f += weight[i] * (du * du + dv * dv);
  }
  return f;
}

/** The two parts of the total cost of the whole motion, given each frame's reprojection at it. */
function costTerms(motion: Motion, accelWeight: Float64Array, perFrame: Float64Array): { reprojection: number; smoothness: number } {
  let reprojection = 0;
  for (let t = 0; t < motion.T; t++) reprojection += perFrame[t];
  return { reprojection, smoothness: smoothnessTerm(motion, accelWeight) };
}

/** The smoothness term of the whole motion: every joint's loss of its weighted squared second differences, and the planted-foot term. */
function smoothnessTerm(motion: Motion, accelWeight: Float64Array): number {
  const { T, n, x, kappa2 } = motion;
  let smoothness = 0;
  const row = 3 * n;
  for (let t = 1; t + 1 < T; t++) {
    for (let j = 0; j < n; j++) {
      const k = t * row + 3 * j;
      const a0 = x[k - row] - 2 * x[k] + x[k + row];
      const a1 = x[k - row + 1] - 2 * x[k + 1] + x[k + row + 1];
      const a2 = x[k - row + 2] - 2 * x[k + 2] + x[k + row + 2];
      smoothness += accelLoss(accelWeight[j] * (a0 * a0 + a1 * a1 + a2 * a2), kappa2);
    }
  }
  const { still } = motion;
  for (let t = 0; t + 1 < T; t++) {
    for (let j = 0; j < n; j++) {
      const w = still[t * n + j];
      if (w === 0) continue;
      const k = t * row + 3 * j;
      const v0 = x[k + row] - x[k], v1 = x[k + row + 1] - x[k + 1], v2 = x[k + row + 2] - x[k + 2];
      smoothness += w * (v0 * v0 + v1 * v1 + v2 * v2);
    }
  }
  return smoothness;
}

/** The acceleration term's loss of a normalised squared acceleration u: κ² log(1 + u/κ²), or u. */
const accelLoss = (u: number, kappa2: number) => (kappa2 === Infinity ? u : kappa2 * Math.log1p(u / kappa2));

/**
 * The loss's slope at u, 1 / (1 + u/κ²): the weight of the quadratic that touches it there and
 * lies above it everywhere (the loss is concave in u), so lowering that quadratic lowers the loss —
 * how both kinds of passes handle the Cauchy loss (majorise–minimise).
 */
const accelSlope = (u: number, kappa2: number) => (kappa2 === Infinity ? 1 : 1 / (1 + u / kappa2));

/** Median of a non-empty list. */
function median(xs: ArrayLike<number>): number {
  const s = Float64Array.from(xs);
  const m = s.length >> 1;
  const upper = selectKth(s, m);
  if (s.length % 2) return upper;
  // The lower middle value is the largest of those the selection left before m.
  let lower = s[0];
  for (let i = 1; i < m; i++) if (s[i] > lower) lower = s[i];
  return (lower + upper) / 2;
}
