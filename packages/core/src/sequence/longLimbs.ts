import { addScaled, dot, length, sub, type PixelPoint } from '../math/vec3.ts';
import type { JointId, SegmentId, Skeleton } from '../skeleton/skeleton.ts';
import type { SpanningTree } from '../skeleton/spanningTree.ts';
import type { FrameInput, FrameSolution, SolveProblem } from '../solve/problem.ts';
import { limbsToRead, pooledLogSizes, SIZE_WINDOW_S } from './freeRoot.ts';
import { limbRay } from './segmentTrack.ts';
import { largestWithin, ONE_OFF_RATIO, proportionFrames, proportionQuantile } from './proportionShare.ts';
import type { ProportionError } from './solveAuto.ts';

/**
 * How much larger than the median of its figure's limbs (a ratio of their {@link longLimbs}
 * bounds) a limb must be drawn to be taken as drawn too long. An exact drawing's limbs differ by
 * their distance from the camera and by how near the picture plane they come: all 40 runs of
 * every third shared clip drawn exactly, at most 1.12; a shin drawn 21% too long, 1.21.
 */
const LONG_RATIO = 1.15;

/**
 * The limbs of an exact drawing drawn consistently longer than the rest of their figure, as
 * proportion errors. Each limb's readings are its drawn pixels per unit of its length in each
 * frame against its figure's size there (the quantile of its limbs' sizes pooled over the frames
 * around that a free root's depth reads, {@link pooledLogSizes}): a limb that crosses the picture
 * plane reaches the figure's size, one drawn too long exceeds it. Its bound is the largest reading
 * within {@link ONE_OFF_RATIO} of what it reaches in a share of the frames ({@link
 * proportionQuantile}). Where that share's reading is over {@link LONG_RATIO} times the median of
 * the part's limbs' the limb is drawn too long (one frame drawn long is no proportion error, it is
 * too long in that frame), and its factor is its bound's ratio to the median of the part's bounds
 * times {@link LONG_RATIO} again: shortened to a little below the figure's size, it
 * reaches its drawing at any depth within the figure (shortened to the size, a shin drawn at one
 * length while its knee moved away put the figure 0.37 m nearer). Where a part's root is free the
 * figure's depth is the farthest at which every limb reaches its drawing ({@link farthestFit}),
 * and such a limb set it alone: a shin drawn 4x too long brought the whole figure from 5 m to
 * 1.8 m, every other limb tipped out of the picture. Only limbs read for the size
 * ({@link limbsToRead}) are judged, `fps` sets the pooling window.
 */
export function longLimbs(problem: SolveProblem, frames: FrameInput[], fps: number): ProportionError[] {
  const { skeleton, topology } = problem;
  const read = limbsToRead(problem, frames);
  const T = frames.length;
  const w = Math.max(1, Math.round(SIZE_WINDOW_S * fps));
  const logSize = (f: FrameInput, s: number) => {
    const { a, b, length } = skeleton.segments[s];
    const p = f.targets[a], q = f.targets[b];
    return p && q ? Math.log(Math.hypot(q[0] - p[0], q[1] - p[1]) / length) : NaN;
  };
  const out: ProportionError[] = [];
  for (let part = 0; part < topology.partCount; part++) {
    const limbs = skeleton.segments.flatMap((s, i) => (read[i] && topology.part[s.a] === part ? [i] : []));
    const size = new Float64Array(T);
    const present = new Uint8Array(T);
    pooledLogSizes(frames.map((f) => limbs.map((s) => logSize(f, s)).filter(Number.isFinite)), w, null, size, present);
    const bounds = limbs.map((s) => {
      const readings = new Float64Array(T);
      let count = 0;
      frames.forEach((f, t) => {
        const v = logSize(f, s);
        if (present[t] && Number.isFinite(v)) readings[count++] = v - size[t];
      });
      if (!count) return { share: -Infinity, top: -Infinity };
      const share = proportionQuantile(readings.subarray(0, count));
      return { share, top: largestWithin(readings.subarray(0, count), share + Math.log(ONE_OFF_RATIO)) };
    });
    // Each against the same reading of the rest of its figure.
    const median = (key: 'share' | 'top') => {
      const known = bounds.map((b) => b[key]).filter(Number.isFinite).sort((x, y) => x - y);
      return known.length < 3 ? NaN : known[known.length >> 1];
    };
    const share = median('share'), top = median('top');
    limbs.forEach((segment, i) => {
      if (Math.exp(bounds[i].share - share) > LONG_RATIO) out.push({ segment, factor: Math.exp(bounds[i].top - top) * LONG_RATIO });
    });
  }
  return out;
}

/**
 * Of `errors` (limbs drawn long for their figure, {@link longLimbs}), those drawn longer than they
 * can reach, by more than `tolerance` of their length, in a share of the frames they are drawn in
 * ({@link proportionFrames}: beyond reach in one frame, a limb is drawn too long there alone), from
 * where `fit` places their near ends (from `tree`'s root): `fit` is the drawing with `errors` shortened ({@link
 * shortenLimbs}), each frame fitted on its own and moved out to its farthest fit, so the figure
 * stands where the other limbs put it. The figure's size is a guess at each limb's: a limb
 * nearer the camera than most of its figure is drawn larger, and a figure deep for its distance
 * read limbs drawn exactly as long (QA16's random tree of 60 joints: three ×1.33-1.41, each
 * reaching 1.004 of its length from the fit; the shared walk's shin drawn 21% long reaches 1.20-1.29).
 */
export function beyondReach(problem: SolveProblem, tree: SpanningTree, frames: FrameInput[], fit: readonly FrameSolution[], errors: readonly ProportionError[], tolerance: number): ProportionError[] {
  return errors.filter(({ segment }) => {
    const { a, b, length: L } = problem.skeleton.segments[segment];
    const far = farEnd(tree, problem.skeleton, segment);
    const near = far === b ? a : b;
    const drawn = frames.filter((f) => f.targets[near] && f.targets[far]).length;
    return far >= 0 && frames.filter((f, t) => {
      const p = f.targets[near], q = f.targets[far];
      if (!p || !q) return false;
      // The limb as drawn, hung from its near end where the fit put it (as a track observes it).
      const P = fit[t].pose.positions[near];
      const ray = limbRay(problem.camera, P, p, q);
      const off = sub(P, ray.origin);
      return length(addScaled(off, ray.direction, -dot(off, ray.direction))) > (1 + tolerance) * L;
    }).length >= proportionFrames(drawn);
  });
}

/**
 * `frames` with each limb of `errors` drawn `factor` times shorter: its far end (from `tree`'s
 * root) moved towards the near one, and the drawn joints beyond it with it, so the limbs further
 * out keep their drawn lengths and directions. A limb on a cycle ({@link farEnd}) is left as drawn.
 */
export function shortenLimbs(tree: SpanningTree, skeleton: Skeleton, frames: FrameInput[], errors: readonly ProportionError[]): FrameInput[] {
  const ends = errors.map(({ segment }) => farEnd(tree, skeleton, segment));
  return frames.map((f) => {
    const targets = [...f.targets];
    errors.forEach(({ segment, factor }, i) => {
      const far = ends[i];
      const { a, b } = skeleton.segments[segment];
      const p = targets[far === b ? a : b], q = targets[far];
      if (far < 0 || !p || !q) return;
      const by: PixelPoint = [(q[0] - p[0]) * (1 / factor - 1), (q[1] - p[1]) * (1 / factor - 1)];
      for (const j of below(tree, far)) {
        const t = targets[j];
        if (t) targets[j] = [t[0] + by[0], t[1] + by[1]];
      }
    });
    return { ...f, targets };
  });
}

/**
 * The end of `segment` away from `tree`'s root, where the segment alone joins what lies beyond it
 * to the rest; -1 for a segment on a cycle, whether the one closing it (no far end to move the
 * rest with) or one of the tree's (moved with the joints beyond it, the segment closing the cycle
 * would be drawn shorter or longer in their stead).
 */
export function farEnd(tree: SpanningTree, skeleton: Skeleton, segment: SegmentId): JointId | -1 {
  const { a, b } = skeleton.segments[segment];
  const far = tree.parentSegment[b] === segment ? b : tree.parentSegment[a] === segment ? a : -1;
  if (far < 0) return -1;
  const beyond = new Uint8Array(skeleton.joints.length);
  for (const j of below(tree, far)) beyond[j] = 1;
  return skeleton.segments.some((s, i) => i !== segment && beyond[s.a] !== beyond[s.b]) ? -1 : far;
}

/** `j` and every joint below it in `tree`. */
function below(tree: SpanningTree, j: number): number[] {
  const out = [j];
  for (let i = 0; i < out.length; i++) out.push(...tree.children[out[i]]);
  return out;
}
