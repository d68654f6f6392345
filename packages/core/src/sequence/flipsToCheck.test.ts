import { describe, expect, it } from 'vitest';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { flipsToCheck, restExtent } from './flipsToCheck.ts';
import type { AutoFrameDiagnostics } from './solveAuto.ts';

// A 2 m tall figure: a choice matters once its two solutions lie over 4 cm apart.
const skeleton = makeSkeleton({
  joints: [
    { name: 'hips', rest: [0, 1, 0] },
    { name: 'head', rest: [0, 2, 0] },
    { name: 'foot', rest: [0.2, 0, 0] },
  ],
  segments: [['hips', 'head'], ['hips', 'foot']],
});
const flip = (segment: number, confidence: number, rootGap: number, automatic = true) => ({ segment, confidence, rootGap, automatic });

describe('the flips worth an animator\'s look', () => {
  it('measures the figure by its rest pose', () => {
    expect(restExtent(skeleton)).toBe(2);
  });

  it('keeps the unsure automatic choices that matter, riskiest first', () => {
    const diagnostics: AutoFrameDiagnostics[] = [
      { flips: [flip(0, 0.2, 0.05), flip(1, 0.1, 0.3)], drawnTooLong: [] },
      // Sure, too close to matter, or the animator's own: none to check.
      { flips: [flip(0, 0.9, 0.5), flip(1, 0.0, 0.03), flip(0, 0.1, 0.5, false)], drawnTooLong: [] },
    ];
    expect(flipsToCheck(skeleton, diagnostics)).toEqual([
      [
        { segment: 1, confidence: 0.1, risk: 0.9 * 0.3 },
        { segment: 0, confidence: 0.2, risk: 0.8 * 0.05 },
      ],
      [],
    ]);
  });
});
