import { cameraFrame, cameraProblem, projectPoint } from '../../camera/camera.ts';
import { skeletonToDocument } from '../../document/documentSkeleton.ts';
import { FLIPBOOK_DEFAULTS, flipbookFromMotion, type FlipbookOptions } from '../../document/flipbookFromMotion.ts';
import { builtDocument, type BuiltPose } from '../../document/builtDocument.ts';
import { MIN_SEGMENT_LENGTH } from '../../document/sceneProblems.ts';
import type { DocumentCamera, DocumentPose, Grid, ProjectDocument } from '../../document/schema.ts';
import { distance, type WorldPoint } from '../../math/vec3.ts';
import { flipOf } from '../../solve/convertLine.ts';
import { figureHeight } from '../checkMotion.ts';
import { bvhSkeletonPositions, bvhToSkeleton } from './bvhToSkeleton.ts';
import { BVH_UP_AXES, type BvhUpAxis } from './bvhUpAxis.ts';
import { bvhWithPositionReading, POSITION_READINGS, type BvhPositionReading } from './bvhWithPositionReading.ts';
import { parseBvh, type BvhParseOptions } from './parseBvh.ts';

/** Options of {@link bvhToScene}; defaults in {@link BVH_SCENE_DEFAULTS}. */
export interface BvhSceneOptions {
  /**
   * `'major-limbs'`: the 19-point biped (needs a rig naming preset); `'full'`: every joint;
   * `'auto'`: the biped when a preset matches, else every joint.
   */
  skeleton: 'auto' | 'major-limbs' | 'full';
  /** Point names: biped names where a preset matches (`'biped'`), or the BVH joint names. */
  names: 'biped' | 'bvh';
  /** Keep End Sites as points in a full skeleton. */
  endSites: boolean;
  /** Metres per file unit, or `'guess'` from the figure's size. */
  metresPerUnit: number | 'guess';
  /** The file's up axis (as {@link exportScene}'s `upAxis` writes it); the scene is +Y up. */
  upAxis: BvhUpAxis;
  /** How position channels are read: see {@link BvhPositionReading}. */
  positionChannels: BvhPositionReading;
  /** The real capture rate, frames per second; default from the file's Frame Time (wrong in some files). */
  captureFps: number | undefined;
  /** Capture frames per drawing; default so the flipbook plays in real time at about 24 drawings per second. */
  step: number | undefined;
  /** First and last capture frame used (inclusive); default the whole clip. */
  firstFrame: number;
  lastFrame: number | undefined;
  /** The scene's frame rate; default real time (capture rate × hold ÷ step). */
  fps: number | undefined;
  /** The drawing camera; default a perspective camera fitted to the motion from `view`. */
  camera: DocumentCamera | undefined;
  /** Where the fitted camera looks from: in front (+Z, looking along -Z) or the side (+X, looking along -X). */
  view: 'front' | 'side';
  /** Added to every captured position (metres), to place the motion in a scene; see {@link standAt}. */
  offset: WorldPoint;
  /** Most drawings made: a longer clip is refused with a hint to raise `step`. */
  maxDrawings: number;
  /** The stick-figure drawing's look (seed, wobble, hold…). */
  flipbook: Partial<FlipbookOptions>;
  /** The project's name. */
  name: string;
  /** Parser limits. */
  parse: Partial<BvhParseOptions>;
  /** Called after each drawing's pose, for progress on long clips. */
  onProgress: ((done: number, total: number) => void) | undefined;
}

/** Defaults for {@link BvhSceneOptions}. */
export const BVH_SCENE_DEFAULTS: BvhSceneOptions = {
  skeleton: 'auto',
  names: 'biped',
  endSites: true,
  metresPerUnit: 'guess',
  upAxis: 'Y',
  positionChannels: 'auto',
  captureFps: undefined,
  step: undefined,
  firstFrame: 0,
  lastFrame: undefined,
  fps: undefined,
  camera: undefined,
  view: 'front',
  offset: [0, 0, 0],
  maxDrawings: 5000,
  flipbook: {},
  name: 'Motion capture',
  parse: {},
  onProgress: undefined,
};

/** The scene made from a clip, and how it was read. */
export interface BvhScene {
  document: ProjectDocument;
  /** The rig naming preset that matched, if any. */
  family: string | undefined;
  /** Whether the skeleton is the 19-point biped. */
  majorLimbs: boolean;
  /** Capture frame of each drawing. */
  captureFrames: number[];
  captureFps: number;
  /** Whether position channels replaced the OFFSETs (Blender's reading) rather than adding to them. */
  positionsReplace: boolean;
}

/** The scene, or why the clip could not become one (a sentence naming the field or line). */
export type BvhSceneResult = { ok: true; value: BvhScene } | { ok: false; error: string };

/**
 * A complete project from a BVH clip: its skeleton (the biped when a rig preset matches, else
 * every joint; built in the first used frame's pose, with the rigid groups the capture shows),
 * one stick-figure drawing per `step` capture frames seen through the drawing camera, and each
 * drawing's pose — targets (the points' projections), flips read off the capture, and the
 * captured 3D positions. Never throws on bad input: a damaged file or an option out of range
 * gives `{ ok: false, error }`.
 */
export function bvhToScene(text: string, options: Partial<BvhSceneOptions> = {}): BvhSceneResult {
  const o = { ...BVH_SCENE_DEFAULTS, ...options };
  const parsed = parseBvh(text, o.parse);
  if (!parsed.ok) return parsed;
  if (!POSITION_READINGS.includes(o.positionChannels)) return { ok: false, error: `positionChannels: expected ${POSITION_READINGS.join(', ')}, got ${JSON.stringify(o.positionChannels)}` };
  const clip = bvhWithPositionReading(parsed.clip, o.positionChannels);
  if (clip.frameCount === 0) return { ok: false, error: 'the file has no motion frames' };
  // Frame Time is usually written rounded (0.008333 for 120 fps): a rate within 0.01 of a whole number is that number.
  const headerFps = 1 / clip.frameTime;
  const captureFps = o.captureFps ?? (Math.abs(headerFps - Math.round(headerFps)) < 0.01 ? Math.round(headerFps) : headerFps);
  if (!(Number.isFinite(captureFps) && captureFps > 0 && captureFps <= 10_000)) {
    return { ok: false, error: `captureFps: expected a capture rate above 0 and at most 10000 frames per second, got ${captureFps}` };
  }
  const hold = o.flipbook.hold ?? FLIPBOOK_DEFAULTS.hold;
  if (!(Number.isInteger(hold) && hold >= 1 && hold <= 100)) return { ok: false, error: `hold: expected a whole number from 1 to 100, got ${hold}` };
  const step = o.step ?? Math.max(1, Math.round((captureFps * hold) / 24));
  if (!(Number.isInteger(step) && step >= 1)) return { ok: false, error: `step: expected a whole number of at least 1, got ${step}` };
  const last = o.lastFrame ?? clip.frameCount - 1;
  if (!(Number.isInteger(o.firstFrame) && o.firstFrame >= 0 && o.firstFrame < clip.frameCount)) {
    return { ok: false, error: `firstFrame: expected a frame from 0 to ${clip.frameCount - 1}, got ${o.firstFrame}` };
  }
  if (!(Number.isInteger(last) && last >= o.firstFrame && last < clip.frameCount)) {
    return { ok: false, error: `lastFrame: expected a frame from ${o.firstFrame} to ${clip.frameCount - 1}, got ${last}` };
  }
  const fps = o.fps ?? (captureFps * hold) / step;
  if (!(Number.isFinite(fps) && fps >= 1 && fps <= 120)) {
    return { ok: false, error: `fps: the scene would play at ${fps} frames per second; expected 1 to 120 (set fps, or change step)` };
  }
  const captureFrames: number[] = [];
  for (let f = o.firstFrame; f <= last; f += step) captureFrames.push(f);
  if (captureFrames.length > o.maxDrawings) {
    return { ok: false, error: `the clip would make ${captureFrames.length} drawings, more than the limit of ${o.maxDrawings}; take every Nth frame with a larger step` };
  }
  if (!BVH_UP_AXES.includes(o.upAxis)) return { ok: false, error: `upAxis: expected ${BVH_UP_AXES.join(' or ')}, got ${JSON.stringify(o.upAxis)}` };
  if (o.camera && cameraProblem(o.camera)) return { ok: false, error: `camera: ${cameraProblem(o.camera)}` };

  let majorLimbs = o.skeleton !== 'full';
  const skeletonOptions = { names: o.names, endSites: o.endSites, metresPerUnit: o.metresPerUnit, upAxis: o.upAxis, restFrame: o.firstFrame };
  let made = bvhToSkeleton(clip, { ...skeletonOptions, majorLimbs });
  if (!made.ok && o.skeleton === 'auto') {
    majorLimbs = false;
    made = bvhToSkeleton(clip, { ...skeletonOptions, majorLimbs });
  }
  if (!made.ok) return made;
  const { skeleton, mapping } = made;
  if (skeleton.joints.length === 0) return { ok: false, error: 'the file has no joints' };

  // 0.1 µm keeps files short yet rigid segments rigid to well within the exporters' stretch tolerance.
  const round = (v: number) => Math.round(v * 1e7) / 1e7;
  const [ox, oy, oz] = o.offset;
  if (![ox, oy, oz].every(Number.isFinite)) return { ok: false, error: `offset: expected three finite numbers, got ${JSON.stringify(o.offset)}` };
  const world = captureFrames.map((f) => bvhSkeletonPositions(clip, mapping, f).map((p): WorldPoint => [round(p[0] + ox), round(p[1] + oy), round(p[2] + oz)]));
  // A joint that position channels move off the point it starts on has no length to keep.
  const collapsed = skeleton.segments.find((seg) => !(distance(world[0][seg.a], world[0][seg.b]) >= MIN_SEGMENT_LENGTH));
  if (collapsed) {
    const [a, b] = [skeleton.joints[collapsed.a].name, skeleton.joints[collapsed.b].name];
    return { ok: false, error: `joint "${b}" starts where "${a}" is (capture frame ${captureFrames[0]}) and moves off it later: a segment needs its length in the first frame used (start at a frame where it is off)` };
  }
  const camera = o.camera ?? fitCamera(world, o.view);
  const grid = fitGrid(world, o.view);
  const frames = flipbookFromMotion(skeleton, world, camera, { ...o.flipbook, hold });
  const docSkeleton = skeletonToDocument({ joints: skeleton.joints.map((j, i) => ({ ...j, rest: world[0][i] })), segments: skeleton.segments }, '', mapping.rigidGroups);
  const view = cameraFrame(camera);
  const tolerance = 1e-9 * (figureHeight(skeleton) || 1);
  const poses: Record<string, BuiltPose> = {};
  frames.forEach((frame, k) => {
    const pos = world[k];
    const targets: DocumentPose['targets'] = {};
    const positions: DocumentPose['positions'] = {};
    docSkeleton.points.forEach((p, j) => {
      positions[p.id] = pos[j];
      const px = projectPoint(view, pos[j]);
      if (px) targets[p.id] = [Math.round(px[0] * 1000) / 1000, Math.round(px[1] * 1000) / 1000];
    });
    const flips: DocumentPose['flips'] = {};
    docSkeleton.segments.forEach((s, i) => {
      const seg = skeleton.segments[i];
      flips[s.id] = flipOf(view, pos[seg.a], pos[seg.b], tolerance) ?? 'toward';
    });
    poses[frame.id] = { targets, pins: {}, flips, key: true, positions };
    o.onProgress?.(k + 1, frames.length);
  });
  const built = builtDocument({ name: o.name, fps, camera, grid, skeleton: docSkeleton, poses, frames });
  if (!built.ok) return built;
  return { ok: true, value: { document: built.document, family: mapping.family, majorLimbs, captureFrames, captureFps, positionsReplace: clip.restatesOffsets } };
}

/** Bounding box of every point of every frame. */
function bounds(frames: readonly WorldPoint[][]): { lo: WorldPoint; hi: WorldPoint } {
  const lo: WorldPoint = [Infinity, Infinity, Infinity];
  const hi: WorldPoint = [-Infinity, -Infinity, -Infinity];
  for (const f of frames) {
    for (const p of f) {
      for (let k = 0; k < 3; k++) {
        lo[k] = Math.min(lo[k], p[k]);
        hi[k] = Math.max(hi[k], p[k]);
      }
    }
  }
  return { lo, hi };
}

/**
 * A 1920 x 1080, 35° perspective camera looking level at the middle of the motion's bounding
 * box, far enough back that the box's near face fills at most 90% of the sheet — so every point
 * of every frame is on the sheet (points further back project nearer the middle).
 */
function fitCamera(frames: readonly WorldPoint[][], view: 'front' | 'side'): DocumentCamera {
  const { lo, hi } = bounds(frames);
  const centre: WorldPoint = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
  const across = view === 'front' ? 0 : 2;
  const along = view === 'front' ? 2 : 0;
  const halfW = Math.max(0.25, (hi[across] - lo[across]) / 2);
  const halfH = Math.max(0.5, (hi[1] - lo[1]) / 2);
  const halfD = (hi[along] - lo[along]) / 2;
  const width = 1920;
  const height = 1080;
  const fovY = 35;
  const t = Math.tan(((fovY / 2) * Math.PI) / 180);
  const distance = halfD + Math.max(halfH / t, halfW / (t * (width / height))) / 0.9;
  const position: WorldPoint = [...centre];
  position[along] += distance;
  return { projection: 'perspective', position, target: centre, up: [0, 1, 0], fovY, width, height };
}

/** A construction grid through the motion's middle, facing the camera, a little larger than the motion, in 10 cm cells. */
function fitGrid(frames: readonly WorldPoint[][], view: 'front' | 'side'): Grid {
  const { lo, hi } = bounds(frames);
  const across = view === 'front' ? 0 : 2;
  const size = Math.max(2, Math.ceil(Math.max(hi[across] - lo[across], hi[1] - lo[1]) * 1.2 * 10) / 10);
  return {
    origin: [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2],
    rotation: view === 'front' ? [0, 0, 0] : [0, 90, 0],
    width: size,
    height: size,
    divisions: Math.min(400, Math.round(size / 0.1)),
  };
}

/**
 * The offset that stands a captured figure at `spot`: its joints' mean (x, z) moves onto the
 * spot's (x, z) and its lowest joint onto the spot's height (the floor). `pose` is the figure's
 * first frame, so the motion then travels from there as captured.
 */
export function standAt(pose: readonly WorldPoint[], spot: WorldPoint): WorldPoint {
  if (pose.length === 0) return [0, 0, 0];
  let x = 0;
  let z = 0;
  let low = Infinity;
  for (const p of pose) {
    x += p[0] / pose.length;
    z += p[2] / pose.length;
    low = Math.min(low, p[1]);
  }
  return [spot[0] - x, spot[1] - low, spot[2] - z];
}
