import { describe, expect, it } from 'vitest';
import { frameRanges } from './frameRanges.ts';

describe('frameRanges', () => {
  it('writes runs of frames as 1-based ranges, a repeated frame once', () => {
    expect(frameRanges([3, 4, 5, 9])).toBe('4–6, 10');
    expect(frameRanges([0, 2, 2, 3])).toBe('1, 3–4');
    expect(frameRanges([])).toBe('');
  });
});
