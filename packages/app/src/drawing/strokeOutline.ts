import { getStroke, type StrokeOptions } from 'perfect-freehand';
import type { Stroke, StrokePoint } from '@flipbook3d/core';

/**
 * perfect-freehand settings for the pencil. `thinning` 0.6 spreads width from 0.4x the stroke's
 * size at zero pressure to 1.6x at full pressure; pressure is the pen's own, never simulated,
 * so what is stored is what is drawn.
 */
export const FREEHAND: StrokeOptions = {
  thinning: 0.6,
  smoothing: 0.5,
  streamline: 0.35,
  simulatePressure: false,
  start: { cap: true },
  end: { cap: true },
};

/**
 * Line width (sheet pixels) perfect-freehand gives a point of `pressure` in a stroke of `size`:
 * its radius is `size * (0.5 - thinning * (0.5 - pressure))`, doubled.
 */
export function strokeWidth(size: number, pressure: number): number {
  return 2 * size * (0.5 - (FREEHAND.thinning ?? 0.5) * (0.5 - pressure));
}

/**
 * The stroke's outline polygon as `[x, y]` pairs. `last` marks a finished stroke (a live one
 * keeps its end open to further points).
 */
export function strokeOutline(stroke: { size: number; points: readonly StrokePoint[] }, last = true): number[][] {
  return getStroke(stroke.points as unknown as number[][], { ...FREEHAND, size: stroke.size, last });
}

/** Axis-aligned bounds in sheet pixels. */
export interface Bounds {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

const boundsCache = new WeakMap<Stroke, Bounds>();

/** A stroke's bounds including its widest line, cached per (immutable) stroke. */
export function strokeBounds(stroke: Stroke): Bounds {
  let b = boundsCache.get(stroke);
  if (b) return b;
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (const [x, y] of stroke.points) {
    if (x < minX) minX = x;
    if (y < minY) minY = y;
    if (x > maxX) maxX = x;
    if (y > maxY) maxY = y;
  }
  const pad = strokeWidth(stroke.size, 1) / 2;
  b = { minX: minX - pad, minY: minY - pad, maxX: maxX + pad, maxY: maxY + pad };
  boundsCache.set(stroke, b);
  return b;
}

/** Whether two bounds overlap. */
export function boundsIntersect(a: Bounds, b: Bounds): boolean {
  return a.minX <= b.maxX && b.minX <= a.maxX && a.minY <= b.maxY && b.minY <= a.maxY;
}
