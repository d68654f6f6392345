import { BIPED_JOINTS, BIPED_SEGMENTS, type BipedJoint } from '../formats/bvh/bipedJoints.ts';
import type { WorldPoint } from '../math/vec3.ts';
import type { RigidGroup } from './rigidGroups.ts';
import { makeSkeleton, segmentBetween, type Skeleton } from './skeleton.ts';

/**
 * A skeleton to start from. Templates are core {@link Skeleton}s, the same form a BVH import
 * produces (`bvhToSkeleton`), so the app loads either the same way (`skeletonToDocument`).
 */
export interface SkeletonTemplate {
  id: 'biped' | 'quadruped' | 'lamp';
  label: string;
  build: () => Skeleton;
  /** The segments of the built skeleton that move as one rigid body (none if absent). */
  rigidGroups?: (skeleton: Skeleton) => RigidGroup[];
}

/**
 * The biped's rest pose: a 1.7 m adult standing relaxed on the floor (y = 0) at the origin,
 * facing +Z (the default drawing camera), so its left side is at +X. Arms hang with a slight
 * bend, feet a little apart. Proportions follow common anthropometric tables (e.g. the hip
 * joint at 0.53 of stature, the shoulder at 0.82).
 */
const BIPED_REST: Record<BipedJoint, WorldPoint> = {
  hips: [0, 0.95, 0],
  spine: [0, 1.1, -0.01],
  chest: [0, 1.33, -0.01],
  neck: [0, 1.47, 0],
  head: [0, 1.56, 0.01],
  leftShoulder: [0.18, 1.4, -0.01],
  leftElbow: [0.22, 1.11, -0.03],
  leftWrist: [0.24, 0.86, 0.02],
  rightShoulder: [-0.18, 1.4, -0.01],
  rightElbow: [-0.22, 1.11, -0.03],
  rightWrist: [-0.24, 0.86, 0.02],
  leftHip: [0.09, 0.9, 0],
  leftKnee: [0.1, 0.5, 0.02],
  leftAnkle: [0.1, 0.08, -0.02],
  leftToe: [0.11, 0.02, 0.12],
  rightHip: [-0.09, 0.9, 0],
  rightKnee: [-0.1, 0.5, 0.02],
  rightAnkle: [-0.1, 0.08, -0.02],
  rightToe: [-0.11, 0.02, 0.12],
};

/** A human biped with the canonical joint set of the mocap clips ({@link BIPED_JOINTS}). */
export function bipedTemplate(): Skeleton {
  return makeSkeleton({
    joints: BIPED_JOINTS.map((name) => ({ name, rest: [...BIPED_REST[name]] })),
    segments: BIPED_SEGMENTS.map(([a, b]) => [a, b]),
  });
}

/**
 * The biped's rigid body: the pelvis, one bone carrying the hip joints, so `hips`, `leftHip` and
 * `rightHip` keep their distances (28 of the shared clips' 29 captures find it so). The sequence
 * solve then chooses the two hip segments as one body on near-exact drawings. The shared clips
 * drawn exactly, as the biped without their captures' other bodies: 15.3 → 12.5 mm (8 runs better
 * by over 1 mm, 1 worse; presses 974 → 955). Rough drawings are unchanged, since a body at the
 * root is read limb by limb there. The collar bones are not one body: a shrug moves the shoulders
 * apart.
 */
export function bipedRigidGroups(skeleton: Skeleton): RigidGroup[] {
  const joint = (name: string) => skeleton.joints.findIndex((j) => j.name === name);
  const hips = joint('hips');
  const segments = [segmentBetween(skeleton, hips, joint('leftHip')), segmentBetween(skeleton, hips, joint('rightHip'))];
  return hips >= 0 && segments.every((s) => s >= 0) ? [{ joint: hips, segments }] : [];
}

/**
 * A four-legged animal the size of a large dog (withers 0.62 m), standing on the floor facing
 * +X — side-on to the default drawing camera, its right side (+Z) toward it.
 */
export function quadrupedTemplate(): Skeleton {
  const legs: [string, number, number][] = [
    ['frontLeft', 0.32, -0.1],
    ['frontRight', 0.32, 0.1],
    ['backLeft', -0.28, -0.1],
    ['backRight', -0.28, 0.1],
  ];
  const joints: { name: string; rest: WorldPoint }[] = [
    { name: 'pelvis', rest: [-0.28, 0.58, 0] },
    { name: 'spine', rest: [0.02, 0.6, 0] },
    { name: 'withers', rest: [0.32, 0.62, 0] },
    { name: 'neck', rest: [0.46, 0.78, 0] },
    { name: 'head', rest: [0.56, 0.86, 0] },
    { name: 'nose', rest: [0.74, 0.8, 0] },
    { name: 'tailBase', rest: [-0.36, 0.6, 0] },
    { name: 'tailTip', rest: [-0.62, 0.48, 0] },
  ];
  const segments: [string, string][] = [
    ['pelvis', 'spine'],
    ['spine', 'withers'],
    ['withers', 'neck'],
    ['neck', 'head'],
    ['head', 'nose'],
    ['pelvis', 'tailBase'],
    ['tailBase', 'tailTip'],
  ];
  for (const [leg, x, z] of legs) {
    const front = leg.startsWith('front');
    // Front legs bend back at the wrist, hind legs forward at the hock, as in a dog.
    joints.push(
      { name: `${leg}${front ? 'Shoulder' : 'Hip'}`, rest: [x, 0.52, z] },
      { name: `${leg}${front ? 'Elbow' : 'Knee'}`, rest: [x + (front ? -0.03 : 0.05), 0.34, z] },
      { name: `${leg}${front ? 'Wrist' : 'Hock'}`, rest: [x + (front ? 0.01 : -0.05), 0.12, z] },
      { name: `${leg}Paw`, rest: [x + 0.04, 0.02, z] },
    );
    const [top, mid, low, paw] = joints.slice(-4).map((j) => j.name);
    segments.push([front ? 'withers' : 'pelvis', top], [top, mid], [mid, low], [low, paw]);
  }
  return makeSkeleton({ joints, segments });
}

/**
 * A desk lamp like Pixar's Luxo Jr.: a round base (front and back edge points tied to the
 * pivot, a rigid triangle), a lower and an upper arm, and the shade from its hinge to the
 * bulb's rim. About 0.55 m tall, facing +X.
 */
export function lampTemplate(): Skeleton {
  return makeSkeleton({
    joints: [
      { name: 'baseBack', rest: [-0.12, 0, 0] },
      { name: 'baseFront', rest: [0.12, 0, 0] },
      { name: 'pivot', rest: [0, 0.05, 0] },
      { name: 'elbow', rest: [-0.08, 0.32, 0] },
      { name: 'headHinge', rest: [0.14, 0.52, 0] },
      { name: 'shade', rest: [0.3, 0.44, 0] },
    ],
    segments: [
      ['baseBack', 'baseFront'],
      ['baseBack', 'pivot'],
      ['baseFront', 'pivot'],
      ['pivot', 'elbow'],
      ['elbow', 'headHinge'],
      ['headHinge', 'shade'],
    ],
  });
}

/** Every built-in template, in the order the app lists them. */
export const SKELETON_TEMPLATES: readonly SkeletonTemplate[] = [
  { id: 'biped', label: 'Human biped', build: bipedTemplate, rigidGroups: bipedRigidGroups },
  { id: 'quadruped', label: 'Four-legged animal', build: quadrupedTemplate },
  { id: 'lamp', label: 'Desk lamp', build: lampTemplate },
];
