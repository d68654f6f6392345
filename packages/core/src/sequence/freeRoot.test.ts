import { describe, expect, it } from 'vitest';
import { toCameraSpace } from '../camera/camera.ts';
import type { PixelPoint, WorldPoint } from '../math/vec3.ts';
import { makeProblem } from '../solve/problem.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth } from '../../test-support/mocapDrawings.ts';
import { fitFreeRoots, freeRootDepths, freeRootStart } from './freeRoot.ts';

const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk_cc.bvh'))!, 30, 400);
const hips = truth.mapping.bipedJoint.hips!;
const rough = { kind: 'white', lengthSigma: 0.05, jitterPx: 2 } as const;

/** The hips' depth by {@link freeRootDepths} and the truth's, from the named benchmark camera. */
function depths(cameraName: string, noise: Parameters<typeof drawMocap>[2]) {
  const { camera } = benchmarkCameras(truth).find((c) => c.name === cameraName)!;
  const problem = makeProblem(truth.skeleton, camera);
  const frames = drawMocap(truth, camera, noise, 3).map((f) => ({ targets: f.targets }));
  return { problem, frames, found: freeRootDepths(problem, frames, [hips], truth.frames[0], 30)[0], true: truth.frames.map((pts) => toCameraSpace(problem.camera, pts[hips])[2]) };
}

const worstRatio = (a: Float64Array, b: number[]) => Math.max(...b.map((v, t) => Math.abs(Math.log(a[t] / v))));

describe('freeRootDepths (a free root\'s depth from the drawing\'s size)', () => {
  it('follows a walk towards the camera, drawn exactly or roughly', () => {
    // The front view's walk comes from 7.7 m to 4.4 m over 86 frames. Measured at worst 6.3% off
    // drawn exactly, 6.1% roughly (the depth kept, 43%); on an exact drawing each frame's fit
    // starts there.
    const exact = depths('front', { kind: 'exact' });
    expect(exact.true[0] / exact.true[exact.true.length - 1]).toBeGreaterThan(1.7);
    expect(worstRatio(exact.found!, exact.true)).toBeLessThan(0.08);
    const noisy = depths('front', rough);
    expect(worstRatio(noisy.found!, noisy.true)).toBeLessThan(0.1);
  });

  it('follows a figure drawn small too, every limb under 40 px: the walk towards the camera drawn a sixth of its size', () => {
    // Drawn smaller about the picture's centre, as through a lens a sixth as long: the same depths
    // in proportion. Reading only limbs drawn 40 px or longer, it read none and kept the first
    // depth. Measured at worst 4.5% off (the longest limb 35 px).
    const { problem, frames, true: depth } = depths('front', { kind: 'exact' });
    const { width, height } = problem.camera.camera;
    const small = frames.map((f) => ({ targets: f.targets.map((p): PixelPoint | undefined => p && [width / 2 + (p[0] - width / 2) / 6, height / 2 + (p[1] - height / 2) / 6]) }));
    const longest = Math.max(...small.flatMap((f) => truth.skeleton.segments.map(({ a, b }) => (f.targets[a] && f.targets[b] ? Math.hypot(f.targets[b]![0] - f.targets[a]![0], f.targets[b]![1] - f.targets[a]![1]) : 0))));
    expect(longest).toBeLessThan(40);
    const found = freeRootDepths(problem, small, [hips], truth.frames[0], 30)[0];
    expect(found).not.toBeNull();
    expect(worstRatio(found!, depth)).toBeLessThan(0.1);
  });

  it('leaves a figure that stays at one depth where it is: the walk seen from the side', () => {
    expect(depths('side', rough).found).toBeNull();
  });

  it('reads nothing under an orthographic camera', () => {
    expect(depths('orthographic', rough).found).toBeNull();
  });

  it('meets the frames where the root is pinned and follows the drawn size between and beyond them', () => {
    // One pin used to turn the size off altogether: the walk then kept its first depth, 1.9 m off.
    const { problem, frames, true: depth } = depths('front', rough);
    const pinAt = (ts: number[]) => frames.map((f, t) => (ts.includes(t) ? { ...f, pins: Object.assign([], { [hips]: truth.frames[t][hips] }) } : f));
    for (const ts of [[40], [0, 85]]) {
      const found = freeRootDepths(problem, pinAt(ts), [hips], truth.frames[0], 30)[0]!;
      for (const t of ts) expect(found[t]).toBeCloseTo(depth[t], 9);
      expect(worstRatio(found, depth)).toBeLessThan(0.1);
    }
    // A pin behind the camera has no depth to correct by.
    const back: [number, number, number] = [0, 0, 0];
    const forward = problem.camera.forward;
    for (let i = 0; i < 3; i++) back[i] = problem.camera.camera.position[i] - 5 * forward[i];
    expect(toCameraSpace(problem.camera, back)[2]).toBeLessThan(0);
    const behind = frames.map((f, t) => (t === 40 ? { ...f, pins: Object.assign([], { [hips]: back }) } : f));
    expect(freeRootDepths(problem, behind, [hips], truth.frames[0], 30)).toEqual(freeRootDepths(problem, frames, [hips], truth.frames[0], 30));
  });

  it('fits an exact drawing\'s frames at the figure\'s own depth: the farthest at which every limb still reaches', () => {
    // Any depth nearer fits an exact drawing too, its limbs tilted further out of the picture; a
    // fit started there stayed there. The walk from the side, each frame's fit: measured at worst
    // 0.18% from the true depth (1.2% before the move out to the farthest fit), within 0.01 px.
    const { problem, frames, true: depth } = depths('side', { kind: 'exact' });
    const fit = fitFreeRoots(problem, frames, [hips], freeRootStart(problem, frames[0], [hips]), 30);
    const found = Float64Array.from(fit, (f) => toCameraSpace(problem.camera, f.pose.positions[hips])[2]);
    expect(worstRatio(found, depth)).toBeLessThan(0.004);
    expect(Math.max(...fit.map((f) => f.residualPx))).toBeLessThan(0.01);
  });

  it('puts a part built behind the camera in front, at the depth its drawn size says: the walk drawn by a camera turned to look away from its rest pose', () => {
    // The same drawing through the same camera turned half round (about its up axis) is a
    // picture of the walk turned half round about the camera, at the same depths. The rest pose
    // stood behind it and stayed there: every frame the image's diagonal off. Measured: the first
    // frame's hips 0.8% from their depth; the first 30 frames fitted within 0.28 px (the rest
    // pose, moved in front, faces the other way, which the fit has to turn).
    const { problem: seen, frames, true: depth } = depths('side', { kind: 'exact' });
    const { position, target } = seen.camera.camera;
    const away = { ...seen.camera.camera, target: [2 * position[0] - target[0], 2 * position[1] - target[1], 2 * position[2] - target[2]] as WorldPoint };
    const problem = makeProblem(truth.skeleton, away);
    expect(toCameraSpace(problem.camera, truth.skeleton.joints[hips].rest)[2]).toBeLessThan(0);
    const start = freeRootStart(problem, frames[0], [hips]);
    expect(Math.abs(Math.log(toCameraSpace(problem.camera, start.pose.positions[hips])[2] / depth[0]))).toBeLessThan(0.015);
    const fit = fitFreeRoots(problem, frames.slice(0, 30), [hips], start, 30);
    expect(Math.max(...fit.map((f) => f.residualPx))).toBeLessThan(0.5);
  });
});
