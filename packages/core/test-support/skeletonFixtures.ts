import { makeSkeleton, type Skeleton } from '../src/skeleton/skeleton.ts';

/**
 * The unit square as a closed loop: a (0,0,0) – b (1,0,0) – c (1,1,0) – d (0,1,0) – a, segments in
 * that order, every one 1 long. The smallest cycle: for what must break a loop (exporters) or
 * close it (the global solve). A fresh skeleton each call.
 */
export function closedQuad(): Skeleton {
  return makeSkeleton({
    joints: [
      { name: 'a', rest: [0, 0, 0] },
      { name: 'b', rest: [1, 0, 0] },
      { name: 'c', rest: [1, 1, 0] },
      { name: 'd', rest: [0, 1, 0] },
    ],
    segments: [
      ['a', 'b'],
      ['b', 'c'],
      ['c', 'd'],
      ['d', 'a'],
    ],
  });
}

/**
 * A straight arm along +x: shoulder (0,0,0) – elbow (1,0,0) – wrist (2,0,0), both limbs 1 long, so
 * a pose is easy to write by hand (elbow at the upper arm's direction, wrist one more unit on).
 * A fresh skeleton each call.
 */
export function straightArm(): Skeleton {
  return makeSkeleton({
    joints: [
      { name: 'shoulder', rest: [0, 0, 0] },
      { name: 'elbow', rest: [1, 0, 0] },
      { name: 'wrist', rest: [2, 0, 0] },
    ],
    segments: [
      ['shoulder', 'elbow'],
      ['elbow', 'wrist'],
    ],
  });
}
