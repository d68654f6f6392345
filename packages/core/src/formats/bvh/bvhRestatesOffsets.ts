import { selectKth } from '../../math/selectKth.ts';
import { bvhClipPositions } from './bvhForwardKinematics.ts';
import type { BvhChannel, BvhClip } from './parseBvh.ts';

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
 * below the root. With m the channel's median over the frames: a channel within a tenth of |O|
 * of O restates, one within a tenth of |O| of 0 adds, any other (a coordinate that travels, as a
 * walk's does) does not vote. The file restates when restating votes outnumber adding ones. A
 * coordinate whose |O| is under a tenth of its joint's OFFSET length does not vote: rounding there
 * (Blender writes 6 decimals) would look like either. The median holds a bone that moves now and
 * then on its OFFSET; a tenth of |O| is far above rounding, and far below the |O| that
 * separates the two readings. Votes per coordinate, not per joint, so that a hips bone that walks
 * over the floor still votes with its height. The root's channels do not vote: a Blender root
 * lying on the floor holds a height near 0, as an iClone CC_Base_Hip root's move from its OFFSET
 * (0 105.2 0) does. No shared clip restates.
 *
 * Without a vote (a rig whose bones below the root have no position channels: Blender's with
 * every bone connected, or with Root Translation Only) the two readings differ by the root's
 * OFFSET alone, a shift of the whole figure, and the figure's lowest point decides
 * ({@link floatsByAdding}).
 */
export function bvhRestatesOffsets(clip: Omit<BvhClip, 'restatesOffsets'>): boolean {
  const { joints, values, frameCount, channelCount } = clip;
  let restating = 0;
  let adding = 0;
  const series = new Float64Array(frameCount);
  for (const joint of joints) {
    if (joint.parent < 0) continue;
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
  if (restating !== adding) return restating > adding;
  return restating === 0 && floatsByAdding(clip);
}

/**
 * Whether the figure, read by adding, never comes within half its root's OFFSET (on the root's
 * position channels) of the origin's level along that OFFSET: it then floats by that OFFSET
 * (Blender's root channels hold the root's rest height again), where replacing puts it on the
 * floor. A capture's root OFFSET is where its hips stand above the floor it walks on.
 */
function floatsByAdding(clip: Omit<BvhClip, 'restatesOffsets'>): boolean {
  const root = clip.joints.findIndex((j) => j.parent < 0);
  if (root < 0 || clip.frameCount === 0) return false;
  const shift = [0, 0, 0];
  for (const channel of clip.joints[root].channels) {
    const axis = POSITION_AXIS[channel];
    if (axis !== undefined) shift[axis] = clip.joints[root].offset[axis];
  }
  const size = Math.hypot(...shift);
  if (!(size > 0)) return false;
  const { data } = bvhClipPositions({ ...clip, restatesOffsets: false });
  let lowest = Infinity;
  for (let i = 0; i < data.length; i += 3) lowest = Math.min(lowest, (data[i] * shift[0] + data[i + 1] * shift[1] + data[i + 2] * shift[2]) / size);
  return lowest > size / 2;
}

const POSITION_AXIS: Partial<Record<BvhChannel, 0 | 1 | 2>> = { Xposition: 0, Yposition: 1, Zposition: 2 };
