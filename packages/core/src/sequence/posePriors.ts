import { cross, direction, dot, normalize, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { segmentBetween, type JointId, type SegmentId, type Skeleton } from '../skeleton/skeleton.ts';
import { spanningTree } from '../skeleton/spanningTree.ts';
import { bipedJointsByName } from '../formats/bvh/bipedJoints.ts';

/**
 * What a body can plausibly do, for the sequence solve to choose between a pose and its mirror
 * image through the picture plane (both fit the drawing, and both move equally smoothly).
 * - `hinge`: a joint that bends one way. Where `lower` bends away from `upper`, the bend axis
 *   (upper × lower, both pointing away from the body) points along `axis[1] - axis[0]`; an
 *   `aligned` hinge (a knee) also bends about that axis, not more than 30° off it.
 * - `facing`: `segment` (pointing away from the body) keeps a forward component of at least
 *   `minForward` (a cosine), forward being `lateral × up` of the body: a thigh swings far forward
 *   but only a little backward.
 * - `outward`: `segment` keeps a component of at least `minOut` (a cosine) along `lateral[1] -
 *   lateral[0]`, the body's sideways axis pointing to the segment's own side: feet turn out, not in;
 *   upper arms do not point into the chest.
 *
 * A `rough` prior counts in full only where the drawing is rough (the sequence solve's tracks
 * measure its noise): one that true poses break now and then can still settle what a rough
 * drawing leaves open, while on a near-exact drawing the drawing itself is the better judge, and
 * the prior only breaks its ties.
 */
export type PosePrior = (
  | { kind: 'hinge'; upper: SegmentId; lower: SegmentId; axis: [JointId, JointId]; aligned?: boolean }
  | { kind: 'facing'; segment: SegmentId; lateral: [JointId, JointId]; up: [JointId, JointId]; minForward: number }
  | { kind: 'outward'; segment: SegmentId; lateral: [JointId, JointId]; minOut: number }
) & { rough?: boolean };

/** Cost, in squared normalised accelerations, of a prior broken completely. */
const PRIOR_WEIGHT = 4;

/** The segment a prior constrains. */
export const priorSegment = (prior: PosePrior): SegmentId => (prior.kind === 'hinge' ? prior.lower : prior.segment);

/** Cost of a component `c` (a cosine) below its least plausible value `min`. */
const belowCost = (c: number, min: number) => (c >= min ? 0 : PRIOR_WEIGHT * ((min - c) / (1 + min)) ** 2);

/** Joints that must already be placed for the prior to be evaluated (besides the segment's own parent). */
export function priorJoints(skeleton: Skeleton, prior: PosePrior, parent: JointId): JointId[] {
  if (prior.kind === 'facing') return [...prior.lateral, ...prior.up];
  if (prior.kind === 'outward') return [...prior.lateral];
  const up = skeleton.segments[prior.upper];
  return [up.a === parent ? up.b : up.a, ...prior.axis];
}

/**
 * Cost of the constrained segment pointing along unit `limb` from its placed `parent`:
 * zero where the prior holds, growing with the square of how far it is broken.
 */
export function priorCost(skeleton: Skeleton, prior: PosePrior, parent: JointId, pts: WorldPoint[], limb: Vec3): number {
  if (prior.kind === 'hinge') {
    const up = skeleton.segments[prior.upper];
    const upperFrom = up.a === parent ? up.b : up.a;
    const u = direction(pts[upperFrom], pts[parent]);
    const axis = direction(pts[prior.axis[0]], pts[prior.axis[1]]);
    const c = cross(u, limb);
    const bend = dot(c, axis);
    let cost = bend < 0 ? PRIOR_WEIGHT * bend * bend : 0;
    if (prior.aligned) {
      // A hinge bends about its axis: the bend's sideways share beyond half (30°) is implausible.
      const sin = Math.hypot(c[0], c[1], c[2]);
      const sideways = Math.sqrt(Math.max(0, sin * sin - bend * bend));
      if (sin > 0.2 && sideways > 0.5 * sin) cost += PRIOR_WEIGHT * ((sideways / sin - 0.5) / 0.5) ** 2;
    }
    return cost;
  }
  const lateral = sub(pts[prior.lateral[1]], pts[prior.lateral[0]]);
  if (prior.kind === 'outward') return belowCost(dot(limb, normalize(lateral)), prior.minOut);
  const upward = sub(pts[prior.up[1]], pts[prior.up[0]]);
  return belowCost(dot(limb, normalize(cross(lateral, upward))), prior.minForward);
}

/** A hinge at a limb's far end: its prior, the lower limb's far end and that limb's length. */
export interface HingeBelow {
  prior: PosePrior;
  joint: JointId;
  length: number;
}

/**
 * The hinges among `priors` whose upper limb is segment `upper`, bending at its end `bend`, with
 * their axis joints `placed` (flags by joint id).
 */
export function hingesBelow(skeleton: Skeleton, priors: PosePrior[], upper: SegmentId, bend: JointId, placed: ArrayLike<number>): HingeBelow[] {
  const out: HingeBelow[] = [];
  for (const prior of priors) {
    if (prior.kind !== 'hinge' || prior.upper !== upper || !prior.axis.every((a) => placed[a])) continue;
    const lower = skeleton.segments[prior.lower];
    if (lower.a === bend || lower.b === bend) out.push({ prior, joint: lower.a === bend ? lower.b : lower.a, length: lower.length });
  }
  return out;
}

/** Canonical biped joints the priors need (see BIPED_JOINTS). */
type PriorJoint =
  | 'chest' | 'neck'
  | 'hips' | 'spine' | 'leftHip' | 'leftKnee' | 'leftAnkle' | 'rightHip' | 'rightKnee' | 'rightAnkle'
  | 'leftShoulder' | 'leftElbow' | 'leftWrist' | 'rightShoulder' | 'rightElbow' | 'rightWrist' | 'leftToe' | 'rightToe';

/**
 * The biped's priors: knees bend the foot backwards about the hips' axis (to the figure's left;
 * exact drawings 6.3 → 5.9 mm median with the alignment in the accuracy bench), elbows bend
 * the hand forwards (axis to its right), thighs reach at most about 35° behind the body, and the
 * feet point forward of its sideways plane (ankle to toe; a foot turned back means the mirror
 * image was taken — 6.3 vs 7.0 mm median on exact drawings in the accuracy bench) and turn out
 * rather than in (ankle to toe at most about 12° towards the other side: a side view cannot tell
 * a turned-out foot from its mirror image, turned in; exact drawings 5.9 → 5.2 mm median, 5%
 * drawings unchanged; 5 of the shared clips turn a foot in further in over 5% of their frames), and
 * the upper arms do not point into the body: at most 30° from square to the shoulders' line towards
 * the other shoulder (a cosine of −0.5; the shared clips' arms pass it in one frame in a thousand,
 * down to −0.6 in a pirouette; the mirror image of an arm by the side, in a side view, points
 * through the chest — exact drawings: presses 584 → 558 in all, a side view of a jump 24.6 → 9.3
 * mm; noisy drawings unchanged). On rough drawings only, the neck leans back at most 30° (a
 * forward cosine of −0.5; every third clip of the accuracy bench: 5% mean 63.1 → 62.5 mm, 4 runs
 * better by over 1 mm and none worse; 10% 85.7 → 84.8, 9 better and 3 worse; the hand model's
 * median 83.1 → 81.7, 8 and 1; on exact drawings it raised the presses 262 → 344, a bend far back
 * being read off the drawing there).
 * For a figure facing +Z with +Y up, its left is +X. Only priors whose joints and segments exist are made.
 */
export function bipedPriors(skeleton: Skeleton, joints: Partial<Record<PriorJoint, JointId>>): PosePrior[] {
  const seg = (a: JointId | undefined, b: JointId | undefined): SegmentId | undefined => {
    if (a === undefined || b === undefined) return undefined;
    const s = segmentBetween(skeleton, a, b);
    return s >= 0 ? s : undefined;
  };
  const out: PosePrior[] = [];
  const hinge = (top: PriorJoint, mid: PriorJoint, end: PriorJoint, from: PriorJoint, to: PriorJoint, aligned = false) => {
    const upper = seg(joints[top], joints[mid]);
    const lower = seg(joints[mid], joints[end]);
    const a = joints[from];
    const b = joints[to];
    if (upper !== undefined && lower !== undefined && a !== undefined && b !== undefined) out.push({ kind: 'hinge', upper, lower, axis: [a, b], ...(aligned ? { aligned } : {}) });
  };
  hinge('leftHip', 'leftKnee', 'leftAnkle', 'rightHip', 'leftHip', true);
  hinge('rightHip', 'rightKnee', 'rightAnkle', 'rightHip', 'leftHip', true);
  hinge('leftShoulder', 'leftElbow', 'leftWrist', 'leftShoulder', 'rightShoulder');
  hinge('rightShoulder', 'rightElbow', 'rightWrist', 'leftShoulder', 'rightShoulder');
  for (const [shoulder, elbow, other] of [['leftShoulder', 'leftElbow', 'rightShoulder'], ['rightShoulder', 'rightElbow', 'leftShoulder']] as const) {
    const segment = seg(joints[shoulder], joints[elbow]);
    const inward = joints[other];
    const outward = joints[shoulder];
    if (segment !== undefined && inward !== undefined && outward !== undefined) out.push({ kind: 'outward', segment, lateral: [inward, outward], minOut: -0.5 });
  }
  const { rightHip, leftHip, hips, spine } = joints;
  if (rightHip !== undefined && leftHip !== undefined && hips !== undefined && spine !== undefined) {
    for (const [hip, knee] of [['leftHip', 'leftKnee'], ['rightHip', 'rightKnee']] as const) {
      const segment = seg(joints[hip], joints[knee]);
      if (segment !== undefined) out.push({ kind: 'facing', segment, lateral: [rightHip, leftHip], up: [hips, spine], minForward: -0.57 });
    }
    // The neck (the segment reaching it from the chest) leans back at most 30°.
    const { chest, neck } = joints;
    const neckSegment = chest !== undefined && neck !== undefined && neck !== chest ? spanningTree(skeleton, chest).parentSegment[neck] : -1;
    if (neckSegment >= 0) out.push({ kind: 'facing', segment: neckSegment, lateral: [rightHip, leftHip], up: [hips, spine], minForward: -0.5, rough: true });
    for (const [ankle, toe] of [['leftAnkle', 'leftToe'], ['rightAnkle', 'rightToe']] as const) {
      const segment = seg(joints[ankle], joints[toe]);
      if (segment === undefined) continue;
      out.push({ kind: 'facing', segment, lateral: [rightHip, leftHip], up: [hips, spine], minForward: 0 });
      out.push({ kind: 'outward', segment, lateral: ankle === 'leftAnkle' ? [rightHip, leftHip] : [leftHip, rightHip], minOut: -0.2 });
    }
  }
  return out;
}

/** {@link bipedPriors} for a skeleton whose joints carry the canonical biped names (any case). */
export function bipedPriorsByName(skeleton: Skeleton): PosePrior[] {
  return bipedPriors(skeleton, bipedJointsByName(skeleton.joints));
}
