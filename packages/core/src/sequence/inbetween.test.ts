import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { distance, type WorldPoint } from '../math/vec3.ts';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { straightArm } from '../../test-support/skeletonFixtures.ts';
import { easeTiming, inbetweenRig, sampleInbetween, type PoseKey } from './inbetween.ts';

const arm = straightArm();
const rig = inbetweenRig(arm, 0);
const at = (deg: number, shift = 0): WorldPoint[] => {
  const r = (deg * Math.PI) / 180;
  return [[shift, 0, 0], [shift + Math.cos(r), Math.sin(r), 0], [shift + 2 * Math.cos(r), 2 * Math.sin(r), 0]];
};

describe('sampleInbetween (splines through the joint nodes)', () => {
  it('passes through every key and holds the first and last pose outside them', () => {
    const keys: PoseKey[] = [{ time: 0, positions: at(0) }, { time: 8, positions: at(60) }, { time: 12, positions: at(90, 1) }];
    for (const k of keys) sampleInbetween(rig, keys, k.time).forEach((p, j) => expectVecClose(p, k.positions[j], 1e-12, `t=${k.time}`));
    sampleInbetween(rig, keys, -5).forEach((p, j) => expectVecClose(p, keys[0].positions[j], 0));
    sampleInbetween(rig, keys, 99).forEach((p, j) => expectVecClose(p, keys[2].positions[j], 0));
  });

  it('turns a limb halfway between two keys to exactly the middle angle', () => {
    const keys: PoseKey[] = [{ time: 0, positions: at(0) }, { time: 10, positions: at(90) }];
    sampleInbetween(rig, keys, 5).forEach((p, j) => expectVecClose(p, at(45)[j], 1e-12, `joint ${j}`));
  });

  it('holds a hold key until the next key', () => {
    const keys: PoseKey[] = [{ time: 0, positions: at(0), hold: true }, { time: 4, positions: at(90) }];
    sampleInbetween(rig, keys, 3.99).forEach((p, j) => expectVecClose(p, at(0)[j], 0));
  });

  it('eases: full slow-out leaves the key at rest, no ease keeps linear timing', () => {
    expect(easeTiming(0.5, 0, 0)).toBeCloseTo(0.5, 15);
    expect(easeTiming(0.25, 0, 0)).toBeCloseTo(0.25, 15);
    // Full ease on both sides is the smoothstep-like Bézier 3u² - 2u³.
    expect(easeTiming(0.25, 1, 1)).toBeCloseTo(3 * 0.0625 - 2 * 0.015625, 15);
    const slope = (e: number) => easeTiming(1e-6, e, 0) / 1e-6;
    expect(slope(1)).toBeLessThan(1e-5);
    expect(slope(0)).toBeCloseTo(1, 4);
  });

  it('keeps every segment length exact at any time, over random keys', () => {
    const angle = fc.double({ min: -180, max: 180, noNaN: true });
    fc.assert(
      fc.property(fc.array(fc.tuple(angle, fc.double({ min: -2, max: 2, noNaN: true })), { minLength: 2, maxLength: 6 }), fc.double({ min: 0, max: 1, noNaN: true }), (poses, f) => {
        const keys: PoseKey[] = poses.map(([a, s], i) => ({ time: i * 3 + (i % 2), positions: at(a, s), easeIn: (i % 3) / 2, easeOut: (i % 2) / 2 }));
        const t = f * keys[keys.length - 1].time;
        const pts = sampleInbetween(rig, keys, t);
        for (const s of arm.segments) expect(Math.abs(distance(pts[s.a], pts[s.b]) - s.length)).toBeLessThan(1e-12);
      }),
      { seed: 11, numRuns: 300 },
    );
  });
});
