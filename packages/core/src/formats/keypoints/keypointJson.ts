/** Shared pieces of the keypoint readers: their common output and JSON shape checks that name the field. */

/** A keypoint as read: pixel x, y and the estimator's confidence. */
export type RawKeypoint = [x: number, y: number, confidence: number];

/** One frame as read from a file, before one person is followed through the frames and mapped. */
export interface RawKeypointFrame {
  /** Where the frame came from: the file name, `name#index` within a file, or a COCO image id. */
  source: string;
  /** Each person detected, their keypoints in the layout's order; empty when nobody was. */
  people: RawKeypoint[][];
}

/** A reader's expected failure: a sentence naming the field. */
export class KeypointFileError extends Error {}

/** A short description of a JSON value for messages: `a string ("abc")`, `null`, `an array`. */
export function describeJson(v: unknown): string {
  if (v === undefined) return 'nothing (the field is missing)';
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of ${v.length}`;
  if (typeof v === 'string') return `a string (${JSON.stringify(v.length > 20 ? `${v.slice(0, 20)}…` : v)})`;
  if (typeof v === 'object') return 'an object';
  return typeof v === 'number' ? `the number ${v}` : `${typeof v} ${String(v)}`;
}

export const isRecord = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v);

/** `v` as an array, or a {@link KeypointFileError} at `path`. */
export function expectArray(v: unknown, path: string): unknown[] {
  if (!Array.isArray(v)) throw new KeypointFileError(`${path}: expected an array, got ${describeJson(v)}`);
  return v;
}

/** `v` as an object, or a {@link KeypointFileError} at `path`. */
export function expectRecord(v: unknown, path: string): Record<string, unknown> {
  if (!isRecord(v)) throw new KeypointFileError(`${path}: expected an object, got ${describeJson(v)}`);
  return v;
}

/** `v` as a finite number, or a {@link KeypointFileError} at `path`. */
export function expectNumber(v: unknown, path: string): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) throw new KeypointFileError(`${path}: expected a number, got ${describeJson(v)}`);
  return v;
}

/** A flat `[x, y, c, x, y, c, …]` list as keypoints, checking every number. */
export function readTriples(list: unknown[], path: string): RawKeypoint[] {
  const out: RawKeypoint[] = [];
  for (let i = 0; i < list.length; i += 3) {
    out.push([expectNumber(list[i], `${path}[${i}]`), expectNumber(list[i + 1], `${path}[${i + 1}]`), expectNumber(list[i + 2], `${path}[${i + 2}]`)]);
  }
  return out;
}
