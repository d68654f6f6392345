import type { WorldPoint } from '../../math/vec3.ts';
import type { BvhClip } from './parseBvh.ts';

/**
 * Forward kinematics for a parsed BVH clip.
 *
 * Convention (one, used everywhere in Flipbook3D): a joint's local transform is
 * `translate(T) · R1 · R2 · R3`, where R1..R3 are its rotation channels in the order the
 * CHANNELS line lists them (so intrinsic rotations about the joint's own, successively rotated
 * axes), angles in degrees. World transform = parent world · local.
 *
 * T is the OFFSET with the position channels ADDED to it (as three.js's BVHLoader does), except
 * in a file that restates its OFFSETs ({@link BvhClip.restatesOffsets}: Blender's exports,
 * whose channels hold OFFSET + pose translation), where each position channel REPLACES the OFFSET
 * coordinate it names, the root's included (as Blender's importer does). Adding is the default
 * because the two readings differ only where an OFFSET is non-zero, and there the shared clips
 * mean a delta: the iClone CC_Base_Hip files' ROOT OFFSET is (0 105.2 0) while their Yposition
 * channel hovers near 0-10; adding puts the hips ~1 m above the floor with the feet on it,
 * replacing would sink the figure a metre into the ground. Adding is also what the reference
 * implementation our tests compare against does.
 */

/** Every joint's world position in every frame of a clip, in the file's units. */
export interface BvhPositions {
  frameCount: number;
  /** Joints and End Sites, indexed as in {@link BvhClip.joints}. */
  jointCount: number;
  /** Joint `j` of frame `f` is at `data[(f * jointCount + j) * 3 + 0..2]`. */
  data: Float64Array;
}

const DEG = Math.PI / 180;

/**
 * World positions (x, y, z per joint, file units) of the pose whose channel values start at
 * `values[start]`; writes into `out` (length `3 × joints`) and returns it.
 */
export function bvhPosePositions(
  clip: BvhClip,
  values: ArrayLike<number>,
  start = 0,
  out: Float64Array = new Float64Array(clip.joints.length * 3),
): Float64Array {
  return posePositions(clip, values, start, out, clip.restatesOffsets);
}

/** {@link bvhPosePositions}, with position channels replacing (`restate`) or adding to the OFFSET. */
function posePositions(clip: BvhClip, values: ArrayLike<number>, start: number, out: Float64Array, restate: boolean): Float64Array {
  const joints = clip.joints;
  const rot = new Float64Array(joints.length * 9);
  for (let j = 0; j < joints.length; j++) {
    const joint = joints[j];
    let tx = joint.offset[0];
    let ty = joint.offset[1];
    let tz = joint.offset[2];
    // Local rotation, row-major, built by right-multiplying each channel's axis rotation.
    let m0 = 1, m1 = 0, m2 = 0, m3 = 0, m4 = 1, m5 = 0, m6 = 0, m7 = 0, m8 = 1;
    const channels = joint.channels;
    for (let c = 0; c < channels.length; c++) {
      const v = values[start + joint.channelStart + c];
      const channel = channels[c];
      if (channel === 'Xposition') tx = restate ? v : tx + v;
      else if (channel === 'Yposition') ty = restate ? v : ty + v;
      else if (channel === 'Zposition') tz = restate ? v : tz + v;
      else {
        const a = v * DEG;
        const cs = Math.cos(a);
        const sn = Math.sin(a);
        if (channel === 'Xrotation') {
          // M·Rx: column 1 ← c·col1 + s·col2, column 2 ← −s·col1 + c·col2
          const a1 = m1, a4 = m4, a7 = m7;
          m1 = cs * a1 + sn * m2; m2 = cs * m2 - sn * a1;
          m4 = cs * a4 + sn * m5; m5 = cs * m5 - sn * a4;
          m7 = cs * a7 + sn * m8; m8 = cs * m8 - sn * a7;
        } else if (channel === 'Yrotation') {
          // M·Ry: column 0 ← c·col0 − s·col2, column 2 ← s·col0 + c·col2
          const a0 = m0, a3 = m3, a6 = m6;
          m0 = cs * a0 - sn * m2; m2 = sn * a0 + cs * m2;
          m3 = cs * a3 - sn * m5; m5 = sn * a3 + cs * m5;
          m6 = cs * a6 - sn * m8; m8 = sn * a6 + cs * m8;
        } else {
          // M·Rz: column 0 ← c·col0 + s·col1, column 1 ← −s·col0 + c·col1
          const a0 = m0, a3 = m3, a6 = m6;
          m0 = cs * a0 + sn * m1; m1 = cs * m1 - sn * a0;
          m3 = cs * a3 + sn * m4; m4 = cs * m4 - sn * a3;
          m6 = cs * a6 + sn * m7; m7 = cs * m7 - sn * a6;
        }
      }
    }
    const r = j * 9;
    const o = j * 3;
    if (joint.parent < 0) {
      out[o] = tx;
      out[o + 1] = ty;
      out[o + 2] = tz;
      rot[r] = m0; rot[r + 1] = m1; rot[r + 2] = m2;
      rot[r + 3] = m3; rot[r + 4] = m4; rot[r + 5] = m5;
      rot[r + 6] = m6; rot[r + 7] = m7; rot[r + 8] = m8;
      continue;
    }
    const pr = joint.parent * 9;
    const po = joint.parent * 3;
    const p0 = rot[pr], p1 = rot[pr + 1], p2 = rot[pr + 2];
    const p3 = rot[pr + 3], p4 = rot[pr + 4], p5 = rot[pr + 5];
    const p6 = rot[pr + 6], p7 = rot[pr + 7], p8 = rot[pr + 8];
    out[o] = out[po] + p0 * tx + p1 * ty + p2 * tz;
    out[o + 1] = out[po + 1] + p3 * tx + p4 * ty + p5 * tz;
    out[o + 2] = out[po + 2] + p6 * tx + p7 * ty + p8 * tz;
    rot[r] = p0 * m0 + p1 * m3 + p2 * m6;
    rot[r + 1] = p0 * m1 + p1 * m4 + p2 * m7;
    rot[r + 2] = p0 * m2 + p1 * m5 + p2 * m8;
    rot[r + 3] = p3 * m0 + p4 * m3 + p5 * m6;
    rot[r + 4] = p3 * m1 + p4 * m4 + p5 * m7;
    rot[r + 5] = p3 * m2 + p4 * m5 + p5 * m8;
    rot[r + 6] = p6 * m0 + p7 * m3 + p8 * m6;
    rot[r + 7] = p6 * m1 + p7 * m4 + p8 * m7;
    rot[r + 8] = p6 * m2 + p7 * m5 + p8 * m8;
  }
  return out;
}

/** World positions in frame `frame` (0-based); see {@link bvhPosePositions}. Throws if out of range. */
export function bvhFramePositions(clip: BvhClip, frame: number, out?: Float64Array): Float64Array {
  if (!Number.isInteger(frame) || frame < 0 || frame >= clip.frameCount) {
    throw new Error(`bvhFramePositions: frame ${frame} is outside 0..${clip.frameCount - 1}`);
  }
  return bvhPosePositions(clip, clip.values, frame * clip.channelCount, out);
}

/**
 * The OFFSET-only pose: every joint at its OFFSET, no rotation (every channel zero, read by
 * adding, whichever convention the file uses). For some rigs (iClone) not a natural stance.
 */
export function bvhOffsetPositions(clip: BvhClip): Float64Array {
  return posePositions(clip, new Float64Array(clip.channelCount), 0, new Float64Array(clip.joints.length * 3), false);
}

/** World positions of every joint in every frame. */
export function bvhClipPositions(clip: BvhClip): BvhPositions {
  const n = clip.joints.length * 3;
  const data = new Float64Array(clip.frameCount * n);
  for (let f = 0; f < clip.frameCount; f++) {
    bvhPosePositions(clip, clip.values, f * clip.channelCount, data.subarray(f * n, (f + 1) * n));
  }
  return { frameCount: clip.frameCount, jointCount: clip.joints.length, data };
}

/** Joint `joint`'s position in frame `frame` as a fresh point. */
export function bvhPositionAt(positions: BvhPositions, frame: number, joint: number): WorldPoint {
  const i = (frame * positions.jointCount + joint) * 3;
  return [positions.data[i], positions.data[i + 1], positions.data[i + 2]];
}
