import { base64Decode } from '../formats/gltf/glbContainer.ts';
import { BIPED_JOINTS, bipedJointsByName } from '../formats/bvh/bipedJoints.ts';
import type { Skeleton } from '../skeleton/skeleton.ts';
import { BIPED_EXEMPLAR_DATA } from './bipedExemplarData.ts';
import type { ExemplarPrior, PoseExemplars } from './poseExemplars.ts';
import { bipedPriorsByName } from './posePriors.ts';
import type { AutoOptions } from './solveAuto.ts';

/**
 * Poses a second the shipped table samples the shared clips at. 5% / 2 px, every third clip,
 * exemplars held out by performer: 3 a second 46.3 / 52.2 mm (median / mean), 5 46.5 / 52.5, 10
 * 46.3 / 52.5, 30 48.2 / 53.7 (its near repeats crowd the voters).
 */
export const BIPED_EXEMPLAR_FPS = 5;

/** The stored value of a point a pose lacks. */
export const MISSING_MM = -32768;

let table: PoseExemplars | null = null;

/** The shipped biped exemplars ({@link BIPED_EXEMPLAR_DATA}: every shared clip), decoded once. */
export function bipedExemplars(): PoseExemplars {
  if (table) return table;
  const bytes = base64Decode(BIPED_EXEMPLAR_DATA.millimetres);
  if (!bytes) throw new Error('bipedExemplars: the stored table is not base64');
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const points = new Float32Array(bytes.byteLength / 2);
  for (let i = 0; i < points.length; i++) {
    const mm = view.getInt16(2 * i, true);
    points[i] = mm === MISSING_MM ? NaN : mm / 1000;
  }
  table = { count: points.length / (BIPED_JOINTS.length * 3), points };
  return table;
}

/** A table as {@link BIPED_EXEMPLAR_DATA} stores it: little-endian 16-bit millimetres, base64. */
export function encodeExemplars(exemplars: PoseExemplars): Uint8Array {
  const bytes = new Uint8Array(exemplars.points.length * 2);
  const view = new DataView(bytes.buffer);
  exemplars.points.forEach((v, i) => view.setInt16(2 * i, Number.isNaN(v) ? MISSING_MM : Math.max(-32767, Math.min(32767, Math.round(v * 1000))), true));
  return bytes;
}

/**
 * The shipped exemplars for a skeleton whose joints carry the canonical biped names in any
 * letter case (the template's, `from-bvh`'s by default), or null where it lacks the hips or
 * either hip joint, which every match is set on.
 */
export function bipedExemplarsByName(skeleton: Skeleton): ExemplarPrior | null {
  const joints = bipedJointsByName(skeleton.joints);
  if (joints.hips === undefined || joints.leftHip === undefined || joints.rightHip === undefined) return null;
  return { exemplars: bipedExemplars(), joints };
}

/**
 * What `auto` knows of a skeleton by its point names: the biped's priors and exemplars, or none
 * for another figure. The app's Solve sequence and `lift` solve with these, so a script or test
 * that means to match them passes these too.
 */
export function bipedKnowledge(skeleton: Skeleton): Pick<AutoOptions, 'priors' | 'exemplars'> {
  return { priors: bipedPriorsByName(skeleton), exemplars: bipedExemplarsByName(skeleton) };
}
