import type { StrokePoint } from '@flipbook3d/core';

/** A point in sheet pixels. */
export type SheetXY = readonly [number, number];

/**
 * Pieces shorter than this (sheet pixels) are dropped: a cut a hair's breadth from a stroke's
 * end would otherwise leave a dot of full line width behind.
 */
const MIN_PIECE_LENGTH = 0.01;

/**
 * The part of the segment a→b (as fractions s of the way from a to b, clipped to [0, 1]) that
 * lies inside the capsule of `radius` around the segment from→to, or null if none does.
 *
 * The capsule is convex, so its intersection with a line is one interval: the hull of the
 * line's intervals through the two end disks and the rectangle between them.
 */
export function capsuleInterval(a: SheetXY, b: SheetXY, from: SheetXY, to: SheetXY, radius: number): [number, number] | null {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  let lo = Infinity;
  let hi = -Infinity;
  const take = (s0: number, s1: number) => {
    if (s0 > s1) return;
    lo = Math.min(lo, s0);
    hi = Math.max(hi, s1);
  };
  const r2 = radius * radius;
  const dd = dx * dx + dy * dy;
  for (const c of [from, to]) {
    const fx = a[0] - c[0];
    const fy = a[1] - c[1];
    const ff = fx * fx + fy * fy - r2;
    if (dd === 0) {
      if (ff <= 0) take(-Infinity, Infinity);
      continue;
    }
    // |f + s d|² = r²: s² dd + 2 s (f·d) + ff = 0, roots in the cancellation-free form.
    const fd = fx * dx + fy * dy;
    const disc = fd * fd - dd * ff;
    if (disc < 0) continue;
    const q = -(fd + Math.sign(fd || 1) * Math.sqrt(disc));
    const r1 = q / dd;
    const r2nd = q !== 0 ? ff / q : r1;
    take(Math.min(r1, r2nd), Math.max(r1, r2nd));
  }
  const ux = to[0] - from[0];
  const uy = to[1] - from[1];
  const len = Math.hypot(ux, uy);
  if (len > 0) {
    // The rectangle: 0 ≤ (p − from)·û ≤ len and |(p − from)·n̂| ≤ r, each a slab linear in s.
    let s0 = -Infinity;
    let s1 = Infinity;
    const slab = (p0: number, slope: number, min: number, max: number) => {
      if (slope === 0) {
        if (p0 < min || p0 > max) s1 = -Infinity;
        return;
      }
      const t0 = (min - p0) / slope;
      const t1 = (max - p0) / slope;
      s0 = Math.max(s0, Math.min(t0, t1));
      s1 = Math.min(s1, Math.max(t0, t1));
    };
    const ax = a[0] - from[0];
    const ay = a[1] - from[1];
    slab((ax * ux + ay * uy) / len, (dx * ux + dy * uy) / len, 0, len);
    slab((ax * -uy + ay * ux) / len, (dx * -uy + dy * ux) / len, -radius, radius);
    take(s0, s1);
  }
  const s0 = Math.max(0, lo);
  const s1 = Math.min(1, hi);
  return s0 <= s1 ? [s0, s1] : null;
}

/** The stroke point a fraction s of the way from a to b: position, pressure and time interpolated. */
function lerpPoint(a: StrokePoint, b: StrokePoint, s: number): StrokePoint {
  return [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s, a[2] + (b[2] - a[2]) * s, a[3] + (b[3] - a[3]) * s];
}

function polylineLength(points: readonly StrokePoint[]): number {
  let sum = 0;
  for (let i = 1; i < points.length; i++) sum += Math.hypot(points[i][0] - points[i - 1][0], points[i][1] - points[i - 1][1]);
  return sum;
}

/**
 * Cuts a stroke's polyline with a round eraser of `radius` swept from `from` to `to` (a capsule):
 * wherever the capsule touches a segment, that stretch of the segment goes, so a long segment
 * with no sample near the eraser is cut too. Returns the surviving pieces in stroke order, each a
 * stretch of the original polyline whose new end points carry pressure and time interpolated
 * along their segment — or null when the capsule touches nothing (the stroke stays as it is).
 *
 * A single-point stroke (a dot) goes whole when its point is inside the capsule.
 *
 * @example cutPolyline([[0, 0, 0.2, 0], [100, 0, 0.6, 100]], [50, -20], [50, 20], 5)
 *   // → [[[0, 0, 0.2, 0], [45, 0, 0.38, 45]], [[55, 0, 0.42, 55], [100, 0, 0.6, 100]]]
 */
export function cutPolyline(points: readonly StrokePoint[], from: SheetXY, to: SheetXY, radius: number): StrokePoint[][] | null {
  if (points.length === 1) {
    const p = points[0];
    return capsuleInterval([p[0], p[1]], [p[0], p[1]], from, to, radius) ? [] : null;
  }
  const pieces: StrokePoint[][] = [];
  let current: StrokePoint[] | null = null;
  let touched = false;
  for (let i = 1; i < points.length; i++) {
    const a = points[i - 1];
    const b = points[i];
    const cut = capsuleInterval([a[0], a[1]], [b[0], b[1]], from, to, radius);
    if (!cut) {
      (current ??= [a]).push(b);
      continue;
    }
    touched = true;
    const [s0, s1] = cut;
    if (s0 > 0) (current ??= [a]).push(lerpPoint(a, b, s0));
    if (current) pieces.push(current);
    current = s1 < 1 ? [lerpPoint(a, b, s1), b] : null;
  }
  if (!touched) return null;
  if (current) pieces.push(current);
  return pieces.filter((piece) => polylineLength(piece) >= MIN_PIECE_LENGTH);
}
