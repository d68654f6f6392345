import type { JointId, SegmentId, Skeleton } from '../skeleton/skeleton.ts';
import type { Hinge } from './solveAuto.ts';

/** Canonical biped joints a hinge needs, by name (see BIPED_JOINTS). */
type HingeJoint =
  | 'leftHip' | 'leftKnee' | 'leftAnkle' | 'rightHip' | 'rightKnee' | 'rightAnkle'
  | 'leftShoulder' | 'leftElbow' | 'leftWrist' | 'rightShoulder' | 'rightElbow' | 'rightWrist';

/**
 * The biped's one-way joints: knees bend the foot backwards, so the knee's bend axis points to
 * the figure's left; elbows bend the hand forwards, so theirs points to its right (for a figure
 * facing +Z with +Y up, its left is +X). Only hinges whose joints and segments all exist are made.
 */
export function bipedHinges(skeleton: Skeleton, joints: Partial<Record<HingeJoint, JointId>>): Hinge[] {
  const seg = (a: JointId | undefined, b: JointId | undefined): SegmentId | undefined => {
    if (a === undefined || b === undefined) return undefined;
    const s = skeleton.segments.findIndex((x) => (x.a === a && x.b === b) || (x.a === b && x.b === a));
    return s >= 0 ? s : undefined;
  };
  const out: Hinge[] = [];
  const add = (top: HingeJoint, mid: HingeJoint, end: HingeJoint, from: HingeJoint, to: HingeJoint) => {
    const upper = seg(joints[top], joints[mid]);
    const lower = seg(joints[mid], joints[end]);
    const a = joints[from];
    const b = joints[to];
    if (upper !== undefined && lower !== undefined && a !== undefined && b !== undefined) out.push({ upper, lower, axis: [a, b] });
  };
  add('leftHip', 'leftKnee', 'leftAnkle', 'rightHip', 'leftHip');
  add('rightHip', 'rightKnee', 'rightAnkle', 'rightHip', 'leftHip');
  add('leftShoulder', 'leftElbow', 'leftWrist', 'leftShoulder', 'rightShoulder');
  add('rightShoulder', 'rightElbow', 'rightWrist', 'leftShoulder', 'rightShoulder');
  return out;
}

/** {@link bipedHinges} for a skeleton whose joints carry the canonical biped names. */
export function bipedHingesByName(skeleton: Skeleton): Hinge[] {
  const byName: Record<string, JointId> = {};
  skeleton.joints.forEach((j, i) => (byName[j.name] = i));
  return bipedHinges(skeleton, byName);
}
