import type { Stroke, StrokePoint } from '@flipbook3d/core';
import { boundsIntersect, strokeBounds, strokeOutline, type Bounds } from '../drawing/strokeOutline.ts';

const pathCache = new WeakMap<Stroke, Path2D>();

/** A filled outline polygon as a Path2D. */
export function outlinePath(outline: number[][]): Path2D {
  const path = new Path2D();
  if (outline.length === 0) return path;
  path.moveTo(outline[0][0], outline[0][1]);
  // Quadratic curves through edge midpoints: perfect-freehand's recommended smooth rendering.
  for (let i = 1; i < outline.length; i++) {
    const [x0, y0] = outline[i];
    const [x1, y1] = outline[(i + 1) % outline.length];
    path.quadraticCurveTo(x0, y0, (x0 + x1) / 2, (y0 + y1) / 2);
  }
  path.closePath();
  return path;
}

/**
 * The stroke's outline path, computed once per stroke object. Strokes are immutable, so the
 * cache never goes stale, and garbage collection drops entries for strokes no longer referenced
 * by the document or its undo history.
 */
export function strokePath(stroke: Stroke): Path2D {
  let p = pathCache.get(stroke);
  if (!p) {
    p = outlinePath(strokeOutline(stroke));
    pathCache.set(stroke, p);
  }
  return p;
}

/** The path of a stroke still being drawn (not cached: it changes every event). */
export function livePath(size: number, points: readonly StrokePoint[]): Path2D {
  return outlinePath(strokeOutline({ size, points }, false));
}

/**
 * Fills strokes onto `ctx` (already in sheet coordinates), skipping those outside `visible`.
 * `color` overrides each stroke's own colour (onion skins). Returns how many were drawn.
 */
export function fillStrokes(ctx: CanvasRenderingContext2D, strokes: readonly Stroke[], visible: Bounds | null, color?: string): number {
  let drawn = 0;
  for (const s of strokes) {
    if (visible && !boundsIntersect(strokeBounds(s), visible)) continue;
    ctx.fillStyle = color ?? s.color;
    ctx.fill(strokePath(s));
    drawn++;
  }
  return drawn;
}
