import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { arbSkeleton } from '../../test-support/randomScenes.ts';
import { makeSkeleton } from './skeleton.ts';
import { strokeChains } from './strokeChains.ts';
import { bipedTemplate } from './templates.ts';

const names = (s: ReturnType<typeof bipedTemplate>, chains: number[][]) => chains.map((c) => c.map((j) => s.joints[j].name).join('-'));

describe('strokeChains', () => {
  it('draws a lone joint as a line of one joint, and two joints as one line', () => {
    const lone = makeSkeleton({ joints: [{ name: 'a', rest: [0, 0, 0] }], segments: [] });
    expect(strokeChains(lone)).toEqual([[0]]);
    const stick = makeSkeleton({ joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [1, 0, 0] }], segments: [['a', 'b']] });
    expect(strokeChains(stick)).toEqual([[0, 1]]);
  });

  it('draws the biped as a stick figure: spine to head, shoulder line, arms, hip-to-ankle legs, feet', () => {
    const biped = bipedTemplate();
    expect(names(biped, strokeChains(biped))).toEqual([
      'hips-spine-chest-neck-head',
      'leftShoulder-chest-rightShoulder',
      'leftShoulder-leftElbow-leftWrist',
      'rightShoulder-rightElbow-rightWrist',
      'hips-leftHip-leftKnee-leftAnkle',
      'leftAnkle-leftToe',
      'hips-rightHip-rightKnee-rightAnkle',
      'rightAnkle-rightToe',
    ]);
  });

  it('breaks a line at a sharp turn and closes a loop on its first joint', () => {
    const square = makeSkeleton({
      joints: [
        { name: 'a', rest: [0, 0, 0] },
        { name: 'b', rest: [1, 0, 0] },
        { name: 'c', rest: [1, 1, 0] },
        { name: 'd', rest: [0, 1.02, 0] },
      ],
      segments: [['a', 'b'], ['b', 'c'], ['c', 'd'], ['d', 'a']],
    });
    // Every corner turns 90°, beyond the 60° a line bends through: four strokes.
    expect(strokeChains(square)).toHaveLength(4);
    // A loose bend of 30° at each of twelve corners: one closed line.
    const dodecagon = makeSkeleton({
      joints: Array.from({ length: 12 }, (_, i) => ({ name: `j${i}`, rest: [Math.cos((i * Math.PI) / 6), Math.sin((i * Math.PI) / 6), 0] as [number, number, number] })),
      segments: Array.from({ length: 12 }, (_, i) => [`j${i}`, `j${(i + 1) % 12}`] as [string, string]),
    });
    const loop = strokeChains(dodecagon);
    expect(loop).toHaveLength(1);
    expect(loop[0]).toHaveLength(13);
    expect(loop[0][0]).toBe(loop[0][12]);
  });

  it('puts every segment in exactly one line, consecutive joints joined by a segment, on any skeleton (seeded)', () => {
    fc.assert(
      fc.property(arbSkeleton({ cycles: true }), (skeleton) => {
        const chains = strokeChains(skeleton);
        const seen = new Map<string, number>();
        for (const c of chains) {
          for (let i = 1; i < c.length; i++) {
            const key = c[i - 1] < c[i] ? `${c[i - 1]} ${c[i]}` : `${c[i]} ${c[i - 1]}`;
            seen.set(key, (seen.get(key) ?? 0) + 1);
          }
        }
        expect(seen.size).toBe(skeleton.segments.length);
        for (const s of skeleton.segments) expect(seen.get(s.a < s.b ? `${s.a} ${s.b}` : `${s.b} ${s.a}`)).toBe(1);
      }),
      { seed: 7, numRuns: 300 },
    );
  });
});
