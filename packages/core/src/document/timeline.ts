import { MAX_MOTION_FRAMES } from './sceneMotion.ts';
import type { ProjectDocument } from './schema.ts';

/*
 * Screen time vs drawings: drawing i is shown for `frames[i].hold` screen frames, so a
 * project's running time is the sum of holds. Times are whole screen frames from 0.
 */

/** Total running time in screen frames. */
export function screenLength(doc: ProjectDocument): number {
  let n = 0;
  for (const f of doc.frames) n += f.hold;
  return n;
}

/**
 * The longest exposure drawing `index` may be given with the project still exportable at its own
 * frame rate: the whole running time stays within {@link MAX_MOTION_FRAMES} screen frames.
 */
export function longestHold(doc: ProjectDocument, index: number): number {
  return MAX_MOTION_FRAMES - (screenLength(doc) - doc.frames[index].hold);
}

/** The screen frame on which drawing `index` first appears. */
export function drawingStart(doc: ProjectDocument, index: number): number {
  let t = 0;
  for (let i = 0; i < index && i < doc.frames.length; i++) t += doc.frames[i].hold;
  return t;
}

/**
 * The drawing on screen at screen frame `time`; times past the end show the last drawing and
 * negative times the first.
 */
export function drawingAtTime(doc: ProjectDocument, time: number): number {
  let end = 0;
  for (let i = 0; i < doc.frames.length; i++) {
    end += doc.frames[i].hold;
    if (time < end) return i;
  }
  return doc.frames.length - 1;
}
