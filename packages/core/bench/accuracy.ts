/**
 * `bench:accuracy`: the thesis' algorithm against `auto` on every shared clip, four cameras, three
 * noise models from the sequence issue plus our own hand-drawing model. Prints medians.
 * Usage: tsx bench/accuracy.ts [--quick] (quick: every third clip, 150 frames).
 */
import { listMocapClips } from '../test-support/mocapClips.ts';
import { benchmarkCameras, loadMocapTruth, type NoiseModel } from '../test-support/mocapDrawings.ts';
import { runAccuracy, type RunResult, type RunScores } from './accuracyHarness.ts';

const quick = process.argv.includes('--quick');
const noises: { name: string; noise: NoiseModel }[] = [
  { name: 'exact projection', noise: { kind: 'exact' } },
  { name: 'limbs 5% (σ), 2 px jitter', noise: { kind: 'white', lengthSigma: 0.05, jitterPx: 2 } },
  { name: 'limbs 10% (σ), 4 px jitter', noise: { kind: 'white', lengthSigma: 0.1, jitterPx: 4 } },
  { name: 'hand model (see README)', noise: { kind: 'hand', biasSigma: 0.04, driftSigma: 0.04, scaleSigma: 0.03, jitterPx: 1.5 } },
];

const median = (xs: number[]) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

const clips = listMocapClips().filter((_, i) => !quick || i % 3 === 0);
const truths = clips.map((c) => loadMocapTruth(c, 30, quick ? 150 : 400));
console.log(`bench:accuracy — ${truths.length} clips × 4 cameras, 30 fps${quick ? ' (quick)' : ''}; medians over runs; MPJPE on a 1.7 m figure`);
for (const { name, noise } of noises) {
  const runs: RunResult[] = [];
  let seed = 1;
  for (const truth of truths) for (const { camera } of benchmarkCameras(truth)) runs.push(runAccuracy(truth, camera, noise, seed++));
  const row = (label: string, pick: (r: RunResult) => RunScores) => {
    const m = (f: (s: RunScores) => number) => median(runs.map((r) => f(pick(r))));
    console.log(
      `  ${label.padEnd(24)} MPJPE ${(m((s) => s.mpjpe) * 1000).toFixed(1).padStart(6)} mm  flips right ${(m((s) => s.flipAccuracy) * 100).toFixed(1).padStart(5)}%` +
        `  presses/100 ${m((s) => s.pressesPer100).toFixed(1).padStart(5)}  length err ${m((s) => s.lengthError).toExponential(1)}  ${m((s) => s.usPerFrame).toFixed(0).padStart(5)} µs/frame`,
    );
  };
  console.log(`${name} (${runs.length} runs)`);
  row('greedy, flips inherited', (r) => r.greedyInherited);
  row('greedy, perfect presses', (r) => r.greedyPressed);
  row('auto, no presses', (r) => r.auto);
}
