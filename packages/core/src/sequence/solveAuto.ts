import { pixelRay, projectPoint, viewDirectionAt } from '../camera/camera.ts';
import { anyPerpendicular, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { differenceNoise } from '../math/differenceNoise.ts';
import { smoothToNoise } from '../math/whittakerSmooth.ts';
import { spanningTree, type SpanningTree } from '../skeleton/spanningTree.ts';
import type { RigidGroup } from '../skeleton/rigidGroups.ts';
import { otherEnd, type JointId, type SegmentId, type Skeleton } from '../skeleton/skeleton.ts';
import { flipOf } from '../solve/convertLine.ts';
import { flipTolerance, lengthFloor, residualPx, strainedSegments } from '../solve/frameDiagnostics.ts';
import type { FrameInput, FrameSolution, SolveProblem } from '../solve/problem.ts';
import { refineFrame } from '../solve/refineFrame.ts';
import { restFrame, solveFrames } from '../solve/solveSequence.ts';
import { estimateDrawingScale, rescaleDrawing, type DrawingScaleEstimate } from './drawingScale.ts';
import { refineSequence } from './refineSequence.ts';
import { chooseSigns, MAX_RIGID_TRACKS, type SegmentTrack } from './chooseSigns.ts';
import { priorJoints, priorSegment, type PosePrior } from './posePriors.ts';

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
  /** Plausibility priors (knees bend one way...): see {@link PosePrior} and {@link bipedPriors}. */
  priors: PosePrior[];
  /**
   * Segments that move as one rigid body ({@link rigidGroupsFromPoses}; a BVH import knows them):
   * their toward/away states are chosen together, as the body or its mirror image.
   */
  rigidGroups: RigidGroup[];
  /**
   * An earlier result for the same drawings and the segments whose constraints changed since (an
   * animator's flip or pin): only those segments and what hangs off them are solved again, the
   * rest is taken from `result` — what makes a flip in the app re-solve at once.
   */
  reuse: { result: AutoResult; segments: SegmentId[] } | null;
  /**
   * Called as the solve goes with the work done and the total, in passes of one frame: the
   * per-frame greedy start (one per frame), each segment solved over the whole sequence (one per
   * frame each), then each frame finished. Monotone, and the last call has done === total.
   */
  onProgress: ((done: number, total: number) => void) | null;
  /**
   * Finish with {@link refineSequence}: a refinement of every joint over the whole sequence
   * (reprojection weighted by the drawing's noise + 3D smoothness, every length exact). Not
   * counted in `onProgress`.
   */
  refineSequence: boolean;
  /**
   * Estimate each frame's drawing scale over the sequence ({@link estimateDrawingScale}) and, where
   * the data show it drifting beyond the per-limb noise, solve again with it divided out.
   */
  drawingScale: boolean;
}

/** Defaults for {@link AutoOptions}. */
export const AUTO_DEFAULTS: AutoOptions = {
  fps: 24,
  angularAcceleration: 60,
  proportionTolerance: 0.03,
  priors: [],
  rigidGroups: [],
  reuse: null,
  onProgress: null,
  refineSequence: false,
  drawingScale: false,
};

/** Drawing noise below this fraction of a limb's length counts as an exact drawing. */
const NOISE_FLOOR = 0.004;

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
  /** With the `drawingScale` option: the estimate, and whether it was applied. */
  drawingScale?: DrawingScaleEstimate;
}

/**
 * The sequence solve (beyond the thesis): chooses every limb's toward/away state in every frame
 * jointly over time, and stabilises depth against sloppy drawing, keeping every segment length.
 *
 * Walking each part's spanning tree outwards from its anchor, for each segment over all frames:
 * 1. from the placed parent and the child's viewing ray, the in-picture length h and the two
 *    candidate depths ±sqrt(L² - h²) along the ray (the thesis' two roots);
 * 2. h denoised over time (Whittaker smoother, λ by the discrepancy principle against a noise
 *    level read off h's third differences; an exact drawing is left alone), and a consistent
 *    proportion error (95th percentile of the denoised h / L above 1) divided out;
 * 3. the sign per frame by an exact third-order Viterbi over the whole sequence (smooth depth
 *    jerk; the animator's flips are hard constraints; frame 0 leans to the rest pose's side; the
 *    plausibility priors tip mirror-image poses) — this is what tells a limb that swings through
 *    the picture plane from one that bounces off it;
 * 4. the child placed at that depth in the plane of the drawn direction, so its projection stays
 *    on the drawn line and every length is exact.
 * Frames with cycles, locks or extra pins are then finished by a refine that starts from the
 * result and keeps close to it.
 */
export function solveAuto(problem: SolveProblem, frames: FrameInput[], options: Partial<AutoOptions> = {}): AutoResult {
  const opts = { ...AUTO_DEFAULTS, ...options };
  if (opts.drawingScale) return solveWithDrawingScale(problem, frames, opts);
  const { skeleton, camera } = problem;
  const T = frames.length;
  const reuse = opts.reuse && opts.reuse.result.frames.length === T ? opts.reuse : null;
  const baseline: FrameSolution[] = reuse ? reuse.result.frames : [];
  if (!reuse) solveFrames(problem, frames, 'greedy', (s) => baseline.push(s));
  const positions = baseline.map((s) => s.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]));
  const diagnostics: AutoFrameDiagnostics[] = frames.map(() => ({ flips: [], drawnTooLong: [] }));
  const proportionErrors: ProportionError[] = [];
  const walk = solveTree(problem, frames);
  const rest = restFrame(problem).pose.positions;
  const priorsBySegment = new Map<SegmentId, PosePrior[]>();
  for (const prior of opts.priors) priorsBySegment.set(priorSegment(prior), [...(priorsBySegment.get(priorSegment(prior)) ?? []), prior]);
  const placed = new Uint8Array(skeleton.joints.length);
  for (const r of walk.tree.roots) placed[r] = 1;
  const progress = progressCounter(opts.onProgress, T * ((reuse ? 0 : 1) + skeleton.joints.length - walk.tree.roots.length + 1));
  if (!reuse) progress.add(T);

  const units = rigidUnits(walk.tree, skeleton, opts.rigidGroups);
  const affected = reuse ? subtreesBelow(walk.tree, skeleton, reuse.segments, units) : null;
  const done = (c: JointId) => {
    placed[c] = 1;
    progress.add(T);
  };
  for (const c of walk.tree.order) {
    if (walk.tree.parent[c] < 0 || placed[c]) continue;
    const unit = units.get(c);
    const members = unit?.members ?? [c];
    if (reuse && affected && !affected[c]) {
      for (const m of members) {
        const s = walk.tree.parentSegment[m];
        reuse.result.diagnostics.forEach((earlier, t) => {
          const flip = earlier.flips.find((f) => f.segment === s);
          if (flip) diagnostics[t].flips.push(flip);
          if (earlier.drawnTooLong.includes(s)) diagnostics[t].drawnTooLong.push(s);
        });
        proportionErrors.push(...reuse.result.proportionErrors.filter((err) => err.segment === s));
        done(m);
      }
      continue;
    }
    const tracks: SegmentTrack[] = [];
    for (const m of members) {
      const p = walk.tree.parent[m];
      const s = walk.tree.parentSegment[m];
      if (!(skeleton.segments[s].length > lengthFloor(problem))) {
        done(m);
        continue;
      }
      const track = trackSegment(problem, frames, baseline, positions, s, p, m, opts, diagnostics);
      if (track.factor !== 1) proportionErrors.push({ segment: s, factor: track.factor });
      track.priors = (priorsBySegment.get(s) ?? []).filter((prior) => priorJoints(skeleton, prior, p).every((j) => placed[j]));
      tracks.push(track);
    }
    if (!tracks.length) continue;
    const { signs, margins } = chooseSigns(problem, tracks, { rest, positions, rigid: unit ? { anchors: unit.anchors } : null });
    tracks.forEach((track, j) => {
      placeTrack(track, signs[j], positions);
      for (let t = 0; t < T; t++) {
        if (!track.drawn[t]) continue;
        diagnostics[t].flips.push({
          segment: track.segment,
          automatic: frames[t].flips?.[track.segment] === undefined,
          confidence: 1 - Math.exp(-margins[j][t] / 2),
          rootGap: 2 * track.half[t],
        });
      }
      done(track.child);
    });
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
    if (solution.strained.length || walk.needsRefine(frame)) {
      solution = refineFrame(problem, frame, solution, { proximal: 1e-2, neverWorse: false });
    }
    progress.add(1, t % PROGRESS_FRAMES !== PROGRESS_FRAMES - 1 && t !== T - 1);
    return solution;
  });
  progress.finish();
  const finished = opts.refineSequence
    ? refineSequence(problem, frames, solutions, { fps: opts.fps, angularAcceleration: opts.angularAcceleration }).frames
    : solutions;
  return { frames: finished, diagnostics, proportionErrors };
}

/** While frames are finished, progress is reported once per this many. */
const PROGRESS_FRAMES = 32;

/** Counts work units towards `total` and reports them to `onProgress` (if any), ending at `total`. */
function progressCounter(onProgress: ((done: number, total: number) => void) | null, total: number) {
  let done = 0;
  let reported = -1;
  return {
    /** Adds `units` of work done; reports unless `quiet`. */
    add(units: number, quiet = false): void {
      done += units;
      if (onProgress && !quiet) {
        reported = done;
        onProgress(done, total);
      }
    },
    /** Reports the total once more if the last report fell short of it (no work, or quiet units). */
    finish(): void {
      if (onProgress && reported !== total) onProgress(total, total);
    },
  };
}

/**
 * One segment over the whole sequence, ready for its sign choice: observed against the drawing
 * (see {@link observeSegment}), its drawn length denoised and any proportion error divided out,
 * the depth magnitudes, the animator's fixed signs. Frames where it is drawn too long are noted
 * in `diagnostics`.
 */
function trackSegment(
  problem: SolveProblem,
  frames: FrameInput[],
  baseline: FrameSolution[],
  positions: WorldPoint[][],
  s: SegmentId,
  p: JointId,
  c: JointId,
  opts: AutoOptions,
  diagnostics: AutoFrameDiagnostics[],
): SegmentTrack & { factor: number } {
  const T = frames.length;
  const seg = problem.skeleton.segments[s];
  const L = seg.length;
  const h = new Float64Array(T);
  const half = new Float64Array(T);
  const drawn = new Uint8Array(T);
  const e: Vec3[] = new Array(T);
  const d: Vec3[] = new Array(T);
  observeSegment(problem, frames, baseline, positions, p, c, L, { h, drawn, e, d });

  // Too short a sequence to tell counts as nearly exact; the floor keeps later divisions finite.
  const noise = Math.max(differenceNoise(h, drawn) ?? 1e-6 * L, 1e-9 * L);
  // The drawn length h is smooth in time even where the limb crosses the picture plane (there it
  // peaks), so it is denoised before depth, whose magnitude has a kink at every crossing.
  // Averaging depth instead would average a biased quantity: near the plane a noisy h gives
  // depth 0 (drawn too long) or a large one (the square root of a small difference).
  // Below NOISE_FLOOR the drawing is taken as exact: smoothing it could only blur true motion.
  const exact = noise <= NOISE_FLOOR * L;
  const hSmooth = exact ? Float64Array.from(h) : smoothToNoise(h, drawn, noise);
  // Proportion errors are judged on the denoised lengths, or noise alone would look like one.
  const factor = proportionFactor(hSmooth, drawn, L, opts.proportionTolerance, exact ? 1 : 0.95);
  // Roughly what smoothing leaves of the noise, and the depth acceleration a limb may have.
  const residual = exact ? 0 : noise / 3;
  const dt = 1 / opts.fps;
  const prior = L * opts.angularAcceleration * dt * dt;
  for (let t = 0; t < T; t++) {
    if (!drawn[t]) continue;
    h[t] = hSmooth[t] / factor;
    half[t] = h[t] < L ? Math.sqrt((L - h[t]) * (L + h[t])) : 0;
    if (h[t] > L * (1 + 1e-9) + residual) diagnostics[t].drawnTooLong.push(s);
  }
  const allowed = new Int8Array(T);
  for (let t = 0; t < T; t++) {
    const fixed = frames[t].flips?.[s];
    if (!fixed || !drawn[t] || half[t] === 0) continue;
    allowed[t] = signForFlip(problem, positions[t][p], h[t], half[t], e[t], d[t], seg.a === p, fixed);
  }
  return {
    segment: s,
    parent: p,
    child: c,
    length: L,
    h,
    half,
    drawn,
    e,
    d,
    allowed,
    accScale: Math.sqrt(prior * prior + (1e-9 * L) ** 2),
    residual,
    priors: [],
    factor,
  };
}

/** Places a track's child at its chosen depth in every drawn frame, in the plane of the drawn direction. */
function placeTrack(track: SegmentTrack, signs: Int8Array, positions: WorldPoint[][]): void {
  const { h, half, drawn, e, d, length: L } = track;
  for (let t = 0; t < h.length; t++) {
    if (!drawn[t]) continue;
    const depth = signs[t] * half[t];
    const inPlane = Math.sqrt(Math.max(0, (L - depth) * (L + depth)));
    const P = positions[t][track.parent];
    positions[t][track.child] = [
      P[0] + inPlane * e[t][0] + depth * d[t][0],
      P[1] + inPlane * e[t][1] + depth * d[t][1],
      P[2] + inPlane * e[t][2] + depth * d[t][2],
    ];
  }
}

/**
 * Measures segment parent→child in every frame against its drawing. Each limb is observed as
 * drawn — the vector from its parent's drawn point — hung from where the parent was placed, so a
 * limb drawn out of proportion does not bend the ones below it. An undrawn child is carried
 * rigidly with its parent (the per-frame greedy pose's offset).
 */
function observeSegment(
  problem: SolveProblem,
  frames: FrameInput[],
  baseline: FrameSolution[],
  positions: WorldPoint[][],
  p: JointId,
  c: JointId,
  L: number,
  out: Pick<SegmentTrack, 'h' | 'drawn' | 'e' | 'd'>,
): void {
  const { camera } = problem;
  const { h, drawn, e, d } = out;
  let lastE: Vec3 | undefined;
  for (let t = 0; t < frames.length; t++) {
    const target = frames[t].targets[c];
    const P = positions[t][p];
    drawn[t] = target ? 1 : 0;
    if (!target) {
      const off = sub(baseline[t].pose.positions[c], baseline[t].pose.positions[p]);
      d[t] = viewDirectionAt(camera, positions[t][c]);
      e[t] = lastE ?? anyPerpendicular(d[t]);
      h[t] = 0;
      positions[t][c] = [P[0] + off[0], P[1] + off[1], P[2] + off[2]];
      continue;
    }
    const parentDrawn = frames[t].targets[p];
    const parentPx = parentDrawn ? projectPoint(camera, P) : null;
    const ray = pixelRay(camera, parentDrawn && parentPx ? [parentPx[0] + target[0] - parentDrawn[0], parentPx[1] + target[1] - parentDrawn[1]] : target);
    const dir = ray.direction;
    const tc = (P[0] - ray.origin[0]) * dir[0] + (P[1] - ray.origin[1]) * dir[1] + (P[2] - ray.origin[2]) * dir[2];
    const w: Vec3 = [ray.origin[0] + dir[0] * tc - P[0], ray.origin[1] + dir[1] * tc - P[1], ray.origin[2] + dir[2] * tc - P[2]];
    const hl = Math.hypot(w[0], w[1], w[2]);
    h[t] = hl;
    d[t] = dir;
    e[t] = hl > 1e-12 * L ? [w[0] / hl, w[1] / hl, w[2] / hl] : (lastE ?? anyPerpendicular(dir));
    lastE = e[t];
  }
}

/**
 * The spanning tree the solve walks: per part, rooted at the joint pinned in most frames (else a
 * plane-locked joint, else the part's central joint). Segments left out close cycles.
 */
function solveTree(problem: SolveProblem, frames: FrameInput[]) {
  const { skeleton, topology } = problem;
  const n = skeleton.joints.length;
  const pinCount = new Array<number>(n).fill(0);
  for (const f of frames) f.pins?.forEach((p, j) => p && pinCount[j]++);
  const partRoots: JointId[] = topology.partCenter.map((center, part) => {
    let best = center;
    let bestScore = 0;
    for (let j = 0; j < n; j++) {
      const score = topology.part[j] === part ? pinCount[j] * 2 + (skeleton.joints[j].lock ? 1 : 0) : 0;
      if (score > bestScore) {
        best = j;
        bestScore = score;
      }
    }
    return best;
  });
  const tree = spanningTree(skeleton, undefined, partRoots);
  const rootSet = new Set(tree.roots);
  const hasCycle = tree.brokenSegmentIds.length > 0;
  const hasLock = skeleton.joints.some((j, i) => j.lock && !rootSet.has(i));
  return {
    tree,
    /** A frame whose constraints the tree walk alone does not meet. */
    needsRefine(frame: FrameInput): boolean {
      if (hasCycle || hasLock) return true;
      return !!frame.pins?.some((p, j) => p && !rootSet.has(j));
    },
  };
}

/** Children of one joint that move as one rigid body, and the placed joints they keep distances to. */
interface RigidUnit {
  members: JointId[];
  anchors: JointId[];
}

/**
 * The rigid groups as the tree walk meets them, by child joint: a group's segments that lead to
 * children of its joint are chosen together (in chunks of {@link MAX_RIGID_TRACKS}), its segment
 * from the joint's parent anchors them. A lone child without an anchor is an ordinary limb.
 */
function rigidUnits(tree: SpanningTree, skeleton: Skeleton, groups: RigidGroup[]): Map<JointId, RigidUnit> {
  const units = new Map<JointId, RigidUnit>();
  for (const { joint, segments } of groups) {
    const members: JointId[] = [];
    const anchors: JointId[] = [];
    for (const s of segments) {
      const far = otherEnd(skeleton.segments[s], joint);
      if (tree.parent[far] === joint && tree.parentSegment[far] === s) members.push(far);
      else if (tree.parentSegment[joint] === s) anchors.push(far);
    }
    if (members.length < 2 && !(members.length === 1 && anchors.length)) continue;
    for (let i = 0; i < members.length; i += MAX_RIGID_TRACKS) {
      const unit = { members: members.slice(i, i + MAX_RIGID_TRACKS), anchors };
      for (const m of unit.members) units.set(m, unit);
    }
  }
  return units;
}

/**
 * Joints at or below the child end of each of `segments` in the tree, as flags by joint id; a
 * child chosen together with others (a rigid unit) brings theirs along.
 */
function subtreesBelow(tree: SpanningTree, skeleton: Skeleton, segments: SegmentId[], units: Map<JointId, RigidUnit>): Uint8Array {
  const flag = new Uint8Array(skeleton.joints.length);
  const stack: JointId[] = [];
  for (const s of segments) {
    const { a, b } = skeleton.segments[s];
    const child = tree.parent[b] === a ? b : a;
    stack.push(...(units.get(child)?.members ?? [child]));
  }
  while (stack.length) {
    const j = stack.pop()!;
    if (flag[j]) continue;
    flag[j] = 1;
    stack.push(...tree.children[j]);
  }
  return flag;
}

/**
 * The proportion factor of a limb: a high quantile of its drawn-to-true length ratio (the maximum
 * for an exact drawing, the 95th percentile for a noisy one) when that exceeds 1 + tolerance — a
 * limb is never longer than itself, so a sequence that keeps drawing it longer has it out of
 * proportion — else 1.
 */
function proportionFactor(h: Float64Array, drawn: Uint8Array, L: number, tolerance: number, quantile: number): number {
  const ratios: number[] = [];
  for (let t = 0; t < h.length; t++) if (drawn[t]) ratios.push(h[t] / L);
  if (ratios.length < 10) return 1;
  ratios.sort((a, b) => a - b);
  const q = ratios[Math.floor(quantile * (ratios.length - 1))];
  return q > 1 + tolerance ? q : 1;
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

/**
 * `solveAuto` with the drawing scale estimated from a first solve (its depths convert drawn
 * pixels to lengths) and, where the estimate is applied, a second solve of the drawings with each
 * frame's scale divided out. Residuals are reported against the drawings as drawn.
 */
function solveWithDrawingScale(problem: SolveProblem, frames: FrameInput[], opts: AutoOptions): AutoResult {
  // The first solve only lends its depths, so it skips the refinement; a drawing found unscaled
  // gets it afterwards, exactly as without this stage.
  const first = solveAuto(problem, frames, { ...opts, drawingScale: false, refineSequence: false });
  const estimate = estimateDrawingScale(problem, frames, first.frames.map((f) => f.pose.positions));
  if (!estimate.applied) {
    const refined = opts.refineSequence ? refineSequence(problem, frames, first.frames, { fps: opts.fps, angularAcceleration: opts.angularAcceleration }).frames : first.frames;
    return { ...first, frames: refined, drawingScale: estimate };
  }
  const second = solveAuto(problem, rescaleDrawing(problem, frames, estimate.scale), { ...opts, drawingScale: false, reuse: null });
  const solved = second.frames.map((s, t) => ({ ...s, residualPx: residualPx(problem.camera, s.pose.positions, frames[t].targets) }));
  return { ...second, frames: solved, drawingScale: estimate };
}
