import { drawingStart, type PixelSize, type ProjectDocument, type Reference } from '@flipbook3d/core';
import { requestResult, transactionDone } from '../persist/idb.ts';

/** What is kept in the database for the reference layer. */
interface StoredMedia {
  kind: Reference['kind'];
  name: string;
  files: Blob[];
  /** `Date.now()` at import (absent in records from before footage had a record each). */
  importedAt?: number;
}

/** How many footages the browser keeps, the most recently imported: undo can go back to any of them. */
const KEPT_MEDIA = 5;

/** Where each footage is kept, by the name the document gives it. */
const mediaKey = (name: string) => `reference:${name}`;
/** Where the one footage was kept before each had its own record. */
const LEGACY_KEY = 'reference';

/**
 * The reference (rotoscope) footage: an image sequence or a video, shown one footage frame per
 * screen frame. The document only names the footage; the files live in the browser database
 * beside the autosave, so project files stay small.
 */
export class ReferenceMedia {
  private name: string | null = null;
  private images: ImageBitmap[] = [];
  private video: HTMLVideoElement | null = null;
  private videoCanvas = document.createElement('canvas');
  private shownTime = -1;
  private wantedTime = -1;
  private requestedTime = -1;
  private seeking = false;

  constructor(
    private db: IDBDatabase,
    private onUpdate: () => void,
  ) {}

  /**
   * Loads footage from files: one video, or images sorted by name as a sequence. Returns the
   * reference record to put in the document.
   */
  async importFiles(files: File[]): Promise<Reference> {
    const videos = files.filter((f) => f.type.startsWith('video/'));
    const images = files.filter((f) => f.type.startsWith('image/')).sort((a, b) => a.name.localeCompare(b.name, undefined, { numeric: true }));
    let media: StoredMedia;
    if (videos.length) media = { kind: 'video', name: videos[0].name, files: [videos[0]], importedAt: Date.now() };
    else if (images.length) media = { kind: 'images', name: images.length > 1 ? `${images[0].name} (+${images.length - 1})` : images[0].name, files: images, importedAt: Date.now() };
    else throw new Error('Choose a video file or one or more image files for the reference layer.');
    await this.load(media);
    // Each footage in a record of its own: an undo back to a project that showed other footage
    // (an import replaced, a new project undone) finds it again; with one record it was gone.
    const tx = this.db.transaction('media', 'readwrite');
    const store = tx.objectStore('media');
    store.put(media, mediaKey(media.name));
    // The oldest beyond the few kept go, so footage imported again and again does not fill the disk.
    const keys = (await requestResult(store.getAllKeys())).map(String).filter((k) => k.startsWith('reference:'));
    if (keys.length > KEPT_MEDIA) {
      const stamps = await Promise.all(keys.map(async (k) => [k, ((await requestResult(store.get(k))) as StoredMedia).importedAt ?? 0] as const));
      stamps.sort((a, b) => b[1] - a[1]).slice(KEPT_MEDIA).forEach(([k]) => store.delete(k));
    }
    await transactionDone(tx);
    // Shown whole at its own shape: stretched, a figure traced over it took the stretch for foreshortening.
    return { kind: media.kind, name: media.name, offset: 0, opacity: 0.5, visible: true, fit: 'contain' };
  }

  /** The name of the footage loaded, if any. */
  get loaded(): string | null {
    return this.name;
  }

  /** The picture size (an image sequence's first image's) of the footage `reference` names, if it is the one loaded. */
  sizeFor(reference: Reference | null): PixelSize | null {
    if (!reference || reference.name !== this.name) return null;
    if (this.video) return { width: this.video.videoWidth, height: this.video.videoHeight };
    const first = this.images[0];
    return first ? { width: first.width, height: first.height } : null;
  }

  /** Loads the stored footage if it is the one the document names. */
  async restore(reference: Reference | null): Promise<boolean> {
    if (!reference) return false;
    const tx = this.db.transaction('media', 'readonly');
    const store = tx.objectStore('media');
    const media = ((await requestResult(store.get(mediaKey(reference.name)))) ?? (await requestResult(store.get(LEGACY_KEY)))) as StoredMedia | undefined;
    if (!media || media.name !== reference.name) return false;
    await this.load(media);
    return true;
  }

  private async load(media: StoredMedia): Promise<void> {
    this.clear();
    if (media.kind === 'images') {
      this.images = await Promise.all(media.files.map((f) => createImageBitmap(f)));
    } else {
      const v = document.createElement('video');
      v.muted = true;
      v.preload = 'auto';
      v.src = URL.createObjectURL(media.files[0]);
      await new Promise<void>((resolve, reject) => {
        v.onloadeddata = () => resolve();
        v.onerror = () => reject(new Error(`This browser cannot play the video "${media.name}".`));
      });
      if (!Number.isFinite(v.duration)) await discoverDuration(v);
      // A replaced video may still finish a seek; only the current one's count.
      v.addEventListener('seeked', () => this.video === v && this.onSeeked());
      this.video = v;
      this.videoCanvas.width = v.videoWidth;
      this.videoCanvas.height = v.videoHeight;
    }
    this.name = media.name;
    this.onUpdate();
  }

  private clear(): void {
    this.images.forEach((b) => b.close());
    this.images = [];
    if (this.video) URL.revokeObjectURL(this.video.src);
    this.video = null;
    this.shownTime = this.wantedTime = this.requestedTime = -1;
    this.seeking = false;
    this.name = null;
  }

  /** Number of footage frames (images, or video seconds times the scene frame rate). */
  frameCount(fps: number): number {
    if (this.video) return Math.max(1, Math.floor(this.video.duration * fps));
    return this.images.length;
  }

  /**
   * The footage for drawing `frame`: footage frame = the drawing's screen start + the offset.
   * Outside the footage there is nothing to show. A video answers with its last decoded frame
   * and calls `onUpdate` when the seek lands.
   */
  image(doc: ProjectDocument, frame: number): ImageBitmap | HTMLCanvasElement | null {
    const ref = doc.reference;
    if (!ref || ref.name !== this.name) return null;
    const index = drawingStart(doc, frame) + ref.offset;
    if (index < 0 || index >= this.frameCount(doc.scene.fps)) return null;
    if (ref.kind === 'images') return this.images[index] ?? null;
    const time = (index + 0.5) / doc.scene.fps;
    if (time !== this.shownTime) this.seek(time);
    return this.shownTime >= 0 ? this.videoCanvas : null;
  }

  private seek(time: number): void {
    this.wantedTime = time;
    if (this.seeking || !this.video) return;
    this.seeking = true;
    this.requestedTime = time;
    this.video.currentTime = time;
  }

  private onSeeked(): void {
    const v = this.video;
    if (!v || !this.seeking) return;
    this.seeking = false;
    this.videoCanvas.getContext('2d')!.drawImage(v, 0, 0);
    this.shownTime = this.requestedTime;
    // Under load Chromium can fire 'seeked' before the new frame is decoded for drawImage, which
    // would leave the old frame up for good; paint again when the seeked frame is presented
    // (where that already happened, this one paint was right and the callback never comes).
    const shown = this.shownTime;
    v.requestVideoFrameCallback(() => {
      if (this.video !== v || this.seeking || this.shownTime !== shown) return;
      this.videoCanvas.getContext('2d')!.drawImage(v, 0, 0);
      this.onUpdate();
    });
    if (this.wantedTime !== this.requestedTime) this.seek(this.wantedTime);
    this.onUpdate();
  }
}

/**
 * Some videos (notably WebM straight from a MediaRecorder) carry no duration, so the browser
 * reports Infinity until it has seen the end; seeking far past the end makes it find out.
 */
function discoverDuration(v: HTMLVideoElement): Promise<void> {
  return new Promise((resolve) => {
    const done = () => {
      if (!Number.isFinite(v.duration)) return;
      v.removeEventListener('durationchange', done);
      v.removeEventListener('seeked', done);
      v.addEventListener('seeked', () => resolve(), { once: true });
      v.currentTime = 0;
    };
    v.addEventListener('durationchange', done);
    v.addEventListener('seeked', done);
    v.currentTime = 1e9;
  });
}
