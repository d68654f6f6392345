import { pixelRay, pixelsPerUnit, projectPoint, toCameraSpace, type CameraFrame } from '../camera/camera.ts';
import { distance, dot, sub, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import type { Flip } from '../skeleton/pose.ts';
import { planeDistance } from '../skeleton/mirror.ts';
import type { JointId, SegmentId, Skeleton } from '../skeleton/skeleton.ts';
import { flipOf, segmentDepth, TANGENT_RELATIVE } from './convertLine.ts';
import type { FrameInput, SolveProblem, StrainedSegment } from './problem.ts';

/** Relative length error above which a segment counts as strained. */
export const STRAIN_TOLERANCE = 1e-9;

/**
 * Pixel distance between a joint's projection and its drawn point. A perspective point at or
 * behind the eye has no image; it counts as the image diagonal, so residuals stay finite.
 */
export function pixelError(camera: CameraFrame, p: WorldPoint, target: PixelPoint): number {
  const q = projectPoint(camera, p);
  if (!q) return Math.hypot(camera.camera.width, camera.camera.height);
  return Math.hypot(q[0] - target[0], q[1] - target[1]);
}

/** RMS pixel distance over the drawn joints (0 when none is drawn). */
export function residualPx(camera: CameraFrame, positions: WorldPoint[], targets: (PixelPoint | undefined)[]): number {
  let sum = 0;
  let count = 0;
  for (let i = 0; i < positions.length; i++) {
    const t = targets[i];
    if (!t) continue;
    const e = pixelError(camera, positions[i], t);
    sum += e * e;
    count++;
  }
  return count ? Math.sqrt(sum / count) : 0;
}

/**
 * How far a segment's length may drift before it counts as strained: {@link STRAIN_TOLERANCE} of
 * its length, but never below what doubles can resolve at its ends' coordinates (a 0.3 µm limb
 * 10 km from the origin cannot be exact to 1e-9 of itself) nor below `floor`, the scene's
 * smallest meaningful length.
 */
export function lengthTolerance(length: number, a: WorldPoint, b: WorldPoint, floor: number): number {
  const magnitude = Math.max(Math.abs(a[0]), Math.abs(a[1]), Math.abs(a[2]), Math.abs(b[0]), Math.abs(b[1]), Math.abs(b[2]));
  return Math.max(STRAIN_TOLERANCE * length, 1e-13 * magnitude, floor);
}

/** Segments whose current length differs from the rest length by more than {@link lengthTolerance}. */
export function strainedSegments(skeleton: Skeleton, positions: WorldPoint[], floor: number): StrainedSegment[] {
  const out: StrainedSegment[] = [];
  skeleton.segments.forEach((seg, s) => {
    const a = positions[seg.a];
    const b = positions[seg.b];
    const l = distance(a, b);
    if (Math.abs(l - seg.length) > lengthTolerance(seg.length, a, b, floor)) out.push({ segment: s, length: l });
  });
  return out;
}

/** How much (a share of its length) further than its length a segment's drawn end may pass from its other end before it counts as drawn too long. */
const TOO_LONG_SLACK = 1e-3;
/**
 * ...and by how many pixels at the segment's depth, at least: the demo drawn exactly, solved,
 * meets every drawn point within 0.06 px, yet its 11 cm neck passed its length by 0.13% in two
 * frames, and the solve's message said a limb was drawn too long there.
 */
const TOO_LONG_PX = 0.5;

/**
 * Segments drawn longer than they can be seen from where `positions` puts them: the viewing ray
 * through one end's drawn point passes the other end, as posed, farther off than the segment is
 * long (by more than {@link TOO_LONG_SLACK} of it and {@link TOO_LONG_PX} pixels), so no pose of
 * that end reaches its drawing. What a stored pose says of its drawing, as the conversion's
 * `too-long` does while a node is dragged.
 */
export function drawnTooLong(problem: SolveProblem, positions: WorldPoint[], targets: (PixelPoint | undefined)[]): SegmentId[] {
  const out: SegmentId[] = [];
  const { camera } = problem;
  problem.skeleton.segments.forEach((seg, s) => {
    const reach = seg.length * (1 + TOO_LONG_SLACK);
    const misses = (from: WorldPoint, drawn: PixelPoint | undefined) => {
      if (!drawn) return false;
      const ray = pixelRay(camera, drawn);
      const v = sub(from, ray.origin);
      const along = dot(v, ray.direction);
      const off = Math.sqrt(Math.max(0, dot(v, v) - along * along));
      if (!(off > reach)) return false;
      // Pixels per scene unit where the ray passes the placed end.
      const perUnit = pixelsPerUnit(camera, Math.max(toCameraSpace(camera, from)[2], 1e-12));
      return (off - seg.length) * perUnit > TOO_LONG_PX;
    };
    if (misses(positions[seg.a], targets[seg.b]) || misses(positions[seg.b], targets[seg.a])) out.push(s);
  });
  return out;
}

/** A length scale for tolerances: the camera's distance to its target. */
export function sceneScale(problem: SolveProblem): number {
  const c = problem.camera.camera;
  return Math.max(Math.hypot(c.target[0] - c.position[0], c.target[1] - c.position[1], c.target[2] - c.position[2]), 1e-9);
}

/**
 * Whether a plane-locked joint lies off its plane by more than {@link STRAIN_TOLERANCE} of the
 * scene's scale: a start that does (an undrawn locked joint carried along with its neighbours)
 * is not one a solve may fall back to.
 */
export function locksBroken(problem: SolveProblem, positions: WorldPoint[]): boolean {
  const tol = STRAIN_TOLERANCE * sceneScale(problem);
  return problem.skeleton.joints.some((j, i) => j.lock && Math.abs(planeDistance(j.lock, positions[i])) > tol);
}

/**
 * The segments whose flip the animator fixed in `frame` and the pose contradicts by more than
 * rounding ({@link TANGENT_RELATIVE} of a length: in the picture plane a limb is on either side).
 */
export function flipsBroken(problem: SolveProblem, frame: FrameInput, positions: WorldPoint[]): SegmentId[] {
  const out: SegmentId[] = [];
  problem.skeleton.segments.forEach((seg, s) => {
    const fixed = frame.flips?.[s];
    if (!fixed || !(seg.length > 0)) return;
    const state = flipOf(problem.camera, positions[seg.a], positions[seg.b], TANGENT_RELATIVE * seg.length);
    if (state && state !== fixed) out.push(s);
  });
  return out;
}

/**
 * Of the joints whose part had no anchor at the start (`depthKeptAt`), those of parts with neither
 * a plane-locked joint nor a pin in `frame`: the solve keeps a lock as a constraint, drawn or not,
 * and its plane holds the part's depth (assumed not seen edge-on); a pin on any joint holds it
 * too. The starts anchor less: greedy only a drawn lock, and auto's walk starts from the root's
 * pins alone, so a wrist pinned in every third frame of a free figure was warned of in all of them.
 */
export function depthUnheld(problem: SolveProblem, frame: FrameInput, depthKeptAt: readonly JointId[]): JointId[] {
  const { skeleton, topology } = problem;
  const holds = (j: JointId, part: number) => topology.part[j] === part && (!!skeleton.joints[j].lock || !!frame.pins?.[j]);
  return depthKeptAt.filter((c) => !skeleton.joints.some((_, j) => holds(j, topology.part[c])));
}

/**
 * The segments whose flip the animator fixed in `frame` and that lie in the picture plane to
 * within rounding ({@link TANGENT_RELATIVE} of a length): where a solve holds a limb its flip
 * would have it cross (see `refineFrame`), or where the limb is drawn at or beyond its length.
 */
export function flipsInPlane(problem: SolveProblem, frame: FrameInput, positions: WorldPoint[]): SegmentId[] {
  const out: SegmentId[] = [];
  problem.skeleton.segments.forEach((seg, s) => {
    if (frame.flips?.[s] && Math.abs(segmentDepth(problem.camera, positions[seg.a], positions[seg.b])) <= TANGENT_RELATIVE * seg.length) out.push(s);
  });
  return out;
}

/** Lengths (scene units) below this are zero for the solver: far below any drawable limb. */
export function lengthFloor(problem: SolveProblem): number {
  return 1e-12 * sceneScale(problem);
}

/** Depth (scene units) below which a segment counts as lying in the screen plane, its flip unchanged. */
export function flipTolerance(problem: SolveProblem): number {
  return 1e-12 * sceneScale(problem);
}

/**
 * Every segment's toward/away state in a solved pose: what its geometry says ({@link flipOf}),
 * but where the animator fixed it (`fixed`) and the segment lies in the picture plane to within
 * rounding ({@link TANGENT_RELATIVE} of its length: a limb drawn at or beyond its full length is
 * placed there), the state they fixed, which no depth contradicts. Where neither says, `fallback`'s.
 */
export function poseFlips(problem: SolveProblem, positions: WorldPoint[], fixed: readonly (Flip | undefined)[] | undefined, fallback: readonly Flip[]): Flip[] {
  const tol = flipTolerance(problem);
  return problem.skeleton.segments.map((seg, s) => {
    const chosen = fixed?.[s];
    if (chosen && Math.abs(segmentDepth(problem.camera, positions[seg.a], positions[seg.b])) <= TANGENT_RELATIVE * seg.length) return chosen;
    return flipOf(problem.camera, positions[seg.a], positions[seg.b], tol) ?? chosen ?? fallback[s];
  });
}
