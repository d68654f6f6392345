import fc from 'fast-check';
import { Quaternion, Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import { readBvhOurs as readBackOurs, readBvhThree as readBackThree, worstNamedError as worstError } from '../../../test-support/exportReaders.ts';
import { listMocapClips, readMocapClip } from '../../../test-support/mocapClips.ts';
import { closedQuad } from '../../../test-support/skeletonFixtures.ts';
import type { WorldPoint } from '../../math/vec3.ts';
import { makeSkeleton, type Skeleton } from '../../skeleton/skeleton.ts';
import { figureHeight } from '../checkMotion.ts';
import { bvhClipPositions, bvhPositionAt } from './bvhForwardKinematics.ts';
import { parseBvh, type BvhClip } from './parseBvh.ts';
import { writeBvh } from './writeBvh.ts';

/** Every joint (End Sites included) as a point, linked to its parent, moving as the clip moves. */
function clipAsPoints(clip: BvhClip, frameStep: number): { skeleton: Skeleton; frames: WorldPoint[][] } {
  const pos = bvhClipPositions(clip);
  const rest0 = clip.joints.map((_, j) => bvhPositionAt(pos, 0, j));
  const skeleton = makeSkeleton({
    joints: clip.joints.map((j, i) => ({ name: j.name, rest: rest0[i] })),
    segments: clip.joints.filter((j) => j.parent >= 0).map((j) => [clip.joints[j.parent].name, j.name]),
  });
  const frames: WorldPoint[][] = [];
  for (let f = 0; f < clip.frameCount; f += frameStep) frames.push(clip.joints.map((_, j) => bvhPositionAt(pos, f, j)));
  return { skeleton, frames };
}

function parseOrThrow(text: string): BvhClip {
  const r = parseBvh(text);
  if (!r.ok) throw new Error(r.error);
  return r.clip;
}

describe('writeBvh', () => {
  it('writes a lone joint as a ROOT with a short End Site, and refuses an empty skeleton or a bad frame', () => {
    const lone = makeSkeleton({ joints: [{ name: 'a', rest: [0, 0, 0] }], segments: [] });
    const out = writeBvh(lone, { frames: [[[1, 2, 3]]], fps: 24 });
    expect(out.text).toContain('\tEnd Site\n\t{\n\t\tOFFSET 0.000000 0.001000 0.000000\n\t}');
    expect(worstError(['a'], [[[1, 2, 3]]], readBackOurs(out.text))).toBe(0);
    expect(() => writeBvh({ joints: [], segments: [] }, { frames: [], fps: 24 })).toThrow('writeBvh: the skeleton has no joints');
    expect(() => writeBvh(lone, { frames: [[[0, Number.NaN, 0]]], fps: 24 })).toThrow('writeBvh: frame 0, joint "a": position is not three finite numbers');
    expect(() => writeBvh(lone, { frames: [], fps: 0 })).toThrow('writeBvh: fps must be a positive number, got 0');
  });

  it('writes a single segment as a ROOT with six channels, OFFSET 0 0 0, and a three-channel child with an End Site', () => {
    const skeleton = makeSkeleton({
      joints: [
        { name: 'hip', rest: [0, 1, 0] },
        { name: 'knee', rest: [0, 0.5, 0] },
      ],
      segments: [['hip', 'knee']],
    });
    const { text } = writeBvh(skeleton, { frames: [[[0, 1, 0], [0.5, 1, 0]]], fps: 24 }, { root: 0, decimals: 3 });
    expect(text).toBe(
      [
        'HIERARCHY',
        'ROOT hip',
        '{',
        '\tOFFSET 0.000 0.000 0.000',
        '\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation',
        '\tJOINT knee',
        '\t{',
        '\t\tOFFSET 0.000 -0.500 0.000',
        '\t\tCHANNELS 3 Zrotation Xrotation Yrotation',
        '\t\tEnd Site',
        '\t\t{',
        '\t\t\tOFFSET 0.000 -0.125 0.000',
        '\t\t}',
        '\t}',
        '}',
        'MOTION',
        'Frames: 1',
        'Frame Time: 0.04166666667',
        // The thigh swings from straight down to +x: +90° about z at the hip.
        '0.000 1.000 0.000 90.000 0.000 0.000 0.000 0.000 0.000',
        '',
      ].join('\n'),
    );
  });

  it('breaks a closed quad at one segment, says which, and still puts every corner where it was', () => {
    const skeleton = closedQuad();
    const frames: WorldPoint[][] = [
      skeleton.joints.map((j) => j.rest),
      // A quarter turn about z and a shift.
      skeleton.joints.map((j): WorldPoint => [j.rest[1] + 2, -j.rest[0], j.rest[2] + 0.5]),
    ];
    const out = writeBvh(skeleton, { frames, fps: 30 });
    expect(out.brokenSegments).toHaveLength(1);
    expect(['a>b', 'b>c', 'c>d', 'd>a']).toContain(out.brokenSegments[0]);
    const names = skeleton.joints.map((j) => j.name);
    expect(worstError(names, frames, readBackOurs(out.text))).toBeLessThan(1e-5);
    expect(worstError(names, frames, readBackThree(out.text))).toBeLessThan(1e-5);
  });

  it('hangs the parts of a disconnected skeleton under a still flipbook_root and moves each part', () => {
    const skeleton = makeSkeleton({
      joints: [
        { name: 'a', rest: [0, 0, 0] },
        { name: 'b', rest: [0, 1, 0] },
        { name: 'lone', rest: [3, 0, 0] },
      ],
      segments: [['a', 'b']],
    });
    const frames: WorldPoint[][] = [
      [[0, 0, 0], [0, 1, 0], [3, 0, 0]],
      [[1, 0, 0], [1, 0, 1], [4, 2, 0]],
    ];
    const out = writeBvh(skeleton, { frames, fps: 12 });
    expect(out.text).toContain('ROOT flipbook_root');
    expect(out.text.match(/CHANNELS 6/g)).toHaveLength(3);
    expect(worstError(['a', 'b', 'lone'], frames, readBackOurs(out.text))).toBeLessThan(1e-5);
    expect(worstError(['a', 'b', 'lone'], frames, readBackThree(out.text))).toBeLessThan(1e-5);
  });

  it('names biped points with the Mixamo preset and keeps other names, made unique single tokens', () => {
    const skeleton = makeSkeleton({
      joints: [
        { name: 'hips', rest: [0, 1, 0] },
        { name: 'spine', rest: [0, 1.2, 0] },
        { name: 'tail tip', rest: [0, 1, -0.3] },
        { name: 'tail_tip', rest: [0, 0.9, -0.4] },
      ],
      segments: [
        ['hips', 'spine'],
        ['hips', 'tail tip'],
        ['tail tip', 'tail_tip'],
      ],
    });
    const rest = skeleton.joints.map((j) => j.rest);
    const out = writeBvh(skeleton, { frames: [rest], fps: 24 }, { naming: 'mixamo' });
    expect(out.jointNames).toEqual(['mixamorig:Hips', 'mixamorig:Spine', 'tail_tip', 'tail_tip_2']);
    expect(out.text).toContain('ROOT mixamorig:Hips');
    expect(worstError(out.jointNames, [rest], readBackThree(out.text))).toBeLessThan(1e-5);
  });

  it('gives a stretching segment position channels with OFFSET 0 0 0, so both reader conventions land it exactly', () => {
    const skeleton = makeSkeleton({
      joints: [
        { name: 'hip', rest: [0, 1, 0] },
        { name: 'knee', rest: [0, 0.5, 0] },
        { name: 'ankle', rest: [0, 0, 0] },
      ],
      segments: [
        ['hip', 'knee'],
        ['knee', 'ankle'],
      ],
    });
    const frames: WorldPoint[][] = [
      [[0, 1, 0], [0, 0.5, 0], [0, 0, 0]],
      // The shin grows by a fifth and swings forward.
      [[0, 1, 0], [0, 0.5, 0], [0, 0.5 - 0.6 * Math.cos(0.4), 0.6 * Math.sin(0.4)]],
    ];
    const out = writeBvh(skeleton, { frames, fps: 24 });
    expect(out.stretchedJoints).toEqual(['ankle']);
    expect(out.text).toMatch(/JOINT ankle\n\t\t\{\n\t\t\tOFFSET 0\.000000 0\.000000 0\.000000\n\t\t\tCHANNELS 6 Xposition/);
    const names = ['hip', 'knee', 'ankle'];
    expect(worstError(names, frames, readBackOurs(out.text))).toBeLessThan(1e-6);
    expect(worstError(names, frames, readBackThree(out.text))).toBeLessThan(1e-6);
    // Where position channels are, the OFFSET is 0: adding and replacing readers agree (bvhRestatesOffsets).
    const moving = parseOrThrow(out.text).joints.filter((j) => j.channels.includes('Xposition'));
    expect(moving.map((j) => j.name)).toEqual(['knee', 'ankle']);
    expect(moving.map((j) => j.offset)).toEqual([[0, 0, 0], [0, 0, 0]]);
    expect(writeBvh(skeleton, { frames: [frames[0]], fps: 24 }).stretchedJoints).toEqual([]);
  });

  it('roots a Mixamo-named export at the hips even when another joint is more central', () => {
    const skeleton = makeSkeleton({
      joints: [
        { name: 'neck', rest: [0, 1.5, 0] },
        { name: 'chest', rest: [0, 1.3, 0] },
        { name: 'spine', rest: [0, 1.1, 0] },
        { name: 'hips', rest: [0, 0.9, 0] },
      ],
      segments: [
        ['neck', 'chest'],
        ['chest', 'spine'],
        ['spine', 'hips'],
      ],
    });
    const rest = [skeleton.joints.map((j) => j.rest)];
    expect(writeBvh(skeleton, { frames: rest, fps: 24 }).text).toContain('ROOT chest');
    expect(writeBvh(skeleton, { frames: rest, fps: 24 }, { naming: 'mixamo' }).text).toContain('ROOT mixamorig:Hips');
  });

  it('writes Z-up centimetres when asked: file point = 100 × (x, −z, y)', () => {
    const skeleton = closedQuad();
    const frames = [skeleton.joints.map((j): WorldPoint => [j.rest[0], j.rest[1], j.rest[2] + 0.25])];
    const out = writeBvh(skeleton, { frames, fps: 24 }, { upAxis: 'Z', unitScale: 100 });
    const names = skeleton.joints.map((j) => j.name);
    const toFile = (p: WorldPoint): WorldPoint => [100 * p[0], -100 * p[2], 100 * p[1]];
    expect(worstError(names, frames, readBackOurs(out.text), toFile)).toBeLessThan(1e-3);
  });

  it('re-reads any rigid motion of a random branching skeleton exactly, with both readers (property)', () => {
    // Random trees with 2–12 joints, each frame a random per-segment rotation of the rest pose.
    const arb = fc.record({
      parents: fc.array(fc.nat(), { minLength: 1, maxLength: 11 }),
      offsets: fc.array(fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true })), { minLength: 12, maxLength: 12 }),
      turns: fc.array(fc.array(fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true })), { minLength: 12, maxLength: 12 }), { minLength: 1, maxLength: 4 }),
    });
    fc.assert(
      fc.property(arb, ({ parents, offsets, turns }) => {
        const n = parents.length + 1;
        const parent = [-1, ...parents.map((p, i) => p % (i + 1))];
        const off = offsets.slice(0, n).map((o): WorldPoint => (Math.hypot(...o) < 0.05 ? [0, 0.5, 0] : o));
        const rest: WorldPoint[] = [];
        for (let j = 0; j < n; j++) rest.push(j === 0 ? [0, 0, 0] : add3(rest[parent[j]], off[j]));
        const skeleton = makeSkeleton({
          joints: rest.map((r, j) => ({ name: `j${j}`, rest: r })),
          segments: parent.slice(1).map((p, i) => [`j${p}`, `j${i + 1}`]),
        });
        // Each frame: every segment vector turned by its own random rotation (lengths kept).
        const frames = turns.map((t) => {
          const pos: WorldPoint[] = [];
          for (let j = 0; j < n; j++) {
            pos.push(j === 0 ? [t[0][0], t[0][1], t[0][2]] : add3(pos[parent[j]], rotateBy(off[j], t[j])));
          }
          return pos;
        });
        const out = writeBvh(skeleton, { frames, fps: 24 }, { decimals: 9 });
        const names = skeleton.joints.map((j) => j.name);
        expect(worstError(names, frames, readBackOurs(out.text))).toBeLessThan(1e-6);
        expect(worstError(names, frames, readBackThree(out.text))).toBeLessThan(1e-6);
      }),
      { seed: 7, numRuns: 60 },
    );
  });

  it.each(listMocapClips().filter((_, i) => i % 5 === 0).map((c) => [c.file, c] as const))(
    're-reads %s, every joint of its full rig, within 1e-4 of the figure height (both readers)',
    (_file, clip) => {
      const source = parseOrThrow(readMocapClip(clip));
      const { skeleton, frames } = clipAsPoints(source, 7);
      const out = writeBvh(skeleton, { frames, fps: clip.trueFps });
      const names = out.jointNames;
      const tol = 1e-4 * figureHeight(skeleton);
      expect(worstError(names, frames, readBackOurs(out.text))).toBeLessThan(tol);
      expect(worstError(names, frames, readBackThree(out.text))).toBeLessThan(tol);
    },
  );
});

function add3(a: WorldPoint, b: WorldPoint): WorldPoint {
  return [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
}

/** `v` turned by the rotation vector `r` (axis × angle in radians, scaled by π). */
function rotateBy(v: WorldPoint, r: [number, number, number]): WorldPoint {
  const q = new Quaternion();
  const axis = new Vector3(...r);
  const angle = axis.length() * Math.PI;
  if (angle > 0) q.setFromAxisAngle(axis.normalize(), angle);
  const out = new Vector3(...v).applyQuaternion(q);
  return [out.x, out.y, out.z];
}
