import fc from 'fast-check';
import { KeyframeTrack, Vector3, type Bone } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { describe, expect, it } from 'vitest';
import { listMocapClips, readMocapClip, type MocapClip } from '../../../test-support/mocapClips.ts';
import { distance, length, type Vec3 } from '../../math/vec3.ts';
import { bvhClipPositions, bvhFramePositions, bvhOffsetPositions, bvhPositionAt, bvhPosePositions } from './bvhForwardKinematics.ts';
import { parseBvh, type BvhClip } from './parseBvh.ts';

function parse(text: string): BvhClip {
  const r = parseBvh(text);
  if (!r.ok) throw new Error(r.error);
  return r.clip;
}

/** A root with the given channels and one joint with the given channels, then an End Site. */
function chain(rootChannels: string, jointChannels: string, jointOffset: string, endOffset: string, frame: string): BvhClip {
  const count = (s: string): number => (s.trim() === '' ? 0 : s.trim().split(/\s+/).length);
  return parse(`HIERARCHY
ROOT a { OFFSET 0 1 0 CHANNELS ${count(rootChannels)} ${rootChannels}
  JOINT b { OFFSET ${jointOffset} CHANNELS ${count(jointChannels)} ${jointChannels}
    End Site { OFFSET ${endOffset} } } }
MOTION
Frames: 1
Frame Time: 0.1
${frame}
`);
}

function expectPoints(actual: Float64Array, expected: Vec3[]): void {
  expect(actual.length).toBe(expected.length * 3);
  expected.forEach((p, j) => p.forEach((v, k) => expect(actual[j * 3 + k]).toBeCloseTo(v, 12)));
}

describe('bvhPosePositions on hand-checked poses', () => {
  it('adds position channels to the OFFSET', () => {
    // Read by adding (this floating toy would be read Blender's way: bvhRestatesOffsets).
    const clip = { ...chain('Xposition Yposition Zposition', '', '0 2 0', '0 3 0', '1 2 3'), restatesOffsets: false };
    expectPoints(bvhFramePositions(clip, 0), [[1, 3, 3], [1, 5, 3], [1, 8, 3]]);
  });

  it('turns children by the parent rotation, in degrees', () => {
    const clip = chain('Zrotation', '', '1 0 0', '1 0 0', '90');
    expectPoints(bvhFramePositions(clip, 0), [[0, 1, 0], [0, 2, 0], [0, 3, 0]]);
  });

  it('composes rotation channels in the listed order: Z then X', () => {
    // Rz(90)·Rx(90)·(0,1,0): Rx takes +Y to +Z, Rz leaves +Z alone.
    const clip = chain('', 'Zrotation Xrotation', '0 0 0', '0 1 0', '90 90');
    expectPoints(bvhFramePositions(clip, 0), [[0, 1, 0], [0, 1, 0], [0, 1, 1]]);
  });

  it('composes rotation channels in the listed order: X then Z', () => {
    // Rx(90)·Rz(90)·(0,1,0): Rz takes +Y to −X, Rx leaves −X alone.
    const clip = chain('', 'Xrotation Zrotation', '0 0 0', '0 1 0', '90 90');
    expectPoints(bvhFramePositions(clip, 0), [[0, 1, 0], [0, 1, 0], [-1, 1, 0]]);
  });

  it('chains world rotations down the hierarchy', () => {
    // Root Ry(90) moves b's offset (1,0,0) to (0,0,−1); the End Site gets Ry(90)·Rx(90)·(0,0,1) = (0,−1,0).
    const clip = chain('Yrotation', 'Xrotation', '1 0 0', '0 0 1', '90 90');
    expectPoints(bvhFramePositions(clip, 0), [[0, 1, 0], [0, 1, -1], [0, 0, -1]]);
  });

  it('gives the OFFSET-only pose with every channel at zero', () => {
    const clip = chain('Xposition Zrotation', 'Yrotation', '1 0 0', '0 2 0', '5 45 30');
    expectPoints(bvhOffsetPositions(clip), [[0, 1, 0], [1, 1, 0], [1, 3, 0]]);
  });

  it('keeps every bone its OFFSET length under any rotations', () => {
    const clip = chain('Xposition Yposition Zposition Yrotation Xrotation Zrotation', 'Zrotation Yrotation Xrotation', '0.3 2 -0.5', '1 -1 2', '0 0 0 0 0 0 0 0 0');
    const angle = fc.double({ min: -720, max: 720, noNaN: true });
    fc.assert(
      fc.property(fc.array(angle, { minLength: 9, maxLength: 9 }), (values) => {
        const p = bvhPosePositions(clip, values);
        const at = (j: number): Vec3 => [p[j * 3], p[j * 3 + 1], p[j * 3 + 2]];
        expect(distance(at(0), at(1))).toBeCloseTo(length(clip.joints[1].offset), 10);
        expect(distance(at(1), at(2))).toBeCloseTo(length(clip.joints[2].offset), 10);
      }),
      { seed: 11, numRuns: 300 },
    );
  });

  it('refuses a frame outside the clip', () => {
    const clip = chain('', '', '0 1 0', '0 1 0', '');
    expect(() => bvhFramePositions(clip, 1)).toThrow('bvhFramePositions: frame 1 is outside 0..0');
  });
});

describe('bvhClipPositions', () => {
  it('holds each frame’s positions at the documented index', () => {
    const clip = parse(readMocapClip(listMocapClips()[1]));
    const all = bvhClipPositions(clip);
    expect([all.frameCount, all.jointCount]).toEqual([clip.frameCount, clip.joints.length]);
    for (const f of [0, 17, clip.frameCount - 1]) {
      const one = bvhFramePositions(clip, f);
      clip.joints.forEach((_, j) => expect(bvhPositionAt(all, f, j)).toEqual([one[j * 3], one[j * 3 + 1], one[j * 3 + 2]]));
    }
  });
});

/**
 * World positions from three.js's BVHLoader, the independent reference. Its keyframe tracks
 * store Float32Array by default, which would cost us 7 digits; KeyframeTrack's buffer types are
 * its documented extension point, switched to Float64Array for the comparison.
 */
function threePositions(text: string, frames: number[]): Map<number, Vec3[]> {
  const proto = KeyframeTrack.prototype as unknown as { ValueBufferType: unknown; TimeBufferType: unknown };
  const saved = [proto.ValueBufferType, proto.TimeBufferType];
  proto.ValueBufferType = Float64Array;
  proto.TimeBufferType = Float64Array;
  try {
    const { skeleton, clip } = new BVHLoader().parse(text);
    const tracks = new Map(clip.tracks.map((t) => [t.name, t.values]));
    const out = new Map<number, Vec3[]>();
    const v = new Vector3();
    for (const f of frames) {
      for (const bone of skeleton.bones) {
        const position = tracks.get(`${bone.name}.position`);
        const quaternion = tracks.get(`${bone.name}.quaternion`);
        if (position) bone.position.fromArray(position, f * 3);
        if (quaternion) bone.quaternion.fromArray(quaternion, f * 4);
      }
      skeleton.bones[0].updateMatrixWorld(true);
      out.set(f, skeleton.bones.map((b: Bone): Vec3 => b.getWorldPosition(v).toArray()));
    }
    return out;
  } finally {
    [proto.ValueBufferType, proto.TimeBufferType] = saved;
  }
}

describe('bvhPosePositions agrees with three.js BVHLoader', () => {
  // One clip of each family; both list joints and End Sites depth-first in file order.
  const clips = listMocapClips();
  const picks: MocapClip[] = ['cgspeed-motionbuilder', 'cgspeed-3dsmax', 'daz', 'iclone', 'asf-names', 'makehuman'].map(
    (family) => clips.find((c) => c.family === family)!,
  );
  picks.push(clips.find((c) => c.root === 'RL_BoneRoot')!);

  for (const c of picks) {
    it(`on ${c.file} (${c.family}) to 1e-9 of the figure's size`, () => {
      const text = readMocapClip(c);
      const clip = parse(text);
      const frames = Array.from({ length: 12 }, (_, i) => Math.floor((i * (clip.frameCount - 1)) / 11));
      const reference = threePositions(text, frames);
      let worst = 0;
      let size = 0;
      for (const f of frames) {
        const ours = bvhFramePositions(clip, f);
        const theirs = reference.get(f)!;
        expect(theirs.length).toBe(clip.joints.length);
        theirs.forEach((p, j) => {
          size = Math.max(size, length(p));
          for (let k = 0; k < 3; k++) worst = Math.max(worst, Math.abs(p[k] - ours[j * 3 + k]));
        });
      }
      expect(worst / size).toBeLessThan(1e-9);
    });
  }
});

describe('bvhPosePositions agrees with three.js BVHLoader on odd channel layouts', () => {
  // three.js adds; so do we, but for a file read Blender's way (bvhRestatesOffsets), which random
  // values make now and then (b's or c's channel on its OFFSET, or no vote and, added, the whole
  // figure more than half the root's OFFSET above the floor): those are left out here, and tested
  // in bvhRestatesOffsets.test.ts.
  it('with position channels on a child joint, mixed in among rotations, in every rotation order', () => {
    const orders = ['Xrotation Yrotation Zrotation', 'Xrotation Zrotation Yrotation', 'Yrotation Xrotation Zrotation', 'Yrotation Zrotation Xrotation', 'Zrotation Xrotation Yrotation', 'Zrotation Yrotation Xrotation'];
    const value = fc.double({ min: -400, max: 400, noNaN: true });
    fc.assert(
      fc.property(fc.constantFrom(...orders), fc.constantFrom(...orders), fc.array(fc.array(value, { minLength: 13, maxLength: 13 }), { minLength: 1, maxLength: 4 }), (rootOrder, jointOrder, frames) => {
        const [r1, r2, r3] = rootOrder.split(' ');
        const text = `HIERARCHY
ROOT a
{
  OFFSET 0 105.2 0
  CHANNELS 6 ${r1} Xposition ${r2} Yposition Zposition ${r3}
  JOINT b
  {
    OFFSET 1.5 -2 0.25
    CHANNELS 4 ${jointOrder.replace(' ', ' Yposition ')}
    JOINT c
    {
      OFFSET 0 -3 1
      CHANNELS 3 Zposition ${jointOrder.split(' ')[0]} Xposition
      End Site
      {
        OFFSET 0 0 2
      }
    }
  }
}
MOTION
Frames: ${frames.length}
Frame Time: 0.1
${frames.map((f) => f.join(' ')).join('\n')}
`;
        const clip = parse(text);
        fc.pre(!clip.restatesOffsets);
        const reference = threePositions(text, frames.map((_, i) => i));
        frames.forEach((_, f) => {
          const ours = bvhFramePositions(clip, f);
          reference.get(f)!.forEach((p, j) => p.forEach((v, k) => expect(ours[j * 3 + k]).toBeCloseTo(v, 9)));
        });
      }),
      { seed: 13, numRuns: 60 },
    );
  });
});

describe('the add-to-OFFSET convention on real files', () => {
  it('puts the iClone figures (ROOT OFFSET 0 105.2 0) on the floor rather than a metre under it', () => {
    for (const c of listMocapClips().filter((m) => m.root === 'CC_Base_Hip')) {
      const clip = parse(readMocapClip(c));
      expect(clip.restatesOffsets, c.file).toBe(false);
      const ankles = clip.joints.flatMap((j, i) => (/^CC_Base_[LR]_Foot$/.test(j.name) ? [i] : []));
      const all = bvhClipPositions(clip);
      let lowest = Infinity;
      for (let f = 0; f < clip.frameCount; f++) for (const a of ankles) lowest = Math.min(lowest, bvhPositionAt(all, f, a)[1]);
      // Ankle joints sit 5-20 cm above the ground (centimetre files).
      expect(lowest, c.file).toBeGreaterThan(3);
      expect(lowest, c.file).toBeLessThan(25);
    }
  });
});
