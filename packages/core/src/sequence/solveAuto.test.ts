import { describe, expect, it } from 'vitest';
import { projectPoint, viewDirectionAt, type Camera } from '../camera/camera.ts';
import { addScaled, cross, direction, distance, dot, normalize, scale, sub, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import type { RigidGroup } from '../skeleton/rigidGroups.ts';
import { makeSkeleton, otherEnd } from '../skeleton/skeleton.ts';
import { spanningTree } from '../skeleton/spanningTree.ts';
import { makeProblem, type FrameInput, type FrameSolution } from '../solve/problem.ts';
import { solveFrames } from '../solve/solveSequence.ts';
import { flipsBroken } from '../solve/frameDiagnostics.ts';
import { segmentDepth } from '../solve/convertLine.ts';
import { bvhSkeletonPositions, bvhToSkeleton } from '../formats/bvh/bvhToSkeleton.ts';
import { parseBvh } from '../formats/bvh/parseBvh.ts';
import { bvhToScene } from '../formats/bvh/bvhToScene.ts';
import { documentSequence } from '../document/documentSequence.ts';
import { documentSkeleton } from '../document/documentSkeleton.ts';
import { listMocapClips, readMocapClip } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth, mpjpe, pressGap, seededNormal, trueFlips } from '../../test-support/mocapDrawings.ts';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { FRONT_ORTHO as ortho } from '../../test-support/cameraFixtures.ts';
import { heldOutExemplars } from '../../test-support/mocapExemplars.ts';
import { bipedPriors, bipedPriorsByName, priorCost } from './posePriors.ts';
import { solveAuto, type AutoOptions } from './solveAuto.ts';
import { bipedKnowledge } from './bipedExemplars.ts';
import { bipedTemplate } from '../skeleton/templates.ts';
import { BIPED_WALK_CAMERA, bipedWalk } from '../../test-support/bipedWalk.ts';


// A two-segment arm turning about the vertical axis through its shoulder: both limbs swing
// through the picture plane once, at constant speed.
const arm = makeSkeleton({
  joints: [
    { name: 'shoulder', rest: [0, 1, 0] },
    { name: 'elbow', rest: [0.3 * Math.cos(-1), 1, 0.3 * Math.sin(-1)] },
    { name: 'wrist', rest: [0.6 * Math.cos(-1), 0.8, 0.6 * Math.sin(-1)] },
  ],
  segments: [
    ['shoulder', 'elbow'],
    ['elbow', 'wrist'],
  ],
});
const armAt = (angle: number): WorldPoint[] => [
  [0, 1, 0],
  [0.3 * Math.cos(angle), 1, 0.3 * Math.sin(angle)],
  [0.6 * Math.cos(angle), 0.8, 0.6 * Math.sin(angle)],
];
const swing = Array.from({ length: 40 }, (_, t) => armAt(-1 + t * 0.05));

function drawings(truth: WorldPoint[][], camera: Camera): FrameInput[] {
  const problem = makeProblem(arm, camera);
  return truth.map((pts) => ({
    targets: pts.map((p) => projectPoint(problem.camera, p)!) as PixelPoint[],
    pins: [pts[0]],
  }));
}

/**
 * A shared clip drawn exactly through one benchmark camera and solved with the biped priors and
 * its rigid groups (and `withExemplars`, the exemplars of the other performers, as the accuracy
 * bench solves): how many segments have a far end whose name matches `end`, and where those
 * come out on the wrong side (as `name@frame`), counted as the accuracy bench counts presses —
 * only where the two solutions are more than 3.4 cm apart on a 1.7 m figure.
 */
function mirroredExactly(clipFile: string, cameraName: string, end: RegExp, withExemplars = false): { segments: number; wrong: string[] } {
  const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith(clipFile))!, 30, 400);
  const { camera } = benchmarkCameras(truth).find((c) => c.name === cameraName)!;
  const exemplars = withExemplars ? { exemplars: heldOutExemplars(truth.clip), joints: truth.mapping.bipedJoint } : null;
  const auto = solveAuto(makeProblem(truth.skeleton, camera), drawMocap(truth, camera, { kind: 'exact' }), { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups, exemplars });
  const flips = trueFlips(truth, camera);
  const name = (s: number) => truth.skeleton.joints[truth.skeleton.segments[s].b].name;
  const picked = truth.skeleton.segments.flatMap((_, s) => (end.test(name(s)) ? [s] : []));
  const wrong: string[] = [];
  auto.diagnostics.forEach((d, t) => {
    for (const f of d.flips) if (picked.includes(f.segment) && f.rootGap > pressGap(truth) && auto.frames[t].pose.flips[f.segment] !== flips[t][f.segment]) wrong.push(`${name(f.segment)}@${t}`);
  });
  return { segments: picked.length, wrong };
}

/**
 * The animator flips `segment` at frame `at` of `frames`, from the state a first solve (`first`,
 * made here unless given) gave it: the state flipped to, the drawings with the flip, a full solve
 * of them, and a re-solve reusing the first (`reuse`), which must agree.
 */
function flipAndResolve(problem: ReturnType<typeof makeProblem>, frames: FrameInput[], options: Partial<AutoOptions>, segment: number, at = 20, first = solveAuto(problem, frames, options)) {
  const state = first.frames[at].pose.flips[segment] === 'toward' ? 'away' : 'toward';
  const flipped = frames.map((f, t) => (t === at ? { ...f, flips: Object.assign([], { [segment]: state }) } : f));
  return {
    state,
    flipped,
    full: solveAuto(problem, flipped, options),
    partial: solveAuto(problem, flipped, { ...options, reuse: { result: first, segments: [segment] } }),
  };
}

describe('solveAuto (the sequence solve)', () => {
  it('follows a limb through the picture plane where the thesis bounces it back', () => {
    const problem = makeProblem(arm, ortho);
    const frames = drawings(swing, ortho);
    const greedy: WorldPoint[][] = [];
    solveFrames(problem, frames, 'greedy', (s) => greedy.push(s.pose.positions));
    // After the crossing the inherited flip mirrors the arm: the thesis' "press a key here".
    expect(distance(greedy[39][1], swing[39][1])).toBeGreaterThan(0.3);
    const auto = solveAuto(problem, frames);
    auto.frames.forEach((f, t) => f.pose.positions.forEach((p, j) => expectVecClose(p, swing[t][j], 1e-6, `frame ${t} joint ${j}`)));
  });

  it('keeps the animator flips as hard constraints', () => {
    const problem = makeProblem(arm, ortho);
    // Frame 30's elbow explicitly "away": the solve must put it behind the shoulder there.
    const frames = drawings(swing, ortho).map((f, t) => (t === 30 ? { ...f, flips: ['away' as const] } : f));
    const auto = solveAuto(problem, frames);
    expect(auto.frames[30].pose.flips[0]).toBe('away');
    expect(auto.frames[30].pose.positions[1][2]).toBeLessThan(0);
    expect(auto.diagnostics[30].flips.find((d) => d.segment === 0)?.automatic).toBe(false);
    expect(auto.diagnostics[29].flips.find((d) => d.segment === 0)?.automatic).toBe(true);
  });

  it('keeps flips the drawing contradicts, in refine and auto: a real dance drawn exactly in side view, every limb of one frame given "away", root free, breaks none of them', () => {
    // Before, refine left limbs up to 30% of their length across, auto 36%.
    const clip = listMocapClips().find((c) => c.file.includes('indian_dance_04'))!;
    const truth = loadMocapTruth(clip, 30, 30);
    const { camera } = benchmarkCameras(truth)[0];
    const problem = makeProblem(truth.skeleton, camera);
    const frames = drawMocap(truth, camera, { kind: 'exact' }, 1).map((f, t) => ({ targets: f.targets, ...(t === 2 ? { flips: truth.skeleton.segments.map(() => 'away' as const) } : {}) }));
    const options = { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint) };
    const refined: FrameSolution[] = [];
    solveFrames(problem, frames, 'refine', (f) => refined.push(f));
    expect(flipsBroken(problem, frames[2], refined[2].pose.positions)).toEqual([]);
    const auto = solveAuto(problem, frames, options);
    expect(flipsBroken(problem, frames[2], auto.frames[2].pose.positions)).toEqual([]);
    expect(auto.frames[2].pose.flips.every((f) => f === 'away')).toBe(true);
    for (const f of [refined[2], auto.frames[2]]) expect(f.strained).toEqual([]);
  });

  it('keeps a flip on a limb whose end is not drawn in that frame, in refine and auto', () => {
    const clip = listMocapClips().find((c) => c.file.includes('indian_dance_04'))!;
    const truth = loadMocapTruth(clip, 30, 30);
    const { camera } = benchmarkCameras(truth)[1];
    const problem = makeProblem(truth.skeleton, camera);
    const knee = truth.mapping.bipedJoint.leftKnee!;
    const thigh = truth.skeleton.segments.findIndex((s) => s.b === knee);
    const flips = trueFlips(truth, camera);
    // Every other frame from 10 on draws no knee and says the thigh is on the side it is not.
    const undrawn = (t: number) => t >= 10 && t % 2 === 0;
    const frames = drawMocap(truth, camera, { kind: 'exact' }, 1).map((f, t) =>
      undrawn(t) ? { targets: f.targets.map((p, j) => (j === knee ? undefined : p)), pins: f.pins, flips: Object.assign([], { [thigh]: flips[t][thigh] === 'away' ? 'toward' : 'away' }) } : f,
    );
    const refined: FrameSolution[] = [];
    solveFrames(problem, frames, 'refine', (f) => refined.push(f));
    const auto = solveAuto(problem, frames, { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint) }).frames;
    for (let t = 10; t < 30; t += 2) {
      expect(flipsBroken(problem, frames[t], refined[t].pose.positions), `refine, frame ${t}`).toEqual([]);
      expect(flipsBroken(problem, frames[t], auto[t].pose.positions), `auto, frame ${t}`).toEqual([]);
    }
    // auto carries the undrawn knee mirrored to the asked side, not onto the picture plane: in
    // frames 10-18 the thigh lies 15-32% of its length out of the plane.
    const { a, b, length } = truth.skeleton.segments[thigh];
    for (let t = 10; t < 20; t += 2) expect(Math.abs(segmentDepth(problem.camera, auto[t].pose.positions[a], auto[t].pose.positions[b])), `frame ${t}`).toBeGreaterThan(0.1 * length);
  });

  it('refuses a number it cannot use, naming the option: an fps or angular acceleration not positive and finite, a proportion tolerance below 0 or NaN, a string or null; undefined is the default', () => {
    const problem = makeProblem(arm, ortho);
    const frames = drawings(swing.slice(0, 5), ortho);
    for (const fps of [NaN, 0, -24, Infinity]) expect(() => solveAuto(problem, frames, { fps })).toThrow(`solveAuto: fps must be a positive finite number (frames a second), got ${fps}`);
    for (const angularAcceleration of [NaN, 0, -60]) expect(() => solveAuto(problem, frames, { angularAcceleration })).toThrow(`solveAuto: angularAcceleration must be a positive finite number (rad/s²), got ${angularAcceleration}`);
    for (const proportionTolerance of [NaN, -0.03]) expect(() => solveAuto(problem, frames, { proportionTolerance })).toThrow(`solveAuto: proportionTolerance must be a number of at least 0 (Infinity corrects no limb), got ${proportionTolerance}`);
    // A script's string is said to be one.
    expect(() => solveAuto(problem, frames, { fps: '24' as unknown as number })).toThrow('solveAuto: fps must be a positive finite number (frames a second), got a string, "24"');
    expect(() => solveAuto(problem, frames, { proportionTolerance: '0.03' as unknown as number })).toThrow('got a string, "0.03"');
    expect(() => solveAuto(problem, frames, { proportionTolerance: '0.1' as unknown as number })).toThrow('solveAuto: proportionTolerance must be a number of at least 0 (Infinity corrects no limb), got a string, "0.1"');
    expect(() => solveAuto(problem, frames, { proportionTolerance: null as unknown as number })).toThrow('solveAuto: proportionTolerance must be a number of at least 0 (Infinity corrects no limb), got null');
    expect(() => solveAuto(problem, frames, { fps: null as unknown as number })).toThrow('solveAuto: fps must be a positive finite number (frames a second), got null');
    // An optional option passed through as undefined is not given: it takes the default.
    const plain = solveAuto(problem, frames).frames;
    expect(solveAuto(problem, frames, { fps: undefined, angularAcceleration: undefined, proportionTolerance: undefined, refineSequence: undefined, priors: undefined }).frames).toEqual(plain);
    for (const options of [{ fps: 0.5 }, { angularAcceleration: 1e-3 }, { proportionTolerance: 0 }, { proportionTolerance: Infinity }]) expect(solveAuto(problem, frames, options).frames).toHaveLength(5);
  });

  it('keeps every flip of a rough drawing given the true flips in every frame: none reads or lies on the other side', () => {
    // A limb drawn at or beyond its full length is placed in the picture plane, where its own
    // depth is rounding's; the refinement used to take that side and move the limb out on it.
    const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk.bvh'))!, 30, 60, { biped: true });
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'front')!;
    const problem = makeProblem(truth.skeleton, camera);
    const flips = trueFlips(truth, camera);
    const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 7).map((f, t) => ({ ...f, flips: flips[t] }));
    const auto = solveAuto(problem, frames, { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint) });
    let across = 0;
    let misread = 0;
    auto.frames.forEach((f, t) => {
      truth.skeleton.segments.forEach((seg, s) => {
        const p = f.pose.positions;
        const depth = dot(sub(p[seg.b], p[seg.a]), viewDirectionAt(problem.camera, p[seg.b])) / seg.length;
        if ((flips[t][s] === 'away' ? depth : -depth) < -1e-9) across++;
        if (f.pose.flips[s] !== flips[t][s]) misread++;
      });
    });
    expect({ across, misread }).toEqual({ across: 0, misread: 0 });
  });

  it('takes a left ankle pinned at its true place every third frame, the root free, as help: a walk drawn exactly or roughly comes out no further off', () => {
    // The ankle, pinned most, used to be the walk's root, its depth read off the drawing's size as
    // if it were the figure's: drawn exactly, the three-quarter view came out 9.0 px and 314 mm off
    // (32.7 mm without the pins); drawn roughly, the front view 359 mm (205 without). Measured
    // 0.31 px and 36.4 mm, 185 mm.
    const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk.bvh'))!, 30, 60, { biped: true });
    const ankle = truth.mapping.bipedJoint.leftAnkle!;
    const solve = (cameraName: string, noise: Parameters<typeof drawMocap>[2], every: number) => {
      const { camera } = benchmarkCameras(truth).find((c) => c.name === cameraName)!;
      const frames = drawMocap(truth, camera, noise, 3).map((f, t): FrameInput => ({ targets: f.targets, ...(every && t % every === 0 ? { pins: Object.assign([], { [ankle]: truth.frames[t][ankle] }) } : {}) }));
      const auto = solveAuto(makeProblem(truth.skeleton, camera), frames, { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint) });
      return { worstPx: Math.max(...auto.frames.map((f) => f.residualPx)), error: mpjpe(truth, auto.frames.map((f) => f.pose.positions)) };
    };
    const exact = solve('three-quarter', { kind: 'exact' }, 3);
    expect(exact.worstPx).toBeLessThan(0.5);
    expect(exact.error).toBeLessThan(1.15 * solve('three-quarter', { kind: 'exact' }, 0).error);
    const rough = { kind: 'white', lengthSigma: 0.05, jitterPx: 2 } as const;
    expect(solve('front', rough, 3).error).toBeLessThan(solve('front', rough, 0).error);
  });

  it('keeps a plane-locked root on its plane in frames that do not draw it, as refine does', () => {
    // Nothing pinned: the locked shoulder is the walk's root. Where it is undrawn the per-frame
    // start carried it along with the arm, off its plane, and the walk kept it there.
    const locked = makeSkeleton({
      joints: arm.joints.map((j, i) => (i === 0 ? { ...j, lock: { point: [0, 1, 0] as WorldPoint, normal: [0, 1, 0] as WorldPoint } } : j)),
      segments: [
        ['shoulder', 'elbow'],
        ['elbow', 'wrist'],
      ],
    });
    const camera: Camera = { projection: 'perspective', position: [0.4, 1.3, 3], target: [0, 1, 0], up: [0, 1, 0], fovY: 40, width: 1280, height: 720 };
    const problem = makeProblem(locked, camera);
    const moved = swing.map((pts, t) => pts.map((p): WorldPoint => [p[0] + 0.01 * t, p[1], p[2] - 0.005 * t]));
    const frames = moved.map((pts, t) => ({ targets: pts.map((p, j) => (j === 0 && t % 3 === 1 ? undefined : projectPoint(problem.camera, p)!)) }));
    const offPlane = (solved: { pose: { positions: WorldPoint[] } }[]) => Math.max(...solved.map((f) => Math.abs(f.pose.positions[0][1] - 1)));
    expect(offPlane(solveAuto(problem, frames, { fps: 30 }).frames)).toBeLessThan(1e-9);
    const refined: { pose: { positions: WorldPoint[] } }[] = [];
    solveFrames(problem, frames, 'refine', (s) => refined.push(s));
    expect(offPlane(refined)).toBeLessThan(1e-9);
  });

  it('fits an exact drawing of a chain whose plane-locked end or centre is undrawn in some frames, as refine does or closer', () => {
    // QA15's lockend.mts: a five-joint chain, one joint locked to its true plane z = 0, a fifth of
    // the points undrawn. Where the locked root was undrawn the walk's start kept another joint's
    // depth, and the limbs hung from there read as drawn too long, every frame's drawing divided
    // by it: 4.3 px (end) and 6.4 px (centre) off at worst, refine 0.04 and 2.2. Each frame is now
    // fitted first, as for a free root, and a frame the walk still misses keeps its fit. Measured
    // 0.00 and 0.08 px.
    const camera: Camera = { projection: 'perspective', position: [0.3, 1.2, 5], target: [0, 1, 0], up: [0, 1, 0], fovY: 40, width: 1280, height: 720 };
    for (const locked of [0, 2]) {
      const poses = Array.from({ length: 40 }, (_, t) => {
        const dirs = [0, 1, 2, 3].map((k): WorldPoint => {
          const a = 0.8 * Math.sin(t / (4 + k) + k), b = 0.9 * Math.cos(t / (5 + k) + 2 * k);
          return scale([Math.cos(b) * Math.sin(a), Math.cos(b) * Math.cos(a), Math.sin(b)], 0.35);
        });
        const P: WorldPoint[] = [];
        P[locked] = [0.3 * Math.sin(t / 9), 1 + 0.1 * Math.sin(t / 7), 0];
        for (let j = locked + 1; j < 5; j++) P[j] = addScaled(P[j - 1], dirs[j - 1], 1);
        for (let j = locked - 1; j >= 0; j--) P[j] = addScaled(P[j + 1], dirs[j], -1);
        return P;
      });
      const chain = makeSkeleton({
        joints: poses[0].map((rest, j) => ({ name: `j${j}`, rest, ...(j === locked ? { lock: { point: [0, 0, 0] as WorldPoint, normal: [0, 0, 1] as WorldPoint } } : {}) })),
        segments: [0, 1, 2, 3].map((k): [string, string] => [`j${k}`, `j${k + 1}`]),
      });
      const problem = makeProblem(chain, camera);
      let seed = 5;
      const undrawn = () => (seed = (seed * 16807) % 2147483647) / 2147483647 <= 0.2;
      const frames = poses.map((P) => ({ targets: P.map((p) => (undrawn() ? undefined : projectPoint(problem.camera, p)!)) }));
      const worst = (solved: { residualPx: number }[]) => Math.max(...solved.map((f) => f.residualPx));
      const refined: { residualPx: number }[] = [];
      solveFrames(problem, frames, 'refine', (s) => refined.push(s));
      const auto = solveAuto(problem, frames, { fps: 24 });
      expect(worst(auto.frames)).toBeLessThan(0.1);
      expect(worst(auto.frames)).toBeLessThanOrEqual(worst(refined));
    }
  });

  it('re-solves only what hangs off a flipped segment, with the same result as a full solve', () => {
    const problem = makeProblem(arm, ortho);
    const frames = drawings(swing, ortho);
    const first = solveAuto(problem, frames);
    const flipped = frames.map((f, t) => (t === 35 ? { ...f, flips: [undefined, 'toward' as const] } : f));
    const full = solveAuto(problem, flipped);
    const partial = solveAuto(problem, flipped, { reuse: { result: first, segments: [1] } });
    expect(partial.frames.map((f) => f.pose.positions)).toEqual(full.frames.map((f) => f.pose.positions));
    expect(partial.diagnostics).toEqual(full.diagnostics);
    expect(full.frames[35].pose.flips[1]).toBe('toward');
  });

  it('reports its progress in passes over the frames, rising to the total, without changing the result', () => {
    const problem = makeProblem(arm, ortho);
    const frames = drawings(swing, ortho);
    const calls: [number, number][] = [];
    const reported = solveAuto(problem, frames, { onProgress: (done, total) => calls.push([done, total]) });
    // 40 frames: the greedy start, the two segments each over all frames, the frames finished in
    // chunks of 32, then the refinement's four passes (3 by segment, 1 by frame), all done at
    // once: the drawing is exact, so it has nothing to do.
    expect(calls).toEqual([
      [40, 320],
      [80, 320],
      [120, 320],
      [152, 320],
      [160, 320],
      [320, 320],
    ]);
    expect(reported).toEqual(solveAuto(problem, frames));

    // Re-solving after a flip skips the greedy start; the reused segment still counts as done.
    const flipped = frames.map((f, t) => (t === 35 ? { ...f, flips: [undefined, 'toward' as const] } : f));
    const again: [number, number][] = [];
    const partial = solveAuto(problem, flipped, { reuse: { result: reported, segments: [1] }, onProgress: (done, total) => again.push([done, total]) });
    expect(again).toEqual([
      [40, 280],
      [80, 280],
      [112, 280],
      [120, 280],
      [280, 280],
    ]);
    expect(partial).toEqual(solveAuto(problem, flipped, { reuse: { result: reported, segments: [1] } }));
  });

  it('reports monotone progress ending at the total on a real noisy clip', () => {
    const clip = listMocapClips().find((c) => c.file.includes('fairmotion'))!;
    const truth = loadMocapTruth(clip, 30, 45);
    const { camera } = benchmarkCameras(truth)[0];
    const problem = makeProblem(truth.skeleton, camera);
    const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 3);
    const calls: [number, number][] = [];
    const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
    const reported = solveAuto(problem, frames, { fps: 30, priors, onProgress: (done, total) => calls.push([done, total]) });
    // The walk (greedy start, every segment, the frames finished), then the refinement's 4 passes.
    const walk = frames.length * (truth.skeleton.joints.length + 1);
    const total = walk + 4 * frames.length;
    expect(calls.every(([, t]) => t === total)).toBe(true);
    calls.forEach(([done], i) => expect(done).toBeGreaterThan(i ? calls[i - 1][0] : 0));
    expect(calls[calls.length - 1][0]).toBe(total);
    expect(calls.length).toBeGreaterThan(truth.skeleton.segments.length);
    // The refinement is counted: the drawing is noisy, so its passes report as they go.
    expect(calls.filter(([done]) => done > walk).length).toBeGreaterThan(2);
    expect(reported).toEqual(solveAuto(problem, frames, { fps: 30, priors }));
  });

  it('with the drawing scale, progress still runs once to the end: the first solve, then the second solve or the refinement', () => {
    const clip = listMocapClips().find((c) => c.file.includes('fairmotion'))!;
    const truth = loadMocapTruth(clip, 30, 60);
    const { camera } = benchmarkCameras(truth)[0];
    const problem = makeProblem(truth.skeleton, camera);
    const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
    // A walking scale the estimate applies (a second solve), and plain noise it does not (the refinement).
    const drawings = [
      drawMocap(truth, camera, { kind: 'exact', scaleWalk: 0.01 }, 5),
      drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 6),
    ];
    const applied: boolean[] = [];
    for (const frames of drawings) {
      const calls: [number, number][] = [];
      const result = solveAuto(problem, frames, { fps: 30, priors, drawingScale: true, onProgress: (done, total) => calls.push([done, total]) });
      applied.push(result.drawingScale!.applied);
      // The first solve's walk, and as much again plus the refinement's 4 passes for what follows.
      const total = 2 * frames.length * (truth.skeleton.joints.length + 1) + 4 * frames.length;
      expect(calls.every(([, t]) => t === total)).toBe(true);
      calls.forEach(([done], i) => expect(done).toBeGreaterThanOrEqual(i ? calls[i - 1][0] : 0));
      expect(calls[calls.length - 1][0]).toBe(total);
      // The second half of the bar is reported as it goes, not in one jump.
      expect(calls.filter(([done]) => done > total / 2 && done < total).length).toBeGreaterThan(2);
    }
    expect(applied).toEqual([true, false]);
  });

  it('chooses the limbs of a rigid body together: a real capture drawn exactly comes out at least as close on every camera, and 40% closer in all', () => {
    const clip = listMocapClips().find((c) => c.file.includes('salsa'))!;
    const truth = loadMocapTruth(clip, 30, 120);
    const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
    const totals = { together: 0, apart: 0, wrongTogether: 0, wrongApart: 0 };
    const wrong = (auto: ReturnType<typeof solveAuto>, flips: ReturnType<typeof trueFlips>) =>
      auto.diagnostics.reduce((n, d, t) => n + d.flips.filter((f) => f.rootGap > pressGap(truth) && auto.frames[t].pose.flips[f.segment] !== flips[t][f.segment]).length, 0);
    for (const { name, camera } of benchmarkCameras(truth)) {
      const problem = makeProblem(truth.skeleton, camera);
      const frames = drawMocap(truth, camera, { kind: 'exact' });
      const flips = trueFlips(truth, camera);
      const together = solveAuto(problem, frames, { fps: 30, priors, rigidGroups: truth.mapping.rigidGroups });
      const apart = solveAuto(problem, frames, { fps: 30, priors });
      const err = (auto: ReturnType<typeof solveAuto>) => mpjpe(truth, auto.frames.map((f) => f.pose.positions));
      expect(err(together), name).toBeLessThanOrEqual(err(apart) + 1e-9);
      totals.together += err(together);
      totals.apart += err(apart);
      totals.wrongTogether += wrong(together, flips);
      totals.wrongApart += wrong(apart, flips);
      for (const f of together.frames) {
        for (const s of truth.skeleton.segments) expect(Math.abs(distance(f.pose.positions[s.a], f.pose.positions[s.b]) - s.length) / s.length).toBeLessThan(1e-9);
      }
    }
    expect(totals.together).toBeLessThan(0.6 * totals.apart);
    expect(totals.wrongTogether).toBeLessThan(0.7 * totals.wrongApart);
  });

  it('does not take a joint depth that leaves a limb below it drawn longer than it is: a real walk drawn exactly in perspective comes out within 0.1 mm', () => {
    // Under a perspective camera a joint's two depths are not mirror images for what hangs below
    // it; without this check the walk's front view came out 20 mm off, an upper arm mirrored.
    const clip = listMocapClips().find((c) => c.file.endsWith('cmu_03_01_walk_uneven_terrain_cc.bvh'))!;
    const truth = loadMocapTruth(clip, 30, 400);
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'front')!;
    const problem = makeProblem(truth.skeleton, camera);
    const frames = drawMocap(truth, camera, { kind: 'exact' });
    const auto = solveAuto(problem, frames, { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups });
    expect(mpjpe(truth, auto.frames.map((f) => f.pose.positions)) * (1.7 / truth.mapping.figureHeight)).toBeLessThan(1e-4);
  });

  it('takes a thigh\'s side from the knee below it: in a noisy front view of a walk, a stride the thigh alone put behind the body comes out in front', () => {
    // A thigh swung forward and its mirror image, swung back, fit a rough drawing equally well;
    // only the knee tells them apart, bending backwards from one of them. Frames 138-210 of this
    // drawing: the right thigh 0.2-0.3 m in front of the hip; chosen by the thigh alone, behind.
    const clip = listMocapClips().find((c) => c.file.endsWith('cmu_131_02_start_walk_stop.bvh'))!;
    const truth = loadMocapTruth(clip, 30, 400);
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'front')!;
    const problem = makeProblem(truth.skeleton, camera);
    const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 1);
    const auto = solveAuto(problem, frames, { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups });
    const { rightHip: hip, rightKnee: knee } = truth.mapping.bipedJoint;
    const depth = (pts: WorldPoint[]) => dot(sub(pts[knee!], pts[hip!]), viewDirectionAt(problem.camera, pts[knee!]));
    let far = 0;
    let right = 0;
    for (let t = 138; t <= 210; t++) {
      const truthDepth = depth(truth.frames[t]);
      if (Math.abs(truthDepth) < 0.1) continue;
      far++;
      if (Math.sign(depth(auto.frames[t].pose.positions)) === Math.sign(truthDepth)) right++;
    }
    expect(far).toBe(47);
    expect(right).toBe(far);
  });

  it('starts a real walk drawn exactly on the sides of the skeleton built over its first drawing: no toe comes out mirrored there', () => {
    // Both toes start near the picture plane and lift off with a jolt; smoothness alone bounced
    // the left one off the plane in frame 0 (with its share bone: 2 of these 4).
    expect(mirroredExactly('cmu_07_04_slow_walk_cc.bvh', 'front', /ToeBase/)).toEqual({ segments: 4, wrong: [] });
  });

  it('keeps a finger on its side of the hand: a real walk drawn exactly in front view takes no finger bone for its mirror image', () => {
    // A finger bone alone moves as smoothly as its mirror image; in the hand's own frame it
    // hardly moves, and the mirror swings as the hand turns. Without that, 5 of its bones here.
    expect(mirroredExactly('cmu_02_01_walk_cc.bvh', 'front', /(Index|Mid|Ring|Pinky|Thumb)[23]$/)).toEqual({ segments: 20, wrong: [] });
  });

  it('reads the priors for rough drawings in full on rough drawings only: the neck leans back at most 30°', () => {
    const clip = listMocapClips().find((c) => c.file.endsWith('cmu_131_02_start_walk_stop.bvh'))!;
    const truth = loadMocapTruth(clip, 30, 90);
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'front')!;
    const problem = makeProblem(truth.skeleton, camera);
    const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
    const J = truth.mapping.bipedJoint;
    const neck = priors.filter((p) => p.rough);
    expect(neck).toEqual([{ kind: 'facing', segment: truth.skeleton.segments.findIndex((s) => s.a === J.chest && s.b === J.neck), lateral: [J.rightHip, J.leftHip], up: [J.hips, J.spine], minForward: -0.5, rough: true }]);
    // In the body's own axes at frame 0: leaning 20° back is plausible; 45° back breaks the
    // prior by (cos 135° + 0.5) / (1 - 0.5), squared, at the prior weight.
    const pose = truth.frames[0];
    const lateral = direction(pose[J.rightHip!], pose[J.leftHip!]);
    const up = direction(pose[J.hips!], pose[J.spine!]);
    const forward = normalize(cross(lateral, up));
    const leaning = (deg: number) => normalize(addScaled(scale(up, Math.cos((deg * Math.PI) / 180)), forward, -Math.sin((deg * Math.PI) / 180)));
    expect(priorCost(truth.skeleton, neck[0], J.chest!, pose, leaning(20))).toBe(0);
    expect(priorCost(truth.skeleton, neck[0], J.chest!, pose, leaning(45))).toBeCloseTo(4 * ((Math.cos((135 * Math.PI) / 180) + 0.5) / 0.5) ** 2, 12);
    const without = priors.filter((p) => !p.rough);
    const solve = (frames: FrameInput[], ps: typeof priors) => solveAuto(problem, frames, { fps: truth.fps, priors: ps, rigidGroups: truth.mapping.rigidGroups });
    const exact = drawMocap(truth, camera, { kind: 'exact' });
    const flips = (r: ReturnType<typeof solve>) => r.frames.map((f) => f.pose.flips);
    expect(flips(solve(exact, priors))).toEqual(flips(solve(exact, without)));
    const rough = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.1, jitterPx: 4 }, 5);
    expect(solve(rough, priors)).not.toEqual(solve(rough, without));
  });

  it('breaks an exact drawing\'s ties with the priors for rough drawings: a real bend to scoop, seen orthographically, keeps its neck leaning forward', () => {
    // From frame 77 on, the neck's twist bones lean forward or back equally well for the drawing
    // and the smoothness, and the exemplars' tie-break leaned them back.
    expect(mirroredExactly('cmu_02_06_bend_over_scoop_up_cc.bvh', 'orthographic', /Neck/, true)).toEqual({ segments: 2, wrong: [] });
  });

  it('reads a drawing that is exact as a whole as exact in every limb: a real jog drawn exactly in side view comes within 10 mm', () => {
    // Its feet move fast enough that their own third differences pass the noise floor; judged one
    // by one, they were smoothed as noisy and the jog came out 30 mm off.
    const clip = listMocapClips().find((c) => c.file.endsWith('cmu_02_03_run_jog_makehuman.bvh'))!;
    const truth = loadMocapTruth(clip, 30, 400);
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'side')!;
    const problem = makeProblem(truth.skeleton, camera);
    const auto = solveAuto(problem, drawMocap(truth, camera, { kind: 'exact' }), { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups });
    expect((mpjpe(truth, auto.frames.map((f) => f.pose.positions)) * 1.7) / truth.mapping.figureHeight).toBeLessThan(0.01);
  });

  /**
   * The demo's jump: 19 drawings of a standing jump, 12 a second, drawn exactly through a
   * perspective camera 4 m away, no pins; the skeleton built in the first drawing's pose, moved
   * `shift` metres along x (away from the camera), and the mean joint error (m) of `auto`.
   */
  function demoJump(shift: number): { error: number; residual: number } {
    const parsed = parseBvh(readMocapClip(listMocapClips().find((c) => c.file.endsWith('fairmotion/cmu_01_01_playground_forward_jumps.bvh'))!));
    if (!parsed.ok) throw new Error(parsed.error);
    const made = bvhToSkeleton(parsed.clip, { majorLimbs: true, names: 'biped' });
    if (!made.ok) throw new Error(made.error);
    const world: WorldPoint[][] = [];
    for (let f = 20; f <= 200; f += 10) world.push(bvhSkeletonPositions(parsed.clip, made.mapping, f).map((p): WorldPoint => [p[0] - 0.57, p[1], p[2] + 0.74]));
    const skeleton = makeSkeleton({
      joints: made.skeleton.joints.map((j, i) => ({ name: j.name, rest: [world[0][i][0] + shift, world[0][i][1], world[0][i][2]] as WorldPoint })),
      segments: made.skeleton.segments.map((seg) => [made.skeleton.joints[seg.a].name, made.skeleton.joints[seg.b].name]),
    });
    const camera: Camera = { projection: 'perspective', position: [-4, 1.2, 0], target: [0, 1, 0], up: [0, 1, 0], fovY: 35, width: 1920, height: 1080 };
    const problem = makeProblem(skeleton, camera);
    const frames = world.map((pts) => ({ targets: pts.map((p) => projectPoint(problem.camera, p)!) as PixelPoint[] }));
    const solved = solveAuto(problem, frames, { fps: 12, priors: bipedPriorsByName(skeleton), rigidGroups: made.mapping.rigidGroups });
    let sum = 0;
    solved.frames.forEach((f, k) => f.pose.positions.forEach((p, j) => (sum += distance(p, world[k][j]))));
    return { error: sum / (world.length * skeleton.joints.length), residual: Math.max(...solved.frames.map((f) => f.residualPx)) };
  }

  it('reads what a joint carries only where the drawing\'s scale is known: the demo\'s jump, drawn exactly with its root free, comes within 15 mm', () => {
    // The free root's depth is fitted frame by frame, a few centimetres off as the figure moves,
    // which under perspective reads some limbs as out of reach by more than the check's half a
    // per cent: with the check the jump came out 34 mm off (and worse than the poses stored in
    // the demo). Measured 11.6 mm (17.7 when the root kept the first frame's depth; its drawn size
    // changes by under 8%, so each frame's fit starts at the depth of the frame before).
    expect(demoJump(0).error).toBeLessThan(0.015);
  });

  it('starts a free root where the first drawing\'s size puts it: the jump drawn twice as large, or half, as its skeleton was built comes within 7 cm', () => {
    // Built 2 m nearer the camera than drawn (drawn at half its size) or 4 m farther (twice):
    // 1.7 and 3.3 m off, up to 109 px from the drawing, when the solve started from the rest
    // pose. Measured 10.6 and 59 mm, at most 2.7 px.
    for (const shift of [-2, 4]) {
      const { error, residual } = demoJump(shift);
      expect(error).toBeLessThan(0.07);
      expect(residual).toBeLessThan(5);
    }
  });

  it('follows a free root towards the camera: a walk drawn exactly under perspective, nothing pinned, the flips given, comes within 2 cm and half a pixel of its drawing', () => {
    // What from-bvh makes of a walk towards its camera (every drawing posed, with the capture's
    // flips). Nothing tells the hips' depth but the drawing's size; when the root kept the first
    // frame's depth, the figure grew in the picture as limbs drawn too long: 2.1 m off, every frame
    // 68–151 px from its drawing. Measured 14 mm, max residual 0.27 px (32 mm and 5.1 px before each
    // frame was moved out to its farthest fit and refitted where the walk left it off the
    // drawing; 52 mm and 2.7 px when each frame's fit started at the depth of the frame before).
    const clip = listMocapClips().find((c) => c.file.endsWith('TMoCo__InverseKinematics/cmu_02_01_walk.bvh'))!;
    const made = bvhToScene(readMocapClip(clip), { captureFps: clip.trueFps });
    if (!made.ok) throw new Error(made.error);
    const doc = made.value.document;
    const unpinned = { ...doc, scene: { ...doc.scene, poses: Object.fromEntries(Object.entries(doc.scene.poses).map(([id, p]) => [id, { ...p, pins: {} }])) } };
    const view = documentSkeleton(unpinned.scene.skeleton);
    const { indices, frames, fps } = documentSequence(unpinned, view);
    const problem = makeProblem(view.skeleton, unpinned.scene.camera);
    const solved = solveAuto(problem, frames, { fps, priors: bipedPriorsByName(view.skeleton), rigidGroups: view.rigidGroups });
    let sum = 0;
    indices.forEach((i, k) => view.pointIds.forEach((id, j) => (sum += distance(solved.frames[k].pose.positions[j], doc.scene.poses[doc.frames[i].id].positions[id]))));
    expect(sum / (indices.length * view.pointIds.length)).toBeLessThan(0.02);
    expect(Math.max(...solved.frames.map((f) => f.residualPx))).toBeLessThan(0.5);
    // The fitted depths are a little off still: a shin reads 5.7% long (a proportion error).
    expect(Math.max(1, ...solved.proportionErrors.map((e) => e.factor))).toBeLessThan(1.06);
  });

  it('finds the same 3D in an exact drawing with its root free at any resolution: a walk drawn at 1920x1080 and at 5760x3240 comes out within a micrometre of itself, seen from the side or the front', () => {
    // The same picture at three times the resolution: the image and every drawn point scaled by 3.
    // With the fitting tolerances in pixels the two came out 0.67 m apart from the side (the
    // farthest fit's slack) and 0.38 m from the front (also the shortest limb read for the size,
    // 40 px: the figure is drawn small there). Measured 5e-13 and 1.4e-9 m.
    const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk_cc.bvh'))!, 30, 90, { biped: true });
    const options = { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups };
    const metres = 1.7 / truth.mapping.figureHeight;
    for (const name of ['side', 'front']) {
      const { camera } = benchmarkCameras(truth).find((c) => c.name === name)!;
      const drawn = drawMocap(truth, camera, { kind: 'exact' });
      const solveAt = (k: number) =>
        solveAuto(
          makeProblem(truth.skeleton, { ...camera, width: k * camera.width, height: k * camera.height }),
          drawn.map((f) => ({ targets: f.targets.map((p): PixelPoint | undefined => p && [k * p[0], k * p[1]]) })),
          options,
        ).frames;
      const hd = solveAt(1);
      const large = solveAt(3);
      const apart = Math.max(...hd.flatMap((f, t) => f.pose.positions.map((p, j) => distance(p, large[t].pose.positions[j]))));
      expect(apart * metres, name).toBeLessThan(1e-6);
    }
  });

  it('moves a free root that is not drawn with the drawn size: a walk towards the camera with only its left arm drawn (2 px) follows within 35 cm', () => {
    // Only a drawn root used to be moved to the size's depth: undrawn, the figure kept its first
    // depth (7.2 m) while the walk came to 3.3 m, the arm 2.1 m off and up to 116 px from its
    // drawing. Measured 0.27 m; the arm is still drawn 14 px from where it ends up on average
    // (up to 58: the walk carries the undrawn joints between the root and the arm rigidly).
    const clip = listMocapClips().find((c) => c.file.endsWith('TMoCo__InverseKinematics/cmu_02_01_walk.bvh'))!;
    const made = bvhToScene(readMocapClip(clip), { captureFps: clip.trueFps });
    if (!made.ok) throw new Error(made.error);
    const doc = made.value.document;
    const view = documentSkeleton(doc.scene.skeleton);
    const { indices, frames, fps } = documentSequence(doc, view);
    const problem = makeProblem(view.skeleton, doc.scene.camera);
    const armJoints = ['leftShoulder', 'leftElbow', 'leftWrist'].map((name) => view.skeleton.joints.findIndex((j) => j.name === name));
    const noise = seededNormal(5);
    const armOnly = frames.map((f) => ({ targets: f.targets.map((p, j): PixelPoint | undefined => (p && armJoints.includes(j) ? [p[0] + 2 * noise(), p[1] + 2 * noise()] : undefined)) }));
    const solved = solveAuto(problem, armOnly, { fps });
    let sum = 0;
    indices.forEach((i, k) => armJoints.forEach((j) => (sum += distance(solved.frames[k].pose.positions[j], doc.scene.poses[doc.frames[i].id].positions[view.pointIds[j]]))));
    expect(sum / (indices.length * armJoints.length)).toBeLessThan(0.35);
  });

  it('follows a free root towards the camera on a rough drawing by its drawn size: a real walk drawn with 5% / 2 px, nothing pinned, comes within 25 cm in front view and as before in side view', () => {
    // Keeping the first frame's depth, the front view came out 1.7 m off (the three-quarter view
    // 1.2 m). Measured: front 234 mm, three-quarter 176, side 38 (as before: a figure that stays
    // at one depth keeps it). Reading every frame off the same limbs took this walk from 170 and
    // 144 mm to those, and the bench's rough drawings closer (see freeRoot.ts).
    const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk_cc.bvh'))!, 30, 400);
    const error = (name: string) => {
      const { camera } = benchmarkCameras(truth).find((c) => c.name === name)!;
      const drawn = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 5).map((f) => ({ targets: f.targets }));
      const auto = solveAuto(makeProblem(truth.skeleton, camera), drawn, { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups });
      return (mpjpe(truth, auto.frames.map((f) => f.pose.positions)) * 1.7) / truth.mapping.figureHeight;
    };
    expect(error('front')).toBeLessThan(0.25);
    expect(error('three-quarter')).toBeLessThan(0.2);
    expect(error('side')).toBeLessThan(0.045);
  });

  it('reads a sparse flipbook drawn exactly as exact: a real dance at 12 drawings a second, orthographic view, comes out within 6 mm', () => {
    // Its fast limbs' third differences look like a rough drawing's noise at this rate (11.6 mm
    // when they were read so); none of them is ever drawn longer than it is.
    const clip = listMocapClips().find((c) => c.file.endsWith('indian_dance_13.bvh'))!;
    const truth = loadMocapTruth(clip, 12, 160);
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'orthographic')!;
    const auto = solveAuto(makeProblem(truth.skeleton, camera), drawMocap(truth, camera, { kind: 'exact' }), { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups });
    expect(mpjpe(truth, auto.frames.map((f) => f.pose.positions)) * (1.7 / truth.mapping.figureHeight)).toBeLessThan(0.006);
  });

  it('reads a real jog drawn exactly at 12 drawings a second, front view, as exact though its walk shows a limb too long in a few frames: within 8 mm', () => {
    // Its third differences read as noise; walked as exact it shows a limb drawn too long in a few
    // frames. Smoothed as a rough drawing: 60.1 mm.
    const clip = listMocapClips().find((c) => c.file.endsWith('cmu_02_03_run_jog_cc.bvh'))!;
    const truth = loadMocapTruth(clip, 12, 160);
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'front')!;
    const exemplars = { exemplars: heldOutExemplars(truth.clip), joints: truth.mapping.bipedJoint };
    const auto = solveAuto(makeProblem(truth.skeleton, camera), drawMocap(truth, camera, { kind: 'exact' }), { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups, exemplars });
    expect(mpjpe(truth, auto.frames.map((f) => f.pose.positions)) * (1.7 / truth.mapping.figureHeight)).toBeLessThan(0.008);
  });

  it('keeps a rigid body right-handed: turned half round from its rest pose, it is not taken for its mirror image', () => {
    const rest: WorldPoint[] = [[0, 1, 0], [0.1, 1, 0.05], [0, 1.1, -0.05], [-0.08, 0.95, 0.1]];
    const hand = makeSkeleton({
      joints: rest.map((p, i) => ({ name: `p${i}`, rest: p })),
      segments: [
        ['p0', 'p1'],
        ['p0', 'p2'],
        ['p0', 'p3'],
      ],
    });
    // Half a turn about the vertical through the wrist, then turning on: at frame 0 every depth is
    // the opposite of the rest pose's, which is exactly what the mirror image would show.
    const turned = (angle: number) => rest.map((p): WorldPoint => [p[0] * Math.cos(angle) + p[2] * Math.sin(angle), p[1], -p[0] * Math.sin(angle) + p[2] * Math.cos(angle)]);
    const truth = Array.from({ length: 30 }, (_, t) => turned(Math.PI + 0.03 * t));
    const problem = makeProblem(hand, ortho);
    const frames = truth.map((pts) => ({ targets: pts.map((p) => projectPoint(problem.camera, p)!) as PixelPoint[], pins: [pts[0]] }));
    const rigidGroups = [{ joint: 0, segments: [0, 1, 2] }];
    const solved = solveAuto(problem, frames, { rigidGroups });
    solved.frames.forEach((f, t) => f.pose.positions.forEach((p, j) => expectVecClose(p, truth[t][j], 1e-6, `frame ${t} joint ${j}`)));
    // Distances alone cannot tell: limb by limb the rest pose's lean wins and the hand is mirrored.
    const apart = solveAuto(problem, frames);
    expect(distance(apart.frames[0].pose.positions[3], truth[0][3])).toBeGreaterThan(0.1);
  });

  it('chooses limb by limb where the drawing is too rough to show the rigid body at the root or a lone limb with its anchor', () => {
    const clip = listMocapClips().find((c) => c.file.includes('salsa'))!;
    const truth = loadMocapTruth(clip, 30, 60);
    const { camera } = benchmarkCameras(truth)[2];
    const problem = makeProblem(truth.skeleton, camera);
    const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.1, jitterPx: 4 }, 11);
    const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
    const tree = spanningTree(truth.skeleton, truth.root);
    const leaving = (g: RigidGroup) => g.segments.filter((s) => tree.parent[otherEnd(truth.skeleton.segments[s], g.joint)] === g.joint).length;
    const rootOrLone = truth.mapping.rigidGroups.filter((g) => g.joint === truth.root || leaving(g) === 1);
    // The pelvis at the root; the collar bones, buttocks and finger joints, each a lone limb with its anchor.
    const names = rootOrLone.map((g) => truth.skeleton.joints[g.joint].name);
    expect(names).toEqual(expect.arrayContaining(['hip', 'lButtock', 'lCollar', 'rButtock', 'rCollar', 'rThumb1', 'lPinky1']));
    expect(names).toHaveLength(15);
    const apart = solveAuto(problem, frames, { fps: 30, priors });
    expect(solveAuto(problem, frames, { fps: 30, priors, rigidGroups: rootOrLone })).toEqual(apart);
  });

  it('chooses a body of several limbs away from the root as one even on a rough drawing: a real dance drawn with 5% noise comes out closer on three cameras of four, and 10% closer in all', () => {
    const clip = listMocapClips().find((c) => c.file.includes('salsa'))!;
    const truth = loadMocapTruth(clip, 30, 60);
    const error = (problem: ReturnType<typeof makeProblem>, frames: FrameInput[], rigidGroups: RigidGroup[]) =>
      mpjpe(truth, solveAuto(problem, frames, { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups }).frames.map((f) => f.pose.positions));
    let apartSum = 0;
    let togetherSum = 0;
    let closer = 0;
    for (const { camera } of benchmarkCameras(truth)) {
      const problem = makeProblem(truth.skeleton, camera);
      const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 11);
      const apart = error(problem, frames, []);
      const together = error(problem, frames, truth.mapping.rigidGroups);
      if (together < apart) closer++;
      apartSum += apart;
      togetherSum += together;
    }
    // Side 58.9 → 45.9 mm, three-quarter 36.9 → 36.4, front 146.5 → 111.4; the orthographic view
    // 46.5 → 47.8 (limb by limb it gains from the rough drawings' neck prior, which the chest's
    // body does not need). Summed 289 → 242 mm (scaled to a 1.7 m figure).
    expect(closer).toBe(3);
    expect(togetherSum).toBeLessThan(0.9 * apartSum);
  });

  it('keeps an appendage on its side of its body where its better candidate is the minus side: a real jump drawn exactly in three-quarter view takes no breast bone for its mirror image', () => {
    // A breast bone hangs off the ribs with the chest as its anchor, so its first candidate is
    // whichever depth keeps the distance to the anchor better; its direction in the chest's frame
    // was once worked out for the plus side whatever the candidate, and frame 166 took the mirror.
    expect(mirroredExactly('cmu_01_01_playground_forward_jumps_cc.bvh', 'three-quarter', /Breast$/)).toEqual({ segments: 2, wrong: [] });
  });

  it('keeps a twist bone on its bone: a real walk drawn exactly in orthographic view takes no twist bone for its mirror image', () => {
    // The rig's twist bones lie halfway along their bones, 0.03-1.5% off the line. Chosen on
    // their own, 52 of their frames here took the other side.
    expect(mirroredExactly('cmu_02_01_walk_cc.bvh', 'orthographic', /Twist0\d$/)).toEqual({ segments: 10, wrong: [] });
  });

  it('re-solves a twist bone with its bone when the animator flips the bone, as a full solve would', () => {
    const clip = listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk_cc.bvh'))!;
    const truth = loadMocapTruth(clip, 30, 40);
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'orthographic')!;
    const problem = makeProblem(truth.skeleton, camera);
    const { rigidGroups } = truth.mapping;
    const bone = truth.skeleton.segments.findIndex((seg) => truth.skeleton.joints[seg.a].name === 'CC_Base_L_Upperarm' && truth.skeleton.joints[seg.b].name === 'CC_Base_L_Forearm');
    const twist = truth.skeleton.segments.findIndex((seg) => truth.skeleton.joints[seg.b].name === 'CC_Base_L_UpperarmTwist02');
    const { state, full, partial } = flipAndResolve(problem, drawMocap(truth, camera, { kind: 'exact' }), { fps: 30, rigidGroups }, bone);
    expect(full.frames[20].pose.flips[twist]).toBe(state);
    expect(partial.frames.map((f) => f.pose.positions)).toEqual(full.frames.map((f) => f.pose.positions));
    expect(partial.diagnostics).toEqual(full.diagnostics);
  });

  it('chooses a body of two limbs limb by limb on a rough drawing, but as one on an exact drawing: a real jump\'s chest with both shoulders', () => {
    // Two limbs keep only their distance, which a rough drawing's proportions bend as much as it
    // tells one pattern from another (see MIN_ROUGH_BODY).
    const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('fairmotion/cmu_01_01_playground_forward_jumps.bvh'))!, 30, 120);
    const chest = truth.mapping.rigidGroups.filter((g) => g.joint !== truth.root);
    expect(chest.map((g) => [truth.skeleton.joints[g.joint].name, g.segments.length])).toEqual([['Spine1', 2]]);
    const { camera } = benchmarkCameras(truth)[2];
    const problem = makeProblem(truth.skeleton, camera);
    const solved = (noise: Parameters<typeof drawMocap>[2], rigidGroups: RigidGroup[]) => solveAuto(problem, drawMocap(truth, camera, noise, 3), { fps: 30, rigidGroups }).frames.map((f) => f.pose.positions);
    const rough = { kind: 'white', lengthSigma: 0.05, jitterPx: 2 } as const;
    expect(solved(rough, chest)).toEqual(solved(rough, []));
    expect(solved({ kind: 'exact' }, chest)).not.toEqual(solved({ kind: 'exact' }, []));
  });

  it('re-solves a whole rigid body when the animator flips one of its limbs, as a full solve would', () => {
    const clip = listMocapClips().find((c) => c.file.includes('salsa'))!;
    const truth = loadMocapTruth(clip, 30, 40);
    const { camera } = benchmarkCameras(truth)[1];
    const problem = makeProblem(truth.skeleton, camera);
    const rigidGroups = truth.mapping.rigidGroups;
    const hand = rigidGroups.find((g) => truth.skeleton.joints[g.joint].name === 'rHand')!;
    const ring = hand.segments[3];
    const { state, full, partial } = flipAndResolve(problem, drawMocap(truth, camera, { kind: 'exact' }), { fps: 30, rigidGroups }, ring);
    expect(full.frames[20].pose.flips[ring]).toBe(state);
    expect(partial.frames.map((f) => f.pose.positions)).toEqual(full.frames.map((f) => f.pose.positions));
    expect(partial.diagnostics).toEqual(full.diagnostics);
  });

  it('detects a limb drawn consistently too long and divides the error out', () => {
    const problem = makeProblem(arm, ortho);
    const frames = drawings(swing, ortho).map((f) => {
      const [s, e, w] = f.targets as PixelPoint[];
      const long = 1.12;
      const elbow: PixelPoint = [s[0] + long * (e[0] - s[0]), s[1] + long * (e[1] - s[1])];
      return { ...f, targets: [s, elbow, [elbow[0] + w[0] - e[0], elbow[1] + w[1] - e[1]]] as PixelPoint[] };
    });
    const auto = solveAuto(problem, frames);
    expect(auto.proportionErrors.map((p) => p.segment)).toEqual([0]);
    expect(auto.proportionErrors[0].factor).toBeCloseTo(1.12, 2);
    const err = Math.max(...auto.frames.map((f, t) => distance(f.pose.positions[1], swing[t][1])));
    expect(err).toBeLessThan(0.02);
  });

  it('keeps every segment length exact on a noisy real clip and beats the thesis there', () => {
    const clip = listMocapClips().find((c) => c.file.includes('fairmotion'))!;
    const truth = loadMocapTruth(clip, 30, 120);
    const { camera } = benchmarkCameras(truth)[1];
    const problem = makeProblem(truth.skeleton, camera);
    const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 7);
    const auto = solveAuto(problem, frames, { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint) });
    for (const f of auto.frames) {
      for (const s of truth.skeleton.segments) {
        expect(Math.abs(distance(f.pose.positions[s.a], f.pose.positions[s.b]) - s.length) / s.length).toBeLessThan(1e-9);
      }
    }
    const greedy: WorldPoint[][] = [];
    solveFrames(problem, frames, 'greedy', (s) => greedy.push(s.pose.positions));
    expect(mpjpe(truth, auto.frames.map((f) => f.pose.positions))).toBeLessThan(mpjpe(truth, greedy));
    for (const d of auto.diagnostics) for (const f of d.flips) expect(f.confidence).toBeGreaterThanOrEqual(0), expect(f.confidence).toBeLessThanOrEqual(1);
  });

  it('solves a drawing on twos as its drawings at half the rate: an exact one fits every frame', () => {
    const clip = listMocapClips().find((c) => c.file.includes('fairmotion'))!;
    const moving = loadMocapTruth(clip, 30, 60);
    const { camera } = benchmarkCameras(moving)[2];
    const problem = makeProblem(moving.skeleton, camera);
    const drawn = drawMocap(moving, camera, { kind: 'exact' }, 11);
    const frames = drawn.map((_, t) => drawn[t - (t % 2)]);
    const truth = { ...moving, frames: moving.frames.map((_, t) => moving.frames[t - (t % 2)]) };
    const auto = solveAuto(problem, frames, { fps: 30, priors: bipedPriors(moving.skeleton, moving.mapping.bipedJoint) });
    expect(auto.drawings).toEqual(frames.flatMap((_, t) => (t % 2 ? [] : [t])));
    // Solved frame by frame as shown, the hold's staircase read as noise: 30.6 mm and 3.8 px off.
    expect(mpjpe(truth, auto.frames.map((f) => f.pose.positions))).toBeLessThan(1e-3);
    for (const f of auto.frames) expect(f.residualPx).toBeLessThan(0.01);
    // The drawing-scale estimate is per frame too, each held frame its drawing's.
    const scaled = solveAuto(problem, frames, { fps: 30, drawingScale: true });
    expect(scaled.drawingScale!.scale.length).toBe(frames.length);
    for (let t = 1; t < frames.length; t += 2) expect(scaled.drawingScale!.scale[t]).toBe(scaled.drawingScale!.scale[t - 1]);
  });

  it('times each drawing: a jump drawn exactly on ones with four 8-frame holds comes out within 5 mm', () => {
    const clip = listMocapClips().find((c) => c.file.includes('cmu_01_01_playground_forward_jumps.bvh'))!;
    const moving = loadMocapTruth(clip, 24, 240);
    const { camera } = benchmarkCameras(moving).find((c) => c.name === 'front')!;
    const problem = makeProblem(moving.skeleton, camera);
    const held = (t: number) => [40, 100, 160, 210].find((h) => t >= h && t < h + 8) ?? t;
    const drawn = drawMocap(moving, camera, { kind: 'exact' }, 1);
    const frames = drawn.map((_, t) => drawn[held(t)]);
    const truth = { ...moving, frames: moving.frames.map((_, t) => moving.frames[held(t)]) };
    const exemplars = { exemplars: heldOutExemplars(moving.clip), joints: moving.mapping.bipedJoint };
    const auto = solveAuto(problem, frames, { fps: 24, priors: bipedPriors(moving.skeleton, moving.mapping.bipedJoint), rigidGroups: moving.mapping.rigidGroups, exemplars });
    // Taken as evenly spaced drawings, the time around each hold was squeezed: 29 mm.
    expect(mpjpe(truth, auto.frames.map((f) => f.pose.positions))).toBeLessThan(5e-3 * moving.mapping.figureHeight / 1.7);
  });

  it('reads an exact drawing on fours as exact: QA\'s biped walk, hips pinned, 12 drawings in 48 frames, fits every frame; drawn 2 px off, it is refined as rough', () => {
    const skeleton = bipedTemplate();
    const problem = makeProblem(skeleton, BIPED_WALK_CAMERA);
    const hips = skeleton.joints.findIndex((j) => j.name === 'hips');
    const walk = bipedWalk(48);
    const truth = walk.map((_, t) => walk[t - (t % 4)]);
    const noise = seededNormal(4);
    const drawn = (px: number) => {
      const drawings = walk.map((pts): FrameInput => ({
        targets: pts.map((p) => projectPoint(problem.camera, p)!.map((x) => x + px * noise()) as PixelPoint),
        pins: pts.map((p, j) => (j === hips ? p : undefined)),
      }));
      return drawings.map((_, t) => drawings[t - (t % 4)]);
    };
    const exact = solveAuto(problem, drawn(0), { fps: 24, ...bipedKnowledge(skeleton) });
    // 6 drawings a second: the walk's true third differences read as noise, and it was smoothed as
    // a rough drawing's: 5.5 px off, 116 mm from the truth.
    for (const f of exact.frames) expect(f.residualPx).toBeLessThan(1e-6);
    expect(exact.frames.map((f) => f.pose.positions)).toEqual(exact.unrefined!.map((f) => f.pose.positions));
    const error = (frames: FrameSolution[]) => frames.reduce((sum, f, t) => sum + f.pose.positions.reduce((s, p, j) => s + distance(p, truth[t][j]), 0), 0) / (48 * skeleton.joints.length);
    expect(error(exact.frames)).toBeCloseTo(0.0283, 4);
    const calls: [number, number][] = [];
    const rough = solveAuto(problem, drawn(2), { fps: 24, ...bipedKnowledge(skeleton), onProgress: (done, total) => calls.push([done, total]) });
    expect(rough.frames.map((f) => f.pose.positions)).not.toEqual(rough.unrefined!.map((f) => f.pose.positions));
    expect(Math.max(...rough.frames.map((f) => f.residualPx))).toBeGreaterThan(1);
    // Walked as exact first and given up, then as rough: the progress still rises once to the end.
    calls.forEach(([done, total], i) => {
      expect(total).toBe(calls[0][1]);
      expect(done).toBeGreaterThan(i ? calls[i - 1][0] : 0);
    });
    expect(calls[calls.length - 1][0]).toBe(calls[0][1]);
  });

  it('gives every frame of a held drawing its pose, and a re-solve after a flip ends where a full solve does', () => {
    const clip = listMocapClips().find((c) => c.file.includes('fairmotion'))!;
    const truth = loadMocapTruth(clip, 30, 60);
    const { camera } = benchmarkCameras(truth)[2];
    const problem = makeProblem(truth.skeleton, camera);
    const drawn = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 11);
    const frames = drawn.map((f, t) => (t >= 20 && t < 26 ? drawn[20] : f));
    const options = { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint) };
    const auto = solveAuto(problem, frames, options);
    for (let t = 21; t < 26; t++) expect(auto.frames[t].pose.positions).toEqual(auto.frames[20].pose.positions);
    expect(auto.diagnostics[25]).toEqual(auto.diagnostics[20]);
    const thigh = truth.skeleton.segments.findIndex((s) => s.b === truth.mapping.bipedJoint.leftKnee);
    const { full, partial } = flipAndResolve(problem, frames, options, thigh, 40, auto);
    expect(partial.frames.map((f) => f.pose.positions)).toEqual(full.frames.map((f) => f.pose.positions));
    // A flip on one frame of the hold fits that frame alone, from the drawing's pose: the drawing
    // and every other frame stay as they were (as a drawing of its own it changed choices far
    // away), and a re-solve reusing the last still ends where a full solve does.
    const one = flipAndResolve(problem, frames, options, thigh, 23, auto);
    expect(one.full.drawings).toEqual(auto.drawings);
    expect(one.full.frames[23].pose.flips[thigh]).toBe(one.state);
    expect(one.full.diagnostics[23].flips.find((f) => f.segment === thigh)?.automatic).toBe(false);
    one.full.frames.forEach((f, t) => t !== 23 && expect(f.pose.positions).toEqual(auto.frames[t].pose.positions));
    expect(one.partial.frames.map((f) => f.pose.positions)).toEqual(one.full.frames.map((f) => f.pose.positions));
  });

  it("re-solves a flip with the last solve's exemplar match where the roots stayed, ending where a full solve does", () => {
    const clip = listMocapClips().find((c) => c.file.includes('fairmotion'))!;
    const truth = loadMocapTruth(clip, 30, 60);
    const { camera } = benchmarkCameras(truth)[1];
    const problem = makeProblem(truth.skeleton, camera);
    const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 5);
    const options = { fps: 30, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), exemplars: { exemplars: heldOutExemplars(truth.clip), joints: truth.mapping.bipedJoint } };
    const auto = solveAuto(problem, frames, options);
    const thigh = truth.skeleton.segments.findIndex((s) => s.b === truth.mapping.bipedJoint.leftKnee);
    const { flipped, full, partial } = flipAndResolve(problem, frames, options, thigh, 40, auto);
    expect(partial.exemplarMatch).toBe(auto.exemplarMatch);
    expect(partial.frames.map((f) => f.pose.positions)).toEqual(full.frames.map((f) => f.pose.positions));
    // A match made with the roots elsewhere (here: one whose every vote is turned inside out) is
    // matched again, or it would lead the re-solve astray.
    const earlier = auto.exemplarMatch!;
    const elsewhere = { ...earlier, placed: earlier.placed.map((v) => -v), shares: new Map(), roots: earlier.roots.map((v) => v + 0.1) };
    const again = solveAuto(problem, flipped, { ...options, reuse: { result: { ...auto, exemplarMatch: elsewhere }, segments: [thigh] } });
    expect(again.exemplarMatch).not.toBe(elsewhere);
    expect(again.frames.map((f) => f.pose.positions)).toEqual(full.frames.map((f) => f.pose.positions));
  });

  it('closes cycles and keeps plane locks through the refine pass', () => {
    const looped = makeSkeleton({
      joints: [
        { name: 'shoulder', rest: [0, 1, 0], lock: { point: [0, 1, 0], normal: [0, 1, 0] } },
        { name: 'elbow', rest: arm.joints[1].rest },
        { name: 'wrist', rest: arm.joints[2].rest },
      ],
      segments: [
        ['shoulder', 'elbow'],
        ['elbow', 'wrist'],
        ['wrist', 'shoulder'],
      ],
    });
    const problem = makeProblem(looped, ortho);
    const frames = swing.map((pts) => ({ targets: pts.map((p) => projectPoint(problem.camera, p)!) as PixelPoint[] }));
    const auto = solveAuto(problem, frames);
    auto.frames.forEach((f) => {
      expect(f.strained).toEqual([]);
      expect(f.pose.positions[0][1]).toBeCloseTo(1, 9);
    });
  });

  it('makes the biped knees and elbows bend one way, and finds them by canonical names', () => {
    const names = ['leftHip', 'leftKnee', 'leftAnkle', 'rightHip'];
    const leg = makeSkeleton({
      joints: names.map((name, i) => ({ name, rest: [[0.1, 1, 0], [0.1, 0.55, 0.05], [0.1, 0.1, 0], [-0.1, 1, 0]][i] as WorldPoint })),
      segments: [
        ['leftHip', 'leftKnee'],
        ['leftKnee', 'leftAnkle'],
        ['leftHip', 'rightHip'],
      ],
    });
    const priors = bipedPriorsByName(leg);
    expect(priors).toEqual([{ kind: 'hinge', upper: 0, lower: 1, axis: [3, 0], aligned: true }]);
    // The thigh straight down; the figure's left (+X) is the knee's axis.
    const pts: WorldPoint[] = [[0.1, 1, 0], [0.1, 0.55, 0], [0.1, 0.1, 0], [-0.1, 1, 0]];
    const bent = (angle: number, off: number): [number, number, number] => [Math.sin(angle) * Math.sin(off), -Math.cos(angle), -Math.sin(angle) * Math.cos(off)];
    // Bent 60° backwards about the axis, or 25° off it: plausible.
    expect(priorCost(leg, priors[0], 1, pts, bent(Math.PI / 3, 0))).toBe(0);
    expect(priorCost(leg, priors[0], 1, pts, bent(Math.PI / 3, (25 * Math.PI) / 180))).toBe(0);
    // 60° off the axis (the shin swung out sideways): its sideways share sin 60° is past the 0.5 allowed.
    expect(priorCost(leg, priors[0], 1, pts, bent(Math.PI / 3, Math.PI / 3))).toBeCloseTo(4 * ((Math.sin(Math.PI / 3) - 0.5) / 0.5) ** 2, 12);
    // Bent forwards: the wrong way.
    expect(priorCost(leg, priors[0], 1, pts, bent(-Math.PI / 3, 0))).toBeGreaterThan(2);
  });

  /** A hips-and-feet figure facing +Z with +Y up (its left is +X): the joints' rest positions, and the skeleton. */
  const feetFigure = (joints: [string, WorldPoint][], feet: [string, string][]) => ({
    rest: joints.map(([, p]) => p),
    figure: makeSkeleton({ joints: joints.map(([name, p]) => ({ name, rest: p })), segments: [['hips', 'spine'], ['hips', 'leftHip'], ['hips', 'rightHip'], ...feet] }),
  });
  const hips: [string, WorldPoint][] = [['hips', [0, 1, 0]], ['spine', [0, 1.3, 0]], ['leftHip', [0.1, 0.95, 0]], ['rightHip', [-0.1, 0.95, 0]]];

  it('makes the feet point forward of the body\'s sideways plane, not behind it', () => {
    const { rest, figure } = feetFigure([...hips, ['leftAnkle', [0.1, 0.1, 0]], ['leftToe', [0.1, 0.05, 0.12]]], [['leftAnkle', 'leftToe']]);
    const [toe] = bipedPriorsByName(figure);
    expect(toe).toEqual({ kind: 'facing', segment: 3, lateral: [3, 2], up: [0, 1], minForward: 0 });
    expect(priorCost(figure, toe, 4, rest, [0, -0.3, 0.954])).toBe(0);
    expect(priorCost(figure, toe, 4, rest, [1, 0, 0])).toBe(0);
    // Straight back: broken completely, the full prior weight.
    expect(priorCost(figure, toe, 4, rest, [0, 0, -1])).toBeCloseTo(4, 12);
  });

  it('turns the feet out, not in: the left toe may point at most about 12° towards the right', () => {
    const { rest, figure } = feetFigure(
      [...hips, ['leftAnkle', [0.1, 0.1, 0]], ['leftToe', [0.13, 0.05, 0.12]], ['rightAnkle', [-0.1, 0.1, 0]], ['rightToe', [-0.13, 0.05, 0.12]]],
      [['leftAnkle', 'leftToe'], ['rightAnkle', 'rightToe']],
    );
    const out = bipedPriorsByName(figure).filter((p) => p.kind === 'outward');
    expect(out).toEqual([
      { kind: 'outward', segment: 3, lateral: [3, 2], minOut: -0.2 },
      { kind: 'outward', segment: 4, lateral: [2, 3], minOut: -0.2 },
    ]);
    const turned = (deg: number): [number, number, number] => [Math.sin((deg * Math.PI) / 180), 0, Math.cos((deg * Math.PI) / 180)];
    // The left foot turned 15° out (+X), straight ahead, or 10° in: plausible.
    for (const deg of [15, 0, -10]) expect(priorCost(figure, out[0], 4, rest, turned(deg))).toBe(0);
    // 30° in: cos below the -0.2 allowed by (0.5 - 0.2) / 0.8, squared, at the prior weight.
    expect(priorCost(figure, out[0], 4, rest, turned(-30))).toBeCloseTo(4 * (0.3 / 0.8) ** 2, 12);
    // The right foot mirrors it: turned towards -X is out.
    expect(priorCost(figure, out[1], 6, rest, turned(-30))).toBe(0);
    expect(priorCost(figure, out[1], 6, rest, turned(30))).toBeCloseTo(4 * (0.3 / 0.8) ** 2, 12);
  });
  it('keeps the upper arms out of the chest: pointing at the other shoulder costs, reaching across it up to 30° does not', () => {
    const { rest, figure } = feetFigure(
      [...hips, ['chest', [0, 1.4, 0]], ['leftShoulder', [0.2, 1.45, 0]], ['leftElbow', [0.22, 1.15, 0]], ['rightShoulder', [-0.2, 1.45, 0]]],
      [['hips', 'chest'], ['chest', 'leftShoulder'], ['chest', 'rightShoulder'], ['leftShoulder', 'leftElbow']],
    );
    const arm = bipedPriorsByName(figure).filter((p) => p.kind === 'outward');
    expect(arm).toEqual([{ kind: 'outward', segment: 6, lateral: [7, 5], minOut: -0.5 }]);
    const inward = (deg: number): [number, number, number] => [-Math.sin((deg * Math.PI) / 180), 0, Math.cos((deg * Math.PI) / 180)];
    // Hanging down, reaching straight forward, or forward and 30° across the chest: plausible.
    expect(priorCost(figure, arm[0], 5, rest, [0, -1, 0])).toBe(0);
    for (const deg of [0, 30]) expect(priorCost(figure, arm[0], 5, rest, inward(deg))).toBe(0);
    // Straight at the other shoulder, through the chest: cos -1, below the -0.5 allowed by 0.5 / 0.5.
    expect(priorCost(figure, arm[0], 5, rest, [-1, 0, 0])).toBeCloseTo(4, 12);
  });
});
