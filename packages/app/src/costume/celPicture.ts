import { hexToRgb, rgbToHex, type SampledCel } from '@flipbook3d/core';
import { fillStrokes } from '../view/strokePaths.ts';

/** Longest side of a cel's picture in pixels: sharp on a 1080p render, bounded on a big sheet. */
const MAX_SIDE = 2048;

/**
 * Fills a cel's strokes (its layer of the drawing on show) onto `ctx`, which maps the cel's
 * rectangle to `width` x `height` units with +y down — the same perfect-freehand outlines the
 * light table draws. `tint` (sRGB 0..1) multiplies each stroke's own colour, as the 3D
 * material's colour multiplies the texture.
 */
export function fillCel(ctx: CanvasRenderingContext2D, cel: SampledCel, width: number, height: number, tint: readonly number[] | null = null): void {
  ctx.save();
  ctx.scale(width / cel.sheet.width, height / cel.sheet.height);
  for (const s of cel.strokes) fillStrokes(ctx, [s], null, tint ? tinted(s.color, tint) : undefined);
  ctx.restore();
}

/**
 * Paints a cel onto `canvas` (resized to the sheet's aspect, at most {@link MAX_SIDE} pixels a
 * side): its strokes in their own colours on a transparent ground, for a texture or a PNG.
 */
export function paintCel(canvas: HTMLCanvasElement, cel: SampledCel): void {
  const k = Math.min(1, MAX_SIDE / Math.max(cel.sheet.width, cel.sheet.height));
  const w = Math.max(1, Math.round(cel.sheet.width * k));
  const h = Math.max(1, Math.round(cel.sheet.height * k));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  const ctx = canvas.getContext('2d')!;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, w, h);
  fillCel(ctx, cel, w, h);
}

function tinted(hex: string, tint: readonly number[]): string {
  const c = hexToRgb(hex);
  return rgbToHex([c[0] * tint[0], c[1] * tint[1], c[2] * tint[2]]);
}
