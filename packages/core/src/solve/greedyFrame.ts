import { pixelRay, projectPoint, toCameraSpace, type Ray } from '../camera/camera.ts';
import { add, addScaled, dot, sub, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import { oppositeFlip, type Flip } from '../skeleton/pose.ts';
import { projectOntoPlane, rayPlane } from '../skeleton/mirror.ts';
import { otherEnd, type JointId, type Plane, type Segment } from '../skeleton/skeleton.ts';
import { convertLine, flipOf, type ConvertKind } from './convertLine.ts';
import { flipTolerance, lengthFloor, poseFlips, residualPx, strainedSegments } from './frameDiagnostics.ts';
import type { FrameInput, FrameSolution, PreviousFrame, SolveProblem } from './problem.ts';

/** Drawn points closer than this (pixels) to the previous frame's count as unmoved. */
export const UNMOVED_PX = 1e-6;

/** How each segment's free end was placed in a greedy pass (`null`: both ends placed otherwise). */
export interface GreedyDetail {
  placedBy: (ConvertKind | 'rigid' | null)[];
  /** Depth gap between the two roots per segment, in scene units (0 if not converted). */
  rootGap: number[];
}

/**
 * The thesis' InstantConversion: poses the skeleton from the previous pose and this frame's drawing.
 *
 * 1. Anchors: pinned joints go to their pin; plane-locked drawn joints to where their ray meets the
 *    plane; drawn joints that did not move in 2D keep their 3D position. A part with no anchor keeps
 *    the depth of its central joint from the previous frame (reported in `depthKeptAt`).
 * 2. Breadth-first from the anchors, each segment with one placed end places the other with
 *    {@link convertLine}, choosing the root by the frame's explicit flip or the inherited one
 *    (the other root where that one is behind a perspective camera's eye and the other is not).
 *    An undrawn end is carried rigidly (its previous offset from the placed end).
 * 3. Segments whose ends were both placed independently keep what they got and are reported as strained.
 */
export function greedyFrame(problem: SolveProblem, previous: PreviousFrame, frame: FrameInput): FrameSolution & GreedyDetail {
  const { skeleton, topology, camera } = problem;
  const n = skeleton.joints.length;
  const prevPos = previous.pose.positions;
  const positions: WorldPoint[] = new Array(n);
  const placed = new Array<boolean>(n).fill(false);
  const rays: (Ray | undefined)[] = frame.targets.map((t) => (t ? pixelRay(camera, t) : undefined));
  const queue: JointId[] = [];
  const place = (j: JointId, p: WorldPoint) => {
    positions[j] = p;
    placed[j] = true;
    queue.push(j);
  };

  for (let j = 0; j < n; j++) {
    const pin = frame.pins?.[j];
    const ray = rays[j];
    const lock = skeleton.joints[j].lock;
    if (pin) place(j, [pin[0], pin[1], pin[2]]);
    else if (lock && ray) place(j, rayPlaneOrNearest(ray, lock, prevPos[j]));
    else if (ray && unmoved(frame.targets[j]!, previous.targets[j])) place(j, [prevPos[j][0], prevPos[j][1], prevPos[j][2]]);
  }

  const depthKeptAt: JointId[] = [];
  const partAnchored = new Array<boolean>(topology.partCount).fill(false);
  for (const j of queue) partAnchored[topology.part[j]] = true;
  for (let p = 0; p < topology.partCount; p++) {
    if (partAnchored[p]) continue;
    const c = topology.partCenter[p];
    const ray = rays[c];
    depthKeptAt.push(c);
    place(c, ray ? pointAtDepth(problem, ray, prevPos[c]) : [prevPos[c][0], prevPos[c][1], prevPos[c][2]]);
  }

  const tol = flipTolerance(problem);
  const m = skeleton.segments.length;
  const placedBy: GreedyDetail['placedBy'] = new Array(m).fill(null);
  const rootGap = new Array<number>(m).fill(0);
  const flips: Flip[] = skeleton.segments.map((_, s) => frame.flips?.[s] ?? previous.pose.flips[s]);
  for (let qi = 0; qi < queue.length; qi++) {
    const j = queue[qi];
    for (const s of topology.jointSegments[j]) {
      const seg = skeleton.segments[s];
      const o = otherEnd(seg, j);
      if (placed[o]) continue;
      const ray = rays[o];
      if (!ray) {
        place(o, add(positions[j], sub(prevPos[o], prevPos[j])));
        placedBy[s] = 'rigid';
        continue;
      }
      let end = placeEnd(problem, seg, j, positions[j], ray, flips[s], tol);
      // A perspective ray is a half-line from the eye: a root behind the eye is no place the
      // drawing shows, so where the other root is in front that one is taken, the flip not kept
      // (a figure that a long shin pulled to the lens, its toe placed behind the camera: 505 px).
      if (!projectPoint(camera, end.point)) {
        const other = placeEnd(problem, seg, j, positions[j], ray, oppositeFlip(flips[s]), tol);
        if (projectPoint(camera, other.point)) end = other;
      }
      place(o, end.point);
      placedBy[s] = end.kind;
      rootGap[s] = end.rootGap;
    }
  }

  return {
    pose: { positions, flips: poseFlips(problem, positions, frame.flips, flips) },
    residualPx: residualPx(camera, positions, frame.targets),
    strained: strainedSegments(skeleton, positions, lengthFloor(problem)),
    depthKeptAt,
    placedBy,
    rootGap,
  };
}

/**
 * Where `seg`'s end other than `j` (placed at `from`) goes on `ray` at `flip`. A function, not a
 * closure made per segment: tsx, which runs the CLI and the bench, names each closure as it is
 * made, and that naming was 4% of an `auto` solve.
 */
function placeEnd(problem: SolveProblem, seg: Segment, j: JointId, from: WorldPoint, ray: Ray, flip: Flip, tol: number) {
  return seg.a === j ? convertLine(from, ray, seg.length, flip) : reverseConvert(problem, from, ray, seg.length, flip, tol);
}

/**
 * Places end `a` of segment a>b from a placed `b`. The flip is defined from a's side, so both
 * roots are tried and the one whose a>b state matches is kept; in orthographic view this is simply
 * the opposite root, and that is also the fallback when neither matches exactly.
 */
function reverseConvert(problem: SolveProblem, b: WorldPoint, rayA: Ray, length: number, flip: Flip, tol: number) {
  const first = convertLine(b, rayA, length, oppositeFlip(flip));
  if (first.kind !== 'two-roots') return first;
  if (flipOf(problem.camera, first.point, b, tol) === flip) return first;
  const second = convertLine(b, rayA, length, flip);
  return flipOf(problem.camera, second.point, b, tol) === flip ? second : first;
}

/** Whether a drawn point sits where it was drawn in the previous frame (within {@link UNMOVED_PX}). */
export function unmoved(now: PixelPoint, before: PixelPoint | undefined): boolean {
  return !!before && Math.abs(now[0] - before[0]) <= UNMOVED_PX && Math.abs(now[1] - before[1]) <= UNMOVED_PX;
}

/** Where a ray meets a lock plane; a ray parallel to the plane gives the plane point nearest `fallback`. */
function rayPlaneOrNearest(ray: Ray, plane: Plane, fallback: WorldPoint): WorldPoint {
  return rayPlane(ray, plane)?.point ?? projectOntoPlane(plane, fallback);
}

/** The point of `ray` at the camera-space depth of `reference`: keeps a joint's depth as the drawing moves it. */
function pointAtDepth(problem: SolveProblem, ray: Ray, reference: WorldPoint): WorldPoint {
  const z = toCameraSpace(problem.camera, reference)[2];
  if (problem.camera.camera.projection === 'orthographic') return addScaled(ray.origin, ray.direction, z);
  const cos = dot(ray.direction, problem.camera.forward);
  return addScaled(ray.origin, ray.direction, cos > 1e-12 ? z / cos : z);
}
