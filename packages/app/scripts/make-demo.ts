/// <reference types="node" />
/**
 * Generates the built-in demo scene, examples/jump.flipbook3d: a standing jump (stand, crouch,
 * leap, land) from real motion capture — CMU trial 01_01 "playground - forward jumps" as
 * converted by fairmotion — projected through the demo's drawing camera and drawn as pen strokes
 * by core's flipbookFromMotion (a seeded hand wobble, pressure that swells and fades like a real
 * pencil line).
 *
 * Run from the repository root: `npm run make-demo -w @flipbook3d/app`. The output is
 * deterministic, so re-running it gives a byte-identical file.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { addDemoShot } from './demoShot.ts';
import {
  bipedPriorsByName,
  builtDocument,
  bvhSkeletonPositions,
  cameraFrame,
  documentSkeleton,
  makeProblem,
  projectPoint,
  solveAuto,
  type BuiltPose,
  type DocumentSkeleton,
  type Frame,
  type RigidGroup,
  type Skeleton,
  bvhToSkeleton,
  flipbookFromMotion,
  parseBvh,
  serializeDocument,
  skeletonToDocument,
  type DocumentCamera,
  type Grid,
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

/**
 * The demo opens posed, as the thesis' Extended Figure 1: every drawing's nodes matched to the
 * drawn joints (the capture's projection, which the strokes trace) and lifted by the sequence
 * solve from the skeleton alone — automatic flips and all — so the 3D figure is the solver's
 * work, not the capture's. Every drawing is a key, as in the thesis' frame-by-frame workflow.
 */
function demoPoses(skeleton: Skeleton, rigidGroups: RigidGroup[], doc: DocumentSkeleton, frames: Frame[], world: WorldPoint[][]): Record<string, BuiltPose> {
  const camera = cameraFrame(CAMERA);
  const targets = world.map((pts) => pts.map((p) => {
    const px = projectPoint(camera, p);
    if (!px) throw new Error('make-demo: a joint is behind the drawing camera');
    return px.map((v) => Math.round(v * 100) / 100) as [number, number];
  }));
  const solved = solveAuto(makeProblem(skeleton, CAMERA), targets.map((t) => ({ targets: t })), { fps: FPS / HOLD, priors: bipedPriorsByName(skeleton), rigidGroups });
  const ids = doc.points.map((p) => p.id);
  return Object.fromEntries(frames.map((f, k) => [f.id, {
    targets: Object.fromEntries(ids.map((id, j) => [id, targets[k][j]])),
    pins: {},
    flips: {},
    key: true,
    positions: Object.fromEntries(ids.map((id, j) => [id, solved.frames[k].pose.positions[j]])),
  }]));
}

function main(): void {
  const parsed = parseBvh(readFileSync(CLIP, 'utf8'));
  if (!parsed.ok) throw new Error(`make-demo: ${parsed.error}`);
  const made = bvhToSkeleton(parsed.clip, { majorLimbs: true, names: 'biped' });
  if (!made.ok) throw new Error(`make-demo: ${made.error}`);
  const world: WorldPoint[][] = [];
  for (let f = FIRST_FRAME; f <= LAST_FRAME; f += STEP) {
    world.push(bvhSkeletonPositions(parsed.clip, made.mapping, f).map((p): WorldPoint => [p[0] - ORIGIN[0], p[1] - ORIGIN[1], p[2] - ORIGIN[2]]));
  }
  // The skeleton is built in the first drawing's standing pose, where the animator starts.
  const round = (v: number) => Math.round(v * 1e4) / 1e4;
  // With the rigid bodies the capture shows, which the app's Solve sequence chooses together.
  const skeleton = skeletonToDocument({
    joints: made.skeleton.joints.map((j, i) => ({ name: j.name, rest: world[0][i].map(round) as WorldPoint })),
    segments: made.skeleton.segments,
  }, '', made.mapping.rigidGroups);
  const frames = flipbookFromMotion(made.skeleton, world, CAMERA, { seed: 19910501, hold: HOLD, idPrefix: 'jump', floorY: 0 });
  // Posed against the skeleton as the app sees it (lengths from the rounded rest pose, its rigid groups).
  const view = documentSkeleton(skeleton);
  const poses = demoPoses(view.skeleton, view.rigidGroups, skeleton, frames, world);
  const built = builtDocument({ name: 'Jump (demo)', fps: FPS, camera: CAMERA, grid: GRID, skeleton, poses, frames });
  if (!built.ok) throw new Error(`make-demo: the generated document does not load: ${built.error}`);
  // The finished shot: costume, lights and a moving render camera (see demoShot.ts).
  const doc = addDemoShot(built.document);
  const text = serializeDocument(doc);
  writeFileSync(OUT, text);
  process.stdout.write(`wrote ${fileURLToPath(OUT)}: ${frames.length} drawings, ${(text.length / 1024).toFixed(0)} KB\n`);
}

main();
