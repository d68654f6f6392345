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
  // Bands of A = W + λ DᵀD: d0 main diagonal, d1 first off-diagonal, d2 second.
  const d0 = new Float64Array(n);
  const d1 = new Float64Array(n);
  const d2 = new Float64Array(n);
  for (let k = 0; k + 2 < n; k++) {
    // Row k of D is (1, -2, 1) at columns k, k+1, k+2.
    const c = [1, -2, 1];
    for (let a = 0; a < 3; a++) {
      d0[k + a] += lambda * c[a] * c[a];
      if (a < 2) d1[k + a] += lambda * c[a] * c[a + 1];
    }
    d2[k] += lambda * c[0] * c[2];
  }
  const b = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    d0[i] += w[i];
    b[i] = w[i] * y[i];
  }
  // Banded Cholesky: A = L Lᵀ with L lower-triangular, bandwidth 2.
  const l0 = new Float64Array(n);
  const l1 = new Float64Array(n);
  const l2 = new Float64Array(n);
  const tiny = 1e-300;
  for (let i = 0; i < n; i++) {
    const a2 = i >= 2 ? d2[i - 2] : 0;
    l2[i] = i >= 2 ? a2 / l0[i - 2] : 0;
    const a1 = i >= 1 ? d1[i - 1] : 0;
    l1[i] = i >= 1 ? (a1 - (i >= 2 ? l2[i] * l1[i - 1] : 0)) / l0[i - 1] : 0;
    const diag = d0[i] - l1[i] * l1[i] - l2[i] * l2[i];
    l0[i] = Math.sqrt(Math.max(diag, tiny));
  }
  const z = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    z[i] = (b[i] - (i >= 1 ? l1[i] * z[i - 1] : 0) - (i >= 2 ? l2[i] * z[i - 2] : 0)) / l0[i];
  }
  for (let i = n - 1; i >= 0; i--) {
    out[i] = (z[i] - (i + 1 < n ? l1[i + 1] * out[i + 1] : 0) - (i + 2 < n ? l2[i + 2] * out[i + 2] : 0)) / l0[i];
  }
  return out;
}

/**
 * {@link whittakerSmooth} with λ chosen by Morozov's discrepancy principle: the smoothest curve
 * whose RMS distance from the weighted samples does not exceed the noise level `sigma`. λ is found
 * by bisection in log space between 1e-6 and 1e10 (40 solves at most), so the smoother removes
 * about as much as the noise put in, and an exact sequence (sigma ≈ 0) is left untouched.
 */
export function smoothToNoise(y: ArrayLike<number>, w: ArrayLike<number>, sigma: number): Float64Array {
  let count = 0;
  for (let i = 0; i < y.length; i++) if (w[i] > 0) count++;
  if (count < 3) return Float64Array.from(y as ArrayLike<number>);
  const rms = (z: Float64Array) => {
    let s = 0;
    for (let i = 0; i < y.length; i++) if (w[i] > 0) s += (z[i] - y[i]) ** 2;
    return Math.sqrt(s / count);
  };
  const ones = Array.from(w, (x) => (x > 0 ? 1 : 0));
  let lo = -6;
  let hi = 10;
  let best = whittakerSmooth(y, ones, 10 ** lo);
  if (rms(best) > sigma) return best;
  const top = whittakerSmooth(y, ones, 10 ** hi);
  if (rms(top) <= sigma) return top;
  for (let it = 0; it < 40 && hi - lo > 0.05; it++) {
    const mid = (lo + hi) / 2;
    const z = whittakerSmooth(y, ones, 10 ** mid);
    if (rms(z) <= sigma) {
      lo = mid;
      best = z;
    } else hi = mid;
  }
  return best;
}
