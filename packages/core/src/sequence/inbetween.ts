import { hermite } from '../math/hermite.ts';
import { normalize, type Vec3, type WorldPoint } from '../math/vec3.ts';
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
}

/** Prepares a skeleton for inbetweening, walked from `root` (default: the most central joint). */
export function inbetweenRig(skeleton: Skeleton, root?: JointId): InbetweenRig {
  return { skeleton, tree: spanningTree(skeleton, root) };
}

/**
 * The pose at `time` between posed keys (the thesis' splines through the joint nodes), with every
 * segment length exact: each part's root follows a Catmull–Rom spline through its key positions,
 * and every segment's direction a Catmull–Rom spline through its key directions, renormalised and
 * hung from its parent at its rest length. Time between two keys is warped by their eases (a cubic
 * Bézier timing curve); a `hold` key keeps its pose until the next. Before the first key and after
 * the last, the nearest key's pose.
 *
 * Assumes `keys` sorted by time, each with a position for every joint, and the key poses keeping
 * the skeleton's lengths (they come from the solver).
 */
export function sampleInbetween(rig: InbetweenRig, keys: PoseKey[], time: number): WorldPoint[] {
  if (keys.length === 0) throw new Error('sampleInbetween: no keys');
  const copy = (k: PoseKey) => k.positions.map((p): WorldPoint => [p[0], p[1], p[2]]);
  const span = keySpan(keys, time);
  if ('at' in span) return copy(keys[span.at]);
  const i = span.from;
  const a = keys[i];
  const b = keys[i + 1];
  if (a.hold) return copy(a);
  const u = easeTiming(span.fraction, a.easeOut ?? 0, b.easeIn ?? 0);
  const k0 = keys[Math.max(0, i - 1)];
  const k3 = keys[Math.min(keys.length - 1, i + 2)];
  const { tree, skeleton } = rig;
  const out: WorldPoint[] = new Array(skeleton.joints.length);
  for (const j of tree.order) {
    const p = tree.parent[j];
    if (p < 0) {
      out[j] = catmullRom(k0, a, b, k3, (k) => k.positions[j], u);
      continue;
    }
    const dir = (k: PoseKey): Vec3 => normalize([k.positions[j][0] - k.positions[p][0], k.positions[j][1] - k.positions[p][1], k.positions[j][2] - k.positions[p][2]]);
    const d = normalize(catmullRom(k0, a, b, k3, dir, u));
    const L = skeleton.segments[tree.parentSegment[j]].length;
    out[j] = [out[p][0] + L * d[0], out[p][1] + L * d[1], out[p][2] + L * d[2]];
  }
  return out;
}

/**
 * Catmull–Rom interpolation between keys `a` and `b` at local parameter u, with tangents from the
 * neighbouring keys scaled for non-uniform key spacing (finite differences in time), so a key
 * twice as far away does not make the motion overshoot.
 */
function catmullRom(k0: PoseKey, a: PoseKey, b: PoseKey, k3: PoseKey, value: (k: PoseKey) => Vec3, u: number): Vec3 {
  const p0 = value(k0);
  const p1 = value(a);
  const p2 = value(b);
  const p3 = value(k3);
  const span = b.time - a.time;
  // Tangents in units of "per span": (p2 - p0) / (t2 - t0) * span, one-sided at the ends.
  const m1 = tangent(p0, p2, k0.time, b.time, span);
  const m2 = tangent(p1, p3, a.time, k3.time, span);
  return hermite(u, p1, m1, p2, m2) as Vec3;
}

function tangent(from: Vec3, to: Vec3, t0: number, t1: number, span: number): Vec3 {
  const dt = t1 - t0;
  return dt > 0 ? [((to[0] - from[0]) / dt) * span, ((to[1] - from[1]) / dt) * span, ((to[2] - from[2]) / dt) * span] : [0, 0, 0];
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
