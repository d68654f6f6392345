import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { BvhTokenizer, MAX_MAGNITUDE } from './bvhTokenizer.ts';

const readNumber = (text: string): number | undefined => new BvhTokenizer(text).number();

describe('BvhTokenizer.number', () => {
  it('reads the forms BVH writers use', () => {
    expect(readNumber('0.000000')).toBe(0);
    expect(Object.is(readNumber('-0.000000'), -0)).toBe(true);
    expect(readNumber('105.214226')).toBe(105.214226);
    expect(readNumber('-2.1e-05')).toBe(-2.1e-5);
    expect(readNumber('+5')).toBe(5);
    expect(readNumber('.5')).toBe(0.5);
    expect(readNumber('5.')).toBe(5);
    expect(readNumber('1E3 ')).toBe(1000);
  });

  it('refuses words that are not one finite number, leaving the cursor where it was', () => {
    for (const bad of ['NaN', 'Infinity', '-inf', '1e400', '-1e400', '2e15', 'abc', '1.2.3', '12abc', '0x10', '-', '.', '1e', '1e+', '']) {
      const tok = new BvhTokenizer(bad);
      expect(tok.number(), bad).toBeUndefined();
      expect(tok.pos).toBe(0);
    }
  });

  it('gives exactly what Number() gives for any decimal text', () => {
    const digits = fc.stringMatching(/^[0-9]{1,20}$/);
    const decimal = fc
      .tuple(fc.constantFrom('', '-', '+'), digits, fc.option(fc.stringMatching(/^[0-9]{0,20}$/)), fc.option(fc.integer({ min: -330, max: 330 })))
      .map(([sign, int, frac, exp]) => `${sign}${int}${frac === null ? '' : `.${frac}`}${exp === null ? '' : `e${exp}`}`);
    fc.assert(
      fc.property(decimal, (text) => {
        const expected = Number(text);
        expect(readNumber(text)).toBe(Math.abs(expected) <= MAX_MAGNITUDE ? expected : undefined);
      }),
      { seed: 20261213, numRuns: 3000 },
    );
  });

  it('gives exactly what Number() gives for any double printed by JavaScript', () => {
    fc.assert(
      fc.property(fc.double({ noNaN: true, min: -MAX_MAGNITUDE, max: MAX_MAGNITUDE }), (x) => {
        expect(readNumber(String(x))).toBe(Number(String(x)));
      }),
      { seed: 7, numRuns: 3000 },
    );
  });

  it('reads a motion row exactly as Number() reads each word, stopping at the line end', () => {
    const word = fc.oneof(
      fc.double({ noNaN: true, min: -MAX_MAGNITUDE, max: MAX_MAGNITUDE }).map(String),
      fc.tuple(fc.boolean(), fc.nat(), fc.stringMatching(/^[0-9]{0,12}$/)).map(([neg, i, f]) => `${neg ? '-' : ''}${i}.${f}`),
    );
    const gap = fc.stringMatching(/^[ \t]{1,3}$/);
    fc.assert(
      fc.property(fc.array(fc.tuple(word, gap), { minLength: 1, maxLength: 30 }), fc.constantFrom('\n', '\r\n', '\r'), (cells, end) => {
        const text = cells.map(([w, g]) => w + g).join('') + end + '7';
        const out = new Float64Array(cells.length + 1);
        const tok = new BvhTokenizer(text);
        expect(tok.row(out, 1, cells.length + 1)).toBe(cells.length);
        expect(Array.from(out.subarray(1))).toEqual(cells.map(([w]) => Number(w)));
        expect(tok.atLineEnd).toBe(true);
      }),
      { seed: 5, numRuns: 500 },
    );
  });

  it('stops a motion row at the first word that is not a number', () => {
    const tok = new BvhTokenizer('1.5 -2 3e2 x4 5');
    const out = new Float64Array(5);
    expect(tok.row(out, 0, 5)).toBe(3);
    expect(Array.from(out.subarray(0, 3))).toEqual([1.5, -2, 300]);
    expect(tok.rawWord()).toBe('x4');
  });

  it('counts CRLF, LF and a lone CR as one line each', () => {
    const tok = new BvhTokenizer('a\r\nb\nc\rd');
    expect([tok.word(), tok.word(), tok.word(), tok.word()]).toEqual(['a', 'b', 'c', 'd']);
    expect(tok.line).toBe(4);
  });
});
