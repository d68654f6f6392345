/// <reference types="node" />
/**
 * Generates the built-in demo scene, examples/jump.flipbook3d: a standing jump (stand, crouch,
 * leap, land) from real motion capture — CMU trial 01_01 "playground - forward jumps" as
 * converted by fairmotion — projected through the demo's drawing camera and drawn as pen strokes
 * with a seeded hand wobble and pressure that swells and fades like a real pencil line.
 *
 * Run from the repository root: `npm run make-demo -w @flipbook3d/app`. The output is
 * deterministic, so re-running it gives a byte-identical file.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import {
  bvhSkeletonPositions,
  bvhToSkeleton,
  cameraFrame,
  CURRENT_VERSION,
  parseBvh,
  parseDocument,
  projectPoint,
  serializeDocument,
  skeletonToDocument,
  type DocumentCamera,
  type DocumentSkeleton,
  type Frame,
  type Grid,
  type PixelPoint,
  type ProjectDocument,
  type Stroke,
  type StrokePoint,
  type WorldPoint,
} from '@flipbook3d/core';

const CLIP = new URL('../../../../shared/data/mocap/facebookresearch__fairmotion/cmu_01_01_playground_forward_jumps.bvh', import.meta.url);
const OUT = new URL('../../../examples/jump.flipbook3d', import.meta.url);

/** The first jump of the clip (120 fps): standing 20-40, crouch 50-90, airborne 100-150, landing 160-170, recovered by 200. */
const FIRST_FRAME = 20;
const LAST_FRAME = 200;
/** 10 capture frames at 120 fps = 1/12 s: with a hold of 2 at 24 fps the demo plays in real time, on twos. */
const STEP = 10;
const FPS = 24;
const HOLD = 2;

/** Moves the capture so the jump is centred on the world origin (x, z) with the floor at y = 0. */
const ORIGIN: WorldPoint = [0.57, 0, -0.74];

/** The demo's drawing camera: side-on from the figure's left, slightly above hip height. */
const CAMERA: DocumentCamera = {
  projection: 'perspective',
  position: [-4, 1.2, 0],
  target: [0, 1, 0],
  up: [0, 1, 0],
  fovY: 35,
  width: 1920,
  height: 1080,
};

/** The construction grid, in the plane the figure jumps in (world YZ), facing the camera: 2.4 m square, 10 cm cells. */
const GRID: Grid = { origin: [0, 1.1, 0], rotation: [0, -90, 0], width: 2.4, height: 2.4, divisions: 24 };

/** mulberry32: a tiny seeded generator, so the wobble is the same on every run. */
function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const round = (v: number, d: number) => Math.round(v * 10 ** d) / 10 ** d;

/**
 * A hand-drawn line through `path` (pixels): resampled every 9 pixels or so, pushed sideways by a
 * slow seeded wave plus a little jitter, overshooting its ends slightly, with pressure rising,
 * holding and lifting off, and times from a drawing speed of about 1.4 px/ms.
 */
function penLine(path: PixelPoint[], random: () => number, wobble: number): StrokePoint[] {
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
    const envelope = Math.min(1, u / 0.15, (1 - u) / 0.2);
    const pressure = Math.min(1, Math.max(0.05, 0.2 + (base - 0.2) * envelope + (random() - 0.5) * 0.06));
    out.push([round(x - (ty / tl) * sway, 2), round(y + (tx / tl) * sway, 2), round(pressure, 3), Math.round(travelled / 1.4)]);
  });
  return out;
}

/** A hand-drawn loop for the head: a circle that does not quite close, then overlaps a little. */
function headLoop(centre: PixelPoint, radius: number, random: () => number): PixelPoint[] {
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

function main(): void {
  const parsed = parseBvh(readFileSync(CLIP, 'utf8'));
  if (!parsed.ok) throw new Error(`make-demo: ${parsed.error}`);
  const made = bvhToSkeleton(parsed.clip, { majorLimbs: true, names: 'biped' });
  if (!made.ok) throw new Error(`make-demo: ${made.error}`);
  const byName = new Map(made.skeleton.joints.map((j, i) => [j.name, i]));
  const camera = cameraFrame(CAMERA);
  const random = rng(19910501);

  const frames: Frame[] = [];
  let skeleton: DocumentSkeleton | null = null;
  for (let f = FIRST_FRAME, k = 0; f <= LAST_FRAME; f += STEP, k++) {
    const world = bvhSkeletonPositions(parsed.clip, made.mapping, f).map((p): WorldPoint => [p[0] - ORIGIN[0], p[1] - ORIGIN[1], p[2] - ORIGIN[2]]);
    // The skeleton is built in the first drawing's standing pose, where the animator starts.
    skeleton ??= skeletonToDocument({
      joints: made.skeleton.joints.map((j, i) => ({ name: j.name, rest: world[i].map((v) => round(v, 4)) as WorldPoint })),
      segments: made.skeleton.segments,
    });
    const px = (name: string): PixelPoint => {
      const p = projectPoint(camera, world[byName.get(name)!]);
      if (!p) throw new Error(`make-demo: ${name} is behind the camera in frame ${f}`);
      return p;
    };
    const depth = (name: string) => world[byName.get(name)!][0];
    // Limbs on the far side of the body (larger x, away from the camera) get a lighter line.
    const side = (s: 'left' | 'right') => (depth(`${s}Hip`) > depth(s === 'left' ? 'rightHip' : 'leftHip') ? 0.8 : 1);
    const chains: [string[], number][] = [
      [['leftHip', 'leftKnee', 'leftAnkle', 'leftToe'], side('left')],
      [['rightHip', 'rightKnee', 'rightAnkle', 'rightToe'], side('right')],
      [['leftHip', 'hips', 'rightHip'], 1],
      [['hips', 'spine', 'chest', 'neck', 'head'], 1],
      [['leftShoulder', 'leftElbow', 'leftWrist'], side('left')],
      [['rightShoulder', 'rightElbow', 'rightWrist'], side('right')],
      [['leftShoulder', 'chest', 'rightShoulder'], 1],
    ];
    const headPx = px('head');
    const neckPx = px('neck');
    const headR = Math.hypot(headPx[0] - neckPx[0], headPx[1] - neckPx[1]) * 1.25;
    const tilt = Math.atan2(headPx[1] - neckPx[1], headPx[0] - neckPx[0]);
    const headCentre: PixelPoint = [headPx[0] + Math.cos(tilt) * headR * 0.85, headPx[1] + Math.sin(tilt) * headR * 0.85];

    const clean: Stroke[] = chains.map(([names, weight], i) => ({
      id: `d${k}c${i}`,
      color: '#1d1d24',
      size: round(5.5 * weight, 2),
      points: penLine(names.map(px), random, 1.2),
    }));
    clean.push({ id: `d${k}head`, color: '#1d1d24', size: 5, points: penLine(headLoop(headCentre, headR, random), random, 0.4) });

    // The rough layer: a quick pencil shadow mark on the floor under the figure.
    const ground = world[byName.get('hips')!];
    const floor = [-0.35, 0.35].map((dz) => projectPoint(camera, [ground[0], 0, ground[2] + dz])!);
    const rough: Stroke[] = [{ id: `d${k}r0`, color: '#8a8f99', size: 3, points: penLine(floor, random, 0.8) }];

    frames.push({ id: `jump${String(k).padStart(2, '0')}`, hold: HOLD, layers: { rough: { strokes: rough }, clean: { strokes: clean } } });
  }

  const doc: ProjectDocument = {
    format: 'flipbook3d',
    version: CURRENT_VERSION,
    name: 'Jump (demo)',
    scene: { fps: FPS, camera: CAMERA, skeleton: skeleton!, grid: GRID, poses: {} },
    layerSettings: { rough: { visible: true, locked: false }, clean: { visible: true, locked: false } },
    reference: null,
    frames,
  };
  const text = serializeDocument(doc);
  const check = parseDocument(text);
  if (!check.ok) throw new Error(`make-demo: the generated document does not load: ${check.error.message}`);
  writeFileSync(OUT, text);
  process.stdout.write(`wrote ${fileURLToPath(OUT)}: ${frames.length} drawings, ${(text.length / 1024).toFixed(0)} KB\n`);
}

main();
