/**
 * `npm run bench` (speed): one frame's conversion in greedy and refine for a 25-point stick figure
 * from a mocap clip, a capture rig with fingers and twist bones (86 points) and a 200-point
 * synthetic skeleton, `auto` on 1,000 frames of the clip (with
 * the biped priors and exemplars and the capture's rigid groups) and its re-solve after a flip, and whole-run
 * times of lift on them. Prints
 * median and 95th percentile per frame.
 */
import { projectPoint } from '../src/camera/camera.ts';
import { liftToPose3d } from '../src/formats/lift/liftToPose3d.ts';
import type { PixelPoint, WorldPoint } from '../src/math/vec3.ts';
import { makeSkeleton, segmentBetween, type Skeleton } from '../src/skeleton/skeleton.ts';
import { greedyFrame } from '../src/solve/greedyFrame.ts';
import { makeProblem, type FrameInput, type PreviousFrame } from '../src/solve/problem.ts';
import { refineFrame } from '../src/solve/refineFrame.ts';
import { solveFrames } from '../src/solve/solveSequence.ts';
import { bipedExemplars } from '../src/sequence/bipedExemplars.ts';
import { bipedPriors } from '../src/sequence/posePriors.ts';
import { solveAuto } from '../src/sequence/solveAuto.ts';
import { listMocapClips } from '../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth, seededNormal } from '../test-support/mocapDrawings.ts';
import { mocapLiftText } from '../test-support/mocapLift.ts';

const quantile = (xs: number[], q: number) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))];
};
const fmt = (us: number) => (us < 1000 ? `${us.toFixed(1)} µs` : `${(us / 1000).toFixed(2)} ms`);

/**
 * Times each frame's greedy and refine, from the previous frame's solution, over `rounds` passes.
 * The two are timed in separate loops so that neither runs with the other's caches and JIT state.
 */
function perFrame(truth: { skeleton: Skeleton }, frames: FrameInput[], camera: Parameters<typeof makeProblem>[1], rounds: number) {
  const problem = makeProblem(truth.skeleton, camera);
  const previous: PreviousFrame[] = [];
  solveFrames(problem, frames, 'greedy', (s, i) => previous.push({ pose: s.pose, targets: frames[i].targets }));
  const greedy: number[] = [];
  const refine: number[] = [];
  const starts = frames.map((f, i) => (i > 0 ? greedyFrame(problem, previous[i - 1], f) : null));
  for (let r = 0; r < rounds; r++) {
    for (let f = 1; f < frames.length; f++) {
      const t0 = performance.now();
      greedyFrame(problem, previous[f - 1], frames[f]);
      greedy.push((performance.now() - t0) * 1000);
    }
  }
  for (let r = 0; r < rounds; r++) {
    for (let f = 1; f < frames.length; f++) {
      const t0 = performance.now();
      refineFrame(problem, frames[f], starts[f]!);
      refine.push((performance.now() - t0) * 1000);
    }
  }
  return { greedy, refine };
}

function report(label: string, times: { greedy: number[]; refine: number[] }) {
  console.log(`  ${label}`);
  for (const mode of ['greedy', 'refine'] as const) {
    console.log(`    ${mode.padEnd(7)} median ${fmt(quantile(times[mode], 0.5)).padStart(9)}   p95 ${fmt(quantile(times[mode], 0.95)).padStart(9)}`);
  }
}

/** A random 200-point tree (a "centipede": a spine with legs), drawn with noise from a random pose. */
function synthetic(points: number): { truth: { skeleton: Skeleton }; frames: FrameInput[]; camera: Parameters<typeof makeProblem>[1] } {
  const randn = seededNormal(42);
  const joints = [{ name: 'p0', rest: [0, 1, 0] as WorldPoint }];
  const segments: [string, string][] = [];
  for (let i = 1; i < points; i++) {
    const parent = i % 4 === 1 ? Math.max(0, i - 4) : i - 1;
    const p = joints[parent].rest;
    joints.push({ name: `p${i}`, rest: [p[0] + 0.05 + 0.02 * randn(), p[1] + 0.03 * randn(), p[2] + 0.03 * randn()] });
    segments.push([`p${parent}`, `p${i}`]);
  }
  const skeleton = makeSkeleton({ joints, segments });
  const camera = { projection: 'perspective' as const, position: [3, 1.5, 8] as WorldPoint, target: [3, 1, 0] as WorldPoint, up: [0, 1, 0] as WorldPoint, fovY: 40, width: 1920, height: 1080 };
  const problem = makeProblem(skeleton, camera);
  const frames: FrameInput[] = Array.from({ length: 60 }, (_, f) => ({
    targets: skeleton.joints.map((j) => {
      const q = projectPoint(problem.camera, [j.rest[0], j.rest[1] + 0.02 * Math.sin(f / 5 + j.rest[0]), j.rest[2]])!;
      return [q[0] + randn(), q[1] + randn()] as PixelPoint;
    }),
    pins: [skeleton.joints[0].rest],
  }));
  return { truth: { skeleton }, frames, camera };
}

const clip = listMocapClips().find((c) => c.file.includes('cmu_01_01_playground_forward_jumps.bvh'))!;
const figure = loadMocapTruth(clip, 30, 1000, { endSites: true });
const longClip = loadMocapTruth(clip, 120, 1000, { endSites: true });
const { camera } = benchmarkCameras(figure)[1];
const noisy = drawMocap(figure, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 3);
console.log(`bench (speed) — ${figure.skeleton.joints.length}-point figure from ${clip.file}, ${figure.frames.length} frames at 30 fps`);
report(`one frame, ${figure.skeleton.joints.length}-point figure, drawing with 5% / 2 px noise`, perFrame(figure, noisy.slice(0, 200), camera, 10));
// A rig as imported from a capture, to pose in the app: every finger and twist bone of an iClone walk.
const rigClip = listMocapClips().find((c) => c.file.includes('cmu_02_01_walk_cc.bvh'))!;
const rig = loadMocapTruth(rigClip, 30, 60);
const rigCamera = benchmarkCameras(rig)[1].camera;
report(`one frame, ${rig.skeleton.joints.length}-point capture rig (${rigClip.file}), drawing with 1% / 1 px noise`, perFrame(rig, drawMocap(rig, rigCamera, { kind: 'white', lengthSigma: 0.01, jitterPx: 1 }, 3), rigCamera, 5));
const big = synthetic(200);
report('one frame, 200-point synthetic skeleton, 1 px noise', perFrame(big.truth, big.frames, big.camera, 3));

// The 1,000-frame runs: the same clip at its capture rate (120 fps), drawn with the same noise.
const long = drawMocap(longClip, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 4);
const problem = makeProblem(longClip.skeleton, camera);
const stages = [
  { label: ' (default: with refine-sequence)', options: {} },
  { label: ' --no-refine-sequence', options: { refineSequence: false } },
  { label: ' + drawing-scale', options: { drawingScale: true } },
];
// With the biped's priors and exemplars and the capture's rigid groups, as the app and `lift`
// solve a project made from a capture (they also bring the mirror checks of thighs and upper arms).
const priors = bipedPriors(longClip.skeleton, longClip.mapping.bipedJoint);
const exemplars = { exemplars: bipedExemplars(), joints: longClip.mapping.bipedJoint };
const rigidGroups = longClip.mapping.rigidGroups;
for (const { label, options } of stages) {
  // The first call is timed on its own (the JIT compiles as it goes); the median and fastest are
  // of the 7 calls after it, as an animator's repeated solves in one session run.
  const timed = () => {
    const t0 = performance.now();
    solveAuto(problem, long, { fps: 120, priors, exemplars, rigidGroups, ...options });
    return performance.now() - t0;
  };
  const first = timed();
  const autoRuns = Array.from({ length: 7 }, timed);
  console.log(`  auto${label} (sequence solve) of ${long.length} frames: median ${quantile(autoRuns, 0.5).toFixed(0)} ms, fastest ${Math.min(...autoRuns).toFixed(0)} ms, first ${first.toFixed(0)} ms`);
}
// What an animator's flip costs after a solve: the flipped limb (and what hangs off it) solved
// again reusing the last result (`reuse`, as the app does), against a whole solve of the same.
const solved = solveAuto(problem, long, { fps: 120, priors, exemplars, rigidGroups });
const J = longClip.mapping.bipedJoint;
for (const [a, b] of [['leftElbow', 'leftWrist'], ['leftHip', 'leftKnee']] as const) {
  const segment = segmentBetween(longClip.skeleton, J[a]!, J[b]!);
  const state = solved.frames[500].pose.flips[segment] === 'toward' ? 'away' : 'toward';
  const flipped = long.map((f, t) => (t === 500 ? { ...f, flips: Object.assign([], { [segment]: state }) } : f));
  const time = (reuse: boolean) => () => {
    const t0 = performance.now();
    solveAuto(problem, flipped, { fps: 120, priors, exemplars, rigidGroups, reuse: reuse ? { result: solved, segments: [segment] } : null });
    return performance.now() - t0;
  };
  const again = Array.from({ length: 7 }, time(true));
  const whole = Array.from({ length: 7 }, time(false));
  console.log(`  auto after flipping ${a}–${b} in one frame of ${long.length}: re-solve reusing the last ${quantile(again, 0.5).toFixed(0)} ms median, whole solve ${quantile(whole, 0.5).toFixed(0)} ms`);
}
const text = mocapLiftText(longClip, long, camera);
for (const mode of ['greedy', 'refine', 'auto'] as const) {
  const t0 = performance.now();
  const out = liftToPose3d(text, { mode });
  if (!out.ok) throw new Error(out.error);
  let chars = 0;
  for (const chunk of out.value.chunks) chars += chunk.length;
  console.log(`  lift --mode ${mode.padEnd(6)} ${long.length} frames, whole run (parse, solve, write ${(chars / 1e6).toFixed(1)} MB): ${(performance.now() - t0).toFixed(0)} ms`);
}
