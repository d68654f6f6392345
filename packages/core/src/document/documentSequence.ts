import type { FrameInput } from '../solve/problem.ts';
import type { SkeletonView } from './documentSkeleton.ts';
import type { ProjectDocument } from './schema.ts';

/** The posed drawings of a document as the sequence solve's input. */
export interface DocumentSequence {
  /** Index in `doc.frames` of each solved drawing, in order. */
  indices: number[];
  /** One per solved drawing: its drawn targets, pins and explicit flips, indexed like `view`. */
  frames: FrameInput[];
}

/**
 * The drawings from `from` to `to` (0-based, inclusive; clamped to the document) that have a pose
 * with at least one drawn target, as {@link FrameInput}s in `view`'s joint and segment order —
 * what the app's "Solve sequence" and `flipbook3d lift` of a project hand the solver. Drawings
 * without targets are left out (nothing to lift), so `indices` says where each input came from.
 */
export function documentSequence(doc: ProjectDocument, view: SkeletonView, from = 0, to = doc.frames.length - 1): DocumentSequence {
  const indices: number[] = [];
  const frames: FrameInput[] = [];
  for (let i = Math.max(0, from); i <= Math.min(to, doc.frames.length - 1); i++) {
    const e = doc.scene.poses[doc.frames[i].id];
    if (!e || !Object.keys(e.targets).length) continue;
    indices.push(i);
    frames.push({
      targets: view.pointIds.map((id) => e.targets[id]),
      pins: view.pointIds.map((id) => e.pins[id]),
      flips: view.segmentIds.map((id) => e.flips[id]),
    });
  }
  return { indices, frames };
}
