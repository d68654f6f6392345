import type { PixelPoint } from '../math/vec3.ts';
import type { SolveProblem } from '../solve/problem.ts';

/**
 * How large each part of the skeleton (by part, see `SkeletonTopology`) is drawn in `targets`:
 * the diagonal, in pixels, of the box around its drawn points; 0 where fewer than two are drawn.
 *
 * The unit of an exact drawing's fitting tolerances. The same picture drawn at four times the
 * resolution shows the same 3D, and a fit's rounding and convergence errors come out four times
 * as many pixels with it: a tolerance in pixels was four times as strict there (QA: the same
 * exact walk at 480x270 and 7680x4320 came out 19 and 155 mm off). The figure's own size rather
 * than the image's: how far off its drawing a pose may be before it fits otherwise is a matter of
 * the figure's proportions, whatever margin of picture is drawn around it.
 */
export function drawnExtentsPx(problem: SolveProblem, targets: readonly (PixelPoint | undefined)[]): Float64Array {
  const n = problem.topology.partCount;
  const lo = [new Float64Array(n).fill(Infinity), new Float64Array(n).fill(Infinity)];
  const hi = [new Float64Array(n).fill(-Infinity), new Float64Array(n).fill(-Infinity)];
  const count = new Uint32Array(n);
  targets.forEach((p, j) => {
    if (!p) return;
    const part = problem.topology.part[j];
    count[part]++;
    for (let i = 0; i < 2; i++) {
      lo[i][part] = Math.min(lo[i][part], p[i]);
      hi[i][part] = Math.max(hi[i][part], p[i]);
    }
  });
  return Float64Array.from(count, (c, part) => (c >= 2 ? Math.hypot(hi[0][part] - lo[0][part], hi[1][part] - lo[1][part]) : 0));
}
