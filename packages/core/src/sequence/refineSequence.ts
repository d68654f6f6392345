import { projectPoint, type CameraFrame } from '../camera/camera.ts';
import { differenceNoise } from '../math/differenceNoise.ts';
import type { WorldPoint } from '../math/vec3.ts';
import { spanningTree, type SpanningTree } from '../skeleton/spanningTree.ts';
import { flipOf } from '../solve/convertLine.ts';
import { flipTolerance, lengthFloor, residualPx, strainedSegments } from '../solve/frameDiagnostics.ts';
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

  const tree = frameTree(problem, frames);
  // The drawing weighted by each joint's noise: what the frame solves see.
  const weighted = frames.map((frame): FrameInput => ({ ...frame, weights: frame.targets.map((_, j) => (frame.weights?.[j] ?? 1) * pixelWeight[j]) }));
  const solutions = start.slice();
  // The anchor of the frame being solved, rewritten for each (the frame solves copy what they use).
  const buffer = { anchor: accelWeight.map((): WorldPoint => [0, 0, 0]), weights: accelWeight.map(() => 0) };
  // Frames moved by the tree step, whose solutions are made once at the end.
  const moved = new Uint8Array(T);
  let total = initial.reprojection + initial.smoothness;
  let sweeps = 0;
  for (let sweep = 0; sweep < opts.sweeps; sweep++) {
    sweeps++;
    // A frame's share of the cost differs from the total by terms it does not touch, so the total
    // falls by exactly the sum of what the kept frame steps gained.
    let gain = 0;
    for (let k = 0; k < T; k++) {
      const t = sweep % 2 === 0 ? k : T - 1 - k;
      const frame = weighted[t];
      const { anchor, weights } = temporalAnchor(positions, t, accelWeight, buffer);
      const before = frameCost(problem, frame, positions[t], anchor, weights);
      if (tree.solvable(frame)) {
        const pts = treeStep(problem, tree.tree, frame, positions[t], anchor, weights);
        const after = frameCost(problem, frame, pts, anchor, weights);
        if (!(after < before)) continue;
        positions[t] = pts;
        moved[t] = 1;
        gain += before - after;
        continue;
      }
      const next = refineFrame(problem, frame, solutions[t], { anchor: { positions: anchor, weights }, neverWorse: false });
      if (next.strained.length > solutions[t].strained.length) continue;
      const after = frameCost(problem, frame, next.pose.positions, anchor, weights);
      if (!(after < before)) continue;
      positions[t] = next.pose.positions;
      // refineFrame's residual is unweighted already: the weights only shape the solve.
      solutions[t] = next;
      moved[t] = 0;
      gain += before - after;
    }
    total -= gain;
    if (gain <= opts.tolerance * Math.max(total, 1e-300)) break;
  }
  const tol = flipTolerance(problem);
  const floor = lengthFloor(problem);
  const { skeleton, camera } = problem;
  for (let t = 0; t < T; t++) {
    if (!moved[t]) continue;
    const pts = positions[t];
    solutions[t] = {
      pose: { positions: pts, flips: skeleton.segments.map((seg, s) => flipOf(camera, pts[seg.a], pts[seg.b], tol) ?? start[t].pose.flips[s]) },
      residualPx: residualPx(camera, pts, frames[t].targets),
      strained: strainedSegments(skeleton, pts, floor),
      depthKeptAt: start[t].depthKeptAt,
    };
  }
  const end = terms();
  return { frames: solutions, cost: { start: unchanged.cost.start, end: end.reprojection + end.smoothness }, ...end, sweeps, relativeNoise: noise.relative };
}

/**
 * The spanning tree the fast frame step walks (each part rooted at its joint pinned in most
 * frames), and which frames it can solve alone: no cycle, no plane lock, no pin but at a root.
 */
function frameTree(problem: SolveProblem, frames: FrameInput[]): { tree: SpanningTree; solvable(frame: FrameInput): boolean } {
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
  return { tree, solvable: (frame) => treeOnly && !frame.pins?.some((p, j) => p && !roots.has(j)) };
}

/** Inner Gauss–Newton passes of {@link treeStep}. */
const TREE_PASSES = 3;

/**
 * One frame's share of the cost minimised on the tree, fast: each joint's own Gauss–Newton step
 * (its weighted pixel residual and its pull to the anchor touch it alone, a 3x3 system), then
 * put back at its segment's length from its already placed parent along the direction to the
 * stepped point — so every length is exact by construction. Not the exact constrained minimum
 * that {@link refineFrame} finds, but a descent step the caller keeps only if the cost falls.
 */
function treeStep(problem: SolveProblem, tree: SpanningTree, frame: FrameInput, start: WorldPoint[], anchor: WorldPoint[], weights: number[]): WorldPoint[] {
  const { skeleton, camera } = problem;
  const pts = start.map((p): WorldPoint => [p[0], p[1], p[2]]);
  const J = new Float64Array(6);
  for (let pass = 0; pass < TREE_PASSES; pass++) {
    for (const j of tree.order) {
      const p = tree.parent[j];
      const pin = frame.pins?.[j];
      if (p < 0 && pin) {
        pts[j][0] = pin[0];
        pts[j][1] = pin[1];
        pts[j][2] = pin[2];
        continue;
      }
      const x = pts[j];
      const W = weights[j];
      let h00 = W, h01 = 0, h02 = 0, h11 = W, h12 = 0, h22 = W;
      let g0 = W * (x[0] - anchor[j][0]), g1 = W * (x[1] - anchor[j][1]), g2 = W * (x[2] - anchor[j][2]);
      const target = frame.targets[j];
      const q = target ? projectWithJacobian(camera, x, J) : null;
      if (target && q) {
        const w = frame.weights?.[j] ?? 1;
        const eu = q[0] - target[0];
        const ev = q[1] - target[1];
        h00 += w * (J[0] * J[0] + J[3] * J[3]);
        h01 += w * (J[0] * J[1] + J[3] * J[4]);
        h02 += w * (J[0] * J[2] + J[3] * J[5]);
        h11 += w * (J[1] * J[1] + J[4] * J[4]);
        h12 += w * (J[1] * J[2] + J[4] * J[5]);
        h22 += w * (J[2] * J[2] + J[5] * J[5]);
        g0 += w * (J[0] * eu + J[3] * ev);
        g1 += w * (J[1] * eu + J[4] * ev);
        g2 += w * (J[2] * eu + J[5] * ev);
      }
      const step = solveSymmetric3(h00, h01, h02, h11, h12, h22, g0, g1, g2, STEP);
      const mx = step ? x[0] - STEP[0] : x[0];
      const my = step ? x[1] - STEP[1] : x[1];
      const mz = step ? x[2] - STEP[2] : x[2];
      const out = pts[j];
      if (p < 0) {
        out[0] = mx;
        out[1] = my;
        out[2] = mz;
        continue;
      }
      const L = skeleton.segments[tree.parentSegment[j]].length;
      const P = pts[p];
      let dx = mx - P[0], dy = my - P[1], dz = mz - P[2];
      let n = Math.hypot(dx, dy, dz);
      if (!(n > 1e-12 * L)) {
        dx = x[0] - P[0];
        dy = x[1] - P[1];
        dz = x[2] - P[2];
        n = Math.hypot(dx, dy, dz);
      }
      const k = n > 0 ? L / n : 0;
      out[0] = P[0] + k * dx;
      out[1] = P[1] + k * dy;
      out[2] = P[2] + k * dz;
    }
  }
  return pts;
}

/** Pixel position of p, filling `J` with its 2x3 Jacobian (row-major); null behind the eye. */
function projectWithJacobian(frame: CameraFrame, p: WorldPoint, J: Float64Array): [number, number] | null {
  const { right: r, up: u, forward: f, pixelScale: s } = frame;
  const c = frame.camera.position;
  const dx = p[0] - c[0];
  const dy = p[1] - c[1];
  const dz = p[2] - c[2];
  const X = dx * r[0] + dy * r[1] + dz * r[2];
  const Y = dx * u[0] + dy * u[1] + dz * u[2];
  const Z = dx * f[0] + dy * f[1] + dz * f[2];
  const { width, height } = frame.camera;
  if (frame.camera.projection === 'orthographic') {
    for (let i = 0; i < 3; i++) {
      J[i] = s * r[i];
      J[3 + i] = -s * u[i];
    }
    return [width / 2 + s * X, height / 2 - s * Y];
  }
  if (!(Z > 0)) return null;
  const iz = 1 / Z;
  for (let i = 0; i < 3; i++) {
    J[i] = s * (r[i] - X * iz * f[i]) * iz;
    J[3 + i] = -s * (u[i] - Y * iz * f[i]) * iz;
  }
  return [width / 2 + s * X * iz, height / 2 - s * Y * iz];
}

/** Scratch for {@link solveSymmetric3}'s answer: the tree step solves one 3x3 system per joint. */
const STEP = new Float64Array(3);

/** Solves a symmetric 3x3 system by Cramer's rule into `out`; false if singular. */
function solveSymmetric3(a: number, b: number, c: number, d: number, e: number, f: number, g0: number, g1: number, g2: number, out: Float64Array): boolean {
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
    const typicalLength = median(lengths.filter((_, t) => drawn[t]));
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
 * Written into `into` (and returned), which the caller reuses from frame to frame.
 */
function temporalAnchor(
  positions: WorldPoint[][],
  t: number,
  accelWeight: number[],
  into: { anchor: WorldPoint[]; weights: number[] },
): { anchor: WorldPoint[]; weights: number[] } {
  const T = positions.length;
  const n = accelWeight.length;
  const { anchor, weights } = into;
  // The rows centred at t−1, t and t+1, where they exist: x_{t−2} − 2x_{t−1} + x_t (c = 1, towards
  // 2x_{t−1} − x_{t−2}), x_{t−1} − 2x_t + x_{t+1} (c = −2, weight 4, towards the midpoint) and
  // x_t − 2x_{t+1} + x_{t+2} (c = 1, towards 2x_{t+1} − x_{t+2}).
  const before = t >= 2;
  const centre = t >= 1 && t + 1 < T;
  const after = t + 2 < T;
  const w = (before ? 1 : 0) + (centre ? 4 : 0) + (after ? 1 : 0);
  for (let j = 0; j < n; j++) {
    const m = anchor[j];
    if (w === 0) {
      m[0] = positions[t][j][0];
      m[1] = positions[t][j][1];
      m[2] = positions[t][j][2];
      weights[j] = 0;
      continue;
    }
    for (let i = 0; i < 3; i++) {
      let sum = 0;
      if (before) sum += 2 * positions[t - 1][j][i] - positions[t - 2][j][i];
      if (centre) sum += 2 * (positions[t - 1][j][i] + positions[t + 1][j][i]);
      if (after) sum += 2 * positions[t + 1][j][i] - positions[t + 2][j][i];
      m[i] = sum / w;
    }
    weights[j] = w * accelWeight[j];
  }
  return { anchor, weights };
}

/** One frame's share of the cost: weighted reprojection plus its anchored smoothness. */
function frameCost(problem: SolveProblem, frame: FrameInput, pts: WorldPoint[], anchor: WorldPoint[], weights: number[]): number {
  let f = 0;
  const diag2 = problem.camera.camera.width ** 2 + problem.camera.camera.height ** 2;
  for (let j = 0; j < pts.length; j++) {
    const p = pts[j];
    if (!frame.pins?.[j]) f += weights[j] * ((p[0] - anchor[j][0]) ** 2 + (p[1] - anchor[j][1]) ** 2 + (p[2] - anchor[j][2]) ** 2);
    const target = frame.targets[j];
    if (!target) continue;
    const w = frame.weights?.[j] ?? 1;
    const q = projectWithJacobian(problem.camera, p, SCRATCH_J);
    f += q ? w * ((q[0] - target[0]) ** 2 + (q[1] - target[1]) ** 2) : w * diag2;
  }
  return f;
}

/** Scratch Jacobian for projections whose Jacobian is not wanted. */
const SCRATCH_J = new Float64Array(6);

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

function median(xs: ArrayLike<number>): number {
  const s = Float64Array.from(xs).sort();
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}
