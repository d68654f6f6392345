import type { RawKeypoint, RawKeypointFrame } from './keypointJson.ts';

/** One person's keypoints in every frame (null where they were not found), and how many frames held more than one person. */
export interface FollowedPerson {
  keypoints: (RawKeypoint[] | null)[];
  crowded: number;
  /** Frames where, the person followed lost, the largest in view was taken instead: maybe someone else. */
  retaken: number[];
  /**
   * Frames where the person taken, the nearest to where the one followed should be, may be someone
   * else: found after {@link RESUME_GAP} frames or more unseen, {@link JUMP_STEP} of a size or more
   * from where they should be (a bystander standing where the subject left the picture), or with
   * someone else within {@link JUMP_STEP} of a size of that place too (a person crossing in front).
   */
  doubtful: number[];
}

/** Fewest keypoints confident in both frames for a person to be matched to the one followed. */
const MIN_SHARED = 3;
/** Farthest a person may be from the one followed (mean keypoint distance, in that one's sizes) and still be them. */
const MAX_STEP = 0.5;

/** Frames the followed person may go unmatched before the largest person in view is taken instead. */
const MAX_MISSED = 10;
/** Frames unseen after which finding the person again is reported: estimators drop a frame or two of anyone now and then. */
const RESUME_GAP = 3;
/** A match this far (in sizes) from where the person should be is reported: people move a few hundredths of their size a frame. */
const JUMP_STEP = 0.25;

/**
 * The person a pose estimator saw, followed through the frames: estimators list the people of
 * each frame in no lasting order, so taking the first one in each swaps subjects whenever two are
 * in view. The first frame with anyone in it starts with the largest (the extent of their
 * keypoints at least `threshold` confident); each later frame takes the person nearest where the
 * one last taken should be by now, moving on as they were moving ({@link predicted}) — mean
 * distance over the keypoints both have confident, in units of the last one's size — and nobody
 * where no one is within {@link MAX_STEP} of a size (the subject out of view, or hidden while
 * someone else is seen). After {@link MAX_MISSED} frames without them, the largest
 * person in view is taken again, as at the start. Both a retake and a match that may be someone
 * else ({@link FollowedPerson.doubtful}) are reported: keypoints alone cannot tell who is who.
 */
export function followPerson(frames: RawKeypointFrame[], threshold: number): FollowedPerson {
  let last: RawKeypoint[] | null = null;
  let before: RawKeypoint[] | null = null;
  let missed = 0;
  let crowded = 0;
  const retaken: number[] = [];
  const doubtful: number[] = [];
  const keypoints = frames.map(({ people }, t) => {
    if (people.length > 1) crowded++;
    let chosen: RawKeypoint[] | null = null;
    const size = last ? extent(last, threshold) : 0;
    if (!(size > 0) || missed >= MAX_MISSED) {
      let largest = 0;
      for (const person of people) {
        const size = extent(person, threshold);
        if (size > largest) [largest, chosen] = [size, person];
      }
      if (chosen && last) retaken.push(t);
      before = null;
    } else {
      const expected = before ? predicted(before, last!, missed + 1, threshold) : last!;
      let nearest = MAX_STEP;
      let within = 0;
      for (const person of people) {
        const d = meanDistance(expected, person, threshold);
        if (d !== null && d / size <= JUMP_STEP) within++;
        if (d !== null && d / size <= nearest) [nearest, chosen] = [d / size, person];
      }
      // Two people where the one followed should be: the nearer is taken, but that may be someone
      // crossing in front (who then went on being followed after the subject was hidden).
      if (chosen && (missed >= RESUME_GAP || nearest >= JUMP_STEP || within > 1)) doubtful.push(t);
    }
    if (chosen) [before, last, missed] = [missed === 0 ? last : null, chosen, 0];
    else missed++;
    return chosen;
  });
  return { keypoints, crowded, retaken, doubtful };
}

/**
 * Where a person seen at `before` and then at `last` (one frame apart) should be `ahead` frames
 * after `last`, keypoint by keypoint, at the same speed: two people of a size crossing are told
 * apart by where they are going. A keypoint not confident in both stays where it was last.
 */
function predicted(before: RawKeypoint[], last: RawKeypoint[], ahead: number, threshold: number): RawKeypoint[] {
  return last.map((k, i): RawKeypoint => {
    const b = before[i];
    return b && b[2] >= threshold && k[2] >= threshold ? [k[0] + ahead * (k[0] - b[0]), k[1] + ahead * (k[1] - b[1]), k[2]] : k;
  });
}

/** The diagonal of the box around a person's confident keypoints (0 with fewer than two). */
function extent(person: RawKeypoint[], threshold: number): number {
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity, n = 0;
  for (const [x, y, c] of person) {
    if (!(c >= threshold)) continue;
    n++;
    minX = Math.min(minX, x);
    minY = Math.min(minY, y);
    maxX = Math.max(maxX, x);
    maxY = Math.max(maxY, y);
  }
  return n >= 2 ? Math.hypot(maxX - minX, maxY - minY) : 0;
}

/** Mean distance between two people's keypoints confident in both, or null with fewer than {@link MIN_SHARED}. */
function meanDistance(a: RawKeypoint[], b: RawKeypoint[], threshold: number): number | null {
  let sum = 0, n = 0;
  for (let i = 0; i < Math.min(a.length, b.length); i++) {
    if (!(a[i][2] >= threshold && b[i][2] >= threshold)) continue;
    sum += Math.hypot(a[i][0] - b[i][0], a[i][1] - b[i][1]);
    n++;
  }
  return n >= MIN_SHARED ? sum / n : null;
}
