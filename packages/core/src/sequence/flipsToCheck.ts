import type { SegmentId, Skeleton } from '../skeleton/skeleton.ts';
import type { AutoFrameDiagnostics } from './solveAuto.ts';

/**
 * Share of the figure's size beyond which the two solutions of a toward/away choice lie far
 * enough apart for a wrong one to matter: 2%, the accuracy bench's 3.4 cm on a 1.7 m figure.
 */
export const MATTERS_SHARE = 0.02;

/** An automatic choice worth a look: its segment, how sure the solve was, and its risk. */
export interface FlipToCheck {
  segment: SegmentId;
  confidence: number;
  /** (1 − confidence) × the gap between the two solutions: how far off the limb's end is to be expected, scene units. */
  risk: number;
}

/** The largest side of the box around the skeleton's rest pose: its size, for {@link MATTERS_SHARE}. */
export function restExtent(skeleton: Skeleton): number {
  let extent = 0;
  for (let i = 0; i < 3; i++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (const j of skeleton.joints) {
      lo = Math.min(lo, j.rest[i]);
      hi = Math.max(hi, j.rest[i]);
    }
    if (hi > lo) extent = Math.max(extent, hi - lo);
  }
  return extent;
}

/**
 * Per frame, the automatic toward/away choices an animator should look at, riskiest first: those
 * the sequence solve was less than `below` sure of and whose two solutions lie more than
 * {@link MATTERS_SHARE} of the figure's size apart. On a rough drawing the solve is unsure of
 * many limbs near the picture plane, where either side puts the limb in nearly the same place;
 * pointing at those would hide the one worth checking.
 */
export function flipsToCheck(skeleton: Skeleton, diagnostics: readonly AutoFrameDiagnostics[], below = 0.5): FlipToCheck[][] {
  const matters = MATTERS_SHARE * restExtent(skeleton);
  return diagnostics.map((d) =>
    d.flips
      .filter((f) => f.automatic && f.confidence < below && f.rootGap > matters)
      .map((f) => ({ segment: f.segment, confidence: f.confidence, risk: (1 - f.confidence) * f.rootGap }))
      .sort((a, b) => b.risk - a.risk),
  );
}
