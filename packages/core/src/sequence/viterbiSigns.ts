/** Margin reported where one sign is forbidden: certain, but finite so it survives JSON. */
export const MAX_MARGIN = 1e9;

/**
 * Weights of the k-th difference over samples at `times` (k+1 of them): k! times the divided
 * difference, so uniform unit spacing gives the ordinary (1, -3, 3, -1)-style differences.
 */
function differenceWeights(times: ArrayLike<number>, start: number, k: number): number[] {
  let factorial = 1;
  for (let i = 2; i <= k; i++) factorial *= i;
  const w: number[] = [];
  for (let i = 0; i <= k; i++) {
    let denom = 1;
    for (let j = 0; j <= k; j++) if (j !== i) denom *= times[start + i] - times[start + j];
    w.push(factorial / denom);
  }
  return w;
}

/**
 * Chooses one of two candidates per frame — a value x_t⁺ or x_t⁻, each a vector of `dims` numbers
 * (for one limb: its depth ±m_t; for limbs that move as one body: all their depths) — so that the
 * chosen values move smoothly: the exact minimiser of Σ_t |Δ^k x_t|² plus per-frame costs, by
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
  const ok = (t: number, bit: number) => allowed[t] === 0 || allowed[t] === (bit ? -1 : 1);
  if (T <= order) {
    for (let t = 0; t < T; t++) signs[t] = ok(t, 0) && (!ok(t, 1) || unary[2 * t] <= unary[2 * t + 1]) ? 1 : -1;
    return { signs, margin };
  }
  const k = order;
  const S = 1 << k; // state: bit i = sign bit of frame (t - i), 1 meaning minus
  // weights[t] holds the k+1 weights of the difference ending at sample t, oldest first.
  const weights: number[][] = [];
  for (let t = k; t < T; t++) weights[t] = differenceWeights(times, t - k, k);
  // spread[t*dims + j]: 1 + the noise variance of the difference ending at t in dimension j.
  const spread = new Float64Array(T * dims).fill(1);
  for (let t = k; noise && t < T; t++) {
    for (let j = 0; j < dims; j++) {
      for (let i = 0; i <= k; i++) spread[t * dims + j] += (weights[t][k - i] * noise[(t - i) * dims + j]) ** 2;
    }
  }
  // Cost of the difference ending at frame t (covering t-k..t) for each of its 2^(k+1) sign
  // patterns, worked out once: the forward and backward passes both read it.
  const W = 2 * S;
  const diff = new Float64Array(T * W);
  for (let t = k; t < T; t++) {
    const w = weights[t];
    for (let full = 0; full < W; full++) {
      let cost = 0;
      for (let j = 0; j < dims; j++) {
        let acc = 0;
        for (let i = 0; i <= k; i++) acc += w[k - i] * candidates[(2 * (t - i) + ((full >> i) & 1)) * dims + j];
        cost += (acc * acc) / spread[t * dims + j];
      }
      diff[t * W + full] = cost;
    }
  }
  const diffCost = (t: number, full: number) => diff[t * W + full];
  // F[t*S + s]: best cost of frames 0..t with the last k signs `s` (bits for t, t-1, ..., t-k+1).
  const F = new Float64Array(T * S).fill(Infinity);
  const arg = new Uint8Array(T * S);
  const t0 = k - 1;
  for (let s = 0; s < S; s++) {
    let c = 0;
    let feasible = true;
    for (let i = 0; i < k; i++) {
      const bit = (s >> i) & 1;
      if (!ok(t0 - i, bit)) feasible = false;
      c += unary[2 * (t0 - i) + bit];
    }
    if (feasible) F[t0 * S + s] = c;
  }
  const mask = S - 1;
  for (let t = t0 + 1; t < T; t++) {
    for (let bit = 0; bit < 2; bit++) {
      if (!ok(t, bit)) continue;
      for (let prev = 0; prev < S; prev++) {
        const f = F[(t - 1) * S + prev];
        if (f === Infinity) continue;
        const full = (prev << 1) | bit; // k+1 bits: t, t-1, ..., t-k
        const s = full & mask;
        const v = f + diffCost(t, full) + unary[2 * t + bit];
        if (v < F[t * S + s]) {
          F[t * S + s] = v;
          arg[t * S + s] = full >> k; // the bit of frame t-k that dropped out
        }
      }
    }
  }
  // Backward: B[t*S + s] = best cost of frames after t given the last k signs `s` at t.
  const B = new Float64Array(T * S);
  for (let t = T - 2; t >= t0; t--) {
    for (let s = 0; s < S; s++) {
      let best = Infinity;
      for (let bit = 0; bit < 2; bit++) {
        if (!ok(t + 1, bit)) continue;
        const full = (s << 1) | bit;
        best = Math.min(best, diffCost(t + 1, full) + unary[2 * (t + 1) + bit] + B[(t + 1) * S + (full & mask)]);
      }
      B[t * S + s] = best;
    }
  }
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
    const m = [Infinity, Infinity];
    for (let s = 0; s < S; s++) m[s & 1] = Math.min(m[s & 1], F[t * S + s] + B[t * S + s]);
    margin[t] = Math.min(Math.abs(m[0] - m[1]), MAX_MARGIN);
  }
  for (let t = 0; t < t0; t++) margin[t] = margin[t0];
  return { signs, margin };
}
