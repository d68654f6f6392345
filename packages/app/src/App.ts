import {
  deleteFrame,
  duplicateFrame,
  emptyFrame,
  insertFrame,
  longestHold,
  moveFrame,
  newDocument,
  parseDocument,
  removeStrokes,
  serializeDocument,
  setHold,
  sizeSheetToFootage,
  type LoadResult,
  type ProjectDocument,
} from '@flipbook3d/core';
import { InterchangePanel } from './interchange/InterchangePanel.ts';
import { CostumeWorkspace } from './costume/CostumeWorkspace.ts';
import { Autosave } from './persist/Autosave.ts';
import { PoseWorkspace } from './pose/PoseWorkspace.ts';
import { BuildWorkspace } from './viewport/BuildWorkspace.ts';
import { DocumentStore } from './state/DocumentStore.ts';
import { newId } from './state/newId.ts';
import { Player } from './state/Player.ts';
import { Session } from './state/Session.ts';
import { displayKey, matches, type Command } from './ui/commands.ts';
import { h, icon, ICONS } from './ui/dom.ts';
import { FrameStrip } from './ui/FrameStrip.ts';
import { SidePanel } from './ui/SidePanel.ts';
import { Toast } from './ui/Toast.ts';
import { footageNote } from './view/footageNote.ts';
import { ReferenceMedia } from './view/ReferenceMedia.ts';
import { SceneBackdrop } from './view/SceneBackdrop.ts';
import { isTyping, SheetView } from './view/SheetView.ts';

const SWATCHES = ['#1d1d24', '#5b6170', '#c0392b', '#2e6fd8', '#1f9d55', '#e08a1e'];

/**
 * The light-table application: wires the document store, session, light table, panels, frame
 * strip, playback, autosave and files together, and owns the command list (shortcuts + help).
 */
export class App {
  readonly store: DocumentStore;
  readonly session = new Session();
  readonly player: Player;
  readonly sheet: SheetView;
  readonly strip: FrameStrip;
  readonly autosave: Autosave;
  readonly reference: ReferenceMedia;
  private side: SidePanel;
  readonly backdrop = new SceneBackdrop();
  readonly toast = new Toast();
  /** The skeleton workspace: 3D viewports, skeleton tool and panel. */
  readonly build: BuildWorkspace;
  /** Pose mode: posing the skeleton over the drawings, keys, inbetweens, the sequence solve. */
  readonly pose: PoseWorkspace;
  /** Costume, detail keys, cameras and lights, and the shot window. */
  readonly costume: CostumeWorkspace;
  /** Import and export: glTF/BVH export, BVH and keypoint imports, the reference-motion ghost. */
  readonly interchange: InterchangePanel;
  readonly commands: Command[];
  readonly root: HTMLElement;
  private help: HTMLElement;
  private fileInput: HTMLInputElement;
  private refInput: HTMLInputElement;
  private status: HTMLElement;
  private undoButton: HTMLButtonElement;
  private redoButton: HTMLButtonElement;
  private nameInput: HTMLInputElement;
  private heldKeys = new Map<string, Command>();
  /** The message of the last refused file or failed load, for the UI and tests. */
  lastError: string | null = null;

  constructor(
    document0: ProjectDocument,
    private db: IDBDatabase,
  ) {
    this.store = new DocumentStore(document0);
    this.player = new Player(this.store, this.session);
    this.reference = new ReferenceMedia(db, () => this.sheet.invalidate());
    this.sheet = new SheetView(
      this.store,
      this.session,
      {
        reference: (doc, f) => this.reference.image(doc, f),
        scene: (doc) => this.build.backdrop(doc, this.backdrop.image(doc)),
        motion: (doc, f) => this.interchange.ghostImage(doc, f),
      },
      (m) => this.toast.show(m),
    );
    this.sheet.onGestureStart = () => this.player.stop();
    this.strip = new FrameStrip(this.store, this.session);
    this.autosave = new Autosave(db, this.store, (m) => {
      this.error(m);
      this.refreshChrome();
    });
    this.build = new BuildWorkspace(this.store, this.session, () => this.root.querySelector<HTMLElement>('[data-viewport=sheet]'), (m) => this.toast.show(m));
    this.pose = new PoseWorkspace(this.store, this.session, this.sheet, this.build, (m) => this.toast.show(m));
    this.pose.onDragStart = () => this.player.stop();
    this.strip.element.append(this.pose.keys.element, this.pose.limbs.element);
    this.costume = new CostumeWorkspace(this.store, this.session, this.build, (m) => this.toast.show(m));
    this.strip.element.append(this.costume.keys.element);
    // Playback moves the 3D figure and its costume between screen frames, at the display's rate.
    this.player.subscribe((time) => {
      this.pose.setPlaybackTime(time);
      this.costume.setPlayback(time === null ? null : { time, pose: this.pose.motionAt(time) });
    });
    this.interchange = new InterchangePanel({
      store: this.store,
      session: this.session,
      build: this.build,
      redrawSheet: () => this.sheet.invalidate(),
      notify: (m) => this.toast.show(m),
      error: (m) => this.error(m),
    });
    this.commands = [...this.buildCommands(), ...this.build.commands, ...this.pose.commands, ...this.costume.commands];

    this.fileInput = h('input', { type: 'file', accept: '.flipbook3d,application/json', hidden: true, onchange: () => this.openChosenFile() });
    this.refInput = h('input', { type: 'file', accept: 'image/*,video/*', multiple: true, hidden: true, onchange: () => this.importChosenReference() });
    this.undoButton = this.button('Undo', ICONS.undo, () => this.undo());
    this.redoButton = this.button('Redo', ICONS.redo, () => this.redo());
    this.nameInput = h('input', {
      class: 'doc-name', 'aria-label': 'Project name',
      onchange: () => this.store.apply('Rename project', (d) => ({ ...d, name: this.nameInput.value.trim() || 'Untitled' })),
    });
    this.status = h('div', { class: 'status' });
    this.help = this.buildHelp();

    const topbar = h(
      'header',
      { class: 'topbar' },
      h('div', { class: 'brand' }, h('span', { class: 'brand-mark' }), 'Flipbook3D'),
      this.nameInput,
      h('div', { class: 'group' },
        this.button('New project', ICONS.file, () => this.newProject()),
        this.button('Open… (Ctrl+O)', ICONS.open, () => this.fileInput.click()),
        this.button('Save to file (Ctrl+S)', ICONS.save, () => void this.saveFile()),
        this.interchange.button,
      ),
      h('div', { class: 'group' }, this.undoButton, this.redoButton),
      h('div', { class: 'spacer' }),
      this.status,
      this.button('Keyboard shortcuts (?)', ICONS.help, () => this.toggleHelp()),
    );
    const side = new SidePanel(this.store, this.session, {
      importReference: () => this.refInput.click(),
      notify: (m) => this.toast.show(m),
      footageSize: () => this.reference.sizeFor(this.store.document.reference),
      sizeSheetToFootage: () => this.sizeSheetToFootage(),
    });
    this.side = side;
    side.element.append(this.build.panel.element, this.pose.panel, this.costume.panel.element);
    this.root = h(
      'div',
      { class: 'app' },
      topbar,
      this.buildToolRail(),
      // The viewports area holds the light table now; the 3D viewports of the skeleton and
      // posing features go beside it as further `.viewport` children.
      h('main', { class: 'viewports' }, h('div', { class: 'viewport', dataset: { viewport: 'sheet' } }, this.sheet.element), this.build.element),
      side.element,
      h('footer', { class: 'timeline' }, this.buildTransport(), this.strip.element),
      this.help,
      this.costume.shot.element,
      this.costume.inputs,
      this.toast.element,
      this.fileInput,
      this.refInput,
      this.interchange.element,
      ...this.interchange.inputs,
    );

    this.store.subscribe((change) => {
      const n = change.document.frames.length;
      const patch: Partial<Session['state']> = {};
      if (this.session.state.frame >= n) patch.frame = n - 1;
      if (change.cause === 'replace') Object.assign(patch, { frame: 0, selection: new Set() });
      else if (this.session.state.selection.size) {
        const f = change.document.frames[Math.min(this.session.state.frame, n - 1)];
        const ids = new Set([...f.layers.rough.strokes, ...f.layers.clean.strokes].map((s) => s.id));
        const kept = [...this.session.state.selection].filter((id) => ids.has(id));
        if (kept.length !== this.session.state.selection.size) patch.selection = new Set(kept);
      }
      this.session.set(patch);
      // Undo or redo can bring back a project that shows other footage than the one loaded.
      const ref = change.document.reference;
      if (ref && ref.name !== this.reference.loaded && ref.name !== this.referenceSought) void this.restoreReference(change.document);
      this.refreshChrome();
    });
    this.session.subscribe((_, changed) => {
      if (changed.has('frame') && this.session.state.selection.size) this.session.set({ selection: new Set() });
      this.refreshChrome();
    });
    this.bindKeys();
    this.bindDrop();
    // A menu picked with the pointer keeps the focus, and with it the shortcuts: → after choosing
    // a 3D view's camera changed the camera again instead of the frame. One worked from the
    // keyboard keeps it, so the arrows step on through its options.
    let pressed: EventTarget | null = null;
    this.root.addEventListener('pointerdown', (e) => (pressed = e.target instanceof HTMLSelectElement ? e.target : null), true);
    this.root.addEventListener('change', (e) => {
      if (e.target instanceof HTMLSelectElement && e.target === pressed) e.target.blur();
      pressed = null;
    });
    // Typing in a field stops playback, on the frame on screen at the first keystroke: a frame
    // change commits a field to the frame it was typed on, so playback moving on under the typing
    // would key that frame with the value part-typed and take the rest on to the next.
    this.root.addEventListener('input', (e) => isTyping(e) && this.player.stop());
  }

  /** Mounts the UI into `parent` and restores reference footage named by the document. */
  mount(parent: HTMLElement): void {
    parent.append(this.root);
    this.refreshChrome();
    void this.restoreReference(this.store.document);
  }

  /** The footage last looked for in the browser: one it does not have is looked for (and reported) once. */
  private referenceSought: string | null = null;

  /** Loads the footage the project's reference layer names, or says it has to be imported again. */
  private async restoreReference(doc: ProjectDocument): Promise<void> {
    if (!doc.reference) return;
    this.referenceSought = doc.reference.name;
    try {
      // The panel's note on the footage's shape needs its size, known once it has loaded.
      if (await this.reference.restore(doc.reference)) return this.side.refresh();
    } catch {
      // Unreadable storage or an unplayable file: same remedy as missing footage.
    }
    this.toast.show(`The reference footage "${doc.reference.name}" is not in this browser; import it again to see it under the drawings.`);
  }

  private button(label: string, d: string, onclick: () => void): HTMLButtonElement {
    const el = h('button', { class: 'icon-button', title: label, 'aria-label': label }, icon(d));
    el.addEventListener('click', (e) => {
      // A clicked button must not keep focus: Space would press it again instead of panning.
      if (e.detail > 0) el.blur();
      onclick();
    });
    return el;
  }

  private error(message: string): void {
    this.lastError = message;
    this.toast.show(message, 'error');
  }

  // ---- frames -------------------------------------------------------------

  goto(frame: number): void {
    const n = this.store.document.frames.length;
    this.session.set({ frame: Math.max(0, Math.min(n - 1, frame)) });
  }

  private addFrame(where: 'after' | 'before'): void {
    const i = this.session.state.frame;
    const at = where === 'after' ? i + 1 : i;
    this.store.apply('Add frame', (d) => insertFrame(d, at, emptyFrame(newId())));
    this.goto(at);
  }

  private duplicate(): void {
    const i = this.session.state.frame;
    this.store.apply('Duplicate frame', (d) => duplicateFrame(d, i, newId()));
    this.goto(i + 1);
  }

  private removeFrame(): void {
    if (this.store.document.frames.length === 1) {
      this.toast.show('A project keeps at least one frame.');
      return;
    }
    const i = this.session.state.frame;
    this.store.apply('Delete frame', (d) => deleteFrame(d, i));
  }

  private shiftFrame(dir: 1 | -1): void {
    const i = this.session.state.frame;
    const to = i + dir;
    if (to < 0 || to >= this.store.document.frames.length) return;
    this.store.apply('Move frame', (d) => moveFrame(d, i, to));
    this.goto(to);
  }

  private changeHold(delta: number): void {
    const i = this.session.state.frame;
    // Never past the longest hold an export can take, as the Exposure field refuses.
    const hold = Math.max(1, Math.min(longestHold(this.store.document, i), this.store.document.frames[i].hold + delta));
    if (hold === this.store.document.frames[i].hold) return;
    this.store.apply('Set exposure', (d) => setHold(d, i, hold));
  }

  private deleteSelection(): void {
    const { selection, frame } = this.session.state;
    if (!selection.size) return;
    this.store.apply('Delete strokes', (d) => removeStrokes(d, frame, selection));
    this.session.set({ selection: new Set() });
  }

  private selectAll(): void {
    const f = this.store.document.frames[this.session.state.frame];
    this.chooseTool('select');
    this.session.set({ selection: new Set([...f.layers.rough.strokes, ...f.layers.clean.strokes].map((s) => s.id)) });
  }

  /**
   * Undo, from the key or the button. During a node drag it drops the drag: undoing the edit
   * before it, the drag's release put that back. During an erase, a stroke move or another
   * drag-long edit it waits: undone halfway, the half-edit became an undo step of its own and
   * every later move of it threw.
   */
  private undo(): void {
    if (!this.pose.abandonDrag() && !this.midGesture()) this.store.undo();
  }

  /** Redo, from the key or the button; not halfway through a drag-long edit (see {@link undo}). */
  private redo(): void {
    if (!this.midGesture()) this.store.redo();
  }

  /** Whether a drag-long edit is under way, saying so. */
  private midGesture(): boolean {
    if (!this.store.inGesture) return false;
    this.toast.show('Let go first: Undo then takes back the whole drag.');
    return true;
  }

  /**
   * Picks a light-table tool. In pose mode the pen on the sheet poses nodes and draws nothing, so
   * picking a tool leaves pose mode: the tool showed as chosen while the pen silently did nothing.
   */
  private chooseTool(tool: 'pen' | 'eraser' | 'select'): void {
    this.session.set({ tool });
    if (!this.pose.state.enabled) return;
    this.pose.setEnabled(false);
    this.toast.show('Pose mode is off, so the pen draws again; A goes back to posing.');
  }

  // ---- files --------------------------------------------------------------

  /** Saves the project as a `.flipbook3d` file (a save dialog where the browser has one). */
  async saveFile(): Promise<void> {
    const doc = this.store.document;
    const name = `${doc.name.replace(/[^\w.-]+/g, '_').replace(/^_+|_+$/g, '') || 'project'}.flipbook3d`;
    const blob = new Blob([serializeDocument(doc)], { type: 'application/json' });
    const picker = (window as unknown as { showSaveFilePicker?: (o: unknown) => Promise<FileSystemFileHandle> }).showSaveFilePicker;
    if (picker) {
      try {
        const handle = await picker({ suggestedName: name, types: [{ description: 'Flipbook3D project', accept: { 'application/json': ['.flipbook3d'] } }] });
        const w = await handle.createWritable();
        await w.write(blob);
        await w.close();
        this.toast.show(`Saved ${handle.name}`);
        return;
      } catch (e) {
        if ((e as DOMException).name === 'AbortError') return;
        // Fall through to a download where the picker is refused (iframes, permissions).
      }
    }
    const a = h('a', { href: URL.createObjectURL(blob), download: name });
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
    this.toast.show(`Saved ${name}`);
  }

  /**
   * Opens a project from file text. A refused file leaves the current work exactly as it was;
   * returns the load result for callers that want it.
   */
  openText(text: string, fileName: string): LoadResult {
    const result = parseDocument(text);
    if (!result.ok) {
      this.error(`Could not open "${fileName}". ${result.error.message} Your current work is unchanged.`);
      return result;
    }
    this.player.stop();
    this.lastError = null;
    this.store.replace(result.document, `Open ${fileName}`);
    this.sheet.fit();
    void this.restoreReference(result.document);
    const note = result.migrated.length ? ` (upgraded from an older version: ${result.migrated.join(', ')})` : '';
    this.toast.show(`Opened ${fileName}${note}. Undo brings the previous project back.`);
    return result;
  }

  async openFile(file: File): Promise<LoadResult> {
    return this.openText(await file.text(), file.name);
  }

  private openChosenFile(): void {
    const f = this.fileInput.files?.[0];
    this.fileInput.value = '';
    if (f) void this.openFile(f);
  }

  private async importChosenReference(): Promise<void> {
    const files = [...(this.refInput.files ?? [])];
    this.refInput.value = '';
    if (files.length) await this.importReference(files);
  }

  /** Imports footage as the reference layer (one undo step), saying so when it has another shape than the sheet. */
  private async importReference(files: File[]): Promise<void> {
    try {
      const ref = await this.reference.importFiles(files);
      this.store.apply('Import reference', (d) => ({ ...d, reference: ref }));
      const size = this.reference.sizeFor(ref);
      const note = size && footageNote(size, this.store.document.scene.camera, ref.fit);
      if (note) this.toast.show(note);
    } catch (e) {
      this.error(e instanceof Error ? e.message : String(e));
    }
  }

  /** Makes the sheet the loaded footage's size, drawings and poses moving with it (see sizeSheetToFootage). */
  private sizeSheetToFootage(): void {
    const size = this.reference.sizeFor(this.store.document.reference);
    if (!size) return;
    const r = sizeSheetToFootage(this.store.document, size);
    if (!r.ok) return this.error(r.message);
    this.store.apply('Size sheet to footage', () => r.document);
    this.sheet.fit();
    const off = r.offSheet ? `; ${r.offSheet} stroke${r.offSheet === 1 ? '' : 's'} drawn beside the footage now lie${r.offSheet === 1 ? 's' : ''} off the sheet` : '';
    this.toast.show(`The sheet is now ${size.width}×${size.height}, the footage’s size, and the drawings and poses moved with it${off}. Undo brings the old sheet back.`);
  }

  /** Starts a blank project as an edit, so Undo brings the one before back (it was gone at one click). */
  private newProject(): void {
    this.player.stop();
    this.store.replace(newDocument(newId()), 'New project');
    this.sheet.fit();
    this.toast.show('New project. Undo brings the previous one back.');
  }

  private bindDrop(): void {
    const root = this.root;
    root.addEventListener('dragover', (e) => {
      if (e.dataTransfer?.types.includes('Files')) {
        e.preventDefault();
        root.classList.add('dropping');
      }
    });
    root.addEventListener('dragleave', (e) => {
      if (e.target === root || !root.contains(e.relatedTarget as Node)) root.classList.remove('dropping');
    });
    root.addEventListener('drop', (e) => {
      root.classList.remove('dropping');
      const files = [...(e.dataTransfer?.files ?? [])];
      if (!files.length) return;
      e.preventDefault();
      const media = files.filter((f) => f.type.startsWith('image/') || f.type.startsWith('video/'));
      if (media.length === files.length) {
        void this.importReference(media);
      } else void this.openFile(files[0]);
    });
  }

  // ---- chrome -------------------------------------------------------------

  private refreshChrome(): void {
    const d = this.store.document;
    const s = this.session.state;
    this.undoButton.disabled = !this.store.canUndo;
    this.redoButton.disabled = !this.store.canRedo;
    this.undoButton.title = this.store.undoLabel ? `Undo ${this.store.undoLabel} (Ctrl+Z)` : 'Undo (Ctrl+Z)';
    this.redoButton.title = this.store.redoLabel ? `Redo ${this.store.redoLabel} (Shift+Ctrl+Z)` : 'Redo (Shift+Ctrl+Z)';
    if (document.activeElement !== this.nameInput) this.nameInput.value = d.name;
    const f = d.frames[s.frame];
    const strokes = f ? f.layers.rough.strokes.length + f.layers.clean.strokes.length : 0;
    const unsaved = this.autosave.stale ? ' · not autosaved: another tab saved newer work' : '';
    this.status.textContent = `Frame ${s.frame + 1} / ${d.frames.length}${f && f.hold > 1 ? ` · ×${f.hold}` : ''} · ${strokes} strokes · ${d.scene.fps} fps${unsaved}`;
    for (const el of this.root.querySelectorAll<HTMLElement>('[data-tool]')) el.classList.toggle('active', el.dataset.tool === s.tool);
    for (const el of this.root.querySelectorAll<HTMLElement>('[data-swatch]')) el.classList.toggle('active', el.dataset.swatch === s.color);
    for (const el of this.root.querySelectorAll<HTMLInputElement>('input[data-bind]')) {
      const v = String(s[el.dataset.bind as 'size' | 'eraserSize']);
      if (el.value !== v) el.value = v;
    }
    const play = this.root.querySelector<HTMLElement>('[data-action=play]');
    play?.replaceChildren(icon(s.playing ? ICONS.pause : ICONS.play));
    this.root.querySelector('[data-action=loop]')?.classList.toggle('on', s.loop);
    this.root.querySelector('[data-action=onion]')?.classList.toggle('on', s.onion.enabled);
    this.root.querySelector('.sheet-view')?.setAttribute('data-tool', s.tool);
    this.help.hidden = !s.helpOpen;
  }

  private buildToolRail(): HTMLElement {
    const tool = (id: 'pen' | 'eraser' | 'select', label: string, d: string) => {
      const b = this.button(label, d, () => this.chooseTool(id));
      b.dataset.tool = id;
      return b;
    };
    const colour = h('input', { type: 'color', class: 'colour-input', title: 'Stroke colour', oninput: () => this.session.set({ color: colour.value }) });
    const range = (bind: 'size' | 'eraserSize', title: string, min: number, max: number) =>
      h('input', { type: 'range', class: 'vertical', min: String(min), max: String(max), step: '0.5', title, dataset: { bind },
        oninput: (e: Event) => this.session.set({ [bind]: Number((e.target as HTMLInputElement).value) }) });
    return h(
      'aside',
      { class: 'tool-rail' },
      tool('pen', 'Pen (B)', ICONS.pen),
      tool('eraser', 'Eraser (E) — or turn the pen over', ICONS.eraser),
      tool('select', 'Select and move (V)', ICONS.select),
      h('div', { class: 'rail-sep' }),
      ...SWATCHES.map((c) => h('button', { class: 'swatch', title: c, style: `--swatch:${c}`, dataset: { swatch: c }, onclick: () => this.session.set({ color: c }) })),
      colour,
      h('div', { class: 'rail-sep' }),
      h('div', { class: 'rail-label' }, 'Size'),
      range('size', 'Pen size ([ and ])', 1, 40),
      h('div', { class: 'rail-label' }, 'Eraser'),
      range('eraserSize', 'Eraser size (screen pixels)', 4, 120),
    );
  }

  private buildTransport(): HTMLElement {
    const b = (action: string, label: string, d: string, run: () => void) => {
      const el = this.button(label, d, run);
      el.dataset.action = action;
      return el;
    };
    return h(
      'div',
      { class: 'transport' },
      b('first', 'First frame (Home)', ICONS.first, () => this.goto(0)),
      b('prev', 'Previous frame (, or ←)', ICONS.prev, () => this.goto(this.session.state.frame - 1)),
      b('play', 'Play / pause (Enter)', ICONS.play, () => this.player.toggle()),
      b('next', 'Next frame (. or →)', ICONS.next, () => this.goto(this.session.state.frame + 1)),
      b('last', 'Last frame (End)', ICONS.last, () => this.goto(this.store.document.frames.length - 1)),
      b('loop', 'Loop (L)', ICONS.loop, () => this.session.set({ loop: !this.session.state.loop })),
      b('onion', 'Onion skin (O)', ICONS.onion, () => this.toggleOnion()),
      h('div', { class: 'rail-sep v' }),
      b('add', 'New frame after this one (N)', ICONS.plus, () => this.addFrame('after')),
      b('duplicate', 'Duplicate frame (D)', ICONS.copy, () => this.duplicate()),
      b('delete', 'Delete frame (Shift+Delete)', ICONS.trash, () => this.removeFrame()),
    );
  }

  private toggleOnion(): void {
    this.session.set({ onion: { ...this.session.state.onion, enabled: !this.session.state.onion.enabled } });
  }

  /** The dialog in front, if any. */
  private openDialog(): 'shot' | 'interchange' | 'help' | null {
    if (!this.costume.shot.element.hidden) return 'shot';
    if (!this.interchange.element.hidden) return 'interchange';
    return this.session.state.helpOpen ? 'help' : null;
  }

  private closeDialog(dialog: 'shot' | 'interchange' | 'help'): void {
    if (dialog === 'shot') this.costume.shot.close();
    else if (dialog === 'interchange') this.interchange.close();
    else this.session.set({ helpOpen: false });
  }

  private toggleHelp(): void {
    this.session.set({ helpOpen: !this.session.state.helpOpen });
  }

  private buildHelp(): HTMLElement {
    const groups = new Map<string, Command[]>();
    for (const c of this.commands) groups.set(c.group, [...(groups.get(c.group) ?? []), c]);
    const extra: [string, string][] = [
      ['Space + drag, middle drag, two fingers', 'Pan the sheet'],
      ['Wheel, pinch', 'Zoom at the pointer'],
      ['Pen eraser end', 'Erase while held'],
      ['Shift + click', 'Add to / remove from selection'],
      ['Alt + drag a frame', 'Move it in the strip'],
      ['Drag a node (pose mode)', 'Pose the skeleton over the drawing; the 3D pose follows'],
      ['Click a band (pose mode)', 'Select the limb (R flips it)'],
      ['Drag a ◆ on the strip', 'Retime that key'],
    ];
    return h(
      'div',
      { class: 'help', role: 'dialog', 'aria-label': 'Keyboard shortcuts', hidden: true, onclick: (e: Event) => e.target === this.help && this.toggleHelp() },
      h('div', { class: 'help-card' },
        h('h2', {}, 'Keyboard shortcuts'),
        h('div', { class: 'help-grid' },
          ...[...groups].map(([g, cmds]) =>
            h('section', {}, h('h3', {}, g), h('dl', {}, ...cmds.flatMap((c) => [h('dt', {}, ...c.keys.map((k) => h('kbd', {}, displayKey(k)))), h('dd', {}, c.label)]))),
          ),
          h('section', {}, h('h3', {}, 'Pointer'), h('dl', {}, ...extra.flatMap(([k, v]) => [h('dt', {}, h('kbd', {}, k)), h('dd', {}, v)]))),
        ),
        h('p', { class: 'muted' }, 'Press ? or Esc to close.'),
      ),
    );
  }

  private buildCommands(): Command[] {
    const s = () => this.session.state;
    return [
      { id: 'prev', group: 'Flip', label: 'Previous drawing (hold to scan back)', keys: [',', 'ArrowLeft'], run: () => this.player.startScan(-1), onRelease: () => this.player.stopScan() },
      { id: 'next', group: 'Flip', label: 'Next drawing (hold to scan)', keys: ['.', 'ArrowRight'], run: () => this.player.startScan(1), onRelease: () => this.player.stopScan() },
      { id: 'first', group: 'Flip', label: 'First drawing', keys: ['Home'], run: () => this.goto(0) },
      { id: 'last', group: 'Flip', label: 'Last drawing', keys: ['End'], run: () => this.goto(this.store.document.frames.length - 1) },
      { id: 'play', group: 'Flip', label: 'Play / pause', keys: ['Enter'], run: () => this.player.toggle() },
      { id: 'loop', group: 'Flip', label: 'Loop playback on / off', keys: ['L'], run: () => this.session.set({ loop: !s().loop }) },
      { id: 'onion', group: 'Flip', label: 'Onion skin on / off', keys: ['O'], run: () => this.toggleOnion() },
      { id: 'add', group: 'Frames', label: 'New frame after this one', keys: ['N'], run: () => this.addFrame('after') },
      { id: 'insert', group: 'Frames', label: 'New frame before this one', keys: ['Shift+N'], run: () => this.addFrame('before') },
      { id: 'duplicate', group: 'Frames', label: 'Duplicate frame', keys: ['D'], run: () => this.duplicate() },
      { id: 'deleteFrame', group: 'Frames', label: 'Delete frame', keys: ['Shift+Delete', 'Shift+Backspace'], run: () => this.removeFrame() },
      { id: 'moveLeft', group: 'Frames', label: 'Move frame earlier', keys: ['Alt+ArrowLeft', 'Alt+,'], run: () => this.shiftFrame(-1) },
      { id: 'moveRight', group: 'Frames', label: 'Move frame later', keys: ['Alt+ArrowRight', 'Alt+.'], run: () => this.shiftFrame(1) },
      { id: 'holdMore', group: 'Frames', label: 'Hold one frame longer (exposure +1)', keys: ['H'], run: () => this.changeHold(1) },
      { id: 'holdLess', group: 'Frames', label: 'Hold one frame shorter (exposure −1)', keys: ['Shift+H'], run: () => this.changeHold(-1) },
      { id: 'pen', group: 'Draw', label: 'Pen', keys: ['B', 'P'], run: () => this.chooseTool('pen') },
      { id: 'eraser', group: 'Draw', label: 'Eraser', keys: ['E'], run: () => this.chooseTool('eraser') },
      { id: 'select', group: 'Draw', label: 'Select and move strokes', keys: ['V'], run: () => this.chooseTool('select') },
      { id: 'rough', group: 'Draw', label: 'Draw on the rough layer', keys: ['1'], run: () => this.session.set({ layer: 'rough' }) },
      { id: 'clean', group: 'Draw', label: 'Draw on the clean layer', keys: ['2'], run: () => this.session.set({ layer: 'clean' }) },
      { id: 'thinner', group: 'Draw', label: 'Thinner pen', keys: ['['], run: () => this.session.set({ size: Math.max(1, s().size - 1) }) },
      { id: 'thicker', group: 'Draw', label: 'Thicker pen', keys: [']'], run: () => this.session.set({ size: Math.min(40, s().size + 1) }) },
      { id: 'undo', group: 'Edit', label: 'Undo', keys: ['Mod+Z'], run: () => this.undo() },
      { id: 'redo', group: 'Edit', label: 'Redo', keys: ['Mod+Shift+Z', 'Mod+Y'], run: () => this.redo() },
      { id: 'selectAll', group: 'Edit', label: 'Select all strokes in the frame', keys: ['Mod+A'], run: () => this.selectAll() },
      { id: 'deleteStrokes', group: 'Edit', label: 'Delete selected strokes', keys: ['Delete', 'Backspace'], run: () => this.deleteSelection() },
      { id: 'deselect', group: 'Edit', label: 'Deselect / close help', keys: ['Escape'], run: () => this.session.set({ selection: new Set(), helpOpen: false }) },
      { id: 'fit', group: 'View', label: 'Fit the sheet in the window', keys: ['0'], run: () => this.sheet.fit() },
      { id: 'zoomIn', group: 'View', label: 'Zoom in', keys: ['Plus', '='], run: () => this.zoomCentre(1.25) },
      { id: 'zoomOut', group: 'View', label: 'Zoom out', keys: ['-'], run: () => this.zoomCentre(0.8) },
      { id: 'scene', group: 'View', label: '3D scene behind the drawing on / off', keys: ['G'], run: () => this.session.set({ showScene: !s().showScene }) },
      { id: 'help', group: 'View', label: 'This help', keys: ['?', 'F1'], run: () => this.toggleHelp() },
      { id: 'save', group: 'File', label: 'Save to a .flipbook3d file', keys: ['Mod+S'], run: () => void this.saveFile() },
      { id: 'open', group: 'File', label: 'Open a .flipbook3d file (or drop one on the window)', keys: ['Mod+O'], run: () => this.fileInput.click() },
    ];
  }

  private zoomCentre(factor: number): void {
    const el = this.sheet.element;
    this.sheet.zoomAt(factor, el.clientWidth / 2, el.clientHeight / 2);
  }

  private bindKeys(): void {
    window.addEventListener('keydown', (e) => {
      if (isTyping(e)) return;
      const cmd = this.commands.find((c) => c.keys.some((k) => matches(k, e)));
      // An open dialog keeps the shortcuts from the project behind it (N added frames under the
      // Shot dialog): Escape closes it, and the help's own key closes the help.
      const dialog = this.openDialog();
      if (dialog) {
        if (e.key === 'Escape' || (dialog === 'help' && cmd?.id === 'help')) {
          e.preventDefault();
          this.closeDialog(dialog);
        }
        return;
      }
      if (!cmd) return;
      e.preventDefault();
      // Auto-repeat is ignored: held flip keys scan at the scene's frame rate, not the OS rate.
      if (e.repeat) return;
      if (cmd.onRelease) this.heldKeys.set(e.code, cmd);
      cmd.run();
    });
    window.addEventListener('keyup', (e) => {
      const cmd = this.heldKeys.get(e.code);
      if (cmd) {
        this.heldKeys.delete(e.code);
        cmd.onRelease?.();
      }
    });
    window.addEventListener('blur', () => {
      for (const cmd of this.heldKeys.values()) cmd.onRelease?.();
      this.heldKeys.clear();
    });
  }
}
