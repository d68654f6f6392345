import { distance, length, type WorldPoint } from '../../math/vec3.ts';
import { rigidGroupsFromPoses, type RigidGroup } from '../../skeleton/rigidGroups.ts';
import { makeSkeleton, type JointId, type Skeleton } from '../../skeleton/skeleton.ts';
import { BIPED_JOINTS, BIPED_SEGMENTS, type BipedJoint } from './bipedJoints.ts';
import { BVH_BIPED_PRESETS, FLIPBOOK3D_FAMILY } from './bvhBipedPresets.ts';
import { BVH_UP_AXES, fromBvhAxes, type BvhUpAxis } from './bvhUpAxis.ts';
import { bvhClipPositions, bvhFramePositions, bvhOffsetPositions, bvhPosePositions, bvhPositionAt, type BvhPositions } from './bvhForwardKinematics.ts';
import type { BvhClip } from './parseBvh.ts';

/** Options for {@link bvhToSkeleton}; every field has a default in {@link BVH_SKELETON_DEFAULTS}. */
export interface BvhSkeletonOptions {
  /** Keep only the 19 canonical biped points ({@link BIPED_JOINTS}) joined by {@link BIPED_SEGMENTS}. */
  majorLimbs: boolean;
  /** Keep End Sites as points (when not `majorLimbs`). */
  endSites: boolean;
  /** Metres per file unit, or `'guess'`: scale so the figure is {@link targetHeight} tall. */
  metresPerUnit: number | 'guess';
  /** The file's up axis: a Z-up file's points are turned to the world's +Y up ({@link fromBvhAxes}). */
  upAxis: BvhUpAxis;
  /** Standing height, metres, that a `'guess'` scales the figure to. */
  targetHeight: number;
  /** Frame whose pose becomes the skeleton's rest pose (and segment lengths), or the OFFSET-only pose. */
  restFrame: number | 'offsets';
  /**
   * A link shorter than this fraction of the figure's size (longest root-to-leaf chain of
   * OFFSETs) is zero-length: its child is merged into the parent's point.
   */
  zeroLength: number;
  /** Name skeleton points by their BVH joint (`'bvh'`) or, where they have one, by their biped name. */
  names: 'bvh' | 'biped';
}

/** Defaults for {@link BvhSkeletonOptions}. */
export const BVH_SKELETON_DEFAULTS: BvhSkeletonOptions = {
  majorLimbs: false,
  endSites: true,
  metresPerUnit: 'guess',
  upAxis: 'Y',
  targetHeight: 1.7,
  restFrame: 0,
  zeroLength: 1e-3,
  names: 'bvh',
};

/** How a skeleton made by {@link bvhToSkeleton} relates to its clip. */
export interface BvhSkeletonMapping {
  /** For each skeleton joint, the BVH joint (index in `clip.joints`) whose position it takes. */
  sourceJoint: number[];
  /**
   * For each BVH joint, the skeleton joint it was merged into: itself if kept, else its nearest
   * kept ancestor; -1 if it has none (e.g. an iClone `RL_BoneRoot` above the biped's hips).
   */
  jointOf: JointId[];
  /** Canonical name of each skeleton joint that plays one. */
  biped: (BipedJoint | undefined)[];
  /** Skeleton joint of each canonical biped joint, when a naming preset matched. */
  bipedJoint: Partial<Record<BipedJoint, JointId>>;
  /** The naming preset that matched (`BVH_BIPED_PRESETS[].family`), if any. */
  family: string | undefined;
  /** Scale applied to every position. */
  metresPerUnit: number;
  /** The file's up axis, turned to +Y in every position. */
  upAxis: BvhUpAxis;
  /** Estimated standing height in metres after scaling (see {@link bvhFigureHeight}). */
  figureHeight: number;
  /**
   * Shortest and longest length (metres) of each segment over all frames. A segment that skips
   * a rotating joint (a collar bone between chest and shoulder) is not rigid in the capture.
   */
  segmentLengthRange: [number, number][];
  /** Segments that move as one rigid body in the whole capture (see {@link rigidGroupsFromPoses}). */
  rigidGroups: RigidGroup[];
}

/** `{ ok: true, skeleton, mapping }`, or `{ ok: false, error }` when `majorLimbs` finds no naming preset. */
export type BvhSkeletonResult =
  | { ok: true; skeleton: Skeleton; mapping: BvhSkeletonMapping }
  | { ok: false; error: string };

/**
 * Turns a clip into a Flipbook3D point skeleton: BVH joints (and End Sites) become points,
 * parent-child links become segments, zero-length links are merged away, and everything is
 * scaled to metres. The rest pose is `restFrame`'s pose, so segment lengths are that frame's.
 *
 * @example
 * const parsed = parseBvh(text);
 * if (parsed.ok) {
 *   const made = bvhToSkeleton(parsed.clip, { majorLimbs: true });
 *   if (made.ok) drawPoints(bvhSkeletonPositions(parsed.clip, made.mapping, 10));
 * }
 */
export function bvhToSkeleton(clip: BvhClip, options: Partial<BvhSkeletonOptions> = {}): BvhSkeletonResult {
  const o = { ...BVH_SKELETON_DEFAULTS, ...options };
  if (o.restFrame !== 'offsets' && clip.frameCount > 0 && (!Number.isInteger(o.restFrame) || o.restFrame < 0 || o.restFrame >= clip.frameCount)) {
    throw new Error(`bvhToSkeleton: restFrame ${o.restFrame} is outside 0..${clip.frameCount - 1}`);
  }
  if (o.metresPerUnit !== 'guess' && !(o.metresPerUnit > 0 && Number.isFinite(o.metresPerUnit))) {
    throw new Error(`bvhToSkeleton: metresPerUnit must be a positive number or 'guess', got ${o.metresPerUnit}`);
  }
  if (!BVH_UP_AXES.includes(o.upAxis)) throw new Error(`bvhToSkeleton: upAxis must be ${BVH_UP_AXES.join(' or ')}, got ${JSON.stringify(o.upAxis)}`);
  const joints = clip.joints;
  const representative = zeroLengthRepresentatives(clip, o.zeroLength);
  const match = matchBipedPreset(clip, representative);
  if (o.majorLimbs && !match) {
    return { ok: false, error: `no biped naming preset matches this rig (tried ${BVH_BIPED_PRESETS.map((p) => p.family).join(', ')})` };
  }

  // Which BVH joints become points, in file order (so parents precede children).
  const kept: number[] = [];
  if (o.majorLimbs && match) {
    const wanted = new Set(BIPED_JOINTS.map((b) => match.joints[b]));
    joints.forEach((_, i) => wanted.has(i) && kept.push(i));
  } else {
    // Flipbook3D's own export gives each leaf an End Site a quarter of its segment beyond it, for
    // viewers to draw the leaf's bone: no point of the skeleton it was written from.
    const endSites = o.endSites && match?.family !== FLIPBOOK3D_FAMILY && !quarterEndSites(clip);
    joints.forEach((j, i) => representative[i] === i && (endSites || !j.endSite) && kept.push(i));
  }
  const pointOf = new Map(kept.map((b, k) => [b, k]));
  const jointOf = joints.map(() => -1);
  joints.forEach((j, i) => {
    const own = pointOf.get(i) ?? pointOf.get(representative[i]);
    jointOf[i] = own ?? (j.parent >= 0 ? jointOf[j.parent] : -1);
  });

  const biped: (BipedJoint | undefined)[] = kept.map(() => undefined);
  const bipedJoint: Partial<Record<BipedJoint, JointId>> = {};
  if (match) {
    for (const b of BIPED_JOINTS) {
      const k = pointOf.get(match.joints[b]);
      if (k !== undefined) {
        biped[k] = b;
        bipedJoint[b] = k;
      }
    }
  }

  const unitHeight = bvhFigureHeight(clip, match?.joints);
  const metresPerUnit = o.metresPerUnit === 'guess' ? guessMetresPerUnit(unitHeight, match?.family, o.targetHeight) : o.metresPerUnit;
  const toWorld = worldPoint(metresPerUnit, o.upAxis);
  const rest = o.restFrame === 'offsets' || clip.frameCount === 0 ? bvhOffsetPositions(clip) : bvhFramePositions(clip, o.restFrame);
  const names = pointNames(clip, kept, biped, o.names);

  let segments: [string, string][];
  if (o.majorLimbs && match) {
    segments = BIPED_SEGMENTS.map(([a, b]) => [names[bipedJoint[a]!], names[bipedJoint[b]!]]);
  } else {
    segments = [];
    kept.forEach((b, k) => {
      const parent = joints[b].parent;
      const a = parent >= 0 ? jointOf[parent] : -1;
      if (a >= 0) segments.push([names[a], names[k]]);
    });
  }
  const skeleton = makeSkeleton({
    joints: kept.map((b, k) => ({ name: names[k], rest: toWorld(rest, b) })),
    segments,
  });
  // One pass of forward kinematics over the capture measures both.
  const segmentLengthRange = skeleton.segments.map((seg): [number, number] => [seg.length, seg.length]);
  const rigidGroups = rigidGroupsFromPoses(skeleton, widenLengthRanges(skeleton, capturedPoses(clip, kept, toWorld), segmentLengthRange));
  const mapping: BvhSkeletonMapping = {
    sourceJoint: kept,
    jointOf,
    biped,
    bipedJoint,
    family: match?.family,
    metresPerUnit,
    upAxis: o.upAxis,
    figureHeight: unitHeight * metresPerUnit,
    segmentLengthRange,
    rigidGroups,
  };
  return { ok: true, skeleton, mapping };
}

/** Positions (metres) of every skeleton joint in frame `frame`, by skeleton joint id. */
export function bvhSkeletonPositions(clip: BvhClip, mapping: BvhSkeletonMapping, frame: number): WorldPoint[] {
  const all = bvhFramePositions(clip, frame);
  const toWorld = worldPoint(mapping.metresPerUnit, mapping.upAxis);
  return mapping.sourceJoint.map((b) => toWorld(all, b));
}

/**
 * Estimated standing height in file units, pose-independent: the hip-to-ankle leg (mean of
 * both sides) plus the hips-to-head trunk chain, divided by 0.82, the share of stature those
 * links span once ankle height, the pelvis-to-hip drop and the skull above the head joint are
 * added. Proportions differ between rigs: with 0.82 the shared clips' guessed units land within
 * 16% of the units SOURCES.md states (cgspeed +10% and +16%, DAZ -3%, MakeHuman -6%, iClone
 * -13%). Without a biped match, the largest extent of the OFFSET pose (a T-pose's arm span is
 * about the height).
 */
export function bvhFigureHeight(clip: BvhClip, biped?: Record<BipedJoint, number>): number {
  const offsets = bvhOffsetPositions(clip);
  if (biped) {
    // Lengths along the chains, not positions, so the guess does not depend on the pose.
    const chain = (names: BipedJoint[]): number => {
      let sum = 0;
      for (let i = 1; i < names.length; i++) sum += chainLength(clip, biped[names[i - 1]], biped[names[i]], offsets);
      return sum;
    };
    const leg = (chain(['leftHip', 'leftKnee', 'leftAnkle']) + chain(['rightHip', 'rightKnee', 'rightAnkle'])) / 2;
    const trunk = chain(['hips', 'spine', 'chest', 'neck', 'head']);
    if (leg + trunk > 0) return (leg + trunk) / STATURE_SHARE;
  }
  let extent = 0;
  for (let axis = 0; axis < 3; axis++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = axis; i < offsets.length; i += 3) {
      lo = Math.min(lo, offsets[i]);
      hi = Math.max(hi, offsets[i]);
    }
    extent = Math.max(extent, hi - lo);
  }
  return extent > 0 ? extent : 1;
}

/** Share of standing height spanned by the leg and trunk chains; see {@link bvhFigureHeight}. */
const STATURE_SHARE = 0.82;

/**
 * Length from ancestor `a` to descendant `b` along the bones in between, with the joints in
 * between straightened (sum of OFFSET lengths); falls back to the straight OFFSET-pose distance
 * when `b` does not descend from `a`.
 */
function chainLength(clip: BvhClip, a: number, b: number, offsets: Float64Array): number {
  let sum = 0;
  for (let j = b; j >= 0; j = clip.joints[j].parent) {
    if (j === a) return sum;
    sum += length(clip.joints[j].offset);
  }
  return distance(point(offsets, a, 1), point(offsets, b, 1));
}

/**
 * For each BVH joint, the joint whose point it shares: its own index, or (for a child at zero
 * distance from its parent: its OFFSET, or where position channels could move it, in every frame)
 * the parent's. Blender's default export gives every bone not connected to its parent position
 * channels, one whose head sits on its parent's (a twist bone) too: they hold 0 throughout.
 */
function zeroLengthRepresentatives(clip: BvhClip, zeroLength: number): number[] {
  const joints = clip.joints;
  // Longest root-to-leaf chain of OFFSETs: a size for the tolerance that ignores the pose.
  const reach = new Float64Array(joints.length);
  let size = 0;
  joints.forEach((j, i) => {
    reach[i] = (j.parent >= 0 ? reach[j.parent] : 0) + length(j.offset);
    size = Math.max(size, reach[i]);
  });
  const eps = zeroLength * size;
  let positions: BvhPositions | undefined;
  const staysOnParent = (i: number, parent: number): boolean => {
    positions ??= bvhClipPositions(clip);
    for (let f = 0; f < clip.frameCount; f++) if (distance(bvhPositionAt(positions, f, i), bvhPositionAt(positions, f, parent)) > eps) return false;
    return true;
  };
  const rep: number[] = [];
  joints.forEach((j, i) => {
    const moves = j.channels.some((c) => c.endsWith('position'));
    rep.push(j.parent >= 0 && (moves ? staysOnParent(i, j.parent) : length(j.offset) <= eps) ? rep[j.parent] : i);
  });
  return rep;
}

/**
 * Whether every End Site lies a quarter of its joint's OFFSET beyond it (to the file's printing):
 * how Flipbook3D's export ends each leaf, whatever the skeleton's names, and what a Blender round
 * trip keeps (it writes an End Site at its bone's tail, which its import put there). Captured rigs
 * end their bones at measured places.
 */
function quarterEndSites(clip: BvhClip): boolean {
  // A stretched leaf (OFFSET 0, moved by position channels) has no OFFSET to measure by: it says nothing.
  const ends = clip.joints.filter((j) => j.endSite && j.parent >= 0 && length(clip.joints[j.parent].offset) > 0);
  return (
    ends.length > 0 &&
    ends.every((end) => {
      const leaf = clip.joints[end.parent].offset;
      return end.offset.every((v, k) => Math.abs(v - leaf[k] / 4) <= 1e-6 + 1e-5 * length(leaf));
    })
  );
}

/** The first preset whose 19 names all exist and land on 19 distinct points; joints are representatives. */
function matchBipedPreset(clip: BvhClip, representative: number[]): { family: string; joints: Record<BipedJoint, number> } | undefined {
  const byName = new Map<string, number>();
  clip.joints.forEach((j, i) => byName.set(normalizeName(j.name), i));
  for (const preset of BVH_BIPED_PRESETS) {
    const found: Partial<Record<BipedJoint, number>> = {};
    const used = new Set<number>();
    const ok = BIPED_JOINTS.every((b) => {
      const i = byName.get(normalizeName(preset.names[b]));
      if (i === undefined || used.has(representative[i])) return false;
      used.add(representative[i]);
      found[b] = representative[i];
      return true;
    });
    if (ok) return { family: preset.family, joints: found as Record<BipedJoint, number> };
  }
  return undefined;
}

/** Figure heights (metres) that a unit guessed for Flipbook3D's own export may give. */
const PLAUSIBLE_HEIGHT: [number, number] = [0.3, 3];

/**
 * A file's unit, guessed: the one that makes the figure `targetHeight` tall — except for
 * Flipbook3D's own export, written in metres or centimetres from a figure of any height (a
 * child, a 1.3 m biped made from a capture), where it is whichever of the two gives a plausible
 * height. Scaled to 1.7 m, a 1.3 m biped came back 1.47 times its size.
 */
function guessMetresPerUnit(unitHeight: number, family: string | undefined, targetHeight: number): number {
  if (family === FLIPBOOK3D_FAMILY) {
    const fits = [1, 0.01].filter((m) => unitHeight * m >= PLAUSIBLE_HEIGHT[0] && unitHeight * m <= PLAUSIBLE_HEIGHT[1]);
    if (fits.length === 1) return fits[0];
  }
  return targetHeight / unitHeight;
}

/** Case-insensitive, without a namespace prefix such as Mixamo's `mixamorig:`. */
function normalizeName(name: string): string {
  return name.slice(name.lastIndexOf(':') + 1).toLowerCase();
}

function pointNames(clip: BvhClip, kept: number[], biped: (BipedJoint | undefined)[], mode: 'bvh' | 'biped'): string[] {
  if (mode === 'bvh') return kept.map((b) => clip.joints[b].name);
  const canonical = new Set<string>(BIPED_JOINTS);
  return kept.map((b, k) => {
    const own = biped[k];
    if (own) return own;
    // A non-biped joint whose BVH name happens to be a biped name must not collide with it.
    const name = clip.joints[b].name;
    return canonical.has(name) ? `${name}_bvh` : name;
  });
}

function point(positions: Float64Array, joint: number, s: number): WorldPoint {
  return [positions[joint * 3] * s, positions[joint * 3 + 1] * s, positions[joint * 3 + 2] * s];
}

/** Joint `joint` of a forward-kinematics result (file units and axes) as a world point: metres, +Y up. */
function worldPoint(metresPerUnit: number, up: BvhUpAxis): (positions: Float64Array, joint: number) => WorldPoint {
  return (positions, joint) => fromBvhAxes(point(positions, joint, metresPerUnit), up);
}

function* capturedPoses(clip: BvhClip, sourceJoint: number[], toWorld: (positions: Float64Array, joint: number) => WorldPoint): Generator<WorldPoint[]> {
  const out = new Float64Array(clip.joints.length * 3);
  for (let f = 0; f < clip.frameCount; f++) {
    bvhPosePositions(clip, clip.values, f * clip.channelCount, out);
    yield sourceJoint.map((b) => toWorld(out, b));
  }
}

/** Passes `poses` on, widening each segment's [shortest, longest] length in `ranges` as they go by. */
function* widenLengthRanges(skeleton: Skeleton, poses: Iterable<WorldPoint[]>, ranges: [number, number][]): Generator<WorldPoint[]> {
  for (const pts of poses) {
    skeleton.segments.forEach((s, i) => {
      const d = distance(pts[s.a], pts[s.b]);
      if (d < ranges[i][0]) ranges[i][0] = d;
      if (d > ranges[i][1]) ranges[i][1] = d;
    });
    yield pts;
  }
}
