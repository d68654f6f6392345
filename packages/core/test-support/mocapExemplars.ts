import { BIPED_JOINTS } from '../src/formats/bvh/bipedJoints.ts';
import type { WorldPoint } from '../src/math/vec3.ts';
import { exemplarsFromPoses, type PoseExemplars } from '../src/sequence/poseExemplars.ts';
import { BIPED_EXEMPLAR_FPS } from '../src/sequence/bipedExemplars.ts';
import { listMocapClips, type MocapClip } from './mocapClips.ts';
import { loadMocapTruth } from './mocapDrawings.ts';

/** The performer of a clip: its CMU subject, or the dance or martial-arts set it comes from. */
export function performerOf(clip: MocapClip): string {
  const cmu = /cmu_(\d+)_/.exec(clip.file);
  return cmu ? `cmu ${Number(cmu[1])}` : clip.file.split('/').pop()!.split('_')[0];
}

const posesByClip = new Map<string, (WorldPoint | undefined)[][]>();

/** Every pose of `clips` as the biped's points, at the shipped table's rate. */
export function mocapExemplars(clips: MocapClip[]): PoseExemplars {
  return exemplarsFromPoses(
    clips.flatMap((clip) => {
      let poses = posesByClip.get(clip.file);
      if (!poses) {
        const truth = loadMocapTruth(clip, BIPED_EXEMPLAR_FPS, Infinity, { biped: true });
        const ids = BIPED_JOINTS.map((name) => truth.mapping.bipedJoint[name]);
        poses = truth.frames.map((pts) => ids.map((id) => (id === undefined ? undefined : pts[id])));
        posesByClip.set(clip.file, poses);
      }
      return poses;
    }),
  );
}

/**
 * Exemplars from every shared clip by another performer than `clip`'s: what the shipped table
 * would know of bodies had it never seen this one (the bench's measure; the shipped table holds
 * every clip).
 */
export function heldOutExemplars(clip: MocapClip): PoseExemplars {
  return mocapExemplars(listMocapClips().filter((c) => performerOf(c) !== performerOf(clip)));
}
