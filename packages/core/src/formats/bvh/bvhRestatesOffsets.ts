import type { BvhChannel, BvhJoint } from './parseBvh.ts';

/**
 * Whether a clip's position channels restate its OFFSETs (Blender's convention: a channel holds
 * the joint's whole local coordinate, OFFSET included) rather than move the joint from its OFFSET
 * (three.js's convention, and most capture software's). Blender 3.4's exporter, by default, gives
 * every bone not connected to its parent position channels and writes OFFSET + pose translation
 * in them; read by adding, such a file's limbs come out twice their length.
 *
 * The file restates when most non-root joints that have position channels and a non-zero OFFSET
 * on those channels' coordinates sit on that OFFSET: in most frames, the channels are within a
 * tenth of the OFFSET's length (on those coordinates) of it. A file that adds holds deltas there,
 * about 0 for a limb animated by rotations alone, so a distance of about the whole OFFSET. A
 * tenth is far above Blender's 6-decimal rounding (5e-7 per value) and a stretch of a few percent
 * in a bone, and far below the OFFSET-sized gap of an adding file (Blender's export of CMU 01_01
 * strays 7e-6 of an OFFSET at most, in 1201 frames). Majorities over frames and over
 * joints keep one odd frame or one translated bone from deciding. The root takes no part: a root's
 * channels are where the figure walks to, not a sign of either convention. A file with no such
 * joint (position channels on the root alone, or OFFSETs of 0 where they are, as in Flipbook3D's
 * own export) adds.
 *
 * `values` is frame-major, `channelCount` values a frame, as in `BvhClip.values`.
 */
export function bvhRestatesOffsets(joints: readonly BvhJoint[], values: ArrayLike<number>, frameCount: number, channelCount: number): boolean {
  if (frameCount === 0) return false;
  let voters = 0;
  let sitting = 0;
  for (const joint of joints) {
    if (joint.parent < 0) continue;
    // Index within a frame and OFFSET coordinate of each position channel.
    const at: [number, number][] = [];
    joint.channels.forEach((c, i) => {
      const axis = POSITION_AXIS[c];
      if (axis !== undefined) at.push([joint.channelStart + i, joint.offset[axis]]);
    });
    const offsetLength = Math.hypot(...at.map(([, o]) => o));
    if (!(offsetLength > 0)) continue;
    const tolerance = 0.1 * offsetLength;
    let frames = 0;
    for (let f = 0; f < frameCount; f++) {
      let squared = 0;
      for (const [c, o] of at) squared += (values[f * channelCount + c] - o) ** 2;
      if (squared < tolerance * tolerance) frames++;
    }
    voters++;
    if (2 * frames > frameCount) sitting++;
  }
  return 2 * sitting > voters;
}

const POSITION_AXIS: Partial<Record<BvhChannel, 0 | 1 | 2>> = { Xposition: 0, Yposition: 1, Zposition: 2 };
