import type { Ray } from '../camera/camera.ts';
import { quatFromAxisAngle, quatMultiply, quatRotate, type Degrees } from '../math/quat.ts';
import { dot, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { rayPlane } from './mirror.ts';
import type { Plane } from './skeleton.ts';

/**
 * The construction grid, as the document stores it: a `width` x `height` rectangle in its local
 * XY plane, centred on `origin`, rotated by Euler angles `rotation` in degrees in three.js order
 * `'XYZ'` (R = Rx · Ry · Rz), split into `divisions` cells along each side.
 */
export interface ConstructionGrid {
  origin: WorldPoint;
  rotation: [Degrees, Degrees, Degrees];
  width: number;
  height: number;
  divisions: number;
}

/** The grid's world frame: unit width (`u`), height (`v`) and normal directions. */
export interface GridFrame {
  origin: WorldPoint;
  u: Vec3;
  v: Vec3;
  normal: Vec3;
}

const DEG = Math.PI / 180;

/** The grid's orientation as unit vectors (its rotation applied to the world X, Y and Z axes). */
export function gridFrame(grid: ConstructionGrid): GridFrame {
  const [x, y, z] = grid.rotation;
  // Intrinsic XYZ as three.js composes it: R = Rx · Ry · Rz.
  const q = quatMultiply(quatMultiply(quatFromAxisAngle([1, 0, 0], x * DEG), quatFromAxisAngle([0, 1, 0], y * DEG)), quatFromAxisAngle([0, 0, 1], z * DEG));
  return { origin: grid.origin, u: quatRotate(q, [1, 0, 0]), v: quatRotate(q, [0, 1, 0]), normal: quatRotate(q, [0, 0, 1]) };
}

/** The grid's plane (through its origin, along its normal): what plane-lock locks to. */
export function gridPlane(grid: ConstructionGrid): Plane {
  const f = gridFrame(grid);
  return { point: [...f.origin], normal: f.normal };
}

/** World position of grid coordinates `[gu, gv]` (metres from the origin along u and v). */
export function gridToWorld(frame: GridFrame, g: [number, number]): WorldPoint {
  const { origin: o, u, v } = frame;
  return [o[0] + u[0] * g[0] + v[0] * g[1], o[1] + u[1] * g[0] + v[1] * g[1], o[2] + u[2] * g[0] + v[2] * g[1]];
}

/** Grid coordinates `[gu, gv]` of the world point's projection onto the grid plane. */
export function worldToGrid(frame: GridFrame, p: WorldPoint): [number, number] {
  const d = sub(p, frame.origin);
  return [dot(d, frame.u), dot(d, frame.v)];
}

/** Where a ray meets the grid, snapped to the nearest grid intersection. */
export interface GridHit {
  ok: true;
  /** The snapped grid intersection, in world space. */
  point: WorldPoint;
  /** Its grid coordinates in metres from the grid's origin along u and v. */
  grid: [number, number];
  /** Where the ray itself meets the plane, before snapping. */
  raw: WorldPoint;
  /** Ray parameter of `raw` (distance along the unit ray direction). */
  t: number;
}

/** Why a ray has no grid point: it runs along the plane, meets it behind its origin, or misses the rectangle. */
export type GridMiss = { ok: false; reason: 'parallel' | 'behind' | 'outside' };

/**
 * Casts a screen ray onto the grid and snaps the hit to the nearest intersection of the grid's
 * lines (cells are `width / divisions` by `height / divisions`). A ray parallel to the plane (by
 * {@link rayPlane}'s measure) has no hit; so has a ray meeting the plane behind its origin, or one
 * landing more than half a cell outside the rectangle (hits just outside snap onto the edge).
 */
export function pickGrid(grid: ConstructionGrid, ray: Ray, options: { snap?: boolean } = {}): GridHit | GridMiss {
  const frame = gridFrame(grid);
  const hit = rayPlane(ray, { point: frame.origin, normal: frame.normal });
  if (!hit) return { ok: false, reason: 'parallel' };
  const { point: raw, t } = hit;
  if (t < 0) return { ok: false, reason: 'behind' };
  const [gu, gv] = worldToGrid(frame, raw);
  const cu = grid.width / grid.divisions;
  const cv = grid.height / grid.divisions;
  const hw = grid.width / 2;
  const hh = grid.height / 2;
  if (Math.abs(gu) > hw + cu / 2 || Math.abs(gv) > hh + cv / 2) return { ok: false, reason: 'outside' };
  const snapped: [number, number] =
    options.snap === false
      ? [Math.max(-hw, Math.min(hw, gu)), Math.max(-hh, Math.min(hh, gv))]
      : [snapAxis(gu, cu, hw, grid.divisions), snapAxis(gv, cv, hh, grid.divisions)];
  return { ok: true, point: gridToWorld(frame, snapped), grid: snapped, raw, t };
}

/**
 * Nearest grid line to `x` along one axis. Lines sit at `-half + k * cell`, k = 0..divisions,
 * so the rectangle's edges are lines even when `divisions` is odd.
 */
function snapAxis(x: number, cell: number, half: number, divisions: number): number {
  const k = Math.max(0, Math.min(divisions, Math.round((x + half) / cell)));
  // (2k - n) half / n rather than -half + k cell: exact for round sizes (0.4, not 0.40000000000000013).
  return ((2 * k - divisions) * half) / divisions;
}
