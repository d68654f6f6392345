/// <reference types="node" />
/**
 * Test and benchmark harness: turns a shared mocap clip into "drawings" — the true 3D joints
 * projected through a camera, optionally with a noise model — plus the truth to score against.
 */
import type { Camera } from '../src/camera/camera.ts';
import { cameraFrame, projectPoint } from '../src/camera/camera.ts';
import { bvhSkeletonPositions, bvhToSkeleton, type BvhSkeletonMapping } from '../src/formats/bvh/bvhToSkeleton.ts';
import { parseBvh } from '../src/formats/bvh/parseBvh.ts';
import { distance, type PixelPoint, type WorldPoint } from '../src/math/vec3.ts';
import type { Flip } from '../src/skeleton/pose.ts';
import type { JointId, Skeleton } from '../src/skeleton/skeleton.ts';
import { spanningTree } from '../src/skeleton/spanningTree.ts';
import { flipOf } from '../src/solve/convertLine.ts';
import type { FrameInput } from '../src/solve/problem.ts';
import { readMocapClip, type MocapClip } from './mocapClips.ts';

/** A clip as a rigid point skeleton with its true per-frame joint positions (metres, 1.7 m figure). */
export interface MocapTruth {
  clip: MocapClip;
  skeleton: Skeleton;
  mapping: BvhSkeletonMapping;
  /** Per frame (resampled to `fps`), per joint. */
  frames: WorldPoint[][];
  fps: number;
  /** Joints scored (the major limbs, when the rig names them). */
  scored: JointId[];
  root: JointId;
}

/**
 * Loads a clip as a full point skeleton (every BVH joint, zero-length links merged, End Sites only
 * if asked: every link is rigid), resampled to `fps` by taking the nearest captured frame. With
 * `biped`, as the 19-point biped instead (the major limbs under canonical names, as `from-bvh
 * --skeleton major-limbs` and the app's biped template have it).
 */
export function loadMocapTruth(clip: MocapClip, fps = 30, maxFrames = Infinity, options: { endSites?: boolean; biped?: boolean } = {}): MocapTruth {
  const parsed = parseBvh(readMocapClip(clip));
  if (!parsed.ok) throw new Error(`${clip.file}: ${parsed.error}`);
  const made = bvhToSkeleton(parsed.clip, options.biped ? { majorLimbs: true, names: 'biped' } : { endSites: options.endSites ?? false, names: 'bvh' });
  if (!made.ok) throw new Error(`${clip.file}: ${made.error}`);
  const step = clip.trueFps / fps;
  const frames: WorldPoint[][] = [];
  for (let f = 0; Math.round(f * step) < parsed.clip.frameCount && frames.length < maxFrames; f++) {
    frames.push(bvhSkeletonPositions(parsed.clip, made.mapping, Math.round(f * step)));
  }
  const scoredSet = Object.values(made.mapping.bipedJoint) as JointId[];
  const root = made.mapping.bipedJoint.hips ?? 0;
  // The rest pose is frame 0 of the clip, so its lengths are the figure's.
  return {
    clip,
    skeleton: made.skeleton,
    mapping: made.mapping,
    frames,
    fps,
    scored: scoredSet.length ? scoredSet : made.skeleton.joints.map((_, j) => j),
    root,
  };
}

/** The four benchmark views: side, three-quarter, front (perspective) and a three-quarter orthographic. */
export function benchmarkCameras(truth: MocapTruth): { name: string; camera: Camera }[] {
  let cx = 0, cy = 0, cz = 0, n = 0;
  let reach = 0;
  for (const f of truth.frames) {
    const r = f[truth.root];
    cx += r[0]; cy += r[1]; cz += r[2]; n++;
  }
  const c: WorldPoint = [cx / n, cy / n, cz / n];
  for (const f of truth.frames) for (const p of f) reach = Math.max(reach, Math.hypot(p[0] - c[0], p[2] - c[2]));
  const dist = reach + 4;
  const at = (az: number, h = 0.3): WorldPoint => [c[0] + dist * Math.sin(az), c[1] + h, c[2] + dist * Math.cos(az)];
  const base = { target: c, up: [0, 1, 0] as [number, number, number], width: 1920, height: 1080 };
  const fovY = (2 * Math.atan((reach + 1.2) / dist) * 180) / Math.PI;
  return [
    { name: 'side', camera: { ...base, projection: 'perspective', position: at(Math.PI / 2), fovY } },
    { name: 'three-quarter', camera: { ...base, projection: 'perspective', position: at(Math.PI / 4), fovY } },
    { name: 'front', camera: { ...base, projection: 'perspective', position: at(0), fovY } },
    { name: 'orthographic', camera: { ...base, projection: 'orthographic', position: at(-Math.PI / 4, 1.5), viewHeight: 2 * (reach + 1.2) } },
  ];
}

/** A seeded normal-deviate source (mulberry32 + Box–Muller), so benchmark drawings repeat exactly. */
export function seededNormal(seed: number): () => number {
  let s = seed >>> 0;
  const uniform = () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return () => Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());
}

/**
 * How drawn limbs deviate from the truth. `white`: the issue's model — every drawn limb vector
 * scaled by 1 + ε, ε ~ N(0, lengthSigma), independently per frame, from the root outward, plus
 * jitter ~ N(0, jitterPx) on each point. `hand`: see README — errors a person makes, correlated in
 * time: a fixed proportion error per limb, a slowly wandering one, a wandering overall scale.
 *
 * `scaleWalk` (any kind): each whole frame is also scaled about the root's drawn point by 1 + η_t,
 * η a random walk (η_0 = 0, steps ~ N(0, scaleWalk)) — a hand whose drawing size drifts from frame
 * to frame, for testing per-frame drawing-scale estimation. Absent, no random numbers are drawn for
 * it, so the other models' drawings stay as they were.
 */
export type NoiseModel = (
  | { kind: 'exact' }
  | { kind: 'white'; lengthSigma: number; jitterPx: number }
  | { kind: 'hand'; biasSigma: number; driftSigma: number; scaleSigma: number; jitterPx: number }
) & { scaleWalk?: number };

/** Draws every frame of `truth` through `camera` with `noise`; the root is pinned to its true position. */
export function drawMocap(truth: MocapTruth, camera: Camera, noise: NoiseModel, seed = 1): FrameInput[] {
  const frame = cameraFrame(camera);
  const randn = seededNormal(seed);
  const { order, parent } = spanningTree(truth.skeleton, truth.root);
  const n = truth.skeleton.joints.length;
  const bias = new Float64Array(n);
  const drift = new Float64Array(n);
  let scaleDrift = 0;
  if (noise.kind === 'hand') for (let j = 0; j < n; j++) bias[j] = noise.biasSigma * randn();
  const rho = 0.9;
  let walk = 0;
  return truth.frames.map((pts, f) => {
    const truePx = pts.map((p) => projectPoint(frame, p)) as (PixelPoint | null)[];
    const targets: (PixelPoint | undefined)[] = new Array(n);
    if (noise.kind === 'hand') scaleDrift = rho * scaleDrift + Math.sqrt(1 - rho * rho) * noise.scaleSigma * randn();
    for (const j of order) {
      const t = truePx[j];
      if (!t) continue;
      const p = parent[j];
      if (p < 0 || noise.kind === 'exact' || !targets[p] || !truePx[p]) {
        targets[j] = [t[0], t[1]];
        continue;
      }
      let k: number;
      if (noise.kind === 'white') k = 1 + noise.lengthSigma * randn();
      else {
        drift[j] = rho * drift[j] + Math.sqrt(1 - rho * rho) * noise.driftSigma * randn();
        k = (1 + bias[j] + drift[j]) * (1 + scaleDrift);
      }
      const pp = targets[p]!;
      const tp = truePx[p]!;
      targets[j] = [pp[0] + k * (t[0] - tp[0]), pp[1] + k * (t[1] - tp[1])];
    }
    if (noise.kind !== 'exact') {
      for (const j of order) {
        if (j === truth.root || !targets[j]) continue;
        targets[j] = [targets[j]![0] + noise.jitterPx * randn(), targets[j]![1] + noise.jitterPx * randn()];
      }
    }
    const centre = targets[truth.root];
    if (noise.scaleWalk !== undefined && centre) {
      if (f > 0) walk += noise.scaleWalk * randn();
      const k = 1 + walk;
      for (const j of order) {
        const t = targets[j];
        if (j !== truth.root && t) targets[j] = [centre[0] + k * (t[0] - centre[0]), centre[1] + k * (t[1] - centre[1])];
      }
    }
    const pins: (WorldPoint | undefined)[] = new Array(n);
    pins[truth.root] = pts[truth.root];
    return { targets, pins };
  });
}

/** The gap between a choice's two solutions above which a wrong one counts (a press, a wrong run): 3.4 cm on a 1.7 m figure, as the issue counts them. */
export const pressGap = (truth: MocapTruth): number => 0.034 * (truth.mapping.figureHeight / 1.7);

/** Every segment's true toward/away state per frame (`toward` where a limb lies in the screen plane). */
export function trueFlips(truth: MocapTruth, camera: Camera): Flip[][] {
  const frame = cameraFrame(camera);
  return truth.frames.map((pts) => truth.skeleton.segments.map((s) => flipOf(frame, pts[s.a], pts[s.b], 0) ?? 'toward'));
}

/** Mean distance between reconstructed and true scored joints over all frames, metres. */
export function mpjpe(truth: MocapTruth, solved: WorldPoint[][]): number {
  let sum = 0;
  let n = 0;
  truth.frames.forEach((pts, f) => {
    for (const j of truth.scored) {
      sum += distance(pts[j], solved[f][j]);
      n++;
    }
  });
  return sum / n;
}
