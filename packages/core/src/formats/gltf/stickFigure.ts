import { add, anyPerpendicular, cross, direction, dot, length, scale, sub, type Vec3, type WorldPoint } from '../../math/vec3.ts';
import type { JointId, Skeleton } from '../../skeleton/skeleton.ts';
import type { SpanningTree } from '../../skeleton/spanningTree.ts';

/**
 * A triangle mesh bound rigidly (weight 1) to one joint's bone, in rest-pose world coordinates
 * (scene units). A non-root joint's bone is the segment from its tree parent to it, so a mesh
 * for segment p→c is bound to `c`; a mesh bound to the root follows the root's frame.
 */
export interface RigidMesh {
  name: string;
  joint: JointId;
  /** x, y, z per vertex. */
  positions: number[];
  /** Unit normals, x, y, z per vertex; optional. */
  normals?: number[];
  /** Three vertex indices per triangle. */
  indices: number[];
  /** Linear RGBA base colour, 0..1; default a light grey. */
  color?: [number, number, number, number];
}

/**
 * A square-section box along every tree segment (bound to the segment's child joint) and a cube
 * at each root: enough geometry to see the rig move and to give the skin a mesh to deform.
 * Zero-length segments get no box. `width` is the box side in scene units.
 */
export function stickFigure(skeleton: Skeleton, tree: SpanningTree, width: number): RigidMesh[] {
  const rest = skeleton.joints.map((j) => j.rest);
  const out: RigidMesh[] = [];
  for (const r of tree.roots) {
    out.push(box(`${skeleton.joints[r].name} (root)`, r, add(rest[r], [0, -width, 0]), add(rest[r], [0, width, 0]), 2 * width));
  }
  for (const j of tree.order) {
    const p = tree.parent[j];
    if (p < 0 || length(sub(rest[j], rest[p])) === 0) continue;
    out.push(box(`${skeleton.joints[p].name}>${skeleton.joints[j].name}`, j, rest[p], rest[j], width));
  }
  return out;
}

/** A box of square section `width` from `a` to `b`: 24 vertices (flat-shaded faces), 12 triangles. */
function box(name: string, joint: JointId, a: WorldPoint, b: WorldPoint, width: number): RigidMesh {
  const u = direction(a, b);
  const v = anyPerpendicular(u);
  const w = cross(u, v);
  const h = width / 2;
  const corner = (end: WorldPoint, sv: number, sw: number): Vec3 => add(end, add(scale(v, sv * h), scale(w, sw * h)));
  const positions: number[] = [];
  const normals: number[] = [];
  const indices: number[] = [];
  // Each face: four corners in order around it and its outward normal; triangles are wound
  // counter-clockwise seen from outside (glTF's front face), whichever way the corners run.
  const face = (corners: Vec3[], n: Vec3) => {
    const base = positions.length / 3;
    for (const c of corners) {
      positions.push(...c);
      normals.push(...n);
    }
    const facing = dot(cross(sub(corners[1], corners[0]), sub(corners[2], corners[0])), n);
    if (facing > 0) indices.push(base, base + 1, base + 2, base, base + 2, base + 3);
    else indices.push(base, base + 2, base + 1, base, base + 3, base + 2);
  };
  const neg = (x: Vec3): Vec3 => scale(x, -1);
  face([corner(a, 1, -1), corner(b, 1, -1), corner(b, 1, 1), corner(a, 1, 1)], v);
  face([corner(a, -1, 1), corner(b, -1, 1), corner(b, -1, -1), corner(a, -1, -1)], neg(v));
  face([corner(a, 1, 1), corner(b, 1, 1), corner(b, -1, 1), corner(a, -1, 1)], w);
  face([corner(a, -1, -1), corner(b, -1, -1), corner(b, 1, -1), corner(a, 1, -1)], neg(w));
  face([corner(b, 1, 1), corner(b, 1, -1), corner(b, -1, -1), corner(b, -1, 1)], u);
  face([corner(a, 1, 1), corner(a, -1, 1), corner(a, -1, -1), corner(a, 1, -1)], neg(u));
  return { name, joint, positions, normals, indices };
}
