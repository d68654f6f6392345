import type { Shape } from '../document/objectSchema.ts';

/** A triangle mesh as flat lists: x, y, z per vertex, unit normals likewise, three indices per triangle (counter-clockwise seen from outside). */
export interface TriangleMesh {
  positions: number[];
  normals: number[];
  indices: number[];
}

/** Solid shapes that {@link primitiveMesh} builds. */
export type PrimitiveShape = Extract<Shape, { kind: 'sphere' | 'cylinder' | 'capsule' | 'box' | 'cone' }>;

/** Tessellation: segments around the axis (and half as many rings for spheres and caps). */
export interface PrimitiveDetail {
  radial: number;
}
export const PRIMITIVE_DETAIL_DEFAULTS: PrimitiveDetail = { radial: 24 };

/** Whether a shape is one of the solids {@link primitiveMesh} builds. */
export function isPrimitiveShape(shape: Shape): shape is PrimitiveShape {
  return shape.kind === 'sphere' || shape.kind === 'cylinder' || shape.kind === 'capsule' || shape.kind === 'box' || shape.kind === 'cone';
}

/**
 * The triangle mesh of a solid in its local frame (see the shape schema: centred on the origin,
 * axis along +Y, a cone's apex at +Y). Flat faces get their own vertices so normals stay sharp;
 * the seam of round surfaces repeats a column of vertices, as texture-ready meshes do.
 */
export function primitiveMesh(shape: PrimitiveShape, detail: Partial<PrimitiveDetail> = {}): TriangleMesh {
  const radial = Math.max(3, Math.round(detail.radial ?? PRIMITIVE_DETAIL_DEFAULTS.radial));
  const rings = Math.max(2, Math.round(radial / 2));
  const m: TriangleMesh = { positions: [], normals: [], indices: [] };
  switch (shape.kind) {
    case 'sphere':
      lathe(m, radial, arc(shape.radius, 0, -Math.PI / 2, Math.PI / 2, rings));
      break;
    case 'capsule': {
      const h = shape.length / 2;
      const half = Math.max(1, Math.round(rings / 2));
      lathe(m, radial, [...arc(shape.radius, -h, -Math.PI / 2, 0, half), ...arc(shape.radius, h, 0, Math.PI / 2, half)]);
      break;
    }
    case 'cylinder': {
      const h = shape.length / 2;
      lathe(m, radial, [
        { r: shape.radius, y: -h, nr: 1, ny: 0 },
        { r: shape.radius, y: h, nr: 1, ny: 0 },
      ]);
      disc(m, radial, shape.radius, h, 1);
      disc(m, radial, shape.radius, -h, -1);
      break;
    }
    case 'cone': {
      const h = shape.length / 2;
      // Side normals lean up by the slope: (length, radius) normalised in the (r, y) plane.
      const l = Math.hypot(shape.length, shape.radius);
      const nr = shape.length / l;
      const ny = shape.radius / l;
      lathe(m, radial, [
        { r: shape.radius, y: -h, nr, ny },
        { r: 0, y: h, nr, ny },
      ]);
      disc(m, radial, shape.radius, -h, -1);
      break;
    }
    case 'box':
      box(m, shape.size);
      break;
  }
  return m;
}

interface Profile {
  r: number;
  y: number;
  nr: number;
  ny: number;
}

/** Points on a quarter/half circle of radius r centred at (0, cy), from angle a0 to a1 (0 = equator). */
function arc(r: number, cy: number, a0: number, a1: number, steps: number): Profile[] {
  const out: Profile[] = [];
  for (let i = 0; i <= steps; i++) {
    const a = a0 + ((a1 - a0) * i) / steps;
    // Exactly 0 at the poles (cos(π/2) is 6e-17), so pole triangles are dropped, not left degenerate.
    const c = Math.abs(a) === Math.PI / 2 ? 0 : Math.cos(a);
    out.push({ r: r * c, y: cy + r * Math.sin(a), nr: c, ny: Math.sin(a) });
  }
  return out;
}

/** Sweeps a profile (bottom to top) around +Y. */
function lathe(m: TriangleMesh, radial: number, profile: Profile[]): void {
  const base = m.positions.length / 3;
  for (const p of profile) {
    for (let i = 0; i <= radial; i++) {
      const t = (2 * Math.PI * i) / radial;
      const c = Math.cos(t);
      const s = Math.sin(t);
      m.positions.push(p.r * s, p.y, p.r * c);
      m.normals.push(p.nr * s, p.ny, p.nr * c);
    }
  }
  const row = radial + 1;
  for (let k = 0; k + 1 < profile.length; k++) {
    for (let i = 0; i < radial; i++) {
      const a = base + k * row + i;
      const b = a + row;
      // Skip the degenerate half of quads at a pole (zero radius).
      if (profile[k].r > 0) m.indices.push(a, a + 1, b + 1);
      if (profile[k + 1].r > 0) m.indices.push(a, b + 1, b);
    }
  }
}

/** A flat cap at height y facing +Y (side 1) or −Y (side −1). */
function disc(m: TriangleMesh, radial: number, r: number, y: number, side: 1 | -1): void {
  const centre = m.positions.length / 3;
  m.positions.push(0, y, 0);
  m.normals.push(0, side, 0);
  for (let i = 0; i <= radial; i++) {
    const t = (2 * Math.PI * i) / radial;
    m.positions.push(r * Math.sin(t), y, r * Math.cos(t));
    m.normals.push(0, side, 0);
  }
  for (let i = 0; i < radial; i++) {
    if (side === 1) m.indices.push(centre, centre + 1 + i, centre + 2 + i);
    else m.indices.push(centre, centre + 2 + i, centre + 1 + i);
  }
}

function box(m: TriangleMesh, size: [number, number, number]): void {
  const h = size.map((s) => s / 2);
  // Per face: normal axis and sign; the two in-face axes chosen so (u × v) = normal.
  const faces: [number, 1 | -1, number, number][] = [
    [0, 1, 1, 2],
    [0, -1, 2, 1],
    [1, 1, 2, 0],
    [1, -1, 0, 2],
    [2, 1, 0, 1],
    [2, -1, 1, 0],
  ];
  for (const [axis, sign, u, v] of faces) {
    const base = m.positions.length / 3;
    for (const [su, sv] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
      const p = [0, 0, 0];
      p[axis] = sign * h[axis];
      p[u] = su * h[u];
      p[v] = sv * h[v];
      const n = [0, 0, 0];
      n[axis] = sign;
      m.positions.push(p[0], p[1], p[2]);
      m.normals.push(n[0], n[1], n[2]);
    }
    m.indices.push(base, base + 1, base + 2, base, base + 2, base + 3);
  }
}
