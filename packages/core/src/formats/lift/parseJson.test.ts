import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { jsonSyntaxError, lineColumn, parseJson } from './parseJson.ts';

describe('parseJson', () => {
  it('returns the parsed value of valid JSON', () => {
    expect(parseJson('{"a": [1, 2.5e3, null, true, "x"]}')).toEqual({ ok: true, value: { a: [1, 2500, null, true, 'x'] } });
  });

  it('ignores a leading byte-order mark', () => {
    expect(parseJson('\ufeff[1]')).toEqual({ ok: true, value: [1] });
  });

  it('reads an overflowing number literal as Infinity, for the schema to refuse', () => {
    expect(parseJson('[1e999]')).toEqual({ ok: true, value: [Infinity] });
  });

  const errors: [string, string, string][] = [
    ['a trailing comma in an array', '[1, 2,]', "line 1, column 7: expected a value, got \"]\""],
    ['a missing comma between elements', '{"a": [1\n 2]}', "line 2, column 2: expected ',' or ']' after an array element"],
    ['a single-quoted name', "{'a': 1}", "line 1, column 2: expected a property name in double quotes or '}'"],
    ['an unquoted name after a comma', '{"a": 1, b: 2}', 'line 1, column 10: expected a property name in double quotes'],
    ['a raw newline in a string', '["a\nb"]', 'line 1, column 4: control character in a string (escape it, e.g. \\n)'],
    ['a bad escape', '["\\x41"]', 'line 1, column 3: bad escape in a string'],
    ['a short \\u escape', '["\\u12"]', 'line 1, column 3: bad \\u escape (expected 4 hex digits)'],
    ['NaN', '[NaN]', "line 1, column 2: expected a value, got NaN: JSON has no NaN or Infinity (Python's json.dump writes them unless given allow_nan=False)"],
    ['-Infinity', '{"u": -Infinity}', "line 1, column 7: expected a value, got -Infinity: JSON has no NaN or Infinity (Python's json.dump writes them unless given allow_nan=False)"],
    ['a binary file', '\x7fELF\x02', 'line 1, column 1: expected a value, got U+007F'],
    ['a number with a trailing dot', '[1.]', 'line 1, column 2: malformed number'],
    ['a bare minus', '[-]', 'line 1, column 2: malformed number'],
    ['a second value', '1 2', 'line 1, column 3: unexpected text after the end of the JSON value'],
    ['an unclosed object', '{"a": 1', "line 1, column 8: unexpected end of text (expected ',' or '}' after a property value)"],
    ['a column counted after CRLF lines', '{\r\n"a":\r\n}', 'line 3, column 1: expected a value, got "}"'],
  ];
  it.each(errors)('locates %s', (_, text, where) => {
    expect(parseJson(text)).toEqual({ ok: false, error: `not valid JSON: ${where}` });
  });

  it('locates an error after 100,000 levels of nesting without overflowing the stack', () => {
    const text = '['.repeat(100_000);
    expect(parseJson(text)).toEqual({ ok: false, error: 'not valid JSON: line 1, column 100001: unexpected end of text (expected a value)' });
  });
});

describe('jsonSyntaxError agrees with JSON.parse', () => {
  const accepts = (text: string) => {
    try {
      JSON.parse(text);
      return true;
    } catch {
      return false;
    }
  };

  it('finds no error in any JSON that JSON.stringify writes', () => {
    fc.assert(
      fc.property(fc.json({ maxDepth: 4 }), (text) => {
        expect(jsonSyntaxError(text)).toBeNull();
      }),
      { seed: 7, numRuns: 500 },
    );
  });

  it('finds an error exactly when JSON.parse fails, for spliced JSON', () => {
    const piece = fc.oneof(fc.string({ maxLength: 3 }), fc.constantFrom('"', '\\', ',', ':', '[', ']', '{', '}', '-', '0', '.', 'e', '\n', '\\u00', 'tru'));
    fc.assert(
      fc.property(fc.json({ maxDepth: 3 }), fc.nat(), fc.nat(3), piece, (json, at, cut, insert) => {
        const i = at % (json.length + 1);
        const text = json.slice(0, i) + insert + json.slice(i + cut);
        const found = jsonSyntaxError(text);
        expect(found === null).toBe(accepts(text));
        if (found) expect(found.offset).toBeLessThanOrEqual(text.length);
      }),
      { seed: 1213, numRuns: 2000 },
    );
  });
});

describe('lineColumn', () => {
  it('counts lines and columns from 1', () => {
    expect(lineColumn('ab\ncd\n', 0)).toEqual({ line: 1, column: 1 });
    expect(lineColumn('ab\ncd\n', 2)).toEqual({ line: 1, column: 3 });
    expect(lineColumn('ab\ncd\n', 3)).toEqual({ line: 2, column: 1 });
    expect(lineColumn('ab\ncd\n', 6)).toEqual({ line: 3, column: 1 });
  });
});
