import { naturalCompare } from './naturalCompare.ts';
import {
  describeJson,
  expectArray,
  expectNumber,
  expectRecord,
  isRecord,
  KeypointFileError,
  readTriples,
  type RawKeypoint,
  type RawKeypointFrame,
} from './keypointJson.ts';

/** A detection read from a COCO file, before the detections are grouped by image. */
export interface CocoDetection {
  imageId: number | string;
  rank: number;
  keypoints: RawKeypoint[];
}

/**
 * COCO keypoint results — a list of `{image_id, category_id, keypoints: [x, y, v] × 17, score}`
 * — or a COCO annotation file's `annotations` list. Each image becomes one frame (in image-id
 * order: numeric when every id is a number, else natural string order) holding its people, best
 * first: highest `score`, or most `num_keypoints` in annotations. Entries whose `category_id` is not 1
 * (person) are ignored. The third number per keypoint is used as the confidence (a score in
 * results; 0/1/2 visibility in annotations, so unlabelled points drop out).
 * `entries` collects every entry, for callers that merge several files.
 * Throws {@link KeypointFileError} naming the field.
 */
export function readCocoResults(json: unknown, entries: CocoDetection[] = []): CocoDetection[] {
  const list = Array.isArray(json)
    ? json
    : isRecord(json) && 'annotations' in json
      ? expectArray(json.annotations, 'annotations')
      : (() => {
          throw new KeypointFileError(`(top level): expected a list of keypoint results or an object with "annotations", got ${describeJson(json)}`);
        })();
  const at = Array.isArray(json) ? '' : 'annotations';
  list.forEach((item, i) => {
    const path = `${at}[${i}]`;
    const entry = expectRecord(item, path);
    if (entry.category_id !== undefined && expectNumber(entry.category_id, `${path}.category_id`) !== 1) return;
    const imageId = entry.image_id;
    if (typeof imageId !== 'string' && !(typeof imageId === 'number' && Number.isFinite(imageId))) {
      throw new KeypointFileError(`${path}.image_id: expected a number or a string, got ${describeJson(imageId)}`);
    }
    const flat = expectArray(entry.keypoints, `${path}.keypoints`);
    if (flat.length !== 51) throw new KeypointFileError(`${path}.keypoints: has ${flat.length} numbers, expected 51 (17 keypoints × x, y, v)`);
    const rank =
      entry.score !== undefined
        ? expectNumber(entry.score, `${path}.score`)
        : entry.num_keypoints !== undefined
          ? expectNumber(entry.num_keypoints, `${path}.num_keypoints`)
          : 0;
    entries.push({ imageId, rank, keypoints: readTriples(flat, `${path}.keypoints`) });
  });
  return entries;
}

/** One frame per image id, its people best-ranked first, in image-id order. */
export function cocoFrames(entries: CocoDetection[]): RawKeypointFrame[] {
  const byImage = new Map<number | string, CocoDetection[]>();
  for (const e of entries) {
    const list = byImage.get(e.imageId);
    if (list) list.push(e);
    else byImage.set(e.imageId, [e]);
  }
  const ids = [...byImage.keys()];
  const numeric = ids.every((id) => typeof id === 'number');
  ids.sort((a, b) => (numeric ? (a as number) - (b as number) : naturalCompare(String(a), String(b))));
  return ids.map((id) => ({ source: String(id), people: byImage.get(id)!.sort((a, b) => b.rank - a.rank).map((e) => e.keypoints) }));
}
