import { z } from 'zod';
import { describe, expect, it } from 'vitest';
import { fieldError, formatPath, issueMessage } from './issueMessage.ts';

describe('formatPath', () => {
  it('writes identifiers with dots, indices in brackets and other keys quoted', () => {
    expect(formatPath(['frames', 3, 'points', 'knee'])).toBe('frames[3].points.knee');
    expect(formatPath(['frames', 1, 'flips', 'knee>ankle'])).toBe('frames[1].flips["knee>ankle"]');
    expect(formatPath(['points', 'left knee', 0])).toBe('points["left knee"][0]');
    expect(formatPath(['a "b"'])).toBe('["a \\"b\\""]');
    expect(formatPath([0])).toBe('[0]');
  });

  it('names the whole document for an empty path', () => {
    expect(formatPath([])).toBe('(document)');
  });
});

describe('issueMessage with fieldError', () => {
  const schema = z.strictObject({ n: z.number(), s: z.string().min(1), e: z.enum(['a', 'b', 'c']), r: z.number().min(0).optional() });
  const first = (value: unknown) => {
    const r = schema.safeParse(value, { error: fieldError });
    return r.success ? 'ok' : issueMessage(r.error.issues[0]);
  };
  const ok = { n: 1, s: 'x', e: 'a' };

  it('says what was expected and what was found', () => {
    expect(first({ ...ok, n: 'one' })).toBe('n: expected a finite number, got a string ("one")');
    expect(first({ ...ok, n: [1] })).toBe('n: expected a finite number, got an array of 1');
    expect(first({ ...ok, e: 'd' })).toBe('e: expected "a", "b" or "c", got a string ("d")');
    expect(first({ ...ok, s: '' })).toBe('s: expected a non-empty string');
    expect(first({ ...ok, r: -2 })).toBe('r: expected a number >= 0, got -2');
  });

  it('says a missing field is missing', () => {
    expect(first({ s: 'x', e: 'a' })).toBe('n: missing, expected a finite number');
  });

  it('names an unknown field by its own path', () => {
    expect(first({ ...ok, extra: true })).toBe('extra: unknown field');
  });

  it('shortens long strings it quotes', () => {
    expect(first({ ...ok, n: 'x'.repeat(100) })).toBe(`n: expected a finite number, got a string ("${'x'.repeat(24)}…")`);
  });
});
