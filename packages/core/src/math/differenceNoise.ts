import { selectKth } from './selectKth.ts';

/** Fewest third differences {@link differenceNoise} reads a noise level from. */
export const MIN_DIFFERENCES = 5;

/**
 * White-noise level of a sampled series, robustly, from its third differences: smooth motion
 * nearly vanishes in them at animation frame rates while white noise of standard deviation σ
 * grows to σ·sqrt(20). The median absolute third difference (×1.4826, the normal consistency
 * factor) ignores the few frames where the motion itself jerks. Only runs of four present samples
 * count; `null` when fewer than {@link MIN_DIFFERENCES} such runs exist (too short to tell).
 */
export function differenceNoise(series: ArrayLike<number>, present: ArrayLike<number>): number | null {
  const diffs = new Float64Array(Math.max(series.length - 3, 0));
  const count = thirdDifferences(series, present, diffs);
  if (count < MIN_DIFFERENCES) return null;
  // Selected, not sorted: the sort was most of the cost on long series.
  return (1.4826 * selectKth(diffs.subarray(0, count), count >> 1)) / Math.sqrt(20);
}

/**
 * The absolute third differences over runs of four present samples into `out`; returns how many.
 * A function of its own: code compiled while this long loop first ran bailed out at the lines
 * after it, not reached yet, again and again.
 */
function thirdDifferences(series: ArrayLike<number>, present: ArrayLike<number>, out: Float64Array): number {
  let count = 0;
  for (let t = 3; t < series.length; t++) {
    if (present[t] && present[t - 1] && present[t - 2] && present[t - 3]) {
      out[count++] = Math.abs(series[t] - 3 * series[t - 1] + 3 * series[t - 2] - series[t - 3]);
    }
  }
  return count;
}
