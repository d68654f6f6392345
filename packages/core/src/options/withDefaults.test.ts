import { describe, expect, it } from 'vitest';
import { withDefaults } from './withDefaults.ts';

describe('withDefaults', () => {
  it('takes each given option over its default, and the default for one given as undefined', () => {
    expect(withDefaults({ fps: 24, scale: 1, name: 'a' }, { fps: undefined, scale: 2 })).toEqual({ fps: 24, scale: 2, name: 'a' });
  });

  it('keeps a null or a zero as given: only undefined means not given', () => {
    expect(withDefaults<{ fps: number | null; scale: number }>({ fps: 24, scale: 1 }, { fps: null, scale: 0 })).toEqual({ fps: null, scale: 0 });
  });
});
