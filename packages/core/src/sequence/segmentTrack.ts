import { pixelRay, projectPoint, viewDirectionAt, type CameraFrame, type Ray } from '../camera/camera.ts';
import { differenceNoise } from '../math/differenceNoise.ts';
import { addScaled, anyPerpendicular, dot, sub, type PixelPoint, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { smoothToNoise } from '../math/whittakerSmooth.ts';
import type { JointId, SegmentId } from '../skeleton/skeleton.ts';
import { flipOf } from '../solve/convertLine.ts';
import { flipTolerance } from '../solve/frameDiagnostics.ts';
import type { FrameInput, FrameSolution, SolveProblem } from '../solve/problem.ts';
import type { HingeBelow, PosePrior } from './posePriors.ts';
import { largestWithin, ONE_OFF_RATIO, proportionQuantile } from './proportionShare.ts';

/** One segment over the whole sequence, measured and denoised, waiting for its depth signs. */
export interface SegmentTrack {
  segment: SegmentId;
  parent: JointId;
  child: JointId;
  length: number;
  /** In-picture length per frame: distance from the placed parent to the child's drawn ray. */
  h: Float64Array;
  /** Depth magnitude per frame, sqrt(L² - h²); 0 where drawn too long. */
  half: Float64Array;
  drawn: Uint8Array;
  /** Unit in-picture direction from the parent towards the ray, frame t's at 3t..3t+2. */
  e: Float64Array;
  /** Unit viewing direction at the child, frame t's at 3t..3t+2: depth is measured along it. */
  d: Float64Array;
  /** The sign the animator's flip fixes in each frame (+1 / -1), 0 where free. */
  allowed: Int8Array;
  /** The depth change between frames (third difference) that costs one unit of smoothness. */
  accScale: number;
  /** Drawing noise left in `h` after smoothing, scene units (0 for an exact drawing). */
  residual: number;
  /** Plausibility priors on this segment whose joints are placed. */
  priors: PosePrior[];
  /** Hinges this segment is the upper limb of, whose axis joints are placed (see `chooseSigns`). */
  hingesBelow: HingeBelow[];
  /**
   * For an appendage of a rigid body (a finger bone off a hand's knuckle; `appendageFrame`): the
   * body's joint and a second point of it, which with the parent span the body's frame.
   */
  bodyFrame: [JointId, JointId] | null;
  /** Per frame, the share of matched whole-pose exemplars that have this limb away (NaN: none). */
  exemplarAway: Float64Array | null;
}

/**
 * Drawing noise below this fraction of a limb's length (at {@link NOISE_FLOOR_FPS} drawings a
 * second) counts as an exact drawing. The noise is read off third differences, which a fast true
 * motion has too: a foot striking the ground, drawn exactly, measures up to about 0.5%, and
 * smoothing it then blurred the very crossing of the picture plane its depth sign is read from
 * (exact drawings: 0.4% → 0.8% took the median from 1.9 to 0.9 mm; every noisy model of the
 * accuracy bench measures far above it and is unchanged).
 */
const NOISE_FLOOR = 0.008;

/**
 * The frame rate {@link NOISE_FLOOR} was measured at. A jolt (a velocity that changes within one
 * frame) has a third difference of its change times the frame interval, so the floor grows with
 * the interval. At 12 drawings a second (a flipbook on twos), accuracy bench, every third clip, 160
 * frames: exact drawings 12.0 → 8.8 mm (presses 25.7 → 14.3 per 100 frames) with the floor scaled
 * so; 5% unchanged, 10% unchanged, hand model 85.2 → 85.9 mm. Scaled with the interval to the 1.5th
 * power exact went to 6.8 mm, to the 2nd 5.7 but 5% drawings from 71.0 to 77.9 mm (some then read
 * as exact).
 */
export const NOISE_FLOOR_FPS = 30;

/**
 * A limb never drawn longer than itself by more than this share of its length, though it comes
 * within {@link NEAR_PLANE} of it in at least {@link NEAR_FRAMES} frames, is drawn exactly,
 * whatever its third differences say: a rough drawing overshoots a limb's length in about every
 * other frame near the picture plane, while fast true motion drawn on few frames a second reads
 * as noise in third differences. Accuracy bench, all 116 runs: at 12 drawings a second exact
 * drawings 6.3 → 5.4 mm median (presses 16.0 → 14.2 per 100 frames), at 30 fps 0.6 → 0.4 mm; the
 * noisy models unchanged. With 5 frames instead of 8 the presses at 12 fps fell to 12.1, but one
 * run of the 10% model (a jump, orthographic) was read as exact and went 76.4 → 87.6 mm.
 */
const EXACT_OVERSHOOT = 0.005;
/** A drawn length within this share of the limb's length is near the picture plane (see {@link EXACT_OVERSHOOT}). */
const NEAR_PLANE = 0.02;
/** How many frames near the picture plane a limb must show without overshooting to count as exact. */
const NEAR_FRAMES = 8;

/** What {@link trackSegment} reads of the sequence solve's options (see `AutoOptions`). */
export interface TrackOptions {
  fps: number;
  angularAcceleration: number;
  proportionTolerance: number;
}

/** The noise an exact drawing's limb may show at `fps` drawings a second, as a share of its length (see {@link NOISE_FLOOR}). */
const noiseFloor = (fps: number) => NOISE_FLOOR * (NOISE_FLOOR_FPS / fps);

/**
 * Whether the drawing as a whole is exact: its limbs' drawn lengths, in pixels, show a median
 * noise (read off third differences, as a share of each limb's longest drawn length) within the
 * noise floor. A limb's own third differences cannot tell fast true motion from noise — a punch's
 * forearm, a jump's feet — but exactness is a property of how the drawing was made: it holds for
 * every limb or none. Limbs too short or drawn too seldom to measure are left out.
 */
export function drawnExactly(problem: SolveProblem, frames: FrameInput[], fps: number): boolean {
  const noises: number[] = [];
  const T = frames.length;
  const drawnLength = new Float64Array(T);
  const present = new Uint8Array(T);
  for (const { a, b } of problem.skeleton.segments) {
    let longest = 0;
    for (let t = 0; t < T; t++) {
      const pa = frames[t].targets[a];
      const pb = frames[t].targets[b];
      present[t] = pa && pb ? 1 : 0;
      drawnLength[t] = pa && pb ? Math.hypot(pb[0] - pa[0], pb[1] - pa[1]) : 0;
      longest = Math.max(longest, drawnLength[t]);
    }
    const noise = differenceNoise(drawnLength, present);
    if (noise !== null && longest > 0) noises.push(noise / longest);
  }
  if (!noises.length) return false;
  noises.sort((x, y) => x - y);
  return noises[noises.length >> 1] <= noiseFloor(fps);
}

/**
 * One segment over the whole sequence, ready for its sign choice: observed against the drawing
 * (see {@link observeSegment}), its drawn length denoised and any proportion error divided out,
 * the depth magnitudes, the animator's fixed signs; `tooLong` lists the frames where it is drawn
 * longer than it can be. With `drawingExact` (the whole drawing is: {@link drawnExactly}) the limb
 * is taken as exact too. Without `scaleKnown` (its part's root free under perspective) an exact
 * limb finds no proportion error: its parent was placed at a depth read off the drawing's size,
 * so what it reads over its length is that depth's error.
 */
export function trackSegment(
  problem: SolveProblem,
  frames: FrameInput[],
  baseline: FrameSolution[],
  positions: WorldPoint[][],
  s: SegmentId,
  p: JointId,
  c: JointId,
  opts: TrackOptions,
  drawingExact: boolean,
  scaleKnown: boolean,
): SegmentTrack & { factor: number; tooLong: number[] } {
  const T = frames.length;
  const seg = problem.skeleton.segments[s];
  const L = seg.length;
  const h = new Float64Array(T);
  const half = new Float64Array(T);
  const drawn = new Uint8Array(T);
  // Flat, not a tuple per frame: they live through the whole walk, and so many small survivors
  // made the young-generation collections copy them again and again.
  const e = new Float64Array(3 * T);
  const d = new Float64Array(3 * T);
  observeSegment(problem, frames, baseline, positions, s, p, c, L, { h, drawn, e, d });

  // Too short a sequence to tell counts as nearly exact; the floor keeps later divisions finite.
  const noise = Math.max(differenceNoise(h, drawn) ?? 1e-6 * L, 1e-9 * L);
  // The drawn length h is smooth in time even where the limb crosses the picture plane (there it
  // peaks), so it is denoised before depth, whose magnitude has a kink at every crossing.
  // Averaging depth instead would average a biased quantity: near the plane a noisy h gives
  // depth 0 (drawn too long) or a large one (the square root of a small difference).
  // In an exact drawing (see drawnExactly), below the noise floor, or never drawn too long (see
  // EXACT_OVERSHOOT), the limb is taken as exact: smoothing it could only blur true motion.
  const exact = drawingExact || noise <= noiseFloor(opts.fps) * L || neverOvershoots(h, drawn, L);
  const hSmooth = exact ? Float64Array.from(h) : smoothToNoise(h, drawn, noise);
  // Proportion errors are judged on the denoised lengths, or noise alone would look like one, and
  // only where the parent is drawn too: an undrawn parent is carried rigidly, and what the limb
  // reaches from there is no drawn length (a random tree drawn exactly, a few joints undrawn in
  // each frame, read one limb 1.31x too long).
  const seen = drawn.map((v, t) => (v && frames[t].targets[p] ? 1 : 0));
  // An exact limb's longest drawn length is read to the last pixel, so over its length it is drawn
  // long, unless its parent is placed off: where the depth is read off the drawing's size (a free
  // root), a frame's depth a few per cent off read as a limb drawn that much long, and the drawing
  // was divided by it (QA16's exact walk, its root free: both shins ×1.08 and ×1.05, read mostly
  // in frames whose figure stood up to 0.21 m too near; every third shared clip drawn exactly with
  // the root free: 26 runs of 40 with limbs read 3-28% long; all 116 such runs, median 74.2 → 66.9
  // mm, wrong runs 30.3 → 17.0 per 100 frames). There a limb drawn long for its figure is
  // longLimbs' to find.
  const factor = exact && !scaleKnown ? 1 : exact ? proportionFactor(hSmooth, seen, L, opts.proportionTolerance, true) : roughFactor(h, hSmooth, seen, noise, L, opts.proportionTolerance);
  // Roughly what smoothing leaves of the noise, and the depth acceleration a limb may have.
  const residual = exact ? 0 : noise / 3;
  const dt = 1 / opts.fps;
  const prior = L * opts.angularAcceleration * dt * dt;
  const tooLong: number[] = [];
  for (let t = 0; t < T; t++) {
    if (!drawn[t]) continue;
    h[t] = hSmooth[t] / factor;
    half[t] = h[t] < L ? Math.sqrt((L - h[t]) * (L + h[t])) : 0;
    if (h[t] > L * (1 + 1e-9) + residual) tooLong.push(t);
  }
  const allowed = new Int8Array(T);
  for (let t = 0; t < T; t++) {
    const fixed = frames[t].flips?.[s];
    if (!fixed || !drawn[t] || half[t] === 0) continue;
    allowed[t] = signForFlip(problem, positions[t][p], h[t], half[t], vecAt(e, t), vecAt(d, t), seg.a === p, fixed);
  }
  return {
    segment: s,
    parent: p,
    child: c,
    length: L,
    h,
    half,
    drawn,
    e,
    d,
    allowed,
    accScale: Math.sqrt(prior * prior + (1e-9 * L) ** 2),
    residual,
    priors: [],
    hingesBelow: [],
    bodyFrame: null,
    exemplarAway: null,
    factor,
    tooLong,
  };
}

/** Places a track's child at its chosen depth in every drawn frame, in the plane of the drawn direction. */
export function placeTrack(track: SegmentTrack, signs: Int8Array, positions: WorldPoint[][]): void {
  const { h, half, drawn, e, d, length: L } = track;
  for (let t = 0; t < h.length; t++) {
    if (!drawn[t]) continue;
    const depth = signs[t] * half[t];
    const inPlane = Math.sqrt(Math.max(0, (L - depth) * (L + depth)));
    const P = positions[t][track.parent];
    positions[t][track.child] = [
      P[0] + inPlane * e[3 * t] + depth * d[3 * t],
      P[1] + inPlane * e[3 * t + 1] + depth * d[3 * t + 1],
      P[2] + inPlane * e[3 * t + 2] + depth * d[3 * t + 2],
    ];
  }
}

/**
 * Measures segment s, parent→child, in every frame against its drawing. Each limb is observed as
 * drawn — the vector from its parent's drawn point — hung from where the parent was placed, so a
 * limb drawn out of proportion does not bend the ones below it. An undrawn child is carried
 * rigidly with its parent (the per-frame greedy pose's offset), mirrored in the picture plane
 * where that contradicts the animator's flip for the limb there.
 */
function observeSegment(
  problem: SolveProblem,
  frames: FrameInput[],
  baseline: FrameSolution[],
  positions: WorldPoint[][],
  s: SegmentId,
  p: JointId,
  c: JointId,
  L: number,
  out: Pick<SegmentTrack, 'h' | 'drawn' | 'e' | 'd'>,
): void {
  const { camera } = problem;
  const { h, drawn, e, d } = out;
  // The last drawn frame's in-picture direction (-1: none yet), which undrawn frames keep.
  let lastE = -1;
  for (let t = 0; t < frames.length; t++) {
    const target = frames[t].targets[c];
    const P = positions[t][p];
    drawn[t] = target ? 1 : 0;
    if (!target) {
      const off = sub(baseline[t].pose.positions[c], baseline[t].pose.positions[p]);
      const view = viewDirectionAt(camera, positions[t][c]);
      d.set(view, 3 * t);
      if (lastE >= 0) e.copyWithin(3 * t, 3 * lastE, 3 * lastE + 3);
      else e.set(anyPerpendicular(view), 3 * t);
      h[t] = 0;
      let child: WorldPoint = [P[0] + off[0], P[1] + off[1], P[2] + off[2]];
      const fixed = frames[t].flips?.[s];
      const seg = problem.skeleton.segments[s];
      if (fixed && fixed !== (seg.a === p ? flipOf(camera, P, child, 0) : flipOf(camera, child, P, 0))) {
        const w = viewDirectionAt(camera, child);
        child = addScaled(child, w, -2 * dot(off, w));
      }
      positions[t][c] = child;
      continue;
    }
    const ray = limbRay(camera, P, frames[t].targets[p], target);
    const dir = ray.direction;
    const tc = (P[0] - ray.origin[0]) * dir[0] + (P[1] - ray.origin[1]) * dir[1] + (P[2] - ray.origin[2]) * dir[2];
    const w0 = ray.origin[0] + dir[0] * tc - P[0], w1 = ray.origin[1] + dir[1] * tc - P[1], w2 = ray.origin[2] + dir[2] * tc - P[2];
    const hl = Math.hypot(w0, w1, w2);
    h[t] = hl;
    d.set(dir, 3 * t);
    if (hl > 1e-12 * L) {
      e[3 * t] = w0 / hl;
      e[3 * t + 1] = w1 / hl;
      e[3 * t + 2] = w2 / hl;
    } else if (lastE >= 0) e.copyWithin(3 * t, 3 * lastE, 3 * lastE + 3);
    else e.set(anyPerpendicular(dir), 3 * t);
    lastE = t;
  }
}

/**
 * The viewing ray a limb's far end is looked for on, the limb hung from its parent placed at `P`:
 * through `P`'s projection plus the drawn limb vector (from the parent's drawn point
 * `parentDrawn` to `target`), or through `target` itself where the parent is undrawn or `P` out
 * of view.
 */
export function limbRay(camera: CameraFrame, P: WorldPoint, parentDrawn: PixelPoint | undefined, target: PixelPoint): Ray {
  const parentPx = parentDrawn ? projectPoint(camera, P) : null;
  return pixelRay(camera, parentDrawn && parentPx ? [parentPx[0] + target[0] - parentDrawn[0], parentPx[1] + target[1] - parentDrawn[1]] : target);
}

/** Frame t's vector of a track's flat per-frame directions ({@link SegmentTrack} e or d). */
export const vecAt = (v: Float64Array, t: number): Vec3 => [v[3 * t], v[3 * t + 1], v[3 * t + 2]];

/** Whether a limb's drawn lengths `h` stay within its length `L` though many come near it (see {@link EXACT_OVERSHOOT}). */
function neverOvershoots(h: Float64Array, drawn: Uint8Array, L: number): boolean {
  let near = 0;
  for (let t = 0; t < h.length; t++) {
    if (!drawn[t]) continue;
    if (h[t] > (1 + EXACT_OVERSHOOT) * L) return false;
    if (h[t] >= (1 - NEAR_PLANE) * L) near++;
  }
  return near >= NEAR_FRAMES;
}

/**
 * The proportion factor of a limb: the drawn-to-true length ratio it reaches in a share of its
 * frames ({@link proportionQuantile}) when that exceeds 1 + tolerance — a limb is never longer
 * than itself, so a sequence that keeps drawing it longer has it out of proportion — else 1. A
 * noisy drawing's factor is that ratio (its largest are the noise's); an exact one's is the
 * largest ratio within {@link ONE_OFF_RATIO} of it, read to the last pixel where the limb comes
 * nearest the picture plane, while a frame drawn longer still is too long on its own (the demo's
 * wrist dragged 110 px in one drawing of 19, its hips pinned: by the largest ratio its forearm
 * ×1.68 in every frame, the 18 others 6.9-8.3 px off; now 0.0).
 */
function proportionFactor(h: Float64Array, drawn: Uint8Array, L: number, tolerance: number, exact: boolean): number {
  const ratios = new Float64Array(h.length);
  let count = 0;
  for (let t = 0; t < h.length; t++) if (drawn[t]) ratios[count++] = h[t] / L;
  if (count < 10) return 1;
  const q = proportionQuantile(ratios.subarray(0, count));
  if (!(q > 1 + tolerance)) return 1;
  return exact ? largestWithin(ratios.subarray(0, count), q * ONE_OFF_RATIO) : q;
}


/**
 * How far (in noise levels) above the median of the five drawn lengths around it, and above the
 * limb's length, a rough drawing's length must lie to be a frame drawn long on its own, a spike.
 * The demo's forearm dragged 1.67x its length in one drawing, with 2 px of noise: 9 noise levels
 * (read with the spike in). On the accuracy bench (every third clip) the hand model has none; at
 * 5% and 10% only limbs 1-2 cm long whose jitter is about their length do (a finger read 4.29x
 * long in one frame), and no run moves by more than 0.03 mm.
 */
const SPIKE = 6;

/**
 * {@link proportionFactor} of a rough drawing's limb, judged on `hSmooth` (its drawn lengths `h`
 * smoothed to `noise`), or where some frames are spikes ({@link SPIKE}) on `h` smoothed without
 * them: the smoothing spreads a spike over the frames around, which then read as a share drawn
 * long (the demo with 2 px of noise, its wrist dragged 110 px in one drawing of 19: the forearm
 * ×1.15 throughout).
 */
function roughFactor(h: Float64Array, hSmooth: Float64Array, seen: Uint8Array, noise: number, L: number, tolerance: number): number {
  const kept = Uint8Array.from(seen);
  let spiked = false;
  const near: number[] = [];
  for (let t = 0; t < h.length; t++) {
    if (!seen[t]) continue;
    near.length = 0;
    for (let u = t - 1, n = 0; u >= 0 && n < 2; u--) if (seen[u]) (near.push(h[u]), n++);
    for (let u = t + 1, n = 0; u < h.length && n < 2; u++) if (seen[u]) (near.push(h[u]), n++);
    if (near.length < 4) continue;
    near.push(h[t]);
    near.sort((x, y) => x - y);
    if (h[t] - Math.max(near[2], L) > SPIKE * noise) (kept[t] = 0), (spiked = true);
  }
  if (!spiked) return proportionFactor(hSmooth, seen, L, tolerance, false);
  const calm = differenceNoise(h, kept) ?? noise;
  return proportionFactor(smoothToNoise(h, kept, calm), kept, L, tolerance, false);
}

/** The depth sign (+1 away along the ray, -1 toward) that realises the animator's flip for this segment. */
function signForFlip(
  problem: SolveProblem,
  P: WorldPoint,
  h: number,
  half: number,
  e: Vec3,
  d: Vec3,
  forward: boolean,
  flip: 'toward' | 'away',
): 1 | -1 {
  const tol = flipTolerance(problem);
  for (const sign of [1, -1] as const) {
    const child: WorldPoint = [P[0] + h * e[0] + sign * half * d[0], P[1] + h * e[1] + sign * half * d[1], P[2] + h * e[2] + sign * half * d[2]];
    const state = forward ? flipOf(problem.camera, P, child, tol) : flipOf(problem.camera, child, P, tol);
    if (state === flip) return sign;
  }
  return forward ? (flip === 'toward' ? -1 : 1) : flip === 'toward' ? 1 : -1;
}
