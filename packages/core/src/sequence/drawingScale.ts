import { toCameraSpace } from '../camera/camera.ts';
import { differenceNoise } from '../math/differenceNoise.ts';
import type { PixelPoint, WorldPoint } from '../math/vec3.ts';
import { smoothToNoise, whittakerSmooth } from '../math/whittakerSmooth.ts';
import { spanningTree } from '../skeleton/spanningTree.ts';
import { lengthFloor } from '../solve/frameDiagnostics.ts';
import type { FrameInput, SolveProblem } from '../solve/problem.ts';

/** Options for {@link estimateDrawingScale}; every field has a default in {@link DRAWING_SCALE_DEFAULTS}. */
export interface DrawingScaleOptions {
  /** Largest permutation p-value at which the scale change counts as real. */
  significance: number;
  /** Smallest RMS change of the (log) scale over the sequence worth correcting, e.g. 0.01 = 1%. */
  minimumChange: number;
  /**
   * The change must also exceed this many times the per-frame noise of the estimate: with limbs
   * drawn a few per cent off at random, a slow change of the same size cannot be told from it.
   */
  noiseRatio: number;
  /** Circular-shift permutations in the test (the smallest p-value is 1 / (shifts + 1)). */
  shifts: number;
}

/** Defaults for {@link DrawingScaleOptions}. */
export const DRAWING_SCALE_DEFAULTS: DrawingScaleOptions = { significance: 0.05, minimumChange: 0.02, noiseRatio: 2, shifts: 39 };

/** What {@link estimateDrawingScale} found. */
export interface DrawingScaleEstimate {
  /** Per frame, the drawing's size relative to the sequence's typical size; all 1 unless `applied`. */
  scale: Float64Array;
  /** Whether the data show a scale change beyond the per-limb noise (and it is large enough). */
  applied: boolean;
  /** Permutation p-value of the common change of all limbs' drawn lengths. */
  pValue: number;
  /** RMS of the estimated log scale about its median, whether applied or not. */
  change: number;
  /** White-noise level of the per-frame (unsmoothed) log scale, from its third differences. */
  noise: number;
}

/**
 * Per-frame drawing-scale estimation (Taylor 2000's scale parameter, over the sequence): how much
 * bigger or smaller the animator drew each whole frame than the sequence's typical size.
 *
 * For every tree segment and frame, the drawn length (pixels, converted to scene units at the
 * parent's depth in `depthFrom`, a first solve of the same drawings) over the true length is the product of the frame's scale s_t,
 * the limb's own proportion and its foreshortening. In logs, a two-way median polish splits it
 * into a per-frame term (what all limbs share: the scale) and a per-limb term (proportion); the
 * median over limbs ignores the few limbs foreshortened at any moment. The per-frame term is
 * smoothed over time (Whittaker, λ by the discrepancy principle against its own third-difference
 * noise): a hand's drawing size drifts slowly.
 *
 * The statistical test: if no scale change is there, the limbs' length changes are not
 * synchronised, so shifting each limb's series circularly by a different offset leaves the shared
 * term's slow variation about as large. The p-value is the share of `shifts` such shuffles whose
 * shared slow variation is at least the real one's. The scale is applied only when p ≤
 * `significance` and its RMS change is at least `minimumChange` and `noiseRatio` times the
 * estimate's own per-frame noise; otherwise every frame's scale is 1, so a drawing without a scale
 * drift is left untouched.
 *
 * The absolute size is not estimated (the median frame has scale 1): a limb drawn consistently
 * too long is the proportion correction's job in {@link solveAuto}.
 */
export function estimateDrawingScale(
  problem: SolveProblem,
  frames: FrameInput[],
  depthFrom: WorldPoint[][],
  options: Partial<DrawingScaleOptions> = {},
): DrawingScaleEstimate {
  const opts = { ...DRAWING_SCALE_DEFAULTS, ...options };
  const T = frames.length;
  const ones = new Float64Array(T).fill(1);
  const none: DrawingScaleEstimate = { scale: ones, applied: false, pValue: 1, change: 0, noise: 0 };
  const rows = logLengthRatios(problem, frames, depthFrom);
  if (rows.length < 3 || T < 10) return none;

  // Each limb's level: its largest log ratio over time once the frame scale is divided out —
  // where it lies in the picture plane (its proportion). What is left per frame is the frame's
  // scale times each limb's foreshortening, which only shortens: the frame's scale is the upper
  // envelope of the limbs. Levels and envelope are refined in turn, each from the other.
  let scaleLog: Float64Array = new Float64Array(T);
  let residuals: { values: Float64Array; present: Uint8Array }[] = [];
  let envelope: { values: Float64Array; present: Uint8Array } = { values: new Float64Array(T), present: new Uint8Array(T) };
  let smooth = scaleLog;
  let noise = 0;
  for (let round = 0; round < ROUNDS; round++) {
    const level = rows.map((row) => {
      let top = -Infinity;
      for (let t = 0; t < T; t++) if (row.present[t]) top = Math.max(top, row.values[t] - scaleLog[t]);
      return top;
    });
    residuals = rows.map((row, s) => ({ values: row.values.map((v) => v - level[s]), present: row.present }));
    envelope = upperEnvelope(residuals, T, null);
    const measured = differenceNoise(envelope.values, envelope.present);
    if (measured === null) return none;
    noise = measured;
    smooth = smoothToNoise(envelope.values, envelope.present, noise);
    scaleLog = smooth;
  }
  const present = envelope.present;
  const centre = median(Array.from(smooth).filter((_, t) => present[t]));
  let sum = 0;
  let count = 0;
  for (let t = 0; t < T; t++) {
    if (!present[t]) continue;
    sum += (smooth[t] - centre) ** 2;
    count++;
  }
  const change = Math.sqrt(sum / count);

  // The test statistic: the variance of the shared term after a fixed low-pass (the same for the
  // real series and the shuffles, so they compare like with like).
  const observed = slowVariance(envelope);
  let atLeast = 0;
  for (let k = 1; k <= opts.shifts; k++) {
    const offsets = residuals.map((_, s) => Math.floor(T * fract(k * (s + 1) * GOLDEN)));
    if (slowVariance(upperEnvelope(residuals, T, offsets)) >= observed) atLeast++;
  }
  const pValue = (atLeast + 1) / (opts.shifts + 1);
  const applied = pValue <= opts.significance && change >= Math.max(opts.minimumChange, opts.noiseRatio * noise);
  if (!applied) return { ...none, pValue, change, noise };
  const scale = new Float64Array(T);
  for (let t = 0; t < T; t++) scale[t] = Math.exp(smooth[t] - centre);
  return { scale, applied, pValue, change, noise };
}

/**
 * The drawings with each frame's scale divided out: every part's drawn points scaled by 1 / s_t
 * about the drawn point of the part's root (or the part's drawn centroid when the root is not
 * drawn). Frames with scale 1 are returned as they are.
 */
export function rescaleDrawing(problem: SolveProblem, frames: FrameInput[], scale: ArrayLike<number>): FrameInput[] {
  const { skeleton, topology } = problem;
  const tree = spanningTree(skeleton);
  return frames.map((frame, t) => {
    const k = 1 / scale[t];
    if (k === 1) return frame;
    const targets = frame.targets.slice();
    tree.roots.forEach((root) => {
      const part = topology.part[root];
      let centre = frame.targets[root];
      if (!centre) {
        let cx = 0, cy = 0, n = 0;
        frame.targets.forEach((p, j) => {
          if (p && topology.part[j] === part) {
            cx += p[0];
            cy += p[1];
            n++;
          }
        });
        if (!n) return;
        centre = [cx / n, cy / n];
      }
      const c = centre;
      frame.targets.forEach((p, j) => {
        if (p && topology.part[j] === part) targets[j] = [c[0] + k * (p[0] - c[0]), c[1] + k * (p[1] - c[1])] as PixelPoint;
      });
    });
    return { ...frame, targets };
  });
}

/** The conjugate golden ratio: offsets k·s·φ mod 1 spread the shuffles' shifts evenly. */
const GOLDEN = (Math.sqrt(5) - 1) / 2;

const fract = (x: number) => x - Math.floor(x);

/** One limb's log drawn/true length ratio per frame (present where both ends are drawn). */
interface Row {
  index: number;
  values: Float64Array;
  present: Uint8Array;
}

/**
 * Per tree segment, log(drawn length / true length) per frame, the drawn length converted from
 * pixels to scene units at the parent's depth in `depth` (orthographic: the camera's fixed scale). Limbs nearly pointing at the camera (ratio under 5%) say nothing about
 * scale and are left out of that frame.
 */
function logLengthRatios(problem: SolveProblem, frames: FrameInput[], depth: WorldPoint[][]): Row[] {
  const { skeleton, camera } = problem;
  const tree = spanningTree(skeleton);
  const T = frames.length;
  const perspective = camera.camera.projection === 'perspective';
  const floor = lengthFloor(problem);
  const rows: Row[] = [];
  for (const c of tree.order) {
    const p = tree.parent[c];
    if (p < 0) continue;
    const L = skeleton.segments[tree.parentSegment[c]].length;
    if (!(L > floor)) continue;
    const values = new Float64Array(T);
    const present = new Uint8Array(T);
    for (let t = 0; t < T; t++) {
      const a = frames[t].targets[p];
      const b = frames[t].targets[c];
      if (!a || !b) continue;
      const z = perspective ? toCameraSpace(camera, depth[t][p])[2] : 1;
      if (!(z > 0)) continue;
      const ratio = (Math.hypot(b[0] - a[0], b[1] - a[1]) * z) / camera.pixelScale / L;
      if (!(ratio > 0.05)) continue;
      values[t] = Math.log(ratio);
      present[t] = 1;
    }
    rows.push({ index: rows.length, values, present });
  }
  return rows;
}

/** Rounds of refining the limbs' levels and the frames' envelope in turn. */
const ROUNDS = 3;

/**
 * Per frame, the second-largest limb residual (so one stray limb cannot set it), each limb's
 * series shifted circularly by `offsets[s]` (the permutation test's shuffles; null for the real
 * series).
 */
function upperEnvelope(residuals: { values: Float64Array; present: Uint8Array }[], T: number, offsets: number[] | null): { values: Float64Array; present: Uint8Array } {
  const values = new Float64Array(T);
  const present = new Uint8Array(T);
  for (let t = 0; t < T; t++) {
    // The two largest in one pass: this runs once per shuffle and frame.
    let first = -Infinity;
    let second = -Infinity;
    let count = 0;
    for (let s = 0; s < residuals.length; s++) {
      const r = residuals[s];
      const u = offsets ? (t + offsets[s]) % T : t;
      if (!r.present[u]) continue;
      const v = r.values[u];
      count++;
      if (v > first) {
        second = first;
        first = v;
      } else if (v > second) second = v;
    }
    if (count >= 3) {
      values[t] = second;
      present[t] = 1;
    }
  }
  return { values, present };
}

/** Variance of a series after a fixed Whittaker low-pass (λ = 1e4: about a second at 30 fps). */
function slowVariance(series: { values: Float64Array; present: Uint8Array }): number {
  const slow = whittakerSmooth(series.values, series.present, 1e4);
  let sum = 0;
  let sq = 0;
  let n = 0;
  for (let t = 0; t < slow.length; t++) {
    if (!series.present[t]) continue;
    sum += slow[t];
    sq += slow[t] * slow[t];
    n++;
  }
  return n ? sq / n - (sum / n) ** 2 : 0;
}

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}
