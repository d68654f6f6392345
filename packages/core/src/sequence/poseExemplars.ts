import { pixelsPerUnit, type CameraFrame } from '../camera/camera.ts';
import { dot, type PixelPoint, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { BIPED_JOINTS, BIPED_SEGMENTS, type BipedJoint } from '../formats/bvh/bipedJoints.ts';
import type { JointId } from '../skeleton/skeleton.ts';

/**
 * Whole poses of the canonical biped ({@link BIPED_JOINTS}), each relative to its hips and turned
 * about +y so that its hips' line runs along +x: what real bodies do, for the sign choice to
 * compare a drawing with. `points` holds `count` poses of BIPED_JOINTS.length points (x, y, z,
 * metres); NaN marks a point a pose lacks.
 */
export interface PoseExemplars {
  count: number;
  points: Float32Array;
}

/** A skeleton's joints under the biped's names, and the exemplars to compare its drawings with. */
export interface ExemplarPrior {
  exemplars: PoseExemplars;
  joints: Partial<Record<BipedJoint, JointId>>;
}

/** The exemplars that best match each matched frame's drawing, set in the world. */
export interface ExemplarMatch {
  /** Frame t's i-th best exemplar's biped point k at `((t * EXEMPLAR_VOTERS + i) * NB + k) * 3`. */
  placed: Float64Array;
  /** 1 where the frame was matched and its best exemplar fits ({@link MAX_MISFIT}). */
  matched: Uint8Array;
  /**
   * Per frame compared, how far off the drawing its best exemplar is: the root-mean-square
   * distance of its points from their drawn places over the figure's size in the picture (NaN
   * where not compared: between matched frames, with fewer than four biped points drawn, or the
   * root behind the camera).
   */
  misfit: Float64Array;
  /** Frames between matched ones (see {@link MATCHES_PER_SECOND}). */
  stride: number;
  /** {@link exemplarAwayShares} by limb, worked out once: the mirror checks' re-solves ask again. */
  shares: Map<string, Float64Array>;
  /** The roots it was matched at, x y z per frame ({@link matchedAt}). */
  roots: Float64Array;
}

/**
 * Whether `match` was made with the roots at `roots`: a re-solve of the same drawings after a flip
 * leaves them there, and can take the match as it is instead of matching again (the speed bench's
 * re-solves after a flip in 1,000 frames: 170-197 ms median matching again, 82-125 ms without).
 */
export function matchedAt(match: ExemplarMatch, roots: WorldPoint[]): boolean {
  return match.roots.length === roots.length * 3 && roots.every((p, t) => p[0] === match.roots[3 * t] && p[1] === match.roots[3 * t + 1] && p[2] === match.roots[3 * t + 2]);
}

const NB = BIPED_JOINTS.length;
const HIPS = BIPED_JOINTS.indexOf('hips');
const LEFT_HIP = BIPED_JOINTS.indexOf('leftHip');
const RIGHT_HIP = BIPED_JOINTS.indexOf('rightHip');
/** Each biped point's left-right counterpart (itself on the midline). */
const MIRROR = BIPED_JOINTS.map((name) => BIPED_JOINTS.indexOf(name.replace(/^left|^right/, (side) => (side === 'left' ? 'right' : 'left')) as BipedJoint));
/** {@link BIPED_SEGMENTS}' two biped points, by index: the table's loops read them per exemplar. */
const SEGMENT_FROM = Int32Array.from(BIPED_SEGMENTS, ([a]) => BIPED_JOINTS.indexOf(a));
const SEGMENT_TO = Int32Array.from(BIPED_SEGMENTS, ([, b]) => BIPED_JOINTS.indexOf(b));

/** Headings tried per exemplar, evenly round the vertical (10° apart). */
const HEADINGS = 36;
/**
 * Exemplars that vote per frame. 5% / 2 px, every third clip, 40 runs (median / mean, measured
 * before spans and lengths): 10 → 46.2 / 53.2 mm, 20 → 44.9 / 51.8, 40 → 45.9 / 51.8.
 */
export const EXEMPLAR_VOTERS = 20;
/**
 * Frames matched per second of drawings (the others take their shares between): at 30 fps, 5% /
 * 2 px, every third clip, 10 a second cost 0.7 mm of mean error against every frame, 5 a second 1.0.
 */
const MATCHES_PER_SECOND = 10;
/**
 * The most a frame's best exemplar may be off its drawing ({@link ExemplarMatch} `misfit`) for the
 * frame to count as matched. The exemplars are people upright on a +Y floor: a figure drawn lying
 * down or upside down, a world with +Z up or a quadruped given biped names fits none of them, and
 * their votes made it worse (a QA pass: a figure lying on its back 22 → 539 mm). The shared
 * clips, every third, 200 frames, four cameras, exemplars of other performers: upright, median
 * 0.15, 99th percentile 0.41, most 0.6 (exact to 10% drawings alike); turned to lie down, least
 * 0.32, median 0.79; upside down, least 0.71. Five of those clips lying down, two views each, 5%:
 * 37–337 mm without the exemplars, with them at no limit 52–388 mm (9 of 10 worse), at 0.45 as
 * without. Upright, every third clip, 5% and 10%: 0.45 changes 2 of 80 runs by over 1 mm, 0.35
 * 6 (mean 49.1 → 49.5 at 5%).
 */
const MAX_MISFIT = 0.45;
/** Fewest biped points a frame must draw to be matched. */
const MIN_DRAWN = 4;

const COS = Float64Array.from({ length: HEADINGS }, (_, h) => Math.cos((2 * Math.PI * h) / HEADINGS));
const SIN = Float64Array.from({ length: HEADINGS }, (_, h) => Math.sin((2 * Math.PI * h) / HEADINGS));

/**
 * Exemplars from whole poses given by biped point (in {@link BIPED_JOINTS} order; undefined where
 * a pose lacks one): each moved to its hips and turned about +y so its hips' line runs along +x.
 * Poses without the hips or either hip joint are left out.
 */
export function exemplarsFromPoses(poses: (WorldPoint | undefined)[][]): PoseExemplars {
  const kept = poses.filter((p) => p[HIPS] && p[LEFT_HIP] && p[RIGHT_HIP]);
  const points = new Float32Array(kept.length * NB * 3);
  kept.forEach((pose, m) => {
    const root = pose[HIPS]!;
    const heading = Math.atan2(pose[RIGHT_HIP]![2] - pose[LEFT_HIP]![2], pose[RIGHT_HIP]![0] - pose[LEFT_HIP]![0]);
    const c = Math.cos(heading), s = Math.sin(heading);
    for (let k = 0; k < NB; k++) {
      const o = (m * NB + k) * 3;
      const p = pose[k];
      if (!p) {
        points.fill(NaN, o, o + 3);
        continue;
      }
      const x = p[0] - root[0], y = p[1] - root[1], z = p[2] - root[2];
      points[o] = c * x + s * z;
      points[o + 1] = y;
      points[o + 2] = -s * x + c * z;
    }
  });
  return { count: kept.length, points };
}

/**
 * The {@link EXEMPLAR_VOTERS} exemplars whose projections best match each frame's drawing, on
 * {@link MATCHES_PER_SECOND} frames a second (and the last): every exemplar and its left-right
 * mirror image is given the skeleton's limb lengths (its rest pose: {@link takeLengths}) and set
 * on the frame's root (`roots[t]`, the hips) at the best of {@link HEADINGS} headings. A drawing
 * is the whole pose seen at once, so it tells a body that faces the camera from one that faces
 * away, and which leg of a stride is forward, where each limb's own motion cannot. Ranked under
 * weak perspective (every point at the root's depth), whose error is a quadratic in the heading's
 * cosine and sine: the sums over the points are worked out once per exemplar and frame (most of
 * them once per exemplar), not once per heading. A frame drawing fewer than {@link MIN_DRAWN}
 * biped points is not matched.
 */
export function matchExemplars(frame: CameraFrame, prior: ExemplarPrior, rest: WorldPoint[], roots: WorldPoint[], targets: (PixelPoint | undefined)[][], fps: number): ExemplarMatch {
  const { camera, right: r, up: u, forward } = frame;
  const ids = BIPED_JOINTS.map((name) => prior.joints[name]);
  // The table, the ranking and the placing are functions of their own: called once per solve, one
  // long function ran mostly unoptimised (the code compiled on the stack in one loop bailed out at
  // the next), and its boxed arithmetic was two fifths of what a warm solve allocated.
  const table = exemplarTable(prior.exemplars, ids, bipedLengths(ids, rest), r, u);
  const { M, mapped } = table;
  const T = targets.length;
  const K = Math.min(EXEMPLAR_VOTERS, M);
  const placed = new Float64Array(T * EXEMPLAR_VOTERS * NB * 3);
  const matched = new Uint8Array(T);
  const misfit = new Float64Array(T).fill(NaN);
  const size = restSize(ids, rest);
  const stride = Math.max(1, Math.round(fps / MATCHES_PER_SECOND));
  const best = smallest(K);
  const heading = new Int32Array(M);
  const drawing: FrameDrawing = { wx: new Float64Array(NB), wy: new Float64Array(NB), ww: 0, drawn: [], sigma: 0 };
  for (let t = 0; t < T; t++) {
    if (t % stride !== 0 && t !== T - 1) continue;
    const R = roots[t];
    const rel: Vec3 = [R[0] - camera.position[0], R[1] - camera.position[1], R[2] - camera.position[2]];
    const depth = dot(rel, forward);
    if (camera.projection === 'perspective' && !(depth > 0)) continue;
    const sigma = pixelsPerUnit(frame, depth);
    const ox = camera.width / 2 + sigma * dot(rel, r);
    const oy = camera.height / 2 - sigma * dot(rel, u);
    const { wx, wy, drawn } = drawing;
    drawn.length = 0;
    wx.fill(0);
    wy.fill(0);
    let ww = 0;
    for (const k of mapped) {
      const target = targets[t][ids[k]!];
      if (!target) continue;
      drawn.push(k);
      wx[k] = ox - target[0];
      wy[k] = oy - target[1];
      ww += wx[k] * wx[k] + wy[k] * wy[k];
    }
    if (drawn.length < MIN_DRAWN) continue;
    drawing.ww = ww;
    drawing.sigma = sigma;
    rankExemplars(table, drawing, best, heading);
    const kept = best.order();
    if (!kept.length) continue;
    misfit[t] = Math.sqrt(best.least() / drawn.length) / (sigma * size);
    if (!(misfit[t] <= MAX_MISFIT)) continue;
    matched[t] = 1;
    placeExemplars(table.offset, kept, heading, R, placed, t);
  }
  return { placed, matched, misfit, stride, shares: new Map(), roots: Float64Array.from(roots.flat()) };
}

/**
 * The exemplars as {@link matchExemplars} ranks them: per exemplar (even: as captured, odd:
 * mirrored) and point, the point's offset from the hips with the skeleton's lengths (`offset`, 3
 * a point), its picture coordinates' parts in the heading's cosine, its sine and neither in world
 * units (`coef`, 6 a point), and those parts' products summed over every point the skeleton has
 * (`sums`, 6 an exemplar), for frames that draw them all (most).
 */
interface ExemplarTable {
  M: number;
  offset: Float64Array;
  coef: Float64Array;
  sums: Float64Array;
  /** The biped points the skeleton has. */
  mapped: number[];
}

function exemplarTable(exemplars: PoseExemplars, ids: (JointId | undefined)[], lengths: Float64Array, r: Vec3, u: Vec3): ExemplarTable {
  const scale = sizeRatio(exemplars, lengths);
  const M = exemplars.count * 2;
  const offset = new Float64Array(M * NB * 3);
  const coef = new Float64Array(M * NB * 6);
  const own = new Float64Array(NB * 3);
  for (let m = 0; m < M; m++) {
    const mirrored = m & 1;
    for (let k = 0; k < NB; k++) {
      const from = ((m >> 1) * NB + (mirrored ? MIRROR[k] : k)) * 3;
      const o = (m * NB + k) * 3;
      offset[o] = (mirrored ? -scale : scale) * exemplars.points[from];
      offset[o + 1] = scale * exemplars.points[from + 1];
      offset[o + 2] = scale * exemplars.points[from + 2];
    }
    takeLengths(offset, m * NB * 3, lengths, own);
    for (let k = 0; k < NB; k++) {
      const o = (m * NB + k) * 3;
      const qx = offset[o], qy = offset[o + 1], qz = offset[o + 2];
      // A point the skeleton lacks counts nowhere: 0, not the NaN of a pose that lacks it too.
      if (ids[k] === undefined) continue;
      const c = (m * NB + k) * 6;
      coef[c] = qx * r[0] + qz * r[2];
      coef[c + 1] = qz * r[0] - qx * r[2];
      coef[c + 2] = qy * r[1];
      coef[c + 3] = -(qx * u[0] + qz * u[2]);
      coef[c + 4] = -(qz * u[0] - qx * u[2]);
      coef[c + 5] = -qy * u[1];
    }
  }
  const mapped = ids.flatMap((id, k) => (id === undefined ? [] : [k]));
  const sums = new Float64Array(M * 6);
  for (let m = 0; m < M; m++) {
    for (const k of mapped) {
      const c = (m * NB + k) * 6;
      sums[6 * m] += coef[c] * coef[c] + coef[c + 3] * coef[c + 3];
      sums[6 * m + 1] += coef[c + 1] * coef[c + 1] + coef[c + 4] * coef[c + 4];
      sums[6 * m + 2] += coef[c] * coef[c + 1] + coef[c + 3] * coef[c + 4];
      sums[6 * m + 3] += coef[c] * coef[c + 2] + coef[c + 3] * coef[c + 5];
      sums[6 * m + 4] += coef[c + 1] * coef[c + 2] + coef[c + 4] * coef[c + 5];
      sums[6 * m + 5] += coef[c + 2] * coef[c + 2] + coef[c + 5] * coef[c + 5];
    }
  }
  return { M, offset, coef, sums, mapped };
}

/**
 * One frame's drawing against the root's picture: per biped point the root's drawn place less
 * the point's (`wx`, `wy`; 0 where undrawn), their summed squares `ww`, the drawn points, and the
 * pixels per world unit at the root's depth.
 */
interface FrameDrawing {
  wx: Float64Array;
  wy: Float64Array;
  ww: number;
  drawn: number[];
  sigma: number;
}

/** Offers every exemplar to `best` at its best heading (kept in `heading`), for one frame's drawing. */
function rankExemplars(table: ExemplarTable, drawing: FrameDrawing, best: ReturnType<typeof smallest>, heading: Int32Array): void {
  const { M, coef, sums, mapped } = table;
  const { wx, wy, ww, drawn, sigma } = drawing;
  const all = drawn.length === mapped.length;
  const s2 = sigma * sigma;
  best.clear();
  for (let m = 0; m < M; m++) {
    // Squared picture error at heading θ: Σ |A cos θ + B sin θ + D|² over the drawn points,
    // with A, B and D the point's parts scaled by σ and D offset by the drawing.
    let aa, bb, ab, ad, bd, dd;
    if (all) {
      let aw = 0, bw = 0, cw = 0;
      // wx, wy are 0 at the points the skeleton lacks.
      for (let k = 0, c = m * NB * 6; k < NB; k++, c += 6) {
        const x = wx[k], y = wy[k];
        aw += coef[c] * x + coef[c + 3] * y;
        bw += coef[c + 1] * x + coef[c + 4] * y;
        cw += coef[c + 2] * x + coef[c + 5] * y;
      }
      aa = s2 * sums[6 * m];
      bb = s2 * sums[6 * m + 1];
      ab = s2 * sums[6 * m + 2];
      ad = s2 * sums[6 * m + 3] + sigma * aw;
      bd = s2 * sums[6 * m + 4] + sigma * bw;
      dd = s2 * sums[6 * m + 5] + 2 * sigma * cw + ww;
    } else {
      aa = bb = ab = ad = bd = dd = 0;
      for (const k of drawn) {
        const c = (m * NB + k) * 6;
        const a0 = sigma * coef[c], b0 = sigma * coef[c + 1], d0 = sigma * coef[c + 2] + wx[k];
        const a1 = sigma * coef[c + 3], b1 = sigma * coef[c + 4], d1 = sigma * coef[c + 5] + wy[k];
        aa += a0 * a0 + a1 * a1;
        bb += b0 * b0 + b1 * b1;
        ab += a0 * b0 + a1 * b1;
        ad += a0 * d0 + a1 * d1;
        bd += b0 * d0 + b1 * d1;
        dd += d0 * d0 + d1 * d1;
      }
    }
    // Written as p + q cos 2θ + r sin 2θ + v cos θ + w sin θ, the error is at least p less both
    // amplitudes: an exemplar that cannot beat the K-th best so far at any heading is passed
    // over without trying them (most are).
    const p = (aa + bb) / 2 + dd;
    const q = (aa - bb) / 2;
    if (!(p - Math.sqrt(q * q + ab * ab) - 2 * Math.sqrt(ad * ad + bd * bd) < best.worst())) continue;
    let low = Infinity;
    let at = 0;
    for (let h = 0; h < HEADINGS; h++) {
      const c = COS[h], s = SIN[h];
      const e = c * (c * aa + 2 * (s * ab + ad)) + s * (s * bb + 2 * bd) + dd;
      if (e < low) {
        low = e;
        at = h;
      }
    }
    heading[m] = at;
    best.offer(m, low);
  }
}

/** Frame t's kept exemplars set on its root `R` at their headings, into `placed` (NaN past the last kept). */
function placeExemplars(offset: Float64Array, kept: number[], heading: Int32Array, R: WorldPoint, placed: Float64Array, t: number): void {
  kept.forEach((m, i) => {
    const c = COS[heading[m]], s = SIN[heading[m]];
    for (let k = 0; k < NB; k++) {
      const q = (m * NB + k) * 3;
      const o = ((t * EXEMPLAR_VOTERS + i) * NB + k) * 3;
      placed[o] = R[0] + c * offset[q] + s * offset[q + 2];
      placed[o + 1] = R[1] + offset[q + 1];
      placed[o + 2] = R[2] - s * offset[q] + c * offset[q + 2];
    }
  });
  placed.fill(NaN, (t * EXEMPLAR_VOTERS + kept.length) * NB * 3, (t + 1) * EXEMPLAR_VOTERS * NB * 3);
}

/**
 * Per frame, the share of the matched exemplars ({@link matchExemplars}) whose limb from biped
 * point `from` to `to` points away from the viewer, linearly between matched frames; NaN before
 * the first and after the last, and where no exemplar has the limb.
 */
export function exemplarAwayShares(frame: CameraFrame, match: ExemplarMatch, from: BipedJoint, to: BipedJoint): Float64Array {
  const key = `${from}>${to}`;
  const known = match.shares.get(key);
  if (known) return known;
  const ka = BIPED_JOINTS.indexOf(from), kb = BIPED_JOINTS.indexOf(to);
  const T = match.matched.length;
  const out = new Float64Array(T).fill(NaN);
  const eye = frame.camera.position;
  const perspective = frame.camera.projection === 'perspective';
  for (let t = 0; t < T; t++) {
    if (!match.matched[t]) continue;
    let away = 0;
    let voters = 0;
    for (let i = 0; i < EXEMPLAR_VOTERS; i++) {
      const a = ((t * EXEMPLAR_VOTERS + i) * NB + ka) * 3;
      const b = ((t * EXEMPLAR_VOTERS + i) * NB + kb) * 3;
      const p = match.placed;
      // Depth grows along the view direction at the limb's end (viewDirectionAt, unnormalised).
      const v0 = perspective ? p[b] - eye[0] : frame.forward[0];
      const v1 = perspective ? p[b + 1] - eye[1] : frame.forward[1];
      const v2 = perspective ? p[b + 2] - eye[2] : frame.forward[2];
      const depth = (p[b] - p[a]) * v0 + (p[b + 1] - p[a + 1]) * v1 + (p[b + 2] - p[a + 2]) * v2;
      if (Number.isNaN(depth)) continue;
      voters++;
      if (depth > 0) away++;
    }
    if (voters) out[t] = away / voters;
  }
  let last = -1;
  for (let t = 0; t < T; t++) {
    if (Number.isNaN(out[t])) continue;
    // Only across a gap of at most the stride: a stretch of frames that fit no exemplar stays
    // without votes.
    for (let v = last + 1; last >= 0 && t - last <= match.stride && v < t; v++) out[v] = out[last] + ((out[t] - out[last]) * (v - last)) / (t - last);
    last = t;
  }
  match.shares.set(key, out);
  return out;
}

/**
 * The `k` items of least value offered since the last `clear` (NaN and infinite values are never
 * kept: an exemplar lacking a drawn point errs by NaN), smallest first.
 */
function smallest(k: number) {
  const items = new Int32Array(k);
  const values = new Float64Array(k);
  let n = 0;
  return {
    clear: () => void (n = 0),
    /** The value an offer must be under to be kept. */
    worst: () => (n < k ? Infinity : values[k - 1]),
    /** The least value kept (Infinity if none). */
    least: () => (n ? values[0] : Infinity),
    offer(item: number, value: number): void {
      if (!(value < (n < k ? Infinity : values[k - 1]))) return;
      let i = n < k ? n++ : k - 1;
      for (; i > 0 && values[i - 1] > value; i--) {
        items[i] = items[i - 1];
        values[i] = values[i - 1];
      }
      items[i] = item;
      values[i] = value;
    },
    order: () => Array.from(items.subarray(0, n)),
  };
}

/** The root-mean-square distance of the skeleton's biped points from its hips at rest. */
function restSize(ids: (JointId | undefined)[], rest: WorldPoint[]): number {
  const hips = ids[HIPS]!;
  let sum = 0;
  let n = 0;
  for (const id of ids) {
    if (id === undefined) continue;
    sum += (rest[id][0] - rest[hips][0]) ** 2 + (rest[id][1] - rest[hips][1]) ** 2 + (rest[id][2] - rest[hips][2]) ** 2;
    n++;
  }
  return Math.sqrt(sum / n);
}

/** The rest distance between each of {@link BIPED_SEGMENTS}' two points, NaN where one is missing. */
function bipedLengths(ids: (JointId | undefined)[], rest: WorldPoint[]): Float64Array {
  return Float64Array.from(BIPED_SEGMENTS, (_, s) => {
    const ja = ids[SEGMENT_FROM[s]], jb = ids[SEGMENT_TO[s]];
    return ja === undefined || jb === undefined ? NaN : Math.hypot(rest[jb][0] - rest[ja][0], rest[jb][1] - rest[ja][1], rest[jb][2] - rest[ja][2]);
  });
}

/**
 * The pose at `at` in `table` (biped points, from its hips) given the skeleton's limb lengths, each
 * limb keeping its direction, in place (`own`: scratch for one pose): another performer's pose as
 * this figure would take it. Limbs of unknown
 * length (NaN) keep theirs. 5% / 2 px, all 116 runs: 47.7 → 46.6 mm median (mean 51.4 → 50.5;
 * 42 runs better by over 1 mm, 31 worse) against the whole pose scaled by {@link sizeRatio} alone.
 */
function takeLengths(table: Float64Array, at: number, lengths: Float64Array, own: Float64Array): void {
  // BIPED_SEGMENTS lists a limb after the one it hangs from: each start is final when reached.
  for (let i = 0; i < own.length; i++) own[i] = table[at + i];
  for (let s = 0; s < SEGMENT_FROM.length; s++) {
    const ka = 3 * SEGMENT_FROM[s], kb = 3 * SEGMENT_TO[s];
    const dx = own[kb] - own[ka], dy = own[kb + 1] - own[ka + 1], dz = own[kb + 2] - own[ka + 2];
    const length = Math.sqrt(dx * dx + dy * dy + dz * dz);
    const f = Number.isNaN(lengths[s]) || !(length > 0) ? 1 : lengths[s] / length;
    table[at + kb] = table[at + ka] + f * dx;
    table[at + kb + 1] = table[at + ka + 1] + f * dy;
    table[at + kb + 2] = table[at + ka + 2] + f * dz;
  }
}

/**
 * The skeleton's size over the exemplars': the summed rest lengths (`lengths`, NaN where the
 * skeleton lacks one) of the biped limbs both have, over those limbs' summed mean lengths in the
 * exemplars.
 */
function sizeRatio(exemplars: PoseExemplars, lengths: Float64Array): number {
  const theirs = meanLengths(exemplars);
  let mine = 0;
  let sum = 0;
  for (let s = 0; s < theirs.length; s++) {
    if (Number.isNaN(lengths[s]) || Number.isNaN(theirs[s])) continue;
    mine += lengths[s];
    sum += theirs[s];
  }
  return sum > 0 ? mine / sum : 1;
}

const meanLengthsOf = new WeakMap<PoseExemplars, Float64Array>();

/**
 * Each of {@link BIPED_SEGMENTS}' mean length over the exemplars that have it (NaN where none
 * does), worked out once per table (exemplars are not changed once made): every solve's match
 * reads it, and it took 3 ms of the speed bench's 1,000 frames.
 */
function meanLengths(exemplars: PoseExemplars): Float64Array {
  const known = meanLengthsOf.get(exemplars);
  if (known) return known;
  const { points, count } = exemplars;
  const means = Float64Array.from(BIPED_SEGMENTS, (_, s) => {
    const ka = SEGMENT_FROM[s], kb = SEGMENT_TO[s];
    let sum = 0;
    let n = 0;
    for (let m = 0; m < count; m++) {
      const pa = (m * NB + ka) * 3, pb = (m * NB + kb) * 3;
      const l = Math.hypot(points[pb] - points[pa], points[pb + 1] - points[pa + 1], points[pb + 2] - points[pa + 2]);
      if (Number.isNaN(l)) continue;
      sum += l;
      n++;
    }
    return n ? sum / n : NaN;
  });
  meanLengthsOf.set(exemplars, means);
  return means;
}
