import type { WorldPoint } from '../math/vec3.ts';
import { drawingRate } from '../solve/holds.ts';
import type { FrameInput } from '../solve/problem.ts';
import type { SkeletonView } from './documentSkeleton.ts';
import type { ProjectDocument } from './schema.ts';

/** The posed drawings of a document as the sequence solve's input. */
export interface DocumentSequence {
  /** Index in `doc.frames` of each solved drawing, in order. */
  indices: number[];
  /** One per solved drawing: its drawn targets, pins and explicit flips, indexed like `view`. */
  frames: FrameInput[];
  /**
   * Solved drawings per second: the scene's frame rate over the mean number of screen frames
   * from one solved drawing to the next, the last one's own `hold` counted too (each drawing
   * shows for its `hold`; `drawingRate`). A flipbook on twos at 24 fps has 12; the solve's motion
   * priors are per second of motion.
   */
  fps: number;
}

/**
 * Indices of the drawings from `from` to `to` (0-based, inclusive; clamped to the document) that
 * have a pose with at least one drawn target: the drawings a sequence solve reads.
 */
export function posedDrawings(doc: ProjectDocument, from = 0, to = doc.frames.length - 1): number[] {
  const indices: number[] = [];
  for (let i = Math.max(0, from); i <= Math.min(to, doc.frames.length - 1); i++) {
    const e = doc.scene.poses[doc.frames[i].id];
    if (e && Object.keys(e.targets).length) indices.push(i);
  }
  return indices;
}

/**
 * The {@link posedDrawings} from `from` to `to` as {@link FrameInput}s in `view`'s joint and
 * segment order — what the app's "Solve sequence" and `flipbook3d lift` of a project hand the
 * solver. Drawings without targets are left out (nothing to lift), so `indices` says where each
 * input came from.
 */
export function documentSequence(doc: ProjectDocument, view: SkeletonView, from = 0, to = doc.frames.length - 1): DocumentSequence {
  const indices = posedDrawings(doc, from, to);
  const frames = indices.map((i): FrameInput => {
    const e = doc.scene.poses[doc.frames[i].id];
    return {
      targets: view.pointIds.map((id) => e.targets[id]),
      pins: view.pointIds.map((id) => e.pins[id]),
      flips: view.segmentIds.map((id) => e.flips[id]),
    };
  });
  // Screen frame each drawing starts at, and where the last one solved stops showing.
  const start: number[] = [];
  for (let i = 0, at = 0; i < doc.frames.length; at += doc.frames[i].hold, i++) start.push(at);
  const last = indices[indices.length - 1];
  const end = last === undefined ? 0 : start[last] + doc.frames[last].hold;
  return { indices, frames, fps: drawingRate(doc.scene.fps, indices.map((i) => start[i]), end) };
}

/**
 * `doc` with the 3D poses a sequence solve found written into drawings `indices` (as
 * {@link documentSequence} gave them; `positions` in `view`'s joint order, one per index): each
 * drawing keeps its targets, pins, flips, key and eases. What the app's Solve sequence and `lift
 * --project` write.
 */
export function withSequencePoses(doc: ProjectDocument, view: SkeletonView, indices: readonly number[], positions: readonly WorldPoint[][]): ProjectDocument {
  const poses = { ...doc.scene.poses };
  indices.forEach((i, k) => {
    const id = doc.frames[i].id;
    poses[id] = { ...poses[id], positions: Object.fromEntries(view.pointIds.map((pid, j) => [pid, positions[k][j]])) };
  });
  return { ...doc, scene: { ...doc.scene, poses } };
}
