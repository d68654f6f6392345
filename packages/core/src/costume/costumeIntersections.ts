import type { SampledObject, SampledScene } from '../animation/sceneSampler.ts';
import type { SceneMesh, SceneObject } from '../document/objectSchema.ts';
import type { DocumentSkeleton } from '../document/schema.ts';
import { mat4TransformPoint, mat4TransformVector, type Mat4 } from '../math/mat4.ts';
import { add, dot, length, scale, sub, type Vec3 } from '../math/vec3.ts';

/** A capsule: every point within `radius` of the segment p–q. */
export interface Capsule {
  p: Vec3;
  q: Vec3;
  radius: number;
}

/** Two costume pieces that interpenetrate, deepest first in {@link costumeIntersections}' result. */
export interface Intersection {
  a: string;
  b: string;
  /** How far the bounding capsules overlap, metres. */
  depth: number;
}

export interface IntersectionOptions {
  /** Overlaps shallower than this (metres) are not reported. */
  tolerance: number;
  /**
   * Skip pairs meant to touch: pieces on the same segment or on two segments sharing a point
   * (an upper arm and forearm always meet at the elbow), and a piece with its own ancestor or
   * descendant (an eye on a head).
   */
  skipRelated: boolean;
}
export const INTERSECTION_DEFAULTS: IntersectionOptions = { tolerance: 1e-3, skipRelated: true };

/**
 * A capsule containing a solid in its local frame (sphere and capsule exactly; a cylinder or
 * cone is wrapped by the capsule of its radius and length, which bulges past its flat ends by up
 * to a radius; a box or mesh by the capsule along its longest axis whose radius reaches its
 * corners), carried to world space by `world`. A scaled object's radius takes the largest scale
 * across its axis, so the result still contains it. Null for objects that are not solids.
 */
export function boundingCapsule(shape: SceneObject['shape'], world: Mat4, meshes: ReadonlyMap<string, SceneMesh>): Capsule | null {
  const O: Vec3 = [0, 0, 0];
  const X: Vec3 = [1, 0, 0];
  const Y: Vec3 = [0, 1, 0];
  const Z: Vec3 = [0, 0, 1];
  switch (shape.kind) {
    case 'sphere':
      // A sphere's radius must cover the scale along all three axes.
      return toWorld(O, O, shape.radius, [X, Y, Z], world);
    case 'capsule':
    case 'cylinder':
    case 'cone':
      return toWorld(O, scale(Y, shape.length / 2), shape.radius, [X, Z], world);
    case 'box':
      return boxCapsule(O, shape.size.map((s) => s / 2) as Vec3, world);
    case 'mesh': {
      const mesh = meshes.get(shape.mesh);
      if (!mesh || mesh.positions.length < 3) return null;
      const lo: Vec3 = [Infinity, Infinity, Infinity];
      const hi: Vec3 = [-Infinity, -Infinity, -Infinity];
      for (let i = 0; i < mesh.positions.length; i++) {
        lo[i % 3] = Math.min(lo[i % 3], mesh.positions[i]);
        hi[i % 3] = Math.max(hi[i % 3], mesh.positions[i]);
      }
      return boxCapsule(scale(add(lo, hi), 0.5), scale(sub(hi, lo), 0.5), world);
    }
    default:
      return null;
  }
}

function boxCapsule(centre: Vec3, h: Vec3, world: Mat4): Capsule {
  const long = h[0] >= h[1] && h[0] >= h[2] ? 0 : h[1] >= h[2] ? 1 : 2;
  const axes: Vec3[] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  const others = [0, 1, 2].filter((k) => k !== long);
  return toWorld(centre, scale(axes[long], h[long]), Math.hypot(h[others[0]], h[others[1]]), others.map((k) => axes[k]), world);
}

function toWorld(centre: Vec3, half: Vec3, radius: number, radialAxes: Vec3[], world: Mat4): Capsule {
  const grow = Math.max(...radialAxes.map((a) => length(mat4TransformVector(world, a))));
  return { p: mat4TransformPoint(world, sub(centre, half)), q: mat4TransformPoint(world, add(centre, half)), radius: radius * grow };
}

/** Closest distance between segments p1–q1 and p2–q2 (Ericson, Real-Time Collision Detection §5.1.9). */
export function segmentDistance(p1: Vec3, q1: Vec3, p2: Vec3, q2: Vec3): number {
  const d1 = sub(q1, p1);
  const d2 = sub(q2, p2);
  const r = sub(p1, p2);
  const a = dot(d1, d1);
  const e = dot(d2, d2);
  const f = dot(d2, r);
  const clamp = (x: number) => Math.max(0, Math.min(1, x));
  let s: number;
  let t: number;
  if (a <= 1e-30 && e <= 1e-30) return length(r);
  if (a <= 1e-30) {
    s = 0;
    t = clamp(f / e);
  } else {
    const c = dot(d1, r);
    if (e <= 1e-30) {
      t = 0;
      s = clamp(-c / a);
    } else {
      const b = dot(d1, d2);
      const denom = a * e - b * b;
      s = denom > 1e-30 * a * e ? clamp((b * f - c * e) / denom) : 0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = clamp(-c / a);
      } else if (t > 1) {
        t = 1;
        s = clamp((b - c) / a);
      }
    }
  }
  return length(sub(add(p1, scale(d1, s)), add(p2, scale(d2, t))));
}

/**
 * Which visible costume pieces interpenetrate in a sampled frame, judged by bounding capsules
 * ({@link boundingCapsule}). Being bounds, they can report a near miss as a hit (a cylinder's
 * ends, a box's edges) but never miss a real overlap. Pairs meant to touch are skipped by
 * default (see {@link IntersectionOptions.skipRelated}). Deepest overlap first.
 */
export function costumeIntersections(
  scene: SampledScene,
  skeleton: DocumentSkeleton,
  meshes: readonly SceneMesh[],
  options: Partial<IntersectionOptions> = {},
): Intersection[] {
  const opts = { ...INTERSECTION_DEFAULTS, ...options };
  const meshById = new Map(meshes.map((m) => [m.id, m]));
  const segEnds = new Map(skeleton.segments.map((s) => [s.id, [s.a, s.b]]));
  const pieces = scene.objects
    .filter((o) => o.visible)
    .map((o) => ({ o, capsule: boundingCapsule(o.object.shape, o.world, meshById) }))
    .filter((x): x is { o: SampledObject; capsule: Capsule } => x.capsule !== null);
  const segmentOf = (o: SceneObject): string | null => {
    for (let cur: SceneObject | undefined = o, n = 0; cur && n <= scene.objects.length; n++) {
      if (cur.parent?.kind === 'segment') return cur.parent.id;
      cur = cur.parent?.kind === 'object' ? scene.byId.get(cur.parent.id)?.object : undefined;
    }
    return null;
  };
  const ancestors = (o: SceneObject): Set<string> => {
    const out = new Set<string>();
    for (let cur = o, n = 0; cur.parent?.kind === 'object' && n <= scene.objects.length; n++) {
      out.add(cur.parent.id);
      const next = scene.byId.get(cur.parent.id)?.object;
      if (!next) break;
      cur = next;
    }
    return out;
  };
  const related = (a: SceneObject, b: SceneObject): boolean => {
    if (ancestors(a).has(b.id) || ancestors(b).has(a.id)) return true;
    const sa = segmentOf(a);
    const sb = segmentOf(b);
    if (sa === null || sb === null) return false;
    if (sa === sb) return true;
    const ea = segEnds.get(sa) ?? [];
    return (segEnds.get(sb) ?? []).some((p) => ea.includes(p));
  };
  const out: Intersection[] = [];
  for (let i = 0; i < pieces.length; i++) {
    for (let j = i + 1; j < pieces.length; j++) {
      const A = pieces[i];
      const B = pieces[j];
      if (opts.skipRelated && related(A.o.object, B.o.object)) continue;
      const depth = A.capsule.radius + B.capsule.radius - segmentDistance(A.capsule.p, A.capsule.q, B.capsule.p, B.capsule.q);
      if (depth > opts.tolerance) out.push({ a: A.o.object.id, b: B.o.object.id, depth });
    }
  }
  return out.sort((x, y) => y.depth - x.depth);
}
