import { screenLength, type ProjectDocument } from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import { h } from '../ui/dom.ts';
import type { WebmEncoder } from './exportShot.ts';
import { webmType } from './webmType.ts';
import { ShotRenderer } from './ShotRenderer.ts';

/** Output sizes offered, as [label, width, height]; 'sheet' is the drawing camera's image. */
const SIZES: [string, number, number][] = [
  ['320 × 180', 320, 180],
  ['640 × 360', 640, 360],
  ['1280 × 720', 1280, 720],
  ['1920 × 1080', 1920, 1080],
];

/** The result of the last export, for the UI and tests. */
export interface ShotExport {
  kind: 'webm' | 'png-zip';
  bytes: Uint8Array;
  /** For WebM: how it was encoded (WebCodecs with exact frame times, or the MediaRecorder fallback). */
  encoder: WebmEncoder | null;
  frames: number;
  width: number;
  height: number;
}

/**
 * The shot window: plays the shot through the render camera with costume, lights, shadows and
 * overlays (skeleton on or off), and exports it — WebM video or a zip of PNGs — at the scene's
 * frame rate and a chosen size, with a progress bar and Cancel.
 */
export class ShotDialog {
  readonly element: HTMLElement;
  private renderer: ShotRenderer | null = null;
  private view: HTMLCanvasElement;
  private time = 0;
  private playing = 0;
  private abort: AbortController | null = null;
  private size: HTMLSelectElement;
  private format: HTMLSelectElement;
  private skeleton: HTMLInputElement;
  private slider: HTMLInputElement;
  private progress: HTMLProgressElement;
  private status: HTMLElement;
  private exportButton: HTMLButtonElement;
  /** The last finished export (kept for tests and for downloading again). */
  lastExport: ShotExport | null = null;

  constructor(
    private store: DocumentStore,
    private notify: (m: string) => void,
  ) {
    this.view = h('canvas', { class: 'shot-view' });
    this.size = h('select', { dataset: { field: 'shotSize' }, onchange: () => this.draw() }, ...SIZES.map(([label], i) => h('option', { value: String(i) }, label)));
    this.size.value = '1';
    this.format = h('select', { dataset: { field: 'shotFormat' } }, h('option', { value: 'webm' }, typeof VideoEncoder === 'undefined' ? 'WebM video (recorded in real time: no WebCodecs here)' : 'WebM video'), h('option', { value: 'png-zip' }, 'PNG sequence (zip)'));
    if (!webmType() && typeof VideoEncoder === 'undefined') this.format.value = 'png-zip';
    this.skeleton = h('input', { type: 'checkbox', dataset: { field: 'shotSkeleton' }, onchange: () => this.draw() });
    this.slider = h('input', { type: 'range', min: '0', step: '1', value: '0', dataset: { field: 'shotTime' }, oninput: () => this.seek(Number(this.slider.value)) });
    this.progress = h('progress', { max: 1, value: 0 });
    this.status = h('span', { class: 'muted shot-status' });
    this.exportButton = h('button', { dataset: { action: 'shot-export' }, onclick: () => void this.runExport() }, 'Export');
    this.element = h(
      'div',
      { class: 'shot-dialog', hidden: true, role: 'dialog', 'aria-label': 'Shot' },
      h('div', { class: 'shot-card' },
        h('div', { class: 'row' }, h('strong', {}, 'Shot'), h('span', { class: 'spacer' }), h('button', { dataset: { action: 'shot-close' }, onclick: () => this.close() }, 'Close')),
        this.view,
        h('div', { class: 'row' },
          h('button', { dataset: { action: 'shot-play' }, onclick: () => this.togglePlay() }, 'Play / pause'),
          this.slider,
          h('label', {}, this.skeleton, ' Skeleton')),
        h('div', { class: 'row' }, 'Size', this.size, 'Format', this.format, this.exportButton,
          h('button', { dataset: { action: 'shot-cancel' }, onclick: () => this.abort?.abort() }, 'Cancel')),
        h('div', { class: 'row' }, this.progress, this.status),
      ),
    );
    store.subscribe(() => !this.element.hidden && this.draw());
  }

  private get doc(): ProjectDocument {
    return this.store.document;
  }

  private get dims(): { width: number; height: number } {
    const [, width, height] = SIZES[Number(this.size.value)];
    return { width, height };
  }

  open(): void {
    this.element.hidden = false;
    try {
      this.renderer ??= new ShotRenderer();
    } catch {
      this.notify('The shot needs WebGL, which this browser could not start.');
      this.element.hidden = true;
      return;
    }
    this.slider.max = String(Math.max(0, screenLength(this.doc) - 1));
    void this.renderer.preload(this.doc).then(() => this.draw());
    this.draw();
  }

  close(): void {
    this.abort?.abort();
    this.stopPlay();
    this.element.hidden = true;
  }

  /** Shows screen frame `t`. */
  seek(t: number): void {
    this.time = Math.max(0, Math.min(screenLength(this.doc) - 1, t));
    this.slider.value = String(this.time);
    this.draw();
  }

  private draw(): void {
    if (!this.renderer || this.element.hidden) return;
    const { width, height } = this.dims;
    const frame = this.renderer.render(this.doc, this.time, { width, height, skeleton: this.skeleton.checked });
    this.view.width = width;
    this.view.height = height;
    this.view.getContext('2d')!.drawImage(frame, 0, 0);
  }

  private togglePlay(): void {
    if (this.playing) return this.stopPlay();
    const start = performance.now();
    const from = this.time;
    const tick = () => {
      const n = screenLength(this.doc);
      this.seek(Math.floor(from + ((performance.now() - start) * this.doc.scene.fps) / 1000) % n);
      this.playing = requestAnimationFrame(tick);
    };
    this.playing = requestAnimationFrame(tick);
  }

  private stopPlay(): void {
    cancelAnimationFrame(this.playing);
    this.playing = 0;
  }

  /** Renders every screen frame at the scene's rate into the chosen format, then downloads it. */
  async runExport(): Promise<ShotExport | null> {
    if (!this.renderer || this.abort) return null;
    this.stopPlay();
    const doc = this.doc;
    const { width, height } = this.dims;
    const total = screenLength(doc);
    const kind = this.format.value as ShotExport['kind'];
    const abort = (this.abort = new AbortController());
    this.exportButton.disabled = true;
    const progress = (done: number, all: number) => {
      this.progress.value = done / all;
      this.status.textContent = `Frame ${done} of ${all}`;
    };
    progress(0, total);
    const renderer = this.renderer;
    const frame = (k: number) => renderer.render(doc, k, { width, height, skeleton: this.skeleton.checked });
    try {
      await renderer.preload(doc);
      const { exportPngZip, exportWebm } = await import('./exportShot.ts');
      const webm = kind === 'webm' ? await exportWebm(frame, total, doc.scene.fps, abort.signal, progress) : null;
      const bytes = webm ? webm.bytes : await exportPngZip(frame, total, abort.signal, progress);
      this.lastExport = { kind, bytes, encoder: webm?.encoder ?? null, frames: total, width, height };
      const name = `${doc.name.replace(/[^\w.-]+/g, '_').replace(/^_+|_+$/g, '') || 'shot'}${kind === 'webm' ? '.webm' : '-frames.zip'}`;
      const a = h('a', { href: URL.createObjectURL(new Blob([bytes as BlobPart], { type: kind === 'webm' ? 'video/webm' : 'application/zip' })), download: name });
      a.click();
      setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
      // Say when the fallback was used: its frame times follow the wall clock, not the scene's.
      const how = !webm ? '' : webm.encoder === 'webcodecs' ? ` (${webm.codec.toUpperCase()}, exact frame times)` : ' (MediaRecorder: this browser has no WebCodecs, so frame times follow the clock)';
      this.status.textContent = `Exported ${total} frames (${width} × ${height}) as ${name}${how}`;
      return this.lastExport;
    } catch (e) {
      const cancelled = e instanceof DOMException && e.name === 'AbortError';
      this.status.textContent = cancelled ? 'Export cancelled.' : `Export failed: ${e instanceof Error ? e.message : String(e)}`;
      if (!cancelled) this.notify(this.status.textContent);
      return null;
    } finally {
      this.abort = null;
      this.exportButton.disabled = false;
      this.draw();
    }
  }
}
