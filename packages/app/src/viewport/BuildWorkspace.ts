import * as THREE from 'three';
import {
  deletePoints,
  deleteSegments,
  gridPlane,
  lockPoints,
  makeRigidGroup,
  mirrorPoints,
  plural,
  removeRigidGroup,
  renamePoint,
  replaceSkeleton,
  setDrawingCamera,
  setGrid,
  skeletonToDocument,
  unlockPoints,
  type DocumentCamera,
  type Grid,
  type Plane,
  type ProjectDocument,
  type SceneEditResult,
  type SkeletonEditResult,
  type SkeletonTemplate,
} from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import { newId } from '../state/newId.ts';
import type { Session } from '../state/Session.ts';
import type { Command } from '../ui/commands.ts';
import { h } from '../ui/dom.ts';
import { threeCamera } from '../view/SceneBackdrop.ts';
import { isTyping } from '../view/SheetView.ts';
import { SkeletonPanel, type MirrorPlane } from '../skeleton/SkeletonPanel.ts';
import { lensFovY, SkeletonSession, type Layout, type SkeletonMode } from '../skeleton/SkeletonSession.ts';
import { SceneContent } from './SceneContent.ts';
import { SkeletonTool } from './SkeletonTool.ts';
import { Viewport } from './Viewport.ts';
import './views3d.css';

const DEG = 180 / Math.PI;
/** Rounds to `d` decimals; -0 becomes 0 so files and comparisons stay clean. */
const round = (v: number, d = 4) => Math.round(v * 10 ** d) / 10 ** d || 0;

/** Which of the four viewports each layout shows, in order (0 perspective, 1 drawing camera, 2 front, 3 side). */
const LAYOUT_VIEWS: Record<Layout, number[]> = { sheet: [], 'sheet+3d': [0], '2': [1, 0], '4': [1, 0, 2, 3] };
const LAYOUT_ORDER: Layout[] = ['sheet', 'sheet+3d', '2', '4'];

/**
 * The skeleton-building workspace: up to four 3D viewports (each with its own camera) beside or
 * instead of the light table, the skeleton tool, the grid gizmo, the skeleton panel and the
 * workspace's keyboard commands. Everything it changes in the project goes through the store.
 */
export class BuildWorkspace {
  readonly skel = new SkeletonSession();
  readonly content = new SceneContent();
  readonly tool: SkeletonTool;
  readonly viewports: Viewport[];
  readonly element: HTMLElement;
  readonly panel: SkeletonPanel;
  readonly commands: Command[];
  /** The viewport under the pointer, which keyboard shortcuts like Delete apply to. */
  hovered: Viewport | null = null;
  private raf = 0;
  private gizmoDragging = false;
  private draft = false;
  /** Renders done, for tests that wait for the views to catch up. */
  renders = 0;
  /** The light table's underlay: grid and skeleton in paper colours through the drawing camera. */
  private paper = new SceneContent({ paper: true });
  private paperGl: THREE.WebGLRenderer | null = null;
  private paperCanvas: HTMLCanvasElement | null = null;
  private paperFor: { camera: unknown; skeleton: unknown; grid: unknown; base: unknown } | null = null;
  private paperFailed = false;
  /** What the skeleton meshes were last built from. */
  private shown: unknown[] | null = null;

  constructor(
    private store: DocumentStore,
    private session: Session,
    private sheetViewport: () => HTMLElement | null,
    private notify: (message: string) => void,
  ) {
    this.tool = new SkeletonTool(store, this.skel, notify, () => this.invalidate(), (label, fn) => this.edit(label, fn));
    const actions = { useAsDrawingCamera: (v: Viewport) => this.useAsDrawingCamera(v) };
    this.viewports = (['perspective', 'drawing', 'front', 'side'] as const).map((k) => new Viewport(this.content, k, () => this.invalidate(), actions));
    for (const v of this.viewports) {
      this.tool.attach(v);
      v.element.addEventListener('pointerenter', () => (this.hovered = v));
      v.element.addEventListener('pointerleave', () => {
        if (this.hovered === v) this.hovered = null;
      });
      this.bindGizmo(v);
    }
    this.element = h('div', { class: 'views3d', hidden: true });
    this.panel = new SkeletonPanel(store, this.skel, {
      setGrid: (patch, label) => this.setGrid(patch, label),
      loadTemplate: (t) => this.loadTemplate(t),
      rename: (id, name) => this.edit('Rename point', (d) => renamePoint(d, id, name)),
      deleteSelection: () => this.deleteSelection(),
      lockSelection: () => this.lockSelection(),
      unlockSelection: () => this.edit('Unlock points', (d) => unlockPoints(d, this.skel.state.points)),
      mirrorSelection: (plane) => this.mirrorSelection(plane),
      makeRigidBody: () => this.edit('Make rigid body', (d) => makeRigidGroup(d, this.skel.state.segments)),
      removeRigidBody: (index) => this.edit('Remove rigid body', (d) => removeRigidGroup(d, index)),
      hover: (point, segment) => this.tool.showHover(point, segment),
      notify,
    });
    this.commands = this.buildCommands();

    store.subscribe((change) => {
      // Drop selected ids that no longer exist (deleted, undone, another project opened).
      const sk = change.document.scene.skeleton;
      const points = new Set([...this.skel.state.points].filter((id) => sk.points.some((p) => p.id === id)));
      const segments = new Set([...this.skel.state.segments].filter((id) => sk.segments.some((s) => s.id === id)));
      if (points.size !== this.skel.state.points.size || segments.size !== this.skel.state.segments.size) this.skel.set({ points, segments });
      this.invalidate();
    });
    session.subscribe((_, changed) => {
      if (changed.has('frame')) this.invalidate();
    });
    this.skel.subscribe((_, changed) => {
      if (changed.has('layout')) this.applyLayout();
      if (changed.has('mode') || changed.has('gizmo')) this.applyMode();
      this.invalidate();
    });
    window.addEventListener('keydown', (e) => this.contextKey(e), { capture: true });
    this.applyMode();
  }

  /** The viewports the current layout shows. */
  get visibleViewports(): Viewport[] {
    return LAYOUT_VIEWS[this.skel.state.layout].map((i) => this.viewports[i]);
  }

  /** Whether the views draw drafts now (see {@link setInteracting}), for tests. */
  get interacting(): boolean {
    return this.draft;
  }

  /**
   * Set while the animator drags (pointer down on a node until up): the views then draw drafts
   * at most once a display frame, as always. With a moving part named (`content.moving`, the
   * posed figure) a draft is layered: the rest of the picture, the costume included (it keeps the
   * stored pose until the drag ends), stays on the view's canvas at full quality, drawn once when
   * the drag starts, and each move redraws only the figure — a quarter of the pixels, not
   * multisampled — on a transparent canvas over the box it spans. Without one, a draft is the
   * whole scene at a quarter of the pixels and without the costume (no lights, no shadows). When
   * it is cleared the views draw once at full quality. On SwiftShader the demo's view took 40–43
   * ms a frame at full quality, 3.4 ms as a whole-scene draft.
   */
  setInteracting(on: boolean): void {
    if (on === this.draft) return;
    this.draft = on;
    this.content.context.visible = !on || this.content.moving !== null;
    this.invalidate();
  }

  /** Schedules a render of every visible viewport on the next animation frame. */
  invalidate(): void {
    if (this.raf) return;
    this.raf = requestAnimationFrame(() => {
      this.raf = 0;
      this.render();
    });
  }

  private render(): void {
    const views = this.visibleViewports;
    if (!views.length) return;
    const doc = this.store.document;
    const sel = { points: this.skel.state.points, segments: this.skel.state.segments };
    this.content.syncGrid(doc.scene.grid, this.gizmoDragging);
    // Rebuilt only when what they show changed (hover moves re-render often).
    const shown = [doc.scene.skeleton, sel.points, sel.segments, this.content.showRest, this.tool.highlight];
    if (!this.shown || shown.some((x, i) => x !== this.shown![i])) {
      this.content.syncSkeleton(doc.scene.skeleton, sel);
      this.content.syncHighlight(doc.scene.skeleton, this.tool.highlight);
      this.shown = shown;
    }
    const gizmoOn = this.skel.state.mode === 'grid';
    for (const v of views) {
      v.setDrawingCamera(doc.scene.camera);
      this.content.syncSheet(doc, this.session.state.frame, v.showDrawing);
      // Each view shows only its own gizmo, sized for its camera.
      const helpers = views.map((o) => o.gizmo.getHelper());
      for (const [i, helper] of helpers.entries()) helper.visible = gizmoOn && views[i] === v;
      const moving = this.draft ? this.content.moving : null;
      const layer = moving && {
        moving: this.content.armature,
        points: moving.points(),
        reachPx: moving.reachPx,
        still: [doc, this.session.state.frame, ...shown, gizmoOn, this.gizmoDragging, v.showDrawing, v.kind, this.content.context.visible],
      };
      v.render((camera, rect) => this.content.fitToCamera(camera, rect.height), this.draft, layer ?? undefined);
      v.placeLabels(this.content.showRest && this.content.armature.visible ? doc.scene.skeleton.points.map((p) => p.rest) : []);
    }
    this.renders++;
  }

  /**
   * The 3D scene behind the light table's drawing: the light table's own backdrop (`base`, the
   * floor) with the construction grid and the skeleton drawn over it through the drawing camera,
   * at half the sheet's resolution like `base`. Re-rendered only when the camera, grid or
   * skeleton changed; null without WebGL.
   */
  backdrop(doc: ProjectDocument, base: CanvasImageSource | null): CanvasImageSource | null {
    if (this.paperFailed) return base;
    const { camera, skeleton, grid } = doc.scene;
    const f = this.paperFor;
    if (this.paperCanvas && f && f.camera === camera && f.skeleton === skeleton && f.grid === grid && f.base === base) return this.paperCanvas;
    const width = Math.ceil(camera.width / 2);
    const height = Math.ceil(camera.height / 2);
    try {
      if (!this.paperGl) {
        this.paperGl = new THREE.WebGLRenderer({ antialias: true, alpha: true, preserveDrawingBuffer: true });
        this.paperGl.setClearColor(0x000000, 0);
        this.paperCanvas = document.createElement('canvas');
      }
    } catch {
      this.paperFailed = true;
      return base;
    }
    const gl = this.paperGl;
    gl.setSize(width, height, false);
    this.paper.syncGrid(grid, false);
    this.paper.syncSkeleton(skeleton, { points: new Set(), segments: new Set() });
    const cam = threeCamera(camera);
    this.paper.fitToCamera(cam, height);
    gl.render(this.paper.scene, cam);
    const out = this.paperCanvas!;
    out.width = width;
    out.height = height;
    const ctx = out.getContext('2d')!;
    if (base) ctx.drawImage(base, 0, 0, width, height);
    ctx.drawImage(gl.domElement, 0, 0);
    this.paperFor = { camera, skeleton, grid, base };
    return out;
  }

  private applyLayout(): void {
    const layout = this.skel.state.layout;
    const shown = LAYOUT_VIEWS[layout].map((i) => this.viewports[i]);
    this.element.replaceChildren(...shown.map((v) => v.element));
    this.element.hidden = shown.length === 0;
    this.element.dataset.layout = layout;
    const sheet = this.sheetViewport();
    if (sheet) sheet.hidden = layout === '2' || layout === '4';
    this.invalidate();
  }

  private applyMode(): void {
    const { mode, gizmo } = this.skel.state;
    this.element.dataset.mode = mode;
    for (const v of this.viewports) {
      v.element.dataset.mode = mode;
      // Left drag orbits only in view mode; the right button always orbits, the middle pans.
      v.orbit.mouseButtons = { LEFT: mode === 'view' ? THREE.MOUSE.ROTATE : null, MIDDLE: THREE.MOUSE.PAN, RIGHT: THREE.MOUSE.ROTATE } as typeof v.orbit.mouseButtons;
      // One finger orbits only in view mode (else it is the tool's); two fingers always pinch-zoom and pan.
      v.orbit.touches = { ONE: mode === 'view' ? THREE.TOUCH.ROTATE : null, TWO: THREE.TOUCH.DOLLY_PAN } as typeof v.orbit.touches;
      if (mode === 'grid') {
        v.gizmo.attach(this.content.grid);
        v.gizmo.setMode(gizmo);
        if (!v.gizmo.getHelper().parent) this.content.scene.add(v.gizmo.getHelper());
      } else {
        v.gizmo.detach();
      }
    }
  }

  /** The gizmo drags the grid object live (a gesture preview) and commits one undo step on release. */
  private bindGizmo(v: Viewport): void {
    v.gizmo.addEventListener('dragging-changed', (e) => {
      const dragging = (e as unknown as { value: boolean }).value;
      this.gizmoDragging = dragging;
      if (dragging) this.store.beginGesture();
      else this.store.commitGesture(this.skel.state.gizmo === 'rotate' ? 'Turn grid' : 'Move grid');
    });
    v.gizmo.addEventListener('objectChange', () => {
      const g = this.content.grid;
      // Only what the handle changes, so a move never re-derives (and drifts) the rotation.
      let patch: Partial<Grid>;
      if (this.skel.state.gizmo === 'translate') patch = { origin: [round(g.position.x), round(g.position.y), round(g.position.z)] };
      else {
        const e = new THREE.Euler().setFromQuaternion(g.quaternion, 'XYZ');
        patch = { rotation: [round(e.x * DEG, 2), round(e.y * DEG, 2), round(e.z * DEG, 2)] };
      }
      this.store.preview((current, base) => {
        const r = setGrid(base, patch);
        return r.ok ? r.document : current;
      });
    });
  }

  setGrid(patch: Partial<Grid>, label: string): void {
    this.edit(label, (d) => setGrid(d, patch));
  }

  /** Applies a scene or skeleton edit as one undo step, or shows why it was refused; true when applied. */
  edit(label: string, fn: (doc: ProjectDocument) => SkeletonEditResult | SceneEditResult): boolean {
    let message: string | null = null;
    let note: string | null = null;
    this.store.apply(label, (d) => {
      const r = fn(d);
      if (r.ok) {
        note = 'note' in r && r.note ? r.note : null;
        return r.document;
      }
      message = r.message;
      return d;
    });
    if (message) this.notify(message);
    if (note) this.notify(note);
    return message === null;
  }

  private loadTemplate(t: SkeletonTemplate): void {
    const doc = this.store.document;
    if (doc.scene.skeleton.points.length && !window.confirm(`Replace the skeleton (${doc.scene.skeleton.points.length} points) with the ${t.label.toLowerCase()}? Undo brings it back.`)) return;
    const prefix = `${newId()}-`;
    const skeleton = t.build();
    if (this.edit(`Load ${t.label}`, (d) => replaceSkeleton(d, skeletonToDocument(skeleton, prefix, t.rigidGroups?.(skeleton))))) {
      this.skel.set({ points: new Set(), segments: new Set() });
      for (const v of this.viewports) v.frame(this.store.document.scene.skeleton.points.map((p) => p.rest));
    }
  }

  deleteSelection(): void {
    const { points, segments } = this.skel.state;
    if (!points.size && !segments.size) return;
    this.edit(points.size ? 'Delete points' : 'Delete segments', (d) => {
      const r = segments.size ? deleteSegments(d, segments) : ({ ok: true, document: d } as const);
      if (!r.ok || !points.size) return r;
      return deletePoints(r.document, points);
    });
    this.skel.set({ points: new Set(), segments: new Set() });
  }

  private lockSelection(): void {
    const ids = this.skel.state.points;
    if (!ids.size) return this.notify('Select the points to plane-lock.');
    this.edit('Plane-lock points', (d) => lockPoints(d, ids, gridPlane(d.scene.grid)));
  }

  private mirrorSelection(which: MirrorPlane): void {
    const ids = this.skel.state.points;
    if (!ids.size) return this.notify('Select the points to mirror.');
    const plane: Plane =
      which === 'grid' ? gridPlane(this.store.document.scene.grid) : { point: [0, 0, 0], normal: which === 'x' ? [1, 0, 0] : [0, 0, 1] };
    this.edit('Mirror points', (d) => mirrorPoints(d, ids, plane, newId));
  }

  /** Saves what a viewport sees as the drawing camera, with the panel's projection and lens. */
  useAsDrawingCamera(v: Viewport): void {
    const pose = v.pose();
    const old = this.store.document.scene.camera;
    const { projection, lensMm } = this.skel.state.camera;
    const base = { position: pose.position.map((x) => round(x)), target: pose.target.map((x) => round(x)), up: pose.up.map((x) => round(x, 6)), width: old.width, height: old.height } as Omit<DocumentCamera, 'projection' | 'fovY' | 'viewHeight'>;
    const camera: DocumentCamera =
      projection === 'perspective' ? { ...base, projection, fovY: round(lensFovY(lensMm), 3) } : { ...base, projection, viewHeight: round(pose.viewHeight) };
    // Poses are 3D: seen from a new drawing camera they no longer sit on the drawings they were
    // posed over (the demo's 0.02 px became 167), which nothing said.
    const posed = Object.values(this.store.document.scene.poses).filter((p) => p.positions && Object.keys(p.positions).length).length;
    const drawings = plural(posed, 'drawing');
    if (posed && !window.confirm(`${drawings} ${posed === 1 ? 'is' : 'are'} posed through the current drawing camera; seen from this view, their poses will no longer sit on the drawings. Make this view the drawing camera? Undo brings the old one back.`)) return;
    if (this.edit('Set drawing camera', (d) => setDrawingCamera(d, camera))) {
      this.notify(`The drawing camera now looks from this view.${posed ? ` The ${plural(posed, 'posed drawing')} no longer ${posed === 1 ? 'lines up with its pose' : 'line up with their poses'} until posed again (or Undo).` : ''}`);
    }
  }

  /** Keys that act on the 3D view under the pointer (Delete, Escape, F) before the light table sees them. */
  private contextKey(e: KeyboardEvent): void {
    if (!this.hovered || isTyping(e) || e.ctrlKey || e.metaKey || e.altKey) return;
    const { points, segments } = this.skel.state;
    if ((e.key === 'Delete' || e.key === 'Backspace') && !e.shiftKey && (points.size || segments.size)) {
      e.preventDefault();
      e.stopPropagation();
      this.deleteSelection();
    } else if (e.key === 'Escape') {
      this.skel.set({ points: new Set(), segments: new Set() });
    }
  }

  /** Frames the skeleton (or the grid) in the view under the pointer, or in every view. */
  frameViews(): void {
    const sk = this.store.document.scene.skeleton;
    const g = this.store.document.scene.grid;
    const points = sk.points.length ? sk.points.map((p) => p.rest) : [g.origin];
    for (const v of this.hovered ? [this.hovered] : this.visibleViewports) v.frame(points);
  }

  private setMode(mode: SkeletonMode): void {
    if (mode === 'grid' && this.skel.state.mode === 'grid') this.skel.set({ gizmo: this.skel.state.gizmo === 'translate' ? 'rotate' : 'translate' });
    else this.skel.set({ mode });
  }

  private buildCommands(): Command[] {
    const cycle = () => {
      const i = LAYOUT_ORDER.indexOf(this.skel.state.layout);
      this.skel.set({ layout: LAYOUT_ORDER[(i + 1) % LAYOUT_ORDER.length] });
    };
    return [
      { id: 'layout', group: 'Skeleton', label: 'Cycle the 3D views: light table, table + 3D, 2 views, 4 views', keys: ['3'], run: cycle },
      { id: 'skelView', group: 'Skeleton', label: 'View mode: drag orbits the 3D view', keys: ['Q'], run: () => this.setMode('view') },
      { id: 'skelDraw', group: 'Skeleton', label: 'Draw mode: drag grid point to grid point for a segment', keys: ['S'], run: () => this.setMode('draw') },
      { id: 'skelMove', group: 'Skeleton', label: 'Move mode: drag a node across the grid plane', keys: ['M'], run: () => this.setMode('move') },
      { id: 'skelEdit', group: 'Skeleton', label: 'Delete mode: click a node or segment to delete it', keys: ['X'], run: () => this.setMode('edit') },
      { id: 'skelGrid', group: 'Skeleton', label: 'Grid gizmo (again: switch move / turn)', keys: ['T'], run: () => this.setMode('grid') },
      { id: 'skelFrame', group: 'Skeleton', label: 'Frame the skeleton in the view under the pointer', keys: ['F'], run: () => this.frameViews() },
      { id: 'skelDelete', group: 'Skeleton', label: 'Delete the selected points / segments (pointer over a 3D view)', keys: ['Delete'], run: () => this.deleteSelection() },
    ];
  }
}
