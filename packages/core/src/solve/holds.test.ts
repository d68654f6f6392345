import { describe, expect, it } from 'vitest';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth } from '../../test-support/mocapDrawings.ts';
import { drawingRate, findHolds, repeatsFrame, sameDrawing, sharedDrawing } from './holds.ts';
import { makeProblem, type FrameInput } from './problem.ts';
import { solveFrames } from './solveSequence.ts';

const frame = (x: number, extra: Partial<FrameInput> = {}): FrameInput => ({ targets: [[x, 10], undefined, [5, 5]], ...extra });

describe('held drawings', () => {
  it('finds the runs of frames that repeat the one before', () => {
    const frames = [frame(1), frame(1), frame(1 + 1e-7), frame(2), frame(1), frame(1)];
    expect(findHolds(frames)).toEqual({ keys: [0, 3, 4], keyOf: Int32Array.from([0, 0, 0, 1, 2, 2]) });
    expect(findHolds([])).toEqual({ keys: [], keyOf: new Int32Array(0) });
  });

  it('counts a frame as held only with the same points drawn, pins, flips and weights', () => {
    expect(repeatsFrame(frame(1), frame(1 + 1e-3))).toBe(false);
    expect(repeatsFrame(frame(1), { targets: [[1, 10], [0, 0], [5, 5]] })).toBe(false);
    expect(repeatsFrame(frame(1), { targets: [[1, 10]] })).toBe(false);
    expect(repeatsFrame(frame(1), frame(1, { pins: [[0, 1, 0]] }))).toBe(false);
    expect(repeatsFrame(frame(1, { pins: [[0, 1, 0]] }), frame(1, { pins: [[0, 1, 0.5]] }))).toBe(false);
    expect(repeatsFrame(frame(1, { flips: ['toward'] }), frame(1, { flips: ['away'] }))).toBe(false);
    expect(repeatsFrame(frame(1, { weights: [1, 1, 1] }), frame(1, { weights: [4, 1, 1] }))).toBe(false);
    // Lists given with nothing in them say what absent lists say.
    expect(repeatsFrame(frame(1, { pins: [], flips: [undefined, undefined] }), frame(1, { pins: [undefined] }))).toBe(true);
    expect(repeatsFrame(frame(1, { flips: ['toward'], pins: [undefined, [0, 1, 0]] }), frame(1, { flips: ['toward'], pins: [undefined, [0, 1, 0]] }))).toBe(true);
  });

  it('keeps a held drawing\'s pose in refine mode: a real clip\'s noisy drawing held for ten frames comes out as one pose', () => {
    const truth = loadMocapTruth(listMocapClips().find((c) => c.file.includes('fairmotion'))!, 30, 12);
    const { camera } = benchmarkCameras(truth)[1];
    const drawn = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 3);
    const frames = [drawn[0], ...Array.from({ length: 10 }, () => drawn[1])];
    for (const mode of ['greedy', 'refine'] as const) {
      const poses: number[][][] = [];
      solveFrames(makeProblem(truth.skeleton, camera), frames, mode, (s) => poses.push(s.pose.positions));
      for (let t = 2; t < frames.length; t++) expect(poses[t]).toEqual(poses[1]);
    }
  });

  it('times drawings at the rate they come: twos at 24 fps are 12 a second, ones keep the rate to the last digit', () => {
    expect(drawingRate(24, [0, 2, 4, 6], 8)).toBe(12);
    expect(drawingRate(24, [0, 1, 3, 4], 6)).toBe(16);
    expect(drawingRate(29.97, Array.from({ length: 399 }, (_, t) => t), 399)).toBe(29.97);
    expect(drawingRate(24, [5], 7)).toBe(12);
    expect(drawingRate(24, [], 0)).toBe(24);
  });

  it('counts the last run like the others: a hold at the end of a clip re-times it as the same hold at its start does', () => {
    const ones = Array.from({ length: 24 }, (_, t) => t);
    // 24 frames of one drawing, then 24 drawings on ones; and the other way round (QA17 item 5).
    expect(drawingRate(24, [0, ...ones.map((t) => t + 24)], 48)).toBe(12.5);
    expect(drawingRate(24, [...ones, 24], 48)).toBe(12.5);
  });

  it('reads a drawing whatever its pins and flips, and gives it the constraints all its frames share', () => {
    const frames = [frame(1, { pins: [[0, 1, 0], [1, 1, 0]], flips: ['toward', 'away'] }), frame(1, { pins: [[0, 1, 0], [1, 1, 0]], flips: ['toward'] }), frame(1, { pins: [undefined, [1, 2, 0]], flips: ['toward', 'toward'] }), frame(2)];
    expect(sameDrawing(frames[0], frames[2])).toBe(true);
    expect(repeatsFrame(frames[0], frames[2])).toBe(false);
    expect(findHolds(frames, sameDrawing).keys).toEqual([0, 3]);
    expect(findHolds(frames).keys).toEqual([0, 1, 2, 3]);
    const shared = sharedDrawing(frames, 0, 3);
    expect(shared.targets).toEqual(frames[0].targets);
    // Joint 1 is pinned in every frame, if not always at one place: the first frame's pin stays.
    expect(shared.pins).toEqual([undefined, [1, 1, 0]]);
    expect(shared.flips).toEqual(['toward', undefined]);
    expect(sharedDrawing(frames, 0, 2).pins).toEqual([[0, 1, 0], [1, 1, 0]]);
  });
});
