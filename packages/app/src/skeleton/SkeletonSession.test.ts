import { describe, expect, it } from 'vitest';
import { lensFovY, SkeletonSession } from './SkeletonSession.ts';

describe('the skeleton session', () => {
  it('gives a lens its vertical field of view on a 36 x 24 mm frame', () => {
    // A "normal" 50 mm lens sees 26.99 degrees vertically; a 24 mm wide angle 53.13.
    expect(lensFovY(50)).toBeCloseTo(26.9915, 4);
    expect(lensFovY(24)).toBeCloseTo(53.1301, 4);
  });

  it('notifies only the fields that changed', () => {
    const s = new SkeletonSession();
    const seen: string[][] = [];
    s.subscribe((_, changed) => seen.push([...changed]));
    s.set({ mode: 'draw', layout: '2' });
    s.set({ layout: '2' });
    expect(seen).toEqual([['layout']]);
  });
});
