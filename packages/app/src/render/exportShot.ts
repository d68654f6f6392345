import { zipSync } from 'fflate';
import { webmType } from './webmType.ts';

/** Renders frame `k` of the shot into a canvas (the same canvas every time is fine). */
export type FrameSource = (k: number) => HTMLCanvasElement;

/** Progress of an export: frames done of the total. */
export type ProgressFn = (done: number, total: number) => void;

/** The least time between two captured frames: more than one 60 Hz display refresh. */
const MIN_GAP_MS = 20;

const aborted = () => new DOMException('The export was cancelled.', 'AbortError');


/** How a WebM export was made: WebCodecs stamps every frame exactly; MediaRecorder by the wall clock. */
export type WebmEncoder = 'webcodecs' | 'mediarecorder';

/** A finished WebM export. */
export interface WebmExport {
  bytes: Uint8Array;
  encoder: WebmEncoder;
  /** The codec actually used, e.g. `vp9`. */
  codec: string;
}

/**
 * The WebCodecs codec this browser can encode WebM with at `width` × `height` (VP9, else VP8),
 * or null where WebCodecs (or both codecs) is missing. Loads the muxer on first use.
 */
export async function webCodecsWebm(width: number, height: number): Promise<'vp9' | 'vp8' | null> {
  if (typeof VideoEncoder === 'undefined') return null;
  const { canEncodeVideo } = await import('mediabunny');
  for (const codec of ['vp9', 'vp8'] as const) if (await canEncodeVideo(codec, { width, height })) return codec;
  return null;
}

/**
 * Exports `total` frames as a WebM video at `fps`: through WebCodecs where the browser has it
 * ({@link encodeWebm}: frame k is stamped k / fps exactly), else through MediaRecorder
 * ({@link recordWebm}: stamped by the wall clock). Cancelling through `signal` throws an AbortError.
 */
export async function exportWebm(frame: FrameSource, total: number, fps: number, signal: AbortSignal, progress: ProgressFn): Promise<WebmExport> {
  const first = frame(0);
  const codec = await webCodecsWebm(first.width, first.height);
  if (codec) return { bytes: await encodeWebm(frame, total, fps, codec, signal, progress), encoder: 'webcodecs', codec };
  const type = webmType();
  if (!type) throw new Error('This browser can neither encode nor record WebM video; export a PNG sequence instead.');
  const blob = await recordWebm(frame, total, fps, type, signal, progress);
  return { bytes: new Uint8Array(await blob.arrayBuffer()), encoder: 'mediarecorder', codec: /codecs=(\w+)/.exec(type)?.[1] ?? 'vp8' };
}

/**
 * Encodes `total` frames with a WebCodecs VideoEncoder (through mediabunny's CanvasSource) and
 * muxes them into WebM with mediabunny: frame k gets time stamp k / fps seconds and lasts 1 / fps,
 * whatever the time it took to render, so the video's clock is the scene's. (WebM stores
 * milliseconds, so each stamp is k · 1000 / fps rounded.) Every key frame interval is one
 * second. Waiting on each `add` respects the encoder's backpressure.
 */
export async function encodeWebm(frame: FrameSource, total: number, fps: number, codec: 'vp9' | 'vp8', signal: AbortSignal, progress: ProgressFn): Promise<Uint8Array> {
  const { BufferTarget, CanvasSource, Output, QUALITY_HIGH, WebMOutputFormat } = await import('mediabunny');
  const first = frame(0);
  const canvas = document.createElement('canvas');
  canvas.width = first.width;
  canvas.height = first.height;
  const ctx = canvas.getContext('2d')!;
  const target = new BufferTarget();
  const output = new Output({ format: new WebMOutputFormat(), target });
  const source = new CanvasSource(canvas, { codec, bitrate: QUALITY_HIGH, keyFrameInterval: 1 });
  output.addVideoTrack(source, { frameRate: fps });
  await output.start();
  try {
    for (let k = 0; k < total; k++) {
      if (signal.aborted) throw aborted();
      ctx.drawImage(k === 0 ? first : frame(k), 0, 0);
      await source.add(k / fps, 1 / fps);
      progress(k + 1, total);
    }
    if (signal.aborted) throw aborted();
    await output.finalize();
  } catch (e) {
    if (output.state !== 'finalized' && output.state !== 'canceled') await output.cancel();
    throw e;
  }
  return new Uint8Array(target.buffer!);
}

/**
 * The fallback where WebCodecs is missing: records `total` frames as WebM of MIME `type` through
 * MediaRecorder. Each frame is drawn onto a canvas whose stream is captured only on request
 * (`captureStream(0)` + `requestFrame`), then held for one frame period in real time, since the
 * recorder stamps frames by the wall clock. So a shot exports in about its own running time;
 * where a frame takes longer than a period to render, the video's clock slips by the difference.
 * Cancelling through `signal` stops and throws an AbortError.
 */
export async function recordWebm(frame: FrameSource, total: number, fps: number, type: string, signal: AbortSignal, progress: ProgressFn): Promise<Blob> {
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
