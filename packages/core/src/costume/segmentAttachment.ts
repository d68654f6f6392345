import { mat4RigidAbout, type Mat4 } from '../math/mat4.ts';
import { quatFromAxisAngle, quatFromTo, quatMultiply, quatRotate, type Quat } from '../math/quat.ts';
import { anyPerpendicular, length, normalize, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { segmentFrames } from '../skeleton/segmentFrames.ts';
import type { JointId, SegmentId, Skeleton } from '../skeleton/skeleton.ts';
import { spanningTree, type SpanningTree } from '../skeleton/spanningTree.ts';

/**
 * Per frame, the rigid motion of every segment from the rest pose: what a costume piece hooked
 * onto a segment rides on (the thesis' "segment hookup", Eqs. 3–9, with quaternions instead of
 * two spherical angles).
 */
export interface SegmentMotion {
  /** By segment: the end the motion pivots on (the tree parent end), and the other end. */
  anchor: JointId[];
  tip: JointId[];
  /** By segment: unit rest direction anchor → tip. */
  restAxis: Vec3[];
  /** Rest positions by joint. */
  rest: WorldPoint[];
  /** Positions by frame and joint (the input). */
  frames: WorldPoint[][];
  /** By frame and segment: the rotation taking the rest segment (and its twist frame) to the current one. */
  rotations: Quat[][];
}

/**
 * The rest-to-current rotation of every segment in every frame. A segment of the spanning tree
 * takes its child joint's {@link segmentFrames} bone frame, so its twist is the twist-minimising
 * one carried down from the neighbouring segments (an asymmetric foot does not spin as the leg
 * swings). A segment left out of the tree (it closes a cycle) swings minimally from its anchor
 * end's frame. `tree` defaults to the skeleton's own spanning tree; pass the one the exporter
 * uses so both agree.
 *
 * Throws if a frame does not hold one position per joint.
 */
export function segmentMotion(skeleton: Skeleton, frames: WorldPoint[][], tree: SpanningTree = spanningTree(skeleton)): SegmentMotion {
  const rest = skeleton.joints.map((j) => j.rest);
  const q = segmentFrames(skeleton, tree, frames);
  const childOf = new Map<SegmentId, JointId>();
  tree.parentSegment.forEach((s, j) => s >= 0 && childOf.set(s, j));
  const anchor: JointId[] = [];
  const tip: JointId[] = [];
  skeleton.segments.forEach((seg, s) => {
    const child = childOf.get(s);
    const a = child === undefined ? seg.a : tree.parent[child];
    anchor.push(a);
    tip.push(a === seg.a ? seg.b : seg.a);
  });
  const restAxis = skeleton.segments.map((_, s) => unitOr(sub(rest[tip[s]], rest[anchor[s]]), [0, 1, 0]));
  const rotations = frames.map((pos, f) =>
    skeleton.segments.map((_, s) => {
      const child = childOf.get(s);
      if (child !== undefined) return q[f][child];
      const base = q[f][anchor[s]];
      const carried = quatRotate(base, restAxis[s]);
      const cur = sub(pos[tip[s]], pos[anchor[s]]);
      if (length(cur) === 0) return base;
      return quatMultiply(quatFromTo(carried, normalize(cur), anyPerpendicular(carried)), base);
    }),
  );
  return { anchor, tip, restAxis, rest, frames, rotations };
}

/**
 * The 4x4 matrix carrying a rest-pose point on segment `s` to frame `f`, with an extra `twist`
 * (radians, right-handed about the limb from anchor to tip) on top of the automatic one:
 * `T(anchor now) · R · R_twist(rest axis) · T(−anchor at rest)`. Twisting about the rest axis
 * before R is the same as twisting about the current axis after it.
 */
export function attachmentMatrix(motion: SegmentMotion, f: number, s: SegmentId, twist = 0): Mat4 {
  const a = motion.anchor[s];
  const r = twist === 0 ? motion.rotations[f][s] : quatMultiply(motion.rotations[f][s], quatFromAxisAngle(motion.restAxis[s], twist));
  return mat4RigidAbout(motion.rest[a], r, motion.frames[f][a]);
}

function unitOr(v: Vec3, fallback: Vec3): Vec3 {
  return length(v) > 0 ? normalize(v) : fallback;
}
