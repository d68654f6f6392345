import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import type { StrokePoint } from '@flipbook3d/core';
import { capsuleInterval, cutPolyline, type SheetXY } from './cutPolyline.ts';

/** Distance from p to the segment a-b (the test's own, independent of the module). */
function pointSegment(p: SheetXY, a: SheetXY, b: SheetXY): number {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  const len2 = dx * dx + dy * dy;
  const t = len2 > 0 ? Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2)) : 0;
  return Math.hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
}

/** Whether the segments p-q and r-s cross (proper crossings; touching is covered by the distances). */
function crosses(p: SheetXY, q: SheetXY, r: SheetXY, s: SheetXY): boolean {
  const side = (a: SheetXY, b: SheetXY, c: SheetXY) => Math.sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  return side(p, q, r) * side(p, q, s) < 0 && side(r, s, p) * side(r, s, q) < 0;
}

/** Distance between two segments: 0 if they cross, else the least end-to-segment distance. */
function segmentSegment(p: SheetXY, q: SheetXY, r: SheetXY, s: SheetXY): number {
  if (crosses(p, q, r, s)) return 0;
  return Math.min(pointSegment(p, r, s), pointSegment(q, r, s), pointSegment(r, p, q), pointSegment(s, p, q));
}

const xy = (p: StrokePoint): SheetXY => [p[0], p[1]];

/** The point at polyline parameter u (segment index + fraction), everything interpolated. */
function at(points: readonly StrokePoint[], u: number): StrokePoint {
  const i = Math.min(points.length - 2, Math.floor(u));
  const s = u - i;
  const a = points[i];
  const b = points[i + 1];
  return [0, 1, 2, 3].map((k) => a[k] + (b[k] - a[k]) * s) as StrokePoint;
}

/** Every polyline parameter ≥ `after` at which `p` lies on the polyline, in increasing order. */
function locate(points: readonly StrokePoint[], p: StrokePoint, after: number): number[] {
  const found: number[] = [];
  for (let i = Math.max(0, Math.floor(after)); i < points.length - 1; i++) {
    const a = points[i];
    const b = points[i + 1];
    const dx = b[0] - a[0];
    const dy = b[1] - a[1];
    const len2 = dx * dx + dy * dy;
    const s = len2 > 0 ? Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2)) : 0;
    if (i + s >= after - 1e-9 && pointSegment(xy(p), xy(a), xy(b)) < 1e-6) found.push(i + s);
  }
  return found;
}

const same = (a: readonly StrokePoint[], b: readonly StrokePoint[]) =>
  a.length === b.length && a.every((p, k) => p.every((c, j) => Math.abs(c - b[k][j]) < 1e-6));

/** The stretch of the polyline from parameter u to v: interpolated ends, original vertices between. */
function stretch(points: readonly StrokePoint[], u: number, v: number): StrokePoint[] {
  const out = [at(points, u)];
  for (let k = Math.floor(u) + 1; k < v; k++) if (k > u) out.push(points[k]);
  out.push(at(points, v));
  return out;
}

const coordinate = fc.double({ min: 0, max: 200, noNaN: true });
const strokePoints = fc
  .array(fc.tuple(coordinate, coordinate, fc.double({ min: 0, max: 1, noNaN: true })), { minLength: 2, maxLength: 25 })
  .map((pts) => pts.map(([x, y, p], i): StrokePoint => [x, y, p, i * 10]));
const eraser = fc.record({
  from: fc.tuple(coordinate, coordinate),
  to: fc.tuple(coordinate, coordinate),
  radius: fc.double({ min: 0.5, max: 40, noNaN: true }),
});

describe('the capsule around an eraser move', () => {
  it('meets a segment crossing it square-on in exactly its width', () => {
    expect(capsuleInterval([0, 0], [100, 0], [50, -20], [50, 20], 5)).toEqual([0.45, 0.55]);
  });

  it('meets a segment along its axis from one rounded end to the other', () => {
    const [s0, s1] = capsuleInterval([0, 0], [100, 0], [30, 0], [60, 0], 10)!;
    expect(s0).toBeCloseTo(0.2, 12);
    expect(s1).toBeCloseTo(0.7, 12);
  });

  it('meets a segment passing a rounded end at its chord there', () => {
    // The eraser sat still at (50, 3) with radius 5: the line y = 0 is inside for |x - 50| ≤ 4.
    const [s0, s1] = capsuleInterval([0, 0], [100, 0], [50, 3], [50, 3], 5)!;
    expect(s0).toBeCloseTo(0.46, 12);
    expect(s1).toBeCloseTo(0.54, 12);
  });

  it('misses a segment that passes outside it, and one that stops short', () => {
    expect(capsuleInterval([0, 0], [100, 0], [50, 6], [80, 6], 5)).toBeNull();
    expect(capsuleInterval([0, 0], [40, 0], [50, -20], [50, 20], 5)).toBeNull();
  });

  it('covers the whole of a zero-length segment inside it, and nothing of one outside', () => {
    expect(capsuleInterval([10, 10], [10, 10], [0, 10], [20, 10], 1)).toEqual([0, 1]);
    expect(capsuleInterval([10, 30], [10, 30], [0, 10], [20, 10], 1)).toBeNull();
  });
});

describe('cutting a stroke with the eraser', () => {
  it('cuts a long two-sample stroke where the eraser crosses its middle, interpolating pressure and time', () => {
    const stroke: StrokePoint[] = [
      [0, 0, 0.2, 0],
      [100, 0, 0.6, 100],
    ];
    const pieces = cutPolyline(stroke, [50, -20], [50, 20], 5)!;
    expect(pieces.length).toBe(2);
    const [left, right] = pieces;
    expect(left[0]).toEqual([0, 0, 0.2, 0]);
    expect(left[1][0]).toBeCloseTo(45, 12);
    expect(left[1][2]).toBeCloseTo(0.38, 12);
    expect(left[1][3]).toBeCloseTo(45, 12);
    expect(right[0][0]).toBeCloseTo(55, 12);
    expect(right[0][2]).toBeCloseTo(0.42, 12);
    expect(right[0][3]).toBeCloseTo(55, 12);
    expect(right[1]).toEqual([100, 0, 0.6, 100]);
  });

  it('leaves a stroke it does not touch alone (null)', () => {
    expect(cutPolyline([[0, 0, 0.5, 0], [100, 0, 0.5, 10]], [0, 50], [100, 50], 5)).toBeNull();
  });

  it('removes a dot under the eraser and keeps one beside it', () => {
    expect(cutPolyline([[10, 10, 0.5, 0]], [0, 10], [20, 10], 2)).toEqual([]);
    expect(cutPolyline([[10, 20, 0.5, 0]], [0, 10], [20, 10], 2)).toBeNull();
  });

  it('trims the end of a stroke the eraser covers, and removes a stroke it covers wholly', () => {
    const pieces = cutPolyline([[0, 0, 0.5, 0], [50, 0, 0.5, 50], [100, 0, 0.5, 100]], [90, 0], [120, 0], 5)!;
    expect(pieces.length).toBe(1);
    expect(pieces[0].length).toBe(3);
    expect(pieces[0][2][0]).toBeCloseTo(85, 12);
    expect(cutPolyline([[0, 0, 0.5, 0], [10, 0, 0.5, 10]], [-5, 0], [15, 0], 3)).toEqual([]);
  });

  it('leaves no surviving segment inside the swept eraser', () => {
    fc.assert(
      fc.property(strokePoints, eraser, (points, { from, to, radius }) => {
        for (const piece of cutPolyline(points, from, to, radius) ?? [points]) {
          for (let i = 1; i < piece.length; i++) {
            expect(segmentSegment(xy(piece[i - 1]), xy(piece[i]), from, to)).toBeGreaterThanOrEqual(radius - 1e-6);
          }
        }
      }),
      { seed: 4, numRuns: 500 },
    );
  });

  it('keeps each piece a stretch of the original, in order, and removes only what the eraser touches', () => {
    fc.assert(
      fc.property(strokePoints, eraser, (points, { from, to, radius }) => {
        const pieces = cutPolyline(points, from, to, radius);
        if (!pieces) return;
        // Slivers under a hundredth of a pixel are dropped, so that much may go beyond the rim.
        const inside = (u: number) => expect(pointSegment(xy(at(points, u)), from, to)).toBeLessThanOrEqual(radius + 0.01 + 1e-6);
        let end = 0;
        for (const piece of pieces) {
          // Where on the original the piece runs (a stroke may double back over itself, so every
          // place its ends lie is tried, earliest first).
          const found = locate(points, piece[0], end)
            .flatMap((u) => locate(points, piece.at(-1)!, u).map((v) => [u, v]))
            .find(([u, v]) => same(piece, stretch(points, u, v)));
          expect(found, 'a piece is not a stretch of the original after the previous piece').toBeDefined();
          const [u, v] = found!;
          // What lies between the previous piece and this one was inside the eraser (the capsule
          // is convex, so its ends and the vertices between are enough).
          if (u > end) {
            inside(end);
            for (let k = Math.floor(end) + 1; k < u; k++) inside(k);
            inside(u);
          }
          end = v;
        }
        const last = points.length - 1;
        if (end < last) {
          inside(end);
          for (let k = Math.floor(end) + 1; k <= last; k++) inside(k);
        }
      }),
      { seed: 1991, numRuns: 500 },
    );
  });
});
