import type { KeypointLayout } from './keypointLayouts.ts';
import { expectArray, expectRecord, KeypointFileError, readTriples, type RawKeypointFrame } from './keypointJson.ts';

/**
 * One OpenPose `--write_json` file (one video frame): the first person's `pose_keypoints_2d`,
 * whose length tells BODY_25 (75 numbers) from COCO-18 (54). A frame with no `people` is a frame
 * with nobody in it (layout `null`), and so is one whose first person has no keypoints at all
 * (`"pose_keypoints_2d": []`, as OpenPose writes with the body model off). OpenPose writes
 * (0, 0, 0) for an undetected keypoint, which the confidence threshold then drops. Throws
 * {@link KeypointFileError} naming the field.
 */
export function readOpenPose(json: unknown, source: string): { layout: KeypointLayout | null; frame: RawKeypointFrame } {
  const root = expectRecord(json, '(top level)');
  const people = expectArray(root.people, 'people');
  if (people.length === 0) return { layout: null, frame: { source, keypoints: null } };
  const person = expectRecord(people[0], 'people[0]');
  const flat = expectArray(person.pose_keypoints_2d, 'people[0].pose_keypoints_2d');
  if (flat.length === 0) return { layout: null, frame: { source, keypoints: null } };
  const layout: KeypointLayout | null = flat.length === 75 ? 'openpose-body25' : flat.length === 54 ? 'openpose-coco18' : null;
  if (!layout) {
    throw new KeypointFileError(
      `people[0].pose_keypoints_2d: has ${flat.length} numbers, expected 75 (BODY_25) or 54 (COCO-18) — 3 per keypoint`,
    );
  }
  return { layout, frame: { source, keypoints: readTriples(flat, 'people[0].pose_keypoints_2d') } };
}
