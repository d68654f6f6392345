import { hermite } from '../math/hermite.ts';
import { areOpposite, sphereBezier, sphereExp, sphereLog } from '../math/sphere.ts';
import { anyPerpendicular, cross, direction, length, normalize, scale, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { restoreConstraints } from '../solve/refineFrame.ts';
import type { JointId, Skeleton } from '../skeleton/skeleton.ts';
import { spanningTree, type SpanningTree } from '../skeleton/spanningTree.ts';
import { keySpan } from './keySpan.ts';

/** A posed key: the whole skeleton at a time (in frames; fractional times are fine). */
export interface PoseKey {
  time: number;
  positions: WorldPoint[];
  /**
   * Slow-out after this key and slow-in before it, 0..1: 0 moves through the key at the spline's
   * own speed, 1 comes to rest on it (the animator's "ease").
   */
  easeIn?: number;
  easeOut?: number;
  /** Hold this pose until the next key (a step), instead of moving on at once. */
  hold?: boolean;
}

/** What {@link sampleInbetween} needs besides the keys: build it once per skeleton. */
export interface InbetweenRig {
  skeleton: Skeleton;
  tree: SpanningTree;
  /** Whether the spanning tree alone cannot keep the skeleton: it has a cycle or a plane lock. */
  constrained: boolean;
}

/** Prepares a skeleton for inbetweening, walked from `root` (default: the most central joint). */
export function inbetweenRig(skeleton: Skeleton, root?: JointId): InbetweenRig {
  const tree = spanningTree(skeleton, root);
  return { skeleton, tree, constrained: tree.brokenSegmentIds.length > 0 || skeleton.joints.some((j) => j.lock) };
}

/**
 * The pose at `time` between posed keys (the thesis' splines through the joint nodes), with every
 * segment length exact: each part's root follows a cubic Hermite spline through its key positions,
 * and every segment's direction a spherical cubic through its key directions (Shoemake's spherical
 * Bézier, so a limb turns at an even pace even by 180° and never shrinks), hung from its parent at
 * its rest length. Both splines take Catmull–Rom tangents from the neighbouring keys, scaled for
 * uneven key spacing and no longer than three times the slower side's speed (Fritsch and Carlson's
 * 1980 bound), so two equal keys make a pause that holds still and a quick move next to a slow
 * one does not carry its speed past the slow one's keys.
 *
 * A limb exactly reversed between two keys has no one great circle to turn on. It turns in the
 * plane of its motion into the first key (away from the key before), else of its motion out of
 * the second (towards the key after), else about one axis shared by every limb reversed in that
 * span (the normal of the first two that are not parallel, so a rigid part turned right round
 * stays rigid), else about {@link anyPerpendicular}. Directions are world directions: between two
 * keys a figure turned far round about its own axis swings each slanted limb along that limb's
 * shortest arc, not round with the body; a key in between steers it.
 *
 * Segments a spanning tree cannot keep (those closing a cycle) and plane locks are then restored
 * by the solver's constraint projection ({@link restoreConstraints}), to rounding error from the
 * near-exact spline pose. Time between two keys is warped by their eases (a cubic Bézier timing
 * curve); a `hold` key keeps its pose until the next. Before the first key and after the last,
 * the nearest key's pose.
 *
 * Throws if there are no keys or `time` is not a finite number. Assumes `keys` sorted by time,
 * each with a position for every joint, and the key poses keeping the skeleton's lengths and locks
 * (they come from the solver).
 */
export function sampleInbetween(rig: InbetweenRig, keys: PoseKey[], time: number): WorldPoint[] {
  if (keys.length === 0) throw new Error('sampleInbetween: no keys');
  if (!Number.isFinite(time)) throw new Error(`sampleInbetween: time must be a finite number of frames, got ${time}`);
  const copy = (k: PoseKey) => k.positions.map((p): WorldPoint => [p[0], p[1], p[2]]);
  const span = keySpan(keys, time);
  if ('at' in span) return copy(keys[span.at]);
  const i = span.from;
  const a = keys[i];
  const b = keys[i + 1];
  if (a.hold) return copy(a);
  const u = easeTiming(span.fraction, a.easeOut ?? 0, b.easeIn ?? 0);
  const key = (k: number) => keys[Math.max(0, Math.min(keys.length - 1, k))];
  const { tree, skeleton } = rig;
  const segmentDirection = (k: PoseKey, j: JointId): Vec3 => direction(k.positions[tree.parent[j]], k.positions[j]);
  // By the span's first key index (i − 1 .. i + 1; past the ends a span from a key to itself).
  const axes = new Map<number, Vec3 | null>();
  const axis = (lo: number) => {
    if (!axes.has(lo)) axes.set(lo, reversalAxis(tree, segmentDirection, key(lo), key(lo + 1)));
    return axes.get(lo) ?? null;
  };
  const out: WorldPoint[] = new Array(skeleton.joints.length);
  for (const j of tree.order) {
    const p = tree.parent[j];
    if (p < 0) {
      out[j] = rootSpline(key, i, (k) => k.positions[j], u);
      continue;
    }
    const d = directionSpline(key, i, (k) => segmentDirection(k, j), axis, u);
    const L = skeleton.segments[tree.parentSegment[j]].length;
    out[j] = [out[p][0] + L * d[0], out[p][1] + L * d[1], out[p][2] + L * d[2]];
  }
  return rig.constrained ? restoreConstraints(skeleton, out) : out;
}

type KeyAt = (k: number) => PoseKey;

/** The root's cubic Hermite between keys i and i + 1 at local parameter u. */
function rootSpline(key: KeyAt, i: number, value: (k: PoseKey) => Vec3, u: number): Vec3 {
  const at = (k: number) => value(key(k));
  const span = key(i + 1).time - key(i).time;
  const m = (k: number) => limitedTangent(key, k, sub(at(k - 1), at(k)), sub(at(k + 1), at(k)), span);
  return hermite(u, at(i), m(i), at(i + 1), m(i + 1)) as Vec3;
}

/**
 * A segment's direction between keys i and i + 1 at local parameter u: the spherical Bézier whose
 * inner controls step a third of each key's tangent along the sphere, the tangents taken in the
 * tangent plane at the key from the logarithms towards its neighbours (the spherical counterpart of
 * {@link rootSpline}'s differences).
 */
function directionSpline(key: KeyAt, i: number, value: (k: PoseKey) => Vec3, axis: (lo: number) => Vec3 | null, u: number): Vec3 {
  const at = (k: number) => value(key(k));
  // The turn from key k towards key k ± 1, when exactly reversed, in the plane the span's
  // neighbouring keys give: away from the key before it, else towards the key after it, else about
  // the span's {@link reversalAxis}, else about a perpendicular of the span's first direction. The
  // same plane serves the span from either end, so both ends' tangents agree on it.
  const plane = (lo: number) => {
    const n = axis(lo);
    return [scale(at(lo - 1), -1), scale(at(lo + 2), -1), ...(n ? [cross(n, at(lo))] : []), anyPerpendicular(at(lo))];
  };
  const towards = (k: number, to: number) => sphereLog(at(k), at(to), plane(Math.min(k, to)));
  const span = key(i + 1).time - key(i).time;
  const m = (k: number) => limitedTangent(key, k, towards(k, k - 1), towards(k, k + 1), span);
  const m0 = m(i);
  const m1 = m(i + 1);
  const q1 = sphereExp(at(i), scale(m0, 1 / 3));
  const q2 = sphereExp(at(i + 1), scale(m1, -1 / 3));
  return sphereBezier(at(i), q1, q2, at(i + 1), u, plane(i));
}

/**
 * One axis for every limb exactly reversed from key `a` to key `b`: the normal of the first two
 * such limbs that are not parallel, or null if there are no two. A rigid part turned right round
 * (a figure turning its back) then turns about this one axis, limb for limb the same way, instead
 * of each limb about a perpendicular of its own, which would tear the part apart.
 */
function reversalAxis(tree: SpanningTree, direction: (k: PoseKey, j: JointId) => Vec3, a: PoseKey, b: PoseKey): Vec3 | null {
  let first: Vec3 | null = null;
  for (const j of tree.order) {
    if (tree.parent[j] < 0) continue;
    const d = direction(a, j);
    if (!areOpposite(d, direction(b, j))) continue;
    if (!first) first = d;
    else {
      const n = cross(first, d);
      if (length(n) > 1e-6) return normalize(n);
    }
  }
  return null;
}

/**
 * The tangent at key k in units of "per span" (value change over the span being sampled): the
 * Catmull–Rom difference (ahead − back) / (t[k+1] − t[k−1]), one-sided at the ends, no longer
 * than three times the slower side's own speed: Fritsch and Carlson's (1980) bound on the size of a
 * monotone cubic's tangents, taken on the vector's length so it does not depend on the axes. It
 * makes the tangent vanish next to an equal key (a pause holds still) and keeps a quick span's
 * speed out of a slow one. Unlike their full scheme it does not flatten every key where a
 * coordinate turns back, so a swing through a key stays smooth there (and may pass it slightly, as
 * any Catmull–Rom does). `back` and `ahead` are the offsets to keys k − 1 and k + 1 (zero past the ends).
 */
function limitedTangent(key: KeyAt, k: number, back: Vec3, ahead: Vec3, span: number): Vec3 {
  const t = key(k).time;
  const hBack = t - key(k - 1).time;
  const hAhead = key(k + 1).time - t;
  const h = hBack + hAhead;
  if (!(h > 0)) return [0, 0, 0];
  const m = scale(sub(ahead, back), span / h);
  let cap = Infinity;
  if (hBack > 0) cap = Math.min(cap, (3 * length(back) * span) / hBack);
  if (hAhead > 0) cap = Math.min(cap, (3 * length(ahead) * span) / hAhead);
  const lm = length(m);
  return lm > cap ? scale(m, cap / lm) : m;
}

/**
 * The timing curve between two keys: a cubic Bézier from (0,0) to (1,1) whose control points sit
 * at 1/3 and 2/3 for no ease (linear timing) and slide onto the key for full ease (zero speed
 * there): the "slow in, slow out" of classical animation. u is time's fraction of the span.
 */
export function easeTiming(u: number, easeOut: number, easeIn: number): number {
  const c1 = (1 - clamp01(easeOut)) / 3;
  const c2 = 1 - (1 - clamp01(easeIn)) / 3;
  const s = 1 - u;
  return 3 * s * s * u * c1 + 3 * s * u * u * c2 + u * u * u;
}

const clamp01 = (x: number) => Math.max(0, Math.min(1, x));
