import type { BipedJoint } from './bvh/bipedJoints.ts';
import type { JointId, Skeleton } from '../skeleton/skeleton.ts';

/**
 * Mixamo rig names for the canonical biped's points. The biped's points are joint centres, so
 * each maps to the Mixamo bone whose head sits there: the shoulder point is `LeftArm` (the
 * upper-arm bone starts at the shoulder joint), the hip point `LeftUpLeg`, the chest `Spine2`
 * (the bone the neck and collar bones hang from).
 */
export const MIXAMO_NAMES: Readonly<Record<BipedJoint, string>> = {
  hips: 'mixamorig:Hips',
  spine: 'mixamorig:Spine',
  chest: 'mixamorig:Spine2',
  neck: 'mixamorig:Neck',
  head: 'mixamorig:Head',
  leftShoulder: 'mixamorig:LeftArm',
  leftElbow: 'mixamorig:LeftForeArm',
  leftWrist: 'mixamorig:LeftHand',
  rightShoulder: 'mixamorig:RightArm',
  rightElbow: 'mixamorig:RightForeArm',
  rightWrist: 'mixamorig:RightHand',
  leftHip: 'mixamorig:LeftUpLeg',
  leftKnee: 'mixamorig:LeftLeg',
  leftAnkle: 'mixamorig:LeftFoot',
  leftToe: 'mixamorig:LeftToeBase',
  rightHip: 'mixamorig:RightUpLeg',
  rightKnee: 'mixamorig:RightLeg',
  rightAnkle: 'mixamorig:RightFoot',
  rightToe: 'mixamorig:RightToeBase',
};

/** How exporters name joints: the skeleton's own names, or the Mixamo preset for biped points. */
export type JointNaming = 'skeleton' | 'mixamo';

/**
 * Output names by joint id. `'mixamo'` renames the canonical biped points and keeps any other
 * joint's own name. Characters that would break a whitespace-separated format (whitespace,
 * braces) become `_`, and repeats get `_2`, `_3`… so every name is one unique token.
 * `taken` holds names already used (they are added to it).
 */
export function exportJointNames(skeleton: Skeleton, naming: JointNaming, taken = new Set<string>()): string[] {
  return skeleton.joints.map((j) => {
    const preset =
      naming === 'mixamo' && Object.hasOwn(MIXAMO_NAMES, j.name) ? MIXAMO_NAMES[j.name as BipedJoint] : undefined;
    return uniqueToken(preset ?? j.name, taken);
  });
}

/**
 * The hierarchy root an export uses when the caller names none: the biped's `hips` under the
 * Mixamo preset (Mixamo rigs are rooted there), else undefined — the skeleton's most central
 * joint, as {@link spanningTree} chooses.
 */
export function exportRoot(skeleton: Skeleton, naming: JointNaming, root: JointId | undefined): JointId | undefined {
  if (root !== undefined || naming !== 'mixamo') return root;
  const hips = skeleton.joints.findIndex((j) => j.name === 'hips');
  return hips >= 0 ? hips : undefined;
}

/** `name` made into one whitespace- and brace-free token not yet in `taken`, then taken. */
export function uniqueToken(name: string, taken: Set<string>): string {
  const base = name.replace(/[\s{}]+/g, '_') || 'joint';
  let out = base;
  for (let k = 2; taken.has(out); k++) out = `${base}_${k}`;
  taken.add(out);
  return out;
}
