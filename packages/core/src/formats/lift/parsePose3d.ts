import type { Flip, Pose } from '../../skeleton/pose.ts';
import { segmentKey, type Skeleton } from '../../skeleton/skeleton.ts';
import { fieldError, issueMessage } from './issueMessage.ts';
import { pose3dSchema, type Pose3dFile } from './liftSchema.ts';
import { parseJson, type ParseResult } from './parseJson.ts';

/** One frame of a `flipbook3d.pose3d/1` file in the core's terms, with its diagnostics. */
export interface Pose3dFrame {
  pose: Pose;
  residualPx: number;
  /** Strained segments by key (`"a>b"`) with the length they ended at. */
  strained: { segment: string; length: number }[];
}

/**
 * Reads a `flipbook3d.pose3d/1` document (what `flipbook3d lift` writes). Shape errors come back
 * as one message naming the field, as for {@link parseLift}.
 */
export function parsePose3d(text: string): ParseResult<Pose3dFile> {
  const json = parseJson(text);
  if (!json.ok) return json;
  const checked = pose3dSchema.safeParse(json.value, { error: fieldError });
  if (!checked.success) return { ok: false, error: issueMessage(checked.error.issues[0]) };
  return { ok: true, value: checked.data };
}

/**
 * Matches a pose3d file to the skeleton it was solved for: every frame must name exactly the
 * skeleton's joints and give a flip for exactly its segments (keyed in the skeleton's direction).
 */
export function pose3dFrames(file: Pose3dFile, skeleton: Skeleton): ParseResult<Pose3dFrame[]> {
  const keys = skeleton.segments.map((_, s) => segmentKey(skeleton, s));
  const out: Pose3dFrame[] = [];
  for (let i = 0; i < file.frames.length; i++) {
    const f = file.frames[i];
    const names = Object.keys(f.joints);
    if (names.length !== skeleton.joints.length || skeleton.joints.some((j) => !Object.hasOwn(f.joints, j.name))) {
      return { ok: false, error: `frames[${i}].joints: expected exactly the skeleton's ${skeleton.joints.length} joints` };
    }
    if (Object.keys(f.flips).length !== keys.length || keys.some((k) => !Object.hasOwn(f.flips, k))) {
      return { ok: false, error: `frames[${i}].flips: expected one flip per segment, keyed "a>b" as the skeleton declares it` };
    }
    out.push({
      pose: { positions: skeleton.joints.map((j) => f.joints[j.name]), flips: keys.map((k): Flip => f.flips[k]) },
      residualPx: f.residualPx,
      strained: f.strained,
    });
  }
  return { ok: true, value: out };
}
