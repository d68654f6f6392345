import {
  addStroke,
  footageRect,
  updateStrokes,
  type ProjectDocument,
  type Stroke,
  type StrokePoint,
} from '@flipbook3d/core';
import { eraseAlong, strokeAt, strokesInside, translateStrokes } from '../drawing/strokeGeometry.ts';
import { strokeBounds, type Bounds } from '../drawing/strokeOutline.ts';
import type { DocumentStore } from '../state/DocumentStore.ts';
import { newId } from '../state/newId.ts';
import type { Session, ViewTransform } from '../state/Session.ts';
import { fillStrokes, livePath } from './strokePaths.ts';

/** Pictures drawn under the drawings, supplied by the reference and 3D-scene services. */
export interface Underlays {
  /** The reference footage for drawing `frame` (its own size, placed by `reference.fit`), or null. */
  reference(doc: ProjectDocument, frame: number): ImageBitmap | HTMLCanvasElement | null;
  /** The 3D scene rendered through the drawing camera at sheet size, or null. */
  scene(doc: ProjectDocument): CanvasImageSource | null;
  /** A reference motion (a ghost stick figure) for drawing `frame` at sheet size, or null. */
  motion?(doc: ProjectDocument, frame: number): CanvasImageSource | null;
}

type Gesture =
  | { kind: 'draw'; pointerId: number; points: StrokePoint[]; start: number; color: string; size: number }
  | { kind: 'erase'; pointerId: number; last: [number, number] }
  | { kind: 'move'; pointerId: number; from: [number, number]; ids: ReadonlySet<string> }
  | { kind: 'band'; pointerId: number; from: [number, number]; to: [number, number]; additive: boolean }
  | { kind: 'pan'; pointerId: number; lastX: number; lastY: number }
  | { kind: 'pinch' };

const MIN_ZOOM = 0.05;
const MAX_ZOOM = 16;
/** Pen samples closer than this (sheet px) to the previous one add nothing but file size. */
const MIN_SPACING = 0.35;

const round = (v: number, digits: number) => {
  const f = 10 ** digits;
  return Math.round(v * f) / f;
};

/**
 * The light table: the sheet (the drawing camera's image) with its underlays, onion skins and
 * cels on a base canvas, and the stroke being drawn on an overlay canvas so drawing never
 * re-renders the rest. Handles pen, mouse and touch: pressure and coalesced samples, palm
 * rejection while a pen is down, the pen's eraser end, zoom and pan by wheel, pinch and
 * space-drag.
 */
export class SheetView {
  readonly element: HTMLDivElement;
  private base: HTMLCanvasElement;
  private overlay: HTMLCanvasElement;
  private onion: HTMLCanvasElement;
  private dirty = true;
  private overlayDirty = true;
  private gesture: Gesture | null = null;
  private touches = new Map<number, { x: number; y: number }>();
  private pinchStart: { dist: number; cx: number; cy: number; view: ViewTransform } | null = null;
  private penDown = false;
  private sawPen = false;
  /** While set (pose mode), one finger pans the sheet instead of using the drawing tool. */
  fingersPan = false;
  private spaceHeld = false;
  private cursor: { x: number; y: number } | null = null;
  private userMovedView = false;
  private raf = 0;
  /** Strokes filled in the last render (current frame and onion skins), for tests and benchmarks. */
  lastDrawn = 0;
  /** Milliseconds the last base-canvas render took, for benchmarks. */
  lastRenderMs = 0;
  /** Base-canvas renders done (the sheet, its underlays, onion skins and strokes), for tests. */
  renders = 0;
  /** Called when a pen, eraser or selection gesture begins (playback stops so the frame holds still). */
  onGestureStart: (() => void) | null = null;

  constructor(
    private store: DocumentStore,
    private session: Session,
    private underlays: Underlays,
    private notify: (message: string) => void,
  ) {
    this.element = document.createElement('div');
    this.element.className = 'sheet-view';
    this.base = document.createElement('canvas');
    this.overlay = document.createElement('canvas');
    this.onion = document.createElement('canvas');
    this.base.className = 'sheet-base';
    this.overlay.className = 'sheet-overlay';
    this.overlay.setAttribute('aria-label', 'Drawing sheet');
    this.element.append(this.base, this.overlay);

    store.subscribe(() => this.invalidate());
    session.subscribe((_, changed) => {
      if (changed.has('tool') || changed.has('eraserSize')) this.overlayDirty = true;
      if (['frame', 'onion', 'view', 'selection', 'showScene', 'layer'].some((k) => changed.has(k as never))) this.invalidate();
      else this.schedule();
    });
    new ResizeObserver(() => this.resize()).observe(this.element);
    this.bindPointer();
    this.bindKeys();
  }

  /** Marks the base canvas for a redraw on the next animation frame. */
  invalidate(): void {
    this.dirty = true;
    this.overlayDirty = true;
    this.schedule();
  }

  /** Fits the whole sheet in the view with a margin. */
  fit(): void {
    const { width, height } = this.store.document.scene.camera;
    const w = this.element.clientWidth || 800;
    const h = this.element.clientHeight || 600;
    const zoom = Math.min((w - 48) / width, (h - 48) / height);
    this.session.set({ view: { zoom, panX: (w - width * zoom) / 2, panY: (h - height * zoom) / 2 } });
  }

  /** Whether a pen has touched the sheet: from then on fingers only navigate (palm rejection). */
  get penSeen(): boolean {
    return this.sawPen;
  }

  /** Converts a client (page) position to sheet pixels. */
  toSheet(clientX: number, clientY: number): [number, number] {
    const r = this.overlay.getBoundingClientRect();
    const { zoom, panX, panY } = this.session.state.view;
    return [(clientX - r.left - panX) / zoom, (clientY - r.top - panY) / zoom];
  }

  private resize(): void {
    const dpr = window.devicePixelRatio || 1;
    const w = this.element.clientWidth;
    const h = this.element.clientHeight;
    for (const c of [this.base, this.overlay, this.onion]) {
      c.width = Math.max(1, Math.round(w * dpr));
      c.height = Math.max(1, Math.round(h * dpr));
    }
    this.base.style.width = this.overlay.style.width = `${w}px`;
    this.base.style.height = this.overlay.style.height = `${h}px`;
    if (!this.userMovedView) this.fit();
    this.invalidate();
  }

  private schedule(): void {
    if (this.raf) return;
    this.raf = requestAnimationFrame(() => {
      this.raf = 0;
      if (this.dirty) this.renderBase();
      this.renderOverlay();
    });
  }

  /** The part of the sheet on screen, in sheet pixels, for culling. */
  private visibleBounds(): Bounds {
    const { zoom, panX, panY } = this.session.state.view;
    const w = this.element.clientWidth;
    const h = this.element.clientHeight;
    return { minX: -panX / zoom, minY: -panY / zoom, maxX: (w - panX) / zoom, maxY: (h - panY) / zoom };
  }

  private renderBase(): void {
    const t0 = performance.now();
    this.dirty = false;
    const doc = this.store.document;
    const s = this.session.state;
    const frameIndex = Math.min(s.frame, doc.frames.length - 1);
    const frame = doc.frames[frameIndex];
    const { width, height } = doc.scene.camera;
    const dpr = window.devicePixelRatio || 1;
    const ctx = this.base.getContext('2d')!;
    const { zoom, panX, panY } = s.view;
    const visible = this.visibleBounds();

    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.base.width, this.base.height);
    ctx.setTransform(dpr * zoom, 0, 0, dpr * zoom, dpr * panX, dpr * panY);
    // A cheap drop shadow: a few widening translucent rims (canvas shadowBlur costs a Gaussian
    // blur of the whole sheet on every flip).
    ctx.fillStyle = 'rgba(0,0,0,0.12)';
    for (let k = 1; k <= 4; k++) {
      const r = (k * 3) / zoom;
      ctx.fillRect(-r / 2, -r / 2 + 2 / zoom, width + r, height + r);
    }
    ctx.fillStyle = '#fbfaf6';
    ctx.fillRect(0, 0, width, height);
    ctx.save();
    ctx.beginPath();
    ctx.rect(0, 0, width, height);
    ctx.clip();

    const ref = doc.reference?.visible ? this.underlays.reference(doc, frameIndex) : null;
    if (ref && doc.reference) {
      ctx.globalAlpha = doc.reference.opacity;
      // Each picture placed by its own size: an image sequence's images may differ.
      const r = footageRect(ref, { width, height }, doc.reference.fit);
      ctx.drawImage(ref, r.x, r.y, r.width, r.height);
      ctx.globalAlpha = 1;
    }
    const scene = s.showScene ? this.underlays.scene(doc) : null;
    if (scene) ctx.drawImage(scene, 0, 0, width, height);
    const ghost = this.underlays.motion?.(doc, frameIndex);
    if (ghost) ctx.drawImage(ghost, 0, 0, width, height);

    let drawn = 0;
    if (s.onion.enabled) {
      const octx = this.onion.getContext('2d')!;
      const layers = (['rough', 'clean'] as const).filter((l) => doc.layerSettings[l].visible);
      const sides: [number, number, string][] = [];
      for (let k = s.onion.before; k >= 1; k--) sides.push([frameIndex - k, k, s.onion.beforeColor]);
      for (let k = s.onion.after; k >= 1; k--) sides.push([frameIndex + k, k, s.onion.afterColor]);
      for (const [i, k, color] of sides) {
        const f = doc.frames[i];
        if (!f) continue;
        // Each neighbour goes to a scratch canvas at full strength first, so overlapping lines
        // inside one drawing do not darken, then onto the sheet at its faded opacity.
        octx.setTransform(1, 0, 0, 1, 0, 0);
        octx.clearRect(0, 0, this.onion.width, this.onion.height);
        octx.setTransform(dpr * zoom, 0, 0, dpr * zoom, dpr * panX, dpr * panY);
        for (const l of layers) drawn += fillStrokes(octx, f.layers[l].strokes, visible, color);
        ctx.save();
        ctx.setTransform(1, 0, 0, 1, 0, 0);
        ctx.globalAlpha = s.onion.opacity ** k;
        ctx.drawImage(this.onion, 0, 0);
        ctx.restore();
      }
    }
    for (const l of ['rough', 'clean'] as const) {
      if (doc.layerSettings[l].visible) drawn += fillStrokes(ctx, frame.layers[l].strokes, visible);
    }
    ctx.restore();

    if (s.selection.size) {
      ctx.lineWidth = 1.5 / zoom;
      ctx.setLineDash([6 / zoom, 4 / zoom]);
      ctx.strokeStyle = '#2f80ed';
      for (const l of ['rough', 'clean'] as const) {
        for (const st of frame.layers[l].strokes) {
          if (!s.selection.has(st.id)) continue;
          const b = strokeBounds(st);
          ctx.strokeRect(b.minX, b.minY, b.maxX - b.minX, b.maxY - b.minY);
        }
      }
      ctx.setLineDash([]);
    }
    this.lastDrawn = drawn;
    this.renders++;
    this.lastRenderMs = performance.now() - t0;
  }

  private renderOverlay(): void {
    if (!this.overlayDirty) return;
    this.overlayDirty = false;
    const dpr = window.devicePixelRatio || 1;
    const ctx = this.overlay.getContext('2d')!;
    const { zoom, panX, panY } = this.session.state.view;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.overlay.width, this.overlay.height);
    ctx.setTransform(dpr * zoom, 0, 0, dpr * zoom, dpr * panX, dpr * panY);
    const g = this.gesture;
    if (g?.kind === 'draw') {
      ctx.fillStyle = g.color;
      ctx.fill(livePath(g.size, g.points));
    } else if (g?.kind === 'band') {
      ctx.strokeStyle = '#2f80ed';
      ctx.fillStyle = 'rgba(47,128,237,0.08)';
      ctx.lineWidth = 1 / zoom;
      const x = Math.min(g.from[0], g.to[0]);
      const y = Math.min(g.from[1], g.to[1]);
      ctx.fillRect(x, y, Math.abs(g.to[0] - g.from[0]), Math.abs(g.to[1] - g.from[1]));
      ctx.strokeRect(x, y, Math.abs(g.to[0] - g.from[0]), Math.abs(g.to[1] - g.from[1]));
    }
    const s = this.session.state;
    if (this.cursor && (s.tool === 'eraser' || g?.kind === 'erase')) {
      ctx.beginPath();
      ctx.arc(this.cursor.x, this.cursor.y, s.eraserSize / 2 / zoom, 0, Math.PI * 2);
      ctx.lineWidth = 1 / zoom;
      ctx.strokeStyle = 'rgba(40,40,48,0.8)';
      ctx.stroke();
    }
  }

  private setView(view: ViewTransform): void {
    this.userMovedView = true;
    this.session.set({ view: { ...view, zoom: Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, view.zoom)) } });
  }

  /** Zooms by `factor` keeping the screen point (sx, sy) fixed. */
  zoomAt(factor: number, sx: number, sy: number): void {
    const v = this.session.state.view;
    const zoom = Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, v.zoom * factor));
    const k = zoom / v.zoom;
    this.setView({ zoom, panX: sx - (sx - v.panX) * k, panY: sy - (sy - v.panY) * k });
  }

  private bindKeys(): void {
    window.addEventListener('keydown', (e) => {
      if (e.code === 'Space' && !isTyping(e)) {
        this.spaceHeld = true;
        this.overlay.style.cursor = 'grab';
        e.preventDefault();
      }
    });
    window.addEventListener('keyup', (e) => {
      if (e.code === 'Space') {
        this.spaceHeld = false;
        this.overlay.style.cursor = '';
      }
    });
    window.addEventListener('blur', () => {
      this.spaceHeld = false;
    });
  }

  private bindPointer(): void {
    const el = this.overlay;
    el.addEventListener('contextmenu', (e) => e.preventDefault());
    el.addEventListener('wheel', (e) => this.onWheel(e), { passive: false });
    el.addEventListener('pointerdown', (e) => this.onDown(e));
    // Seen on the way down, so a pen used in pose mode (whose handler stops the event above the overlay) counts too.
    this.element.addEventListener('pointerdown', (e) => e.pointerType === 'pen' && (this.sawPen = true), { capture: true });
    el.addEventListener('pointermove', (e) => this.onMove(e));
    el.addEventListener('pointerup', (e) => this.onUp(e, false));
    el.addEventListener('pointercancel', (e) => this.onUp(e, true));
    el.addEventListener('pointerleave', () => {
      this.cursor = null;
      this.overlayDirty = true;
      this.schedule();
    });
  }

  private onWheel(e: WheelEvent): void {
    e.preventDefault();
    const r = this.overlay.getBoundingClientRect();
    const sx = e.clientX - r.left;
    const sy = e.clientY - r.top;
    const lineMode = e.deltaMode !== 0;
    // A trackpad pinch arrives as ctrl+wheel; a mouse wheel as coarse vertical steps; anything
    // else (two-finger scrolling) pans.
    const mouseWheel = lineMode || (e.deltaX === 0 && Math.abs(e.deltaY) >= 50 && Number.isInteger(e.deltaY));
    if (e.ctrlKey || e.metaKey || mouseWheel) {
      const dy = lineMode ? e.deltaY * 33 : e.deltaY;
      this.zoomAt(Math.exp(-dy * (e.ctrlKey ? 0.01 : 0.0015)), sx, sy);
    } else {
      const v = this.session.state.view;
      this.setView({ ...v, panX: v.panX - e.deltaX, panY: v.panY - e.deltaY });
    }
  }

  private onDown(e: PointerEvent): void {
    if (e.pointerType === 'pen') {
      this.penDown = true;
      // Palm rejection: a pen landing ends whatever a resting palm had started.
      if (this.gesture && (this.gesture.kind === 'pinch' || this.gesture.pointerId !== e.pointerId)) this.abortGesture();
      this.touches.clear();
      this.pinchStart = null;
    }
    if (e.pointerType === 'touch') {
      if (this.penDown) return;
      this.touches.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (this.touches.size === 2) {
        this.abortGesture();
        this.startPinch();
        return;
      }
      if (this.touches.size > 2) return;
    }
    if (this.gesture) return;
    this.overlay.setPointerCapture(e.pointerId);
    const [x, y] = this.toSheet(e.clientX, e.clientY);
    const s = this.session.state;
    const middle = e.button === 1;
    const fingerPans = e.pointerType === 'touch' && (this.sawPen || this.fingersPan);
    if (this.spaceHeld || middle || fingerPans) {
      this.gesture = { kind: 'pan', pointerId: e.pointerId, lastX: e.clientX, lastY: e.clientY };
      this.overlay.style.cursor = 'grabbing';
      return;
    }
    if (e.button === 2) return;
    this.onGestureStart?.();
    // The pen's eraser end reports button 5 (buttons bit 32) on contact.
    const eraserEnd = e.pointerType === 'pen' && (e.button === 5 || (e.buttons & 32) !== 0);
    const tool = eraserEnd ? 'eraser' : s.tool;
    if (tool === 'select') {
      this.startSelect(e, x, y);
      return;
    }
    const layer = this.store.document.layerSettings[s.layer];
    if (layer.locked || !layer.visible) {
      this.notify(`The ${s.layer} layer is ${layer.locked ? 'locked' : 'hidden'}; unlock or show it to draw on it.`);
      return;
    }
    if (tool === 'eraser') {
      this.store.beginGesture();
      this.gesture = { kind: 'erase', pointerId: e.pointerId, last: [x, y] };
      this.eraseTo([[x, y]]);
      return;
    }
    this.gesture = {
      kind: 'draw',
      pointerId: e.pointerId,
      points: [],
      start: e.timeStamp,
      color: s.color,
      size: s.size,
    };
    this.addSample(e);
  }

  private startSelect(e: PointerEvent, x: number, y: number): void {
    const s = this.session.state;
    const frame = this.store.document.frames[s.frame];
    const strokes = [...frame.layers.rough.strokes, ...frame.layers.clean.strokes];
    const hit = strokeAt(strokes, x, y, 6 / s.view.zoom);
    if (hit) {
      let selection = s.selection;
      if (e.shiftKey) {
        const next = new Set(selection);
        if (next.has(hit.id)) next.delete(hit.id);
        else next.add(hit.id);
        selection = next;
      } else if (!selection.has(hit.id)) selection = new Set([hit.id]);
      this.session.set({ selection });
      if (selection.has(hit.id)) {
        this.store.beginGesture();
        this.gesture = { kind: 'move', pointerId: e.pointerId, from: [x, y], ids: selection };
      }
      return;
    }
    this.gesture = { kind: 'band', pointerId: e.pointerId, from: [x, y], to: [x, y], additive: e.shiftKey };
  }

  private startPinch(): void {
    const [a, b] = [...this.touches.values()];
    const r = this.overlay.getBoundingClientRect();
    this.pinchStart = {
      dist: Math.hypot(a.x - b.x, a.y - b.y) || 1,
      cx: (a.x + b.x) / 2 - r.left,
      cy: (a.y + b.y) / 2 - r.top,
      view: this.session.state.view,
    };
    this.gesture = { kind: 'pinch' };
  }

  private addSample(e: PointerEvent): void {
    const g = this.gesture;
    if (g?.kind !== 'draw') return;
    for (const ev of pointerSamples(e)) {
      const [x, y] = this.toSheet(ev.clientX, ev.clientY);
      const last = g.points.at(-1);
      if (last && Math.hypot(x - last[0], y - last[1]) < MIN_SPACING) continue;
      // Pressure 0 with the tip down means the device reports none (WebKit's pen does this on
      // moves), so it draws like a mouse, at the half pressure the Pointer Events spec gives.
      const unknown = ev.pointerType === 'mouse' || (ev.pressure === 0 && ev.buttons !== 0);
      const pressure = unknown ? 0.5 : Math.min(1, Math.max(0, ev.pressure));
      g.points.push([round(x, 2), round(y, 2), round(pressure, 3), Math.max(0, Math.round(ev.timeStamp - g.start))]);
    }
    this.overlayDirty = true;
    this.schedule();
  }

  /** Sweeps the eraser from where it last was through `path` (sheet pixels), one move per sample. */
  private eraseTo(path: [number, number][]): void {
    const g = this.gesture;
    if (g?.kind !== 'erase') return;
    const s = this.session.state;
    const radius = s.eraserSize / 2 / s.view.zoom;
    const moves = path.map((to, i) => [i ? path[i - 1] : g.last, to] as const);
    this.store.preview((doc) =>
      updateStrokes(doc, s.frame, s.layer, (strokes) => moves.reduce((acc, [from, to]) => eraseAlong(acc, from, to, radius, newId), strokes)),
    );
    g.last = path.at(-1) ?? g.last;
  }

  private onMove(e: PointerEvent): void {
    const [x, y] = this.toSheet(e.clientX, e.clientY);
    if (e.pointerType !== 'touch') {
      this.cursor = { x, y };
      this.overlayDirty = true;
      this.schedule();
    }
    if (e.pointerType === 'touch' && this.touches.has(e.pointerId)) {
      this.touches.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (this.gesture?.kind === 'pinch' && this.pinchStart && this.touches.size === 2) {
        const [a, b] = [...this.touches.values()];
        const r = this.overlay.getBoundingClientRect();
        const p = this.pinchStart;
        const zoom = Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, (p.view.zoom * Math.hypot(a.x - b.x, a.y - b.y)) / p.dist));
        const cx = (a.x + b.x) / 2 - r.left;
        const cy = (a.y + b.y) / 2 - r.top;
        const k = zoom / p.view.zoom;
        this.setView({ zoom, panX: cx - (p.cx - p.view.panX) * k, panY: cy - (p.cy - p.view.panY) * k });
        return;
      }
    }
    const g = this.gesture;
    if (!g || g.kind === 'pinch' || g.pointerId !== e.pointerId) return;
    switch (g.kind) {
      case 'draw':
        this.addSample(e);
        break;
      case 'erase':
        this.eraseTo(pointerSamples(e).map((ev) => this.toSheet(ev.clientX, ev.clientY)));
        break;
      case 'pan': {
        const v = this.session.state.view;
        this.setView({ ...v, panX: v.panX + e.clientX - g.lastX, panY: v.panY + e.clientY - g.lastY });
        g.lastX = e.clientX;
        g.lastY = e.clientY;
        break;
      }
      case 'move': {
        const dx = x - g.from[0];
        const dy = y - g.from[1];
        const frame = this.session.state.frame;
        this.store.preview((_, base) =>
          (['rough', 'clean'] as const).reduce(
            (d, l) => updateStrokes(d, frame, l, (strokes) => translateStrokes(strokes, g.ids, dx, dy)),
            base,
          ),
        );
        break;
      }
      case 'band':
        g.to = [x, y];
        this.overlayDirty = true;
        this.schedule();
        break;
    }
  }

  private onUp(e: PointerEvent, cancelled: boolean): void {
    if (e.pointerType === 'pen') this.penDown = false;
    if (e.pointerType === 'touch') {
      this.touches.delete(e.pointerId);
      if (this.gesture?.kind === 'pinch') {
        if (this.touches.size < 2) {
          this.gesture = null;
          this.pinchStart = null;
        }
        return;
      }
    }
    const g = this.gesture;
    if (!g || g.kind === 'pinch' || g.pointerId !== e.pointerId) return;
    this.gesture = null;
    if (cancelled) {
      this.store.cancelGesture();
      this.overlayDirty = true;
      this.schedule();
      return;
    }
    const s = this.session.state;
    switch (g.kind) {
      case 'draw':
        if (g.points.length) {
          const stroke: Stroke = { id: newId(), color: g.color, size: g.size, points: g.points };
          this.store.apply('Draw stroke', (doc) => addStroke(doc, s.frame, s.layer, stroke));
        }
        break;
      case 'erase':
        this.store.commitGesture('Erase');
        break;
      case 'move':
        this.store.commitGesture('Move strokes');
        break;
      case 'band': {
        const frame = this.store.document.frames[s.frame];
        const rect = {
          minX: Math.min(g.from[0], g.to[0]),
          minY: Math.min(g.from[1], g.to[1]),
          maxX: Math.max(g.from[0], g.to[0]),
          maxY: Math.max(g.from[1], g.to[1]),
        };
        const inside = strokesInside([...frame.layers.rough.strokes, ...frame.layers.clean.strokes], rect).map((st) => st.id);
        this.session.set({ selection: new Set([...(g.additive ? s.selection : []), ...inside]) });
        break;
      }
      case 'pan':
        this.overlay.style.cursor = this.spaceHeld ? 'grab' : '';
        break;
    }
    this.overlayDirty = true;
    this.schedule();
  }

  private abortGesture(): void {
    const g = this.gesture;
    this.gesture = null;
    if (g && (g.kind === 'erase' || g.kind === 'move')) this.store.cancelGesture();
    this.overlayDirty = true;
    this.schedule();
  }
}

/**
 * The pointer samples an event stands for: its coalesced events carry every sample the hardware
 * produced since the last frame, so fast strokes and eraser sweeps keep their shape instead of
 * becoming one straight move per frame.
 */
function pointerSamples(e: PointerEvent): PointerEvent[] {
  const samples = typeof e.getCoalescedEvents === 'function' ? e.getCoalescedEvents() : [];
  return samples.length ? samples : [e];
}

/** Whether an event (a key, an input) is aimed at a text field: shortcuts must not fire, and typing stops playback. */
export function isTyping(e: Event): boolean {
  const t = e.target as HTMLElement | null;
  return !!t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT' || t.isContentEditable) && (t as HTMLInputElement).type !== 'range' && (t as HTMLInputElement).type !== 'checkbox';
}
