import type { WorldPoint } from '../math/vec3.ts';
import type { RigidGroup } from '../skeleton/rigidGroups.ts';
import type { Flip, Pose } from '../skeleton/pose.ts';
import type { JointId, SegmentId } from '../skeleton/skeleton.ts';
import { depthUnheld, flipsBroken, lengthFloor, locksBroken, poseFlips, residualPx, strainedSegments } from '../solve/frameDiagnostics.ts';
import { drawingRate, findHolds, heldCopy, repeatsFrame, sameDrawing, sharedDrawing, type Holds } from '../solve/holds.ts';
import type { FrameInput, FrameSolution, SolveProblem } from '../solve/problem.ts';
import { greedyFrame } from '../solve/greedyFrame.ts';
import { refineFrame } from '../solve/refineFrame.ts';
import { restFrame, solveFrames } from '../solve/solveSequence.ts';
import type { SpanningTree } from '../skeleton/spanningTree.ts';
import { mirrorCandidates, preferPlausibleMirrors } from './plausibleMirrors.ts';
import { pinnedSides } from './pinnedSides.ts';
import { farthestFit, fitFreeRoots, freeRootDepths, freeRootStart, placeFreeRoots, withRootPinsOnly } from './freeRoot.ts';
import { appendageFrame, rigidUnits, solveTree, subtreesBelow, type RigidUnit } from './solveTree.ts';
import { beyondReach, farEnd, longLimbs, shortenLimbs } from './longLimbs.ts';
import { boneFollowers, followerOrder, followSigns, withFollowers } from './boneFollowers.ts';
import { carriedLimbs, chooseSigns } from './chooseSigns.ts';
import { exemplarAwayShares, matchedAt, matchExemplars, type ExemplarMatch, type ExemplarPrior } from './poseExemplars.ts';
import type { BipedJoint } from '../formats/bvh/bipedJoints.ts';
import { estimateDrawingScale, rescaleDrawing, type DrawingScaleEstimate } from './drawingScale.ts';
import { hingesBelow, priorJoints, priorSegment, type PosePrior } from './posePriors.ts';
import { refineSequence, SEQUENCE_REFINE_DEFAULTS, type SequenceRefineOptions } from './refineSequence.ts';
import { drawnExactly, NOISE_FLOOR_FPS, placeTrack, trackSegment, type SegmentTrack } from './segmentTrack.ts';
import { drawnExtentsPx } from './drawnExtent.ts';
import { MIN_DIFFERENCES } from '../math/differenceNoise.ts';
import { withDefaults } from '../options/withDefaults.ts';

/** Options for {@link solveAuto}; every field has a default in {@link AUTO_DEFAULTS}, which one given as undefined takes. */
export interface AutoOptions {
  /**
   * Frames per second of the frames given: sets how fast a limb may plausibly swing between
   * them. A drawing held over several frames is solved once, at the rate the drawings come (see
   * `drawingRate`; a flipbook on twos at 24 fps is 12 drawings a second).
   */
  fps: number;
  /**
   * Plausible angular acceleration of a limb, rad/s². Together with `fps` it is the smoothness
   * prior: depth changes faster than this between frames are treated as drawing noise.
   */
  angularAcceleration: number;
  /**
   * A limb whose 95th-percentile drawn/true length ratio exceeds 1 + this is a proportion error; so
   * is, in an exact drawing whose root is free, a limb drawn long for its figure that reaches beyond
   * its length by more than this ({@link shortenedLongLimbs}).
   */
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
   * rest is taken from `result` (and its exemplar match, where the roots stayed) — what makes a
   * flip in the app re-solve at once. Ignored where the drawings differ (see `AutoResult.drawings`),
   * and where a
   * part's root is free (neither pinned nor plane-locked in every frame), or plane-locked but
   * undrawn in some frame, on an exact drawing: its start fits each frame with the animator's
   * flips, so everything is solved again.
   */
  reuse: { result: AutoResult; segments: SegmentId[] } | null;
  /**
   * Called as the solve goes with the work done and the total, in passes of one frame: the
   * per-frame greedy start (one per frame), each segment solved over the whole sequence (one per
   * frame each), each frame finished, then the sequence refinement's passes (one per frame each,
   * counted at their most; those it does not need count as done when it ends). With
   * `drawingScale`, the first solve comes first and the rest of the bar is the second solve or,
   * where the scale is not applied, the refinement. Monotone, covering the whole solve, and the
   * last call has done === total. (The mirror checks of hinged limbs are not counted.)
   */
  onProgress: ((done: number, total: number) => void) | null;
  /**
   * Finish with {@link refineSequence}: a refinement of every joint over the whole sequence
   * (reprojection weighted by the drawing's noise + 3D smoothness, every length exact). On by
   * default: it brings every noisy drawing of the shared clips closer and leaves an exact one
   * untouched.
   */
  refineSequence: boolean;
  /**
   * Estimate each frame's drawing scale over the sequence ({@link estimateDrawingScale}) and, where
   * the data show it drifting beyond the per-limb noise, solve again with it divided out.
   */
  drawingScale: boolean;
  /** Whole poses to compare each drawing with (the biped's; see {@link matchExemplars}). */
  exemplars: ExemplarPrior | null;
}

/**
 * {@link AutoOptions} as the solve of the drawings reads them, with when each drawing comes: its
 * frame over the mean run ({@link drawingRate}), so evenly spaced drawings are 0, 1, 2, ...
 */
interface DrawingOptions extends AutoOptions {
  times: Float64Array;
}

/** What the solve of the drawings reads off them before the walk: its tree, and whether the drawing is exact ({@link drawnExactly}, or found so by {@link fittedExactly}). */
export interface DrawingReading {
  walk: ReturnType<typeof solveTree>;
  exact: boolean;
}

/** A {@link walkSequence}: the result, the tree, the rigid units, for a `reuse` the joints solved again, and the drawing's exemplar match. */
interface Walk {
  result: AutoResult;
  tree: SpanningTree;
  units: Map<JointId, RigidUnit>;
  affected: Uint8Array | null;
  match: ExemplarMatch | null;
}

/** A walk on trial ({@link fittedExactly}) that gave up, with the exemplar match it made: the walk after it places the roots the same. */
interface GaveUp {
  gaveUp: true;
  match: ExemplarMatch | null;
}

export const readDrawing = (problem: SolveProblem, frames: FrameInput[], fps: number): DrawingReading => ({ walk: solveTree(problem, frames), exact: drawnExactly(problem, frames, fps) });

/** Defaults for {@link AutoOptions}. */
export const AUTO_DEFAULTS: AutoOptions = {
  fps: 24,
  angularAcceleration: 60,
  proportionTolerance: 0.03,
  priors: [],
  rigidGroups: [],
  reuse: null,
  onProgress: null,
  refineSequence: true,
  drawingScale: false,
  exemplars: null,
};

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
  /**
   * Segments drawn longer than possible in this frame (beyond their proportion correction), as the
   * walk read them before the sequence refinement; what the result cannot reach is
   * `drawnTooLong(problem, positions, targets)` of its pose (solve/frameDiagnostics.ts).
   */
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
  /**
   * With the `refineSequence` stage: the frames as they were before it. A `reuse` of this result
   * starts from these, so a re-solve after a flip ends exactly where a full solve would.
   */
  unrefined?: FrameSolution[];
  /** With `exemplars`: the drawing's match, which a `reuse` of this result takes as it is. */
  exemplarMatch?: ExemplarMatch;
  /**
   * The frames solved, one per drawing (the first of a run of frames showing it, see
   * {@link heldPoses}); every other frame has its drawing's pose, or one fitted from it to its own
   * pins and flips. A `reuse` of this result needs the same, or everything is solved again.
   */
  drawings?: number[];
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
 * result and keeps close to it. The limbs a hinge hangs from are then checked against their mirror
 * image over the whole sequence ({@link preferPlausibleMirrors}), and the result refined over the
 * sequence ({@link refineSequence}) unless that is turned off. A drawing held over several frames
 * is one drawing ({@link heldPoses}).
 */
export function solveAuto(problem: SolveProblem, frames: FrameInput[], options: Partial<AutoOptions> = {}): AutoResult {
  const opts = withDefaults(AUTO_DEFAULTS, options);
  checkNumbers(opts);
  const holds = findHolds(frames, sameDrawing);
  const drawings = holds.keys.map((t, k) => sharedDrawing(frames, t, holds.keys[k + 1] ?? frames.length));
  const earlier = opts.reuse?.result.drawings;
  const reuse = earlier?.length === holds.keys.length && holds.keys.every((t, k) => earlier[k] === t) ? { ...opts.reuse!, result: atDrawings(opts.reuse!.result) } : null;
  const fps = drawingRate(opts.fps, holds.keys, frames.length);
  const keyed = { ...opts, fps, reuse, times: Float64Array.from(holds.keys, (t) => (t * fps) / opts.fps) };
  return heldPoses(problem, frames, drawings, keyed.drawingScale ? solveWithDrawingScale(problem, drawings, keyed) : solveDrawings(problem, drawings, keyed), holds);
}

/**
 * Throws, naming the option, for a number the solve cannot use: a NaN fps or acceleration makes
 * every confidence NaN (and so no flip is listed to check), zero or negative ones are no motion
 * prior at all, and a NaN tolerance silently turns proportion correction off.
 */
function checkNumbers(opts: AutoOptions): void {
  // A script's "24" is no number: say it is a string, or the message reads as if 24 were refused.
  const shown = (v: unknown) => (typeof v === 'number' || v === null ? String(v) : `a ${typeof v}, ${JSON.stringify(v)}`);
  const positive = (name: 'fps' | 'angularAcceleration', unit: string) => {
    if (!(Number.isFinite(opts[name]) && opts[name] > 0)) throw new Error(`solveAuto: ${name} must be a positive finite number (${unit}), got ${shown(opts[name])}`);
  };
  positive('fps', 'frames a second');
  positive('angularAcceleration', 'rad/s²');
  if (!(typeof opts.proportionTolerance === 'number' && opts.proportionTolerance >= 0)) throw new Error(`solveAuto: proportionTolerance must be a number of at least 0 (Infinity corrects no limb), got ${shown(opts.proportionTolerance)}`);
}

/** {@link solveAuto} but for its holds. */
function solveDrawings(problem: SolveProblem, frames: FrameInput[], opts: DrawingOptions): AutoResult {
  // The walk reports against the whole solve, whose last part is the refinement's.
  const report = opts.onProgress;
  const refining = opts.refineSequence ? refineUnits(frames.length) : 0;
  let walking = 0;
  // Rising over a walk tried as exact and given up, and the walk after it, which starts again.
  let shown = 0;
  const onWalk =
    report &&
    ((done: number, total: number) => {
      walking = total;
      if (done > shown) report((shown = done), total + refining);
    });
  // Read once for the walk and its mirror checks: those change flips only, and shortening a limb
  // changes neither the pins nor a limb's noise against its size.
  const read = readDrawing(problem, frames, opts.fps);
  const long = shortenedLongLimbs(problem, frames, opts.fps, opts.proportionTolerance, read);
  const drawings = long?.frames ?? frames;
  const walkOpts = { ...opts, onProgress: onWalk };
  const trial = read.exact ? null : fittedExactly(problem, drawings, walkOpts, read);
  const fitted = trial && 'result' in trial ? trial : null;
  const reading = fitted ? { ...read, exact: true } : read;
  const { result, tree, units, affected, match } = fitted ?? walkSequence(problem, drawings, walkOpts, reading, trial?.match ?? null);
  const candidates = mirrorCandidates(opts.priors)
    .map((segment) => ({ segment, below: subtreesBelow(tree, problem.skeleton, [segment], units) }))
    // A re-solve checks again only the limbs whose load it changed.
    .filter(({ below }) => !affected || below.some((flag, j) => flag && affected[j]));
  // A mirror's re-solve keeps every root where it was, so the drawing's exemplars are the same.
  const walked = preferPlausibleMirrors(problem, drawings, result, tree, opts.priors, candidates, (flipped, reuse) => walkSequence(problem, flipped, { ...opts, reuse, onProgress: null }, reading, match).result);
  let solved = walked;
  if (opts.refineSequence) {
    const onRefine = stageProgress(report, walking, refining, walking + refining);
    // A drawing found exact by its fit is one, whatever its third differences say (see fittedExactly).
    const refined = refineSequence(problem, drawings, walked.frames, { ...refineOptions(opts), ...(fitted ? { exactBelow: Infinity } : {}), onProgress: onRefine }).frames;
    solved = { ...walked, frames: refined, unrefined: walked.frames };
  }
  return long ? asDrawn(problem, frames, solved, long.errors) : solved;
}

/**
 * A drawing the third differences call rough ({@link drawnExactly}) walked as exact: the walk where
 * that is what the drawing is, else where it gave up (with its exemplar match, for the walk after
 * it); null where not tried. Below {@link NOISE_FLOOR_FPS} drawings a second a fast limb's true
 * third differences grow like the interval cubed while the floor grows like the interval, and an
 * exact drawing on threes or fours measures as rough (QA's biped walk, hips pinned: 5.5 px off,
 * 116 mm). Where every root is placed in every frame (pinned, or plane-locked and drawn), the
 * drawing's scale is known and an exact drawing is consistent frame by frame with the skeleton: no
 * limb out of proportion (which would hide one drawn too long), and but for a few frames
 * ({@link TRIAL_MISSES}) none drawn longer than itself and every drawn point met. A rough one
 * overshoots some limb near the picture plane, and the walk gives up at the first such limb: shared
 * clips at 6, 8 and 12 drawings a second, every sixth, 1% / 0.5 px, 5% / 2 px and the hand model,
 * none kept. With a free root the depth read off the drawn size leaves an exact drawing's limbs out
 * of reach too; walked to the end instead, no rough drawing met every point (the closest 2.3 times
 * the allowance) but neither did most exact ones, and every rough drawing cost a second walk.
 */
function fittedExactly(problem: SolveProblem, frames: FrameInput[], opts: DrawingOptions, reading: DrawingReading): Walk | GaveUp | null {
  if (opts.fps >= NOISE_FLOOR_FPS || rootUnplaced(problem, reading.walk.tree.roots, frames)) return null;
  const walked = walkOrGiveUp(problem, frames, opts, { ...reading, exact: true }, null, true);
  if ('gaveUp' in walked) return walked;
  const missed = walked.result.frames.filter((s, t) => s.residualPx > REFIT_SHARE * smallestDrawn(problem, frames[t])).length;
  return missed <= TRIAL_MISSES * frames.length ? walked : { gaveUp: true, match: walked.match };
}

/**
 * The share of frames in which a drawing walked as exact ({@link fittedExactly}) may show a limb
 * drawn too long, or miss a drawn point, and still count as exact. Exact drawings walked so do, in a
 * few frames: the shared clips at 8 drawings a second that gave up on the first such frame showed
 * 1-5 of 12-54 (all 116 runs; the mean error 14.2 → 13.0 mm, the median 9.5 → 9.4, with this
 * share; at 12 a second 8.4 → 7.8 mm, the median the same). Every rough drawing tried (1%, 5%, the
 * hand model, at 6-12 a second) gave up on a limb out of proportion, whatever this share.
 */
const TRIAL_MISSES = 0.1;

/**
 * Where a part's root is free (neither pinned nor plane-locked in some frame) on an exact drawing:
 * the drawing with its limbs drawn too long for their figure ({@link longLimbs}) shortened, and
 * those proportion errors. Null where there are none. Only there: a rough drawing's free root
 * reads its depth off a quantile of its limbs' sizes, which one long limb hardly moves, and its
 * proportion errors are found limb by limb ({@link trackSegment}); nor under an orthographic camera.
 * A limb found so is kept only where, the drawing fitted with it shortened, it is drawn beyond its
 * reach by more than `tolerance` ({@link beyondReach}). The refine mode solves from it too
 * (`solveSequence` in sequence/solveSequence.ts).
 */
export function shortenedLongLimbs(problem: SolveProblem, frames: FrameInput[], fps: number, tolerance: number, { walk: { tree }, exact }: DrawingReading = readDrawing(problem, frames, fps)): { frames: FrameInput[]; errors: ProportionError[] } | null {
  const { skeleton, topology } = problem;
  const free = scaleKnownParts(problem, tree.roots, frames).map((known) => 1 - known);
  // An orthographic camera shows no depth for a long limb to set.
  if (problem.camera.camera.projection === 'orthographic' || !free.some((f) => f) || !exact) return null;
  // A limb on a cycle cannot be shortened alone: it is left to the walk, as drawn.
  const found = longLimbs(problem, frames, fps).filter(({ segment }) => free[topology.part[skeleton.segments[segment].a]] && farEnd(tree, skeleton, segment) >= 0);
  if (!found.length) return null;
  const shortened = shortenLimbs(tree, skeleton, frames, found);
  const fit = fitFreeRoots(problem, shortened, tree.roots, freeRootStart(problem, shortened[0], tree.roots), fps);
  const errors = beyondReach(problem, tree, frames, fit, found, tolerance);
  if (!errors.length) return null;
  return { frames: errors.length === found.length ? shortened : shortenLimbs(tree, skeleton, frames, errors), errors };
}

/**
 * Per part, 1 where its root (of `roots`) is pinned or plane-locked in every frame: its depth, and
 * with it the drawing's scale under perspective, is known. A free root's depth is read off the
 * drawing's size, a few per cent off at best.
 */
function scaleKnownParts(problem: SolveProblem, roots: readonly JointId[], frames: FrameInput[]): Uint8Array {
  const known = new Uint8Array(problem.topology.partCount);
  for (const r of roots) known[problem.topology.part[r]] = frames.every((f) => f.pins?.[r] || problem.skeleton.joints[r].lock) ? 1 : 0;
  return known;
}

/**
 * Whether some root of `roots` is placed by nothing in some frame: neither pinned nor plane-locked
 * (free), or plane-locked but undrawn there — on its plane, but where on it only the rest of the
 * drawing says, and the greedy start keeps another joint's depth instead (a random tree drawn
 * exactly, its locked root undrawn in 6 frames of 36: every frame 6-14 px off, a limb read 1.74x
 * too long from those frames and every frame's drawing divided by it).
 */
function rootUnplaced(problem: SolveProblem, roots: readonly JointId[], frames: FrameInput[]): boolean {
  return roots.some((r) => frames.some((f) => !f.pins?.[r] && !(problem.skeleton.joints[r].lock && f.targets[r])));
}

/** Whether `fit` keeps `frame`'s pins beyond `roots` (a free root's fit leaves them out) and its explicit flips. */
function keepsConstraints(fit: FrameSolution, frame: FrameInput, roots: readonly JointId[]): boolean {
  return !frame.pins?.some((p, j) => p && !roots.includes(j)) && !frame.flips?.some((f, s) => f && fit.pose.flips[s] !== f);
}

/**
 * `result`, solved from the drawing with `errors`' limbs shortened, reported against `frames` as
 * drawn: residuals against them, and each such limb's proportion error with the one the walk
 * found on top of it (if any).
 */
function asDrawn(problem: SolveProblem, frames: FrameInput[], result: AutoResult, errors: ProportionError[]): AutoResult {
  const walked = new Map(result.proportionErrors.map((e) => [e.segment, e.factor]));
  const proportionErrors = [
    ...errors.map(({ segment, factor }) => ({ segment, factor: factor * (walked.get(segment) ?? 1) })),
    ...result.proportionErrors.filter((e) => !errors.some((err) => err.segment === e.segment)),
  ];
  const frameSolutions = result.frames.map((s, t) => ({ ...s, residualPx: residualPx(problem.camera, s.pose.positions, frames[t].targets) }));
  return { ...result, frames: frameSolutions, proportionErrors };
}

/**
 * `result`, solved for the drawings of `holds` (one per run of frames showing the same drawing,
 * see `sameDrawing`), for every frame: each frame of a run gets the pose and diagnostics of the
 * run's drawing. A drawing held is a pose held, and the drawings are solved at the rate they come
 * (a flipbook on twos at 24 fps is 12 drawings a second), as the app solves a project's. Solving
 * the sequence as shown, frame by frame, read a hold's staircase as jerky motion or noise: mocap
 * clips drawn on twos came out 65 mm off at 5% noise (median) against 47 solved so, and exact ones
 * 12.4 mm against 1.7.
 *
 * A drawing is solved with the constraints all its frames give it ({@link sharedDrawing}); a
 * frame given others is fitted to them alone, from the drawing's pose. As a drawing of its own, a
 * flip on one frame of a hold changed the choices of the whole sequence: QA's walk, its root free,
 * moved 0.17-0.38 m far from the hold.
 */
function heldPoses(problem: SolveProblem, frames: FrameInput[], drawings: FrameInput[], result: AutoResult, { keys, keyOf }: Holds): AutoResult {
  if (keys.length === keyOf.length) return { ...result, drawings: keys };
  const spread = <T>(perDrawing: T[], copy: (x: T) => T) => Array.from(keyOf, (k) => copy(perDrawing[k]));
  const solved = spread(result.frames, heldCopy);
  const diagnostics = spread(result.diagnostics, (d) => d);
  keyOf.forEach((k, t) => {
    const frame = frames[t];
    if (repeatsFrame(drawings[k], frame)) return;
    solved[t] = refitFromPins(problem, frame, [solved[t].pose], refineFrame(problem, frame, solved[t], { neverWorse: false }));
    diagnostics[t] = { ...diagnostics[t], flips: diagnostics[t].flips.map((f) => (frame.flips?.[f.segment] ? { ...f, automatic: false } : f)) };
  });
  return {
    ...result,
    frames: solved,
    diagnostics,
    ...(result.unrefined ? { unrefined: spread(result.unrefined, heldCopy) } : {}),
    ...(result.drawingScale ? { drawingScale: { ...result.drawingScale, scale: Float64Array.from(keyOf, (k) => result.drawingScale!.scale[k]) } } : {}),
    drawings: keys,
  };
}

/** A {@link heldPoses} result back at its drawings, as their solve gave it (for a `reuse`). */
function atDrawings(result: AutoResult): AutoResult {
  const at = <T>(perFrame: T[]) => result.drawings!.map((t) => perFrame[t]);
  return { ...result, frames: at(result.frames), diagnostics: at(result.diagnostics), ...(result.unrefined ? { unrefined: at(result.unrefined) } : {}) };
}

/**
 * The tree walk of {@link solveAuto} (steps 1-4 and the finishing refine), with the tree, the
 * rigid units, for a `reuse` the joints it solved again, and the drawing's exemplar match (made
 * here unless given: see {@link matchExemplars}).
 */
function walkSequence(problem: SolveProblem, frames: FrameInput[], opts: DrawingOptions, reading: DrawingReading, match: ExemplarMatch | null = null): Walk {
  const walked = walkOrGiveUp(problem, frames, opts, reading, match, false);
  if ('gaveUp' in walked) throw new Error('walkSequence: a walk not on trial gave up');
  return walked;
}

/**
 * {@link walkSequence}, which `onTrial` (the reading taken as exact to be tried: {@link fittedExactly})
 * gives up at the first limb out of proportion or drawn too long in more frames than an exact
 * drawing shows ({@link TRIAL_MISSES}).
 */
function walkOrGiveUp(
  problem: SolveProblem,
  frames: FrameInput[],
  opts: DrawingOptions,
  { walk, exact: drawingExact }: DrawingReading,
  match: ExemplarMatch | null,
  onTrial: boolean,
): Walk | GaveUp {
  const { skeleton, camera } = problem;
  const T = frames.length;
  // The walk places every joint but the parts' roots, which stay where the start has them. A
  // root pinned or plane-locked throughout is placed by that. A free one starts at the depth the
  // first drawing's size says, not the rest pose's, and in the other frames moves with the
  // drawing's size, or it would keep the first frame's depth while the figure walks towards the
  // camera (see freeRoot.ts). On an exact drawing each frame then fits it (refine), as it fits a
  // plane-locked root in the frames where that is undrawn (rootUnplaced). A rough
  // drawing's frames cannot: their fitted depth wanders off (every third clip at 5%, the root
  // free, medians: 211 mm against 134 with the size's depth alone). That fit reads the animator's
  // flips, so a re-solve after a flip cannot keep the last one.
  const roots = walk.tree.roots;
  const scaleKnown = scaleKnownParts(problem, roots, frames);
  const freeRoot = roots.some((r) => !scaleKnown[problem.topology.part[r]]);
  const fitRoot = drawingExact && rootUnplaced(problem, roots, frames);
  const lockedFit = fitRoot && roots.every((r) => skeleton.joints[r].lock);
  const reuse = opts.reuse && opts.reuse.result.frames.length === T && !fitRoot ? opts.reuse : null;
  const start = freeRoot && T ? freeRootStart(problem, frames[0], roots) : undefined;
  const baseline: FrameSolution[] = reuse ? (reuse.result.unrefined ?? reuse.result.frames) : fitRoot ? fitFreeRoots(problem, frames, roots, start ?? restFrame(problem), opts.fps) : [];
  if (!reuse && !fitRoot) solveFrames(problem, start ? frames.map((f) => withRootPinsOnly(f, roots)) : frames, 'greedy', (s) => baseline.push(s), start);
  const positions = baseline.map((s) => s.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]));
  if (start && !fitRoot) {
    const depths = freeRootDepths(problem, frames, roots, start.pose.positions, opts.fps);
    positions.forEach((pts, t) => placeFreeRoots(problem, roots, depths, pts, frames[t], t));
  }
  const diagnostics: AutoFrameDiagnostics[] = frames.map(() => ({ flips: [], drawnTooLong: [] }));
  const proportionErrors: ProportionError[] = [];
  const rest = restFrame(problem).pose.positions;
  const priorsBySegment = new Map<SegmentId, PosePrior[]>();
  for (const prior of opts.priors) priorsBySegment.set(priorSegment(prior), [...(priorsBySegment.get(priorSegment(prior)) ?? []), prior]);
  const targets = frames.map((f) => f.targets);
  // Whole-pose exemplars settle what a rough drawing leaves open; an exact one is its own better
  // judge, and they only break its ties (see chooseSigns).
  const hips = opts.exemplars?.joints.hips;
  if (!match && opts.exemplars && hips !== undefined) {
    const roots = positions.map((p) => p[hips]);
    const earlier = reuse?.result.exemplarMatch;
    match = earlier && matchedAt(earlier, roots) ? earlier : matchExemplars(camera, opts.exemplars, rest, roots, targets, opts.fps);
  }
  const bipedName = new Map<JointId, BipedJoint>();
  for (const [name, j] of Object.entries(opts.exemplars?.joints ?? {})) if (j !== undefined) bipedName.set(j, name as BipedJoint);
  const placed = new Uint8Array(skeleton.joints.length);
  for (const r of walk.tree.roots) placed[r] = 1;
  const progress = progressCounter(opts.onProgress, T * ((reuse ? 0 : 1) + skeleton.joints.length - walk.tree.roots.length + 1));
  if (!reuse) progress.add(T);

  const units = rigidUnits(walk.tree, skeleton, opts.rigidGroups);
  const followers = boneFollowers(walk.tree, skeleton, units, rest);
  const affected = reuse ? withFollowers(walk.tree, subtreesBelow(walk.tree, skeleton, reuse.segments, units), followers) : null;
  // The earlier flip diagnostics by frame and segment, so each kept segment copies its own at once.
  const earlierFlips = reuse?.result.diagnostics.map((d) => {
    const bySegment: (FlipDiagnostic | undefined)[] = new Array(skeleton.segments.length);
    for (const f of d.flips) bySegment[f.segment] = f;
    return bySegment;
  });
  const done = (c: JointId) => {
    placed[c] = 1;
    progress.add(T);
  };
  for (const c of followerOrder(walk.tree.order, followers)) {
    if (walk.tree.parent[c] < 0 || placed[c]) continue;
    const unit = units.get(c);
    const members = unit?.members ?? [c];
    if (reuse && affected && !affected[c]) {
      for (const m of members) {
        const s = walk.tree.parentSegment[m];
        reuse.result.diagnostics.forEach((earlier, t) => {
          const flip = earlierFlips![t][s];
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
      // Under an orthographic camera a free root's depth changes no drawn length.
      const scaleShown = camera.camera.projection === 'orthographic' || scaleKnown[problem.topology.part[m]] === 1;
      const track = trackSegment(problem, frames, baseline, positions, s, p, m, opts, drawingExact, scaleShown);
      if (onTrial && (track.factor !== 1 || track.tooLong.length > TRIAL_MISSES * T)) return { gaveUp: true, match };
      if (track.factor !== 1) proportionErrors.push({ segment: s, factor: track.factor });
      for (const t of track.tooLong) diagnostics[t].drawnTooLong.push(s);
      track.priors = (priorsBySegment.get(s) ?? []).filter((prior) => priorJoints(skeleton, prior, p).every((j) => placed[j]));
      track.hingesBelow = hingesBelow(skeleton, opts.priors, s, m, placed);
      track.bodyFrame = appendageFrame(walk.tree, skeleton, units, rest, p, m);
      const span = match && bipedSpan(walk.tree, bipedName, p, m);
      if (match && span) track.exemplarAway = exemplarAwayShares(camera, match, span[0], span[1]);
      tracks.push(track);
    }
    if (!tracks.length) continue;
    // Only exact tracks read what their children carry (see chooseSigns), and only where the
    // drawing's scale is known: the check reads a limb out of reach by half a per cent, and a free
    // root's depth a few per cent off puts limbs out of reach in every frame.
    const carried = tracks.some((track) => track.residual === 0) && scaleKnown[problem.topology.part[c]] ? tracks.map((track) => carriedLimbs(walk.tree, skeleton, track.child)) : null;
    const rigid = unit ? { anchors: unit.anchors, atRoot: walk.tree.parent[tracks[0].parent] < 0 } : null;
    const leader = followers.get(c);
    const { signs, margins } =
      leader !== undefined ? followSigns(tracks[0], leader, positions) : chooseSigns(problem, tracks, { rest, positions, rigid, carried, targets, times: opts.times });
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

  const floor = lengthFloor(problem);
  // Too few frames for a third difference's noise reading: the drawing's noise cannot be told.
  const tooShortToTell = T < MIN_DIFFERENCES + 3;
  const solutions = frames.map((frame, t): FrameSolution => {
    const walked = positions[t];
    const walkedFlips = poseFlips(problem, walked, frame.flips, baseline[t].pose.flips);
    const pts = frame.pins ? pinnedSides(problem, walk.tree, { positions: walked, flips: walkedFlips }, frame) : walked;
    const flips = pts === walked ? walkedFlips : poseFlips(problem, pts, frame.flips, baseline[t].pose.flips);
    let solution: FrameSolution = {
      pose: { positions: pts, flips },
      residualPx: residualPx(camera, pts, frame.targets),
      strained: strainedSegments(skeleton, pts, floor),
      depthKeptAt: depthUnheld(problem, frame, baseline[t].depthKeptAt),
    };
    // An exact drawing's frame fitted with a free root fits at the farthest depth its fit's flips
    // allow; with the walk's own signs it may fit farther still (moved out there: all 116 exact
    // runs with the root free, median 89 → 81 mm), or not at all (a limb out of reach: 5 px on a
    // walk), and is then fitted again from where the walk put it. A frame pinned beyond its root
    // is fitted again too, its limbs first turned towards the pins (pinnedSides): the pins and the
    // drawing are both exact, and a refine held near the walk's pose stayed up to 4.6 px off.
    if (fitRoot) solution = farthestFit(problem, roots, solution, frame, Math.min(solution.residualPx, baseline[t].residualPx));
    const refitPx = REFIT_SHARE * smallestDrawn(problem, frame);
    const offDrawing = fitRoot && (solution.residualPx > refitPx || !!frame.pins?.some((p, j) => p && !roots.includes(j)));
    if (solution.strained.length || walk.needsRefine(frame) || offDrawing || locksBroken(problem, pts) || flipsBroken(problem, frame, solution.pose.positions).length) {
      const sided = solution;
      solution = refineFrame(problem, frame, solution, { proximal: offDrawing ? REFIT_PROXIMAL : 1e-2, neverWorse: false });
      // On an exact drawing, or one too short to tell, a refit that starts with a limb across from
      // its flip (the walk's side, then a pin's pull) can only hold it in the picture plane: 14 px
      // off where the asked side fits exactly (12 px in a two-frame drawing). Not for pins alone:
      // there the frame's own fits meet the drawing closer but the 3D worse (a walk, its ankle
      // pinned every third frame: 16.1 mm, 12.6 without the pins).
      if (solution.strained.length || ((drawingExact || tooShortToTell) && frame.flips && solution.residualPx > refitPx)) solution = fitAgain(problem, frame, baseline[t], solution);
      // A refit that misses the drawing by more than the walk's pose did may have been dragged off
      // it by a pin the walk's figure is far from (its root 0.2 m deeper than the pin says, the
      // depth read off the drawn size, or fitted where the drawing alone leaves it open), into a
      // local minimum no pull towards the walk changes (12.9 px off at proximal 1e-2 and at 1e-8);
      // pinnedSides, keeping the root where the walk put it, cannot bring the pin nearer. Such a
      // frame is fitted again from a placement at its pins, as refine starts, on each of three
      // sides, as each wins somewhere: those pinnedSides turned, the walk's own, the frame's own
      // fit's (QA16's 60 random trees, exact, true pins: a pinned frame over 1 px further off than
      // refine's in 10 runs, 3 now, 4-5 with one of them alone). The fit is kept where it meets
      // the drawing at least twice as close: a rough drawing's walk lies on every drawn ray, so
      // any refit meeting a true pin misses it by the noise, and a closer fit merely fits the
      // noise (random 8-joint trees, 2 px noise, true pins: with any closer fit kept 5 runs of 60
      // came out over 10% further off, 23.6 → 111.6 mm at worst; none so). Each start has the
      // limbs off the pins' paths on the walk's sides, which the pins say nothing of (an exact
      // 8-joint tree: 1.8 → 17.8 mm from the frame's own sides below the pin, 0.24 px closer).
      if (solution.residualPx > sided.residualPx + refitPx && frame.pins?.some((p, j) => p && !roots.includes(j))) {
        const walkedPose = { positions: walked, flips: poseFlips(problem, walked, frame.flips, baseline[t].pose.flips) };
        const again = refitFromPins(problem, frame, [sided.pose, walkedPose, baseline[t].pose], solution, offPinPaths(walk.tree, frame, sided.pose.flips));
        if (again.residualPx < solution.residualPx / 2) solution = again;
      }
    }
    // Where every root is plane-locked, the frame fitted alone meets the drawing; a walk that,
    // refitted, still misses it by more took a limb's wrong side, one that leaves a limb it carries
    // out of reach (a chain whose locked centre is undrawn in some frames: 2.0 px off where refine's
    // fit was not), and the frame keeps the fit, where that has no pins beyond the roots or explicit
    // flips to miss (it keeps neither). Not for a free root, whose frames the farthest fit places:
    // the fit's sides there cost the exact runs with the root free 22.8 → 23.5 presses per 100 frames.
    if (lockedFit && solution.residualPx > baseline[t].residualPx + refitPx && keepsConstraints(baseline[t], frame, roots)) solution = baseline[t];
    progress.add(1, t % PROGRESS_FRAMES !== PROGRESS_FRAMES - 1 && t !== T - 1);
    return solution;
  });
  progress.finish();
  const result: AutoResult = { frames: solutions, diagnostics, proportionErrors };
  if (match) result.exemplarMatch = match;
  return { result, tree: walk.tree, units, affected, match };
}

/**
 * The biped limb a segment from `parent` to `child` lies along, for its exemplars' votes: from the
 * nearest biped point at or above the parent to the nearest at or below the child — a rig's
 * lower back, between the hips and the spine, or its collar bone, leading to the shoulder, votes
 * as the biped's limb through it. Null where the nearest below are several (a chest bone below
 * the neck and both shoulders) or the two are one. Rough drawings, every third clip, means: 5%
 * 52.5 → 51.4 mm, 10% 69.8 → 67.7, the hand model 74.5 → 72.2, against the segments between
 * two biped points alone.
 */
function bipedSpan(tree: SpanningTree, bipedName: Map<JointId, BipedJoint>, parent: JointId, child: JointId): [BipedJoint, BipedJoint] | null {
  let from: BipedJoint | undefined;
  for (let j = parent; !from && j >= 0; j = tree.parent[j]) from = bipedName.get(j);
  let to: BipedJoint | undefined;
  for (let level = [child]; !to && level.length; level = level.flatMap((j) => tree.children[j])) {
    const named = level.filter((j) => bipedName.has(j));
    if (named.length > 1) return null;
    if (named.length) to = bipedName.get(named[0]);
  }
  return from && to && from !== to ? [from, to] : null;
}

/**
 * The sequence refinement's options from auto's: its prior on joint accelerations scales with the
 * tracks' angular acceleration, at the ratio of the two defaults (15 to 60: the refinement weighs
 * every joint's 3D acceleration against the drawing with a Cauchy loss, where a track smooths one
 * limb's depth; see {@link SequenceRefineOptions}).
 */
const refineOptions = (opts: AutoOptions): Partial<SequenceRefineOptions> => ({
  fps: opts.fps,
  angularAcceleration: opts.angularAcceleration * (SEQUENCE_REFINE_DEFAULTS.angularAcceleration / AUTO_DEFAULTS.angularAcceleration),
});

/** The refinement's share of the progress bar, in passes of one frame: all its passes at their most. */
const refineUnits = (T: number) => T * (SEQUENCE_REFINE_DEFAULTS.segmentSweeps + SEQUENCE_REFINE_DEFAULTS.sweeps);

/**
 * A stage's progress, reported as the part [from, from + span] of the whole: its own done/total
 * scaled into the span and rounded to whole units (monotone, and its end is the span's end).
 */
function stageProgress(onProgress: ((done: number, total: number) => void) | null, from: number, span: number, whole: number) {
  return onProgress && ((done: number, total: number) => onProgress(from + (total > 0 ? Math.round((span * done) / total) : span), whole));
}

/**
 * `solution` (a frame refitted from the walk's pose) or, closer to the drawing and keeping every
 * length, the frame fitted from its own start or from a greedy placement at its pins and flips
 * (as refine starts it). A pin far from where the walk put the figure (metres off, or behind the
 * camera) is more than a refit from the walk travels: it came back with every length bent.
 */
function fitAgain(problem: SolveProblem, frame: FrameInput, start: FrameSolution, solution: FrameSolution): FrameSolution {
  // The start need not meet the pins, so it may not come back as it is (neverWorse).
  const again = refineFrame(problem, frame, start, { neverWorse: false });
  return refitFromPins(problem, frame, [start.pose], fitsBetter(again, solution) ? again : solution);
}

/**
 * `solution` or, closer to the drawing and keeping every length, `frame` fitted from a greedy
 * placement at its pins and flips with the other limbs on the sides of one of `starts` (as refine
 * starts it: every pinned joint on its pin, so the fit may come back as it is), or of `kept`
 * where that gives one.
 */
function refitFromPins(problem: SolveProblem, frame: FrameInput, starts: Pose[], solution: FrameSolution, kept: readonly (Flip | undefined)[] = []): FrameSolution {
  let best = solution;
  const tried: Flip[][] = [];
  for (const pose of starts) {
    const flips = pose.flips.map((f, s) => kept[s] ?? f);
    // The same sides place every drawn joint the same.
    if (tried.some((earlier) => earlier.every((f, s) => f === flips[s]))) continue;
    tried.push(flips);
    const again = refineFrame(problem, frame, greedyFrame(problem, { pose: { positions: pose.positions, flips }, targets: [] }, frame));
    if (fitsBetter(again, best)) best = again;
  }
  return best;
}

/** `sides`, but for the limbs on `tree`'s paths from the roots to `frame`'s pins, which those decide (undefined). */
function offPinPaths(tree: SpanningTree, frame: FrameInput, sides: readonly Flip[]): (Flip | undefined)[] {
  const kept: (Flip | undefined)[] = [...sides];
  frame.pins?.forEach((pin, j) => {
    for (let k = j; pin && tree.parent[k] >= 0; k = tree.parent[k]) kept[tree.parentSegment[k]] = undefined;
  });
  return kept;
}

/** Whether `again` keeps every length and, where `best` does too, misses the drawing by less. */
const fitsBetter = (again: FrameSolution, best: FrameSolution) => !again.strained.length && (best.strained.length > 0 || again.residualPx < best.residualPx);

/**
 * How far (RMS pixels, as a share of the smallest figure's drawn size: {@link drawnExtentsPx}) a
 * frame of an exact drawing with a free root may miss the drawing before it is refined: 0.1 px on
 * the accuracy bench's figures (270 px across, median), as it was in pixels.
 */
const REFIT_SHARE = 4e-4;

/** The drawn size (pixels) of the smallest part drawn in `frame`, 0 where none is ({@link drawnExtentsPx}). */
function smallestDrawn(problem: SolveProblem, frame: FrameInput): number {
  const drawn = drawnExtentsPx(problem, frame.targets).filter((e) => e > 0);
  return drawn.length ? Math.min(...drawn) : 0;
}

/**
 * The refine's pull towards where the walk put such a frame: weak, since the drawing is exact and
 * the fit should land on it. At 1e-2, as for the other frames refined, frames stayed up to 3 px
 * off; all 116 exact runs with the root free, median 79.5 → 76.0 mm (51 runs better by over 1 mm,
 * 9 worse), the QA walk without flips worst frame 3.1 → 0.65 px.
 */
const REFIT_PROXIMAL = 1e-4;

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
 * `solveAuto` with the drawing scale estimated from a first solve (its depths convert drawn
 * pixels to lengths) and, where the estimate is applied, a second solve of the drawings with each
 * frame's scale divided out. Residuals are reported against the drawings as drawn.
 */
function solveWithDrawingScale(problem: SolveProblem, frames: FrameInput[], opts: DrawingOptions): AutoResult {
  // The first solve only lends its depths, so it skips the refinement; a drawing found unscaled
  // gets it afterwards, exactly as without this stage.
  // Progress: the first solve (its walk, W units), then a second solve or the refinement, given
  // the span a second solve would take (W + the refinement's share), so the bar runs once.
  const report = opts.onProgress;
  const refining = opts.refineSequence ? refineUnits(frames.length) : 0;
  let walking = 0;
  const onFirst = report && ((done: number, total: number) => report(done, 2 * (walking = total) + refining));
  const first = solveDrawings(problem, frames, { ...opts, drawingScale: false, refineSequence: false, onProgress: onFirst });
  const whole = 2 * walking + refining;
  const rest = stageProgress(report, walking, walking + refining, whole);
  const estimate = estimateDrawingScale(problem, frames, first.frames.map((f) => f.pose.positions));
  if (!estimate.applied) {
    if (!opts.refineSequence) {
      rest?.(1, 1);
      return { ...first, drawingScale: estimate };
    }
    const refined = refineSequence(problem, frames, first.frames, { ...refineOptions(opts), onProgress: rest }).frames;
    return { ...first, frames: refined, drawingScale: estimate, unrefined: first.frames };
  }
  const second = solveDrawings(problem, rescaleDrawing(problem, frames, estimate.scale), { ...opts, drawingScale: false, reuse: null, onProgress: rest });
  const solved = second.frames.map((s, t) => ({ ...s, residualPx: residualPx(problem.camera, s.pose.positions, frames[t].targets) }));
  return { ...second, frames: solved, drawingScale: estimate };
}
