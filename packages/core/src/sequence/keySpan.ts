/**
 * Where a time falls among keys: on one key (`at`, its index) or inside the span from key `from`
 * to key `from + 1`, `fraction` of the way along (0 ≤ fraction < 1; rounding can make it 1).
 */
export type KeySpan = { at: number } | { from: number; fraction: number };

/**
 * The first step of sampling any keyed curve (key tracks, posed keys): which two keys surround
 * `time` and how far between them it lies; the caller then blends. Before the first key, or with a
 * single key, it is `{ at: 0 }`; on the first key's time `{ at: 0 }` too, unless later keys share
 * that time; at or after the last, `{ at: last }`. Keys sharing a time hand over at that time: the
 * span starts at the later of them, wherever they are in the list (`[0, 0, 5]` at 0 is
 * `{ from: 1, fraction: 0 }`, as `[0, 5, 5, 10]` at 5 is `{ from: 2, fraction: 0 }`). A binary
 * search, O(log n).
 *
 * Throws on an empty list: there is no key to be at, and each caller means something of its own
 * by no keys (an empty track samples to null, a pose with no keys is refused), so it decides that
 * first. Throws on a time that is not a finite number: NaN fell between the first two keys with
 * a NaN fraction, which blended every value to NaN. Assumes the keys sorted by time (validated
 * tracks and solver keys are).
 *
 * @example keySpan([{ time: 0 }, { time: 8 }, { time: 12 }], 10) // { from: 1, fraction: 0.5 }
 */
export function keySpan(keys: readonly { time: number }[], time: number): KeySpan {
  if (keys.length === 0) throw new Error('keySpan: no keys to find a time among (an empty list is the caller\'s to handle)');
  if (!Number.isFinite(time)) throw new Error(`keySpan: time must be a finite number, got ${time}`);
  const last = keys.length - 1;
  if (time < keys[0].time || last === 0) return { at: 0 };
  if (time >= keys[last].time) return { at: last };
  // Invariant: keys[lo].time <= time < keys[hi].time.
  let lo = 0;
  let hi = last;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (keys[mid].time <= time) lo = mid;
    else hi = mid;
  }
  if (lo === 0 && time === keys[0].time) return { at: 0 };
  return { from: lo, fraction: (time - keys[lo].time) / (keys[lo + 1].time - keys[lo].time) };
}
