import { zipSync } from 'fflate';
import { webmType } from './webmType.ts';

/** Renders frame `k` of the shot into a canvas (the same canvas every time is fine). */
export type FrameSource = (k: number) => HTMLCanvasElement;

/** Progress of an export: frames done of the total. */
export type ProgressFn = (done: number, total: number) => void;

/** The least time between two captured frames: more than one 60 Hz display refresh. */
const MIN_GAP_MS = 20;

const aborted = () => new DOMException('The export was cancelled.', 'AbortError');


/**
 * Records `total` frames as a WebM video through MediaRecorder: each frame is drawn onto a
 * canvas whose stream is captured only on request (`captureStream(0)` + `requestFrame`), then
 * held for one frame period in real time, since the recorder stamps frames by the wall clock.
 * So a shot exports in about its own running time; where a frame takes longer than a period to
 * render, the video's clock slips by the difference. Cancelling through `signal` stops and
 * throws an AbortError.
 */
export async function exportWebm(frame: FrameSource, total: number, fps: number, signal: AbortSignal, progress: ProgressFn): Promise<Blob> {
  const type = webmType();
  if (!type) throw new Error('This browser cannot record WebM video; export a PNG sequence instead.');
  const first = frame(0);
  const canvas = document.createElement('canvas');
  canvas.width = first.width;
  canvas.height = first.height;
  const ctx = canvas.getContext('2d')!;
  const stream = canvas.captureStream(0);
  const track = stream.getVideoTracks()[0] as CanvasCaptureMediaStreamTrack;
  const recorder = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 8_000_000 });
  const chunks: Blob[] = [];
  recorder.ondataavailable = (e) => e.data.size && chunks.push(e.data);
  const stopped = new Promise<void>((resolve) => (recorder.onstop = () => resolve()));
  recorder.start();
  const period = 1000 / fps;
  let next = performance.now();
  try {
    for (let k = 0; k < total; k++) {
      if (signal.aborted) throw aborted();
      ctx.drawImage(k === 0 ? first : frame(k), 0, 0);
      track.requestFrame();
      progress(k + 1, total);
      // Hold until this frame's period is over, on the wall clock the recorder uses. When
      // rendering falls behind, the schedule slips rather than catching up: two requests
      // within one display refresh would be captured as one frame.
      next = Math.max(next + period, performance.now() + MIN_GAP_MS);
      await new Promise((r) => setTimeout(r, next - performance.now()));
    }
  } finally {
    recorder.stop();
    track.stop();
    await stopped;
  }
  if (signal.aborted) throw aborted();
  return new Blob(chunks, { type: 'video/webm' });
}

/** Encodes a canvas as PNG bytes. */
function pngBytes(canvas: HTMLCanvasElement): Promise<Uint8Array> {
  return new Promise((resolve, reject) =>
    canvas.toBlob((b) => (b ? b.arrayBuffer().then((a) => resolve(new Uint8Array(a)), reject) : reject(new Error('The frame could not be encoded as PNG.'))), 'image/png'),
  );
}

/**
 * Renders `total` frames to PNGs named `frame_0001.png`… in a zip (stored, not deflated again:
 * PNG is already compressed). Cancelling through `signal` throws an AbortError.
 */
export async function exportPngZip(frame: FrameSource, total: number, signal: AbortSignal, progress: ProgressFn): Promise<Uint8Array> {
  const files: Record<string, Uint8Array> = {};
  const digits = Math.max(4, String(total).length);
  for (let k = 0; k < total; k++) {
    if (signal.aborted) throw aborted();
    files[`frame_${String(k + 1).padStart(digits, '0')}.png`] = await pngBytes(frame(k));
    progress(k + 1, total);
  }
  return zipSync(files, { level: 0 });
}
