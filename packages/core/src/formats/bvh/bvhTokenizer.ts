/**
 * A hand-written cursor over BVH text: whitespace-separated words and decimal numbers, with the
 * 1-based line number kept for error messages. Every method advances or reports; none loops
 * without consuming input, so hostile text cannot hang it.
 */

const SPACE = 32;
const TAB = 9;
const LF = 10;
const VT = 11;
const FF = 12;
const CR = 13;
const PLUS = 43;
const MINUS = 45;
const DOT = 46;
const D0 = 48;
const D9 = 57;
const LOWER_E = 101;
const UPPER_E = 69;

// Exact powers of ten: a mantissa below 2^53 divided or multiplied by one of these is rounded
// once, so the result is the correctly rounded double, identical to Number(text).
const POW10 = [
  1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
  1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];
/** Digits a mantissa may have and still be exact in a double (10^15 < 2^53). */
const EXACT_DIGITS = 15;
/**
 * Largest magnitude read as a number. No BVH holds coordinates or angles near it, and the bound
 * keeps forward kinematics finite (sums of ≤ 10k such offsets stay far below 1.8e308).
 */
export const MAX_MAGNITUDE = 1e15;

const isInlineSpace = (c: number): boolean => c === SPACE || c === TAB || c === VT || c === FF;
const isSpace = (c: number): boolean => isInlineSpace(c) || c === LF || c === CR;

/** Longest excerpt of a bad token quoted in an error message. */
const QUOTE_LIMIT = 40;

/** Quotes `word` for an error message, shortened if long. */
export function quote(word: string): string {
  return JSON.stringify(word.length > QUOTE_LIMIT ? `${word.slice(0, QUOTE_LIMIT)}…` : word);
}

/** Cursor over BVH text; see the module comment. */
export class BvhTokenizer {
  readonly text: string;
  /** Index of the next unread character. */
  pos = 0;
  /** 1-based line of `pos`. */
  line = 1;

  constructor(text: string) {
    this.text = text;
  }

  get atEnd(): boolean {
    return this.pos >= this.text.length;
  }

  /** Skips spaces, tabs and line breaks (CRLF, LF or a lone CR each count as one line). */
  skipWhitespace(): void {
    const t = this.text;
    const n = t.length;
    let p = this.pos;
    while (p < n) {
      const c = t.charCodeAt(p);
      if (c === LF) this.line++;
      else if (c === CR) {
        if (p + 1 >= n || t.charCodeAt(p + 1) !== LF) this.line++;
      } else if (!isInlineSpace(c)) break;
      p++;
    }
    this.pos = p;
  }

  /** Skips spaces and tabs but stops at a line break. */
  skipInlineSpace(): void {
    const t = this.text;
    const n = t.length;
    let p = this.pos;
    while (p < n && isInlineSpace(t.charCodeAt(p))) p++;
    this.pos = p;
  }

  /** True at a line break or the end of the text. */
  get atLineEnd(): boolean {
    if (this.pos >= this.text.length) return true;
    const c = this.text.charCodeAt(this.pos);
    return c === LF || c === CR;
  }

  /** Skips whitespace, then reads a run of non-whitespace characters ('' at the end). */
  word(): string {
    this.skipWhitespace();
    return this.rawWord();
  }

  /** Reads the run of non-whitespace characters at the cursor without skipping first. */
  rawWord(): string {
    const t = this.text;
    const n = t.length;
    const start = this.pos;
    let p = start;
    while (p < n && !isSpace(t.charCodeAt(p))) p++;
    this.pos = p;
    return t.slice(start, p);
  }

  /** The word at the cursor, without consuming it (for error messages). */
  peekWord(): string {
    const { pos, line } = this;
    const w = this.word();
    this.pos = pos;
    this.line = line;
    return w;
  }

  /**
   * Reads a decimal number at the cursor (no whitespace skipped). Returns the number, or
   * `undefined` — cursor unmoved — when the word there is not a complete finite number within
   * ±{@link MAX_MAGNITUDE}.
   */
  number(): number | undefined {
    return this.numberInto(this.scratch, 0) ? this.scratch[0] : undefined;
  }

  private readonly scratch = new Float64Array(1);

  /**
   * Reads up to `count` numbers from the current line into `out[at…]`: the motion section's hot
   * loop, fused so plain decimals (`-12.345678`, the form every BVH writer uses) never leave it.
   * Returns how many it read; fewer than `count` means the cursor stopped at the line's end or at
   * a word that is not a finite number.
   */
  row(out: Float64Array, at: number, count: number): number {
    const t = this.text;
    const n = t.length;
    let p = this.pos;
    for (let i = 0; i < count; i++) {
      let c = p < n ? t.charCodeAt(p) : -1;
      if (i > 0) {
        while (isInlineSpace(c)) c = ++p < n ? t.charCodeAt(p) : -1;
        if (c === -1 || c === LF || c === CR) {
          this.pos = p;
          return i;
        }
      }
      const start = p;
      let negative = false;
      if (c === MINUS) {
        negative = true;
        c = ++p < n ? t.charCodeAt(p) : -1;
      }
      let mantissa = 0;
      let digits = 0;
      let fractionDigits = 0;
      while (c >= D0 && c <= D9) {
        mantissa = mantissa * 10 + (c - D0);
        digits++;
        c = ++p < n ? t.charCodeAt(p) : -1;
      }
      if (c === DOT) {
        c = ++p < n ? t.charCodeAt(p) : -1;
        while (c >= D0 && c <= D9) {
          mantissa = mantissa * 10 + (c - D0);
          digits++;
          fractionDigits++;
          c = ++p < n ? t.charCodeAt(p) : -1;
        }
      }
      if (digits > 0 && digits <= EXACT_DIGITS && (c === -1 || isSpace(c))) {
        // Exact mantissa over an exact power of ten: one rounding, as Number() gives.
        const v = mantissa / POW10[fractionDigits];
        out[at + i] = negative ? -v : v;
      } else {
        // Exponents, a leading '+', long digit strings and garbage take the general path.
        this.pos = start;
        if (!this.numberInto(out, at + i)) return i;
        p = this.pos;
      }
    }
    this.pos = p;
    return count;
  }

  /**
   * {@link number} for the motion section's hot loop: stores the value at `out[at]` and returns
   * true, or returns false with the cursor unmoved. Writing into a Float64Array rather than
   * returning a double spares the engine a heap number per value.
   */
  numberInto(out: Float64Array, at: number): boolean {
    const t = this.text;
    const n = t.length;
    const start = this.pos;
    let p = start;
    let negative = false;
    let c = p < n ? t.charCodeAt(p) : -1;
    if (c === MINUS || c === PLUS) {
      negative = c === MINUS;
      c = ++p < n ? t.charCodeAt(p) : -1;
    }
    let mantissa = 0;
    let digits = 0;
    let significant = 0;
    let fractionDigits = 0;
    while (c >= D0 && c <= D9) {
      if (significant > 0 || c !== D0) significant++;
      if (significant <= EXACT_DIGITS) mantissa = mantissa * 10 + (c - D0);
      digits++;
      c = ++p < n ? t.charCodeAt(p) : -1;
    }
    if (c === DOT) {
      c = ++p < n ? t.charCodeAt(p) : -1;
      while (c >= D0 && c <= D9) {
        if (significant > 0 || c !== D0) significant++;
        if (significant <= EXACT_DIGITS) {
          mantissa = mantissa * 10 + (c - D0);
          fractionDigits++;
        }
        digits++;
        c = ++p < n ? t.charCodeAt(p) : -1;
      }
    }
    if (digits === 0) return false;
    let exponent = 0;
    if (c === LOWER_E || c === UPPER_E) {
      c = ++p < n ? t.charCodeAt(p) : -1;
      let expNegative = false;
      if (c === MINUS || c === PLUS) {
        expNegative = c === MINUS;
        c = ++p < n ? t.charCodeAt(p) : -1;
      }
      let expDigits = 0;
      while (c >= D0 && c <= D9) {
        // Cap so a hostile exponent cannot overflow the counter; the value is Infinity or 0 anyway.
        if (exponent < 100000) exponent = exponent * 10 + (c - D0);
        expDigits++;
        c = ++p < n ? t.charCodeAt(p) : -1;
      }
      if (expDigits === 0) return false;
      if (expNegative) exponent = -exponent;
    }
    if (c !== -1 && !isSpace(c)) return false;

    let value: number;
    const scale = exponent - fractionDigits;
    // Past 15 significant digits the mantissa is no longer exact: let the engine round it.
    if (significant <= EXACT_DIGITS && scale >= -22 && scale <= 22) {
      value = scale < 0 ? mantissa / POW10[-scale] : mantissa * POW10[scale];
      if (negative) value = -value;
    } else {
      value = Number(t.slice(start, p));
    }
    if (!(Math.abs(value) <= MAX_MAGNITUDE)) return false;
    this.pos = p;
    out[at] = value;
    return true;
  }
}
