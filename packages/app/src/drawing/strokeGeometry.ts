import type { Stroke, StrokePoint } from '@flipbook3d/core';
import { cutPolyline } from './cutPolyline.ts';
import { strokeBounds, strokeWidth, type Bounds } from './strokeOutline.ts';

/** Squared distance from (px, py) to the segment a-b. */
function segmentDistance2(px: number, py: number, ax: number, ay: number, bx: number, by: number): number {
  const dx = bx - ax;
  const dy = by - ay;
  const len2 = dx * dx + dy * dy;
  const t = len2 > 0 ? Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / len2)) : 0;
  const x = ax + t * dx - px;
  const y = ay + t * dy - py;
  return x * x + y * y;
}

/**
 * Distance from a sheet point to the stroke's drawn edge (0 inside the line), treating the line
 * as the polyline through its points widened by the local pressure width.
 */
export function strokeDistance(stroke: Stroke, x: number, y: number): number {
  const p = stroke.points;
  if (p.length === 1) return Math.max(0, Math.hypot(x - p[0][0], y - p[0][1]) - strokeWidth(stroke.size, p[0][2]) / 2);
  let best = Infinity;
  for (let i = 1; i < p.length; i++) {
    const d = Math.sqrt(segmentDistance2(x, y, p[i - 1][0], p[i - 1][1], p[i][0], p[i][1]));
    const half = strokeWidth(stroke.size, Math.max(p[i - 1][2], p[i][2])) / 2;
    best = Math.min(best, d - half);
  }
  return Math.max(0, best);
}

/** The topmost stroke within `tolerance` sheet pixels of (x, y), or null. */
export function strokeAt(strokes: readonly Stroke[], x: number, y: number, tolerance: number): Stroke | null {
  for (let i = strokes.length - 1; i >= 0; i--) {
    const b = strokeBounds(strokes[i]);
    if (x < b.minX - tolerance || x > b.maxX + tolerance || y < b.minY - tolerance || y > b.maxY + tolerance) continue;
    if (strokeDistance(strokes[i], x, y) <= tolerance) return strokes[i];
  }
  return null;
}

/** Strokes lying entirely inside the rectangle (a rubber-band selection). */
export function strokesInside(strokes: readonly Stroke[], rect: Bounds): Stroke[] {
  return strokes.filter((s) => s.points.every(([x, y]) => x >= rect.minX && x <= rect.maxX && y >= rect.minY && y <= rect.maxY));
}

/**
 * Erases with a round eraser of `radius` swept from `from` to `to`: wherever the swept capsule
 * touches a stroke's line (its segments, not only its samples) the stroke is cut there, and it
 * splits into the pieces that remain (see {@link cutPolyline}). Strokes the eraser does not touch
 * come back as the very same objects (and the same array if nothing changed), so caches and
 * autosave skip them.
 */
export function eraseAlong(
  strokes: Stroke[],
  from: readonly [number, number],
  to: readonly [number, number],
  radius: number,
  newId: () => string,
): Stroke[] {
  const sweep: Bounds = {
    minX: Math.min(from[0], to[0]) - radius,
    minY: Math.min(from[1], to[1]) - radius,
    maxX: Math.max(from[0], to[0]) + radius,
    maxY: Math.max(from[1], to[1]) + radius,
  };
  let changed = false;
  const out: Stroke[] = [];
  for (const s of strokes) {
    const b = strokeBounds(s);
    const pieces =
      b.maxX < sweep.minX || b.minX > sweep.maxX || b.maxY < sweep.minY || b.minY > sweep.maxY ? null : cutPolyline(s.points, from, to, radius);
    if (!pieces) {
      out.push(s);
      continue;
    }
    changed = true;
    pieces.forEach((points, k) => out.push({ ...s, id: k === 0 ? s.id : newId(), points }));
  }
  return changed ? out : strokes;
}

/** Moves the strokes whose ids are in `ids` by (dx, dy) sheet pixels; others are kept as they are. */
export function translateStrokes(strokes: Stroke[], ids: ReadonlySet<string>, dx: number, dy: number): Stroke[] {
  if (!strokes.some((s) => ids.has(s.id))) return strokes;
  const r = (v: number) => Math.round(v * 100) / 100;
  return strokes.map((s) =>
    ids.has(s.id) ? { ...s, points: s.points.map(([x, y, p, t]): StrokePoint => [r(x + dx), r(y + dy), p, t]) } : s,
  );
}
