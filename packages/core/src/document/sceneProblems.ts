import { distance } from '../math/vec3.ts';
import type { DocumentSkeleton, Scene } from './schema.ts';

/**
 * The shortest segment the skeleton accepts, in metres. Shorter segments have no usable
 * direction, and the solver divides by segment length.
 */
export const MIN_SEGMENT_LENGTH = 1e-6;

/** What is wrong, as a value edits can return: `{ ok: false, reason: 'zero-length segment' }`. */
export type SkeletonProblemReason =
  | 'duplicate id'
  | 'duplicate name'
  | 'unknown point'
  | 'unknown segment'
  | 'same point'
  | 'duplicate segment'
  | 'zero-length segment'
  | 'unknown frame';

/** One problem found in a scene: a path (relative to the scene), its kind and a sentence fragment. */
export interface SceneProblem {
  path: (string | number)[];
  reason: SkeletonProblemReason;
  message: string;
}

function duplicates<T>(items: readonly T[], key: (t: T) => string, report: (i: number, first: number, k: string) => void): Map<string, number> {
  const seen = new Map<string, number>();
  items.forEach((item, i) => {
    const k = key(item);
    const first = seen.get(k);
    if (first !== undefined) report(i, first, k);
    else seen.set(k, i);
  });
  return seen;
}

/**
 * Checks what the skeleton's schema alone cannot: unique point ids, names and segment ids,
 * segments between two different known points, no two segments joining the same pair, and no
 * segment shorter than {@link MIN_SEGMENT_LENGTH}. Paths start at `skeleton`.
 */
export function skeletonProblems(skeleton: DocumentSkeleton): SceneProblem[] {
  const problems: SceneProblem[] = [];
  const add = (path: (string | number)[], reason: SkeletonProblemReason, message: string): void => {
    problems.push({ path: ['skeleton', ...path], reason, message });
  };
  const byId = duplicates(skeleton.points, (p) => p.id, (i, j, k) => add(['points', i, 'id'], 'duplicate id', `duplicate point id "${k}" (also point ${j})`));
  duplicates(skeleton.points, (p) => p.name, (i, j, k) => add(['points', i, 'name'], 'duplicate name', `duplicate point name "${k}" (also point ${j})`));
  duplicates(skeleton.segments, (s) => s.id, (i, j, k) => add(['segments', i, 'id'], 'duplicate id', `duplicate segment id "${k}" (also segment ${j})`));
  const pairs = new Map<string, number>();
  skeleton.segments.forEach((s, i) => {
    const a = byId.get(s.a);
    const b = byId.get(s.b);
    if (a === undefined) return add(['segments', i, 'a'], 'unknown point', `unknown point id "${s.a}"`);
    if (b === undefined) return add(['segments', i, 'b'], 'unknown point', `unknown point id "${s.b}"`);
    if (a === b) return add(['segments', i, 'b'], 'same point', `segment joins point "${s.a}" to itself`);
    const pair = a < b ? `${a} ${b}` : `${b} ${a}`;
    const other = pairs.get(pair);
    if (other !== undefined) return add(['segments', i], 'duplicate segment', `segment joins the same points as segment ${other}`);
    pairs.set(pair, i);
    const length = distance(skeleton.points[a].rest, skeleton.points[b].rest);
    if (!(length >= MIN_SEGMENT_LENGTH)) {
      add(['segments', i], 'zero-length segment', `zero-length segment: points "${s.a}" and "${s.b}" are at the same place (length ${length} m)`);
    }
  });
  return problems;
}

/**
 * Every problem in a scene beyond its schema: the skeleton's (see {@link skeletonProblems}),
 * and poses that name a frame, point or segment that does not exist.
 */
export function sceneProblems(scene: Scene, frameIds: ReadonlySet<string>): SceneProblem[] {
  const problems = skeletonProblems(scene.skeleton);
  const points = new Set(scene.skeleton.points.map((p) => p.id));
  const segments = new Set(scene.skeleton.segments.map((s) => s.id));
  for (const [frameId, pose] of Object.entries(scene.poses)) {
    if (!frameIds.has(frameId)) {
      problems.push({ path: ['poses', frameId], reason: 'unknown frame', message: `no frame has id "${frameId}"` });
      continue;
    }
    for (const field of ['targets', 'pins', 'positions'] as const) {
      for (const pointId of Object.keys(pose[field])) {
        if (!points.has(pointId)) problems.push({ path: ['poses', frameId, field, pointId], reason: 'unknown point', message: `unknown point id "${pointId}"` });
      }
    }
    for (const segmentId of Object.keys(pose.flips)) {
      if (!segments.has(segmentId)) problems.push({ path: ['poses', frameId, 'flips', segmentId], reason: 'unknown segment', message: `unknown segment id "${segmentId}"` });
    }
  }
  return problems;
}
