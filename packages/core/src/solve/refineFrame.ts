import { pixelsPerUnit, viewDirectionAt, type CameraFrame } from '../camera/camera.ts';
import type { WorldPoint } from '../math/vec3.ts';
import { segmentDepth } from './convertLine.ts';
import { depthUnheld, flipsBroken, lengthFloor, locksBroken, poseFlips, residualPx, sceneScale, strainedSegments, STRAIN_TOLERANCE } from './frameDiagnostics.ts';
import { planElimination, solvePlanned, type EliminationPlan } from '../math/sparseCholesky.ts';
import type { FrameInput, FrameSolution, SolveProblem } from './problem.ts';
import type { SegmentId, Skeleton } from '../skeleton/skeleton.ts';

/** Iteration caps: explicit, so a pathological frame costs a bounded time. */
const MAX_ITERATIONS = 30;
const MAX_PROJECTIONS = 20;
/** Relative decrease of the merit below which the solve stops. */
const CONVERGED = 1e-3;

/**
 * One frame's global solve (beyond the thesis): minimises the weighted squared pixel distance between
 * drawn points and projected joints, subject to every segment length, plane lock and pin, starting
 * from `start` (normally the greedy result). Handles what the greedy pass cannot: cycles, segments
 * with both ends locked, undrawn points, over-long limbs whose neighbours should give way.
 *
 * Method: sequential quadratic programming with a Gauss–Newton model, Levenberg–Marquardt damping
 * and an l1 merit function (objective + ρ·|constraint violation|). Each pixel residual touches
 * one joint, so the Hessian is block-diagonal (3x3 per joint) and the KKT system reduces to the
 * small Schur complement S = J H^-1 J^T over the constraints — sparse, since two rows meet only at
 * a joint they share, and factorised in an order planned once per frame ({@link planElimination}):
 * on a tree, in time linear in its size. A tiny proximal term towards `start` fixes the directions
 * the camera cannot see (depth of an unanchored orthographic figure, undrawn joints). A final
 * Newton projection puts every length back to rounding error.
 *
 * The animator's flips are hard constraints: a limb they fix that the solve takes across the
 * picture plane is held in the plane (its depth a constraint too) and the frame solved again, the
 * drawing giving way.
 *
 * Never returns a larger residual than a `start` that keeps every constraint (lengths, locks, the
 * animator's flips): if it cannot improve, `start` comes back.
 */
export function refineFrame(problem: SolveProblem, frame: FrameInput, start: FrameSolution, options: Partial<RefineOptions> = {}): FrameSolution {
  const opts = { ...REFINE_DEFAULTS, ...options };
  let sys = buildSystem(problem, frame, start.pose.positions, opts);
  let x = descend(sys, sys.x);
  // Each round holds at least one more limb, which stays held: at most one round per limb. Holding
  // a limb can take the limbs it carries across in turn (every limb of a frame of a real dance
  // given "away" needed more than three rounds).
  for (let round = 0; round < problem.skeleton.segments.length; round++) {
    const crossed = flipsBroken(problem, frame, sys.toPositions(x)).filter((s) => !sys.inPlane.includes(s));
    if (!crossed.length) break;
    const held: System = { ...sys, inPlane: [...sys.inPlane, ...crossed], schur: undefined };
    const next = descend(held, x);
    // Flips that the pins, locks and lengths (a cycle, two pinned ends) leave no room for make the
    // held system unsolvable: its least-squares compromise bent every length (ankles pinned, the
    // leg between given the wrong sides: 16 segments strained). The lengths win; the last
    // solution that kept them stands, its flips not kept.
    if (!keepsLengths(problem, held.toPositions(next))) break;
    sys = held;
    x = next;
  }

  const positions = sys.toPositions(x);
  if (!positions.every((p) => p.every(Number.isFinite))) return start;
  const strained = strainedSegments(problem.skeleton, positions, lengthFloor(problem));
  const res = residualPx(problem.camera, positions, frame.targets);
  const startUnstrained = start.strained.length === 0 && !locksBroken(problem, start.pose.positions) && !flipsBroken(problem, frame, start.pose.positions).length;
  if (opts.neverWorse && startUnstrained && (strained.length > 0 || res > start.residualPx)) return start;
  return { pose: { positions, flips: poseFlips(problem, positions, frame.flips, start.pose.flips) }, residualPx: res, strained, depthKeptAt: depthUnheld(problem, frame, start.depthKeptAt) };
}

/** Whether `positions` are finite, with every length and plane lock kept. */
function keepsLengths(problem: SolveProblem, positions: WorldPoint[]): boolean {
  return positions.every((p) => p.every(Number.isFinite)) && !strainedSegments(problem.skeleton, positions, lengthFloor(problem)).length && !locksBroken(problem, positions);
}

/** The SQP descent from `x`, then the projection onto the constraints. */
function descend(sys: System, from: Float64Array): Float64Array {
  let x = from;
  let rows = constraintRows(sys, x);
  let f = objective(sys, x);
  // Levenberg–Marquardt damping on the Gauss–Newton model: large while far from a solution or when
  // the drawing contradicts the lengths, small near convergence.
  let damping = 1e-3 * sys.curvature;
  let rho = 0;
  for (let it = 0; it < MAX_ITERATIONS; it++) {
    const step = sqpStep(sys, x, rows, { system: sys, damping });
    if (!step) break;
    rho = Math.max(rho, 2 * step.maxLambda + 1e-9 * sys.curvature);
    const xt = axpy(x, step.dx, 1);
    const rt = constraintRows(sys, xt);
    const ft = objective(sys, xt);
    const before = f + rho * rows.absSum;
    const after = ft + rho * rt.absSum;
    if (after <= before) {
      x = xt;
      rows = rt;
      f = ft;
      damping = Math.max(damping * 0.3, 1e-12 * sys.curvature);
      // Converged for any drawing purpose: the last step bought less than CONVERGED of the cost.
      // Near a limb lying in the picture plane Gauss–Newton only creeps (the drawing constrains its
      // depth to second order only), so exact convergence would cost many more steps for a
      // hundredth of a pixel; MAX_ITERATIONS bounds an interactive drag's cost per move.
      if (before - after <= CONVERGED * before || step.maxStep < 1e-12 * sys.scale) break;
    } else {
      damping *= 10;
      if (damping > 1e12 * sys.curvature) break;
    }
  }
  return projectOntoConstraints(sys, x);
}

/** Options for {@link refineFrame}. */
export interface RefineOptions {
  /**
   * Weight of the pull towards `start`, relative to the pixel term's curvature. The default only
   * fixes what the camera cannot see; the sequence solver raises it to keep its smoothed depths.
   */
  proximal: number;
  /**
   * Keep `start` unless the solve lowers the residual. Off when `start` is a deliberate
   * compromise (a smoothed sequence) that only needs its constraints restored.
   */
  neverWorse: boolean;
  /**
   * Pull towards other positions than `start`, with its own weight per joint (px² per scene unit²,
   * the same units as the pixel term, so the objective is Σ w |projection − drawn|² +
   * Σ weights[j] |x_j − positions[j]|²); replaces `proximal`. The sequence refinement passes the
   * frame's temporal prediction from its neighbours here.
   */
  anchor: { positions: WorldPoint[]; weights: number[] } | null;
}

/** Defaults for {@link RefineOptions}. */
export const REFINE_DEFAULTS: RefineOptions = { proximal: 1e-6, neverWorse: true, anchor: null };

/** What the constraints need: the skeleton, which joints are free, and the pinned joints' places. */
interface Constraints {
  skeleton: Skeleton;
  /** Free-variable index per joint, -1 for a pinned joint. */
  varOf: Int32Array;
  /** Joint id per free variable. */
  jointOf: Int32Array;
  /** Fixed coordinates of pinned joints (3 per joint, only pinned entries used). */
  fixed: Float64Array;
  /** A length scale for tolerances (scene units). */
  scale: number;
  /** Lengths at or below this are zero: such a segment keeps its ends together instead. */
  floor: number;
  toPositions(x: Float64Array): WorldPoint[];
  /** Segments held in the picture plane (their depth, {@link segmentDepth}, zero), seen by `camera`. */
  inPlane: SegmentId[];
  camera: CameraFrame | null;
  /** The sparse Schur complement's plan, made at the first step that needs one. */
  schur?: SchurPlan;
}

/** The fixed data of one frame's solve: the constraints, the free joints' targets, weights and prox term. */
interface System extends Constraints {
  problem: SolveProblem;
  /** Starting (and proximal anchor) coordinates, 3 per free variable. */
  x: Float64Array;
  x0: Float64Array;
  targets: Float64Array;
  hasTarget: Uint8Array;
  weight: Float64Array;
  /** Proximal weight per free variable (px² per scene unit²), towards `x0`. */
  mu: Float64Array;
  /** Pixel-term curvature (px² per scene unit²): the unit for damping and the proximal weight. */
  curvature: number;
}

/**
 * Puts `positions` back on every segment length and plane lock of `skeleton` (the joints in `pins`
 * fixed there) by the minimum-norm Newton projection that ends {@link refineFrame}: each joint moves
 * as little as the linearised constraints allow, to rounding error from a start near them, within
 * a fixed number of steps (from far off it stops at the cap, as close as it got). For poses that
 * only drifted off the constraints — a spline between exact keys, say — with no camera involved.
 */
export function restoreConstraints(skeleton: Skeleton, positions: WorldPoint[], pins: (WorldPoint | undefined)[] = []): WorldPoint[] {
  // Tolerances are relative to the figure's size; a zero-length segment (and only one) keeps its ends together.
  const scale = Math.max(skeleton.segments.reduce((sum, s) => sum + s.length, 0), Number.MIN_VALUE);
  const sys = constraints(skeleton, pins, scale, 0, null);
  return sys.toPositions(projectOntoConstraints(sys, startVector(sys, positions)));
}

function constraints(skeleton: Skeleton, pins: (WorldPoint | undefined)[], scale: number, floor: number, camera: CameraFrame | null): Constraints {
  const n = skeleton.joints.length;
  const varOf = new Int32Array(n).fill(-1);
  const jointList: number[] = [];
  const fixed = new Float64Array(3 * n);
  for (let j = 0; j < n; j++) {
    const pin = pins[j];
    if (pin) {
      fixed.set(pin, 3 * j);
    } else {
      varOf[j] = jointList.length;
      jointList.push(j);
    }
  }
  return {
    skeleton,
    varOf,
    jointOf: Int32Array.from(jointList),
    fixed,
    scale,
    floor,
    inPlane: [],
    camera,
    toPositions(xs) {
      const out: WorldPoint[] = new Array(n);
      for (let j = 0; j < n; j++) {
        const v = varOf[j];
        out[j] = v < 0 ? [fixed[3 * j], fixed[3 * j + 1], fixed[3 * j + 2]] : [xs[3 * v], xs[3 * v + 1], xs[3 * v + 2]];
      }
      return out;
    },
  };
}

/** The free joints' coordinates in `positions`, 3 per free variable. */
function startVector(sys: Constraints, positions: WorldPoint[]): Float64Array {
  const x = new Float64Array(3 * sys.jointOf.length);
  sys.jointOf.forEach((j, v) => x.set(positions[j], 3 * v));
  return x;
}

function buildSystem(problem: SolveProblem, frame: FrameInput, start: WorldPoint[], options: RefineOptions): System {
  const c = constraints(problem.skeleton, frame.pins ?? [], sceneScale(problem), lengthFloor(problem), problem.camera);
  const jointList = Array.from(c.jointOf);
  const k = jointList.length;
  const x = startVector(c, start);
  const targets = new Float64Array(2 * k);
  const hasTarget = new Uint8Array(k);
  const weight = new Float64Array(k);
  jointList.forEach((j, v) => {
    const t = frame.targets[j];
    if (t) {
      targets[2 * v] = t[0];
      targets[2 * v + 1] = t[1];
      hasTarget[v] = 1;
      weight[v] = frame.weights?.[j] ?? 1;
    }
  });
  const cam = problem.camera;
  const scale = c.scale;
  // Pixels per scene unit at the target distance, squared: the curvature of the pixel term.
  const pxPerUnit = pixelsPerUnit(cam, scale);
  const curvature = pxPerUnit * pxPerUnit;
  const mu = new Float64Array(k);
  const x0 = Float64Array.from(x);
  const anchor = options.anchor;
  jointList.forEach((j, v) => {
    mu[v] = anchor ? anchor.weights[j] : options.proximal * curvature;
    if (anchor) x0.set(anchor.positions[j], 3 * v);
  });
  return { ...c, problem, x, x0, targets, hasTarget, weight, mu, curvature };
}

/**
 * Linearised constraints at x. Each row touches at most two free variables: `va`/`vb` (-1 for none)
 * with gradient blocks `ga`/`gb` (3 each). Lengths are scaled as (|d|^2 - L^2) / 2L so a row's value
 * is close to the length error itself; zero-length segments become three linear rows.
 */
interface Rows {
  count: number;
  va: Int32Array;
  vb: Int32Array;
  ga: Float64Array;
  gb: Float64Array;
  value: Float64Array;
  /** Per row, the length scale its value is measured against (for the relative stopping test). */
  ref: Float64Array;
  absSum: number;
}

function constraintRows(sys: Constraints, x: Float64Array): Rows {
  const { skeleton } = sys;
  const cap = skeleton.segments.length * 3 + skeleton.joints.length + sys.inPlane.length;
  const rows: Rows = {
    count: 0,
    va: new Int32Array(cap),
    vb: new Int32Array(cap),
    ga: new Float64Array(3 * cap),
    gb: new Float64Array(3 * cap),
    value: new Float64Array(cap),
    ref: new Float64Array(cap),
    absSum: 0,
  };
  const pa = [0, 0, 0];
  const pb = [0, 0, 0];
  const coord = (j: number, out: number[]) => {
    const v = sys.varOf[j];
    const src = v < 0 ? sys.fixed : x;
    const o = v < 0 ? 3 * j : 3 * v;
    out[0] = src[o];
    out[1] = src[o + 1];
    out[2] = src[o + 2];
  };
  const push = (va: number, vb: number, g: number[], value: number, ref: number) => {
    if (va < 0 && vb < 0) return;
    const r = rows.count++;
    rows.va[r] = va;
    rows.vb[r] = vb;
    for (let i = 0; i < 3; i++) {
      rows.ga[3 * r + i] = va < 0 ? 0 : g[i];
      rows.gb[3 * r + i] = vb < 0 ? 0 : -g[i];
    }
    rows.value[r] = value;
    rows.ref[r] = ref;
    rows.absSum += Math.abs(value);
  };
  for (const seg of skeleton.segments) {
    coord(seg.a, pa);
    coord(seg.b, pb);
    const va = sys.varOf[seg.a];
    const vb = sys.varOf[seg.b];
    const d = [pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]];
    if (seg.length <= sys.floor) {
      for (let i = 0; i < 3; i++) {
        const e = [0, 0, 0];
        e[i] = 1;
        push(va, vb, e, d[i], sys.scale);
      }
      continue;
    }
    const L = seg.length;
    push(va, vb, [d[0] / L, d[1] / L, d[2] / L], (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - L * L) / (2 * L), L);
  }
  skeleton.joints.forEach((joint, j) => {
    const v = sys.varOf[j];
    if (!joint.lock || v < 0) return;
    const nrm = joint.lock.normal;
    const nl = Math.hypot(nrm[0], nrm[1], nrm[2]);
    if (!(nl > 0)) return;
    const u = [nrm[0] / nl, nrm[1] / nl, nrm[2] / nl];
    coord(j, pa);
    const p = joint.lock.point;
    push(v, -1, u, u[0] * (pa[0] - p[0]) + u[1] * (pa[1] - p[1]) + u[2] * (pa[2] - p[2]), sys.scale);
  });
  // The depth (b − a)·w, w the view direction at b, taken as fixed for the row's gradient: it
  // turns by only L / (b's distance) over the limb, and the Newton projection iterates.
  for (const s of sys.inPlane) {
    const seg = skeleton.segments[s];
    coord(seg.a, pa);
    coord(seg.b, pb);
    const w = viewDirectionAt(sys.camera!, [pb[0], pb[1], pb[2]]);
    push(sys.varOf[seg.a], sys.varOf[seg.b], [-w[0], -w[1], -w[2]], segmentDepth(sys.camera!, [pa[0], pa[1], pa[2]], [pb[0], pb[1], pb[2]]), seg.length);
  }
  return rows;
}

/** Weighted squared pixel error plus the proximal term: what the line search compares. */
function objective(sys: System, x: Float64Array): number {
  const cam = sys.problem.camera;
  const diag2 = cam.camera.width ** 2 + cam.camera.height ** 2;
  let f = 0;
  for (let v = 0; v < sys.jointOf.length; v++) {
    const o = 3 * v;
    const dx = x[o] - sys.x0[o];
    const dy = x[o + 1] - sys.x0[o + 1];
    const dz = x[o + 2] - sys.x0[o + 2];
    f += sys.mu[v] * (dx * dx + dy * dy + dz * dz);
    if (!sys.hasTarget[v]) continue;
    const q = projectXYZ(sys, x[o], x[o + 1], x[o + 2]);
    if (!q) {
      f += sys.weight[v] * diag2;
      continue;
    }
    const eu = q[0] - sys.targets[2 * v];
    const ev = q[1] - sys.targets[2 * v + 1];
    f += sys.weight[v] * (eu * eu + ev * ev);
  }
  return f;
}

const jac = new Float64Array(6);

/** Pixel position of a point; with `wantJacobian`, also fills `jac` (2x3, row-major). Null behind the eye. */
function projectXYZ(sys: System, px: number, py: number, pz: number, wantJacobian = false): [number, number] | null {
  const fr = sys.problem.camera;
  const c = fr.camera;
  const dx = px - c.position[0];
  const dy = py - c.position[1];
  const dz = pz - c.position[2];
  const r = fr.right;
  const u = fr.up;
  const f = fr.forward;
  const X = dx * r[0] + dy * r[1] + dz * r[2];
  const Y = dx * u[0] + dy * u[1] + dz * u[2];
  const s = fr.pixelScale;
  if (c.projection === 'orthographic') {
    if (wantJacobian) {
      for (let i = 0; i < 3; i++) {
        jac[i] = s * r[i];
        jac[3 + i] = -s * u[i];
      }
    }
    return [c.width / 2 + s * X, c.height / 2 - s * Y];
  }
  const Z = dx * f[0] + dy * f[1] + dz * f[2];
  if (!(Z > 1e-9 * sys.scale)) return null;
  if (wantJacobian) {
    const iz = 1 / Z;
    for (let i = 0; i < 3; i++) {
      jac[i] = s * (r[i] - (X * iz) * f[i]) * iz;
      jac[3 + i] = -s * (u[i] - (Y * iz) * f[i]) * iz;
    }
  }
  return [c.width / 2 + (s * X) / Z, c.height / 2 - (s * Y) / Z];
}

interface Step {
  dx: Float64Array;
  maxLambda: number;
  maxStep: number;
}

/**
 * Solves the SQP subproblem min ½ dxᵀH dx + gᵀdx s.t. J dx = -c through the Schur complement
 * S λ = c - J H⁻¹ g, dx = -H⁻¹ (g + Jᵀ λ), with H the Gauss–Newton model plus `damping` · I.
 * Without a `model` it is the minimum-norm Newton step onto the linearised constraints (H = I).
 */
function sqpStep(sys: Constraints, x: Float64Array, rows: Rows, model: { system: System; damping: number } | null): Step | null {
  const k = sys.jointOf.length;
  const hinv = new Float64Array(9 * k);
  const g = new Float64Array(3 * k);
  const obj = model?.system;
  for (let v = 0; v < k; v++) {
    const o = 3 * v;
    const mu = obj ? obj.mu[v] : 0;
    const d0 = model ? mu + model.damping : 1;
    let h00 = d0, h01 = 0, h02 = 0, h11 = d0, h12 = 0, h22 = d0;
    if (obj) {
      g[o] = mu * (x[o] - obj.x0[o]);
      g[o + 1] = mu * (x[o + 1] - obj.x0[o + 1]);
      g[o + 2] = mu * (x[o + 2] - obj.x0[o + 2]);
    }
    if (obj?.hasTarget[v]) {
      const q = projectXYZ(obj, x[o], x[o + 1], x[o + 2], true);
      if (q) {
        const w = obj.weight[v];
        const eu = q[0] - obj.targets[2 * v];
        const ev = q[1] - obj.targets[2 * v + 1];
        const a0 = jac[0], a1 = jac[1], a2 = jac[2], b0 = jac[3], b1 = jac[4], b2 = jac[5];
        h00 += w * (a0 * a0 + b0 * b0);
        h01 += w * (a0 * a1 + b0 * b1);
        h02 += w * (a0 * a2 + b0 * b2);
        h11 += w * (a1 * a1 + b1 * b1);
        h12 += w * (a1 * a2 + b1 * b2);
        h22 += w * (a2 * a2 + b2 * b2);
        g[o] += w * (a0 * eu + b0 * ev);
        g[o + 1] += w * (a1 * eu + b1 * ev);
        g[o + 2] += w * (a2 * eu + b2 * ev);
      }
    }
    invertSymmetric3(h00, h01, h02, h11, h12, h22, hinv, 9 * v);
  }

  const m = rows.count;
  // Per row and side, H⁻¹ times the gradient block.
  const ya = new Float64Array(3 * m);
  const yb = new Float64Array(3 * m);
  const rhs = new Float64Array(m);
  const hg = new Float64Array(3 * k);
  for (let v = 0; v < k; v++) mulSym(hinv, 9 * v, g, 3 * v, hg, 3 * v);
  for (let r = 0; r < m; r++) {
    let acc = rows.value[r];
    const va = rows.va[r];
    const vb = rows.vb[r];
    if (va >= 0) {
      mulSym(hinv, 9 * va, rows.ga, 3 * r, ya, 3 * r);
      acc -= dot3(rows.ga, 3 * r, hg, 3 * va);
    }
    if (vb >= 0) {
      mulSym(hinv, 9 * vb, rows.gb, 3 * r, yb, 3 * r);
      acc -= dot3(rows.gb, 3 * r, hg, 3 * vb);
    }
    rhs[r] = acc;
  }
  // S is sparse: rows meet only at the joints they share.
  sys.schur ??= schurPlan(sys, rows);
  const lambda = solvePlanned(sys.schur.plan, sparseSchur(sys.schur, rows, ya, yb), rhs);
  const dx = new Float64Array(3 * k);
  for (let i = 0; i < 3 * k; i++) dx[i] = -hg[i];
  let maxLambda = 0;
  for (let r = 0; r < m; r++) {
    const l = lambda[r];
    maxLambda = Math.max(maxLambda, Math.abs(l));
    if (l === 0) continue;
    const va = rows.va[r];
    const vb = rows.vb[r];
    for (let i = 0; i < 3; i++) {
      if (va >= 0) dx[3 * va + i] -= l * ya[3 * r + i];
      if (vb >= 0) dx[3 * vb + i] -= l * yb[3 * r + i];
    }
  }
  let maxStep = 0;
  for (let i = 0; i < dx.length; i++) {
    if (!Number.isFinite(dx[i])) return null;
    maxStep = Math.max(maxStep, Math.abs(dx[i]));
  }
  return { dx, maxLambda, maxStep };
}

/** The sparse Schur complement's plan for one frame's constraint rows, whose pattern does not change from step to step. */
interface SchurPlan {
  plan: EliminationPlan;
  /** S's terms, four numbers each: rows r ≤ q, the joint they share, and their entry's slot. */
  terms: Int32Array;
}

function schurPlan(sys: Constraints, rows: Rows): SchurPlan {
  const touching: number[][] = Array.from({ length: sys.jointOf.length }, () => []);
  for (let r = 0; r < rows.count; r++) {
    if (rows.va[r] >= 0) touching[rows.va[r]].push(r);
    if (rows.vb[r] >= 0) touching[rows.vb[r]].push(r);
  }
  const edges: [number, number][] = [];
  for (const at of touching) for (let a = 0; a < at.length; a++) for (let b = a + 1; b < at.length; b++) edges.push([at[a], at[b]]);
  const plan = planElimination(rows.count, edges);
  const terms: number[] = [];
  touching.forEach((at, v) => {
    for (let a = 0; a < at.length; a++) for (let b = a; b < at.length; b++) terms.push(at[a], at[b], v, plan.slotOf(at[a], at[b]));
  });
  return { plan, terms: Int32Array.from(terms) };
}

/** S = J H⁻¹ Jᵀ in `schur`'s slots, summed joint by joint over the pairs of rows that touch it. */
function sparseSchur(schur: SchurPlan, rows: Rows, ya: Float64Array, yb: Float64Array): Float64Array {
  const values = new Float64Array(schur.plan.slots);
  const t = schur.terms;
  for (let i = 0; i < t.length; i += 4) {
    const r = t[i], q = t[i + 1], v = t[i + 2];
    values[t[i + 3]] += dot3(rows.va[q] === v ? rows.ga : rows.gb, 3 * q, rows.va[r] === v ? ya : yb, 3 * r);
  }
  return values;
}

/**
 * Minimum-norm Newton projection onto the constraints, until every row is exact to rounding (or the
 * cap). It starts next to the constraint surface, where Newton converges quadratically.
 */
function projectOntoConstraints(sys: Constraints, x: Float64Array): Float64Array {
  let xs = x;
  for (let it = 0; it < MAX_PROJECTIONS; it++) {
    const rows = constraintRows(sys, xs);
    let worst = 0;
    for (let r = 0; r < rows.count; r++) worst = Math.max(worst, Math.abs(rows.value[r]) / rows.ref[r]);
    if (worst < STRAIN_TOLERANCE * 1e-4) break;
    const step = sqpStep(sys, xs, rows, null);
    if (!step) break;
    xs = axpy(xs, step.dx, 1);
  }
  return xs;
}

function axpy(x: Float64Array, d: Float64Array, a: number): Float64Array {
  const out = new Float64Array(x.length);
  for (let i = 0; i < x.length; i++) out[i] = x[i] + a * d[i];
  return out;
}

function dot3(a: Float64Array, ao: number, b: Float64Array, bo: number): number {
  return a[ao] * b[bo] + a[ao + 1] * b[bo + 1] + a[ao + 2] * b[bo + 2];
}

/** out = M v for a symmetric 3x3 M stored row-major at m[mo]. */
function mulSym(m: Float64Array, mo: number, v: Float64Array, vo: number, out: Float64Array, oo: number): void {
  const x = v[vo], y = v[vo + 1], z = v[vo + 2];
  out[oo] = m[mo] * x + m[mo + 1] * y + m[mo + 2] * z;
  out[oo + 1] = m[mo + 3] * x + m[mo + 4] * y + m[mo + 5] * z;
  out[oo + 2] = m[mo + 6] * x + m[mo + 7] * y + m[mo + 8] * z;
}

/** Inverse of a symmetric positive-definite 3x3 matrix by cofactors, written row-major at out[o]. */
function invertSymmetric3(a: number, b: number, c: number, d: number, e: number, f: number, out: Float64Array, o: number): void {
  // | a b c |
  // | b d e |
  // | c e f |
  const A = d * f - e * e;
  const B = c * e - b * f;
  const C = b * e - c * d;
  const det = a * A + b * B + c * C;
  const id = 1 / det;
  const D = (a * f - c * c) * id;
  const E = (b * c - a * e) * id;
  const F = (a * d - b * b) * id;
  out[o] = A * id;
  out[o + 1] = B * id;
  out[o + 2] = C * id;
  out[o + 3] = B * id;
  out[o + 4] = D;
  out[o + 5] = E;
  out[o + 6] = C * id;
  out[o + 7] = E;
  out[o + 8] = F;
}
