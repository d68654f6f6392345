import {
  otherEnd,
  segmentKey,
  skeletonTopology,
  type JointId,
  type SegmentId,
  type Skeleton,
} from './skeleton.ts';

/**
 * A hierarchy over a point skeleton, for formats that need one (BVH, glTF skins).
 *
 * Every joint is in exactly one tree. A skeleton with several connected parts gives one tree per
 * part; the trees are siblings (each has parent -1) and writers hang them under one virtual root
 * at the origin, so a single hierarchy can still hold them all.
 */
export interface SpanningTree {
  /** One root per connected part; `roots[0]` is the chosen (or most central) root. */
  roots: JointId[];
  /** By joint: its parent in the tree, or -1 for a root. */
  parent: JointId[];
  /** By joint: the tree segment joining it to its parent, or -1 for a root. */
  parentSegment: SegmentId[];
  /** By joint: its children, the one heading the largest subtree first (ties: lower id first). */
  children: JointId[][];
  /** Every joint once, parents before children, part by part (roots[0]'s part first). */
  order: JointId[];
  /** Segments left out to break cycles (and duplicate links), as `"a>b"` keys, in segment order. */
  brokenSegments: string[];
  /** The same segments by id. */
  brokenSegmentIds: SegmentId[];
}

/**
 * Builds a breadth-first spanning tree of the point graph. Breadth-first keeps every joint at
 * its fewest-segments distance from the root, so a cycle is broken at the segment farthest from
 * the root. `root` defaults to the most central joint of the first part
 * ({@link skeletonTopology}'s `partCenter`); the other parts are rooted at their own centres,
 * or at `partRoots[part]` where given. Throws if a root is not a joint id.
 */
export function spanningTree(skeleton: Skeleton, root?: JointId, partRoots: JointId[] = []): SpanningTree {
  const n = skeleton.joints.length;
  for (const r of [root, ...partRoots]) {
    if (r !== undefined && !(Number.isInteger(r) && r >= 0 && r < n)) {
      throw new Error(`spanningTree: root ${r} is not a joint id (the skeleton has ${n} joints)`);
    }
  }
  const topo = skeletonTopology(skeleton);
  const firstPart = root === undefined ? 0 : topo.part[root];
  const roots: JointId[] = [];
  if (n > 0) roots.push(root ?? partRoots[firstPart] ?? topo.partCenter[firstPart]);
  topo.partCenter.forEach((c, p) => {
    if (p !== firstPart) roots.push(partRoots[p] ?? c);
  });

  const parent = new Array<JointId>(n).fill(-1);
  const parentSegment = new Array<SegmentId>(n).fill(-1);
  const visited = new Array<boolean>(n).fill(false);
  const inTree = new Array<boolean>(skeleton.segments.length).fill(false);
  const order: JointId[] = [];
  for (const r of roots) {
    visited[r] = true;
    const start = order.length;
    order.push(r);
    for (let i = start; i < order.length; i++) {
      const j = order[i];
      for (const s of topo.jointSegments[j]) {
        const o = otherEnd(skeleton.segments[s], j);
        if (visited[o]) continue;
        visited[o] = true;
        parent[o] = j;
        parentSegment[o] = s;
        inTree[s] = true;
        order.push(o);
      }
    }
  }

  // Subtree sizes, children before parents (reverse BFS order).
  const size = new Array<number>(n).fill(1);
  for (let i = order.length - 1; i >= 0; i--) {
    const j = order[i];
    if (parent[j] >= 0) size[parent[j]] += size[j];
  }
  const children: JointId[][] = Array.from({ length: n }, () => []);
  for (const j of order) if (parent[j] >= 0) children[parent[j]].push(j);
  for (const list of children) list.sort((a, b) => size[b] - size[a] || a - b);

  const brokenSegmentIds: SegmentId[] = [];
  inTree.forEach((t, s) => {
    if (!t) brokenSegmentIds.push(s);
  });
  return {
    roots,
    parent,
    parentSegment,
    children,
    order,
    brokenSegments: brokenSegmentIds.map((s) => segmentKey(skeleton, s)),
    brokenSegmentIds,
  };
}
