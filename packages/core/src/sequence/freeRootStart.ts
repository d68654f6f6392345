import { pixelRay, projectPoint, toCameraSpace } from '../camera/camera.ts';
import { dot, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import type { JointId } from '../skeleton/skeleton.ts';
import { flipOf } from '../solve/convertLine.ts';
import { flipTolerance } from '../solve/frameDiagnostics.ts';
import type { FrameInput, PreviousFrame, SolveProblem } from '../solve/problem.ts';
import { restFrame } from '../solve/solveSequence.ts';

/** How far (a ratio) the first drawing's size may be from the rest pose's before a free part is moved to match it. */
const SIZE_TOLERANCE = 1.3;
/** Shortest drawn length (pixels) of a limb read for the size. */
const MIN_DRAWN_PX = 40;

/**
 * Where a sequence solve starts when parts' roots are free (`roots`, neither pinned nor
 * plane-locked): the rest pose, each such part moved along its root's viewing ray in the first
 * drawing `frame` to the depth at which its limbs are drawn their size — under perspective a
 * figure drawn twice as large stands at half the distance, which the rest pose (a template at
 * the origin, say) knows nothing of. A limb drawn shorter than it is may be foreshortened, never
 * longer, so the size is read off the limbs drawn longest: the second largest of drawn pixels
 * per unit of length over limbs drawn at least {@link MIN_DRAWN_PX} long, against the rest pose's
 * own projection. A part already within
 * {@link SIZE_TOLERANCE} of it stays where it was built (the app builds the skeleton over the
 * first drawing); so does every part under an orthographic camera, which shows no depth.
 */
export function freeRootStart(problem: SolveProblem, frame: FrameInput, roots: readonly JointId[]): PreviousFrame {
  const rest = restFrame(problem);
  const { skeleton, camera, topology } = problem;
  if (camera.camera.projection === 'orthographic') return rest;
  const positions = rest.pose.positions.map((p): WorldPoint => [p[0], p[1], p[2]]);
  let moved = false;
  for (const r of roots) {
    const drawnRoot = frame.targets[r];
    if (!drawnRoot || frame.pins?.[r] || skeleton.joints[r].lock) continue;
    const part = topology.part[r];
    const drawn: number[] = [];
    const atRest: number[] = [];
    for (const s of skeleton.segments) {
      if (topology.part[s.a] !== part || !(s.length > 0)) continue;
      // A bone drawn a few pixels long (a finger's, a twist bone's) is as much jitter as length.
      const size = (a: PixelPoint | undefined, b: PixelPoint | undefined) => {
        const px = a && b ? Math.hypot(b[0] - a[0], b[1] - a[1]) : 0;
        return px >= MIN_DRAWN_PX ? px / s.length : null;
      };
      const d = size(frame.targets[s.a], frame.targets[s.b]);
      const q = size(rest.targets[s.a], rest.targets[s.b]);
      if (d !== null) drawn.push(d);
      if (q !== null) atRest.push(q);
    }
    if (drawn.length < 3 || atRest.length < 3) continue;
    const ratio = secondLargest(drawn) / secondLargest(atRest);
    if (!(ratio > 0) || Math.abs(Math.log(ratio)) < Math.log(SIZE_TOLERANCE)) continue;
    const depth = toCameraSpace(camera, positions[r])[2] / ratio;
    const ray = pixelRay(camera, drawnRoot);
    // The ray runs from the eye; its points' depth grows by direction · forward per unit along it.
    const along = depth / dot(ray.direction, camera.forward);
    const to: WorldPoint = [ray.origin[0] + along * ray.direction[0], ray.origin[1] + along * ray.direction[1], ray.origin[2] + along * ray.direction[2]];
    const by = [to[0] - positions[r][0], to[1] - positions[r][1], to[2] - positions[r][2]];
    positions.forEach((p, j) => {
      if (topology.part[j] !== part) return;
      p[0] += by[0];
      p[1] += by[1];
      p[2] += by[2];
    });
    moved = true;
  }
  if (!moved) return rest;
  const tol = flipTolerance(problem);
  return {
    pose: { positions, flips: skeleton.segments.map((seg) => flipOf(camera, positions[seg.a], positions[seg.b], tol) ?? 'toward') },
    targets: positions.map((p) => projectPoint(camera, p) ?? undefined),
  };
}

/** The second largest of at least two numbers. */
function secondLargest(xs: readonly number[]): number {
  return [...xs].sort((a, b) => b - a)[1];
}
