import type { JointId } from '../../skeleton/skeleton.ts';

/**
 * The canonical biped: a 19-point stick figure of the major limbs, the names that the biped
 * template, keypoint importers and rig name presets map to. Points are joint centres:
 * `hips` the pelvis root, `spine` the lower back, `chest` the upper back where the collar bones
 * start, `neck` the middle of the neck, `head` the top of the neck (skull base), the shoulders,
 * elbows and wrists, the hip (femur-head) joints, knees, ankles and the ball of each foot
 * (`leftToe`; the toe tip on rigs without a toe joint).
 */
export const BIPED_JOINTS = [
  'hips',
  'spine',
  'chest',
  'neck',
  'head',
  'leftShoulder',
  'leftElbow',
  'leftWrist',
  'rightShoulder',
  'rightElbow',
  'rightWrist',
  'leftHip',
  'leftKnee',
  'leftAnkle',
  'leftToe',
  'rightHip',
  'rightKnee',
  'rightAnkle',
  'rightToe',
] as const;

/** One of {@link BIPED_JOINTS}. */
export type BipedJoint = (typeof BIPED_JOINTS)[number];

/**
 * A skeleton's joints by the biped point each is named for, in any letter case ("LeftKnee",
 * "HIPS"), as a hand-made or another tool's skeleton may spell them. A name given twice in
 * different cases maps to the first joint with it.
 */
export function bipedJointsByName(joints: readonly { name: string }[]): Partial<Record<BipedJoint, JointId>> {
  const canonical = new Map(BIPED_JOINTS.map((name) => [name.toLowerCase(), name]));
  const out: Partial<Record<BipedJoint, JointId>> = {};
  joints.forEach((j, i) => {
    const name = canonical.get(j.name.toLowerCase());
    if (name && out[name] === undefined) out[name] = i;
  });
  return out;
}

/** The biped's links, parent end first: a tree rooted at `hips` (18 segments). */
export const BIPED_SEGMENTS: readonly (readonly [BipedJoint, BipedJoint])[] = [
  ['hips', 'spine'],
  ['spine', 'chest'],
  ['chest', 'neck'],
  ['neck', 'head'],
  ['chest', 'leftShoulder'],
  ['leftShoulder', 'leftElbow'],
  ['leftElbow', 'leftWrist'],
  ['chest', 'rightShoulder'],
  ['rightShoulder', 'rightElbow'],
  ['rightElbow', 'rightWrist'],
  ['hips', 'leftHip'],
  ['leftHip', 'leftKnee'],
  ['leftKnee', 'leftAnkle'],
  ['leftAnkle', 'leftToe'],
  ['hips', 'rightHip'],
  ['rightHip', 'rightKnee'],
  ['rightKnee', 'rightAnkle'],
  ['rightAnkle', 'rightToe'],
];
