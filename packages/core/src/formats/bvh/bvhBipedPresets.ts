import type { BipedJoint } from './bipedJoints.ts';

/** Which BVH joint plays each canonical biped joint in one rig naming family. */
export interface BvhBipedPreset {
  family: string;
  /** BVH joint name for each biped joint; matched case-insensitively, ignoring a `prefix:`. */
  names: Record<BipedJoint, string>;
}

interface Side {
  /** `Left` / `Right` */
  Side: string;
  /** `L` / `R` */
  S: string;
}

type Limbs = (s: Side) => {
  Shoulder: string;
  Elbow: string;
  Wrist: string;
  Hip: string;
  Knee: string;
  Ankle: string;
  Toe: string;
};

/** The family of {@link BVH_BIPED_PRESETS} that Flipbook3D's own export of a biped matches. */
export const FLIPBOOK3D_FAMILY = 'flipbook3d';

const LEFT: Side = { Side: 'Left', S: 'L' };
const RIGHT: Side = { Side: 'Right', S: 'R' };

function preset(
  family: string,
  trunk: Record<'hips' | 'spine' | 'chest' | 'neck' | 'head', string>,
  limbs: Limbs,
): BvhBipedPreset {
  const l = limbs(LEFT);
  const r = limbs(RIGHT);
  return {
    family,
    names: {
      ...trunk,
      leftShoulder: l.Shoulder, leftElbow: l.Elbow, leftWrist: l.Wrist,
      rightShoulder: r.Shoulder, rightElbow: r.Elbow, rightWrist: r.Wrist,
      leftHip: l.Hip, leftKnee: l.Knee, leftAnkle: l.Ankle, leftToe: l.Toe,
      rightHip: r.Hip, rightKnee: r.Knee, rightAnkle: r.Ankle, rightToe: r.Toe,
    },
  };
}

/**
 * The naming families of SOURCES.md plus Mixamo. Several share names with different meanings
 * (cgspeed-MotionBuilder's `LeftShoulder` is the collar, 3dsMax's is the shoulder; MakeHuman's
 * `neck` is a real link, the ASF rig's is zero-length), so a preset only counts as matching when
 * every name exists and the 19 points are distinct after zero-length links are merged; the first
 * such preset wins.
 */
export const BVH_BIPED_PRESETS: readonly BvhBipedPreset[] = [
  // cgspeed MotionBuilder-friendly CMU conversion: Spine1 = thorax, Neck (zero-length) → Neck1.
  preset('cgspeed-motionbuilder', { hips: 'Hips', spine: 'Spine', chest: 'Spine1', neck: 'Neck1', head: 'Head' }, (s) => ({
    Shoulder: `${s.Side}Arm`, Elbow: `${s.Side}ForeArm`, Wrist: `${s.Side}Hand`,
    Hip: `${s.Side}UpLeg`, Knee: `${s.Side}Leg`, Ankle: `${s.Side}Foot`, Toe: `${s.Side}ToeBase`,
  })),
  // cgspeed 3dsMax-friendly: Chest/Chest2 are upper back and thorax, Collar → Shoulder.
  preset('cgspeed-3dsmax', { hips: 'Hips', spine: 'Chest', chest: 'Chest2', neck: 'Neck', head: 'Head' }, (s) => ({
    Shoulder: `${s.Side}Shoulder`, Elbow: `${s.Side}Elbow`, Wrist: `${s.Side}Wrist`,
    Hip: `${s.Side}Hip`, Knee: `${s.Side}Knee`, Ankle: `${s.Side}Ankle`, Toe: `${s.Side}Toe`,
  })),
  // Mixamo: like MotionBuilder but three spine bones and a real Neck.
  preset('mixamo', { hips: 'Hips', spine: 'Spine', chest: 'Spine2', neck: 'Neck', head: 'Head' }, (s) => ({
    Shoulder: `${s.Side}Arm`, Elbow: `${s.Side}ForeArm`, Wrist: `${s.Side}Hand`,
    Hip: `${s.Side}UpLeg`, Knee: `${s.Side}Leg`, Ankle: `${s.Side}Foot`, Toe: `${s.Side}ToeBase`,
  })),
  // DAZ (Poser-style) names: no toe joint, so the foot's End Site stands for the toe.
  preset('daz', { hips: 'hip', spine: 'abdomen', chest: 'chest', neck: 'neck', head: 'head' }, (s) => ({
    Shoulder: `${s.S}Shldr`, Elbow: `${s.S}ForeArm`, Wrist: `${s.S}Hand`,
    Hip: `${s.S}Thigh`, Knee: `${s.S}Shin`, Ankle: `${s.S}Foot`, Toe: `${s.S}Foot_End`,
  })),
  // iClone Character Creator: Waist is the rigid link above the hips (Spine01 between Waist and
  // Spine02 rotates, so skipping it costs less stretch); NeckTwist02, mid-neck, likewise.
  preset('iclone', { hips: 'CC_Base_Hip', spine: 'CC_Base_Waist', chest: 'CC_Base_Spine02', neck: 'CC_Base_NeckTwist02', head: 'CC_Base_Head' }, (s) => ({
    Shoulder: `CC_Base_${s.S}_Upperarm`, Elbow: `CC_Base_${s.S}_Forearm`, Wrist: `CC_Base_${s.S}_Hand`,
    Hip: `CC_Base_${s.S}_Thigh`, Knee: `CC_Base_${s.S}_Calf`, Ankle: `CC_Base_${s.S}_Foot`, Toe: `CC_Base_${s.S}_ToeBase`,
  })),
  // MakeHuman default rig: no single toe joint; the middle toe's base marks the ball of the foot.
  preset('makehuman', { hips: 'hip', spine: 'abdomen', chest: 'chest', neck: 'neck', head: 'head' }, (s) => ({
    Shoulder: `${s.S}shoulder`, Elbow: `${s.S}elbow`, Wrist: `${s.S}hand`,
    Hip: `${s.S}hip`, Knee: `${s.S}knee`, Ankle: `${s.S}foot`, Toe: `toe3-1.${s.S}`,
  })),
  // CMU ASF bone names (lowercase): neck is zero-length, neck1 is the real upper neck.
  preset('asf-names', { hips: 'hip', spine: 'abdomen', chest: 'chest', neck: 'neck1', head: 'head' }, (s) => ({
    Shoulder: `${s.S}shoulder`, Elbow: `${s.S}elbow`, Wrist: `${s.S}hand`,
    Hip: `${s.S}hip`, Knee: `${s.S}knee`, Ankle: `${s.S}foot`, Toe: `${s.Side}toebase`,
  })),
  // Flipbook3D's own BVH export of a biped with its points' own names: the canonical names.
  preset(FLIPBOOK3D_FAMILY, { hips: 'hips', spine: 'spine', chest: 'chest', neck: 'neck', head: 'head' }, (s) => ({
    Shoulder: `${s.Side.toLowerCase()}Shoulder`, Elbow: `${s.Side.toLowerCase()}Elbow`, Wrist: `${s.Side.toLowerCase()}Wrist`,
    Hip: `${s.Side.toLowerCase()}Hip`, Knee: `${s.Side.toLowerCase()}Knee`, Ankle: `${s.Side.toLowerCase()}Ankle`, Toe: `${s.Side.toLowerCase()}Toe`,
  })),
];
