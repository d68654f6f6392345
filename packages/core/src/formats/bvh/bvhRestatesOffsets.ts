import { selectKth } from '../../math/selectKth.ts';
import type { BvhChannel, BvhJoint } from './parseBvh.ts';

/**
 * Whether a clip's position channels restate its OFFSETs (Blender's convention: a channel holds
 * the joint's whole local coordinate, OFFSET included) rather than move the joint from its OFFSET
 * (three.js's convention, and most capture software's). Blender 3.4's exporter writes OFFSET +
 * pose translation in every position channel it writes: the root's always, and by default those
 * of every bone not connected to its parent. Read by adding, such a file's root stands on its
 * rest height again (a figure whose hips rest 1 m up floats 1 m) and its unconnected limbs come
 * out twice their length.
 *
 * Decided by votes, one per position channel whose OFFSET coordinate O is non-zero, of every joint
 * the root included. With m the channel's median over the frames: a channel within a tenth of |O|
 * of O restates, one within a tenth of |O| of 0 adds, any other (a coordinate that travels, as a
 * walk's does) does not vote. The file restates when restating votes outnumber adding ones. A
 * coordinate whose |O| is under a tenth of its joint's OFFSET length does not vote: rounding there
 * (Blender writes 6 decimals) would look like either. The median holds a bone that moves now and
 * then on its OFFSET; a tenth of |O| is far above rounding, and far below the |O| that
 * separates the two readings. Votes per coordinate, not per joint, so that a hips bone that walks
 * over the floor still votes with its height. The iClone CC_Base_Hip roots (OFFSET 0 105.2 0, a
 * Yposition near 0–10) vote to add; no shared clip restates. A file with no vote adds.
 *
 * `values` is frame-major, `channelCount` values a frame, as in `BvhClip.values`.
 */
export function bvhRestatesOffsets(joints: readonly BvhJoint[], values: ArrayLike<number>, frameCount: number, channelCount: number): boolean {
  let restating = 0;
  let adding = 0;
  const series = new Float64Array(frameCount);
  for (const joint of joints) {
    const size = Math.hypot(...joint.offset);
    joint.channels.forEach((channel, i) => {
      const axis = POSITION_AXIS[channel];
      if (axis === undefined || frameCount === 0) return;
      const o = joint.offset[axis];
      if (o === 0 || Math.abs(o) < 0.1 * size) return;
      for (let f = 0; f < frameCount; f++) series[f] = values[f * channelCount + joint.channelStart + i];
      const m = selectKth(series, frameCount >> 1);
      const tolerance = 0.1 * Math.abs(o);
      if (Math.abs(m - o) <= tolerance) restating++;
      else if (Math.abs(m) <= tolerance) adding++;
    });
  }
  return restating > adding;
}

const POSITION_AXIS: Partial<Record<BvhChannel, 0 | 1 | 2>> = { Xposition: 0, Yposition: 1, Zposition: 2 };
