import { pixelRay, viewDirectionAt } from '../camera/camera.ts';
import { addScaled, anyPerpendicular, cross, dot, normalize, scale, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { whittakerSmooth } from '../math/whittakerSmooth.ts';
import { otherEnd, type JointId, type SegmentId } from '../skeleton/skeleton.ts';
import { flipOf } from '../solve/convertLine.ts';
import { residualPx, strainedSegments } from '../solve/frameDiagnostics.ts';
import { flipTolerance, lengthFloor } from '../solve/greedyFrame.ts';
import type { FrameInput, FrameSolution, SolveProblem } from '../solve/problem.ts';
import { refineFrame } from '../solve/refineFrame.ts';
import { restFrame, solveFrames } from '../solve/solveSequence.ts';
import { viterbiSigns } from './viterbiSigns.ts';

/** Options for {@link solveAuto}; every field has a default in {@link AUTO_DEFAULTS}. */
export interface AutoOptions {
  /** Frames per second of the drawings: sets how fast a limb may plausibly swing between frames. */
  fps: number;
  /**
   * Plausible angular acceleration of a limb, rad/s². Together with `fps` it is the smoothness
   * prior: depth changes faster than this between frames are treated as drawing noise.
   */
  angularAcceleration: number;
  /** A limb whose 95th-percentile drawn/true length ratio exceeds 1 + this is a proportion error. */
  proportionTolerance: number;
  /** Joints that bend one way (knees, elbows): see {@link Hinge} and {@link bipedHinges}. */
  hinges: Hinge[];
}

/**
 * A joint that bends one way: where the `lower` segment bends away from the `upper` one, the bend
 * axis (upper × lower, each taken away from the shared joint's parent side) points along
 * `axis[1] - axis[0]` (e.g. from the right hip to the left hip for a knee).
 */
export interface Hinge {
  upper: SegmentId;
  lower: SegmentId;
  axis: [JointId, JointId];
}

/** Defaults for {@link AutoOptions}. */
export const AUTO_DEFAULTS: AutoOptions = { fps: 24, angularAcceleration: 60, proportionTolerance: 0.03, hinges: [] };

/** Cost (in units of one squared normalised acceleration) of a fully reversed hinge. */
const HINGE_WEIGHT = 4;

/** How a segment's toward/away state was decided in one frame. */
export interface FlipDiagnostic {
  segment: SegmentId;
  /** False where the animator fixed it. */
  automatic: boolean;
  /**
   * How sure the sequence solve is, 0..1: 1 - exp(-margin / 2), where margin is how much worse (in
   * normalised squared acceleration) the best motion with the other choice in this frame is.
   */
  confidence: number;
  /** Depth distance between the two solutions, scene units: what a wrong choice would cost. */
  rootGap: number;
}

/** Per-frame diagnostics of the sequence solve, for the app to point the animator at problems. */
export interface AutoFrameDiagnostics {
  flips: FlipDiagnostic[];
  /** Segments drawn longer than possible in this frame (beyond their proportion correction). */
  drawnTooLong: SegmentId[];
}

/** A limb drawn consistently too long: a proportion error, corrected by dividing by `factor`. */
export interface ProportionError {
  segment: SegmentId;
  factor: number;
}

export interface AutoResult {
  frames: FrameSolution[];
  diagnostics: AutoFrameDiagnostics[];
  proportionErrors: ProportionError[];
}

/**
 * The sequence solve (beyond the thesis): chooses every limb's toward/away state in every frame
 * jointly over time, and stabilises depth against sloppy drawing, keeping every segment length.
 *
 * Walking each part's spanning tree outwards from its anchor, for each segment over all frames:
 * 1. from the placed parent and the child's viewing ray, the in-picture length h and the two
 *    candidate depths ±sqrt(L² - h²) along the ray (the thesis' two roots);
 * 2. a consistent proportion error (95th percentile of h / L above 1) is divided out;
 * 3. the sign per frame by an exact second-order Viterbi over the whole sequence (smooth depth
 *    acceleration; the animator's flips are hard constraints) — this is what tells a limb that
 *    swings through the picture plane from one that bounces off it;
 * 4. the signed depth smoothed over time (Whittaker), each frame weighted by how well its drawing
 *    determines depth — barely at all for a limb in the picture plane, where a 5% length error
 *    means 18° of tilt — against a smoothness prior from `fps` and `angularAcceleration`;
 * 5. the child placed at the smoothed depth in the plane of the drawn direction, so its projection
 *    stays on the drawn line and every length is exact.
 * Frames with cycles, locks or extra pins are then finished by a refine that keeps the result as
 * its starting point.
 */
export function solveAuto(problem: SolveProblem, frames: FrameInput[], options: Partial<AutoOptions> = {}): AutoResult {
  const opts = { ...AUTO_DEFAULTS, ...options };
  const { skeleton, camera } = problem;
  const T = frames.length;
  const baseline: FrameSolution[] = [];
  solveFrames(problem, frames, 'greedy', (s) => baseline.push(s));
  const positions = baseline.map((s) => s.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]));
  const diagnostics: AutoFrameDiagnostics[] = frames.map(() => ({ flips: [], drawnTooLong: [] }));
  const proportionErrors: ProportionError[] = [];
  const tree = spanningTrees(problem, frames);
  const rest = restFrame(problem).pose.positions;
  const hingesBySegment = new Map<SegmentId, Hinge[]>();
  for (const hinge of opts.hinges) hingesBySegment.set(hinge.lower, [...(hingesBySegment.get(hinge.lower) ?? []), hinge]);
  const dt = 1 / opts.fps;

  const h = new Float64Array(T);
  const half = new Float64Array(T);
  const drawn = new Uint8Array(T);
  const e: Vec3[] = new Array(T);
  const d: Vec3[] = new Array(T);
  for (const { segment: s, parent: p, child: c } of tree.edges) {
    const seg = skeleton.segments[s];
    const L = seg.length;
    if (!(L > lengthFloor(problem))) continue;
    let lastE: Vec3 | undefined;
    for (let t = 0; t < T; t++) {
      const target = frames[t].targets[c];
      const P = positions[t][p];
      drawn[t] = target ? 1 : 0;
      if (!target) {
        const off = sub(baseline[t].pose.positions[c], baseline[t].pose.positions[p]);
        d[t] = viewDirectionAt(camera, positions[t][c]);
        e[t] = lastE ?? anyPerpendicular(d[t]);
        h[t] = 0;
        half[t] = 0;
        positions[t][c] = [P[0] + off[0], P[1] + off[1], P[2] + off[2]];
        continue;
      }
      const ray = pixelRay(camera, target);
      const dir = ray.direction;
      const tc = (P[0] - ray.origin[0]) * dir[0] + (P[1] - ray.origin[1]) * dir[1] + (P[2] - ray.origin[2]) * dir[2];
      const w: Vec3 = [ray.origin[0] + dir[0] * tc - P[0], ray.origin[1] + dir[1] * tc - P[1], ray.origin[2] + dir[2] * tc - P[2]];
      const hl = Math.hypot(w[0], w[1], w[2]);
      h[t] = hl;
      d[t] = dir;
      e[t] = hl > 1e-12 * L ? [w[0] / hl, w[1] / hl, w[2] / hl] : (lastE ?? anyPerpendicular(dir));
      lastE = e[t];
    }

    const factor = proportionFactor(h, drawn, L, opts.proportionTolerance);
    if (factor !== 1) proportionErrors.push({ segment: s, factor });
    for (let t = 0; t < T; t++) {
      if (!drawn[t]) continue;
      const hs = h[t] / factor;
      h[t] = hs;
      half[t] = hs < L ? Math.sqrt((L - hs) * (L + hs)) : 0;
      if (hs > L * (1 + 1e-9)) diagnostics[t].drawnTooLong.push(s);
    }

    const noise = drawingNoise(h, drawn, L);
    const prior = L * opts.angularAcceleration * dt * dt;
    // The drawn length h is smooth in time even where the limb crosses the picture plane (there it
    // peaks), so it can be denoised before the depth, whose magnitude has a kink at every crossing.
    const hWeight = new Float64Array(T);
    for (let t = 0; t < T; t++) hWeight[t] = drawn[t];
    const hSmooth = whittakerSmooth(h, hWeight, (noise / prior) ** 2);
    for (let t = 0; t < T; t++) {
      if (!drawn[t]) continue;
      h[t] = hSmooth[t];
      half[t] = h[t] < L ? Math.sqrt((L - h[t]) * (L + h[t])) : 0;
    }
    // Acceleration scale for the sign choice: the prior plus what noise alone puts in a 2nd difference.
    const accScale = new Float64Array(T).fill(Math.sqrt(prior * prior + 6 * noise * noise + (1e-9 * L) ** 2));
    const forward = seg.a === p;
    const allowed = new Int8Array(T);
    for (let t = 0; t < T; t++) {
      const fixed = frames[t].flips?.[s];
      if (!fixed || !drawn[t] || half[t] === 0) continue;
      allowed[t] = signForFlip(problem, positions[t][p], h[t], half[t], e[t], d[t], forward, fixed);
    }
    // Undrawn frames carry the baseline's depth offset on both candidates, so they cost nothing to cross.
    const depthOf = (t: number, sign: 1 | -1) =>
      drawn[t] ? sign * half[t] : dot(sub(positions[t][c], positions[t][p]), d[t]);
    // Frame 0 inherits from the pose before it (the rest pose), as in the thesis: prefer the
    // candidate nearer the rest pose's depth offset.
    const unary = new Float64Array(2 * T);
    if (T > 0) {
      const restDepth = dot(sub(rest[c], rest[p]), d[0]);
      unary[0] = ((depthOf(0, 1) - restDepth) / (0.5 * L)) ** 2;
      unary[1] = ((depthOf(0, -1) - restDepth) / (0.5 * L)) ** 2;
    }
    for (const hinge of hingesBySegment.get(s) ?? []) {
      const up = skeleton.segments[hinge.upper];
      addHingeCosts(unary, hinge, up.a === p ? up.b : up.a, p, positions, { drawn, h, half, e, d });
    }
    const { signs, margin } = viterbiSigns(half, accScale, allowed, depthOf, unary);

    const observed = new Float64Array(T);
    const weight = new Float64Array(T);
    for (let t = 0; t < T; t++) {
      if (!drawn[t]) continue;
      observed[t] = signs[t] * half[t];
      // Var(depth) from Var(h) through depth = sqrt(L² - h²), regularised where the limb lies in
      // the picture plane and the derivative blows up.
      const variance = (h[t] * h[t] * noise * noise) / (half[t] * half[t] + 2 * L * noise) + (1e-12 * L) ** 2;
      weight[t] = 1 / variance;
    }
    const smooth = whittakerSmooth(observed, weight, 1 / (prior * prior));

    for (let t = 0; t < T; t++) {
      if (!drawn[t]) continue;
      const depth = Math.max(-L, Math.min(L, smooth[t]));
      const inPlane = Math.sqrt(Math.max(0, (L - depth) * (L + depth)));
      const P = positions[t][p];
      positions[t][c] = [
        P[0] + inPlane * e[t][0] + depth * d[t][0],
        P[1] + inPlane * e[t][1] + depth * d[t][1],
        P[2] + inPlane * e[t][2] + depth * d[t][2],
      ];
      diagnostics[t].flips.push({
        segment: s,
        automatic: frames[t].flips?.[s] === undefined,
        confidence: 1 - Math.exp(-margin[t] / 2),
        rootGap: 2 * half[t],
      });
    }
  }

  const tol = flipTolerance(problem);
  const floor = lengthFloor(problem);
  const solutions = frames.map((frame, t): FrameSolution => {
    const pts = positions[t];
    const flips = skeleton.segments.map((seg, s) => flipOf(camera, pts[seg.a], pts[seg.b], tol) ?? baseline[t].pose.flips[s]);
    let solution: FrameSolution = {
      pose: { positions: pts, flips },
      residualPx: residualPx(camera, pts, frame.targets),
      strained: strainedSegments(skeleton, pts, floor),
      depthKeptAt: baseline[t].depthKeptAt,
    };
    if (solution.strained.length || tree.needsRefine(frame)) {
      solution = refineFrame(problem, frame, solution, { proximal: 1e-2, neverWorse: false });
    }
    return solution;
  });
  return { frames: solutions, diagnostics, proportionErrors };
}

/**
 * Adds, for each frame and each depth sign of a hinge's lower segment (hanging off `joint`), the
 * cost of bending the hinge the wrong way: HINGE_WEIGHT · (reversed share of the bend)², nothing
 * for a straight limb. The upper segment and the axis joints are already placed.
 */
function addHingeCosts(
  unary: Float64Array,
  hinge: Hinge,
  upperFrom: JointId,
  joint: JointId,
  positions: WorldPoint[][],
  candidates: { drawn: Uint8Array; h: Float64Array; half: Float64Array; e: Vec3[]; d: Vec3[] },
): void {
  const { drawn, h, half, e, d } = candidates;
  for (let t = 0; t < drawn.length; t++) {
    if (!drawn[t]) continue;
    const pts = positions[t];
    const u = normalize(sub(pts[joint], pts[upperFrom]));
    const axis = normalize(sub(pts[hinge.axis[1]], pts[hinge.axis[0]]));
    for (const [i, sign] of [[0, 1], [1, -1]] as const) {
      const v = normalize(addScaled(scale(e[t], h[t]), d[t], sign * half[t]));
      const bend = dot(cross(u, v), axis);
      if (bend < 0) unary[2 * t + i] += HINGE_WEIGHT * bend * bend;
    }
  }
}

interface TreeEdge {
  segment: SegmentId;
  parent: JointId;
  child: JointId;
}

/**
 * Breadth-first spanning trees, one per part, each rooted at the joint pinned in most frames
 * (else a plane-locked joint, else the part's central joint). Segments left out close cycles.
 */
function spanningTrees(problem: SolveProblem, frames: FrameInput[]) {
  const { skeleton, topology } = problem;
  const n = skeleton.joints.length;
  const pinCount = new Array<number>(n).fill(0);
  for (const f of frames) f.pins?.forEach((p, j) => p && pinCount[j]++);
  const roots: JointId[] = topology.partCenter.map((center, part) => {
    let best = center;
    let bestScore = -1;
    for (let j = 0; j < n; j++) {
      if (topology.part[j] !== part) continue;
      const score = pinCount[j] * 2 + (skeleton.joints[j].lock ? 1 : 0);
      if (score > bestScore || (score === bestScore && j === center)) {
        best = j;
        bestScore = score;
      }
    }
    return bestScore > 0 ? best : center;
  });
  const edges: TreeEdge[] = [];
  const inTree = new Uint8Array(skeleton.segments.length);
  const seen = new Uint8Array(n);
  for (const root of roots) {
    const queue = [root];
    seen[root] = 1;
    for (let i = 0; i < queue.length; i++) {
      const j = queue[i];
      for (const s of topology.jointSegments[j]) {
        const o = otherEnd(skeleton.segments[s], j);
        if (seen[o]) continue;
        seen[o] = 1;
        inTree[s] = 1;
        edges.push({ segment: s, parent: j, child: o });
        queue.push(o);
      }
    }
  }
  const rootSet = new Set(roots);
  const hasCycle = inTree.some((x) => !x);
  const hasLock = skeleton.joints.some((j, i) => j.lock && !rootSet.has(i));
  return {
    edges,
    /** A frame whose constraints the tree walk alone does not meet. */
    needsRefine(frame: FrameInput): boolean {
      if (hasCycle || hasLock) return true;
      return !!frame.pins?.some((p, j) => p && !rootSet.has(j));
    },
  };
}

/**
 * The proportion factor of a limb: the 95th percentile of its drawn-to-true length ratio when
 * that exceeds 1 + tolerance (a limb is never longer than itself, so a sequence that keeps drawing
 * it longer has it out of proportion), else 1.
 */
function proportionFactor(h: Float64Array, drawn: Uint8Array, L: number, tolerance: number): number {
  const ratios: number[] = [];
  for (let t = 0; t < h.length; t++) if (drawn[t]) ratios.push(h[t] / L);
  if (ratios.length < 10) return 1;
  ratios.sort((a, b) => a - b);
  const q = ratios[Math.floor(0.95 * (ratios.length - 1))];
  return q > 1 + tolerance ? q : 1;
}

/**
 * Noise level of the drawn in-picture length, scene units: from third differences, in which smooth
 * motion nearly vanishes at animation frame rates while white noise grows by sqrt(20).
 */
function drawingNoise(h: Float64Array, drawn: Uint8Array, L: number): number {
  const diffs: number[] = [];
  for (let t = 3; t < h.length; t++) {
    if (drawn[t] && drawn[t - 1] && drawn[t - 2] && drawn[t - 3]) {
      diffs.push(Math.abs(h[t] - 3 * h[t - 1] + 3 * h[t - 2] - h[t - 3]));
    }
  }
  if (diffs.length < 5) return 1e-6 * L;
  diffs.sort((a, b) => a - b);
  const mad = diffs[Math.floor(diffs.length / 2)];
  return Math.max((1.4826 * mad) / Math.sqrt(20), 1e-9 * L);
}

/** The depth sign (+1 away along the ray, -1 toward) that realises the animator's flip for this segment. */
function signForFlip(
  problem: SolveProblem,
  P: WorldPoint,
  h: number,
  half: number,
  e: Vec3,
  d: Vec3,
  forward: boolean,
  flip: 'toward' | 'away',
): 1 | -1 {
  const tol = flipTolerance(problem);
  for (const sign of [1, -1] as const) {
    const child: WorldPoint = [P[0] + h * e[0] + sign * half * d[0], P[1] + h * e[1] + sign * half * d[1], P[2] + h * e[2] + sign * half * d[2]];
    const state = forward ? flipOf(problem.camera, P, child, tol) : flipOf(problem.camera, child, P, tol);
    if (state === flip) return sign;
  }
  return forward ? (flip === 'toward' ? -1 : 1) : flip === 'toward' ? 1 : -1;
}
