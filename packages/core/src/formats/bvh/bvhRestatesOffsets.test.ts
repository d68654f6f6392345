/// <reference types="node" />
import fc from 'fast-check';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { listMocapClips, readMocapClip } from '../../../test-support/mocapClips.ts';
import { length, type Vec3 } from '../../math/vec3.ts';
import { bvhFramePositions, bvhOffsetPositions } from './bvhForwardKinematics.ts';
import { fromBvhAxes } from './bvhUpAxis.ts';
import { parseBvh, type BvhChannel, type BvhClip } from './parseBvh.ts';

const fixtures = join(dirname(fileURLToPath(import.meta.url)), 'fixtures');

function parse(text: string): BvhClip {
  const r = parseBvh(text);
  if (!r.ok) throw new Error(r.error);
  return r.clip;
}

/** The clip's hierarchy with `channels` in place of each joint's (and `offsets` of some), and `frames` as its motion. */
function bvhText(clip: BvhClip, channels: BvhChannel[][], frames: number[][], offsets: Map<number, Vec3>): string {
  const lines = ['HIERARCHY'];
  const write = (j: number, depth: number): void => {
    const joint = clip.joints[j];
    const pad = '  '.repeat(depth);
    lines.push(`${pad}${joint.endSite ? 'End Site' : `${joint.parent < 0 ? 'ROOT' : 'JOINT'} ${joint.name}`}`, `${pad}{`, `${pad}  OFFSET ${(offsets.get(j) ?? joint.offset).join(' ')}`);
    if (!joint.endSite) lines.push(`${pad}  CHANNELS ${channels[j].length} ${channels[j].join(' ')}`);
    clip.joints.forEach((c, i) => c.parent === j && write(i, depth + 1));
    lines.push(`${pad}}`);
  };
  clip.joints.forEach((joint, j) => joint.parent < 0 && write(j, 0));
  lines.push('MOTION', `Frames: ${frames.length}`, `Frame Time: ${clip.frameTime}`, ...frames.map((f) => f.join(' ')));
  return `${lines.join('\n')}\n`;
}

/** Largest distance between the two clips' joints over `frames`, over the largest distance from the origin. */
function relativeError(a: BvhClip, b: BvhClip, frames: number[], turnA: (p: Vec3) => Vec3 = (p) => p): number {
  let worst = 0;
  let size = 0;
  for (const f of frames) {
    const pa = bvhFramePositions(a, f);
    const pb = bvhFramePositions(b, f);
    for (let j = 0; j < a.joints.length; j++) {
      const p = turnA([pa[j * 3], pa[j * 3 + 1], pa[j * 3 + 2]]);
      const q: Vec3 = [pb[j * 3], pb[j * 3 + 1], pb[j * 3 + 2]];
      size = Math.max(size, length(q));
      worst = Math.max(worst, Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
    }
  }
  return worst / size;
}

describe('bvhRestatesOffsets on the degenerate cases', () => {
  const text = (root: string, joint: string, offset: string, frame: string): string => `HIERARCHY
ROOT a { OFFSET 0 1 0 CHANNELS ${root.split(' ').filter(Boolean).length} ${root}
  JOINT b { OFFSET ${offset} CHANNELS ${joint.split(' ').filter(Boolean).length} ${joint}
    End Site { OFFSET 0 1 0 } } }
MOTION
Frames: 1
Frame Time: 0.1
${frame}
`;

  it('reads a root alone by where the figure stands: added, floating by its OFFSET, it restates (Blender with every bone connected)', () => {
    // The root rests 1 up, b hangs 0.9 below it. The root's channels do not vote: a Blender root
    // lying on the floor holds a height near 0, as an iClone root's move from its OFFSET does.
    const feet = (y: string) => parse(text('Yposition', 'Zrotation', '0 -0.9 0', `${y} 0`)).restatesOffsets;
    expect(feet('1.05')).toBe(true);
    expect(feet('0.08')).toBe(false);
    // Added, b at 0.6; replaced, at −0.4: the nearer the floor wins.
    expect(feet('0.5')).toBe(true);
    expect(feet('0.3')).toBe(false);
  });

  it('adds when the joint with position channels has an OFFSET of 0 on their coordinates', () => {
    expect(parse(text('', 'Xposition Zposition', '0 2 0', '0 0')).restatesOffsets).toBe(false);
  });

  it('adds in a file without frames', () => {
    expect(parse(text('', 'Yposition', '0 2 0', '').replace('Frames: 1', 'Frames: 0')).restatesOffsets).toBe(false);
  });

  it('restates when the joint’s channel sits within a tenth of its OFFSET, and replaces only that coordinate, the root’s too', () => {
    const clip = parse(text('Yposition', 'Yposition', '3 2 0', '0.5 2.125'));
    expect(clip.restatesOffsets).toBe(true);
    // Root: OFFSET (0, 1, 0) with y replaced by 0.5; b: root + (3, 2.125, 0); the End Site 1 above b.
    expect(Array.from(bvhFramePositions(clip, 0))).toEqual([0, 0.5, 0, 3, 2.625, 0, 3, 3.625, 0]);
    // The OFFSET pose stays the OFFSETs, not the root at 0 and b on a.
    expect(Array.from(bvhOffsetPositions(clip))).toEqual([0, 1, 0, 3, 3, 0, 3, 4, 0]);
  });

  it('counts a channel as on its OFFSET coordinate within a tenth of it, and as no vote just beyond', () => {
    expect(parse(text('', 'Yposition', '3 2 0', '2.19')).restatesOffsets).toBe(true);
    expect(parse(text('', 'Yposition', '3 2 0', '2.21')).restatesOffsets).toBe(false);
    // A coordinate under a tenth of the OFFSET's length does not vote: here y is 0.1 of 3.
    expect(parse(text('', 'Yposition', '30 2 0', '2')).restatesOffsets).toBe(false);
  });

  it('without a vote, replaces where adding would float the figure by its root OFFSET (a Blender root crouching)', () => {
    // The hips rest 1 up; crouched at 0.55 (no vote either way), the feet 0.95 below them.
    const crouch = (heights: number[], offset = '0 1 0') => `HIERARCHY
ROOT hips { OFFSET ${offset} CHANNELS 3 Xposition Yposition Zposition
  JOINT foot { OFFSET 0 -0.95 0 CHANNELS 1 Xrotation
    End Site { OFFSET 0 0 0.2 } } }
MOTION
Frames: ${heights.length}
Frame Time: 0.1
${heights.map((y, t) => `${0.1 * t} ${y} 0 0`).join('\n')}
`;
    const clip = parse(crouch([1, 0.6, 0.55, 0.55, 0.5, 0.55, 0.7]));
    expect(clip.restatesOffsets).toBe(true);
    expect(Math.min(...[1, 2].map((j) => bvhFramePositions(clip, 4)[3 * j + 1]))).toBeCloseTo(-0.45, 12);
    // The same channels meant as a move from the OFFSET (a capture that rises half a unit and
    // back, its feet on the floor at first): the feet come within half the OFFSET of the floor.
    expect(parse(crouch([0, 0.45, 0.5, 0.55, 0.5, 0.4, 0])).restatesOffsets).toBe(false);
  });

  it('weighs the channels, so that a bone moved off its OFFSET does not outvote the still ones', () => {
    // b sits on its OFFSET in x and z, moves 0.5 in y (no vote); the root's y sits near 0 (a vote to add).
    const moved = `HIERARCHY
ROOT a { OFFSET 0 1 0 CHANNELS 1 Yposition
  JOINT b { OFFSET 2 1 -2 CHANNELS 3 Xposition Yposition Zposition
    End Site { OFFSET 0 1 0 } } }
MOTION
Frames: 3
Frame Time: 0.1
0.02 2 1.5 -2
0.03 2.01 1.6 -2
0.01 1.99 1.5 -1.98
`;
    expect(parse(moved).restatesOffsets).toBe(true);
  });
});

describe('a Blender 3.4 export of a shared clip (fixtures/README.md)', () => {
  const original = parse(readMocapClip(listMocapClips().find((c) => c.file === 'facebookresearch__fairmotion/cmu_01_01_playground_forward_jumps.bvh')!));
  const exported = (name: string): BvhClip => parse(readFileSync(join(fixtures, name), 'utf8'));
  // Blender imported the clip Y up and wrote its own Z-up space: the file's (x, y, z) is the original's (x, −z, y).
  const turn = (p: Vec3): Vec3 => fromBvhAxes(p, 'Z');

  it('with default settings restates its OFFSETs and reads as the original clip to 1e-5 of the figure’s size', () => {
    const clip = exported('blender-3.4-default-export.bvh');
    expect(clip.restatesOffsets).toBe(true);
    expect(clip.joints.map((j) => j.name)).toEqual(original.joints.map((j) => j.name));
    expect(relativeError(clip, original, [0, 1, 2], turn)).toBeLessThan(1e-5);
    // Read by adding, as before, the limbs come out about twice as long.
    expect(relativeError({ ...clip, restatesOffsets: false }, original, [0, 1, 2], turn)).toBeGreaterThan(0.3);
  });

  it('with Root Translation Only adds, and reads as the original clip to 1e-5 of the figure’s size', () => {
    const clip = exported('blender-3.4-root-translation-only-export.bvh');
    expect(clip.restatesOffsets).toBe(false);
    expect(relativeError(clip, original, [0, 1, 2], turn)).toBeLessThan(1e-5);
  });
});

describe('any clip rewritten in Blender’s convention reads as the original', () => {
  const clips = listMocapClips();
  const picks = ['cgspeed-motionbuilder', 'cgspeed-3dsmax', 'daz', 'iclone', 'asf-names', 'makehuman'].map((family) => parse(readMocapClip(clips.find((c) => c.family === family)!)));
  picks.push(parse(readMocapClip(clips.find((c) => c.root === 'RL_BoneRoot')!)));
  const POSITIONS: BvhChannel[] = ['Xposition', 'Yposition', 'Zposition'];
  const AXIS: Partial<Record<BvhChannel, number>> = { Xposition: 0, Yposition: 1, Zposition: 2 };

  it('with position channels given to a random set of joints, any of X/Y/Z anywhere in the list, moved by up to 5% of their OFFSET (seeded)', () => {
    const arbitrary = fc.record({
      clip: fc.integer({ min: 0, max: picks.length - 1 }),
      first: fc.nat(),
      frames: fc.integer({ min: 1, max: 3 }),
      // The shared clips' roots sit at (0 0 0) but for iClone's (0 105.2 0): any OFFSET, to replace.
      rootOffset: fc.array(fc.double({ min: -100, max: 100, noNaN: true }), { minLength: 3, maxLength: 3 }),
      // Per joint: which position channels it gains (bit mask, 0 = none), where they go, how far it moves.
      gains: fc.array(fc.record({ mask: fc.integer({ min: 0, max: 7 }), at: fc.array(fc.nat(6), { minLength: 3, maxLength: 3 }), moves: fc.array(fc.double({ min: -0.05, max: 0.05, noNaN: true }), { minLength: 9, maxLength: 9 }) }), { minLength: 200, maxLength: 200 }),
    });
    fc.assert(
      fc.property(arbitrary, ({ clip: k, first, frames: count, rootOffset, gains }) => {
        const clip = picks[k];
        const start = first % (clip.frameCount - count + 1);
        const frames = Array.from({ length: count }, (_, i) => start + i);
        const channels = clip.joints.map((joint, j) => {
          const list = [...joint.channels];
          if (joint.parent < 0 || joint.endSite) return list;
          POSITIONS.forEach((c, axis) => {
            if (gains[j % gains.length].mask & (1 << axis) && !list.includes(c)) list.splice(gains[j % gains.length].at[axis] % (list.length + 1), 0, c);
          });
          return list;
        });
        // Blender's exporter gives position channels only to bones with an OFFSET: some joint must vote.
        fc.pre(clip.joints.some((joint, j) => joint.parent >= 0 && channels[j].some((c) => AXIS[c] !== undefined && joint.offset[AXIS[c]!] !== 0)));
        const root = clip.joints.findIndex((joint) => joint.parent < 0);
        const offsets = new Map([[root, rootOffset as Vec3]]);
        const offsetOf = (j: number): Vec3 => offsets.get(j) ?? clip.joints[j].offset;
        const adding: number[][] = [];
        const restating: number[][] = [];
        for (const [n, f] of frames.entries()) {
          const a: number[] = [];
          const r: number[] = [];
          clip.joints.forEach((joint, j) => {
            const size = length(offsetOf(j));
            for (const c of channels[j]) {
              const own = joint.channels.indexOf(c);
              const axis = AXIS[c];
              // A gained channel moves the joint by a small delta; the file's own channels keep their values.
              const v = own >= 0 ? clip.values[f * clip.channelCount + joint.channelStart + own] : gains[j % gains.length].moves[n * 3 + axis!] * size;
              a.push(v);
              r.push(axis === undefined ? v : offsetOf(j)[axis] + v);
            }
          });
          adding.push(a);
          restating.push(r);
        }
        const added = parse(bvhText(clip, channels, adding, offsets));
        const restated = parse(bvhText(clip, channels, restating, offsets));
        expect([added.restatesOffsets, restated.restatesOffsets]).toEqual([false, true]);
        expect(relativeError(restated, added, frames.map((_, i) => i))).toBeLessThan(1e-12);
      }),
      { seed: 17, numRuns: 60 },
    );
  });
});
