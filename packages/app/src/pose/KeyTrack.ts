import type { DocumentStore } from '../state/DocumentStore.ts';
import type { Session } from '../state/Session.ts';
import { h } from '../ui/dom.ts';
import { CELL, STRIP_MARGIN } from '../ui/FrameStrip.ts';

/**
 * The keys on the timeline: a diamond on each key frame's cell (and a dot on other posed frames),
 * laid over the frame strip and scrolling with it. Drag a diamond to another frame to retime the
 * key; a click on one goes to its frame.
 */
export class KeyTrack {
  readonly element: HTMLDivElement;
  private drag: { pointerId: number; from: number; to: number; marker: HTMLElement } | null = null;
  private shown: unknown = null;

  constructor(
    private store: DocumentStore,
    private session: Session,
    private move: (from: number, to: number) => void,
  ) {
    this.element = h('div', { class: 'key-track' });
    this.element.addEventListener('pointerdown', (e) => this.down(e));
    this.element.addEventListener('pointermove', (e) => this.moveEvent(e));
    this.element.addEventListener('pointerup', (e) => this.up(e));
    this.element.addEventListener('pointercancel', () => this.endDrag());
  }

  /** The frame under a client x position, by the strip's layout. */
  frameAt(clientX: number): number {
    const strip = this.element.parentElement;
    const r = (strip ?? this.element).getBoundingClientRect();
    const i = Math.floor((clientX - r.left + (strip?.scrollLeft ?? 0) - STRIP_MARGIN) / CELL);
    return Math.max(0, Math.min(this.store.document.frames.length - 1, i));
  }

  private left(i: number): string {
    return `${STRIP_MARGIN + i * CELL + CELL - 22}px`;
  }

  /** Redraws the marks if the document changed since the last time (or `force`). */
  render(force = false): void {
    const doc = this.store.document;
    if (doc === this.shown && !force) return;
    this.shown = doc;
    const marks: HTMLElement[] = [];
    doc.frames.forEach((f, i) => {
      const e = doc.scene.poses[f.id];
      if (!e) return;
      const el = h('div', {
        class: e.key ? 'key-mark key' : 'key-mark posed',
        title: e.key ? `Key at frame ${i + 1}: drag to retime` : `Frame ${i + 1} is posed (not a key)`,
        dataset: { frame: String(i) },
      });
      el.style.left = this.left(i);
      marks.push(el);
    });
    if (this.drag) marks.push(this.drag.marker);
    this.element.replaceChildren(...marks);
  }

  private down(e: PointerEvent): void {
    const t = e.target as HTMLElement;
    if (!t.classList.contains('key')) return;
    // The press belongs to the key, not to the strip's scrubbing.
    e.stopPropagation();
    e.preventDefault();
    const from = Number(t.dataset.frame);
    const marker = h('div', { class: 'key-mark key dragging' });
    marker.style.left = this.left(from);
    this.drag = { pointerId: e.pointerId, from, to: from, marker };
    this.render(true);
    // The dragged marker outlives re-renders, so it keeps the pointer.
    marker.setPointerCapture(e.pointerId);
  }

  private moveEvent(e: PointerEvent): void {
    const d = this.drag;
    if (!d || e.pointerId !== d.pointerId) return;
    e.stopPropagation();
    d.to = this.frameAt(e.clientX);
    d.marker.style.left = this.left(d.to);
  }

  private up(e: PointerEvent): void {
    const d = this.drag;
    if (!d || e.pointerId !== d.pointerId) return;
    e.stopPropagation();
    this.endDrag();
    if (d.to === d.from) this.session.set({ frame: d.from });
    else this.move(d.from, d.to);
  }

  private endDrag(): void {
    this.drag = null;
    this.render(true);
  }
}
