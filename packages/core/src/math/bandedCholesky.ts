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
  if (!factorBands(bands, w, b.length)) return false;
  substituteBands(bands, w, b);
  return true;
}

/**
 * The factorisation A = L Lᵀ in place; false at a pivot ≤ 0 or not finite. Its own function, as is
 * the substitution: the optimiser compiles a long first loop while it runs (on-stack replacement),
 * and code after it that has not run yet made that compiled code bail out again on every call.
 */
function factorBands(bands: Float64Array, w: number, n: number): boolean {
  const row = w + 1;
  for (let i = 0; i < n; i++) {
    const first = i > w ? i - w : 0;
    // Row i of L is bands[ri + i − j] for columns j = first..i; row j's band starts at rj + j.
    const ri = i * row + i;
    for (let j = first; j <= i; j++) {
      // L[i][j] = (A[i][j] − Σ_{m<j} L[i][m] L[j][m]) / L[j][j], both rows within the band
      // (row j reaches back to j − w ≤ first).
      const rj = j * row + j;
      let sum = bands[ri - j];
      for (let m = first; m < j; m++) sum -= bands[ri - m] * bands[rj - m];
      if (j === i) {
        if (!(sum > 0) || !Number.isFinite(sum)) return false;
        bands[i * row] = Math.sqrt(sum);
      } else {
        bands[ri - j] = sum / bands[j * row];
      }
    }
  }
  return true;
}

/**
 * Solves L Lᵀ z = b in place of `b`, L as {@link factorBands} left it: forward, then back. Each
 * sweep is a function of its own for the same reason as {@link factorBands}: as one function,
 * the code compiled on the stack in the first sweep bailed out at the second on every call, and
 * ran the rest unoptimised (81 bail-outs in 8 solves of the speed bench's 1,000 frames).
 */
function substituteBands(bands: Float64Array, w: number, b: Float64Array): void {
  forwardSubstitute(bands, w, b);
  backSubstitute(bands, w, b);
}

/** Solves L y = b in place of `b`. */
function forwardSubstitute(bands: Float64Array, w: number, b: Float64Array): void {
  const n = b.length;
  const row = w + 1;
  for (let i = 0; i < n; i++) {
    const ri = i * row + i;
    let sum = b[i];
    for (let m = i > w ? i - w : 0; m < i; m++) sum -= bands[ri - m] * b[m];
    b[i] = sum / bands[i * row];
  }
}

/** Solves Lᵀ z = y in place of `b`. */
function backSubstitute(bands: Float64Array, w: number, b: Float64Array): void {
  const n = b.length;
  const row = w + 1;
  for (let i = n - 1; i >= 0; i--) {
    let sum = b[i];
    const last = i + w < n - 1 ? i + w : n - 1;
    for (let m = i + 1; m <= last; m++) sum -= bands[m * row + (m - i)] * b[m];
    b[i] = sum / bands[i * row];
  }
}
