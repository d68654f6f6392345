import {
  quatFromBasis,
  quatFromTo,
  quatIdentity,
  quatMultiply,
  quatNearest,
  quatRotate,
  quatConjugate,
  quatFromAxisAngle,
  quatNormalize,
  type Quat,
} from '../math/quat.ts';
import { anyPerpendicular, cross, dot, length, normalize, scale, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import type { JointId, Skeleton } from './skeleton.ts';
import type { SpanningTree } from './spanningTree.ts';

/**
 * Cosines between the parent-carried rest direction and the current direction (about 177.4° and
 * 154°) between which the parent-relative swing hands over to carrying the previous frame.
 */
const NEAR_OPPOSITE_COS = -0.999;
const WELL_CONDITIONED_COS = -0.9;
/** The most a bone's twist may catch up with its parent-relative twist in one frame (15°). */
const MAX_TWIST_STEP = Math.PI / 12;
/** Below this sine between the root's two reference directions they count as collinear. */
const COLLINEAR_SIN = 1e-3;

/**
 * Per frame, per joint: the world rotation taking the joint's rest bone frame to its current one.
 *
 * A point skeleton has no twist, so one is chosen that keeps bones from spinning:
 * - A non-root joint's bone is the tree segment from its parent to it. Its rotation is the
 *   parent's rotation followed by the minimal (swing-only) rotation taking the parent-carried rest
 *   direction onto the current direction — parallel transport down the tree, so a forearm's
 *   twist follows the upper arm's. When that swing nears 180° (the bone folded back on its
 *   parent, where the swing axis is undetermined), the bone's previous twist relative to its
 *   parent is held instead and eased back to the parent-relative twist as the fold opens, at no
 *   more than 15° a frame, so the twist stays continuous in time.
 * - A root's bone frame comes from its first child's direction and the child direction most
 *   spread from it (Gram–Schmidt), which fixes facing as well as lean — a hips root turns when
 *   the legs turn. With one usable child (or collinear children) it is the world-relative swing
 *   of that child's direction, with the same near-180° rule; with none it is the identity.
 *
 * Guarantees: at the rest pose every rotation is the identity; for every non-root joint `j` with a
 * non-zero segment, `rotate(q[j], rest[j] - rest[parent]) ∥ pos[j] - pos[parent]` exactly (up to
 * rounding), whatever the twist; consecutive frames' quaternions share a hemisphere, so linear
 * or spherical interpolation takes the short way. Zero-length segments inherit the parent's
 * rotation. Throws if a frame does not hold one position per joint.
 *
 * @returns `rotations[frame][joint]`, `[x, y, z, w]` unit quaternions.
 */
export function segmentFrames(skeleton: Skeleton, tree: SpanningTree, frames: WorldPoint[][]): Quat[][] {
  const n = skeleton.joints.length;
  const rest = skeleton.joints.map((j) => j.rest);
  const tiny = 1e-9 * restSize(rest);
  const restDir = rest.map((p, j) => (tree.parent[j] >= 0 ? unitOrNull(sub(p, rest[tree.parent[j]]), tiny) : null));
  const rootRefs = tree.roots.map((r) => rootReference(r, tree, rest, tiny));

  const out: Quat[][] = [];
  let prev: Quat[] | null = null;
  frames.forEach((pos, f) => {
    if (pos.length !== n) {
      throw new Error(`segmentFrames: frame ${f} has ${pos.length} positions for ${n} joints`);
    }
    const q: Quat[] = new Array<Quat>(n);
    tree.roots.forEach((r, i) => {
      q[r] = rootFrame(rootRefs[i], pos, r, prev?.[r] ?? null, tiny);
    });
    for (const j of tree.order) {
      const p = tree.parent[j];
      if (p < 0) continue;
      const d = restDir[j];
      const cur = sub(pos[j], pos[p]);
      const prevLocal = prev ? quatMultiply(quatConjugate(prev[p]), prev[j]) : null;
      q[j] = d && length(cur) > tiny ? swing(q[p], d, normalize(cur), prevLocal) : q[p];
    }
    if (prev) for (let j = 0; j < n; j++) q[j] = quatNearest(q[j], prev[j]);
    out.push(q);
    prev = q;
  });
  return out;
}

/**
 * The rotation `ref` followed by the swing carrying `ref`'s image of `restDir` onto `cur` (the
 * parent-relative minimal rotation) — as long as that is well conditioned and continuous with
 * the previous frame. `prevLocal` is the previous frame's rotation relative to the previous `ref`.
 * Holding it (carried along with `ref` and swung onto `cur`) gives a second candidate; the two
 * differ only by a twist about `cur`. Near a half-turn swing (cosine below ~-0.9, i.e. past
 * ~154°) the parent-relative twist is ill-conditioned, so only a share w of the gap is closed per
 * frame, w easing from 1 at ~154° to 0 at ~177°; and no frame closes more than
 * {@link MAX_TWIST_STEP}, so a twist the minimal rotation would flip in one frame unwinds over a
 * few instead.
 */
function swing(ref: Quat, restDir: Vec3, cur: Vec3, prevLocal: Quat | null): Quat {
  const d = quatRotate(ref, restDir);
  const relative = quatMultiply(quatFromTo(d, cur, anyPerpendicular(d)), ref);
  if (!prevLocal) return relative;
  const held = quatMultiply(ref, prevLocal);
  const dHeld = quatRotate(held, restDir);
  const carried = quatMultiply(quatFromTo(dHeld, cur, anyPerpendicular(dHeld)), held);
  // relative = twist(gap) · carried, a rotation about cur.
  const diff = quatMultiply(relative, quatConjugate(carried));
  let gap = 2 * Math.atan2(dot([diff[0], diff[1], diff[2]], cur), diff[3]);
  if (gap > Math.PI) gap -= 2 * Math.PI;
  if (gap < -Math.PI) gap += 2 * Math.PI;
  const t = Math.min(1, Math.max(0, (dot(d, cur) - NEAR_OPPOSITE_COS) / (WELL_CONDITIONED_COS - NEAR_OPPOSITE_COS)));
  const w = t * t * (3 - 2 * t);
  const step = Math.max(-MAX_TWIST_STEP, Math.min(MAX_TWIST_STEP, w * gap));
  if (step === gap) return relative;
  return quatNormalize(quatMultiply(quatFromAxisAngle(cur, step), carried));
}

/** Which children define a root's frame, with their rest directions. */
interface RootReference {
  primary: { joint: JointId; rest: Vec3 } | null;
  secondary: { joint: JointId; rest: Vec3; basis: Quat } | null;
}

function rootReference(root: JointId, tree: SpanningTree, rest: WorldPoint[], tiny: number): RootReference {
  const usable = tree.children[root]
    .map((c) => ({ joint: c, rest: unitOrNull(sub(rest[c], rest[root]), tiny) }))
    .filter((c): c is { joint: JointId; rest: Vec3 } => c.rest !== null);
  if (usable.length === 0) return { primary: null, secondary: null };
  const primary = usable[0];
  let best: { joint: JointId; rest: Vec3 } | null = null;
  let bestSin = COLLINEAR_SIN;
  for (const c of usable.slice(1)) {
    const s = length(cross(primary.rest, c.rest));
    if (s > bestSin) {
      bestSin = s;
      best = c;
    }
  }
  const basis = best && gramSchmidt(primary.rest, best.rest);
  return { primary, secondary: best && basis ? { ...best, basis } : null };
}

function rootFrame(ref: RootReference, pos: WorldPoint[], root: JointId, prev: Quat | null, tiny: number): Quat {
  if (!ref.primary) return quatIdentity();
  const a = sub(pos[ref.primary.joint], pos[root]);
  if (length(a) <= tiny) return prev ?? quatIdentity();
  if (ref.secondary) {
    const b = sub(pos[ref.secondary.joint], pos[root]);
    const basis = gramSchmidt(a, b);
    if (basis) return quatMultiply(basis, quatConjugate(ref.secondary.basis));
  }
  return swing(quatIdentity(), ref.primary.rest, normalize(a), prev);
}

/** The rotation whose x axis is along `a` and whose xy plane holds `b`; null if they are collinear. */
function gramSchmidt(a: Vec3, b: Vec3): Quat | null {
  const e1 = normalize(a);
  const bu = normalize(b);
  const perp = sub(bu, scale(e1, dot(bu, e1)));
  if (length(perp) < COLLINEAR_SIN) return null;
  const e2 = normalize(perp);
  return quatFromBasis(e1, e2, cross(e1, e2));
}

function unitOrNull(v: Vec3, tiny: number): Vec3 | null {
  return length(v) > tiny ? normalize(v) : null;
}

/** The rest pose's bounding-box diagonal, the scale for "too short to have a direction". */
function restSize(rest: WorldPoint[]): number {
  if (rest.length === 0) return 0;
  const lo = [...rest[0]];
  const hi = [...rest[0]];
  for (const p of rest) {
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], p[k]);
      hi[k] = Math.max(hi[k], p[k]);
    }
  }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}
