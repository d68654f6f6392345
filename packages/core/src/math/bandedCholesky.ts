/**
 * Solves the symmetric positive-definite banded system A z = b in place of `b`, by a banded
 * Cholesky factorisation A = L Lᵀ in O(n·w²) for half-bandwidth w.
 *
 * `bands` holds A's lower band row by row: `bands[i·(w + 1) + k]` is A[i][i − k] for k = 0..w
 * (entries before column 0 are ignored); it is overwritten by L. Returns false, leaving `b`
 * partly overwritten, if A is not numerically positive definite (a pivot ≤ 0 or not finite).
 * Source: Golub & Van Loan, Matrix Computations, 4th ed., Algorithm 4.3.5 (band Cholesky).
 */
export function bandedCholesky(bands: Float64Array, w: number, b: Float64Array): boolean {
  const n = b.length;
  const row = w + 1;
  for (let i = 0; i < n; i++) {
    const first = Math.max(0, i - w);
    for (let j = first; j <= i; j++) {
      // L[i][j] = (A[i][j] − Σ_{m<j} L[i][m] L[j][m]) / L[j][j], both rows within the band.
      let sum = bands[i * row + (i - j)];
      for (let m = Math.max(first, j - w); m < j; m++) sum -= bands[i * row + (i - m)] * bands[j * row + (j - m)];
      if (j === i) {
        if (!(sum > 0) || !Number.isFinite(sum)) return false;
        bands[i * row] = Math.sqrt(sum);
      } else {
        bands[i * row + (i - j)] = sum / bands[j * row];
      }
    }
  }
  for (let i = 0; i < n; i++) {
    let sum = b[i];
    for (let m = Math.max(0, i - w); m < i; m++) sum -= bands[i * row + (i - m)] * b[m];
    b[i] = sum / bands[i * row];
  }
  for (let i = n - 1; i >= 0; i--) {
    let sum = b[i];
    for (let m = i + 1; m <= Math.min(n - 1, i + w); m++) sum -= bands[m * row + (m - i)] * b[m];
    b[i] = sum / bands[i * row];
  }
  return true;
}
