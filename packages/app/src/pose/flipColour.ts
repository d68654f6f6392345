import { dot, viewDirectionAt, type CameraFrame, type Flip, type WorldPoint } from '@flipbook3d/core';

/** Hues of the toward/away states: red toward the viewer, purple away (the thesis' colours). */
const HUE: Record<Flip, number> = { toward: 0, away: 278 };

/**
 * How foreshortened segment a-b is in the drawing camera, 0..1: the share of its length that
 * runs along the line of sight (0 lying in the picture, 1 pointing straight at or away from the eye).
 */
export function foreshortening(camera: CameraFrame, a: WorldPoint, b: WorldPoint, length: number): number {
  if (!(length > 0)) return 0;
  const depth = dot([b[0] - a[0], b[1] - a[1], b[2] - a[2]], viewDirectionAt(camera, b));
  return Math.min(1, Math.abs(depth) / length);
}

/**
 * The rubber band's colour for a segment: its state's hue, deep when it lies in the picture plane
 * (where the toward/away choice hardly matters) and brighter the more it is foreshortened (where
 * a wrong choice matters most). Comma syntax, which both canvas and three.js parse.
 */
export function flipColour(flip: Flip, foreshortened: number): string {
  const k = Math.sqrt(Math.min(1, Math.max(0, foreshortened)));
  return `hsl(${HUE[flip]}, ${Math.round(75 + 20 * k)}%, ${Math.round(30 + 32 * k)}%)`;
}
