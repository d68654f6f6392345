import {
  deletePoints,
  deleteSegments,
  drawSegment,
  gridFrame,
  movePoint,
  pickGrid,
  planeDistance,
  pointGravity,
  type DocumentSkeleton,
  type Grid,
  type PixelPoint,
  type ProjectDocument,
  type SegmentEnd,
  type SkeletonEditResult,
  type WorldPoint,
} from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import { newId } from '../state/newId.ts';
import type { SkeletonSession } from '../skeleton/SkeletonSession.ts';
import { NO_HIGHLIGHT, type Highlight } from './SceneContent.ts';
import type { Viewport } from './Viewport.ts';

/** How near (CSS pixels) the cursor must come to a node for the rubber band to lock onto it. */
export const GRAVITY_PX = 14;
/** How near (CSS pixels) the cursor must come to a segment to pick it in edit mode. */
const SEGMENT_PICK_PX = 7;
/** A press that moves less than this (CSS pixels) is a click, not a drag. */
const CLICK_PX = 4;

type Drag =
  | { kind: 'draw'; pointerId: number; from: SegmentEnd; fromAt: WorldPoint; to: SegmentEnd | null; toAt: WorldPoint | null }
  | { kind: 'move'; pointerId: number; point: string; grid: Grid; x: number; y: number; moved: boolean; refused: string | null };

/** Distance from `p` to the segment `a`-`b` in the plane. */
function distanceToSegment(p: PixelPoint, a: PixelPoint, b: PixelPoint): number {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  const l2 = dx * dx + dy * dy;
  const t = l2 > 0 ? Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2)) : 0;
  return Math.hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

/**
 * The skeleton modes' pointer handling in a 3D viewport: draw (drag from grid point to grid
 * point to make a segment, the rubber band locking onto nearby nodes by point gravity), move
 * (drag a node across the grid's plane, or the plane parallel to it through the node), edit
 * (click a node or segment to delete it) and, in every mode but view, click to select. Left
 * button, pen or one finger only: other buttons and gestures go on to the orbit controls.
 * Every edit goes through the store, so it is undoable, and refused edits leave a message.
 */
export class SkeletonTool {
  private drag: Drag | null = null;
  /** Fingers down on the views: a second one turns the gesture into a pinch for the orbit controls. */
  private touches = new Set<number>();
  highlight: Highlight = NO_HIGHLIGHT;

  constructor(
    private store: DocumentStore,
    private skel: SkeletonSession,
    private notify: (message: string) => void,
    private redraw: () => void,
    private edit: (label: string, fn: (doc: ProjectDocument) => SkeletonEditResult) => boolean,
  ) {}

  /** Binds the tool to a viewport; its listeners run before the orbit controls' own. */
  attach(view: Viewport): void {
    const el = view.element;
    el.addEventListener('pointerdown', (e) => this.down(view, e), { capture: true });
    el.addEventListener('pointermove', (e) => this.moveEvent(view, e), { capture: true });
    el.addEventListener('pointerup', (e) => this.up(view, e), { capture: true });
    el.addEventListener('pointercancel', (e) => {
      this.touches.delete(e.pointerId);
      this.cancel();
    });
    el.addEventListener('pointerleave', () => {
      if (!this.drag) this.setHighlight(NO_HIGHLIGHT);
    });
    el.addEventListener('contextmenu', (e) => e.preventDefault());
  }

  private get skeleton(): DocumentSkeleton {
    return this.store.document.scene.skeleton;
  }

  /** The node within gravity range of the cursor in this view, if any. */
  nodeAt(view: Viewport, x: number, y: number, exclude: ReadonlySet<string> = new Set()): string | null {
    const pts = this.skeleton.points;
    const screen = pts.map((p) => view.project(p.rest) ?? { pixel: null });
    const skip = new Set(pts.flatMap((p, i) => (exclude.has(p.id) ? [i] : [])));
    const i = pointGravity(screen, [x, y], GRAVITY_PX, skip);
    return i === null ? null : pts[i].id;
  }

  /** The segment drawn nearest the cursor within a few pixels, if any. */
  segmentAt(view: Viewport, x: number, y: number): string | null {
    const at = new Map(this.skeleton.points.map((p) => [p.id, view.project(p.rest)?.pixel ?? null]));
    let best: string | null = null;
    let bestD = SEGMENT_PICK_PX;
    for (const s of this.skeleton.segments) {
      const a = at.get(s.a);
      const b = at.get(s.b);
      if (!a || !b) continue;
      const d = distanceToSegment([x, y], a, b);
      if (d <= bestD) {
        best = s.id;
        bestD = d;
      }
    }
    return best;
  }

  /** The snapped grid point under the cursor, or null off the grid. */
  gridPointAt(view: Viewport, x: number, y: number, grid: Grid = this.store.document.scene.grid): WorldPoint | null {
    const hit = pickGrid(grid, view.rayAt(x, y));
    return hit.ok ? hit.point : null;
  }

  private isToolPointer(view: Viewport, e: PointerEvent): boolean {
    // Presses on the view's own controls (camera menu, buttons) are theirs, not the tool's.
    return e.target === view.canvas && e.button === 0 && !e.altKey && this.skel.state.mode !== 'view' && this.skel.state.mode !== 'grid';
  }

  private down(view: Viewport, e: PointerEvent): void {
    if (!this.isToolPointer(view, e)) return;
    if (e.pointerType === 'touch') {
      // Touches always reach the orbit controls too (they do nothing for one finger outside view
      // mode), so a second finger pinches and pans; it also ends the one-finger tool gesture.
      this.touches.add(e.pointerId);
      if (this.touches.size > 1) {
        this.cancel();
        return;
      }
    } else {
      // The tool owns this press: the orbit controls must not start rotating.
      e.stopPropagation();
    }
    e.preventDefault();
    (e.target as Element).setPointerCapture?.(e.pointerId);
    const mode = this.skel.state.mode;
    if (mode === 'draw') {
      const node = this.nodeAt(view, e.clientX, e.clientY);
      const at = node ? this.skeleton.points.find((p) => p.id === node)!.rest : this.gridPointAt(view, e.clientX, e.clientY);
      if (!at) {
        this.notify('Start a segment on the grid or on a node.');
        return;
      }
      const from: SegmentEnd = node ? { point: node } : { at, id: newId() };
      this.drag = { kind: 'draw', pointerId: e.pointerId, from, fromAt: at, to: null, toAt: null };
      this.setHighlight({ ...NO_HIGHLIGHT, hoverPoint: node, cursor: at });
    } else if (mode === 'move') {
      const node = this.nodeAt(view, e.clientX, e.clientY);
      if (!node) {
        this.select(view, e);
        return;
      }
      // Drag across the grid's plane when the node is on it, else across the parallel plane through the node.
      const grid = this.store.document.scene.grid;
      const f = gridFrame(grid);
      const rest = this.skeleton.points.find((p) => p.id === node)!.rest;
      const off = planeDistance({ point: grid.origin, normal: f.normal }, rest);
      const shifted: Grid = Math.abs(off) < 1e-6 ? grid : { ...grid, origin: [grid.origin[0] + f.normal[0] * off, grid.origin[1] + f.normal[1] * off, grid.origin[2] + f.normal[2] * off] };
      this.store.beginGesture();
      this.drag = { kind: 'move', pointerId: e.pointerId, point: node, grid: shifted, x: e.clientX, y: e.clientY, moved: false, refused: null };
      this.setHighlight({ ...NO_HIGHLIGHT, hoverPoint: node });
    } else if (mode === 'edit') {
      const node = this.nodeAt(view, e.clientX, e.clientY);
      const seg = node ? null : this.segmentAt(view, e.clientX, e.clientY);
      if (node) this.edit('Delete point', (d) => deletePoints(d, new Set([node])));
      else if (seg) this.edit('Delete segment', (d) => deleteSegments(d, new Set([seg])));
      this.hover(view, e.clientX, e.clientY);
    }
  }

  private moveEvent(view: Viewport, e: PointerEvent): void {
    const d = this.drag;
    if (!d) {
      if (e.buttons === 0 || e.pointerType === 'pen') this.hover(view, e.clientX, e.clientY);
      return;
    }
    if (e.pointerId !== d.pointerId) return;
    if (e.pointerType !== 'touch') e.stopPropagation();
    if (d.kind === 'draw') {
      const exclude = new Set('point' in d.from ? [d.from.point] : []);
      const node = this.nodeAt(view, e.clientX, e.clientY, exclude);
      const at = node ? this.skeleton.points.find((p) => p.id === node)!.rest : this.gridPointAt(view, e.clientX, e.clientY);
      d.to = node ? { point: node } : at ? { at, id: newId() } : null;
      d.toAt = at;
      this.setHighlight({ ...NO_HIGHLIGHT, hoverPoint: node, cursor: at, band: at ? [d.fromAt, at] : null });
    } else {
      if (Math.hypot(e.clientX - d.x, e.clientY - d.y) >= CLICK_PX) d.moved = true;
      if (!d.moved) return;
      const at = this.gridPointAt(view, e.clientX, e.clientY, d.grid);
      if (!at) return;
      let refused: string | null = null;
      this.store.preview((current, base) => {
        const r = movePoint(base, d.point, at);
        if (r.ok) return r.document;
        refused = r.message;
        return current;
      });
      d.refused = refused;
      this.setHighlight({ ...NO_HIGHLIGHT, hoverPoint: d.point });
    }
  }

  private up(view: Viewport, e: PointerEvent): void {
    this.touches.delete(e.pointerId);
    const d = this.drag;
    if (!d || e.pointerId !== d.pointerId) return;
    if (e.pointerType !== 'touch') e.stopPropagation();
    this.drag = null;
    if (d.kind === 'draw') {
      const to = d.to;
      // Releasing where the press began is a click, not a zero-length segment.
      if (!to || !d.toAt || d.toAt.every((v, i) => v === d.fromAt[i])) {
        // A click on a node selects it; a click on bare grid does nothing.
        if ('point' in d.from) this.skel.set({ points: new Set([d.from.point]), segments: new Set() });
      } else this.edit('Draw segment', (doc) => drawSegment(doc, d.from, to, newId()));
    } else {
      if (!d.moved) {
        this.store.cancelGesture();
        this.skel.set({ points: new Set([d.point]), segments: new Set() });
      } else {
        this.store.commitGesture('Move point');
        if (d.refused) this.notify(d.refused);
      }
    }
    this.hover(view, e.clientX, e.clientY);
  }

  private cancel(): void {
    if (this.drag?.kind === 'move') this.store.cancelGesture();
    this.drag = null;
    this.setHighlight(NO_HIGHLIGHT);
  }

  /** A click with no node under it selects the segment under it, or clears the selection. */
  private select(view: Viewport, e: PointerEvent): void {
    const seg = this.segmentAt(view, e.clientX, e.clientY);
    this.skel.set({ points: new Set(), segments: seg ? new Set([seg]) : new Set() });
  }

  private hover(view: Viewport, x: number, y: number): void {
    const mode = this.skel.state.mode;
    if (mode === 'view' || mode === 'grid') return this.setHighlight(NO_HIGHLIGHT);
    const node = this.nodeAt(view, x, y);
    const seg = !node && mode === 'edit' ? this.segmentAt(view, x, y) : null;
    const cursor = mode === 'draw' && !node ? this.gridPointAt(view, x, y) : null;
    this.setHighlight({ ...NO_HIGHLIGHT, hoverPoint: node, hoverSegment: seg, removing: mode === 'edit', cursor });
  }

  /** Highlights a point or segment from outside the views (the panel's list under the pointer). */
  showHover(point: string | null, segment: string | null): void {
    if (!this.drag) this.setHighlight({ ...NO_HIGHLIGHT, hoverPoint: point, hoverSegment: segment });
  }

  private setHighlight(h: Highlight): void {
    this.highlight = h;
    this.redraw();
  }
}
