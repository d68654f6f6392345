import { selectKth } from '../math/selectKth.ts';

/**
 * The share of its frames a limb must be drawn long in to be a proportion error, drawn long
 * throughout and divided out of every frame: in fewer, those are sloppy frames, each too long on
 * its own. By its largest reading, the demo's wrist dragged 110 px in one drawing of 19 read its
 * forearm ×1.78 throughout, and every frame came out 8.6 px off. A limb drawn long exceeds its
 * length (or its figure's size) only near the picture plane, so the share costs some limbs drawn
 * long throughout that seldom come near it. Every third shared clip drawn exactly, root free, 30
 * runs ({@link longLimbs}), four limbs in turn drawn 1.21x long throughout: found 98 of 120 by
 * the largest reading, 94 at 5% (a sketch of it at other shares: 96 at 2%, 88 at 10%, 81 at 20%);
 * the forearm drawn 1.78x long in a run of 1, 2 or 3 frames mid-clip, found in 11 runs by the
 * largest, in none at 5% (a run of 6 frames, a fifth of a second, in 12 and 3; of 12, in 12 and
 * 8); no false find either way.
 */
export const PROPORTION_SHARE = 0.05;

/**
 * The value `values` reach in {@link PROPORTION_SHARE} of their entries, and in two of them at
 * least where there are two: the highest but one of up to 21. Reorders `values`.
 */
export function proportionQuantile(values: Float64Array): number {
  return selectKth(values, Math.floor((1 - PROPORTION_SHARE) * (values.length - 1)));
}

/**
 * How far (a ratio) above its {@link proportionQuantile} a limb's reading may lie and still be
 * read for its factor: beyond it a frame is drawn too long on its own. A limb drawn long
 * throughout reaches its largest reading near the picture plane, a little above the quantile:
 * every third shared clip drawn exactly, root free, four limbs in turn drawn 1.21x long, the
 * largest reading of the figure's size 1.011 times the quantile (median), 1.051 (90%), 1.135 at
 * most; the demo's forearm dragged in one drawing, 1.67.
 */
export const ONE_OFF_RATIO = 1.15;

/** The largest of `values` at most `limit`; -Infinity where none is. */
export function largestWithin(values: ArrayLike<number>, limit: number): number {
  let most = -Infinity;
  for (let i = 0; i < values.length; i++) if (values[i] <= limit && values[i] > most) most = values[i];
  return most;
}

/** How many of `n` readings reach their {@link proportionQuantile}: 2 of 19, 21 of 400. */
export function proportionFrames(n: number): number {
  return n - Math.floor((1 - PROPORTION_SHARE) * (n - 1));
}
