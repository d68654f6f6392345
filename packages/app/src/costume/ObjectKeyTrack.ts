import { CHANNEL_NAMES, drawingAtTime, drawingStart } from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import type { Session } from '../state/Session.ts';
import { h } from '../ui/dom.ts';
import { CELL, STRIP_MARGIN } from '../ui/FrameStrip.ts';
import type { CostumeSession } from './CostumeSession.ts';

/**
 * The selected object's keys on the timeline: a small diamond per key time (all channels),
 * under the frame strip's cells, placed within its drawing's cell by the time into its hold.
 * A click on one goes to its drawing.
 */
export class ObjectKeyTrack {
  readonly element: HTMLDivElement;

  constructor(
    private store: DocumentStore,
    private session: Session,
    private costume: CostumeSession,
  ) {
    this.element = h('div', { class: 'object-key-track' });
    store.subscribe(() => this.render());
    costume.subscribe(() => this.render());
  }

  render(): void {
    const doc = this.store.document;
    const o = doc.scene.objects.find((x) => x.id === this.costume.state.selected);
    const times = new Map<number, string[]>();
    if (o) for (const c of CHANNEL_NAMES) for (const k of o.tracks[c]) times.set(k.time, [...(times.get(k.time) ?? []), c]);
    const marks = [...times].map(([t, channels]) => {
      const i = drawingAtTime(doc, t);
      const into = Math.max(0, Math.min(1, (t - drawingStart(doc, i)) / doc.frames[i].hold));
      const el = h('div', {
        class: 'object-key',
        title: `${o!.name}: ${channels.join(', ')} at screen frame ${t}`,
        dataset: { time: String(t) },
        onclick: () => this.session.set({ frame: i }),
      });
      el.style.left = `${STRIP_MARGIN + i * CELL + 6 + into * (CELL - 16)}px`;
      return el;
    });
    this.element.replaceChildren(...marks);
  }
}
