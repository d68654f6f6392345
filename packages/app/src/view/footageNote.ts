import { aspectRatioOf, type PixelSize, type Reference } from '@flipbook3d/core';

/** Shapes closer than this (a ratio) look the same: 1280×720 and 1920×1080, or 1920×1088. */
const SAME_SHAPE = 0.01;

/**
 * What to tell the animator about footage of `footage` pixels on the drawing camera's `sheet`,
 * or null when both have the same shape: traced over footage of another shape, proportions go
 * wrong unless it keeps its own (and the solver reads that as foreshortening).
 */
export function footageNote(footage: PixelSize, sheet: PixelSize, fit: Reference['fit']): string | null {
  const ratio = aspectRatioOf(footage, sheet);
  if (Math.abs(ratio - 1) < SAME_SHAPE) return null;
  const sizes = `${footage.width}×${footage.height} footage`;
  const shape = '"Sheet to footage" sizes the drawing camera’s image to it.';
  if (fit === 'contain') {
    return `The ${sizes} has another shape than the ${sheet.width}×${sheet.height} sheet: it is shown whole, with bars ${ratio > 1 ? 'at the sides' : 'above and below'}, so it keeps its proportions. ${shape}`;
  }
  const how = ratio > 1 ? `${ratio.toFixed(2)}× wider` : `${(1 / ratio).toFixed(2)}× taller`;
  return `The ${sizes} is stretched to the ${sheet.width}×${sheet.height} sheet: it shows ${how} than it is. Fit "Whole" shows its true shape; ${shape}`;
}
