/**
 * One difference in one dimension costs at most this much. The true motion has jolts of its own
 * (a foot striking the ground), and one of them must not outvote a whole run's priors; a wrong
 * sign's kink at a plane crossing still costs up to this. Accuracy bench, exact drawings: presses
 * 755 → 724 in all at 100 (25: 794, 50: 730, 200: 733, 400: 747), the median unchanged; the noisy
 * models' costs, divided by their noise, stay far below it and are unchanged.
 */
const DIFFERENCE_CAP = 100;

/** Margin reported where one sign is forbidden: certain, but finite so it survives JSON. */
export const MAX_MARGIN = 1e9;

/**
 * Weights of the k-th difference over samples at `times` (k+1 of them, from `start`) into
 * `out[at..at+k]`: k! times the divided difference, so uniform unit spacing gives the ordinary
 * (1, -3, 3, -1)-style differences.
 */
function differenceWeights(times: ArrayLike<number>, start: number, k: number, out: Float64Array, at: number): void {
  let factorial = 1;
  for (let i = 2; i <= k; i++) factorial *= i;
  for (let i = 0; i <= k; i++) {
    let denom = 1;
    for (let j = 0; j <= k; j++) if (j !== i) denom *= times[start + i] - times[start + j];
    out[at + i] = factorial / denom;
  }
}

/** Whether frame t may take the candidate `bit` (0 plus, 1 minus) under the animator's `allowed`. */
const isAllowed = (allowed: ArrayLike<number>, t: number, bit: number) => allowed[t] === 0 || allowed[t] === (bit ? -1 : 1);

/**
 * Chooses one of two candidates per frame — a value x_t⁺ or x_t⁻, each a vector of `dims` numbers
 * (for one limb: its depth ±m_t; for limbs that move as one body: all their depths) — so that the
 * chosen values move smoothly: the exact minimiser of Σ_t min(cap, |Δ^k x_t|²) plus per-frame costs, by
 * dynamic programming over the last k choices (2^k states, O(2^k · T · dims)). Callers scale the
 * values so that one unit of difference costs one.
 *
 * Why order 3 (jerk) by default: a limb crossing the picture plane is smooth, one bouncing off it
 * has a kink in |x|. The kink's k-th difference stays near 2·speed·dt whatever k, while smooth
 * motion's shrinks by a factor ω·dt per order, so higher orders tell the two apart better.
 *
 * `candidates` holds frame t's plus candidate at [2t·dims, (2t+1)·dims) and its minus candidate
 * right after. `allowed` restricts frames to one of them where the animator fixed it. `unary`
 * adds per-frame costs: a smooth path and its mirror image cost the same, so something must say
 * which side the motion is on — the state inherited at frame 0, and plausibility (a knee bends
 * one way). See {@link ViterbiOptions}.
 *
 * Returns the choices (+1 plus, -1 minus) and, per frame, the min-marginal margin: how much more
 * the best path that takes the other candidate at t costs (0 means a tie; large means certain).
 */
export interface ViterbiOptions {
  /** Per frame: the candidate the animator fixed (+1 plus, -1 minus), 0 where free. */
  allowed: ArrayLike<number>;
  /** Per frame, plus then minus: extra cost of each candidate. */
  unary: ArrayLike<number>;
  /** Frame time of each sample (gaps are bridged by divided differences). */
  times: ArrayLike<number>;
  /**
   * Per frame and dimension: the noise of the candidate values, in the same units. A difference
   * over noisy values costs less (divided by 1 + its noise variance), so frames whose values say
   * little (a limb near the picture plane, where depth is the square root of a small difference)
   * do not outvote the ones that are sure.
   */
  noise: ArrayLike<number> | null;
  /** Order of the differences (3: jerk). */
  order: number;
}

export function viterbiSigns(candidates: Float64Array, dims: number, options: Partial<ViterbiOptions> = {}): { signs: Int8Array; margin: Float64Array } {
  const T = candidates.length / dims / 2;
  const allowed = options.allowed ?? new Int8Array(T);
  const unary = options.unary ?? new Float64Array(2 * T);
  const times = options.times ?? Float64Array.from({ length: T }, (_, i) => i);
  const noise = options.noise ?? null;
  const order = options.order ?? 3;
  const signs = new Int8Array(T).fill(1);
  const margin = new Float64Array(T);
  if (T <= order) {
    // No difference spans these frames: each is chosen, and is as sure, as its own costs say.
    for (let t = 0; t < T; t++) {
      const plus = isAllowed(allowed, t, 0) ? unary[2 * t] : Infinity;
      const minus = isAllowed(allowed, t, 1) ? unary[2 * t + 1] : Infinity;
      signs[t] = plus <= minus ? 1 : -1;
      margin[t] = Math.min(Math.abs(plus - minus), MAX_MARGIN);
    }
    return { signs, margin };
  }
  const k = order;
  const S = 1 << k; // state: bit i = sign bit of frame (t - i), 1 meaning minus
  const t0 = k - 1;
  // Each pass its own function: the optimiser compiles a long loop while it runs, and code after
  // it that had not run yet made that compiled code bail out again on later calls.
  const diff = differenceCosts(candidates, dims, T, k, times, noise);
  const F = new Float64Array(T * S).fill(Infinity);
  const arg = new Uint8Array(T * S);
  forwardPass(diff, unary, allowed, T, k, F, arg);
  const B = backwardPass(diff, unary, allowed, T, k);
  let state = 0;
  for (let s = 1; s < S; s++) if (F[(T - 1) * S + s] < F[(T - 1) * S + state]) state = s;
  for (let t = T - 1; t >= t0; t--) {
    signs[t] = state & 1 ? -1 : 1;
    if (t === t0) {
      for (let i = 1; i < k; i++) signs[t0 - i] = (state >> i) & 1 ? -1 : 1;
      break;
    }
    const dropped = arg[t * S + state];
    state = (state >> 1) | (dropped << (k - 1));
  }
  for (let t = t0; t < T; t++) {
    let plus = Infinity;
    let minus = Infinity;
    for (let s = 0; s < S; s++) {
      if (s & 1) minus = Math.min(minus, F[t * S + s] + B[t * S + s]);
      else plus = Math.min(plus, F[t * S + s] + B[t * S + s]);
    }
    margin[t] = Math.min(Math.abs(plus - minus), MAX_MARGIN);
  }
  for (let t = 0; t < t0; t++) margin[t] = margin[t0];
  return { signs, margin };
}

/**
 * Cost of the difference ending at frame t (covering t-k..t) for each of its 2^(k+1) sign
 * patterns, at diff[t·2^(k+1) + pattern] (bit i: frame t-i minus), worked out once: the forward
 * and backward passes both read it.
 */
function differenceCosts(candidates: Float64Array, dims: number, T: number, k: number, times: ArrayLike<number>, noise: ArrayLike<number> | null): Float64Array {
  const W = 2 << k;
  // weights[t(k+1) ..]: the k+1 weights of the difference ending at sample t, oldest first.
  const K1 = k + 1;
  const weights = new Float64Array(T * K1);
  for (let t = k; t < T; t++) differenceWeights(times, t - k, k, weights, t * K1);
  // spread[t*dims + j]: 1 + the noise variance of the difference ending at t in dimension j.
  const spread = new Float64Array(T * dims).fill(1);
  for (let t = k; noise && t < T; t++) {
    for (let j = 0; j < dims; j++) {
      for (let i = 0; i <= k; i++) spread[t * dims + j] += (weights[t * K1 + k - i] * noise[(t - i) * dims + j]) ** 2;
    }
  }
  // A pattern's sum over frames t, t-1, ..., t-k is built up a frame at a time (bit i: frame
  // t-i), so the patterns share their partial sums — the same additions, in the same order, as
  // one by one.
  const diff = new Float64Array(T * W);
  const acc = new Float64Array(W);
  for (let t = k; t < T; t++) {
    const w = t * K1;
    for (let j = 0; j < dims; j++) {
      acc[0] = 0;
      for (let i = 0, size = 1; i <= k; i++, size <<= 1) {
        const plus = weights[w + k - i] * candidates[2 * (t - i) * dims + j];
        const minus = weights[w + k - i] * candidates[(2 * (t - i) + 1) * dims + j];
        for (let q = 0; q < size; q++) {
          const v = acc[q];
          acc[q] = v + plus;
          acc[q + size] = v + minus;
        }
      }
      for (let full = 0; full < W; full++) diff[t * W + full] += Math.min(DIFFERENCE_CAP, (acc[full] * acc[full]) / spread[t * dims + j]);
    }
  }
  return diff;
}

/**
 * The forward pass into `F` (all Infinity on entry) and `arg`: F[t·2^k + s], the best cost of
 * frames 0..t with the last k signs `s` (bits for t, t-1, ..., t-k+1), and in `arg` the bit of
 * frame t-k that path dropped. Written into the caller's arrays rather than returned in an
 * object: code compiled while the first long loop ran had no feedback for making that object,
 * and bailed out there on every call.
 */
function forwardPass(diff: Float64Array, unary: ArrayLike<number>, allowed: ArrayLike<number>, T: number, k: number, F: Float64Array, arg: Uint8Array): void {
  const S = 1 << k;
  const W = 2 * S;
  const t0 = k - 1;
  for (let s = 0; s < S; s++) {
    let c = 0;
    let feasible = true;
    for (let i = 0; i < k; i++) {
      const bit = (s >> i) & 1;
      if (!isAllowed(allowed, t0 - i, bit)) feasible = false;
      c += unary[2 * (t0 - i) + bit];
    }
    if (feasible) F[t0 * S + s] = c;
  }
  const mask = S - 1;
  for (let t = t0 + 1; t < T; t++) {
    for (let bit = 0; bit < 2; bit++) {
      if (!isAllowed(allowed, t, bit)) continue;
      for (let prev = 0; prev < S; prev++) {
        const f = F[(t - 1) * S + prev];
        if (f === Infinity) continue;
        const full = (prev << 1) | bit; // k+1 bits: t, t-1, ..., t-k
        const s = full & mask;
        const v = f + diff[t * W + full] + unary[2 * t + bit];
        if (v < F[t * S + s]) {
          F[t * S + s] = v;
          arg[t * S + s] = full >> k; // the bit of frame t-k that dropped out
        }
      }
    }
  }
}

/** The backward pass: B[t·2^k + s], the best cost of frames after t given the last k signs `s` at t. */
function backwardPass(diff: Float64Array, unary: ArrayLike<number>, allowed: ArrayLike<number>, T: number, k: number): Float64Array {
  const S = 1 << k;
  const W = 2 * S;
  const t0 = k - 1;
  const mask = S - 1;
  const B = new Float64Array(T * S);
  for (let t = T - 2; t >= t0; t--) {
    for (let s = 0; s < S; s++) {
      let best = Infinity;
      for (let bit = 0; bit < 2; bit++) {
        if (!isAllowed(allowed, t + 1, bit)) continue;
        const full = (s << 1) | bit;
        best = Math.min(best, diff[(t + 1) * W + full] + unary[2 * (t + 1) + bit] + B[(t + 1) * S + (full & mask)]);
      }
      B[t * S + s] = best;
    }
  }
  return B;
}
