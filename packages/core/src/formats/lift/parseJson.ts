/** A parse outcome: the value, or a user-facing message naming where the input went wrong. */
export type ParseResult<T> = { ok: true; value: T } | { ok: false; error: string };

/**
 * `JSON.parse` that never throws and, on a syntax error, says where: `not valid JSON: line 3,
 * column 14: expected ',' or '}' after a property value`. V8's own messages only sometimes carry
 * a position, so a failed parse is rescanned by {@link jsonSyntaxError} to find it. A leading
 * byte-order mark is ignored, as editors on Windows add one.
 */
export function parseJson(text: string): ParseResult<unknown> {
  const body = text.charCodeAt(0) === 0xfeff ? text.slice(1) : text;
  try {
    return { ok: true, value: JSON.parse(body) };
  } catch (e) {
    const found = jsonSyntaxError(body);
    if (!found) return { ok: false, error: `not valid JSON: ${e instanceof Error ? e.message : String(e)}` };
    const { line, column } = lineColumn(body, found.offset);
    return { ok: false, error: `not valid JSON: line ${line}, column ${column}: ${found.message}` };
  }
}

/** 1-based line and column (in UTF-16 code units) of an offset into `text`. */
export function lineColumn(text: string, offset: number): { line: number; column: number } {
  let line = 1;
  let lineStart = 0;
  for (let i = text.indexOf('\n'); i !== -1 && i < offset; i = text.indexOf('\n', i + 1)) {
    line++;
    lineStart = i + 1;
  }
  return { line, column: offset - lineStart + 1 };
}

/**
 * The first syntax error of a JSON text (RFC 8259) as an offset and a reason, or `null` if the
 * text is valid. Iterative with an explicit stack, so deeply nested input cannot overflow it.
 */
export function jsonSyntaxError(text: string): { offset: number; message: string } | null {
  const stack: ('{' | '[')[] = [];
  let i = 0;
  const fail = (message: string, at = i) => ({ offset: at, message: at >= text.length ? `unexpected end of text (${message})` : message });
  const skipSpace = () => {
    while (i < text.length && (text[i] === ' ' || text[i] === '\t' || text[i] === '\n' || text[i] === '\r')) i++;
  };
  // Returns an error message, or null once a string is consumed.
  const scanString = (): string | null => {
    i++; // opening quote
    for (;;) {
      if (i >= text.length) return 'unterminated string';
      const c = text.charCodeAt(i);
      if (c === 0x22) {
        i++;
        return null;
      }
      if (c < 0x20) return 'control character in a string (escape it, e.g. \\n)';
      if (c === 0x5c) {
        const e = text[i + 1];
        if (e === 'u') {
          if (!/^[0-9a-fA-F]{4}$/.test(text.slice(i + 2, i + 6))) return 'bad \\u escape (expected 4 hex digits)';
          i += 6;
        } else if (e !== undefined && '"\\/bfnrt'.includes(e)) i += 2;
        else return 'bad escape in a string';
      } else i++;
    }
  };
  const number = /-?(?:0|[1-9]\d*)(?:\.\d+)?(?:[eE][+-]?\d+)?/y;
  // The words JavaScript and Python print for non-finite numbers, which JSON lacks.
  const nonFinite = /^(?:NaN|-?Infinity)/;

  for (;;) {
    // Expecting a value.
    skipSpace();
    const c = text[i];
    if (c === '{' || c === '[') {
      stack.push(c);
      i++;
      skipSpace();
      if (text[i] === (c === '{' ? '}' : ']')) {
        stack.pop();
        i++;
      } else if (c === '{') {
        if (text[i] !== '"') return fail(`expected a property name in double quotes or '}'`);
        const bad = scanString();
        if (bad) return fail(bad);
        skipSpace();
        if (text[i] !== ':') return fail(`expected ':' after a property name`);
        i++;
        continue;
      } else continue;
    } else if (c === '"') {
      const bad = scanString();
      if (bad) return fail(bad);
    } else if (nonFinite.test(text.slice(i, i + 9))) {
      return fail(`expected a value, got ${nonFinite.exec(text.slice(i, i + 9))![0]}: JSON has no NaN or Infinity (Python's json.dump writes them unless given allow_nan=False)`);
    } else if (c === '-' || (c >= '0' && c <= '9')) {
      number.lastIndex = i;
      const m = number.exec(text);
      // Report a malformed number at its start, where the reader will look for it.
      if (!m || (i + m[0].length < text.length && /[.eE0-9]/.test(text[i + m[0].length]))) return fail('malformed number', i);
      i += m[0].length;
    } else if (text.startsWith('true', i)) i += 4;
    else if (text.startsWith('false', i)) i += 5;
    else if (text.startsWith('null', i)) i += 4;
    else return fail(c === undefined ? 'expected a value' : `expected a value, got ${shownCharacter(c)}`);

    // After a value: close containers or move to the next element.
    for (;;) {
      skipSpace();
      const top = stack[stack.length - 1];
      if (top === undefined) return i < text.length ? fail('unexpected text after the end of the JSON value') : null;
      const close = top === '{' ? '}' : ']';
      if (text[i] === close) {
        stack.pop();
        i++;
        continue;
      }
      if (text[i] !== ',') return fail(`expected ',' or '${close}' after ${top === '{' ? 'a property value' : 'an array element'}`);
      i++;
      if (top === '{') {
        skipSpace();
        if (text[i] !== '"') return fail('expected a property name in double quotes');
        const bad = scanString();
        if (bad) return fail(bad);
        skipSpace();
        if (text[i] !== ':') return fail(`expected ':' after a property name`);
        i++;
      }
      break;
    }
  }
}

/**
 * A character for a message: quoted, or as its code point where quoting would show nothing
 * (a control character, DEL: the first byte of a binary file, often).
 */
function shownCharacter(c: string): string {
  const code = c.codePointAt(0)!;
  return code < 0x20 || (code >= 0x7f && code <= 0x9f) ? `U+${code.toString(16).toUpperCase().padStart(4, '0')}` : JSON.stringify(c);
}
