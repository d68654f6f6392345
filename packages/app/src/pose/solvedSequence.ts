import type { AutoResult, FrameInput, ProjectDocument, SegmentId } from '@flipbook3d/core';

/** What a sequence solve ran on: the frame range asked for (0-based, inclusive), the posed drawings in it and their inputs, the skeleton and camera. */
export interface SequenceInputs {
  from: number;
  to: number;
  frameIds: string[];
  frames: FrameInput[];
  skeleton: unknown;
  camera: unknown;
}

/** The last sequence solve, applied to every drawing it solved: what a re-solve after a flip or pin starts from. */
export interface SolvedSequence extends SequenceInputs {
  result: AutoResult;
  /** The project as the solve left it: a flip or pin carries through only from there (not after an undo of it, or a drag). */
  applied: ProjectDocument;
}

/** What changed since a solve: the limbs whose flips did, and whether any pin did. */
export interface SequenceChanges {
  segments: SegmentId[];
  pins: boolean;
}

/** Whether two lists of points (drawn targets, or pins) are the same, point by point. */
const samePoints = (a: readonly (readonly number[] | undefined)[], b: readonly (readonly number[] | undefined)[]) =>
  a.length === b.length && a.every((p, j) => (p && b[j] ? p.every((v, i) => v === b[j]![i]) : p === b[j]));

/** Whether two sequence inputs have the same drawn points: the same drawing, whatever its flips and pins. */
export const sameDrawing = (a: FrameInput, b: FrameInput): boolean => samePoints(a.targets, b.targets);

/**
 * What changed in the posed drawings `indices` of `doc` (with sequence inputs `frames`) since the
 * solve `last`: the limbs whose flips did and whether any pin did. Null where anything else did —
 * the skeleton, the camera, which drawings are posed or what is drawn on them — since then the
 * last solve says nothing about the new one.
 */
export function changesSince(last: SolvedSequence, doc: ProjectDocument, indices: number[], frames: FrameInput[]): SequenceChanges | null {
  if (last.skeleton !== doc.scene.skeleton || last.camera !== doc.scene.camera) return null;
  if (last.frameIds.length !== indices.length || indices.some((i, k) => doc.frames[i].id !== last.frameIds[k])) return null;
  const segments = new Set<SegmentId>();
  let pins = false;
  for (let k = 0; k < frames.length; k++) {
    const before = last.frames[k];
    const now = frames[k];
    if (!sameDrawing(before, now)) return null;
    if (!samePoints(before.pins ?? [], now.pins ?? [])) pins = true;
    const count = Math.max(before.flips?.length ?? 0, now.flips?.length ?? 0);
    for (let seg = 0; seg < count; seg++) if (before.flips?.[seg] !== now.flips?.[seg]) segments.add(seg);
  }
  return { segments: [...segments], pins };
}

/**
 * What a solve after `changes` can reuse of `last` (`AutoOptions.reuse`): where only flips changed,
 * the last result with those limbs to solve again. A pin can change the tree the solve walks (it
 * roots at a joint pinned in every frame), so after one the whole sequence is solved again.
 */
export function reuseOf(last: SolvedSequence, changes: SequenceChanges | null): { result: AutoResult; segments: SegmentId[] } | null {
  return changes && !changes.pins ? { result: last.result, segments: changes.segments } : null;
}
