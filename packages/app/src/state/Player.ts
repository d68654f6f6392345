import { drawingAtTime, drawingStart, screenLength } from '@flipbook3d/core';
import type { DocumentStore } from './DocumentStore.ts';
import type { Session } from './Session.ts';

/** Delay before a held flip key starts scanning, like a keyboard's auto-repeat. */
const SCAN_DELAY_MS = 280;

/**
 * Runs time: playback (forward at the scene's frame rate, looping or stopping at the end) and
 * hold-to-scan (a held flip key runs through the drawings at the same rate, either way, wrapping
 * round like a flipbook). Both move through screen time, so held drawings stay up for their
 * exposure. While playing, the continuous screen time (between screen frames too) goes to the
 * {@link subscribe}rs on every display frame, so the 3D motion can be drawn at the display's rate.
 */
export class Player {
  private raf = 0;
  private scanDelay: ReturnType<typeof setTimeout> | null = null;
  private origin = { wall: 0, time: 0, dir: 1 };
  private listeners = new Set<(time: number | null) => void>();
  private playTime: number | null = null;

  constructor(
    private store: DocumentStore,
    private session: Session,
  ) {}

  get playing(): boolean {
    return this.session.state.playing;
  }

  /** Screen time (fractional, in screen frames from the start) of the display frame playing now; null when not playing. */
  get time(): number | null {
    return this.playTime;
  }

  /**
   * Calls `fn` with the playing time on every display frame of playback, before the drawing
   * changes, and with null when playback stops. Returns the unsubscribe.
   */
  subscribe(fn: (time: number | null) => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  private setTime(time: number | null): void {
    if (time === this.playTime) return;
    this.playTime = time;
    for (const fn of this.listeners) fn(time);
  }

  toggle(): void {
    if (this.playing) this.stop();
    else this.play();
  }

  play(): void {
    this.stopScan();
    const doc = this.store.document;
    let frame = this.session.state.frame;
    if (!this.session.state.loop && frame === doc.frames.length - 1) frame = 0;
    this.session.set({ playing: true, frame });
    this.run(drawingStart(doc, frame), 1, !this.session.state.loop);
  }

  stop(): void {
    cancelAnimationFrame(this.raf);
    this.raf = 0;
    this.setTime(null);
    if (this.playing) this.session.set({ playing: false });
  }

  /** A flip key went down: step once now, scan continuously if it stays down. */
  startScan(dir: 1 | -1): void {
    this.stop();
    this.stopScan();
    const doc = this.store.document;
    const n = doc.frames.length;
    const frame = (this.session.state.frame + dir + n) % n;
    this.session.set({ frame });
    this.scanDelay = setTimeout(() => {
      this.scanDelay = null;
      // Scanning backwards enters a held drawing at its last screen frame, so it stays up for
      // its whole exposure either way.
      const d = this.store.document;
      const start = drawingStart(d, frame) + (dir < 0 ? d.frames[frame].hold - 1 : 0);
      this.run(start, dir, false);
    }, SCAN_DELAY_MS);
  }

  /** The flip key came up. */
  stopScan(): void {
    if (this.scanDelay) clearTimeout(this.scanDelay);
    this.scanDelay = null;
    if (!this.playing) {
      cancelAnimationFrame(this.raf);
      this.raf = 0;
    }
  }

  private run(time: number, dir: number, stopAtEnd: boolean): void {
    cancelAnimationFrame(this.raf);
    this.origin = { wall: performance.now(), time, dir };
    const tick = (now: number) => {
      const doc = this.store.document;
      const length = screenLength(doc);
      const elapsed = (Math.max(0, now - this.origin.wall) * doc.scene.fps) / 1000;
      const steps = Math.floor(elapsed);
      let t = this.origin.time + this.origin.dir * steps;
      if (stopAtEnd && t >= length) {
        this.session.set({ frame: doc.frames.length - 1 });
        this.stop();
        return;
      }
      t = ((t % length) + length) % length;
      // Within the screen frame `t`, playback's time runs on continuously (scanning flips drawings only).
      if (this.playing) this.setTime(t + (elapsed - steps));
      const frame = drawingAtTime(doc, t);
      if (frame !== this.session.state.frame) this.session.set({ frame });
      this.raf = requestAnimationFrame(tick);
    };
    this.raf = requestAnimationFrame(tick);
  }
}
