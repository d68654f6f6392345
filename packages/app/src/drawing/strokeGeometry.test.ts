import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import type { Stroke, StrokePoint } from '@flipbook3d/core';
import { eraseAlong, strokeAt, strokeDistance, strokesInside, translateStrokes } from './strokeGeometry.ts';
import { strokeBounds, strokeOutline, strokeWidth } from './strokeOutline.ts';

/** A horizontal stroke along y from x0 to x1, one point per pixel step `step`. */
function hline(id: string, y: number, x0: number, x1: number, step = 2, pressure = 0.5): Stroke {
  const points: StrokePoint[] = [];
  for (let x = x0; x <= x1; x += step) points.push([x, y, pressure, x - x0]);
  return { id, color: '#000000', size: 10, points };
}

let counter = 0;
const ids = () => `new${counter++}`;

describe('stroke width', () => {
  it('is the stroke size at half pressure and spans 0.4x to 1.6x the size', () => {
    expect(strokeWidth(10, 0.5)).toBeCloseTo(10, 12);
    expect(strokeWidth(10, 0)).toBeCloseTo(4, 12);
    expect(strokeWidth(10, 1)).toBeCloseTo(16, 12);
  });

  it('matches the outline perfect-freehand draws across the middle of a steady stroke', () => {
    for (const pressure of [0.1, 0.5, 0.9]) {
      const outline = strokeOutline(hline('s', 0, 0, 200, 2, pressure));
      const near = outline.filter(([x]) => Math.abs(x - 100) < 3).map(([, y]) => y);
      expect(Math.max(...near) - Math.min(...near)).toBeCloseTo(strokeWidth(10, pressure), 0);
    }
  });
});

describe('stroke outlines', () => {
  it('never produce NaN, whatever the points (one point, repeats, zero pressure)', () => {
    const point = fc.tuple(
      fc.double({ min: -5000, max: 5000, noNaN: true }),
      fc.double({ min: -5000, max: 5000, noNaN: true }),
      fc.double({ min: 0, max: 1, noNaN: true }),
      fc.nat(10_000),
    );
    fc.assert(
      fc.property(fc.array(point, { minLength: 1, maxLength: 40 }), fc.double({ min: 0.5, max: 60, noNaN: true }), (points, size) => {
        const outline = strokeOutline({ size, points: points as StrokePoint[] });
        for (const [x, y] of outline) expect(Number.isFinite(x) && Number.isFinite(y)).toBe(true);
      }),
      { seed: 1991, numRuns: 300 },
    );
  });

  it('give a single dot an outline and bounds around it', () => {
    const dot: Stroke = { id: 'd', color: '#000000', size: 10, points: [[50, 60, 0.5, 0]] };
    expect(strokeOutline(dot).length).toBeGreaterThan(3);
    expect(strokeBounds(dot)).toEqual({ minX: 42, minY: 52, maxX: 58, maxY: 68 });
  });
});

describe('hit testing', () => {
  it('measures distance to the line edge, zero on the line', () => {
    const s = hline('s', 100, 0, 100);
    expect(strokeDistance(s, 50, 100)).toBe(0);
    expect(strokeDistance(s, 50, 120)).toBeCloseTo(20 - strokeWidth(10, 0.5) / 2, 9);
  });

  it('finds the topmost stroke under the pointer, or none', () => {
    const under = hline('under', 100, 0, 100);
    const over = hline('over', 102, 0, 100);
    expect(strokeAt([under, over], 50, 101, 2)?.id).toBe('over');
    expect(strokeAt([under, over], 50, 300, 2)).toBeNull();
  });

  it('selects only strokes wholly inside a rubber band', () => {
    const a = hline('a', 10, 0, 50);
    const b = hline('b', 10, 40, 200);
    expect(strokesInside([a, b], { minX: -1, minY: 0, maxX: 60, maxY: 20 }).map((s) => s.id)).toEqual(['a']);
  });
});

describe('erasing', () => {
  it('splits a stroke where the eraser crosses it, keeping the rest untouched', () => {
    const s = hline('s', 0, 0, 100);
    const other = hline('far', 500, 0, 100);
    const out = eraseAlong([s, other], [50, -20], [50, 20], 5, ids);
    expect(out.length).toBe(3);
    expect(out[0].id).toBe('s');
    expect(Math.max(...out[0].points.map((p) => p[0]))).toBe(45);
    expect(Math.min(...out[1].points.map((p) => p[0]))).toBe(55);
    expect(out[2]).toBe(other);
  });

  it('removes a stroke the eraser covers entirely', () => {
    expect(eraseAlong([hline('s', 0, 0, 10)], [-5, 0], [15, 0], 3, ids)).toEqual([]);
  });

  it('returns the same array when it touches nothing', () => {
    const strokes = [hline('s', 0, 0, 100)];
    expect(eraseAlong(strokes, [0, 50], [100, 50], 5, ids)).toBe(strokes);
  });

  it('cuts a stroke between two far-apart samples where the eraser crosses it', () => {
    const long: Stroke = { id: 'l', color: '#000000', size: 10, points: [[0, 0, 0.5, 0], [300, 0, 0.5, 30]] };
    const out = eraseAlong([long], [150, -30], [150, 30], 10, ids);
    expect(out.map((s) => s.points.map((p) => p[0]))).toEqual([[0, 140], [160, 300]]);
    expect(out[0].id).toBe('l');
    expect(out[1].id).not.toBe('l');
  });
});

describe('moving strokes', () => {
  it('moves only the chosen strokes', () => {
    const a = hline('a', 0, 0, 4);
    const b = hline('b', 10, 0, 4);
    const [ma, mb] = translateStrokes([a, b], new Set(['a']), 3, -2);
    expect(ma.points.map((p) => [p[0], p[1]])).toEqual([[3, -2], [5, -2], [7, -2]]);
    expect(mb).toBe(b);
  });
});
