/**
 * `bench:accuracy`: the thesis' algorithm against `auto` on every shared clip, four cameras, three
 * noise models from the sequence issue plus our own hand-drawing model. Prints medians.
 * Usage: tsx bench/accuracy.ts [--quick] [--every N] [--frames N] [--fps N] [--noise a,b] [--no-greedy] [--variants a,b] [--presses] [--range-presses] [--biped] [--free-root] [--no-exemplars]
 * --quick: every third clip, 150 frames. --every N: every Nth clip. --frames N: at most N frames per
 * clip (default 400). --fps N: the drawings' frame rate (default 30, the issue's; a flipbook drawn
 * on twos at 24 fps has 12 drawings a second). --noise: only the noise models whose name contains one of the words.
 * --no-greedy: skip the two greedy rows. --variants: auto rows to run, from `default` (auto as it
 * is), `refine-sequence`, `drawing-scale`, `both` (both stages on), `none` (both stages off).
 * --presses: after each auto row, the same with a perfect user pressing flips one frame at a time,
 * solving again after each, until every choice that matters is right (test-support/perfectUser.ts):
 * the presses that takes and the error after them. Slow on rough drawings (minutes per noise model).
 * --range-presses: the same with each press flipping the limb over its whole wrong run (the pose
 * panel's "Flip over frames"), not one frame.
 * --biped: the clips as the 19-point biped (the skeleton a template user poses) instead of their
 * full rigs, whose fingers, twist bones and rigid hands give the solver far more to read.
 * --free-root: nothing pinned (the runs pin the root to its true position), so the root's
 * depth is the solver's to find from the drawing, as for a pose estimator's keypoints.
 * --no-exemplars: auto without whole-pose exemplars (by default it has those of every other
 * performer's clips: test-support/mocapExemplars.ts).
 */
import { listMocapClips } from '../test-support/mocapClips.ts';
import { benchmarkCameras, loadMocapTruth, type NoiseModel } from '../test-support/mocapDrawings.ts';
import { DEFAULT_PLAN, runAccuracy, type AutoVariant, type RunPlan, type RunRow, type RunScores } from './accuracyHarness.ts';

const argv = process.argv.slice(2);
const flag = (name: string) => {
  const i = argv.indexOf(name);
  return i >= 0 ? argv[i + 1] : undefined;
};
const quick = argv.includes('--quick');
const every = Number(flag('--every') ?? (quick ? 3 : 1));
const maxFrames = Number(flag('--frames') ?? (quick ? 150 : 400));
const fps = Number(flag('--fps') ?? 30);
const noiseWords = flag('--noise')?.split(',');
const biped = argv.includes('--biped');
const VARIANTS: Record<string, AutoVariant> = {
  default: DEFAULT_PLAN.variants[0],
  none: { label: 'auto, no stages', options: { refineSequence: false, drawingScale: false } },
  'refine-sequence': { label: 'auto + refine-sequence', options: { refineSequence: true, drawingScale: false } },
  'drawing-scale': { label: 'auto + drawing-scale', options: { refineSequence: false, drawingScale: true } },
  both: { label: 'auto + both stages', options: { refineSequence: true, drawingScale: true } },
};
const plan: RunPlan = {
  greedy: !argv.includes('--no-greedy'),
  presses: argv.includes('--presses'),
  rangePresses: argv.includes('--range-presses'),
  freeRoot: argv.includes('--free-root'),
  exemplars: !argv.includes('--no-exemplars'),
  variants: (flag('--variants')?.split(',') ?? ['default']).map((v) => {
    const variant = VARIANTS[v];
    if (!variant) throw new Error(`--variants: unknown variant "${v}" (known: ${Object.keys(VARIANTS).join(', ')})`);
    return variant;
  }),
};
const allNoises: { name: string; noise: NoiseModel }[] = [
  { name: 'exact projection', noise: { kind: 'exact' } },
  { name: 'limbs 5% (σ), 2 px jitter', noise: { kind: 'white', lengthSigma: 0.05, jitterPx: 2 } },
  { name: 'limbs 10% (σ), 4 px jitter', noise: { kind: 'white', lengthSigma: 0.1, jitterPx: 4 } },
  { name: 'hand model (see README)', noise: { kind: 'hand', biasSigma: 0.04, driftSigma: 0.04, scaleSigma: 0.03, jitterPx: 1.5 } },
  { name: 'exact, drawing scale walking 0.4%/frame', noise: { kind: 'exact', scaleWalk: 0.004 } },
  { name: 'limbs 5% (σ), 2 px, drawing scale walking 0.4%/frame', noise: { kind: 'white', lengthSigma: 0.05, jitterPx: 2, scaleWalk: 0.004 } },
];
const noises = allNoises.filter((n) => !noiseWords || noiseWords.some((w) => n.name.includes(w)));

const median = (xs: number[]) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

const clips = listMocapClips().filter((_, i) => i % every === 0);
const truths = clips.map((c) => loadMocapTruth(c, fps, maxFrames, { biped }));
console.log(`bench:accuracy — ${truths.length} clips (every ${every}) × 4 cameras, ${fps} fps, ≤ ${maxFrames} frames${biped ? ', as the 19-point biped' : ''}; medians over runs; MPJPE on a 1.7 m figure`);
for (const { name, noise } of noises) {
  const runs: RunRow[][] = [];
  let seed = 1;
  for (const truth of truths) for (const { camera } of benchmarkCameras(truth)) runs.push(runAccuracy(truth, camera, noise, seed++, plan));
  const row = (label: string, pick: (r: RunRow[]) => RunScores) => {
    const m = (f: (s: RunScores) => number) => median(runs.map((r) => f(pick(r))));
    console.log(
      `  ${label.padEnd(24)} MPJPE ${(m((s) => s.mpjpe) * 1000).toFixed(1).padStart(6)} mm  flips right ${(m((s) => s.flipAccuracy) * 100).toFixed(1).padStart(5)}%` +
        `  presses/100 ${m((s) => s.pressesPer100).toFixed(1).padStart(5)}  length err ${m((s) => s.lengthError).toExponential(1)}  ${m((s) => s.usPerFrame).toFixed(0).padStart(5)} µs/frame`,
    );
  };
  console.log(`${name} (${runs.length} runs)`);
  runs[0]?.forEach(({ label }, i) => row(label, (r) => r[i].scores));
  // Paired against the first auto row: the same drawings, so run-by-run differences are fair.
  const first = plan.greedy ? 2 : 0;
  for (let i = first + 1; i < (runs[0]?.length ?? 0); i++) {
    const d = runs.map((r) => (r[i].scores.mpjpe - r[first].scores.mpjpe) * 1000);
    console.log(
      `    ${runs[0][i].label} vs ${runs[0][first].label}: median change ${median(d).toFixed(2)} mm, better (> 1 mm) in ${d.filter((x) => x < -1).length}, worse in ${d.filter((x) => x > 1).length} of ${d.length} runs`,
    );
  }
}
