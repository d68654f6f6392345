import {
  distance,
  documentSkeleton,
  lengthFloor,
  plural,
  projectPoint,
  residualPx,
  strainedSegments,
  drawnTooLong,
  withSequencePoses,
  type PixelPoint,
  type ProjectDocument,
  type SegmentId,
  type StrainedSegment,
  type WorldPoint,
} from '@flipbook3d/core';
import type { BuildWorkspace } from '../viewport/BuildWorkspace.ts';
import type { DocumentStore } from '../state/DocumentStore.ts';
import type { Session } from '../state/Session.ts';
import type { Command } from '../ui/commands.ts';
import { h } from '../ui/dom.ts';
import type { SheetView } from '../view/SheetView.ts';
import { bandsBounds, drawBands } from './drawBands.ts';
import { flipColour, foreshortening } from './flipColour.ts';
import { KeyTrack } from './KeyTrack.ts';
import { LimbTrack } from './LimbTrack.ts';
import { PosePanel, segmentName } from './PosePanel.ts';
import { FIGURE_REACH_PX, PoseFigure, type SegmentLook } from './PoseFigure.ts';
import {
  bakeInbetweens,
  childEnd,
  dragSolve,
  flipOverFrames,
  flipSolve,
  flipsOf,
  framePose,
  keyFrames,
  motionAt,
  moveKey,
  pinSolve,
  poseKeys,
  poseRig,
  sequenceInput,
  setEase,
  setPose,
  toEntry,
  toggleKey,
  type FramePose,
  type PoseRig,
  type PoseSolve,
} from './posing.ts';
import { changesSince, reuseOf, sameDrawing, type SequenceInputs, type SolvedSequence } from './solvedSequence.ts';
import { SolveRunner } from './solveRunner.ts';
import type { FrameNotes, SolveRequest } from './solveWorker.ts';
import './pose.css';

/** Room (CSS pixels) the overlay canvas keeps beyond the bands when it is reallocated, so small moves do not reallocate it. */
const CANVAS_SLACK = 64;

/** How near (CSS pixels) the pointer must come to a node to grab it, and to a band to select it. */
const NODE_PX = 11;
const BAND_PX = 6;
/** A press this near a node (CSS pixels) grabs it even on a band's middle (see `pickAt`). */
const NODE_CORE_PX = 4;

/** Per-user posing state (never saved in the project). */
export interface PoseState {
  enabled: boolean;
  /** Selected joint or segment (by index). */
  point: number | null;
  segment: number | null;
  /** Ghosts of the neighbouring frames' poses in the 3D views. */
  ghosts: boolean;
}

/** What is on screen for the current frame: the pose and its diagnostics. */
export interface PoseDisplay {
  frame: number;
  pose: FramePose;
  residualPx: number;
  strained: StrainedSegment[];
  /** Segments that stopped short of the cursor in the drag now under way. */
  tooLong: number[];
}

interface Drag {
  pointerId: number;
  /** Made with a finger. */
  touch: boolean;
  frame: number;
  joint: number;
  base: FramePose;
  cursor: PixelPoint;
  result: PoseSolve | null;
}

/**
 * One drag move as the benchmark sees it: page times (`performance.now()`, ms) of the pointer
 * event (its `timeStamp`), its handler starting, its solve done, the pose drawn (the end of the
 * frame callback that draws the overlay, queued after the 3D views' own) and that frame committed
 * (NaN until then): a message posted from the callback is handled after the browser's rendering
 * update — style, layout, paint, and the hand-off to the compositor.
 */
export interface MoveTiming {
  event: number;
  handler: number;
  solved: number;
  drawn: number;
  committed: number;
}

/** What a flip without a selected limb says. */
const SELECT_A_LIMB = 'Select a limb to flip: click its band, or a node below it.';

/**
 * Pose mode: the skeleton's projection over the current drawing as rubber bands with grabbable
 * nodes, coloured by toward/away; dragging a node re-poses the 3D skeleton on every pointer move
 * (the thesis' conversion, then the global refine); flips, pins, keys, eases, inbetweens and the
 * sequence solve; the posed figure (and ghosts of its neighbours) in every 3D viewport. Every
 * change to the project is one undo step through the store; a drag previews outside the store so
 * nothing but the pose redraws while it lasts.
 */
export class PoseWorkspace {
  state: PoseState = { enabled: false, point: null, segment: null, ghosts: true };
  /** Undo labels of the steps sequence solves applied, so undoing one retires its message. */
  private solveLabels = new Set<string>();
  readonly canvas: HTMLCanvasElement;
  readonly panel: HTMLElement;
  private ui: PosePanel;
  readonly keys: KeyTrack;
  readonly limbs = new LimbTrack();
  readonly commands: Command[];
  readonly figure: PoseFigure;
  private drag: Drag | null = null;
  private solver = new SolveRunner();
  private solved: SolvedSequence | null = null;
  /**
   * The sequence solves' notes by frame id, each with the pose the solve wrote there and the
   * skeleton it ran on: they describe that pose only, so they show while both are what the project
   * has (not after an undo of the solve, a drag, a flip or a skeleton edit; see {@link notes}).
   */
  private noted = new Map<string, { entry: unknown; skeleton: unknown; notes: FrameNotes }>();
  private notesShown: { doc: ProjectDocument | null; notes: ReadonlyMap<string, FrameNotes> } = { doc: null, notes: new Map() };
  private raf = 0;
  private spaceHeld = false;
  private pendingEvent: Pick<MoveTiming, 'event' | 'handler' | 'solved'> | null = null;
  private committed = new MessageChannel();
  /** Drawn moves whose commit message is on its way, oldest first (messages arrive in order). */
  private uncommitted: MoveTiming[] = [];
  private keysCache: { doc: ProjectDocument | null; keys: ReturnType<typeof poseKeys> } = { doc: null, keys: [] };
  /** The ghosts' poses by frame for one document: a drag moves only the current frame's pose, so its moves reuse them. */
  private ghostCache: { doc: ProjectDocument | null; poses: Map<number, WorldPoint[]> } = { doc: null, poses: new Map() };
  private sceneWas: boolean | null = null;
  /** The light table's size in CSS pixels, as of its last resize. */
  private sheetSize = { width: 0, height: 0 };
  /** Where the overlay canvas's top-left corner is on the light table (CSS pixels). */
  private canvasAt: [number, number] = [0, 0];
  /** Playback's screen time (fractional) while playing, else null: the 3D figure shows the motion at it. */
  private playTime: number | null = null;
  /** Every drag move drawn (moves coalesced into one frame count once, as the last of them), for the benchmark; it may empty it. */
  readonly moveTimes: MoveTiming[] = [];
  /** Called when a drag move's frame has been committed (the benchmark's closed loop waits for it). */
  onMoveCommitted: ((timing: MoveTiming) => void) | null = null;
  /** Completed sequence solves, for tests. */
  solves = 0;
  /** Message of the last sequence solve. */
  lastSolve = '';

  constructor(
    private store: DocumentStore,
    private session: Session,
    private sheet: SheetView,
    private build: BuildWorkspace,
    private notify: (message: string) => void,
  ) {
    this.canvas = h('canvas', { class: 'pose-overlay', hidden: true });
    sheet.element.append(this.canvas);
    this.figure = new PoseFigure(build.content.armature, [0xe0483e, 0x2e86de]);
    build.content.fitters.push((camera, heightPx) => this.figure.fitToCamera(camera, heightPx));
    build.content.moving = { points: () => this.figure.points(), reachPx: FIGURE_REACH_PX };
    this.keys = new KeyTrack(store, session, (from, to) => this.retimeKey(from, to));
    this.ui = new PosePanel({
      toggleMode: () => this.setEnabled(!this.state.enabled),
      flip: () => this.flipSelected(),
      flipOverFrames: (from, to) => this.flipSelectedOverFrames(from - 1, to - 1),
      pin: () => this.pinSelected(),
      toggleKey: () => this.toggleKey(),
      clear: () => this.clearPose(),
      makeInbetweens: () => this.makeInbetweens(),
      setGhosts: (on) => this.setGhosts(on),
      solve: (from, to) => void this.solveSequence(from - 1, to - 1),
      cancelSolve: () => this.cancelSolve(),
      selectLimb: (segment) => {
        this.select(null, segment);
        this.refresh();
      },
      setEase: (patch, coalesce) => {
        const i = this.session.state.frame;
        this.store.apply(patch.hold === undefined ? (patch.easeIn === undefined ? 'Slow out' : 'Slow in') : 'Hold key', (d) => setEase(d, i, patch), coalesce);
      },
    });
    this.panel = this.ui.element;
    this.commands = this.buildCommands();
    new ResizeObserver(() => this.resize()).observe(sheet.element);
    store.subscribe((change) => {
      if (change.cause === 'replace') this.select(null, null);
      // Its "Solved n frames, k flips to check" would stay over poses it no longer made.
      if ((change.cause === 'undo' || change.cause === 'redo') && this.solveLabels.has(change.label)) {
        this.ui.showProgress('done', `${change.cause === 'undo' ? 'Undid' : 'Redid'} “${change.label}”.`);
      }
      // A project without a skeleton (a new one, or a template undone) has nothing to pose, and
      // pose mode would keep the pen from drawing.
      if (this.state.enabled && !this.rig) this.setEnabled(false);
      this.refresh();
    });
    session.subscribe((_, changed) => {
      if (changed.has('frame')) this.select(this.state.point, this.state.segment);
      if (changed.has('frame') || changed.has('view')) this.refresh();
    });
    build.skel.subscribe((state, changed) => {
      if (!changed.has('mode')) return;
      // Editing the skeleton as built (draw, move, delete, grid) leaves posing: the views show it as built.
      if (state.mode !== 'view') this.setEnabled(false);
      this.refresh();
    });
    this.bindPointer();
    this.committed.port1.onmessage = () => {
      const timing = this.uncommitted.shift()!;
      timing.committed = performance.now();
      this.onMoveCommitted?.(timing);
    };
    window.addEventListener('keydown', (e) => e.code === 'Space' && (this.spaceHeld = true));
    window.addEventListener('keyup', (e) => e.code === 'Space' && (this.spaceHeld = false));
    window.addEventListener('blur', () => (this.spaceHeld = false));
    this.refresh();
  }

  private get rig(): PoseRig | null {
    return poseRig(this.store.document);
  }

  /** Turns pose mode on or off. On: the 3D views orbit instead of editing the skeleton, and one 3D view is shown. */
  setEnabled(enabled: boolean): void {
    if (enabled === this.state.enabled) return;
    if (enabled && !this.rig) {
      this.notify('Build a skeleton first: load a template in the Skeleton panel, or draw one in a 3D view (3, then S).');
      return;
    }
    this.state = { ...this.state, enabled };
    this.sheet.fingersPan = enabled;
    if (enabled) {
      this.build.skel.set({ mode: 'view', ...(this.build.skel.state.layout === 'sheet' ? { layout: 'sheet+3d' as const } : {}) });
      // The backdrop's as-built skeleton would sit under the posed one: hide the 3D scene while posing.
      this.sceneWas = this.session.state.showScene;
      this.session.set({ showScene: false });
    } else {
      this.cancelDrag();
      if (this.sceneWas !== null) this.session.set({ showScene: this.sceneWas });
      this.sceneWas = null;
    }
    this.refresh();
  }

  /**
   * The thesis' Extended Figure 1, how the demo opens: the drawings with the posed skeleton's
   * projection over them (the 3D figure from the drawing angle) beside the same motion from the front.
   */
  showFigureOne(): void {
    this.setEnabled(true);
    if (!this.state.enabled) return;
    this.build.skel.set({ layout: 'sheet+3d' });
    const front = this.build.viewports[0];
    front.setKind('front');
    const rig = this.rig!;
    const doc = this.store.document;
    front.frame(doc.frames.flatMap((_, i) => framePose(rig, doc, i).positions));
  }

  private select(point: number | null, segment: number | null): void {
    const rig = this.rig;
    const n = rig?.view.pointIds.length ?? 0;
    const m = rig?.view.segmentIds.length ?? 0;
    this.state = { ...this.state, point: point !== null && point < n ? point : null, segment: segment !== null && segment < m ? segment : null };
  }

  /** The pose on screen for the current frame (the drag's while one is under way), or null without a skeleton. */
  display(): PoseDisplay | null {
    const rig = this.rig;
    if (!rig) return null;
    const doc = this.store.document;
    const frame = Math.min(this.session.state.frame, doc.frames.length - 1);
    const d = this.drag;
    if (d && d.frame === frame && d.result) {
      const s = d.result.solution;
      const pose: FramePose = { ...d.base, positions: s.pose.positions, flips: s.pose.flips, targets: d.result.targets.map((t, j) => (j === d.joint ? d.cursor : t)) };
      return { frame, pose, residualPx: s.residualPx, strained: s.strained, tooLong: d.result.placedBy.flatMap((k, i) => (k === 'too-long' ? [i] : [])) };
    }
    const pose = framePose(rig, doc, frame, this.keysOf(rig, doc));
    const drawn = pose.entry ? pose.targets : pose.targets.map(() => undefined);
    return {
      frame,
      pose,
      residualPx: residualPx(rig.problem.camera, pose.positions, drawn),
      strained: strainedSegments(rig.view.skeleton, pose.positions, lengthFloor(rig.problem)),
      // Said of the stored pose too: after the drag only its residual was left, with no reason.
      tooLong: pose.entry ? drawnTooLong(rig.problem, pose.positions, drawn) : [],
    };
  }

  private keysOf(rig: PoseRig, doc: ProjectDocument) {
    if (this.keysCache.doc !== doc) this.keysCache = { doc, keys: poseKeys(rig, doc) };
    return this.keysCache.keys;
  }

  // ---- pointer ------------------------------------------------------------

  private bindPointer(): void {
    const el = this.sheet.element;
    el.addEventListener('pointerdown', (e) => this.down(e), { capture: true });
    el.addEventListener('pointermove', (e) => this.move(e), { capture: true });
    el.addEventListener('pointerup', (e) => this.up(e, false), { capture: true });
    el.addEventListener('pointercancel', (e) => this.up(e, true), { capture: true });
  }

  private screenOf(p: WorldPoint | PixelPoint | undefined, rig: PoseRig): PixelPoint | null {
    if (!p) return null;
    const px = p.length === 3 ? projectPoint(rig.problem.camera, p as WorldPoint) : (p as PixelPoint);
    if (!px) return null;
    const { zoom, panX, panY } = this.session.state.view;
    return [px[0] * zoom + panX, px[1] * zoom + panY];
  }

  /** The node nearest (x, y) (element CSS pixels) within grabbing range, or null. */
  nodeAt(x: number, y: number): number | null {
    const rig = this.rig;
    const shown = this.display();
    if (!rig || !shown) return null;
    let best: number | null = null;
    let bestD = NODE_PX;
    shown.pose.positions.forEach((p, j) => {
      const s = this.screenOf(p, rig);
      const d = s ? Math.hypot(s[0] - x, s[1] - y) : Infinity;
      if (d <= bestD) (best = j), (bestD = d);
    });
    return best;
  }

  /** Drops a node drag under way, as if it never happened; whether there was one. */
  abandonDrag(): boolean {
    if (!this.drag) return false;
    this.cancelDrag();
    this.refresh();
    return true;
  }

  /** The band nearest (x, y) within selecting range, and where along it (0 at its first end, 1 at its second), or null. */
  private bandAt(x: number, y: number): { segment: number; along: number } | null {
    const rig = this.rig;
    const shown = this.display();
    if (!rig || !shown) return null;
    let best: { segment: number; along: number } | null = null;
    let bestD = BAND_PX;
    rig.view.skeleton.segments.forEach((seg, i) => {
      const a = this.screenOf(shown.pose.positions[seg.a], rig);
      const b = this.screenOf(shown.pose.positions[seg.b], rig);
      if (!a || !b) return;
      const dx = b[0] - a[0];
      const dy = b[1] - a[1];
      const l2 = dx * dx + dy * dy || 1;
      const t = Math.max(0, Math.min(1, ((x - a[0]) * dx + (y - a[1]) * dy) / l2));
      const d = Math.hypot(x - a[0] - t * dx, y - a[1] - t * dy);
      if (d <= bestD) (best = { segment: i, along: t }), (bestD = d);
    });
    return best;
  }

  /**
   * What a press at (x, y) takes: the node within grabbing range, unless the press is on the
   * middle half of a band and not right on the node — a band shorter than two grabbing ranges on
   * screen is otherwise all node, and half a new biped's bands at the default zoom picked a joint
   * (R then flipped another limb). Shrinking the nodes' range instead made them hard to grab
   * (1.6 px at a new biped's ankles).
   */
  private pickAt(x: number, y: number): { joint: number | null; segment: number | null } {
    const joint = this.nodeAt(x, y);
    const band = this.bandAt(x, y);
    if (joint === null) return { joint, segment: band?.segment ?? null };
    const rig = this.rig!;
    const at = this.screenOf(this.display()!.pose.positions[joint], rig)!;
    const onMiddle = band && band.along > 0.25 && band.along < 0.75 && Math.hypot(at[0] - x, at[1] - y) > NODE_CORE_PX;
    return onMiddle ? { joint: null, segment: band.segment } : { joint, segment: null };
  }

  private local(e: PointerEvent): [number, number] {
    const r = this.sheet.element.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  private down(e: PointerEvent): void {
    if (!this.state.enabled) return;
    if (this.drag) {
      // A second finger during a finger's drag means a gesture, not a pose: the drag is dropped.
      if (e.pointerType === 'touch' && this.drag.touch) {
        e.stopPropagation();
        this.cancelDrag();
        this.refresh();
      }
      return;
    }
    // Panning (Space, middle button), the other buttons and the pen's eraser go on to the light table.
    if (e.button !== 0 || this.spaceHeld || (e.buttons & 32) !== 0) return;
    const [x, y] = this.local(e);
    const { joint, segment } = this.pickAt(x, y);
    // One finger on a node poses it; elsewhere, or once a pen is in use (fingers then only
    // navigate), a finger goes on to the light table, which pans with it in pose mode.
    if (e.pointerType === 'touch' && (joint === null || this.sheet.penSeen)) return;
    e.stopPropagation();
    e.preventDefault();
    const shown = this.display();
    if (joint === null || !shown) {
      this.select(null, segment);
      this.refresh();
      return;
    }
    this.select(joint, null);
    if (shown.pose.pins[joint]) {
      this.refresh();
      this.notify('That joint is pinned in 3D for this frame: press I to unpin it, then drag it.');
      return;
    }
    (e.target as Element).setPointerCapture?.(e.pointerId);
    this.onDragStart?.();
    this.build.setInteracting(true);
    this.drag = { pointerId: e.pointerId, touch: e.pointerType === 'touch', frame: shown.frame, joint, base: shown.pose, cursor: this.sheet.toSheet(e.clientX, e.clientY), result: null };
    this.refresh();
  }

  /**
   * Playback's continuous screen time, or null when it stops: while playing, the 3D figure shows
   * the inbetween at that time (moving on between screen frames); the overlay keeps the drawing's pose.
   */
  setPlaybackTime(time: number | null): void {
    this.playTime = time;
    this.sync3d();
  }

  /** The skeleton's pose at screen time `time` (fractional) as playback shows it, or null without a skeleton. */
  motionAt(time: number): WorldPoint[] | null {
    const rig = this.rig;
    return rig && motionAt(rig, this.store.document, time, this.keysOf(rig, this.store.document));
  }

  /** Called when a drag starts (the app stops playback). */
  onDragStart: (() => void) | null = null;

  private move(e: PointerEvent): void {
    const d = this.drag;
    if (!d || e.pointerId !== d.pointerId) return;
    e.stopPropagation();
    const rig = this.rig;
    if (!rig) return;
    const t0 = performance.now();
    d.cursor = this.sheet.toSheet(e.clientX, e.clientY);
    d.result = dragSolve(rig, d.base, d.joint, d.cursor);
    this.pendingEvent = { event: e.timeStamp, handler: t0, solved: performance.now() };
    this.refresh();
  }

  private up(e: PointerEvent, cancelled: boolean): void {
    const d = this.drag;
    if (!d || e.pointerId !== d.pointerId) return;
    e.stopPropagation();
    this.cancelDrag();
    const rig = this.rig;
    if (cancelled || !d.result || !rig) return this.refresh();
    const r = d.result;
    const name = rig.view.skeleton.joints[d.joint].name;
    this.store.apply(`Pose ${name}`, (doc) => setPose(doc, d.frame, toEntry(rig, { ...r, positions: r.solution.pose.positions }, d.base.entry && { ...d.base.entry, key: true })));
  }

  private cancelDrag(): void {
    this.drag = null;
    this.build.setInteracting(false);
  }

  // ---- commands -------------------------------------------------------------

  /** Applies a re-solve of the current frame as one undo step. */
  private resolve(label: string, fn: (rig: PoseRig, base: FramePose) => PoseSolve | null): void {
    const rig = this.rig;
    const shown = this.display();
    if (!rig || !shown || this.drag) return;
    const r = fn(rig, shown.pose);
    if (!r) return;
    this.store.apply(label, (doc) => setPose(doc, shown.frame, toEntry(rig, { ...r, positions: r.solution.pose.positions }, shown.pose.entry)));
  }

  /** The selected limb (the selected segment, or the one the selected joint hangs from), or -1. */
  private selectedLimb(rig: PoseRig): SegmentId | -1 {
    return this.state.segment ?? (this.state.point !== null ? rig.tree.parentSegment[this.state.point] : -1);
  }

  /** Flips the selected limb; after a sequence solve, carries the flip through (see {@link carryConstraints}). */
  flipSelected(): void {
    const rig = this.rig;
    if (!rig) return;
    const s = this.selectedLimb(rig);
    if (s < 0) return this.notify(SELECT_A_LIMB);
    const before = this.store.document;
    let still = false;
    this.resolve(`Flip ${segmentName(rig, s)}`, (r, base) => {
      const out = flipSolve(r, base, s);
      const end = childEnd(r, s);
      still = distance(out.solution.pose.positions[end], base.positions[end]) < 1e-4 * r.view.skeleton.segments[s].length;
      return out;
    });
    if (still) this.notify('That limb lies in the picture plane here: toward and away put it in the same place.');
    else this.carryFrom(before, `flip of ${segmentName(rig, s)}`);
  }

  /**
   * After a flip or pin made on the project `before` as the last sequence solve left it: carries
   * it through that solve's range ({@link carryConstraints}), the message saying `what` was.
   */
  private carryFrom(before: ProjectDocument, what: string): boolean {
    const last = this.solved;
    return last?.applied === before && this.carryConstraints(`Carried the ${what} through frames ${last.from + 1}–${last.to + 1}. `, `Carry the ${what}`);
  }

  /**
   * Solves the last sequence solve's range again if, since it, only flips (R, Shift+R) or pins (I)
   * in it changed, so they carry through the frames around: reusing it where only flips changed,
   * so only those limbs and what hangs off them are solved again. `lead` starts the message.
   * Returns whether it did.
   */
  private carryConstraints(lead: string, label: string): boolean {
    const last = this.solved;
    const rig = this.rig;
    if (!last || !rig || this.solver.running) return false;
    const doc = this.store.document;
    const { indices, frames } = sequenceInput(rig, doc, last.from, last.to);
    const changed = changesSince(last, doc, indices, frames);
    if (!changed || (!changed.segments.length && !changed.pins)) return false;
    void this.solveSequence(last.from, last.to, lead, label);
    return true;
  }

  /**
   * Flips the selected limb in every posed drawing of frames `from`..`to` (0-based, inclusive),
   * each to its other side there, as one undo step: a stretch the sequence solve put on the wrong
   * side, fixed at once (see {@link flipOverFrames}).
   */
  flipSelectedOverFrames(from: number, to: number): void {
    const rig = this.rig;
    if (!rig || this.drag) return;
    const s = this.selectedLimb(rig);
    if (s < 0) return this.notify(SELECT_A_LIMB);
    const before = this.store.document;
    let flipped: number[] = [];
    this.store.apply(`Flip ${segmentName(rig, s)} over frames ${from + 1}–${to + 1}`, (doc) => {
      const r = flipOverFrames(rig, doc, s, from, to);
      flipped = r.frames;
      return r.doc;
    });
    if (flipped.length && this.carryFrom(before, `flip of ${segmentName(rig, s)}`)) return;
    this.notify(
      flipped.length
        ? `Flipped ${segmentName(rig, s)} in ${plural(flipped.length, 'posed frame')} (${from + 1}–${to + 1}). ` +
            (this.solver.running ? 'It carries through the frames around them when the running solve ends.' : 'Solve the sequence to carry it through the frames around them.')
        : `No posed drawings in frames ${from + 1}–${to + 1}: pose them first.`,
    );
  }

  /** Pins (or unpins) the selected joint in 3D for this frame; after a sequence solve, solves it again with the pin. */
  pinSelected(): void {
    const j = this.state.point;
    const rig = this.rig;
    if (!rig) return;
    if (j === null) return this.notify('Select a joint to pin: click its node.');
    const pinned = !!this.display()?.pose.pins[j];
    const before = this.store.document;
    const name = rig.view.skeleton.joints[j].name;
    this.resolve(`${pinned ? 'Unpin' : 'Pin'} ${name}`, (r, base) => pinSolve(r, base, j));
    this.carryFrom(before, `${pinned ? 'unpinning' : 'pin'} of ${name}`);
  }

  /** Makes the current frame a key, or not. */
  toggleKey(): void {
    const rig = this.rig;
    if (!rig) return;
    const i = this.session.state.frame;
    this.store.apply('Toggle key', (doc) => toggleKey(rig, doc, i));
  }

  /** Removes the current frame's stored pose (it goes back to the inbetween). */
  clearPose(): void {
    const i = this.session.state.frame;
    this.store.apply('Clear pose', (doc) => setPose(doc, i, null));
  }

  /** Stores the inbetweens of every frame between the keys. */
  makeInbetweens(): void {
    const rig = this.rig;
    if (!rig) return;
    const before = this.store.document;
    this.store.apply('Make inbetweens', (doc) => bakeInbetweens(rig, doc));
    if (this.store.document !== before) return;
    this.notify(keyFrames(before).length < 2 ? 'Make at least two keys first (K on a posed frame).' : 'Every frame between the keys has a pose of its own: no inbetween to write.');
  }

  private retimeKey(from: number, to: number): void {
    const rig = this.rig;
    if (!rig) return;
    let refused: string | null = null;
    this.store.apply('Retime key', (doc) => {
      const r = moveKey(rig, doc, from, to);
      if (typeof r === 'string') {
        refused = r;
        return doc;
      }
      return r;
    });
    if (refused) this.notify(refused);
    else this.session.set({ frame: to });
  }

  /**
   * Runs the sequence solve over frames `from`..`to` (0-based, inclusive) in a worker: automatic
   * flips and stabilising over the whole range, the animator's own flips and pins kept fixed.
   * Resolves when it has been applied (one undo step), refused or cancelled. Where only flips
   * changed since the last solve of the same drawings, it reuses that one (see {@link reuseOf}).
   * `lead` starts the message it ends with; `label` names its undo step (a carried flip's says so).
   */
  async solveSequence(from = 0, to = this.store.document.frames.length - 1, lead = '', label = 'Solve sequence'): Promise<string> {
    const rig = this.rig;
    if (!rig) return 'No skeleton to solve.';
    if (this.solver.running) return 'A sequence solve is already running.';
    const doc = this.store.document;
    const { indices, frames, fps } = sequenceInput(rig, doc, from, to);
    if (indices.length < 1) {
      const m = 'Pose at least one drawing in the range first: drag the nodes onto it.';
      this.notify(m);
      return m;
    }
    const inputs: SequenceInputs = { from, to, frameIds: indices.map((i) => doc.frames[i].id), frames, skeleton: doc.scene.skeleton, camera: doc.scene.camera };
    const running = `Solving ${indices.length} frames…`;
    this.ui.showProgress('running', running, null);
    const view = documentSkeleton(doc.scene.skeleton);
    const reuse = this.solved ? reuseOf(this.solved, changesSince(this.solved, doc, indices, frames)) : null;
    const request: SolveRequest = { skeleton: view.skeleton, camera: doc.scene.camera, frames, fps, rigidGroups: view.rigidGroups, reuse };
    const reply = await this.solver.run(request, (fraction) => this.ui.showProgress('running', running, fraction));
    const finish = (message: string, state: 'done' | 'failed') => {
      this.lastSolve = message;
      this.ui.showProgress(state, message);
      this.solves++;
      return message;
    };
    if (!reply.ok) return finish(reply.message, 'failed');
    const now = this.store.document;
    if (now.scene.skeleton !== inputs.skeleton || now.scene.camera !== inputs.camera) return finish('The skeleton or camera changed while solving; solve again.', 'failed');
    // A drawing redrawn (a drag) or taken back (an undo) while the solve ran keeps its pose: the
    // solve's is for the drawing as it was. One whose flips or pins changed takes it, and the
    // carry below solves again with them.
    const current = sequenceInput(rig, now, inputs.from, inputs.to);
    const drawnNow = new Map(current.indices.map((i, k) => [now.frames[i].id, current.frames[k]]));
    const keep = inputs.frameIds.flatMap((id, k) => {
      const frame = drawnNow.get(id);
      return frame && sameDrawing(frame, inputs.frames[k]) ? [k] : [];
    });
    const at = new Map(now.frames.map((f, i) => [f.id, i]));
    const { result } = reply;
    const next = withSequencePoses(now, rig.view, keep.map((k) => at.get(inputs.frameIds[k])!), keep.map((k) => result.frames[k].pose.positions));
    // The notes first: applying the poses redraws the panel and the limb track, which read them.
    for (const k of keep) this.noted.set(inputs.frameIds[k], { entry: next.scene.poses[inputs.frameIds[k]], skeleton: next.scene.skeleton, notes: reply.notes[k] });
    this.solveLabels.add(label);
    this.store.apply(label, () => next);
    // A later flip re-solves from this only if it is what every drawing it solved now shows.
    this.solved = keep.length === inputs.frameIds.length ? { ...inputs, result, applied: this.store.document } : null;
    const redrawn = inputs.frameIds.length - keep.length;
    // What the kept drawings show: a redrawn one's notes went with its pose.
    const notes = keep.map((k) => reply.notes[k]);
    const uncertain = notes.reduce((n, f) => n + f.uncertain.length, 0);
    // Limbs and frames, not limb-frames: a count above the figure's limbs reads as nonsense.
    const tooLong = new Set(notes.flatMap((f) => f.drawnTooLong)).size;
    const tooLongFrames = notes.filter((f) => f.drawnTooLong.length).length;
    const props = result.proportionErrors.map((p) => `${segmentName(rig, p.segment)} ×${p.factor.toFixed(2)}`).join(', ');
    const message = finish(
      `${lead}Solved ${plural(keep.length, 'frame')}. ${uncertain ? `${plural(uncertain, 'flip')} to check` : 'No flip to check'}` +
        `${tooLong ? `, ${plural(tooLong, 'limb')} drawn too long in ${plural(tooLongFrames, 'frame')}` : ''}${props ? `; drawn long throughout: ${props}` : ''}.` +
        (redrawn ? ` ${plural(redrawn, 'drawing')} changed while solving kept ${redrawn > 1 ? 'their' : 'its'} pose.` : ''),
      'done',
    );
    // Flips and pins made while it ran carry through in turn.
    this.carryConstraints('Carried what was flipped or pinned while solving. ', 'Carry what was flipped or pinned while solving');
    return message;
  }

  /** Stops a running sequence solve. */
  cancelSolve(): void {
    this.solver.cancel();
  }

  private buildCommands(): Command[] {
    return [
      { id: 'poseMode', group: 'Pose', label: 'Pose mode: drag the skeleton’s nodes onto the drawing', keys: ['A'], run: () => this.setEnabled(!this.state.enabled) },
      { id: 'poseFlip', group: 'Pose', label: 'Flip the selected limb toward / away (what hangs off it follows)', keys: ['R'], run: () => this.flipSelected() },
      { id: 'poseFlipFrames', group: 'Pose', label: 'Flip the selected limb in every posed frame of the panel’s frame range', keys: ['Shift+R'], run: () => this.ui.flipOverRange() },
      { id: 'posePin', group: 'Pose', label: 'Pin / unpin the selected joint in 3D for this frame', keys: ['I'], run: () => this.pinSelected() },
      { id: 'poseKey', group: 'Pose', label: 'Make this frame a key / not a key', keys: ['K'], run: () => this.toggleKey() },
      { id: 'poseInbetween', group: 'Pose', label: 'Make inbetweens between the keys', keys: ['Shift+K'], run: () => this.makeInbetweens() },
      { id: 'poseSolve', group: 'Pose', label: 'Solve the sequence (automatic flips, steadier depth)', keys: ['Shift+A'], run: () => this.ui.solveRange() },
      { id: 'poseGhosts', group: 'Pose', label: 'Ghosts of the neighbouring poses in 3D on / off', keys: ['J'], run: () => this.setGhosts(!this.state.ghosts) },
    ];
  }

  private setGhosts(on: boolean): void {
    this.state = { ...this.state, ghosts: on };
    this.refresh();
  }

  // ---- drawing --------------------------------------------------------------

  private resize(): void {
    // Read here, where layout has just been done, so drawing the overlay never forces one.
    this.sheetSize = { width: this.sheet.element.clientWidth, height: this.sheet.element.clientHeight };
    this.refresh();
  }

  /**
   * Fits the overlay canvas over `box` (CSS pixels of the light table, clipped to it): the canvas
   * covers only the bands, not the whole sheet, because the browser copies and composites a
   * canvas's whole bitmap every frame it changes — for a sheet-sized overlay that was most of a
   * drag move's cost with the light table alone. It stays put while the bands fit on it, is
   * moved with a transform (no layout) when they leave it, and is reallocated only to grow, or to
   * shrink to under half its area, with a margin each way.
   * Returns the canvas origin in light-table CSS pixels.
   */
  private placeCanvas(box: { minX: number; minY: number; maxX: number; maxY: number }): [number, number] {
    const { width, height } = this.sheetSize;
    if (!(box.maxX > box.minX && box.maxY > box.minY)) box = { minX: 0, minY: 0, maxX: 1, maxY: 1 };
    const x0 = Math.max(0, Math.floor(box.minX));
    const y0 = Math.max(0, Math.floor(box.minY));
    const w = Math.max(1, Math.min(width, Math.ceil(box.maxX)) - x0);
    const h = Math.max(1, Math.min(height, Math.ceil(box.maxY)) - y0);
    const dpr = window.devicePixelRatio || 1;
    const c = this.canvas;
    const cw = c.width / dpr;
    const ch = c.height / dpr;
    const [ax, ay] = this.canvasAt;
    // Left where it is while the bands stay on it: a move then changes only the canvas's pixels.
    if (x0 >= ax && y0 >= ay && x0 + w <= ax + cw && y0 + h <= ay + ch && cw * ch <= 2 * (w + CANVAS_SLACK) * (h + CANVAS_SLACK)) return [ax, ay];
    if (cw < w || ch < h || cw * ch > 2 * (w + CANVAS_SLACK) * (h + CANVAS_SLACK)) {
      c.width = Math.round((w + CANVAS_SLACK) * dpr);
      c.height = Math.round((h + CANVAS_SLACK) * dpr);
      c.style.width = `${c.width / dpr}px`;
      c.style.height = `${c.height / dpr}px`;
    }
    // Centred on the bands, kept inside the light table where it can be (it never needs to stick out).
    const x = Math.max(0, Math.min(Math.round(x0 - (c.width / dpr - w) / 2), width - c.width / dpr));
    const y = Math.max(0, Math.min(Math.round(y0 - (c.height / dpr - h) / 2), height - c.height / dpr));
    c.style.transform = `translate(${x}px, ${y}px)`;
    this.canvasAt = [x, y];
    return [x, y];
  }

  /**
   * The sequence solves' notes on the drawings that still show the pose a solve wrote there, by
   * frame id: one map per project state, so the limb track redraws only when it changes.
   */
  private notes(): ReadonlyMap<string, FrameNotes> {
    const doc = this.store.document;
    if (this.notesShown.doc !== doc) {
      const notes = new Map<string, FrameNotes>();
      for (const [id, n] of this.noted) if (doc.scene.poses[id] === n.entry && doc.scene.skeleton === n.skeleton) notes.set(id, n.notes);
      this.notesShown = { doc, notes };
    }
    return this.notesShown.notes;
  }

  /** Brings the overlay, the 3D figure, the key and limb tracks and the panel up to date on the next frame. */
  refresh(): void {
    this.sync3d();
    this.keys.render();
    const limb = this.rig && this.state.enabled ? this.selectedLimb(this.rig) : -1;
    this.limbs.render(this.store.document, this.rig, limb < 0 ? null : limb, this.notes());
    // Re-queued behind the 3D views' own frame callback, so the latency sample covers both.
    cancelAnimationFrame(this.raf);
    this.raf = requestAnimationFrame(() => {
      this.raf = 0;
      this.drawOverlay();
      if (this.pendingEvent !== null) {
        const timing: MoveTiming = { ...this.pendingEvent, drawn: performance.now(), committed: NaN };
        this.moveTimes.push(timing);
        this.uncommitted.push(timing);
        this.committed.port2.postMessage(null);
        this.pendingEvent = null;
      }
    });
  }

  private showsFigure(): boolean {
    const doc = this.store.document;
    return this.state.enabled || (Object.keys(doc.scene.poses).length > 0 && this.build.skel.state.mode === 'view');
  }

  private looks(rig: PoseRig, shown: PoseDisplay): SegmentLook[] {
    const strained = new Set(shown.strained.map((s) => s.segment));
    const p = shown.pose.positions;
    return rig.view.skeleton.segments.map((seg, i) => ({
      a: seg.a,
      b: seg.b,
      colour: flipColour(shown.pose.flips[i], foreshortening(rig.problem.camera, p[seg.a], p[seg.b], seg.length)),
      strained: strained.has(i),
      selected: this.state.segment === i,
    }));
  }

  private sync3d(): void {
    const rig = this.rig;
    const shown = this.showsFigure() ? this.display() : null;
    this.build.content.showRest = !shown;
    if (!rig || !shown) {
      this.figure.hide();
      this.build.invalidate();
      return;
    }
    const pinned = new Set(shown.pose.pins.flatMap((q, j) => (q ? [j] : [])));
    const doc = this.store.document;
    const keys = this.keysOf(rig, doc);
    const playing = this.playTime !== null && !this.drag;
    const at = playing ? motionAt(rig, doc, this.playTime!, keys) : null;
    const moving = at ? { ...shown, pose: { ...shown.pose, positions: at, flips: flipsOf(rig, at, shown.pose.flips) } } : shown;
    this.figure.show(moving.pose.positions, this.looks(rig, moving), pinned, this.state.point);
    const segs = rig.view.skeleton.segments.map((s): [number, number] => [s.a, s.b]);
    if (this.ghostCache.doc !== doc) this.ghostCache = { doc, poses: new Map() };
    const ghosts = this.ghostCache.poses;
    [-1, 1].forEach((dir, k) => {
      const i = shown.frame + dir;
      const on = this.state.ghosts && i >= 0 && i < doc.frames.length && !this.session.state.playing;
      if (on && !ghosts.has(i)) ghosts.set(i, framePose(rig, doc, i, keys).positions);
      this.figure.ghost(k, on ? ghosts.get(i)! : null, segs);
    });
    this.build.invalidate();
  }

  private drawOverlay(): void {
    const ctx = this.canvas.getContext('2d')!;
    const dpr = window.devicePixelRatio || 1;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    const rig = this.rig;
    const shown = this.display();
    const frame = this.store.document.frames[shown?.frame ?? 0];
    this.ui.update({
      enabled: this.state.enabled,
      ghosts: this.state.ghosts,
      frames: this.store.document.frames.length,
      rig,
      frame: shown?.frame ?? 0,
      pose: shown?.pose ?? null,
      residualPx: shown?.residualPx ?? 0,
      strained: shown?.strained ?? [],
      tooLong: shown?.tooLong ?? [],
      point: this.state.point,
      segment: this.state.segment,
      notes: frame && this.notes().get(frame.id),
    });
    if (this.canvas.hidden === this.state.enabled) this.canvas.hidden = !this.state.enabled;
    if (!this.state.enabled || !rig || !shown) return;
    const picture = {
      nodes: shown.pose.positions.map((p) => this.screenOf(p, rig)),
      drawn: shown.pose.entry || this.drag ? shown.pose.targets.map((t) => this.screenOf(t, rig)) : [],
      looks: this.looks(rig, shown),
      pinned: shown.pose.pins.map((q) => !!q),
      locked: rig.view.skeleton.joints.map((j) => !!j.lock),
      selected: this.state.point,
    };
    const [x, y] = this.placeCanvas(bandsBounds(picture));
    ctx.setTransform(dpr, 0, 0, dpr, -x * dpr, -y * dpr);
    drawBands(ctx, picture);
  }
}
