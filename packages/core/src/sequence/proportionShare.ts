import { selectKth } from '../math/selectKth.ts';

/**
 * The share of its frames a limb must be drawn long in to be a proportion error, drawn long
 * throughout and divided out of every frame: fewer are sloppy frames, each too long where it is
 * drawn so. The demo's wrist dragged 110 px in one drawing of 19 read its forearm ×1.78 throughout
 * (its largest reading), and every frame came out 8.6 px off. A limb drawn long exceeds its length
 * (or its figure's size) only near the picture plane, so the share costs some limbs drawn long
 * throughout that seldom come near it: every third shared clip drawn exactly, root free, 30 runs,
 * four limbs in turn drawn 1.21x long (longLimbs, 120 cases): found 98 by the largest reading,
 * 96 at 2%, 93 at 5%, 88 at 10%; the forearm drawn 1.78x in a run of frames mid-clip found in
 * 10-11 runs of 30 by the largest for a run of 1, 2, 3 or 6 frames, at 5% in none for 1-3 and 6
 * for 6 (a fifth of a second); the largest false ratio 1.12 by the largest, 1.09 at 5%.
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
