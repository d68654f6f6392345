import { BIPED_JOINTS } from '../bvh/bipedJoints.ts';

/**
 * The keypoint sets of common 2D pose estimators, in their output order, and how each maps onto
 * the canonical biped ({@link BIPED_JOINTS}). "Left" is the person's own left in every set.
 */

/** OpenPose BODY_25 (`pose_keypoints_2d` with 25 × 3 numbers). */
export const OPENPOSE_BODY25 = [
  'Nose', 'Neck', 'RShoulder', 'RElbow', 'RWrist', 'LShoulder', 'LElbow', 'LWrist', 'MidHip',
  'RHip', 'RKnee', 'RAnkle', 'LHip', 'LKnee', 'LAnkle', 'REye', 'LEye', 'REar', 'LEar',
  'LBigToe', 'LSmallToe', 'LHeel', 'RBigToe', 'RSmallToe', 'RHeel',
] as const;

/** OpenPose COCO (18 keypoints: COCO's 17 in OpenPose order, plus Neck). */
export const OPENPOSE_COCO18 = [
  'Nose', 'Neck', 'RShoulder', 'RElbow', 'RWrist', 'LShoulder', 'LElbow', 'LWrist', 'RHip',
  'RKnee', 'RAnkle', 'LHip', 'LKnee', 'LAnkle', 'REye', 'LEye', 'REar', 'LEar',
] as const;

/** COCO person keypoints (17), as in COCO keypoint results files. */
export const COCO17 = [
  'nose', 'left_eye', 'right_eye', 'left_ear', 'right_ear', 'left_shoulder', 'right_shoulder',
  'left_elbow', 'right_elbow', 'left_wrist', 'right_wrist', 'left_hip', 'right_hip', 'left_knee',
  'right_knee', 'left_ankle', 'right_ankle',
] as const;

/** MediaPipe Pose landmarks (33). */
export const MEDIAPIPE_POSE33 = [
  'nose', 'left_eye_inner', 'left_eye', 'left_eye_outer', 'right_eye_inner', 'right_eye',
  'right_eye_outer', 'left_ear', 'right_ear', 'mouth_left', 'mouth_right', 'left_shoulder',
  'right_shoulder', 'left_elbow', 'right_elbow', 'left_wrist', 'right_wrist', 'left_pinky',
  'right_pinky', 'left_index', 'right_index', 'left_thumb', 'right_thumb', 'left_hip', 'right_hip',
  'left_knee', 'right_knee', 'left_ankle', 'right_ankle', 'left_heel', 'right_heel',
  'left_foot_index', 'right_foot_index',
] as const;

/** Which keypoint set a file holds. */
export type KeypointLayout = 'openpose-body25' | 'openpose-coco18' | 'coco17' | 'mediapipe33';

export const KEYPOINT_NAMES: Readonly<Record<KeypointLayout, readonly string[]>> = {
  'openpose-body25': OPENPOSE_BODY25,
  'openpose-coco18': OPENPOSE_COCO18,
  coco17: COCO17,
  mediapipe33: MEDIAPIPE_POSE33,
};

/**
 * One way to place a target point: the weighted mean of source keypoints (equal weights when
 * `weights` is absent). It applies only if every source is present and confident.
 */
export interface KeypointBlend {
  from: string[];
  weights?: number[];
}

/**
 * Target point name → alternatives, tried in order; the first that applies places the point, and
 * if none does the point is missing that frame. Plain JSON, so users can edit it for other
 * skeletons. Example: `{ "head": [{ "from": ["LEar", "REar"] }, { "from": ["Nose"] }] }`.
 */
export type KeypointMapping = Record<string, KeypointBlend[]>;

const one = (...names: string[]): KeypointBlend => ({ from: names });

/**
 * The biped from estimator keypoints. The biped's points are joint centres: `chest` (where the
 * collar bones start) is the shoulders' midpoint, `head` (the skull base) the ears' midpoint,
 * `neck` halfway between them, `spine` (the lower back) a third of the way from the hips to the
 * chest. Fallbacks cover a profile view's hidden ear or a missing mid-hip.
 */
function bipedMapping(k: {
  nose: string; lEar: string; rEar: string; lEye: string; rEye: string;
  lShoulder: string; rShoulder: string; lElbow: string; rElbow: string; lWrist: string; rWrist: string;
  lHip: string; rHip: string; lKnee: string; rKnee: string; lAnkle: string; rAnkle: string;
  midHip?: string; neck?: string; lToe?: KeypointBlend[]; rToe?: KeypointBlend[];
}): KeypointMapping {
  const shoulders = [k.lShoulder, k.rShoulder];
  const hipsPair = [k.lHip, k.rHip];
  const m: KeypointMapping = {
    hips: [...(k.midHip ? [one(k.midHip)] : []), one(...hipsPair)],
    spine: [{ from: [...hipsPair, ...shoulders], weights: [1 / 3, 1 / 3, 1 / 6, 1 / 6] }],
    chest: [one(...shoulders), ...(k.neck ? [one(k.neck)] : [])],
    neck: [
      { from: [...shoulders, k.lEar, k.rEar], weights: [1, 1, 1, 1] },
      { from: [...shoulders, k.lEar], weights: [1, 1, 2] },
      { from: [...shoulders, k.rEar], weights: [1, 1, 2] },
    ],
    head: [one(k.lEar, k.rEar), one(k.lEar), one(k.rEar), one(k.lEye, k.rEye), one(k.nose)],
    leftShoulder: [one(k.lShoulder)],
    leftElbow: [one(k.lElbow)],
    leftWrist: [one(k.lWrist)],
    rightShoulder: [one(k.rShoulder)],
    rightElbow: [one(k.rElbow)],
    rightWrist: [one(k.rWrist)],
    leftHip: [one(k.lHip)],
    leftKnee: [one(k.lKnee)],
    leftAnkle: [one(k.lAnkle)],
    rightHip: [one(k.rHip)],
    rightKnee: [one(k.rKnee)],
    rightAnkle: [one(k.rAnkle)],
  };
  if (k.lToe) m.leftToe = k.lToe;
  if (k.rToe) m.rightToe = k.rToe;
  // Keys in the biped's own order, so imported points line up with BIPED_JOINTS.
  return Object.fromEntries(BIPED_JOINTS.filter((j) => j in m).map((j) => [j, m[j]]));
}

const openPose = {
  nose: 'Nose', lEar: 'LEar', rEar: 'REar', lEye: 'LEye', rEye: 'REye',
  lShoulder: 'LShoulder', rShoulder: 'RShoulder', lElbow: 'LElbow', rElbow: 'RElbow', lWrist: 'LWrist', rWrist: 'RWrist',
  lHip: 'LHip', rHip: 'RHip', lKnee: 'LKnee', rKnee: 'RKnee', lAnkle: 'LAnkle', rAnkle: 'RAnkle', neck: 'Neck',
};
const cocoNames = {
  nose: 'nose', lEar: 'left_ear', rEar: 'right_ear', lEye: 'left_eye', rEye: 'right_eye',
  lShoulder: 'left_shoulder', rShoulder: 'right_shoulder', lElbow: 'left_elbow', rElbow: 'right_elbow',
  lWrist: 'left_wrist', rWrist: 'right_wrist', lHip: 'left_hip', rHip: 'right_hip', lKnee: 'left_knee',
  rKnee: 'right_knee', lAnkle: 'left_ankle', rAnkle: 'right_ankle',
};

/**
 * Default keypoint → biped mappings. COCO-style sets have no toes, so `leftToe`/`rightToe` are
 * left unmapped there; BODY_25 puts the ball of the foot between the big and small toes and
 * MediaPipe uses its foot-index (toe-tip) landmark.
 */
export const BIPED_KEYPOINT_MAPPINGS: Readonly<Record<KeypointLayout, KeypointMapping>> = {
  'openpose-body25': bipedMapping({
    ...openPose,
    midHip: 'MidHip',
    lToe: [one('LBigToe', 'LSmallToe'), one('LBigToe')],
    rToe: [one('RBigToe', 'RSmallToe'), one('RBigToe')],
  }),
  'openpose-coco18': bipedMapping(openPose),
  coco17: bipedMapping(cocoNames),
  mediapipe33: bipedMapping({ ...cocoNames, lToe: [one('left_foot_index')], rToe: [one('right_foot_index')] }),
};
