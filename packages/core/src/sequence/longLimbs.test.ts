import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { distance, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import { projectPoint, toCameraSpace, type Camera } from '../camera/camera.ts';
import { liftFromProject } from '../formats/lift/liftFromProject.ts';
import { makeSkeleton, segmentKey } from '../skeleton/skeleton.ts';
import { spanningTree } from '../skeleton/spanningTree.ts';
import { makeProblem, type FrameInput } from '../solve/problem.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth, mpjpe, seededNormal } from '../../test-support/mocapDrawings.ts';
import { bipedPriors } from './posePriors.ts';
import { longLimbs, shortenLimbs } from './longLimbs.ts';
import { shortenedLongLimbs, solveAuto } from './solveAuto.ts';
import { solveSequence } from './solveSequence.ts';

const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk_cc.bvh'))!, 30, 150);
const { hips, leftKnee, leftAnkle } = truth.mapping.bipedJoint as Record<string, number>;
const shin = truth.skeleton.segments.findIndex((s) => (s.a === leftKnee && s.b === leftAnkle) || (s.a === leftAnkle && s.b === leftKnee));
const tree = spanningTree(truth.skeleton, hips);

/** The shared walk drawn exactly from the named benchmark camera, nothing pinned. */
function walk(cameraName: string) {
  const { camera } = benchmarkCameras(truth).find((c) => c.name === cameraName)!;
  const problem = makeProblem(truth.skeleton, camera);
  return { problem, frames: drawMocap(truth, camera, { kind: 'exact' }, 1).map((f): FrameInput => ({ targets: f.targets })) };
}

/** `frames` with the left shin drawn `factor` times its length: the ankle and everything below it moved out along it. */
const longShin = (frames: FrameInput[], factor: number) => shortenLimbs(tree, truth.skeleton, frames, [{ segment: shin, factor: 1 / factor }]);

describe('longLimbs (limbs drawn too long for their figure)', () => {
  it('finds none in an exact drawing, from any benchmark camera', () => {
    for (const name of ['side', 'three-quarter', 'front']) {
      const { problem, frames } = walk(name);
      expect(longLimbs(problem, frames, 30)).toEqual([]);
    }
  });

  it('finds a shin drawn 21% or 4x too long, and that one alone, its factor a little more than it is drawn', () => {
    const { problem, frames } = walk('side');
    for (const factor of [1.21, 4]) {
      const found = longLimbs(problem, longShin(frames, factor), 30);
      expect(found.map((e) => e.segment)).toEqual([shin]);
      expect(found[0].factor / factor).toBeGreaterThan(1.1);
      expect(found[0].factor / factor).toBeLessThan(1.25);
    }
  });

  it('shortens a limb by moving its far end and what hangs below it, so the limbs below keep their drawn lengths', () => {
    const { frames } = walk('side');
    const [before] = frames;
    const [after] = longShin([before], 2);
    const knee = before.targets[leftKnee]!, ankle = before.targets[leftAnkle]!;
    expect(after.targets[leftAnkle]).toEqual([knee[0] + 2 * (ankle[0] - knee[0]), knee[1] + 2 * (ankle[1] - knee[1])]);
    const by = (j: number): PixelPoint => [after.targets[j]![0] - before.targets[j]![0], after.targets[j]![1] - before.targets[j]![1]];
    for (const j of tree.children[leftAnkle]) {
      expect(by(j)[0]).toBeCloseTo(by(leftAnkle)[0], 9);
      expect(by(j)[1]).toBeCloseTo(by(leftAnkle)[1], 9);
    }
    expect(after.targets[leftKnee]).toEqual(knee);
  });
});

describe('solveAuto with a free root and a limb drawn too long', () => {
  it('keeps the figure at its depth and reports the limb as a proportion error: the walk drawn exactly, its left shin 21% or 4x too long', () => {
    // The farthest depth at which every limb reaches its drawing was the long shin's: the figure
    // came nearer the camera to let it reach, every other limb tipped out of the picture. Before,
    // the hips up to 0.71 m off (21%) and 0.31 m (4x), MPJPE 0.43 and 0.20 m. Measured 0.077 m
    // both (drawn right 0.053), MPJPE 0.045 m both (0.090 drawn right); 0.068 and 0.110 with the
    // farthest fit's slack in pixels rather than a share of the figure's size.
    const { problem, frames } = walk('side');
    const depth = (pts: readonly WorldPoint[]) => toCameraSpace(problem.camera, pts[hips])[2];
    for (const factor of [1.21, 4]) {
      const solved = solveAuto(problem, longShin(frames, factor), { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups });
      const poses = solved.frames.map((f) => f.pose.positions);
      expect(Math.max(...poses.map((pts, t) => Math.abs(depth(pts) - depth(truth.frames[t]))))).toBeLessThan(0.08);
      expect((mpjpe(truth, poses) * 1.7) / truth.mapping.figureHeight).toBeLessThan(0.06);
      expect(solved.proportionErrors.find((e) => e.segment === shin)?.factor).toBeGreaterThan(factor);
      // And the rest is no proportion error (the walk's fit reads some limbs 4% long drawn right too).
      expect(Math.max(...solved.proportionErrors.filter((e) => e.segment !== shin).map((e) => e.factor))).toBeLessThan(1.05);
    }
  });
});

describe('solveAuto with a free root and every limb drawn its length', () => {
  it('finds no proportion error: the walk drawn exactly, seen from three-quarter and from the front', () => {
    // Each limb read its length hung from a parent placed at a depth read off the drawn size, and
    // so read that depth's error: 6 and 21 limbs 3-7% long, the drawing divided by them (MPJPE
    // 60.2 and 93.6 mm; measured now 58.9 and 79.7).
    for (const name of ['three-quarter', 'front']) {
      const { problem, frames } = walk(name);
      const solved = solveAuto(problem, frames, { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups });
      expect(solved.proportionErrors).toEqual([]);
    }
  });
});

/**
 * A rigid star turning about its vertical axis, drawn exactly under perspective, nothing pinned:
 * four limbs of 0.5 m in the picture plane around `hub`, and `near>tip` a metre nearer the camera
 * (off `hub>near`, pointing at it), plus `extra` segments between its points.
 */
function turningStar(extra: [string, string][] = []) {
  const rest: Record<string, WorldPoint> = { hub: [0, 1, 0], left: [0.5, 1, 0], right: [-0.5, 1, 0], up: [0, 1.5, 0], down: [0, 0.5, 0], near: [0, 1, 1], tip: [0.5, 1, 1] };
  const names = Object.keys(rest);
  const skeleton = makeSkeleton({
    joints: names.map((name) => ({ name, rest: rest[name] })),
    segments: [['hub', 'left'], ['hub', 'right'], ['hub', 'up'], ['hub', 'down'], ['hub', 'near'], ['near', 'tip'], ...extra],
  });
  const camera: Camera = { projection: 'perspective', position: [0.8, 1.4, 2.5], target: [0, 1, 0], up: [0, 1, 0], fovY: 40, width: 1280, height: 720 };
  const problem = makeProblem(skeleton, camera);
  const frames = Array.from({ length: 30 }, (_, t): FrameInput => {
    const a = 0.3 * Math.sin(t / 6);
    return { targets: names.map((n) => projectPoint(problem.camera, [rest[n][0] * Math.cos(a) + rest[n][2] * Math.sin(a), rest[n][1], rest[n][2] * Math.cos(a) - rest[n][0] * Math.sin(a)])!) };
  });
  return { problem, frames, joint: (name: string) => names.indexOf(name) };
}

describe('solveAuto and refine with a free root and a limb nearer the camera than its figure', () => {
  it('find no proportion error where the limb reaches its drawing: the turning star, its near limb drawn 1.7x larger for its length than the rest', () => {
    // The near limb was read as drawn ×1.83 too long and its drawing divided by that: every frame
    // 51.7 px off in both modes. From the fit of the drawing with it shortened, it reaches 1.00 of
    // its length.
    const { problem, frames } = turningStar();
    expect(longLimbs(problem, frames, 24).map((e) => e.segment)).toEqual([5]);
    for (const solved of [solveAuto(problem, frames), solveSequence(problem, frames, { mode: 'refine' })]) {
      expect(solved.proportionErrors).toEqual([]);
      expect(Math.max(...solved.frames.map((f) => f.residualPx))).toBeLessThan(0.01);
    }
  });
});

describe('limbs drawn too long on a cycle', () => {
  it('are left as drawn: shortened with what lies beyond them, the segment closing the cycle would be drawn shorter instead', () => {
    // The turning star with `left>up` closing the cycle hub, left, up; `hub>right` is on none.
    const { problem, frames, joint } = turningStar([['left', 'up']]);
    const { skeleton } = problem;
    const tree = spanningTree(skeleton, joint('hub'));
    const onCycle = skeleton.segments.findIndex((s) => s.a === joint('hub') && s.b === joint('left'));
    const offCycle = skeleton.segments.findIndex((s) => s.a === joint('hub') && s.b === joint('right'));
    expect(shortenLimbs(tree, skeleton, frames, [{ segment: onCycle, factor: 2 }])).toEqual(frames);
    const [after] = shortenLimbs(tree, skeleton, frames.slice(0, 1), [{ segment: offCycle, factor: 2 }]);
    const hub = frames[0].targets[joint('hub')]!, right = frames[0].targets[joint('right')]!;
    expect(after.targets[joint('right')]).toEqual([hub[0] + (right[0] - hub[0]) / 2, hub[1] + (right[1] - hub[1]) / 2]);
  });

  it('are no proportion error the drawing is divided by, in auto and refine: the turning star, the limb `hub>left` of the cycle hub, left, up drawn 1.5x long', () => {
    // `hub>left` was shortened with `left`, so `left>up` was drawn shorter than it is, and both
    // were reported (×1.65 and ×1.44) though `left>up`, closing the cycle, was not divided out.
    const { problem, frames, joint } = turningStar([['left', 'up']]);
    const hub = joint('hub'), left = joint('left');
    const long = frames.map((f): FrameInput => {
      const targets = [...f.targets];
      const h = targets[hub]!, l = targets[left]!;
      targets[left] = [h[0] + 1.5 * (l[0] - h[0]), h[1] + 1.5 * (l[1] - h[1])];
      return { targets };
    });
    expect(shortenedLongLimbs(problem, long, 24, 0.03)).toBeNull();
    for (const solved of [solveAuto(problem, long), solveSequence(problem, long, { mode: 'refine' })]) expect(solved.proportionErrors).toEqual([]);
  });
});

describe('refine with a free root and a limb drawn too long', () => {
  it('keeps the figure at its depth, in front of the camera, and reports the limb: the walk drawn exactly, its left shin 4x too long and given toward / away in turn', () => {
    // Each frame's fit came nearer the lens to let the long shin reach, and holding its flips
    // sped that up: over 30 frames the hips came 3.19 m nearer than they are (MPJPE 1.11 m; QA's
    // biped, on the lens with its toe behind the camera). Measured: the hips 0.059 m off, MPJPE
    // 0.043 m, the nearest joint 5.61 m in front, 68.9 px off at most (the shin's excess).
    const { problem, frames } = walk('side');
    const T = 30;
    const drawn = longShin(frames.slice(0, T), 4).map((f, t): FrameInput => ({ ...f, flips: Object.assign([], { [shin]: t % 2 ? 'toward' : 'away' }) }));
    const solved = solveSequence(problem, drawn, { mode: 'refine', fps: 30 });
    const poses = solved.frames.map((f) => f.pose.positions);
    const depth = (pts: readonly WorldPoint[], j: number) => toCameraSpace(problem.camera, pts[j])[2];
    expect(Math.min(...poses.flatMap((pts) => pts.map((_, j) => depth(pts, j))))).toBeGreaterThan(5);
    expect(Math.max(...poses.map((pts, t) => Math.abs(depth(pts, hips) - depth(truth.frames[t], hips))))).toBeLessThan(0.07);
    expect(mpjpe({ ...truth, frames: truth.frames.slice(0, T) }, poses)).toBeLessThan(0.05);
    expect(Math.max(...solved.frames.map((f) => f.residualPx))).toBeLessThan(70);
    expect(solved.proportionErrors.map((e) => e.segment)).toEqual([shin]);
    expect(solved.proportionErrors[0].factor).toBeGreaterThan(4);
  });
});

/**
 * The demo project (19 drawings, drawn exactly) as `lift` reads it, its left wrist dragged in
 * drawing `jump04` (the fifth) from 877.99,578.83 to 937.99,488.83, about 110 px: the forearm
 * drawn 1.67x its length there alone. With `pinHips`, its hips pinned in every drawing where the
 * demo as drawn solves them, so the drawing's scale is known.
 */
function demoOneWristDragged(pinHips: boolean) {
  const doc = JSON.parse(readFileSync(new URL('../../../../examples/jump.flipbook3d', import.meta.url), 'utf8'));
  const asLifted = (value: unknown) => {
    const read = liftFromProject(value);
    if (!read.ok) throw new Error(read.error);
    const { skeleton, camera, frames, fps, rigidGroups } = read.value;
    return { problem: makeProblem(skeleton, camera), frames, options: { fps, rigidGroups } };
  };
  const asDrawn = asLifted(doc);
  const solved = solveAuto(asDrawn.problem, asDrawn.frames, asDrawn.options);
  const joint = (name: string) => asDrawn.problem.skeleton.joints.findIndex((j) => j.name === name);
  const hipsAt = joint('hips');
  if (pinHips) doc.frames.forEach((f: { id: string }, t: number) => (doc.scene.poses[f.id].pins = { p0: solved.frames[t].pose.positions[hipsAt] }));
  const dragged = asLifted(pinHips ? doc : structuredClone(doc));
  dragged.frames[4].targets[joint('leftWrist')] = [937.99, 488.83];
  const rePinned = pinHips ? asLifted(doc) : asDrawn;
  return { ...dragged, exact: pinHips ? solveAuto(rePinned.problem, rePinned.frames, rePinned.options) : solved };
}

describe('a limb drawn too long in one drawing alone', () => {
  // The forearm was read as drawn too long throughout and every drawing divided by it: with the
  // root free ×1.78 (its largest reading of the figure's size), the wrist 0.18-0.29 m off in every
  // frame and all 18 drawings left as they were 7.8-8.8 px off; with the hips pinned ×1.68 (its
  // largest drawn length), 0.12-0.21 m and 6.9-8.3 px. Measured: the others within 0.1 px of their
  // drawings and the wrist within 2 cm of where the demo as drawn puts it (pinned, 0.00); the
  // dragged drawing the forearm's excess off (9.6 and 13.5 px), the forearm drawn too long there.
  const check = (pinHips: boolean) => {
    const { problem, frames, options, exact } = demoOneWristDragged(pinHips);
    const forearm = problem.skeleton.segments.findIndex((_, s) => segmentKey(problem.skeleton, s) === 'leftElbow>leftWrist');
    const wrist = problem.skeleton.joints.findIndex((j) => j.name === 'leftWrist');
    const solved = solveAuto(problem, frames, options);
    expect(solved.proportionErrors).toEqual([]);
    const others = solved.frames.filter((_, t) => t !== 4);
    expect(Math.max(...others.map((f) => f.residualPx))).toBeLessThan(0.2);
    expect(Math.max(...solved.frames.map((f, t) => (t === 4 ? 0 : distance(f.pose.positions[wrist], exact.frames[t].pose.positions[wrist]))))).toBeLessThan(0.03);
    expect(solved.frames[4].residualPx).toBeGreaterThan(5);
    expect(solved.diagnostics[4].drawnTooLong).toContain(forearm);
  };

  it('is no proportion error, but too long there: the demo, its left wrist dragged 110 px in one drawing of 19, its root free', () => check(false));

  it('is no proportion error, but too long there: the demo, its left wrist dragged 110 px in one drawing of 19, its hips pinned', () => check(true));

  it('is no proportion error in a rough drawing either: the demo with 2 px of noise, its left wrist dragged 110 px in one drawing of 19', () => {
    // The smoothing of the forearm's drawn lengths spread the one drawing over the frames around
    // (1.67 of its length there, 1.11 and 1.15 smoothed in the drawings either side), and the
    // forearm was read too long throughout: ×1.06-1.17 for 7 of the noise seeds 1-8 (×1.14,
    // 1.12, 1.17, 1.13 for these). The other limbs' proportion errors (the noise on short limbs,
    // 3-8%) are those of the same noisy drawing undragged.
    const { problem, frames, options } = demoOneWristDragged(false);
    const wrist = problem.skeleton.joints.findIndex((j) => j.name === 'leftWrist');
    for (const seed of [1, 2, 3, 4]) {
      const normal = seededNormal(seed);
      const noisy = frames.map((f) => ({ ...f, targets: f.targets.map((p): PixelPoint | undefined => p && [p[0] + 2 * normal(), p[1] + 2 * normal()]) }));
      const undragged = noisy.map((f, t) => (t === 4 ? { ...f, targets: f.targets.map((p, j): PixelPoint | undefined => (j === wrist && p ? [p[0] - 60, p[1] + 90] : p)) } : f));
      const found = solveAuto(problem, undragged, options).proportionErrors;
      expect(found.length).toBeGreaterThan(0);
      expect(solveAuto(problem, noisy, options).proportionErrors).toEqual(found);
    }
  });
});
