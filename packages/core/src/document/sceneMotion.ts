import { COORDINATE_LIMIT, type WorldPoint } from '../math/vec3.ts';
import type { Skeleton } from '../skeleton/skeleton.ts';
import { documentSkeleton } from './documentSkeleton.ts';
import { posePositions } from './posePositions.ts';
import type { ProjectDocument } from './schema.ts';

/** Options of {@link sceneMotion}. */
export interface SceneMotionOptions {
  /** Output frame rate; default the scene's. Other rates sample the held drawings at their times. */
  fps: number | undefined;
}

/** What exporters need from a scene: its skeleton and every screen frame's 3D pose. */
export interface SceneMotion {
  skeleton: Skeleton;
  /** Document point id of each joint, by joint id. */
  pointIds: string[];
  /** Per output frame, every joint's position (metres, +Y up), by joint id. */
  frames: WorldPoint[][];
  fps: number;
  /** Per output frame, the index of the drawing on screen (see `filled` for where its pose came from). */
  drawing: number[];
  /**
   * Drawings (by index) with no 3D pose whose screen time shows the nearest posed drawing instead
   * (the earlier one on a tie). A pose that lacks points added to the skeleton since is no gap: it
   * is completed as the editor shows it ({@link posePositions}).
   */
  filled: number[];
}

/**
 * Most frames a motion may have — an export's, a keypoint import's, and a lift's unless it is
 * given another limit: over nine hours at 30 fps, far past any shot or footage.
 */
export const MAX_MOTION_FRAMES = 1_000_000;

/** The motion, or why there is none to export (a sentence). */
export type SceneMotionResult = { ok: true; value: SceneMotion } | { ok: false; error: string };

/**
 * A scene's motion in screen time: each drawing's pose (`scene.poses[frame.id].positions`)
 * held for `frame.hold` screen frames at `scene.fps`, optionally resampled to another rate.
 * Fails with a sentence when there is nothing to export: no skeleton, or no drawing posed; or when
 * the rate would leave fewer than 2 frames of several drawings.
 */
export function sceneMotion(doc: ProjectDocument, options: Partial<SceneMotionOptions> = {}): SceneMotionResult {
  const fps = options.fps ?? doc.scene.fps;
  if (!(Number.isFinite(fps) && fps > 0 && fps <= 1000)) return { ok: false, error: `fps: expected a frame rate above 0 and at most 1000, got ${fps}` };
  const view = documentSkeleton(doc.scene.skeleton);
  if (view.pointIds.length === 0) return { ok: false, error: 'the scene has no skeleton to export (build or import one first)' };
  const posed = doc.frames.map((f) => {
    const positions = doc.scene.poses[f.id]?.positions;
    return positions ? posePositions(view, positions) : null;
  });
  for (const [i, pose] of posed.entries()) {
    const j = pose?.findIndex((q) => q.some((v) => !(Math.abs(v) <= COORDINATE_LIMIT))) ?? -1;
    if (j >= 0) return { ok: false, error: `scene.poses["${doc.frames[i].id}"].positions["${view.pointIds[j]}"]: lies beyond ${COORDINATE_LIMIT} m of the origin, too far to export (${pose![j].join(', ')})` };
  }
  const posedIndices = posed.flatMap((p, i) => (p ? [i] : []));
  if (posedIndices.length === 0) return { ok: false, error: 'no drawing has a 3D pose yet (lift or pose the drawings first)' };
  const filled: number[] = [];
  const source = posed.map((p, i) => {
    if (p) return i;
    filled.push(i);
    let best = posedIndices[0];
    for (const k of posedIndices) if (Math.abs(k - i) < Math.abs(best - i)) best = k;
    return best;
  });

  // A hold the schema allows (any whole number) can still ask for more frames than memory holds.
  const screenFrames = doc.frames.reduce((n, f) => n + f.hold, 0);
  const outputFrames = fps === doc.scene.fps ? screenFrames : Math.round((screenFrames * fps) / doc.scene.fps);
  if (outputFrames > MAX_MOTION_FRAMES) {
    const longest = doc.frames.reduce((best, f, i) => (f.hold > doc.frames[best].hold ? i : best), 0);
    return { ok: false, error: `the animation would run ${outputFrames} frames, more than the ${MAX_MOTION_FRAMES} an export can hold (the longest hold: frames[${longest}].hold, ${doc.frames[longest].hold})` };
  }
  // A rate that leaves one frame exports a still of the first drawing: the motion was gone
  // without a word (the 1.54 s demo jump at 0.5 fps). Round(x) reaches 2 from x = 1.5.
  if (outputFrames < 2 && doc.frames.length > 1) {
    const seconds = screenFrames / doc.scene.fps;
    const lowest = Math.ceil(((1.5 * doc.scene.fps) / screenFrames) * 1000) / 1000;
    return { ok: false, error: `fps: at ${fps} fps the ${+seconds.toFixed(2)} s animation would be ${outputFrames} frame${outputFrames === 1 ? '' : 's'}, a still of its first drawing; give at least ${lowest} fps (2 frames)` };
  }
  // Screen frame → drawing, then output frame k at time k / fps shows the screen frame on at that time.
  const screen: number[] = [];
  doc.frames.forEach((f, i) => {
    for (let h = 0; h < f.hold; h++) screen.push(i);
  });
  const count = Math.max(1, outputFrames);
  const drawing: number[] = [];
  const frames: WorldPoint[][] = [];
  for (let k = 0; k < count; k++) {
    // The tiny bias keeps exact frame boundaries (k·sceneFps/fps a whole number) from rounding down.
    const t = Math.min(screen.length - 1, Math.floor((k * doc.scene.fps) / fps + 1e-9));
    drawing.push(screen[t]);
    frames.push(posed[source[screen[t]]]!.map((p): WorldPoint => [p[0], p[1], p[2]]));
  }
  return { ok: true, value: { skeleton: view.skeleton, pointIds: view.pointIds, frames, fps, drawing, filled } };
}
