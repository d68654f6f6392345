import type { DocumentPose } from '@flipbook3d/core';
import { h } from '../ui/dom.ts';
import type { FramePose, PoseRig } from './posing.ts';
import type { FrameNotes } from './solveWorker.ts';

/** What the panel's controls do; the workspace supplies them. */
export interface PosePanelActions {
  toggleMode(): void;
  flip(): void;
  /** Flip the selected limb in frames `from`..`to`, 1-based and inclusive, as the animator typed them. */
  flipOverFrames(from: number, to: number): void;
  pin(): void;
  toggleKey(): void;
  clear(): void;
  makeInbetweens(): void;
  setGhosts(on: boolean): void;
  /** Solve frames `from`..`to`, 1-based and inclusive, as the animator typed them. */
  solve(from: number, to: number): void;
  cancelSolve(): void;
  /** Select limb `segment` (a flip to check the panel names). */
  selectLimb(segment: number): void;
  setEase(patch: Partial<Pick<DocumentPose, 'easeIn' | 'easeOut' | 'hold'>>, coalesce?: string): void;
}

/** Everything the panel shows about the current frame. */
export interface PosePanelView {
  enabled: boolean;
  ghosts: boolean;
  frames: number;
  rig: PoseRig | null;
  frame: number;
  pose: FramePose | null;
  residualPx: number;
  strained: { segment: number; length: number }[];
  tooLong: number[];
  point: number | null;
  segment: number | null;
  notes: FrameNotes | undefined;
}

/** "a–b" for segment `s`, by its joints' names. */
export function segmentName(rig: PoseRig, s: number): string {
  const seg = rig.view.skeleton.segments[s];
  return `${rig.view.skeleton.joints[seg.a].name}–${rig.view.skeleton.joints[seg.b].name}`;
}

/** Flips the panel names at most; the rest are counted. */
const LISTED_FLIPS = 3;


/**
 * The Pose section of the side panel: the mode switch, the current frame's state in words (key,
 * residual, strained and too-long segments, pins, plane locks, the flips to check), the selection,
 * flip / pin / key buttons, the key's slow-in, slow-out and hold, inbetweens, ghosts, and the
 * sequence solve with its range, progress bar and result.
 */
export class PosePanel {
  readonly element: HTMLElement;
  private toggle: HTMLButtonElement;
  private status = h('div', { class: 'pose-status' });
  private selection = h('div', { class: 'pose-selection muted' });
  /** "Check the flip of a–b (12% sure), c–d (40% sure) and 2 more": each name selects its limb. */
  private checks = h('div', { class: 'pose-checks' });
  private checksShown = '';
  private easeIn: HTMLInputElement;
  private easeOut: HTMLInputElement;
  private hold: HTMLInputElement;
  private keyRow: HTMLElement;
  private ghosts: HTMLInputElement;
  private from = h('input', { type: 'number', min: '1', value: '1', title: 'First frame to solve', class: 'pose-range' });
  private to = h('input', { type: 'number', min: '1', value: '', placeholder: 'last', title: 'Last frame to solve', class: 'pose-range' });
  private solveButton: HTMLButtonElement;
  private cancel: HTMLButtonElement;
  private progress = h('progress', { class: 'pose-progress', max: 1 });
  private percent = h('span', { class: 'pose-percent' });
  private progressRow = h('div', { class: 'row', hidden: true }, this.progress, this.percent);
  private message = h('div', { class: 'pose-message muted' });
  private frame = 0;

  constructor(private actions: PosePanelActions) {
    const button = (label: string, title: string, onclick: () => void) =>
      // A clicked button drops focus, so Space pans instead of pressing it again.
      h('button', { class: 'small', title, onclick: (e: Event) => ((e as MouseEvent).detail > 0 && (e.target as HTMLElement).blur(), onclick()) }, label);
    const slider = (key: 'easeIn' | 'easeOut', title: string) =>
      h('input', {
        type: 'range', min: '0', max: '1', step: '0.05', title, dataset: { ease: key },
        // One undo step per slider drag on one key.
        oninput: (e: Event) => actions.setEase({ [key]: Number((e.target as HTMLInputElement).value) }, `ease-${key}-${this.frame}`),
      });
    this.toggle = button('Pose mode (A)', 'Drag the skeleton’s nodes onto the drawing', () => actions.toggleMode());
    this.easeIn = slider('easeIn', 'Slow in');
    this.easeOut = slider('easeOut', 'Slow out');
    this.hold = h('input', { type: 'checkbox', title: 'Hold this pose until the next key', onchange: () => actions.setEase({ hold: this.hold.checked }) });
    this.keyRow = h('div', { class: 'pose-key' },
      h('label', { class: 'field' }, h('span', {}, 'Slow in'), this.easeIn),
      h('label', { class: 'field' }, h('span', {}, 'Slow out'), this.easeOut),
      h('label', { class: 'check' }, this.hold, 'Hold until the next key'),
    );
    this.ghosts = h('input', { type: 'checkbox', checked: true, onchange: () => actions.setGhosts(this.ghosts.checked) });
    this.solveButton = button('Solve sequence', 'Automatic flips and steadier depth over the range, keeping your flips and pins (Shift+A)', () => this.solveRange());
    this.cancel = button('Cancel', 'Stop the sequence solve', () => actions.cancelSolve());
    this.cancel.hidden = true;
    this.element = h(
      'section',
      { class: 'panel pose-panel' },
      h('h2', {}, 'Pose'),
      h('div', { class: 'row' }, this.toggle),
      this.status,
      this.checks,
      this.selection,
      h('div', { class: 'row' },
        button('Flip (R)', 'Flip the selected limb toward / away', () => actions.flip()),
        button('Pin (I)', 'Pin / unpin the selected joint in 3D for this frame', () => actions.pin()),
        button('Key (K)', 'Make this frame a key / not a key', () => actions.toggleKey()),
        button('Clear', 'Remove this frame’s pose (back to the inbetween)', () => actions.clear()),
      ),
      this.keyRow,
      h('div', { class: 'row' }, button('Make inbetweens (Shift+K)', 'Store the inbetweens between the keys', () => actions.makeInbetweens())),
      h('label', { class: 'check' }, this.ghosts, 'Ghosts of the neighbouring frames in 3D (J)'),
      h('div', { class: 'row' }, h('span', {}, 'Frames'), this.from, h('span', {}, 'to'), this.to),
      h('div', { class: 'row' },
        this.solveButton,
        this.cancel,
        button('Flip over frames (Shift+R)', 'Flip the selected limb toward / away in every posed frame of the range', () => this.flipOverRange()),
      ),
      this.progressRow,
      this.message,
    );
  }

  /**
   * The range typed in the panel, 1-based and inclusive, clamped to the frames (all of them by
   * default) and read either way round; a field typed in shows what it was read as, so a range
   * typed backwards or past the last frame says what it stands for (an empty one stays "to the
   * end").
   */
  private range(): [number, number] {
    const n = Number(this.to.max) || 1;
    const clamp = (typed: string, otherwise: number) => Math.max(1, Math.min(n, Math.round(Number(typed)) || otherwise));
    const a = clamp(this.from.value, 1);
    const b = clamp(this.to.value, n);
    const range: [number, number] = [Math.min(a, b), Math.max(a, b)];
    if (this.from.value !== '') this.from.value = String(range[0]);
    if (this.to.value !== '') this.to.value = String(range[1]);
    return range;
  }

  /** Solves the range typed in the panel. */
  solveRange(): void {
    this.actions.solve(...this.range());
  }

  /** Flips the selected limb over the range typed in the panel. */
  flipOverRange(): void {
    this.actions.flipOverFrames(...this.range());
  }

  /**
   * Shows the sequence solve's state: while it runs, the fraction done (0..1) as a bar and a
   * percentage (an indeterminate bar until the worker's first report, `fraction` null); full
   * when done.
   */
  showProgress(state: 'running' | 'done' | 'failed', message: string, fraction: number | null = null): void {
    this.progressRow.hidden = false;
    const value = state === 'running' ? fraction : state === 'done' ? 1 : 0;
    if (value === null) this.progress.removeAttribute('value');
    else this.progress.value = value;
    // Floored, so 100% means finished rather than nearly.
    this.percent.textContent = value === null || state === 'failed' ? '' : `${Math.floor(value * 100)}%`;
    this.cancel.hidden = state !== 'running';
    this.solveButton.disabled = state === 'running';
    this.message.textContent = message;
  }

  /** The flips to check, riskiest first as the solve ranks them: three by name (buttons), the rest counted. */
  private showChecks(rig: PoseRig, flips: FrameNotes['uncertain']): void {
    const key = flips.map((u) => `${u.segment}:${u.confidence}`).join(' ');
    if (key === this.checksShown) return;
    this.checksShown = key;
    if (!flips.length) {
      this.checks.replaceChildren();
      return;
    }
    const named = flips.slice(0, LISTED_FLIPS).flatMap((u, i) => [
      i ? ', ' : '',
      h('button', { class: 'link', title: 'Select this limb', dataset: { segment: String(u.segment) }, onclick: () => this.actions.selectLimb(u.segment) }, segmentName(rig, u.segment)),
      ` (${Math.round(u.confidence * 100)}% sure)`,
    ]);
    const more = flips.length > LISTED_FLIPS ? ` and ${flips.length - LISTED_FLIPS} more` : '';
    this.checks.replaceChildren('Check the flip of ', ...named, more);
  }

  update(v: PosePanelView): void {
    this.frame = v.frame;
    this.toggle.classList.toggle('on', v.enabled);
    this.ghosts.checked = v.ghosts;
    // Attributes set only when they change: setting one, even to its value, restyles the panel.
    if (this.to.max !== String(v.frames)) this.to.max = this.from.max = String(v.frames);
    const { rig, pose: p } = v;
    if (!rig || !p) {
      // A line of its own, like the pose's lines below, which replace it: text set on the status
      // itself stayed above them once a skeleton came.
      this.status.replaceChildren(h('div', {}, 'No skeleton yet: build one in the Skeleton panel to pose it.'));
      this.keyRow.hidden = true;
      this.checks.replaceChildren();
      this.checksShown = '';
      return;
    }
    const names = rig.view.skeleton.joints.map((j) => j.name);
    const label = { key: 'Key', posed: 'Posed (not a key)', inbetween: 'Inbetween', rest: 'Not posed (rest pose)' }[p.source];
    const pinned = p.pins.flatMap((q, j) => (q ? [names[j]] : []));
    const locked = rig.view.skeleton.joints.flatMap((j) => (j.lock ? [j.name] : []));
    const lines = [
      `Frame ${v.frame + 1}: ${label}`,
      p.entry ? `Residual ${v.residualPx.toFixed(2)} px` : '',
      v.strained.length
        ? `Strained: ${v.strained.map((s) => `${segmentName(rig, s.segment)} ${s.length.toFixed(3)} of ${rig.view.skeleton.segments[s.segment].length.toFixed(3)} m`).join(', ')}`
        : 'No strained segments',
      v.tooLong.length ? `Drawn too long: ${v.tooLong.map((s) => segmentName(rig, s)).join(', ')}` : '',
      `Pinned: ${pinned.length ? pinned.join(', ') : 'none'} · Plane-locked: ${locked.length ? locked.join(', ') : 'none'}`,
    ];
    // Line by line, and only what changed: a drag updates the residual on every move, and
    // rebuilding the lines made the browser restyle and lay out new elements each time.
    const shown = lines.filter(Boolean);
    while (this.status.children.length > shown.length) this.status.lastElementChild!.remove();
    while (this.status.children.length < shown.length) this.status.append(h('div', {}));
    shown.forEach((l, i) => {
      const line = this.status.children[i];
      if (line.textContent !== l) line.textContent = l;
    });
    this.showChecks(rig, v.notes?.uncertain ?? []);
    const selection =
      v.segment !== null
        ? `Limb ${segmentName(rig, v.segment)}: ${p.flips[v.segment]}`
        : v.point !== null
          ? `Joint ${names[v.point]}${p.pins[v.point] ? ' (pinned)' : ''}`
          : 'Click a node or a band to select it.';
    if (this.selection.textContent !== selection) this.selection.textContent = selection;
    const e = p.entry;
    if (this.keyRow.hidden !== !e?.key) this.keyRow.hidden = !e?.key;
    if (e) {
      if (String(e.easeIn) !== this.easeIn.value) this.easeIn.value = String(e.easeIn);
      if (String(e.easeOut) !== this.easeOut.value) this.easeOut.value = String(e.easeOut);
      this.hold.checked = e.hold;
    }
  }
}
