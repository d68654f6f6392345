import { MAX_MOTION_FRAMES } from '../../document/sceneMotion.ts';
import { withSequencePoses } from '../../document/documentSequence.ts';
import type { ProjectDocument } from '../../document/schema.ts';
import type { Flip } from '../../skeleton/pose.ts';
import { segmentKey } from '../../skeleton/skeleton.ts';
import { findHolds } from '../../solve/holds.ts';
import { makeProblem, type FrameInput, type FrameSolution, type SolveProblem } from '../../solve/problem.ts';
import { toCameraSpace } from '../../camera/camera.ts';
import { drawnTooLong, flipsInPlane } from '../../solve/frameDiagnostics.ts';
import { drawnExtentsPx } from '../../sequence/drawnExtent.ts';
import { flipsToCheck } from '../../sequence/flipsToCheck.ts';
import { solveSequence, type LiftMode } from '../../sequence/solveSequence.ts';
import { isProjectJson, liftFromProject } from './liftFromProject.ts';
import { liftFromJson, type LiftInput } from './parseLift.ts';
import { parseJson, type ParseResult } from './parseJson.ts';
import { pose3dChunks } from './pose3dChunks.ts';

/** Options for {@link liftToPose3d}; every field is optional. */
export interface LiftOptions {
  /** Overrides the file's `options.mode`. */
  mode?: LiftMode;
  /** Called now and then while solving with the number of frames done. */
  onProgress?: (done: number, total: number) => void;
  /** `auto` only: the sequence refinement stage on or off (default: `auto`'s default). */
  refineSequence?: boolean;
  /** `auto` only: the drawing-scale stage on or off (default: `auto`'s default). */
  drawingScale?: boolean;
  /** See {@link LiftReadOptions}. */
  maxFrames?: number;
}

/** Options for {@link readLiftInput}. */
export interface LiftReadOptions {
  /**
   * Most frames accepted (of a project: drawings); default {@link MAX_MOTION_FRAMES}. Counted
   * before the rest of the input is checked, so a huge one is refused at once.
   */
  maxFrames?: number;
}

/** What {@link readLiftInput} read; a refusal for too many frames also gives their count, so the caller can say what limit would take them. */
export type LiftReadResult = ParseResult<LiftInput> | { ok: false; error: string; frameCount: number };

/**
 * A part of the skeleton that had no anchor in some frames (no lock, pin or unmoved point), so
 * the solver kept the depth of `joint` from the previous frame there.
 */
export interface DepthKeptNotice {
  joint: string;
  /** How many frames this happened in. */
  frames: number;
  /** Index of the first such frame. */
  firstFrame: number;
}

/**
 * A joint that came out behind a perspective camera, where nothing can be seen: `why` says what
 * put it there — its pin (`pinned`), its lock plane (`plane-locked`, a plane that does not reach
 * in front of the camera there) — or null for the solve's own doing.
 */
export interface BehindCameraNotice {
  joint: string;
  /** How many frames this happened in. */
  frames: number;
  /** Index of the first such frame. */
  firstFrame: number;
  why: 'pinned' | 'plane-locked' | null;
}

/** A limb drawn longer than it is throughout (`auto`): a proportion error, its drawing divided by `factor`. */
export interface LiftDrawnLong {
  /** Its key, `"a>b"`. */
  segment: string;
  factor: number;
}

/** An automatic toward/away choice worth a look (see {@link flipsToCheck}), by frame index and segment key (`"a>b"`). */
export interface LiftFlipToCheck {
  frame: number;
  segment: string;
  confidence: number;
  /** (1 − confidence) × the gap between its two sides, scene units. */
  risk: number;
  /**
   * For a held drawing (frames repeating it, see `findHolds`): the last frame of the hold, which
   * shares this choice. It is listed once, at the hold's first frame; a flip given to that frame
   * alone ends the hold there.
   */
  heldThrough?: number;
}

/** A solved lift, ready to write. */
export interface LiftOutput {
  /** The mode actually used. */
  mode: LiftMode;
  frameCount: number;
  /** One notice per joint whose depth was kept, in skeleton order. */
  depthKept: DepthKeptNotice[];
  /** The `flipbook3d.pose3d/1` text, in chunks; see {@link pose3dChunks}. */
  chunks: Iterable<string>;
  /** `auto`: the choices worth a look, frame by frame, riskiest first in each; empty in the other modes. */
  flipsToCheck: LiftFlipToCheck[];
  /** `auto`: the limbs drawn long throughout, in skeleton order; empty in the other modes. */
  drawnLong: LiftDrawnLong[];
  /**
   * The frames where the result cannot reach some limb's drawn end (`drawnTooLong` of the pose: a
   * limb drawn longer than it is, left at its full length): how many, and the first with its first
   * such limb and how many limbs in all. Null where every limb reaches.
   */
  outOfReach: { frames: number; firstFrame: number; segment: string; limbs: number } | null;
  /** The joints that came out behind a perspective camera, one notice per joint and reason, in skeleton order. */
  behindCamera: BehindCameraNotice[];
  /**
   * The input's explicit flips the result does not keep, in frame order: a pin, a lock or the
   * segment lengths put the limb on the other side (or the limb was not drawn in that frame).
   */
  unmetFlips: { frame: number; segment: string; asked: Flip }[];
  /**
   * The frames with a segment the solve could not keep at its length (contradictory pins, locks
   * or cycles; each frame's `strained` says which): how many, the first, and its first strained
   * segment with the length it ended at. Null where every length is kept.
   */
  strained: { frames: number; firstFrame: number; segment: string; length: number; rest: number } | null;
  /**
   * `refine` and `auto`: the frames held off their drawing by explicit flips, more than
   * {@link GIVE_WAY_SHARE} of the figure's drawn size off (RMS) with a limb the animator flipped
   * lying in the picture plane (where a solve holds a flip it would otherwise cross): how many,
   * and the worst with its residual, that size and the limbs in the plane. Null where there is none.
   */
  gaveWay: { frames: number; worstFrame: number; residualPx: number; sizePx: number; segments: string[] } | null;
  /**
   * For a project input: the project with each lifted drawing's pose written in (as the app's
   * Solve sequence writes it), ready to open or export; null for a lift file.
   */
  project: (() => ProjectDocument) | null;
}

/**
 * `flipbook3d lift` as one function: reads a `flipbook3d.lift/1` text — or a `.flipbook3d`
 * project, whose posed drawings are lifted at their rate and with its rigid groups (see
 * {@link liftFromProject}) — solves every frame and returns the `flipbook3d.pose3d/1` output as
 * lazy chunks plus what the solver has to say. Bad input comes back as `{ ok: false, error }`
 * naming the field (see {@link parseLift}).
 */
export function liftToPose3d(text: string, options: LiftOptions = {}): ParseResult<LiftOutput> {
  const input = readLiftInput(text, { maxFrames: options.maxFrames });
  return input.ok ? { ok: true, value: solveLift(input.value, options) } : { ok: false, error: input.error };
}

/**
 * The first half of {@link liftToPose3d}: a lift file or a project read, not yet solved, so a
 * caller can check what it asks for first. An input of more than `maxFrames` frames is refused
 * (`frames: 1200 frames, more than the limit of 1000`, with `frameCount`) before the rest is read.
 */
export function readLiftInput(text: string, options: LiftReadOptions = {}): LiftReadResult {
  const json = parseJson(text);
  if (!json.ok) return json;
  const project = isProjectJson(json.value);
  const maxFrames = options.maxFrames ?? MAX_MOTION_FRAMES;
  const listed = typeof json.value === 'object' && json.value !== null ? (json.value as { frames?: unknown }).frames : undefined;
  if (Array.isArray(listed) && listed.length > maxFrames) {
    return { ok: false, error: `frames: ${listed.length} ${project ? 'drawings' : 'frames'}, more than the limit of ${maxFrames}`, frameCount: listed.length };
  }
  return project ? liftFromProject(json.value) : liftFromJson(json.value);
}

/** The second half of {@link liftToPose3d}: solves what {@link readLiftInput} read. */
export function solveLift(input: LiftInput, options: LiftOptions = {}): LiftOutput {
  const { skeleton, camera, frames, fps, rigidGroups, project } = input;
  const mode = options.mode ?? input.mode;
  const problem = makeProblem(skeleton, camera);
  const { frames: solutions, diagnostics, proportionErrors } = solveSequence(problem, frames, {
    mode,
    onProgress: options.onProgress,
    refineSequence: options.refineSequence,
    drawingScale: options.drawingScale,
    fps,
    rigidGroups,
  });

  const kept = new Map<number, DepthKeptNotice>();
  solutions.forEach((s, i) => {
    for (const j of s.depthKeptAt) {
      const notice = kept.get(j);
      if (notice) notice.frames++;
      else kept.set(j, { joint: skeleton.joints[j].name, frames: 1, firstFrame: i });
    }
  });
  const depthKept = [...kept.entries()].sort((a, b) => a[0] - b[0]).map(([, n]) => n);
  // A hold's choices are its first frame's: listed once (a 30-frame hold listed each 30 times).
  const { keys } = findHolds(frames);
  const checks = diagnostics
    ? flipsToCheck(skeleton, keys.map((t) => diagnostics[t])).flatMap((c, k) => {
        const frame = keys[k];
        const last = (keys[k + 1] ?? frames.length) - 1;
        return c.map((f) => ({ frame, segment: segmentKey(skeleton, f.segment), confidence: f.confidence, risk: f.risk, ...(last > frame ? { heldThrough: last } : {}) }));
      })
    : [];
  const withPoses = project && (() => withSequencePoses(project.doc, project.view, project.indices, solutions.map((s) => s.pose.positions)));
  const unmetFlips = frames.flatMap((f, t) => (f.flips ?? []).flatMap((asked, s) => (asked && solutions[t].pose.flips[s] !== asked ? [{ frame: t, segment: segmentKey(skeleton, s), asked }] : [])));
  const drawnLong = [...proportionErrors].sort((a, b) => a.segment - b.segment).map((e) => ({ segment: segmentKey(skeleton, e.segment), factor: e.factor }));
  const strainedFrames = solutions.flatMap((f, t) => (f.strained.length ? [t] : []));
  const first = strainedFrames.length ? solutions[strainedFrames[0]].strained[0] : null;
  const strained = first && { frames: strainedFrames.length, firstFrame: strainedFrames[0], segment: segmentKey(skeleton, first.segment), length: first.length, rest: skeleton.segments[first.segment].length };
  const gaveWay = mode === 'greedy' ? null : drawingGaveWay(problem, frames, solutions);
  return { mode, frameCount: frames.length, depthKept, chunks: pose3dChunks(skeleton, solutions), flipsToCheck: checks, unmetFlips, strained, gaveWay, drawnLong, outOfReach: outOfReach(problem, frames, solutions), behindCamera: behindCamera(problem, frames, solutions), project: withPoses ?? null };
}

/**
 * {@link LiftOutput.outOfReach}: read off the result, so that a limb drawn too long in one frame
 * is said (after a proportion error shortened a limb throughout, what still does not reach).
 */
function outOfReach(problem: SolveProblem, frames: FrameInput[], solutions: FrameSolution[]): LiftOutput['outOfReach'] {
  const perFrame = solutions.map((s, t) => drawnTooLong(problem, s.pose.positions, frames[t].targets));
  const first = perFrame.findIndex((limbs) => limbs.length);
  if (first < 0) return null;
  return { frames: perFrame.filter((limbs) => limbs.length).length, firstFrame: first, segment: segmentKey(problem.skeleton, perFrame[first][0]), limbs: new Set(perFrame.flat()).size };
}

/**
 * RMS residual, as a share of the figure's drawn size (its largest part's, {@link drawnExtentsPx}),
 * above which a frame whose explicit flips lie in the picture plane is said to give way to them.
 * Chosen from QA16's 96 files with explicit flips, pins and locks, in refine and auto: no frame
 * with a flipped limb in the plane came out between 0.7% and 1.8% off. Below, the flips cost the
 * drawing little (2 px of noise on its 550 px figure alone is 0.2-0.5%); above, pins, locks or a
 * cycle left them no room (up to 6.7%; 29% before flips no pose meets were dropped).
 */
export const GIVE_WAY_SHARE = 0.01;

/**
 * The frames the drawing gave way in to explicit flips held in the picture plane (see
 * `LiftOutput.gaveWay`). Read off the result, not the solve: a limb the animator flipped lying in
 * the plane to rounding is where refine holds one it would take across. Not greedy, which holds
 * none (it places a limb drawn too long in the plane, whatever its flip).
 */
function drawingGaveWay(problem: SolveProblem, frames: FrameInput[], solutions: FrameSolution[]): LiftOutput['gaveWay'] {
  const off = solutions.flatMap((s, t) => {
    // Most frames have no explicit flip: their drawn size is not needed.
    const held = flipsInPlane(problem, frames[t], s.pose.positions);
    if (!held.length) return [];
    const size = Math.max(0, ...drawnExtentsPx(problem, frames[t].targets));
    return s.residualPx > GIVE_WAY_SHARE * size ? [{ t, share: s.residualPx / size, residualPx: s.residualPx, sizePx: size, held }] : [];
  });
  if (!off.length) return null;
  const worst = off.reduce((a, b) => (b.share > a.share ? b : a));
  return { frames: off.length, worstFrame: worst.t, residualPx: worst.residualPx, sizePx: worst.sizePx, segments: worst.held.map((k) => segmentKey(problem.skeleton, k)) };
}

/**
 * The joints behind a perspective camera (camera-space depth ≤ 0) in some frame, one notice each,
 * with why: a pin there or a lock plane the solve had to keep them on. A pin or lock behind the
 * camera is the animator's, and the solve keeps it, every frame then the image's diagonal off,
 * exit 0 and not a word.
 */
function behindCamera(problem: SolveProblem, frames: FrameInput[], solutions: FrameSolution[]): BehindCameraNotice[] {
  if (problem.camera.camera.projection !== 'perspective') return [];
  const { joints } = problem.skeleton;
  // By joint and reason: a joint pinned behind in one frame and carried there in the next has a notice of each.
  const found = new Map<string, { j: number; notice: BehindCameraNotice }>();
  solutions.forEach((s, t) => {
    s.pose.positions.forEach((p, j) => {
      if (toCameraSpace(problem.camera, p)[2] > 0) return;
      const why = frames[t].pins?.[j] ? 'pinned' : joints[j].lock ? 'plane-locked' : null;
      const key = `${j} ${why}`;
      const known = found.get(key);
      if (known) known.notice.frames++;
      else found.set(key, { j, notice: { joint: joints[j].name, frames: 1, firstFrame: t, why } });
    });
  });
  return [...found.values()].sort((a, b) => a.j - b.j).map((n) => n.notice);
}
