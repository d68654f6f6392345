import { describe, expect, it } from 'vitest';
import { makeSkeleton } from '../../skeleton/skeleton.ts';
import type { FrameSolution } from '../../solve/problem.ts';
import { parsePose3d, pose3dFrames } from './parsePose3d.ts';
import { pose3dChunks } from './pose3dChunks.ts';

const skeleton = makeSkeleton({
  joints: [
    { name: 'hips', rest: [0, 1, 0] },
    { name: 'left knee', rest: [0, 0.5, 0] },
    { name: 'say "hi"', rest: [0, 0, 0] },
  ],
  segments: [
    ['hips', 'left knee'],
    ['left knee', 'say "hi"'],
  ],
});
const solution = (x: number): FrameSolution => ({
  pose: { positions: [[x, 1, 0], [0.1 + 0.2, 0.5, 0], [1e-300, 0, 123456789.125]], flips: ['toward', 'away'] },
  residualPx: 0.5,
  strained: [{ segment: 1, length: 0.75 }],
  depthKeptAt: [],
});
const text = (solutions: FrameSolution[], chunkChars?: number) => [...pose3dChunks(skeleton, solutions, chunkChars)].join('');

describe('pose3dChunks', () => {
  it('writes joints by name in skeleton order, a flip for every segment, residual and strain', () => {
    const doc = JSON.parse(text([solution(0)]));
    expect(doc.format).toBe('flipbook3d.pose3d/1');
    expect(doc.frames).toHaveLength(1);
    const [f] = doc.frames;
    expect(Object.keys(f)).toEqual(['joints', 'flips', 'residualPx', 'strained']);
    expect(Object.keys(f.joints)).toEqual(['hips', 'left knee', 'say "hi"']);
    expect(f.flips).toEqual({ 'hips>left knee': 'toward', 'left knee>say "hi"': 'away' });
    expect(f.residualPx).toBe(0.5);
    expect(f.strained).toEqual([{ segment: 'left knee>say "hi"', length: 0.75 }]);
  });

  it('keeps every number to full precision', () => {
    const [f] = JSON.parse(text([solution(0)])).frames;
    expect(f.joints['left knee'][0]).toBe(0.1 + 0.2);
    expect(f.joints['say "hi"']).toEqual([1e-300, 0, 123456789.125]);
  });

  it('writes one frame per line, in order', () => {
    const out = text([solution(1), solution(2), solution(3)]);
    const lines = out.trimEnd().split('\n');
    expect(lines).toHaveLength(5);
    expect(lines[0]).toBe('{"format":"flipbook3d.pose3d/1","frames":[');
    expect(lines[4]).toBe(']}');
    expect(JSON.parse(out).frames.map((f: { joints: { hips: number[] } }) => f.joints.hips[0])).toEqual([1, 2, 3]);
  });

  it('writes the same text whatever the chunk size', () => {
    const solutions = Array.from({ length: 20 }, (_, i) => solution(i));
    const whole = text(solutions, Infinity);
    expect([...pose3dChunks(skeleton, solutions, Infinity)]).toHaveLength(1);
    expect([...pose3dChunks(skeleton, solutions, 1)].length).toBe(21);
    expect(text(solutions, 1)).toBe(whole);
    expect(text(solutions, 500)).toBe(whole);
  });

  it('writes an empty frame list for no frames', () => {
    expect(text([])).toBe('{"format":"flipbook3d.pose3d/1","frames":[]}\n');
  });

  it('throws a sentence naming the frame and joint rather than writing null for a non-finite position', () => {
    const bad = solution(0);
    bad.pose.positions[1] = [0, NaN, 0];
    expect(() => text([solution(0), bad])).toThrow('pose3d: frame 1 has a non-finite position for joint "left knee" (NaN)');
  });

  it('is read back by parsePose3d and matched to its skeleton', () => {
    const read = parsePose3d(text([solution(4), solution(5)]));
    if (!read.ok) throw new Error(read.error);
    const frames = pose3dFrames(read.value, skeleton);
    if (!frames.ok) throw new Error(frames.error);
    expect(frames.value.map((f) => f.pose)).toEqual([solution(4).pose, solution(5).pose]);
    expect(frames.value[1].strained).toEqual([{ segment: 'left knee>say "hi"', length: 0.75 }]);
  });
});
