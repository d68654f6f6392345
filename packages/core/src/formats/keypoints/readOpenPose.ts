import type { KeypointLayout } from './keypointLayouts.ts';
import { expectArray, expectRecord, KeypointFileError, readTriples, type RawKeypointFrame } from './keypointJson.ts';

/**
 * One OpenPose `--write_json` file (one video frame): every person's `pose_keypoints_2d`, whose
 * length tells BODY_25 (75 numbers) from COCO-18 (54). A frame with no `people` is a frame with
 * nobody in it (layout `null`), and a person with no keypoints at all (`"pose_keypoints_2d": []`,
 * as OpenPose writes with the body model off) is left out. OpenPose writes (0, 0, 0) for an
 * undetected keypoint, which the confidence threshold then drops. Throws
 * {@link KeypointFileError} naming the field.
 */
export function readOpenPose(json: unknown, source: string): { layout: KeypointLayout | null; frame: RawKeypointFrame } {
  const root = expectRecord(json, '(top level)');
  const people = expectArray(root.people, 'people');
  let layout: KeypointLayout | null = null;
  const read: RawKeypointFrame['people'] = [];
  people.forEach((entry, i) => {
    const at = `people[${i}].pose_keypoints_2d`;
    const flat = expectArray(expectRecord(entry, `people[${i}]`).pose_keypoints_2d, at);
    if (flat.length === 0) return;
    const own: KeypointLayout | null = flat.length === 75 ? 'openpose-body25' : flat.length === 54 ? 'openpose-coco18' : null;
    if (!own) throw new KeypointFileError(`${at}: has ${flat.length} numbers, expected 75 (BODY_25) or 54 (COCO-18) — 3 per keypoint`);
    if (layout && own !== layout) throw new KeypointFileError(`${at}: has ${flat.length} numbers, but an earlier person's has ${layout === 'openpose-body25' ? 75 : 54}; one model per file`);
    layout = own;
    read.push(readTriples(flat, at));
  });
  return { layout, frame: { source, people: read } };
}
