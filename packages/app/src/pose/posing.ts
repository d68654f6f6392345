import {
  documentSequence,
  type DocumentSequence,
  documentSkeleton,
  drawingAtTime,
  drawingStart,
  flipOf,
  flipTolerance,
  greedyFrame,
  inbetweenRig,
  makeProblem,
  oppositeFlip,
  posedDrawings,
  posePositions,
  projectPoint,
  refineFrame,
  restFrame,
  restPositions,
  sampleInbetween,
  spanningTree,
  type DocumentPose,
  type Flip,
  type FrameInput,
  type FrameSolution,
  type GreedyDetail,
  type InbetweenRig,
  type JointId,
  type PixelPoint,
  type PoseKey,
  type PreviousFrame,
  type ProjectDocument,
  type SegmentId,
  type SkeletonView,
  type SolveProblem,
  type SpanningTree,
  type WorldPoint,
} from '@flipbook3d/core';

/** How much more the dragged node counts than the other drawn nodes in the refine pass. */
export const DRAG_WEIGHT = 50;

/**
 * Everything posing needs about one skeleton seen through one drawing camera: the solver's
 * problem, the id maps, the spanning tree (what hangs off what, rooted at the hips when there is
 * a joint of that name) and the inbetweening rig. Built once per skeleton and camera.
 */
export interface PoseRig {
  view: SkeletonView;
  problem: SolveProblem;
  tree: SpanningTree;
  rig: InbetweenRig;
  rest: PreviousFrame;
}

const rigs = new WeakMap<object, WeakMap<object, PoseRig>>();

/** The rig for the document's skeleton and camera (cached by identity), or null without a segment to pose. */
export function poseRig(doc: ProjectDocument): PoseRig | null {
  const { skeleton, camera } = doc.scene;
  if (!skeleton.segments.length) return null;
  let byCamera = rigs.get(skeleton);
  if (!byCamera) rigs.set(skeleton, (byCamera = new WeakMap()));
  let rig = byCamera.get(camera);
  if (!rig) {
    const view = documentSkeleton(skeleton);
    const hips = view.skeleton.joints.findIndex((j) => j.name === 'hips');
    const root = hips >= 0 ? hips : undefined;
    const problem = makeProblem(view.skeleton, camera);
    rig = { view, problem, tree: spanningTree(view.skeleton, root), rig: inbetweenRig(view.skeleton, root), rest: restFrame(problem) };
    byCamera.set(camera, rig);
  }
  return rig;
}

/** Where a frame's pose comes from. */
export type PoseSource = 'key' | 'posed' | 'inbetween' | 'rest';

/** One frame's pose as posing sees it, by joint and segment index. */
export interface FramePose {
  positions: WorldPoint[];
  /** Every segment's toward/away state (from the positions; in-plane segments keep the inherited state). */
  flips: Flip[];
  /** The drawn position each node is matched to: stored targets, else the projection of the pose. */
  targets: (PixelPoint | undefined)[];
  pins: (WorldPoint | undefined)[];
  /** The animator's own toward/away choices. */
  explicitFlips: (Flip | undefined)[];
  source: PoseSource;
  entry: DocumentPose | null;
}

/** The frame's stored pose, if it has one. */
export function poseEntry(doc: ProjectDocument, index: number): DocumentPose | null {
  const f = doc.frames[index];
  return (f && doc.scene.poses[f.id]) ?? null;
}

/** Frame indices whose pose is a key, in order. */
export function keyFrames(doc: ProjectDocument): number[] {
  return doc.frames.flatMap((f, i) => (doc.scene.poses[f.id]?.key ? [i] : []));
}

function entryPositions(rig: PoseRig, entry: DocumentPose): WorldPoint[] {
  return posePositions(rig.view, entry.positions) ?? restPositions(rig.view.skeleton);
}

/** Every segment's toward/away state in `positions`; a segment in the picture plane keeps its `fallback` state. */
export function flipsOf(rig: PoseRig, positions: WorldPoint[], fallback: Flip[]): Flip[] {
  const tol = flipTolerance(rig.problem);
  return rig.view.skeleton.segments.map((s, i) => flipOf(rig.problem.camera, positions[s.a], positions[s.b], tol) ?? fallback[i]);
}

function projections(rig: PoseRig, positions: WorldPoint[]): (PixelPoint | undefined)[] {
  return positions.map((p) => projectPoint(rig.problem.camera, p) ?? undefined);
}

/** The keys of the document as the inbetweener takes them: times in screen frames. */
export function poseKeys(rig: PoseRig, doc: ProjectDocument): PoseKey[] {
  return keyFrames(doc).map((i) => {
    const e = poseEntry(doc, i)!;
    return { time: drawingStart(doc, i), positions: entryPositions(rig, e), easeIn: e.easeIn, easeOut: e.easeOut, hold: e.hold };
  });
}

/**
 * The pose of frame `index`: its stored pose if it has one; otherwise the inbetween of the keys
 * at its time (before the first key, the first key's pose; after the last, the last's — so a new
 * frame inherits the pose and flips of the one before); the rest pose when nothing is posed.
 */
export function framePose(rig: PoseRig, doc: ProjectDocument, index: number, keys: PoseKey[] = poseKeys(rig, doc)): FramePose {
  const n = rig.view.pointIds.length;
  const entry = poseEntry(doc, index);
  const none = { pins: new Array<WorldPoint | undefined>(n).fill(undefined), explicitFlips: new Array<Flip | undefined>(rig.view.segmentIds.length).fill(undefined) };
  if (entry) {
    const positions = entryPositions(rig, entry);
    const proj = projections(rig, positions);
    return {
      positions,
      flips: flipsOf(rig, positions, rig.rest.pose.flips),
      targets: rig.view.pointIds.map((id, j) => {
        const t = entry.targets[id];
        return t ? [t[0], t[1]] : proj[j];
      }),
      pins: rig.view.pointIds.map((id) => {
        const p = entry.pins[id];
        return p ? [p[0], p[1], p[2]] : undefined;
      }),
      explicitFlips: rig.view.segmentIds.map((id) => entry.flips[id]),
      source: entry.key ? 'key' : 'posed',
      entry,
    };
  }
  const positions = keys.length ? sampleInbetween(rig.rig, keys, drawingStart(doc, index)) : restPositions(rig.view.skeleton);
  return { positions, flips: flipsOf(rig, positions, rig.rest.pose.flips), targets: projections(rig, positions), ...none, source: keys.length ? 'inbetween' : 'rest', entry: null };
}

/**
 * The pose at screen time `time`, fractional between screen frames — what playback shows in 3D:
 * the keys' inbetween at that very time, so the motion moves on every display frame even while a
 * drawing is held on twos. A drawing posed on its own (not a key, not a stored inbetween) does not
 * steer the inbetweens and keeps its pose for its exposure. At each drawing's first screen frame
 * this is exactly {@link framePose}'s positions there.
 */
export function motionAt(rig: PoseRig, doc: ProjectDocument, time: number, keys: PoseKey[] = poseKeys(rig, doc)): WorldPoint[] {
  const entry = poseEntry(doc, drawingAtTime(doc, Math.floor(time)));
  if (entry && !entry.key && !isBaked(entry)) return entryPositions(rig, entry);
  if (keys.length) return sampleInbetween(rig.rig, keys, time);
  return entry ? entryPositions(rig, entry) : restPositions(rig.view.skeleton);
}

/** Joint `j` and every joint hanging off it in the spanning tree (for the root: the whole part). */
export function subtree(rig: PoseRig, j: JointId): Set<JointId> {
  const out = new Set<JointId>([j]);
  const stack = [j];
  while (stack.length) for (const c of rig.tree.children[stack.pop()!]) if (!out.has(c)) (out.add(c), stack.push(c));
  return out;
}

/** The end of segment `s` that hangs off the other in the spanning tree. */
export function childEnd(rig: PoseRig, s: SegmentId): JointId {
  const seg = rig.view.skeleton.segments[s];
  return rig.tree.parentSegment[seg.a] === s ? seg.a : seg.b;
}

/** A posing solve's result: the pose, its diagnostics, and the targets to store. */
export interface PoseSolve {
  solution: FrameSolution;
  placedBy: GreedyDetail['placedBy'];
  targets: (PixelPoint | undefined)[];
  explicitFlips: (Flip | undefined)[];
  pins: (WorldPoint | undefined)[];
}

function solve(rig: PoseRig, previous: PreviousFrame, frame: FrameInput): { solution: FrameSolution; placedBy: GreedyDetail['placedBy'] } {
  const greedy = greedyFrame(rig.problem, previous, frame);
  return { solution: refineFrame(rig.problem, frame, greedy), placedBy: greedy.placedBy };
}

/**
 * Drags node `joint` to `cursor` (sheet pixels) from the pose `base` the drag started on: the
 * thesis' conversion from the nodes that stay where they are drawn, then the global refine with
 * the dragged node weighted up. What hangs off the dragged node is carried along rigidly (drag a
 * knee and the ankle and foot slide with it) and its targets follow its new projection. A limb
 * drawn longer than it is stops at its full length, pointing at the cursor.
 */
export function dragSolve(rig: PoseRig, base: FramePose, joint: JointId, cursor: PixelPoint): PoseSolve {
  const carried = subtree(rig, joint);
  carried.delete(joint);
  const targets = base.targets.map((t, j) => (j === joint ? cursor : carried.has(j) ? undefined : t));
  const frame: FrameInput = { targets, pins: base.pins, flips: base.explicitFlips, weights: targets.map((_, j) => (j === joint ? DRAG_WEIGHT : 1)) };
  const { solution, placedBy } = solve(rig, { pose: { positions: base.positions, flips: base.flips }, targets: base.targets }, frame);
  const proj = projections(rig, solution.pose.positions);
  return { solution, placedBy, targets: targets.map((t, j) => (carried.has(j) ? proj[j] : t)), explicitFlips: base.explicitFlips, pins: base.pins };
}

/**
 * Flips segment `s` toward/away (the animator's choice, kept as a hard constraint): its hanging
 * end goes to the other root of its drawn line, and everything hanging off that end follows,
 * re-converted onto its own drawn lines with its own toward/away states.
 */
export function flipSolve(rig: PoseRig, base: FramePose, s: SegmentId): PoseSolve {
  const moving = subtree(rig, childEnd(rig, s));
  const explicitFlips = base.explicitFlips.slice();
  explicitFlips[s] = oppositeFlip(base.flips[s]);
  const frame: FrameInput = { targets: base.targets, pins: base.pins, flips: explicitFlips };
  const previous: PreviousFrame = { pose: { positions: base.positions, flips: base.flips }, targets: base.targets.map((t, j) => (moving.has(j) ? undefined : t)) };
  const { solution, placedBy } = solve(rig, previous, frame);
  return { solution, placedBy, targets: base.targets, explicitFlips, pins: base.pins };
}

/**
 * Flips segment `s` in every posed drawing from frame `from` to `to` (0-based, inclusive: the
 * drawings the sequence solve reads, a pose with drawn targets), each to the other side of where
 * it is in that frame, as {@link flipSolve} does in one — for a stretch the animator sees
 * mirrored, one action instead of a press per frame. The flips are the animator's and held by
 * the next sequence solve. Returns the document and the frames flipped.
 */
export function flipOverFrames(rig: PoseRig, doc: ProjectDocument, s: SegmentId, from: number, to: number): { doc: ProjectDocument; frames: number[] } {
  const indices = posedDrawings(doc, from, to);
  let out = doc;
  for (const i of indices) {
    const base = framePose(rig, doc, i, []);
    const r = flipSolve(rig, base, s);
    out = setPose(out, i, toEntry(rig, { ...r, positions: r.solution.pose.positions }, base.entry));
  }
  return { doc: out, frames: indices };
}

/** Pins joint `j` where it is now (or unpins it) and re-solves the frame with the pin. */
export function pinSolve(rig: PoseRig, base: FramePose, j: JointId): PoseSolve {
  const pins = base.pins.slice();
  pins[j] = pins[j] ? undefined : [base.positions[j][0], base.positions[j][1], base.positions[j][2]];
  const frame: FrameInput = { targets: base.targets, pins, flips: base.explicitFlips };
  const { solution, placedBy } = solve(rig, { pose: { positions: base.positions, flips: base.flips }, targets: base.targets }, frame);
  return { solution, placedBy, targets: base.targets, explicitFlips: base.explicitFlips, pins };
}

/** The document form of a solved pose; key and eases carried over from `previous` (a new pose is a key). */
export function toEntry(rig: PoseRig, s: Pick<PoseSolve, 'targets' | 'pins' | 'explicitFlips'> & { positions: WorldPoint[] }, previous: DocumentPose | null): DocumentPose {
  const { pointIds, segmentIds } = rig.view;
  const record = <T>(ids: string[], values: (T | undefined)[]): Record<string, T> => {
    const out: Record<string, T> = {};
    values.forEach((v, i) => {
      if (v !== undefined) out[ids[i]] = v;
    });
    return out;
  };
  return {
    targets: record(pointIds, s.targets),
    pins: record(pointIds, s.pins),
    flips: record(segmentIds, s.explicitFlips),
    key: previous?.key ?? true,
    positions: record(pointIds, s.positions),
    easeIn: previous?.easeIn ?? 0,
    easeOut: previous?.easeOut ?? 0,
    hold: previous?.hold ?? false,
  };
}

/** The document with frame `index`'s pose replaced (or removed, for null). */
export function setPose(doc: ProjectDocument, index: number, pose: DocumentPose | null): ProjectDocument {
  const id = doc.frames[index].id;
  const poses = { ...doc.scene.poses };
  if (pose) poses[id] = pose;
  else delete poses[id];
  return { ...doc, scene: { ...doc.scene, poses } };
}

/**
 * Makes frame `index` a key (storing the pose it shows) or, if it is one, an ordinary posed frame
 * (kept, but no longer steering the inbetweens).
 */
export function toggleKey(rig: PoseRig, doc: ProjectDocument, index: number): ProjectDocument {
  const entry = poseEntry(doc, index);
  if (entry) return setPose(doc, index, { ...entry, key: !entry.key });
  const p = framePose(rig, doc, index);
  return setPose(doc, index, toEntry(rig, { ...p, positions: p.positions }, null));
}

/** Sets the key's slow-in / slow-out / hold. Frames without a stored pose are left alone. */
export function setEase(doc: ProjectDocument, index: number, patch: Partial<Pick<DocumentPose, 'easeIn' | 'easeOut' | 'hold'>>): ProjectDocument {
  const entry = poseEntry(doc, index);
  return entry ? setPose(doc, index, { ...entry, ...patch }) : doc;
}

/**
 * Stores the inbetweens: every frame between the first and last key that is not itself posed gets
 * the keys' inbetween at its time (not a key), so exporters and the animator see it; frames that
 * held an older stored inbetween are recomputed. Posed drawings are left alone. Where there is
 * nothing to write (fewer than two keys, or no frame between them without a pose of its own),
 * `doc` itself comes back.
 */
export function bakeInbetweens(rig: PoseRig, doc: ProjectDocument): ProjectDocument {
  const keys = keyFrames(doc);
  if (keys.length < 2) return doc;
  const spline = poseKeys(rig, doc);
  const poses = { ...doc.scene.poses };
  let written = 0;
  for (let i = keys[0] + 1; i < keys[keys.length - 1]; i++) {
    const id = doc.frames[i].id;
    const old = poses[id];
    if (old && !isBaked(old)) continue;
    const positions = sampleInbetween(rig.rig, spline, drawingStart(doc, i));
    poses[id] = { ...toEntry(rig, { positions, targets: [], pins: [], explicitFlips: [] }, null), key: false };
    written++;
  }
  // Nothing to write (every frame between the keys has a pose of its own) is no edit at all.
  return written ? { ...doc, scene: { ...doc.scene, poses } } : doc;
}

/** A stored inbetween: not a key, with nothing the animator chose (no targets, pins or flips). */
function isBaked(e: DocumentPose): boolean {
  return !e.key && !Object.keys(e.targets).length && !Object.keys(e.pins).length && !Object.keys(e.flips).length;
}

/**
 * Retimes a key: moves frame `from`'s key pose onto frame `to`. Refused (a message) when `from`
 * is not a key or `to` holds a pose of its own (a key, or a posed drawing); a stored inbetween
 * there is replaced. Stored inbetweens are recomputed for the new timing.
 */
export function moveKey(rig: PoseRig, doc: ProjectDocument, from: number, to: number): ProjectDocument | string {
  const entry = poseEntry(doc, from);
  if (!entry?.key) return `Frame ${from + 1} is not a key.`;
  if (from === to) return doc;
  const there = poseEntry(doc, to);
  if (there?.key) return `Frame ${to + 1} is already a key; move that one first.`;
  if (there && !isBaked(there)) return `Frame ${to + 1} is posed on its drawing; clear its pose first.`;
  const hadBaked = Object.values(doc.scene.poses).some(isBaked);
  const moved = setPose(setPose(doc, from, null), to, entry);
  return hadBaked ? bakeInbetweens(rig, clearBaked(moved)) : moved;
}

function clearBaked(doc: ProjectDocument): ProjectDocument {
  const poses = Object.fromEntries(Object.entries(doc.scene.poses).filter(([, e]) => !isBaked(e)));
  return { ...doc, scene: { ...doc.scene, poses } };
}

/** The frames a sequence solve works on, in `[from, to]`: those with drawn targets, with their inputs. */
export function sequenceInput(rig: PoseRig, doc: ProjectDocument, from: number, to: number): DocumentSequence {
  return documentSequence(doc, rig.view, from, to);
}

