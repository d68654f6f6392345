import { moveFrame, type Frame, type ProjectDocument } from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import type { Session } from '../state/Session.ts';
import { fillStrokes } from '../view/strokePaths.ts';
import { h } from './dom.ts';

/** Width of one frame cell in the strip (CSS pixels), after a margin of {@link STRIP_MARGIN}. */
export const CELL = 104;
/** The strip's margin before the first cell and after the last (CSS pixels). */
export const STRIP_MARGIN = 8;
const THUMB_W = 92;
const THUMB_H = 52;

const thumbCache = new WeakMap<Frame, HTMLCanvasElement>();

/** A frame's thumbnail, drawn once per (immutable) frame object from the cached stroke outlines. */
function thumbnail(doc: ProjectDocument, frame: Frame): HTMLCanvasElement {
  let c = thumbCache.get(frame);
  if (c) return c;
  c = document.createElement('canvas');
  const dpr = Math.min(2, window.devicePixelRatio || 1);
  c.width = THUMB_W * dpr;
  c.height = THUMB_H * dpr;
  const ctx = c.getContext('2d')!;
  const { width, height } = doc.scene.camera;
  const k = Math.min(THUMB_W / width, THUMB_H / height) * dpr;
  ctx.fillStyle = '#fbfaf6';
  ctx.fillRect(0, 0, c.width, c.height);
  ctx.setTransform(k, 0, 0, k, (c.width - width * k) / 2, (c.height - height * k) / 2);
  fillStrokes(ctx, frame.layers.rough.strokes, null);
  fillStrokes(ctx, frame.layers.clean.strokes, null);
  thumbCache.set(frame, c);
  return c;
}

/**
 * The frame strip: one thumbnail per drawing with its number and exposure. Only the cells in
 * view exist in the DOM (a 1,000-frame project has a dozen or so), and thumbnails are cached per
 * frame object. Press and drag to scrub; Alt+drag a frame to move it.
 */
export class FrameStrip {
  readonly element: HTMLDivElement;
  private track: HTMLDivElement;
  private cells = new Map<number, HTMLDivElement>();
  private drag: { pointerId: number; reorderFrom: number | null; target: number } | null = null;
  private dropMarker: HTMLDivElement;

  constructor(
    private store: DocumentStore,
    private session: Session,
  ) {
    this.track = h('div', { class: 'strip-track' });
    this.dropMarker = h('div', { class: 'strip-drop', hidden: true });
    this.element = h('div', { class: 'frame-strip', 'aria-label': 'Frames', role: 'listbox' }, this.track, this.dropMarker);
    this.element.addEventListener('scroll', () => this.render());
    new ResizeObserver(() => this.render()).observe(this.element);
    store.subscribe(() => this.render());
    session.subscribe((_, changed) => {
      if (changed.has('frame')) {
        this.scrollIntoView();
        this.render();
      }
    });
    this.element.addEventListener('pointerdown', (e) => this.onDown(e));
    this.element.addEventListener('pointermove', (e) => this.onMove(e));
    this.element.addEventListener('pointerup', (e) => this.onUp(e));
    this.element.addEventListener('pointercancel', () => this.endDrag());
    this.element.addEventListener('wheel', (e) => {
      if (Math.abs(e.deltaY) > Math.abs(e.deltaX)) {
        this.element.scrollLeft += e.deltaY;
        e.preventDefault();
      }
    }, { passive: false });
  }

  private frameAt(clientX: number): number {
    const r = this.element.getBoundingClientRect();
    const i = Math.floor((clientX - r.left + this.element.scrollLeft - STRIP_MARGIN) / CELL);
    return Math.max(0, Math.min(this.store.document.frames.length - 1, i));
  }

  private onDown(e: PointerEvent): void {
    if (e.button !== 0) return;
    this.element.setPointerCapture(e.pointerId);
    const i = this.frameAt(e.clientX);
    this.drag = { pointerId: e.pointerId, reorderFrom: e.altKey ? i : null, target: i };
    this.session.set({ frame: i, selection: new Set() });
  }

  private onMove(e: PointerEvent): void {
    const d = this.drag;
    if (!d || d.pointerId !== e.pointerId) return;
    d.target = this.frameAt(e.clientX);
    if (d.reorderFrom === null) this.session.set({ frame: d.target });
    else {
      this.dropMarker.hidden = false;
      this.dropMarker.style.left = `${STRIP_MARGIN + d.target * CELL - this.element.scrollLeft}px`;
    }
  }

  private onUp(e: PointerEvent): void {
    const d = this.drag;
    if (!d || d.pointerId !== e.pointerId) return;
    if (d.reorderFrom !== null && d.reorderFrom !== d.target) {
      const { reorderFrom: from, target: to } = d;
      this.store.apply('Move frame', (doc) => moveFrame(doc, from, to));
      this.session.set({ frame: to });
    }
    this.endDrag();
  }

  private endDrag(): void {
    this.drag = null;
    this.dropMarker.hidden = true;
  }

  private scrollIntoView(): void {
    const x = STRIP_MARGIN + this.session.state.frame * CELL;
    const el = this.element;
    if (x < el.scrollLeft) el.scrollLeft = x - STRIP_MARGIN;
    else if (x + CELL > el.scrollLeft + el.clientWidth) el.scrollLeft = x + CELL - el.clientWidth + STRIP_MARGIN;
  }

  /** Creates, updates and drops cells so exactly those in view exist. */
  render(): void {
    const doc = this.store.document;
    const n = doc.frames.length;
    this.track.style.width = `${2 * STRIP_MARGIN + n * CELL}px`;
    const first = Math.max(0, Math.floor((this.element.scrollLeft - STRIP_MARGIN) / CELL) - 1);
    const last = Math.min(n - 1, Math.ceil((this.element.scrollLeft + this.element.clientWidth) / CELL) + 1);
    for (const [i, cell] of this.cells) {
      if (i < first || i > last) {
        cell.remove();
        this.cells.delete(i);
      }
    }
    const current = this.session.state.frame;
    for (let i = first; i <= last; i++) {
      const frame = doc.frames[i];
      let cell = this.cells.get(i);
      if (!cell) {
        cell = h('div', { class: 'strip-cell', role: 'option' });
        cell.style.left = `${STRIP_MARGIN + i * CELL}px`;
        this.track.append(cell);
        this.cells.set(i, cell);
      }
      const thumb = thumbnail(doc, frame);
      if (cell.firstChild !== thumb || cell.dataset.hold !== String(frame.hold)) {
        cell.replaceChildren(thumb, h('span', { class: 'strip-num' }, String(i + 1)));
        if (frame.hold > 1) cell.append(h('span', { class: 'strip-hold', title: `Held for ${frame.hold} frames` }, `×${frame.hold}`));
        cell.dataset.hold = String(frame.hold);
      }
      cell.classList.toggle('current', i === current);
      cell.setAttribute('aria-selected', String(i === current));
    }
  }
}
