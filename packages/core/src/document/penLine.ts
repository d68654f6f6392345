import type { PixelPoint } from '../math/vec3.ts';
import type { StrokePoint } from './schema.ts';

const round = (v: number, d: number) => Math.round(v * 10 ** d) / 10 ** d;

/**
 * The pen samples of a hand-drawn line through `path` (sheet pixels): resampled every 9 pixels
 * or so, pushed sideways by a slow seeded wave of amplitude `wobble` pixels plus a little
 * jitter, overshooting its ends by 2–7 pixels, with pressure rising, holding and lifting off,
 * and times from a drawing speed of about 1.4 px/ms. A one-point path gives a dot.
 * Coordinates are rounded to 0.01 px and pressure to 0.001, which keeps files small.
 */
export function penLine(path: readonly PixelPoint[], random: () => number, wobble: number): StrokePoint[] {
  if (path.length === 0) throw new Error('penLine: the path has no points');
  const pts: PixelPoint[] = [];
  const over = 2 + random() * 5;
  const first = path[0];
  const second = path[1] ?? path[0];
  const d0 = Math.hypot(second[0] - first[0], second[1] - first[1]) || 1;
  const start: PixelPoint = [first[0] - ((second[0] - first[0]) / d0) * over, first[1] - ((second[1] - first[1]) / d0) * over];
  const last = path[path.length - 1];
  const before = path[path.length - 2] ?? last;
  const d1 = Math.hypot(last[0] - before[0], last[1] - before[1]) || 1;
  const end: PixelPoint = [last[0] + ((last[0] - before[0]) / d1) * over, last[1] + ((last[1] - before[1]) / d1) * over];
  const full = [start, ...path, end];
  for (let i = 1; i < full.length; i++) {
    const [ax, ay] = full[i - 1];
    const [bx, by] = full[i];
    const n = Math.max(1, Math.ceil(Math.hypot(bx - ax, by - ay) / 9));
    for (let k = i === 1 ? 0 : 1; k <= n; k++) pts.push([ax + ((bx - ax) * k) / n, ay + ((by - ay) * k) / n]);
  }
  const phase = random() * Math.PI * 2;
  const freq = 0.01 + random() * 0.012;
  const base = 0.55 + random() * 0.2;
  const out: StrokePoint[] = [];
  let travelled = 0;
  pts.forEach(([x, y], i) => {
    const prev = pts[i - 1] ?? pts[i];
    const next = pts[i + 1] ?? pts[i];
    const tx = next[0] - prev[0];
    const ty = next[1] - prev[1];
    const tl = Math.hypot(tx, ty) || 1;
    if (i > 0) travelled += Math.hypot(x - prev[0], y - prev[1]);
    const sway = wobble * Math.sin(phase + travelled * freq) + (random() - 0.5) * 0.5;
    const u = pts.length > 1 ? i / (pts.length - 1) : 0.5;
    // Pressure swells over the first 15% of the line and fades over the last 20%, like a pencil.
    const envelope = Math.min(1, u / 0.15, (1 - u) / 0.2);
    const pressure = Math.min(1, Math.max(0.05, 0.2 + (base - 0.2) * envelope + (random() - 0.5) * 0.06));
    out.push([round(x - (ty / tl) * sway, 2), round(y + (tx / tl) * sway, 2), round(pressure, 3), Math.round(travelled / 1.4)]);
  });
  return out;
}

/**
 * A hand-drawn loop (a head): a slightly squashed, lumpy circle of `radius` pixels that does
 * not quite close, then overlaps itself by 4–10% of a turn.
 */
export function headLoop(centre: PixelPoint, radius: number, random: () => number): PixelPoint[] {
  const start = random() * Math.PI * 2;
  const sweep = Math.PI * 2 * (1.04 + random() * 0.06);
  const n = 28;
  const squash = 0.92 + random() * 0.1;
  return Array.from({ length: n + 1 }, (_, i) => {
    const a = start + (sweep * i) / n;
    const r = radius * (1 + 0.03 * Math.sin(a * 3 + start));
    return [centre[0] + r * Math.cos(a) * squash, centre[1] + r * Math.sin(a)] as PixelPoint;
  });
}
