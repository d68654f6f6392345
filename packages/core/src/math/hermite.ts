/**
 * Cubic Hermite interpolation at u in [0, 1] between values p0 and p1 with tangents m0 and m1 (in
 * value per unit u), component by component: the curve under Catmull–Rom, Kochanek–Bartels and
 * every other cardinal spline.
 */
export function hermite(u: number, p0: readonly number[], m0: readonly number[], p1: readonly number[], m1: readonly number[]): number[] {
  const u2 = u * u;
  const u3 = u2 * u;
  const h00 = 2 * u3 - 3 * u2 + 1;
  const h10 = u3 - 2 * u2 + u;
  const h01 = -2 * u3 + 3 * u2;
  const h11 = u3 - u2;
  return p0.map((v, k) => h00 * v + h10 * m0[k] + h01 * p1[k] + h11 * m1[k]);
}
