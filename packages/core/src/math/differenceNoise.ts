import { selectKth } from './selectKth.ts';

/**
 * White-noise level of a sampled series, robustly, from its third differences: smooth motion
 * nearly vanishes in them at animation frame rates while white noise of standard deviation σ
 * grows to σ·sqrt(20). The median absolute third difference (×1.4826, the normal consistency
 * factor) ignores the few frames where the motion itself jerks. Only runs of four present samples
 * count; `null` when fewer than five such runs exist (too short to tell).
 */
export function differenceNoise(series: ArrayLike<number>, present: ArrayLike<number>): number | null {
  const diffs = new Float64Array(Math.max(series.length - 3, 0));
  let count = 0;
  for (let t = 3; t < series.length; t++) {
    if (present[t] && present[t - 1] && present[t - 2] && present[t - 3]) {
      diffs[count++] = Math.abs(series[t] - 3 * series[t - 1] + 3 * series[t - 2] - series[t - 3]);
    }
  }
  if (count < 5) return null;
  // Selected, not sorted: the sort was most of the cost on long series.
  return (1.4826 * selectKth(diffs.subarray(0, count), count >> 1)) / Math.sqrt(20);
}
