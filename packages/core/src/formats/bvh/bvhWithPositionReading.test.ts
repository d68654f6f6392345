/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { bvhFramePositions } from './bvhForwardKinematics.ts';
import { bvhWithPositionReading, type BvhPositionReading } from './bvhWithPositionReading.ts';
import { parseBvh, type BvhClip } from './parseBvh.ts';

function fixture(name: string): BvhClip {
  const r = parseBvh(readFileSync(new URL(`fixtures/${name}`, import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error);
  return r.clip;
}

/** Frame 0's vector from joint `from` to joint `to`, file units. */
function bone(clip: BvhClip, from: string, to: string): number[] {
  const p = bvhFramePositions(clip, 0);
  const [a, b] = [from, to].map((name) => clip.joints.findIndex((j) => j.name === name));
  return [0, 1, 2].map((k) => p[b * 3 + k] - p[a * 3 + k]);
}

describe('bvhWithPositionReading', () => {
  const blender = fixture('blender-3.4-default-export.bvh');
  const rootOnly = fixture('blender-3.4-root-translation-only-export.bvh');

  it('keeps the guess with auto and overrides it with add or replace, either way round', () => {
    const read = (clip: BvhClip, reading: BvhPositionReading) => bvhWithPositionReading(clip, reading).restatesOffsets;
    expect([read(blender, 'auto'), read(blender, 'add'), read(blender, 'replace')]).toEqual([true, false, true]);
    expect([read(rootOnly, 'auto'), read(rootOnly, 'add'), read(rootOnly, 'replace')]).toEqual([false, false, true]);
  });

  it('returns the clip itself for auto, and shares its values otherwise', () => {
    expect(bvhWithPositionReading(blender, 'auto')).toBe(blender);
    expect(bvhWithPositionReading(blender, 'add').values).toBe(blender.values);
  });

  it('read by adding, a Blender thigh (LeftUpLeg → LeftLeg, whose position channels hold its OFFSET) is its OFFSET twice', () => {
    const offset = blender.joints.find((j) => j.name === 'LeftLeg')!.offset;
    const replaced = bone(bvhWithPositionReading(blender, 'replace'), 'LeftUpLeg', 'LeftLeg');
    const added = bone(bvhWithPositionReading(blender, 'add'), 'LeftUpLeg', 'LeftLeg');
    const len = (v: number[]) => Math.hypot(...v);
    expect(len(replaced)).toBeCloseTo(len(offset), 5);
    expect(len(added)).toBeCloseTo(2 * len(offset), 5);
  });

  it('throws on a reading that is not one of POSITION_READINGS, naming it', () => {
    expect(() => bvhWithPositionReading(blender, 'both' as 'add')).toThrow('bvhWithPositionReading: reading must be one of auto, add, replace, got "both"');
  });
});
