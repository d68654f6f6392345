import { CHANNEL_NAMES, drawingAtTime, drawingStart, sampleTrack, screenLength, updateObject, type Channel, type SceneObject } from '@flipbook3d/core';
import type { CostumeSession } from '../costume/CostumeSession.ts';
import type { DocumentStore } from '../state/DocumentStore.ts';
import type { Session } from '../state/Session.ts';
import { h } from '../ui/dom.ts';

const COMPONENT_COLOURS = ['#ff6b6b', '#5fd068', '#5b9dff'];
const PAD = 8;

/**
 * A small curve editor for the selected object: one channel's curves (a line per component,
 * x red, y green, z blue) over the shot's screen time, sampled exactly as playback samples them,
 * with its keys as handles. Drag a key up or down to change its value, sideways to retime it
 * (whole screen frames, never past its neighbours); click one to go to its drawing.
 */
export class CurveEditor {
  readonly element: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  private channel: HTMLSelectElement;
  /** A key being dragged, with the view's mapping as it was when the drag began (see `frame`). */
  private drag: { key: number; component: number; pointerId: number; moved: boolean; view: ReturnType<CurveEditor['frame']> } | null = null;

  constructor(
    private store: DocumentStore,
    private session: Session,
    private costume: CostumeSession,
  ) {
    this.canvas = h('canvas', { class: 'curve-editor', width: 320, height: 120 });
    this.channel = h('select', { dataset: { field: 'curveChannel' }, onchange: () => this.draw() }, ...CHANNEL_NAMES.map((c) => h('option', { value: c }, c)));
    this.element = h('div', { class: 'curve-box' }, h('div', { class: 'row' }, 'Curves', this.channel), this.canvas);
    this.canvas.addEventListener('pointerdown', (e) => this.down(e));
    this.canvas.addEventListener('pointermove', (e) => this.move(e));
    this.canvas.addEventListener('pointerup', (e) => this.up(e));
    store.subscribe(() => this.draw());
    costume.subscribe(() => this.pickChannel());
    session.subscribe((_, c) => c.has('frame') && this.draw());
  }

  private get object(): SceneObject | undefined {
    return this.store.document.scene.objects.find((o) => o.id === this.costume.state.selected);
  }

  /** Shows the first animated channel of a newly selected object. */
  private pickChannel(): void {
    const o = this.object;
    const animated = o ? CHANNEL_NAMES.find((c) => o.tracks[c].length > 0) : undefined;
    if (animated && !o!.tracks[this.channel.value as Channel].length) this.channel.value = animated;
    this.draw();
  }

  /**
   * The view's mapping: time and value ranges onto the canvas. Held while a key is dragged: fitted
   * to the values anew, it moved under a key that was the highest or lowest, which then ran away
   * from the pointer.
   */
  private frame(o: SceneObject, channel: Channel): { t1: number; lo: number; hi: number; x: (t: number) => number; y: (v: number) => number; t: (x: number) => number; v: (y: number) => number } {
    if (this.drag) return this.drag.view;
    const t1 = Math.max(1, screenLength(this.store.document) - 1, ...o.tracks[channel].map((k) => k.time));
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i <= 64; i++) for (const v of sampleTrack(o.tracks[channel], (i / 64) * t1) ?? []) [lo, hi] = [Math.min(lo, v), Math.max(hi, v)];
    if (!Number.isFinite(lo)) [lo, hi] = [0, 1];
    if (hi - lo < 1e-6) [lo, hi] = [lo - 0.5, hi + 0.5];
    const m = (hi - lo) * 0.1;
    lo -= m;
    hi += m;
    const W = this.canvas.width - 2 * PAD;
    const H = this.canvas.height - 2 * PAD;
    return {
      t1, lo, hi,
      x: (t) => PAD + (t / t1) * W,
      y: (v) => PAD + (1 - (v - lo) / (hi - lo)) * H,
      t: (x) => ((x - PAD) / W) * t1,
      v: (y) => lo + (1 - (y - PAD) / H) * (hi - lo),
    };
  }

  draw(): void {
    const ctx = this.canvas.getContext('2d')!;
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    const o = this.object;
    const channel = this.channel.value as Channel;
    if (!o || !o.tracks[channel].length) {
      ctx.fillStyle = '#7d8594';
      ctx.font = '11px sans-serif';
      ctx.fillText(o ? `No ${channel} keys: key one in the panel.` : 'Select an object to see its curves.', PAD, 20);
      return;
    }
    const f = this.frame(o, channel);
    const keys = o.tracks[channel];
    const now = f.x(Math.min(f.t1, this.currentTime()));
    ctx.strokeStyle = '#3a4250';
    ctx.beginPath();
    ctx.moveTo(now, 0);
    ctx.lineTo(now, this.canvas.height);
    ctx.stroke();
    const dims = keys[0].value.length;
    for (let c = 0; c < dims; c++) {
      ctx.strokeStyle = dims === 1 ? '#e8eaef' : COMPONENT_COLOURS[c];
      ctx.beginPath();
      for (let px = PAD; px <= this.canvas.width - PAD; px++) {
        const v = sampleTrack(keys, f.t(px))![c];
        if (px === PAD) ctx.moveTo(px, f.y(v));
        else ctx.lineTo(px, f.y(v));
      }
      ctx.stroke();
      ctx.fillStyle = '#ffb000';
      for (const k of keys) ctx.fillRect(f.x(k.time) - 3, f.y(k.value[c]) - 3, 6, 6);
    }
  }

  private currentTime(): number {
    return drawingStart(this.store.document, this.session.state.frame);
  }

  /** The key handle under a canvas point: key index and component. */
  private hit(e: PointerEvent): { key: number; component: number } | null {
    const o = this.object;
    const channel = this.channel.value as Channel;
    if (!o || !o.tracks[channel].length) return null;
    const f = this.frame(o, channel);
    const r = this.canvas.getBoundingClientRect();
    const x = ((e.clientX - r.left) * this.canvas.width) / r.width;
    const y = ((e.clientY - r.top) * this.canvas.height) / r.height;
    let best: { key: number; component: number; d: number } | null = null;
    o.tracks[channel].forEach((k, i) =>
      k.value.forEach((v, c) => {
        const d = Math.hypot(f.x(k.time) - x, f.y(v) - y);
        if (d < 8 && (!best || d < best.d)) best = { key: i, component: c, d };
      }),
    );
    return best;
  }

  private down(e: PointerEvent): void {
    const hit = this.hit(e);
    if (!hit) return;
    this.canvas.setPointerCapture(e.pointerId);
    this.drag = { ...hit, pointerId: e.pointerId, moved: false, view: this.frame(this.object!, this.channel.value as Channel) };
    this.store.beginGesture();
  }

  private move(e: PointerEvent): void {
    const d = this.drag;
    const o = this.object;
    if (!d || !o || e.pointerId !== d.pointerId) return;
    d.moved = true;
    const channel = this.channel.value as Channel;
    const f = this.frame(o, channel);
    const r = this.canvas.getBoundingClientRect();
    const x = ((e.clientX - r.left) * this.canvas.width) / r.width;
    const y = ((e.clientY - r.top) * this.canvas.height) / r.height;
    this.store.preview((_, base) => {
      const bo = base.scene.objects.find((q) => q.id === o.id)!;
      const keys = bo.tracks[channel];
      const lo = d.key > 0 ? keys[d.key - 1].time + 1 : 0;
      // The last key no later than the shot's last frame (or where it already was), which the frame strip shows.
      const hi = d.key < keys.length - 1 ? keys[d.key + 1].time - 1 : Math.max(screenLength(base) - 1, keys[d.key].time);
      const time = Math.max(lo, Math.min(hi, Math.round(f.t(x))));
      const raw = f.v(y);
      const value = channel === 'visible' ? (raw >= 0.5 ? 1 : 0) : channel === 'color' ? Math.max(0, Math.min(1, raw)) : Math.round(raw * 1e4) / 1e4;
      const next = keys.map((k, i) => (i === d.key ? { ...k, time, value: k.value.map((v, c) => (c === d.component ? value : v)) } : k));
      const r2 = updateObject(base, o.id, { tracks: { ...bo.tracks, [channel]: next } });
      return r2.ok ? r2.document : base;
    });
  }

  private up(e: PointerEvent): void {
    const d = this.drag;
    if (!d || e.pointerId !== d.pointerId) return;
    this.drag = null;
    if (d.moved) this.store.commitGesture('Edit key');
    else {
      this.store.cancelGesture();
      const o = this.object;
      const k = o?.tracks[this.channel.value as Channel][d.key];
      if (k) this.session.set({ frame: drawingAtTime(this.store.document, k.time) });
    }
  }
}
