import { posedDrawings, type ProjectDocument } from '@flipbook3d/core';
import { h } from '../ui/dom.ts';
import { CELL, STRIP_MARGIN } from '../ui/FrameStrip.ts';
import { flipColour, foreshortening } from './flipColour.ts';
import { framePose, type PoseRig } from './posing.ts';
import type { FrameNotes } from './solveWorker.ts';

/**
 * The selected limb along the timeline: over each posed drawing's cell, a bar in the limb's
 * colour there (red toward, purple away, brighter the more foreshortened — as its band), dashed
 * where the last sequence solve was unsure of it. Where the limb crosses the picture plane, and
 * so which stretch of frames to flip at once (Shift+R), reads off the strip.
 */
export class LimbTrack {
  readonly element = h('div', { class: 'limb-track' });
  private shown: { doc: ProjectDocument; segment: number | null; notes: ReadonlyMap<string, FrameNotes> } | null = null;

  /** Redraws the bars if the document, the selected limb or the solve's notes (a new map per solve) changed since the last time. */
  render(doc: ProjectDocument, rig: PoseRig | null, segment: number | null, notes: ReadonlyMap<string, FrameNotes>): void {
    const s = this.shown;
    if (s && s.doc === doc && s.segment === segment && s.notes === notes) return;
    this.shown = { doc, segment, notes };
    if (!rig || segment === null) {
      this.element.replaceChildren();
      return;
    }
    const seg = rig.view.skeleton.segments[segment];
    const bars = posedDrawings(doc).map((i) => {
      const p = framePose(rig, doc, i, []);
      const flip = p.flips[segment];
      const unsure = notes.get(doc.frames[i].id)?.uncertain.find((u) => u.segment === segment);
      const bar = h('div', {
        class: `limb-bar ${flip}${unsure ? ' unsure' : ''}`,
        dataset: { frame: String(i), flip },
        title: `Frame ${i + 1}: ${flip}${unsure ? ` (the solve was ${Math.round(unsure.confidence * 100)}% sure)` : ''}`,
      });
      bar.style.left = `${STRIP_MARGIN + i * CELL + 6}px`;
      bar.style.backgroundColor = flipColour(flip, foreshortening(rig.problem.camera, p.positions[seg.a], p.positions[seg.b], seg.length));
      return bar;
    });
    this.element.replaceChildren(...bars);
  }
}
