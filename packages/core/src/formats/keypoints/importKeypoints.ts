import { MAX_MOTION_FRAMES } from '../../document/sceneMotion.ts';
import type { PixelPoint } from '../../math/vec3.ts';
import { parseJson } from '../lift/parseJson.ts';
import { BIPED_KEYPOINT_MAPPINGS, KEYPOINT_NAMES, type KeypointLayout, type KeypointMapping } from './keypointLayouts.ts';
import { KeypointFileError, type RawKeypointFrame } from './keypointJson.ts';
import { followPerson } from './followPerson.ts';
import { naturalCompare } from './naturalCompare.ts';
import { cocoFrames, readCocoResults, type CocoDetection } from './readCocoResults.ts';
import { readMediaPipe, type KeypointImageSize } from './readMediaPipe.ts';
import { readOpenPose } from './readOpenPose.ts';

/** A file handed in by the caller (the CLI reads a folder; the app a file picker). */
export interface KeypointFile {
  name: string;
  text: string;
}

/** Which estimator wrote the files. */
export type KeypointFormat = 'openpose' | 'coco' | 'mediapipe';

/** Options for {@link importKeypoints}; defaults in {@link KEYPOINT_IMPORT_DEFAULTS}. */
export interface KeypointImportOptions {
  /** Keypoints with a lower confidence count as missing. */
  threshold: number;
  /** Target points from keypoints; default the biped mapping for the files' layout. */
  mapping: KeypointMapping | undefined;
  /** Pixel size of the frames. Required for MediaPipe (normalized coordinates); else estimated. */
  imageSize: KeypointImageSize | undefined;
  /** Longest file accepted, in UTF-16 code units. */
  maxFileLength: number;
  /** Most files accepted. */
  maxFiles: number;
  /** Most frames accepted (a COCO or MediaPipe file may hold many). */
  maxFrames: number;
}

export const KEYPOINT_IMPORT_DEFAULTS: KeypointImportOptions = {
  threshold: 0.3,
  mapping: undefined,
  imageSize: undefined,
  maxFileLength: 64 * 1024 * 1024,
  maxFiles: 100_000,
  maxFrames: MAX_MOTION_FRAMES,
};

/** Imported 2D points, ready to become a scene's frames. */
export interface KeypointImport {
  layout: KeypointLayout;
  /** Target point names (the mapping's keys, in its order); `frames[].points` follow this order. */
  joints: string[];
  imageSize: KeypointImageSize;
  /** True when no size was given and it was taken from the points' extent (a lower bound). */
  imageSizeEstimated: boolean;
  /** Frames with more than one person detected: one was followed through them (see {@link followPerson}). */
  crowded: number;
  /** Frames where the person followed had been lost and the largest in view was taken instead. */
  retaken: number[];
  /** Frames where the person taken may not be the one followed before (see {@link followPerson}). */
  doubtful: number[];
  frames: {
    /** File name, `file#index`, or COCO image id. */
    source: string;
    /** Pixels (origin top-left, +v down); null where missing or below the threshold. */
    points: (PixelPoint | null)[];
  }[];
}

export type KeypointImportResult = { ok: true; value: KeypointImport } | { ok: false; error: string };

/**
 * Reads 2D pose-estimator output into per-frame points of a target skeleton (the biped by
 * default). `files` are one file or a folder's files, taken in natural name order
 * (`frame_2` before `frame_10`): OpenPose writes one file per frame, a COCO results file holds
 * every image, a MediaPipe file one frame or a list of them. Where several people were seen,
 * one is followed through the frames ({@link followPerson}). Never throws on bad input: a
 * truncated, oversized or wrong-typed file gives `{ ok: false, error }` naming the file and the
 * line or field, e.g. `f_0003.json: people[0].pose_keypoints_2d[7]: expected a number, got a
 * string ("abc")`.
 */
export function importKeypoints(files: KeypointFile[], format: KeypointFormat, options: Partial<KeypointImportOptions> = {}): KeypointImportResult {
  const opts = { ...KEYPOINT_IMPORT_DEFAULTS, ...options };
  const optionProblem = checkOptions(opts, format);
  if (optionProblem) return { ok: false, error: optionProblem };
  if (files.length === 0) return { ok: false, error: 'no files given' };
  if (files.length > opts.maxFiles) return { ok: false, error: `${files.length} files, more than the limit of ${opts.maxFiles}` };

  const sorted = [...files].sort((a, b) => naturalCompare(a.name, b.name));
  const raw: RawKeypointFrame[] = [];
  const coco: CocoDetection[] = [];
  let layout: KeypointLayout | null = format === 'coco' ? 'coco17' : format === 'mediapipe' ? 'mediapipe33' : null;
  let layoutFrom = '';
  for (const file of sorted) {
    if (file.text.length > opts.maxFileLength) {
      return { ok: false, error: `${file.name}: ${file.text.length} characters, more than the limit of ${opts.maxFileLength}` };
    }
    const parsed = parseJson(file.text);
    if (!parsed.ok) return { ok: false, error: `${file.name}: ${parsed.error}` };
    try {
      if (format === 'openpose') {
        const read = readOpenPose(parsed.value, file.name);
        if (read.layout && layout && read.layout !== layout) {
          return { ok: false, error: `${file.name}: holds ${read.layout} keypoints but ${layoutFrom} holds ${layout}; use one model per import` };
        }
        if (read.layout && !layout) {
          layout = read.layout;
          layoutFrom = file.name;
        }
        raw.push(read.frame);
      } else if (format === 'coco') {
        readCocoResults(parsed.value, coco);
      } else {
        raw.push(...readMediaPipe(parsed.value, file.name, opts.imageSize!));
      }
    } catch (e) {
      if (e instanceof KeypointFileError) return { ok: false, error: `${file.name}: ${e.message}` };
      throw e;
    }
    if (raw.length + coco.length > opts.maxFrames) return { ok: false, error: `more than the limit of ${opts.maxFrames} frames` };
  }
  if (format === 'coco') raw.push(...cocoFrames(coco));
  if (!layout) return { ok: false, error: 'no person was detected in any file, so the keypoint layout is unknown' };
  if (raw.length === 0) return { ok: false, error: 'the files hold no frames' };

  const mapping = opts.mapping ?? BIPED_KEYPOINT_MAPPINGS[layout];
  const mappingProblem = checkKeypointMapping(mapping, layout);
  if (mappingProblem) return { ok: false, error: mappingProblem };
  const joints = Object.keys(mapping);
  const index = new Map(KEYPOINT_NAMES[layout].map((n, i) => [n, i]));
  const followed = followPerson(raw, opts.threshold);
  const frames = raw.map((f, t) => {
    const keypoints = followed.keypoints[t];
    return { source: f.source, points: joints.map((j) => (keypoints ? place(mapping[j], keypoints, index, opts.threshold) : null)) };
  });
  if (frames.every((f) => f.points.every((p) => p === null))) {
    return { ok: false, error: `no keypoint the mapping reads is ${opts.threshold} confident or more in any frame: nobody to lift (a lower threshold?)` };
  }
  const imageSize = opts.imageSize ?? estimateSize(frames);
  // A detector's points stray just off the frame, never a whole frame away: such a point is a
  // damaged file or the wrong --image-size, and the scene's drawing would grow with it.
  for (const f of frames) {
    const k = f.points.findIndex((p) => p && (p[0] < -imageSize.width || p[0] > 2 * imageSize.width || p[1] < -imageSize.height || p[1] > 2 * imageSize.height));
    if (k < 0) continue;
    const [u, v] = f.points[k]!;
    return {
      ok: false,
      error: `${f.source}: ${joints[k]} at (${u}, ${v}) lies more than a frame outside the ${imageSize.width}x${imageSize.height} image${opts.imageSize ? '' : ' (its size estimated from the points: give the image size)'}`,
    };
  }
  return { ok: true, value: { layout, joints, imageSize, imageSizeEstimated: !opts.imageSize, frames, crowded: followed.crowded, retaken: followed.retaken, doubtful: followed.doubtful } };
}

/** The first alternative whose sources are all confident, as their weighted mean; else null. */
function place(blends: KeypointMapping[string], keypoints: [number, number, number][], index: Map<string, number>, threshold: number): PixelPoint | null {
  for (const blend of blends) {
    const ks = blend.from.map((n) => keypoints[index.get(n)!]);
    if (!ks.every((k) => k[2] >= threshold)) continue;
    const w = blend.weights ?? blend.from.map(() => 1);
    const total = w.reduce((s, x) => s + x, 0);
    let u = 0;
    let v = 0;
    ks.forEach((k, i) => {
      u += (k[0] * w[i]) / total;
      v += (k[1] * w[i]) / total;
    });
    return [u, v];
  }
  return null;
}

function checkOptions(o: KeypointImportOptions, format: KeypointFormat): string | null {
  if (!['openpose', 'coco', 'mediapipe'].includes(format)) return `unknown keypoint format "${String(format)}" (expected openpose, coco or mediapipe)`;
  if (!(Number.isFinite(o.threshold) && o.threshold >= 0 && o.threshold <= 1)) return `threshold must be a number in 0..1, got ${o.threshold}`;
  if (o.imageSize && !(o.imageSize.width > 0 && o.imageSize.height > 0 && Number.isFinite(o.imageSize.width) && Number.isFinite(o.imageSize.height))) {
    return `imageSize must have a positive width and height, got ${o.imageSize.width}×${o.imageSize.height}`;
  }
  if (format === 'mediapipe' && !o.imageSize) return 'MediaPipe landmarks are fractions of the image size; give the image size in pixels (imageSize)';
  return null;
}

/** A mapping problem as a sentence naming the path, or null. Mappings may come from user files. */
export function checkKeypointMapping(mapping: unknown, layout: KeypointLayout): string | null {
  if (typeof mapping !== 'object' || mapping === null || Array.isArray(mapping)) return 'mapping: expected an object of target point → alternatives';
  const names = new Set(KEYPOINT_NAMES[layout]);
  const entries = Object.entries(mapping);
  if (entries.length === 0) return 'mapping: has no target points';
  for (const [target, blends] of entries) {
    if (!Array.isArray(blends) || blends.length === 0) return `mapping.${target}: expected a non-empty list of alternatives`;
    for (let i = 0; i < blends.length; i++) {
      const b: unknown = blends[i];
      const at = `mapping.${target}[${i}]`;
      if (typeof b !== 'object' || b === null || !Array.isArray((b as { from?: unknown }).from)) return `${at}.from: expected a list of keypoint names`;
      const { from, weights } = b as { from: unknown[]; weights?: unknown };
      if (from.length === 0) return `${at}.from: is empty`;
      for (let k = 0; k < from.length; k++) {
        if (typeof from[k] !== 'string' || !names.has(from[k] as string)) return `${at}.from[${k}]: ${JSON.stringify(from[k])} is not a ${layout} keypoint`;
      }
      if (weights !== undefined) {
        if (!Array.isArray(weights) || weights.length !== from.length || !weights.every((w) => typeof w === 'number' && Number.isFinite(w) && w >= 0)) {
          return `${at}.weights: expected ${from.length} non-negative numbers`;
        }
        if (!(weights.reduce((s: number, w: number) => s + w, 0) > 0)) return `${at}.weights: must not all be zero`;
      }
    }
  }
  return null;
}

/** The smallest whole-pixel size holding every point (at least 1 × 1). */
function estimateSize(frames: KeypointImport['frames']): KeypointImageSize {
  let w = 1;
  let h = 1;
  for (const f of frames) {
    for (const p of f.points) {
      if (p) {
        w = Math.max(w, Math.ceil(p[0]));
        h = Math.max(h, Math.ceil(p[1]));
      }
    }
  }
  return { width: w, height: h };
}
