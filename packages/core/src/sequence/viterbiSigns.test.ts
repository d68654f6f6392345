import { describe, expect, it } from 'vitest';
import { MAX_MARGIN, viterbiSigns } from './viterbiSigns.ts';

/** Plus and minus candidates ±m_t per frame, one dimension. */
const mirrored = (m: number[]) => Float64Array.from(m.flatMap((v) => [v, -v]));
/** Frame 0 leans to `sign` (cost 1 for the other). */
const lean = (T: number, sign: 1 | -1) => {
  const u = new Float64Array(2 * T);
  u[sign > 0 ? 1 : 0] = 1;
  return u;
};

describe('viterbiSigns', () => {
  const T = 20;
  const crossing = Array.from({ length: T }, (_, t) => 0.1 * (t - 9.5));

  it('follows a depth that crosses the picture plane at constant speed instead of bouncing it back', () => {
    const { signs } = viterbiSigns(mirrored(crossing.map(Math.abs)), 1, { unary: lean(T, -1) });
    expect([...signs]).toEqual(crossing.map(Math.sign));
  });

  it('keeps the side of a depth that only comes near the plane and goes back', () => {
    const touch = Array.from({ length: T }, (_, t) => 0.01 * (t - 10) ** 2 + 0.05);
    const { signs } = viterbiSigns(mirrored(touch), 1, { unary: lean(T, 1) });
    expect([...signs]).toEqual(touch.map(() => 1));
  });

  it('lets a run of plausible frames outvote one jolt: a limb that strikes the plane and bounces (a foot on the ground) keeps its side', () => {
    // |t - 20| · 10: two third differences of 20 at the bounce, 400 each uncapped (800 in all) and
    // 100 each capped; the other side costs 15 a frame on every frame but the touch (285 for the
    // cheaper crossing), so only with the cap does the bounce win.
    const bounce = Array.from({ length: 41 }, (_, t) => 10 * Math.abs(t - 20));
    const unary = Float64Array.from({ length: 2 * 41 }, (_, i) => (i % 2 && i >> 1 !== 20 ? 15 : 0));
    expect([...viterbiSigns(mirrored(bounce), 1, { unary }).signs]).toEqual(bounce.map(() => 1));
  });

  it('reports a tie where nothing tells a motion from its mirror image, and certainty where the animator fixed a frame', () => {
    const free = viterbiSigns(mirrored(crossing.map(Math.abs)), 1);
    expect([...free.margin].every((m) => m === 0)).toBe(true);
    const allowed = new Int8Array(T);
    allowed[15] = -1;
    const fixed = viterbiSigns(mirrored(crossing.map(Math.abs)), 1, { allowed });
    expect(fixed.signs[15]).toBe(-1);
    expect(fixed.margin[15]).toBe(MAX_MARGIN);
    // The rest of the path follows the fixed frame through the crossing: the mirror of the motion.
    expect([...fixed.signs]).toEqual(crossing.map((x) => -Math.sign(x)));
  });

  it('is as sure of a sequence too short for a difference as its frames\' own costs say', () => {
    const unary = Float64Array.of(0, 3, 1, 1, 2, 0.5);
    const short = viterbiSigns(mirrored([1, 1, 1]), 1, { unary });
    expect([...short.signs]).toEqual([1, 1, -1]);
    expect([...short.margin]).toEqual([3, 0, 1.5]);
    const fixed = viterbiSigns(mirrored([1, 1, 1]), 1, { unary, allowed: Int8Array.of(0, -1, 0) });
    expect([...fixed.signs]).toEqual([1, -1, -1]);
    expect(fixed.margin[1]).toBe(MAX_MARGIN);
  });

  it('scores candidate vectors on all their dimensions: a flat one changes nothing, a second crossing one agrees', () => {
    const one = viterbiSigns(mirrored(crossing.map(Math.abs)), 1, { unary: lean(T, -1) });
    const withFlat = Float64Array.from(crossing.flatMap((x) => [0, Math.abs(x), 0, -Math.abs(x)]));
    expect([...viterbiSigns(withFlat, 2, { unary: lean(T, -1) }).signs]).toEqual([...one.signs]);
    // A body of two limbs that cross together: 2 · the cost of one, the same choice.
    const both = Float64Array.from(crossing.flatMap((x) => [Math.abs(x), 2 * Math.abs(x), -Math.abs(x), -2 * Math.abs(x)]));
    expect([...viterbiSigns(both, 2, { unary: lean(T, -1) }).signs]).toEqual([...one.signs]);
  });

  it('bridges frames left out with divided differences over the frame times', () => {
    const times = Float64Array.from({ length: T }, (_, t) => (t < 10 ? t : t + 5));
    const x = [...times].map((t) => 0.1 * (t - 9.5));
    const { signs } = viterbiSigns(mirrored(x.map(Math.abs)), 1, { unary: lean(T, -1), times });
    expect([...signs]).toEqual(x.map(Math.sign));
  });

  it('lets frames it is told are noisy say less: a spurious depth near the plane does not bend the path', () => {
    // Near the plane a noisy drawing can make the depth jump: frame 10 reads 0.3 for 0.05.
    const read = crossing.map((x, t) => (t === 10 ? 0.3 : Math.abs(x)));
    const noise = Float64Array.from(crossing, (_, t) => (t === 10 ? 0.3 : 0));
    const blind = viterbiSigns(mirrored(read), 1, { unary: lean(T, -1) });
    const told = viterbiSigns(mirrored(read), 1, { unary: lean(T, -1), noise });
    const after = (r: { signs: Int8Array }) => [...r.signs].slice(11);
    expect(after(told)).toEqual(crossing.slice(11).map(Math.sign));
    expect(after(blind)).not.toEqual(after(told));
  });
});
