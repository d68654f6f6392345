import {
  describeJson,
  expectArray,
  expectNumber,
  expectRecord,
  isRecord,
  KeypointFileError,
  type RawKeypoint,
  type RawKeypointFrame,
} from './keypointJson.ts';

/** Pixel size of the frames, to scale MediaPipe's normalized coordinates. */
export interface KeypointImageSize {
  width: number;
  height: number;
}

/**
 * MediaPipe Pose landmarks as JSON, in the shapes its APIs dump: a list of 33 landmarks
 * `{x, y, z, visibility, presence}`; an object holding one under `landmarks`, `pose_landmarks`,
 * `poseLandmarks` or `landmark` (protobuf JSON), possibly wrapped as a list of poses (the Tasks
 * API — the first pose is taken; an empty list means nobody); or a list, or `{frames: [...]}`,
 * of such frames. x and y are fractions of the image width and height, so `imageSize` scales
 * them to pixels. The confidence is `visibility`, else `presence`, else 1.
 * Throws {@link KeypointFileError} naming the field.
 */
export function readMediaPipe(json: unknown, source: string, imageSize: KeypointImageSize): RawKeypointFrame[] {
  if (isRecord(json) && Array.isArray(json.frames)) {
    return json.frames.map((f, i) => ({ source: `${source}#${i}`, people: pose(f, `frames[${i}]`, imageSize) }));
  }
  if (Array.isArray(json) && json.length > 0 && !looksLikeLandmark(json[0])) {
    return json.map((f, i) => ({ source: `${source}#${i}`, people: pose(f, `[${i}]`, imageSize) }));
  }
  return [{ source, people: pose(json, '(top level)', imageSize) }];
}

const looksLikeLandmark = (v: unknown): boolean => isRecord(v) && 'x' in v;
const WRAPPERS = ['landmarks', 'pose_landmarks', 'poseLandmarks', 'landmark'] as const;

/** One frame's pose as its 33 landmarks in pixels (none when the frame holds no pose). */
function pose(v: unknown, path: string, size: KeypointImageSize): RawKeypoint[][] {
  let list: unknown = v;
  let at = path;
  // Unwrap at most a few levels: {pose_landmarks: {landmark: [...]}}, {landmarks: [[...]]}.
  for (let depth = 0; depth < 4; depth++) {
    if (isRecord(list)) {
      const rec = list;
      const key = WRAPPERS.find((k) => k in rec);
      if (!key) throw new KeypointFileError(`${at}: expected landmarks (a list of 33, or an object with "landmarks"), got an object with ${Object.keys(rec).slice(0, 5).map((k) => JSON.stringify(k)).join(', ') || 'no fields'}`);
      list = rec[key];
      at = `${at === '(top level)' ? '' : `${at}.`}${key}`;
    } else if (Array.isArray(list) && list.length > 0 && !looksLikeLandmark(list[0])) {
      list = list[0];
      at = `${at}[0]`;
    } else break;
  }
  const landmarks = expectArray(list, at);
  if (landmarks.length === 0) return [];
  if (landmarks.length !== 33) throw new KeypointFileError(`${at}: has ${landmarks.length} landmarks, expected 33 (MediaPipe Pose)`);
  return [landmarks.map((item, i): RawKeypoint => {
    const p = `${at}[${i}]`;
    const l = expectRecord(item, p);
    const x = expectNumber(l.x, `${p}.x`);
    const y = expectNumber(l.y, `${p}.y`);
    const c = l.visibility !== undefined ? l.visibility : l.presence !== undefined ? l.presence : 1;
    if (typeof c !== 'number' || !Number.isFinite(c)) throw new KeypointFileError(`${p}.visibility: expected a number, got ${describeJson(c)}`);
    return [x * size.width, y * size.height, c];
  })];
}
