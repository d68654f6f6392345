/**
 * Whittaker smoother: the sequence z minimising Σ w_i (z_i - y_i)^2 + λ Σ (z_{i+1} - 2 z_i + z_{i-1})^2.
 * Samples with weight 0 are gaps that the smoother bridges with a cubic-spline-like curve.
 *
 * The normal equations (W + λ DᵀD) z = W y are symmetric pentadiagonal; they are solved by a
 * banded Cholesky factorisation in O(n). If every weight is 0 the input comes back unchanged.
 * Source: P. H. C. Eilers, "A perfect smoother", Anal. Chem. 75 (2003).
 */
export function whittakerSmooth(y: ArrayLike<number>, w: ArrayLike<number>, lambda: number): Float64Array {
  const n = y.length;
  const out = Float64Array.from(y as ArrayLike<number>);
  let any = false;
  for (let i = 0; i < n; i++) if (w[i] > 0) any = true;
  if (!any || n < 3 || !(lambda > 0)) return out;
  smoothInto(y, w, lambda, out, bandScratch(n));
  return out;
}

/** The Cholesky factor's three bands, reused by every solve of one {@link smoothToNoise}. */
interface BandScratch {
  l0: Float64Array;
  l1: Float64Array;
  l2: Float64Array;
}

const bandScratch = (n: number): BandScratch => ({ l0: new Float64Array(n), l1: new Float64Array(n), l2: new Float64Array(n) });

/**
 * {@link whittakerSmooth}'s solve into `out` (n ≥ 3, λ > 0, some weight positive). The bands of
 * A = W + λ DᵀD are formed row by row as the rows k = i−2, i−1, i of D (1, −2, 1 at columns k..k+2)
 * reach them, summed in that order, then A = L Lᵀ (bandwidth 2) and the two triangular solves,
 * the forward one written into `out` and the backward one over it.
 */
function smoothInto(y: ArrayLike<number>, w: ArrayLike<number>, lambda: number, out: Float64Array, s: BandScratch): void {
  const n = y.length;
  const { l0, l1, l2 } = s;
  const tiny = 1e-300;
  for (let i = 0; i < n; i++) {
    let a0 = 0;
    if (i >= 2) a0 += lambda;
    if (i >= 1 && i + 1 < n) a0 += 4 * lambda;
    if (i + 2 < n) a0 += lambda;
    a0 += w[i];
    // A[i][i−1] (rows k = i−2 and i−1 of D) and A[i][i−2] = λ.
    let a1 = 0;
    if (i >= 2) a1 += -2 * lambda;
    if (i >= 1 && i + 1 < n) a1 += -2 * lambda;
    l2[i] = i >= 2 ? lambda / l0[i - 2] : 0;
    l1[i] = i >= 1 ? (a1 - (i >= 2 ? l2[i] * l1[i - 1] : 0)) / l0[i - 1] : 0;
    const diag = a0 - l1[i] * l1[i] - l2[i] * l2[i];
    l0[i] = Math.sqrt(Math.max(diag, tiny));
    out[i] = (w[i] * y[i] - (i >= 1 ? l1[i] * out[i - 1] : 0) - (i >= 2 ? l2[i] * out[i - 2] : 0)) / l0[i];
  }
  for (let i = n - 1; i >= 0; i--) {
    out[i] = (out[i] - (i + 1 < n ? l1[i + 1] * out[i + 1] : 0) - (i + 2 < n ? l2[i + 2] * out[i + 2] : 0)) / l0[i];
  }
}

/**
 * {@link whittakerSmooth} with λ chosen by Morozov's discrepancy principle: the smoothest curve
 * whose RMS distance from the weighted samples does not exceed the noise level `sigma`. λ is found
 * by bisection in log space between 1e-6 and 1e10 (40 solves at most), so the smoother removes
 * about as much as the noise put in, and an exact sequence (sigma ≈ 0) is left untouched.
 */
export function smoothToNoise(y: ArrayLike<number>, w: ArrayLike<number>, sigma: number): Float64Array {
  const n = y.length;
  let count = 0;
  for (let i = 0; i < n; i++) if (w[i] > 0) count++;
  if (count < 3) return Float64Array.from(y as ArrayLike<number>);
  const ones = Float64Array.from(w, (x) => (x > 0 ? 1 : 0));
  const scratch = bandScratch(n);
  let lo = -6;
  let hi = 10;
  let best = new Float64Array(n);
  smoothInto(y, ones, 10 ** lo, best, scratch);
  if (rmsFrom(best, y, w, count) > sigma) return best;
  let z = new Float64Array(n);
  smoothInto(y, ones, 10 ** hi, z, scratch);
  if (rmsFrom(z, y, w, count) <= sigma) return z;
  for (let it = 0; it < 40 && hi - lo > 0.05; it++) {
    const mid = (lo + hi) / 2;
    smoothInto(y, ones, 10 ** mid, z, scratch);
    if (rmsFrom(z, y, w, count) <= sigma) {
      lo = mid;
      // The accepted curve becomes the best; the old best's array takes the next try.
      const kept = best;
      best = z;
      z = kept;
    } else hi = mid;
  }
  return best;
}

/** RMS distance of `z` from the `count` samples of `y` with positive weight. */
function rmsFrom(z: Float64Array, y: ArrayLike<number>, w: ArrayLike<number>, count: number): number {
  let s = 0;
  for (let i = 0; i < y.length; i++) if (w[i] > 0) s += (z[i] - y[i]) ** 2;
  return Math.sqrt(s / count);
}
