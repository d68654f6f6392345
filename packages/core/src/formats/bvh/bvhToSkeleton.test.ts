import { describe, expect, it } from 'vitest';
import { listMocapClips, readMocapClip, type MocapClip, type MocapFamily } from '../../../test-support/mocapClips.ts';
import { jointOnParentBvh } from '../../../test-support/bvhFixtures.ts';
import { distance, sub, dot, type WorldPoint } from '../../math/vec3.ts';
import { BIPED_JOINTS, BIPED_SEGMENTS, type BipedJoint } from './bipedJoints.ts';
import { bvhFramePositions } from './bvhForwardKinematics.ts';
import { bvhSkeletonPositions, bvhToSkeleton, type BvhSkeletonOptions, type BvhSkeletonResult } from './bvhToSkeleton.ts';
import { parseBvh, type BvhClip } from './parseBvh.ts';
import { bipedTemplate, lampTemplate, quadrupedTemplate } from '../../skeleton/templates.ts';
import { writeBvh } from './writeBvh.ts';

const clips = listMocapClips();
const parsed = new Map<string, BvhClip>();
function clipOf(c: MocapClip): BvhClip {
  let clip = parsed.get(c.file);
  if (!clip) {
    const r = parseBvh(readMocapClip(c));
    if (!r.ok) throw new Error(r.error);
    clip = r.clip;
    parsed.set(c.file, clip);
  }
  return clip;
}
const first = (family: MocapFamily): MocapClip => clips.find((c) => c.family === family)!;

function made(result: BvhSkeletonResult): Extract<BvhSkeletonResult, { ok: true }> {
  if (!result.ok) throw new Error(result.error);
  return result;
}

/** Units stated by SOURCES.md: CMU ASF units for the cgspeed conversions, centimetres for the retargets. */
const KNOWN_METRES_PER_UNIT: Partial<Record<MocapFamily, number>> = {
  'cgspeed-motionbuilder': 0.056444,
  'cgspeed-3dsmax': 0.056444,
  daz: 0.01,
  iclone: 0.01,
  makehuman: 0.01,
};

describe('bvhToSkeleton majorLimbs', () => {
  it('picks the expected BVH joint for each biped point, per family', () => {
    const expected: Partial<Record<MocapFamily, Partial<Record<BipedJoint, string>>>> = {
      'cgspeed-motionbuilder': { hips: 'Hips', spine: 'Spine', chest: 'Spine1', neck: 'Neck1', head: 'Head', leftShoulder: 'LeftArm', leftWrist: 'LeftHand', leftHip: 'LeftUpLeg', rightAnkle: 'RightFoot', rightToe: 'RightToeBase' },
      'cgspeed-3dsmax': { spine: 'Chest', chest: 'Chest2', neck: 'Neck', leftShoulder: 'LeftShoulder', leftElbow: 'LeftElbow', leftHip: 'LeftHip', leftToe: 'LeftToe' },
      daz: { hips: 'hip', spine: 'abdomen', leftShoulder: 'lShldr', leftHip: 'lThigh', leftKnee: 'lShin', leftToe: 'lFoot_End' },
      iclone: { hips: 'CC_Base_Hip', chest: 'CC_Base_Spine02', rightShoulder: 'CC_Base_R_Upperarm', rightWrist: 'CC_Base_R_Hand', leftToe: 'CC_Base_L_ToeBase' },
      'asf-names': { neck: 'neck1', leftShoulder: 'lshoulder', rightToe: 'righttoebase' },
      makehuman: { neck: 'neck', leftToe: 'toe3-1.l', rightWrist: 'rhand' },
    };
    for (const [family, names] of Object.entries(expected)) {
      const c = first(family as MocapFamily);
      const { skeleton, mapping } = made(bvhToSkeleton(clipOf(c), { majorLimbs: true }));
      expect(mapping.family).toBe(family);
      for (const [b, name] of Object.entries(names)) expect(skeleton.joints[mapping.bipedJoint[b as BipedJoint]!].name, `${family} ${b}`).toBe(name);
    }
  });

  for (const c of clips) {
    it(`gives the 19-point biped with its 18 segments on ${c.file}`, () => {
      const clip = clipOf(c);
      const { skeleton, mapping } = made(bvhToSkeleton(clip, { majorLimbs: true, names: 'biped' }));
      expect(mapping.family).toBe(c.family);
      expect(skeleton.joints.map((j) => j.name).sort()).toEqual([...BIPED_JOINTS].sort());
      expect(skeleton.segments.map((s) => [skeleton.joints[s.a].name, skeleton.joints[s.b].name])).toEqual(BIPED_SEGMENTS.map(([a, b]) => [a, b]));
      // Each biped segment follows the BVH tree: its first end is an ancestor of its second.
      for (const s of skeleton.segments) {
        let j = clip.joints[mapping.sourceJoint[s.b]].parent;
        while (j >= 0 && j !== mapping.sourceJoint[s.a]) j = clip.joints[j].parent;
        expect(j, `${skeleton.joints[s.a].name}>${skeleton.joints[s.b].name}`).toBe(mapping.sourceJoint[s.a]);
      }
    });
  }

  for (const [family, metresPerUnit] of Object.entries(KNOWN_METRES_PER_UNIT)) {
    it(`measures a 1.4-2.0 m figure with human limbs in the ${family} units`, () => {
      for (const c of clips.filter((m) => m.family === family)) {
        const { skeleton, mapping } = made(bvhToSkeleton(clipOf(c), { majorLimbs: true, names: 'biped', metresPerUnit }));
        expect(mapping.figureHeight, c.file).toBeGreaterThan(1.4);
        expect(mapping.figureHeight, c.file).toBeLessThan(2.0);
        const len = (a: BipedJoint, b: BipedJoint): number => {
          const s = skeleton.segments.find((g) => skeleton.joints[g.a].name === a && skeleton.joints[g.b].name === b)!;
          return s.length;
        };
        for (const side of ['left', 'right'] as const) {
          expect(len(`${side}Hip`, `${side}Knee`)).toBeGreaterThan(0.3);
          expect(len(`${side}Hip`, `${side}Knee`)).toBeLessThan(0.6);
          expect(len(`${side}Knee`, `${side}Ankle`)).toBeGreaterThan(0.3);
          expect(len(`${side}Knee`, `${side}Ankle`)).toBeLessThan(0.6);
          expect(len(`${side}Shoulder`, `${side}Elbow`)).toBeGreaterThan(0.2);
          expect(len(`${side}Shoulder`, `${side}Elbow`)).toBeLessThan(0.45);
          expect(len(`${side}Elbow`, `${side}Wrist`)).toBeGreaterThan(0.18);
          expect(len(`${side}Elbow`, `${side}Wrist`)).toBeLessThan(0.4);
        }
      }
    });

    it(`guesses the ${family} unit to within 20%`, () => {
      const { mapping } = made(bvhToSkeleton(clipOf(first(family as MocapFamily)), { majorLimbs: true }));
      expect(Math.abs(mapping.metresPerUnit / metresPerUnit - 1)).toBeLessThan(0.2);
      expect(mapping.figureHeight).toBeCloseTo(1.7, 12);
    });
  }

  it('gives left and right limbs the same lengths within 8% on every clip', () => {
    const pairs: [BipedJoint, BipedJoint][] = [['Hip', 'Knee'], ['Knee', 'Ankle'], ['Shoulder', 'Elbow'], ['Elbow', 'Wrist'], ['Ankle', 'Toe']].map(
      ([a, b]) => [a, b] as [BipedJoint, BipedJoint],
    );
    for (const c of clips) {
      const { skeleton } = made(bvhToSkeleton(clipOf(c), { majorLimbs: true, names: 'biped' }));
      const len = (a: string, b: string): number => {
        const s = skeleton.segments.find((g) => skeleton.joints[g.a].name === a && skeleton.joints[g.b].name === b)!;
        return s.length;
      };
      for (const [a, b] of pairs) {
        const l = len(`left${a}`, `left${b}`);
        const r = len(`right${a}`, `right${b}`);
        expect(Math.abs(l / r - 1), `${c.file} ${a}-${b}`).toBeLessThan(0.08);
      }
    }
  });

  it('puts the head above the hips above the ankles, and left limbs on one side, in most frames', () => {
    for (const c of clips) {
      const clip = clipOf(c);
      const { skeleton, mapping } = made(bvhToSkeleton(clip, { majorLimbs: true, names: 'biped' }));
      const id = (b: BipedJoint): number => skeleton.joints.findIndex((j) => j.name === b);
      let upright = 0;
      let sided = 0;
      for (let f = 0; f < clip.frameCount; f++) {
        const p = bvhSkeletonPositions(clip, mapping, f);
        const y = (b: BipedJoint): number => p[id(b)][1];
        if (y('head') > y('hips') && y('hips') > Math.min(y('leftAnkle'), y('rightAnkle'))) upright++;
        const across = (l: BipedJoint, r: BipedJoint): WorldPoint => sub(p[id(l)], p[id(r)]);
        if (dot(across('leftHip', 'rightHip'), across('leftShoulder', 'rightShoulder')) > 0) sided++;
      }
      // 0.8, not 1: the climb-and-dangle clip spends a few seconds with the feet above the hips.
      expect(upright / clip.frameCount, c.file).toBeGreaterThan(0.8);
      expect(sided / clip.frameCount, c.file).toBeGreaterThan(0.9);
    }
  });

  it('merges fingers, toes and face bones into their nearest kept joint', () => {
    const clip = clipOf(first('iclone'));
    const { skeleton, mapping } = made(bvhToSkeleton(clip, { majorLimbs: true, names: 'biped' }));
    const into = (bvhName: string): string => skeleton.joints[mapping.jointOf[clip.joints.findIndex((j) => j.name === bvhName)]].name;
    expect(into('CC_Base_L_Index3')).toBe('leftWrist');
    expect(into('CC_Base_R_BigToe1')).toBe('rightToe');
    expect(into('CC_Base_JawRoot')).toBe('head');
    expect(into('CC_Base_L_Clavicle')).toBe('chest');
    expect(into('CC_Base_Pelvis')).toBe('hips');
  });

  it('leaves a joint above the hips (iClone RL_BoneRoot) unmapped', () => {
    const clip = clipOf(clips.find((c) => c.root === 'RL_BoneRoot')!);
    const { mapping } = made(bvhToSkeleton(clip, { majorLimbs: true }));
    expect(mapping.jointOf[0]).toBe(-1);
  });

  it('keeps the cgspeed conversions rigid and reports the iClone collar stretch', () => {
    for (const family of ['cgspeed-motionbuilder', 'cgspeed-3dsmax', 'daz', 'makehuman'] as const) {
      const { mapping } = made(bvhToSkeleton(clipOf(first(family)), { majorLimbs: true }));
      for (const [lo, hi] of mapping.segmentLengthRange) expect(hi - lo, family).toBeLessThan(1e-9);
    }
    // iClone's extra spine and collar joints rotate between kept points, so those links stretch.
    const { skeleton, mapping } = made(bvhToSkeleton(clipOf(first('iclone')), { majorLimbs: true }));
    const spread = mapping.segmentLengthRange.map(([lo, hi]) => hi - lo);
    const widest = spread.indexOf(Math.max(...spread));
    const [lo, hi] = mapping.segmentLengthRange[widest];
    expect(hi - lo).toBeGreaterThan(0.005);
    expect(lo).toBeLessThanOrEqual(skeleton.segments[widest].length);
    expect(hi).toBeGreaterThanOrEqual(skeleton.segments[widest].length);
  });

  it('refuses a rig no preset names', () => {
    const text = 'HIERARCHY\nROOT Body { OFFSET 0 0 0 CHANNELS 3 Xposition Yposition Zposition JOINT Arm { OFFSET 1 0 0 CHANNELS 1 Zrotation End Site { OFFSET 1 0 0 } } }\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 0\n';
    const r = parseBvh(text);
    if (!r.ok) throw new Error(r.error);
    const result = bvhToSkeleton(r.clip, { majorLimbs: true });
    expect(result.ok).toBe(false);
    expect(!result.ok && result.error).toMatch(/^no biped naming preset matches this rig \(tried cgspeed-motionbuilder, .*asf-names, flipbook3d\)$/);
    const full = made(bvhToSkeleton(r.clip));
    expect(full.mapping.family).toBeUndefined();
    expect(full.skeleton.joints.map((j) => j.name)).toEqual(['Body', 'Arm', 'Arm_End']);
  });

  it('recognises Mixamo names in a file our BVH writer made from a CMU clip', () => {
    const c = first('cgspeed-motionbuilder');
    const clip = clipOf(c);
    const source = made(bvhToSkeleton(clip, { majorLimbs: true, names: 'biped', metresPerUnit: 0.056444 }));
    const frames = [0, 100, 200].map((f) => bvhSkeletonPositions(clip, source.mapping, f));
    const root = source.skeleton.joints.findIndex((j) => j.name === 'hips');
    const written = writeBvh(source.skeleton, { frames, fps: c.trueFps }, { naming: 'mixamo', unitScale: 100, root });
    const reread = parseBvh(written.text);
    if (!reread.ok) throw new Error(reread.error);
    const again = made(bvhToSkeleton(reread.clip, { majorLimbs: true, names: 'biped', metresPerUnit: 0.01, restFrame: 0 }));
    expect(again.mapping.family).toBe('mixamo');
    for (const [k, f] of frames.entries()) {
      const p = bvhSkeletonPositions(reread.clip, again.mapping, k);
      for (const b of BIPED_JOINTS) {
        const mine = f[source.skeleton.joints.findIndex((j) => j.name === b)];
        expect(distance(p[again.mapping.bipedJoint[b]!], mine), b).toBeLessThan(1e-3);
      }
    }
  });
});

describe('bvhToSkeleton on the whole rig', () => {
  it('merges the zero-length cgspeed links into the joint they sit on', () => {
    const clip = clipOf(first('cgspeed-motionbuilder'));
    const { skeleton, mapping } = made(bvhToSkeleton(clip));
    expect(skeleton.joints.length).toBe(28);
    const into = (bvhName: string): string => skeleton.joints[mapping.jointOf[clip.joints.findIndex((j) => j.name === bvhName)]].name;
    expect(['LHipJoint', 'RHipJoint', 'LowerBack'].map(into)).toEqual(['Hips', 'Hips', 'Hips']);
    expect(['Neck', 'LeftShoulder', 'RightShoulder'].map(into)).toEqual(['Spine1', 'Spine1', 'Spine1']);
    expect(['LeftFingerBase', 'LThumb'].map(into)).toEqual(['LeftHand', 'LeftHand']);
    // The merged joints' children hang from the joint they merged into.
    const seg = (a: string, b: string): boolean => skeleton.segments.some((s) => skeleton.joints[s.a].name === a && skeleton.joints[s.b].name === b);
    expect(seg('Hips', 'LeftUpLeg') && seg('Spine1', 'LeftArm') && seg('Spine1', 'Neck1') && seg('LeftHand', 'LThumb_End')).toBe(true);
  });

  it('also merges zero-length End Sites (the TMoCo copy of the same rig)', () => {
    const { skeleton } = made(bvhToSkeleton(clipOf(first('cgspeed-motionbuilder'))));
    const tmoco = made(bvhToSkeleton(clipOf(clips.find((c) => c.file.startsWith('TMoCo'))!)));
    expect(tmoco.skeleton.joints.length).toBe(skeleton.joints.length - 7);
  });

  it('merges iClone twist and share bones and leaves no zero-length segment on any clip', () => {
    for (const c of clips) {
      const clip = clipOf(c);
      const { skeleton, mapping } = made(bvhToSkeleton(clip, { metresPerUnit: KNOWN_METRES_PER_UNIT[c.family] ?? 'guess' }));
      for (const s of skeleton.segments) expect(s.length, `${c.file} ${skeleton.joints[s.b].name}`).toBeGreaterThan(1e-3);
      if (c.family === 'iclone') {
        const kept = new Set(skeleton.joints.map((j) => j.name));
        for (const n of ['CC_Base_Pelvis', 'CC_Base_L_CalfTwist01', 'CC_Base_L_KneeShareBone', 'CC_Base_R_ForearmTwist01', 'CC_Base_FacialBone']) expect(kept.has(n), n).toBe(false);
        expect(mapping.family).toBe('iclone');
      }
    }
  });

  it('merges a joint on its parent whose position channels keep it there, and keeps one they move off it', () => {
    // Holding 0 in every frame, b is a's point; moved in one frame, it is its own.
    const still = made(bvhToSkeleton(parseOrThrow(jointOnParentBvh(0)), { metresPerUnit: 1 }));
    expect(still.skeleton.joints.map((j) => j.name)).toEqual(['a', 'c', 'c_End']);
    const moved = made(bvhToSkeleton(parseOrThrow(jointOnParentBvh(0.5)), { metresPerUnit: 1, restFrame: 1 }));
    expect(moved.skeleton.joints.map((j) => j.name)).toEqual(['a', 'b', 'c', 'c_End']);
  });

  it('drops End Sites on request', () => {
    const clip = clipOf(first('daz'));
    const withEnds = made(bvhToSkeleton(clip));
    const without = made(bvhToSkeleton(clip, { endSites: false }));
    expect(withEnds.skeleton.joints.length - without.skeleton.joints.length).toBe(14);
    expect(without.mapping.bipedJoint.leftToe).toBeUndefined();
    expect(without.mapping.bipedJoint.leftAnkle).toBeDefined();
  });
});

describe('bvhToSkeleton rest pose and per-frame positions', () => {
  const c = first('cgspeed-3dsmax');
  const clip = clipOf(c);

  it('gives frame positions that are the forward kinematics scaled to metres', () => {
    const options: Partial<BvhSkeletonOptions> = { majorLimbs: true, metresPerUnit: 0.056444 };
    const { mapping } = made(bvhToSkeleton(clip, options));
    const raw = bvhFramePositions(clip, 321);
    bvhSkeletonPositions(clip, mapping, 321).forEach((p, k) => {
      const b = mapping.sourceJoint[k];
      p.forEach((v, i) => expect(v).toBeCloseTo(raw[b * 3 + i] * 0.056444, 12));
    });
  });

  it('takes the rest pose and segment lengths from restFrame', () => {
    const { skeleton, mapping } = made(bvhToSkeleton(clip, { restFrame: 40 }));
    expect(skeleton.joints.map((j) => j.rest)).toEqual(bvhSkeletonPositions(clip, mapping, 40));
    for (const s of skeleton.segments) expect(s.length).toBeCloseTo(distance(skeleton.joints[s.a].rest, skeleton.joints[s.b].rest), 12);
  });

  it('can take the OFFSET-only pose as rest', () => {
    const { skeleton } = made(bvhToSkeleton(clip, { restFrame: 'offsets', metresPerUnit: 1 }));
    expect(skeleton.joints[0].rest).toEqual([0, 0, 0]);
    expect(skeleton.joints.find((j) => j.name === 'LeftHip')!.rest).toEqual([1.24777, -1.64261, 0.71711]);
  });

  it('refuses options that are programmer errors', () => {
    expect(() => bvhToSkeleton(clip, { restFrame: clip.frameCount })).toThrow(`bvhToSkeleton: restFrame ${clip.frameCount} is outside 0..${clip.frameCount - 1}`);
    expect(() => bvhToSkeleton(clip, { metresPerUnit: 0 })).toThrow("bvhToSkeleton: metresPerUnit must be a positive number or 'guess', got 0");
    expect(() => bvhToSkeleton(clip, { upAxis: 'X' as 'Y' })).toThrow('bvhToSkeleton: upAxis must be Y or Z, got "X"');
  });
});

describe('bvhToSkeleton of Flipbook3D\'s own export', () => {
  it('gives back the biped it was written from: the same 19 points and segments, no End Sites, lengths to the printed precision', () => {
    // Before, its canonical names matched no rig family: every point came back renamed
    // (`hips_bvh`…) with five more at the End Sites (`leftWrist_End`…).
    const biped = bipedTemplate();
    const { text } = writeBvh(biped, { frames: [biped.joints.map((j) => j.rest)], fps: 24 }, { unitScale: 100, upAxis: 'Z' });
    // Its unit guessed, as for any file: centimetres here, so the biped keeps its height.
    const back = made(bvhToSkeleton(parseOrThrow(text), { names: 'biped' }));
    expect(back.mapping.metresPerUnit).toBe(0.01);
    expect(back.mapping.family).toBe('flipbook3d');
    expect(back.skeleton.joints.map((j) => j.name).sort()).toEqual(biped.joints.map((j) => j.name).sort());
    const segmentNames = (s: typeof biped) => s.segments.map((g) => [s.joints[g.a].name, s.joints[g.b].name].sort().join('-')).sort();
    expect(segmentNames(back.skeleton)).toEqual(segmentNames(biped));
    const lengthOf = (s: typeof biped) => new Map(s.segments.map((g) => [[s.joints[g.a].name, s.joints[g.b].name].sort().join('-'), g.length]));
    const before = lengthOf(biped);
    for (const [key, length] of lengthOf(back.skeleton)) expect(length).toBeCloseTo(before.get(key)!, 5);
    // A child-sized biped written in metres keeps its size too (it used to be scaled to 1.7 m).
    const child = { ...biped, joints: biped.joints.map((j) => ({ ...j, rest: j.rest.map((v) => 0.7 * v) as WorldPoint })) };
    const small = writeBvh(child, { frames: [child.joints.map((j) => j.rest)], fps: 24 });
    expect(made(bvhToSkeleton(parseOrThrow(small.text), { names: 'biped' })).mapping.metresPerUnit).toBe(1);
  });
});

describe('bvhToSkeleton of Flipbook3D\'s own export of a skeleton of its own', () => {
  it('gives back its points and no more: the End Sites written past its leaves are not points of it', () => {
    // The lamp's front foot is stretched (OFFSET 0 and position channels): its End Site says nothing.
    for (const skeleton of [quadrupedTemplate(), lampTemplate()]) {
      const { text } = writeBvh(skeleton, { frames: [skeleton.joints.map((j) => j.rest)], fps: 24 });
      const back = made(bvhToSkeleton(parseOrThrow(text), { names: 'bvh', metresPerUnit: 1 }));
      expect(back.skeleton.joints.map((j) => j.name).sort()).toEqual(skeleton.joints.map((j) => j.name).sort());
    }
    // A captured rig's End Sites stay points (the daz clips' 14).
    const daz = clipOf(first('daz'));
    expect(made(bvhToSkeleton(daz)).skeleton.joints.length - made(bvhToSkeleton(daz, { endSites: false })).skeleton.joints.length).toBe(14);
  });
});

describe('bvhToSkeleton of a Z-up file', () => {
  // A captured jump, 40 frames of it, as the biped: a motion that turns every joint.
  const source = clipOf(first('cgspeed-motionbuilder'));
  const { skeleton, mapping } = made(bvhToSkeleton(source, { majorLimbs: true, names: 'biped' }));
  const frames = Array.from({ length: 40 }, (_, k) => bvhSkeletonPositions(source, mapping, 100 + 5 * k));
  const height = mapping.figureHeight;
  // Twelve decimals (of a centimetre), so what is measured is the turn and not the printing.
  const { text } = writeBvh(skeleton, { frames, fps: 24 }, { upAxis: 'Z', unitScale: 100, decimals: 12 });
  const clip = parseOrThrow(text);
  const worst = (back: Extract<BvhSkeletonResult, { ok: true }>) => {
    const order = skeleton.joints.map((j) => back.skeleton.joints.findIndex((k) => k.name === j.name));
    let w = 0;
    frames.forEach((pos, f) => {
      const got = bvhSkeletonPositions(clip, back.mapping, f);
      pos.forEach((p, j) => (w = Math.max(w, distance(p, got[order[j]]))));
    });
    return w;
  };

  it('gives back the positions written, to 1e-9 of the figure\'s height, with upAxis Z', () => {
    const back = made(bvhToSkeleton(clip, { names: 'biped', upAxis: 'Z' }));
    expect(back.mapping.metresPerUnit).toBe(0.01);
    expect(worst(back)).toBeLessThan(1e-9 * height);
    // The rest pose (frame 0's) stands upright too: the head above the ankles along +Y.
    const rest = (name: string) => back.skeleton.joints.find((j) => j.name === name)!.rest;
    expect(rest('head')[1] - rest('leftAnkle')[1]).toBeGreaterThan(0.7 * height);
  });

  it('lies on its back when read as Y up', () => {
    const back = made(bvhToSkeleton(clip, { names: 'biped' }));
    expect(worst(back)).toBeGreaterThan(0.5 * height);
    const rest = (name: string) => back.skeleton.joints.find((j) => j.name === name)!.rest;
    // The file's up, +Z, is read as the world's depth.
    expect(rest('head')[2] - rest('leftAnkle')[2]).toBeGreaterThan(0.7 * height);
  });
});

function parseOrThrow(text: string): BvhClip {
  const r = parseBvh(text);
  if (!r.ok) throw new Error(r.error);
  return r.clip;
}
