import type { Key, Track } from '../document/objectSchema.ts';
import { easeTiming } from '../sequence/inbetween.ts';
import { keySpan } from '../sequence/keySpan.ts';
import { hermite } from '../math/hermite.ts';

/** A key with every shaping number at its default: linear, no ease, plain Catmull–Rom tangents. */
export function makeKey(time: number, value: number[], patch: Partial<Omit<Key, 'time' | 'value'>> = {}): Key {
  return { time, value, interpolation: 'linear', easeIn: 0, easeOut: 0, tension: 0, continuity: 0, bias: 0, ...patch };
}

/**
 * The track's value at `time` (screen frames), or null for an empty track.
 *
 * Before the first key and after the last, the nearest key's value. Between keys `a` and `b` the
 * fraction u of the span is first warped by the eases ({@link easeTiming}: a's `easeOut`, b's
 * `easeIn`), then blended by a's interpolation: `step` holds a's value; `linear` is
 * `a + (b − a) · u`; `smooth` is the cubic Hermite curve through a and b with Kochanek–Bartels
 * tangents (Kochanek & Bartels, "Interpolating splines with local tension, continuity, and bias
 * control", SIGGRAPH 1984, Eqs. 8–9), scaled for unevenly spaced keys (their Eq. 11). A missing
 * neighbour at the ends counts as the mirror image of the other, so two smooth keys alone give
 * a straight line.
 *
 * Throws if `time` is not a finite number and the track has keys ({@link keySpan}). Assumes keys
 * in strictly increasing time, all holding the same count of numbers (a validated document's
 * tracks are).
 */
export function sampleTrack(track: Track, time: number): number[] | null {
  if (track.length === 0) return null;
  const span = keySpan(track, time);
  if ('at' in span) return [...track[span.at].value];
  const a = track[span.from];
  const b = track[span.from + 1];
  if (a.interpolation === 'step') return [...a.value];
  const u = easeTiming(span.fraction, a.easeOut, b.easeIn);
  if (a.interpolation === 'linear') return a.value.map((v, k) => v + (b.value[k] - v) * u);
  const outA = tangent(track, span.from, 'out');
  const inB = tangent(track, span.from + 1, 'in');
  return hermite(u, a.value, outA, b.value, inB);
}

/**
 * Key i's Kochanek–Bartels tangent, in value per span: `out` for the span leaving it (i → i+1),
 * `in` for the span arriving (i−1 → i).
 */
function tangent(track: Track, i: number, side: 'in' | 'out'): number[] {
  const k = track[i];
  const prev = track[i - 1];
  const next = track[i + 1];
  const { tension: t, continuity: c, bias: b } = k;
  // Incoming and outgoing chords; a missing one mirrors the other (same length in time too).
  const dPrev = prev ? k.value.map((v, m) => v - prev.value[m]) : next!.value.map((v, m) => v - k.value[m]);
  const dNext = next ? next.value.map((v, m) => v - k.value[m]) : dPrev;
  const tPrev = prev ? k.time - prev.time : next!.time - k.time;
  const tNext = next ? next.time - k.time : tPrev;
  const [wPrev, wNext] =
    side === 'out'
      ? [((1 - t) * (1 + c) * (1 + b)) / 2, ((1 - t) * (1 - c) * (1 - b)) / 2]
      : [((1 - t) * (1 - c) * (1 + b)) / 2, ((1 - t) * (1 + c) * (1 - b)) / 2];
  // Uneven spacing: rescale so the tangent is measured against this span's own length.
  const span = side === 'out' ? tNext : tPrev;
  const adjust = (2 * span) / (tPrev + tNext);
  return dPrev.map((dp, m) => (wPrev * dp + wNext * dNext[m]) * adjust);
}
