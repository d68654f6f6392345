import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import type { DocumentCamera, PixelPoint, Ray, WorldPoint } from '@flipbook3d/core';
import type { ViewKind } from '../skeleton/SkeletonSession.ts';
import { h } from '../ui/dom.ts';
import { useShadows } from '../render/shadows.ts';
import { threeCamera } from '../view/SceneBackdrop.ts';
import type { SceneContent } from './SceneContent.ts';

/** The part of the canvas the camera's image fills, in CSS pixels from the canvas's top-left. */
export interface ImageRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

export const VIEW_LABELS: Record<ViewKind, string> = {
  drawing: 'Drawing camera',
  perspective: 'Perspective',
  front: 'Front (ortho)',
  side: 'Side (ortho)',
  top: 'Top (ortho)',
};

/**
 * A draft frame's pixel ratio, as a fraction of the full one: a quarter of the pixels. On
 * SwiftShader the demo's view (482 × 628 CSS px) drew without its costume in 13.5 ms at full size
 * multisampled, 7.5 ms at half; without multisampling 4.9 and 3.4 ms.
 */
const DRAFT_PIXEL_SCALE = 0.5;
/** Room (CSS pixels) the draft canvas keeps beyond what it covers when it is reallocated, so small moves do not reallocate it. */
const DRAFT_SLACK = 48;

/**
 * What a draft frame redraws (see {@link Viewport.render}): the moving part of the scene, the
 * world points it spans and how far (CSS pixels) it is drawn beyond them, and the identities of
 * what the rest of the picture shows — when one of those (or the camera, or the view's size)
 * changes, the rest is drawn again.
 */
export interface DraftLayer {
  moving: THREE.Object3D;
  points: readonly WorldPoint[];
  reachPx: number;
  still: readonly unknown[];
}

const SIZE = new THREE.Vector2();
const PROJECTED = new THREE.Vector3();

/** Where each fixed orthographic view looks from, relative to its target. */
const ORTHO_FROM: Record<'front' | 'side' | 'top', [number, number, number]> = { front: [0, 0, 10], side: [10, 0, 0], top: [0, 10, 0] };

/**
 * One 3D viewport: its own canvas, renderer and camera. A `perspective` view orbits (drag),
 * pans and zooms (wheel, pinch) around a target; the fixed orthographic views pan and zoom; the
 * `drawing` view looks exactly through the document's drawing camera, letterboxed to the sheet's
 * shape. Each viewport also has its own grid gizmo, since a gizmo sizes itself to one camera.
 */
export class Viewport {
  readonly element: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  readonly orbit: OrbitControls;
  readonly gizmo: TransformControls;
  kind: ViewKind;
  /** Show the current frame's drawing on its sheet in this view. */
  showDrawing: boolean;
  private renderer: THREE.WebGLRenderer | null = null;
  /**
   * Draws the drafts: a second context, not multisampled (a context fixes that when it is made),
   * on a canvas over the first and shown only while a draft is on screen. Undefined until the
   * first draft; null when no second context could be had (the drafts then use the first).
   */
  private drafts: THREE.WebGLRenderer | null | undefined;
  readonly draftCanvas = h('canvas', { class: 'view3d-canvas view3d-draft', hidden: true });
  /** What the view's own canvas shows under a layered draft (null when it shows a whole frame). */
  private backdropFor: unknown[] | null = null;
  /** Where the layered draft canvas's top-left corner is in the view (CSS pixels). */
  private draftAt: [number, number] = [0, 0];
  /** How the last frame was drawn (null before the first), for tests. */
  lastQuality: 'full' | 'draft' | null = null;
  /** Whether this view's renderer draws shadow maps (null before its first render), for tests. */
  get shadowMaps(): boolean | null {
    return this.renderer ? this.renderer.shadowMap.enabled : null;
  }
  private perspective = new THREE.PerspectiveCamera(40, 1, 0.01, 500);
  private ortho = new THREE.OrthographicCamera(-1, 1, 1, -1, -100, 100);
  private drawingCamera: THREE.Camera = new THREE.PerspectiveCamera();
  private drawingFor: DocumentCamera | null = null;
  private sheetAspect = 16 / 9;
  readonly select: HTMLSelectElement;
  /** Point numbers (as in the skeleton panel's list), drawn beside each node. */
  private labels = h('div', { class: 'view3d-labels', 'aria-hidden': 'true' });
  readonly drawingToggle: HTMLInputElement;
  /** Set when WebGL could not start: the viewport then shows a message instead. */
  failed = false;

  constructor(
    private content: SceneContent,
    kind: ViewKind,
    private onChange: () => void,
    actions: { useAsDrawingCamera: (v: Viewport) => void },
  ) {
    this.kind = kind;
    this.showDrawing = kind === 'drawing';
    this.canvas = h('canvas', { class: 'view3d-canvas' });
    this.select = h(
      'select',
      { class: 'view3d-kind', title: 'Camera of this view', onchange: () => this.setKind(this.select.value as ViewKind) },
      ...(Object.keys(VIEW_LABELS) as ViewKind[]).map((k) => h('option', { value: k }, VIEW_LABELS[k])),
    );
    this.select.value = kind;
    this.drawingToggle = h('input', { type: 'checkbox', checked: this.showDrawing, onchange: () => { this.showDrawing = this.drawingToggle.checked; onChange(); } });
    const useButton = h('button', { class: 'small', title: 'Make what this view sees the drawing camera (lens from the Camera panel)', onclick: () => actions.useAsDrawingCamera(this) }, 'Use as drawing camera');
    this.element = h(
      'div',
      { class: 'viewport view3d', dataset: { viewport: '3d' } },
      this.canvas,
      this.draftCanvas,
      this.labels,
      h('div', { class: 'view3d-bar' }, this.select, h('label', { class: 'view3d-check', title: 'Show the current drawing in the drawing camera' }, this.drawingToggle, 'Drawing'), useButton),
    );

    this.perspective.position.set(3.2, 2.2, 4.2);
    this.orbit = new OrbitControls(this.perspective, this.canvas);
    this.orbit.target.set(0, 1, 0);
    this.orbit.enableDamping = false;
    this.orbit.addEventListener('change', () => onChange());
    this.gizmo = new TransformControls(this.perspective, this.canvas);
    this.gizmo.setSize(0.9);
    this.gizmo.addEventListener('dragging-changed', (e) => {
      this.orbit.enabled = !(e as unknown as { value: boolean }).value;
    });
    this.gizmo.addEventListener('change', () => onChange());
    this.setKind(kind);
    new ResizeObserver(() => onChange()).observe(this.element);
  }

  /** Switches this view's camera. */
  setKind(kind: ViewKind): void {
    this.kind = kind;
    this.select.value = kind;
    const cam = this.camera();
    this.orbit.object = cam;
    this.gizmo.camera = cam;
    this.orbit.enabled = kind !== 'drawing';
    this.orbit.enableRotate = kind === 'perspective';
    this.ortho.zoom = 1;
    this.placeOrtho();
    this.onChange();
  }

  /** Puts the fixed orthographic camera on its axis, looking at the orbit target. */
  private placeOrtho(): void {
    const kind = this.kind;
    if (kind !== 'front' && kind !== 'side' && kind !== 'top') return;
    const t = this.orbit.target;
    this.ortho.position.set(t.x + ORTHO_FROM[kind][0], t.y + ORTHO_FROM[kind][1], t.z + ORTHO_FROM[kind][2]);
    this.ortho.up.set(0, kind === 'top' ? 0 : 1, kind === 'top' ? -1 : 0);
    this.ortho.lookAt(t);
    this.ortho.updateProjectionMatrix();
  }

  /** The camera this view renders with now. */
  camera(): THREE.Camera {
    if (this.kind === 'drawing') return this.drawingCamera;
    return this.kind === 'perspective' ? this.perspective : this.ortho;
  }

  /** Follows the document's drawing camera (used by the `drawing` view). */
  setDrawingCamera(camera: DocumentCamera): void {
    if (camera === this.drawingFor) return;
    this.drawingFor = camera;
    this.sheetAspect = camera.width / camera.height;
    this.drawingCamera = threeCamera(camera);
    if (this.kind === 'drawing') {
      this.orbit.object = this.drawingCamera;
      this.gizmo.camera = this.drawingCamera;
    }
  }

  /** The canvas area the image fills: all of it, or the sheet-shaped letterbox for the drawing camera. */
  imageRect(): ImageRect {
    const w = this.canvas.clientWidth || 1;
    const hgt = this.canvas.clientHeight || 1;
    if (this.kind !== 'drawing') return { x: 0, y: 0, width: w, height: hgt };
    const width = Math.min(w, hgt * this.sheetAspect);
    const height = width / this.sheetAspect;
    return { x: (w - width) / 2, y: (hgt - height) / 2, width, height };
  }

  /** Keeps the cameras' aspect and the ortho frustum in step with the image rectangle. */
  private fitCameras(rect: ImageRect): void {
    const aspect = rect.width / rect.height;
    if (this.perspective.aspect !== aspect) {
      this.perspective.aspect = aspect;
      this.perspective.updateProjectionMatrix();
    }
    // The ortho views show 3 m of height at zoom 1.
    const half = 1.5;
    if (this.ortho.right !== half * aspect || this.ortho.top !== half) {
      Object.assign(this.ortho, { left: -half * aspect, right: half * aspect, top: half, bottom: -half });
      this.ortho.updateProjectionMatrix();
    }
  }

  /**
   * Renders the shared scene through this view's camera; `prepare` runs once the camera fits the
   * image. A `draft` frame (while a drag is under way) is drawn without multisampling into a
   * drawing buffer with a quarter of the pixels, which the browser stretches over the canvas.
   *
   * With a `layer`, a draft is drawn in two layers instead: the view's own canvas keeps the rest
   * of the picture at full quality — the costume included — drawn once without the moving part
   * (again only when what it shows changes), and each draft draws just the moving part on the
   * transparent draft canvas, which covers only the box the moving part spans on screen. The
   * browser composites the two. Each draft then costs the moving part's few draw calls in a
   * small buffer, and the browser copies and composites only that box.
   */
  render(prepare: (camera: THREE.Camera, rect: ImageRect) => void, draft = false, layer?: DraftLayer): void {
    if (this.failed) return;
    try {
      if (!this.renderer) {
        // Multisampled (the drafts have their own context without: a multisampled render target
        // here instead cost 167 ms a frame on SwiftShader against 43 ms). Not preserved: nothing
        // reads these canvases back (screenshots come from the compositor), and preserving costs a copy.
        this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true });
        this.renderer.setScissorTest(true);
        // The shot's shadows, cast once the costume layer's lights do (the Shadows switch).
        useShadows(this.renderer);
      }
    } catch {
      this.failed = true;
      this.element.append(h('div', { class: 'view3d-failed' }, 'WebGL is not available in this browser, so the 3D views cannot be shown.'));
      return;
    }
    const w = this.canvas.clientWidth;
    const hgt = this.canvas.clientHeight;
    if (draft && layer && this.draftRenderer() !== this.renderer) {
      if (w > 0 && hgt > 0) this.renderLayered(prepare, layer, w, hgt);
      return;
    }
    this.backdropFor = null;
    const r = draft ? this.draftRenderer() : this.renderer;
    this.setDraftShown(r !== this.renderer);
    if (w === 0 || hgt === 0) return;
    this.placeDraft(0, 0, w, hgt);
    const ratio = Math.min(2, window.devicePixelRatio || 1) * (draft ? DRAFT_PIXEL_SCALE : 1);
    if (r.getPixelRatio() !== ratio) r.setPixelRatio(ratio);
    // Only on a change: setting a canvas's size, even to the size it has, resets its drawing
    // buffer and makes the browser repaint the element.
    const size = r.getSize(SIZE);
    if (size.x !== w || size.y !== hgt) r.setSize(w, hgt, false);
    this.lastQuality = draft ? 'draft' : 'full';
    const rect = this.imageRect();
    this.fitCameras(rect);
    r.setScissor(0, 0, w, hgt);
    r.setViewport(0, 0, w, hgt);
    r.setClearColor(0x0e0f12);
    r.clear();
    // WebGL's viewport origin is bottom-left.
    const y = hgt - rect.y - rect.height;
    r.setScissor(rect.x, y, rect.width, rect.height);
    r.setViewport(rect.x, y, rect.width, rect.height);
    // The gizmo picks in the letterboxed image, like the tool (WebGL-style origin at the bottom-left).
    (this.gizmo as unknown as { viewport: THREE.Vector4 | null }).viewport = this.kind === 'drawing' ? new THREE.Vector4(rect.x, y, rect.width, rect.height) : null;
    prepare(this.camera(), rect);
    r.render(this.content.scene, this.camera());
  }

  private setDraftShown(on: boolean): void {
    if (this.draftCanvas.hidden === on) this.draftCanvas.hidden = !on;
  }

  /** Puts the draft canvas over the view's CSS pixels [x, x + w] × [y, y + h] (moved by a transform, sized only on a change). */
  private placeDraft(x: number, y: number, w: number, h: number): void {
    const st = this.draftCanvas.style;
    const transform = `translate(${x}px, ${y}px)`;
    if (st.transform !== transform) st.transform = transform;
    if (st.width !== `${w}px`) st.width = `${w}px`;
    if (st.height !== `${h}px`) st.height = `${h}px`;
  }

  /** A layered draft (see {@link render}): the backdrop on the view's canvas when it changed, then the moving part on the draft canvas over its box. */
  private renderLayered(prepare: (camera: THREE.Camera, rect: ImageRect) => void, layer: DraftLayer, w: number, hgt: number): void {
    const rect = this.imageRect();
    this.fitCameras(rect);
    const camera = this.camera();
    camera.updateMatrixWorld();
    const still = [...layer.still, w, hgt, ...camera.matrixWorld.elements, ...(camera as THREE.PerspectiveCamera).projectionMatrix.elements];
    const backdrop = this.backdropFor;
    if (!this.backdropFor || still.length !== this.backdropFor.length || still.some((x, i) => x !== this.backdropFor![i])) {
      const shown = layer.moving.visible;
      layer.moving.visible = false;
      this.render(prepare, false);
      layer.moving.visible = shown;
      this.backdropFor = still;
    }
    // The box the moving part spans, in the view's CSS pixels, within the camera's image.
    let minX = Infinity;
    let minY = Infinity;
    let maxX = -Infinity;
    let maxY = -Infinity;
    for (const p of layer.points) {
      const v = PROJECTED.set(p[0], p[1], p[2]).project(camera);
      if (v.z < -1 || v.z > 1) continue;
      const x = rect.x + ((v.x + 1) / 2) * rect.width;
      const y = rect.y + ((1 - v.y) / 2) * rect.height;
      minX = Math.min(minX, x);
      minY = Math.min(minY, y);
      maxX = Math.max(maxX, x);
      maxY = Math.max(maxY, y);
    }
    const x0 = Math.max(rect.x, Math.floor(minX - layer.reachPx));
    const y0 = Math.max(rect.y, Math.floor(minY - layer.reachPx));
    const bw = Math.min(rect.x + rect.width, Math.ceil(maxX + layer.reachPx)) - x0;
    const bh = Math.min(rect.y + rect.height, Math.ceil(maxY + layer.reachPx)) - y0;
    this.lastQuality = 'draft';
    if (!(bw > 0 && bh > 0)) {
      this.setDraftShown(false);
      return;
    }
    const r = this.drafts!;
    const ratio = Math.min(2, window.devicePixelRatio || 1) * DRAFT_PIXEL_SCALE;
    if (r.getPixelRatio() !== ratio) r.setPixelRatio(ratio);
    // The buffer grows to the box, or shrinks to under half its area, with a margin each way.
    const size = r.getSize(SIZE);
    const resized = size.x < bw || size.y < bh || size.x * size.y > 2 * (bw + DRAFT_SLACK) * (bh + DRAFT_SLACK) || this.backdropFor !== backdrop;
    if (resized) r.setSize(Math.min(rect.width, bw + DRAFT_SLACK), Math.min(rect.height, bh + DRAFT_SLACK), false);
    const { x: cw, y: ch } = r.getSize(SIZE);
    let [x, y] = this.draftAt;
    // Left where it is while the box stays on it (a move then changes only its pixels); else
    // centred on the box, inside the image, so what it covers is all picture.
    if (resized || x0 < x || y0 < y || x0 + bw > x + cw || y0 + bh > y + ch) {
      x = Math.max(rect.x, Math.min(Math.round(x0 - (cw - bw) / 2), rect.x + rect.width - cw));
      y = Math.max(rect.y, Math.min(Math.round(y0 - (ch - bh) / 2), rect.y + rect.height - ch));
      this.draftAt = [x, y];
    }
    this.placeDraft(x, y, cw, ch);
    this.setDraftShown(true);
    r.setScissor(0, 0, cw, ch);
    r.setViewport(0, 0, cw, ch);
    r.setClearColor(0x000000, 0);
    r.clear();
    const cam = camera as THREE.PerspectiveCamera | THREE.OrthographicCamera;
    prepare(cam, rect);
    // The camera's image cut down to the box the canvas covers.
    cam.setViewOffset(rect.width, rect.height, x - rect.x, y - rect.y, cw, ch);
    try {
      r.render(layer.moving, cam);
    } finally {
      cam.clearViewOffset();
    }
  }

  /** The drafts' renderer, made on the first draft; the full one when a second context cannot be had. */
  private draftRenderer(): THREE.WebGLRenderer {
    if (this.drafts === undefined) {
      try {
        // With alpha: a layered draft shows the view's own canvas around and under the moving part.
        this.drafts = new THREE.WebGLRenderer({ canvas: this.draftCanvas, alpha: true });
        this.drafts.setScissorTest(true);
      } catch {
        this.drafts = null;
      }
    }
    return this.drafts ?? this.renderer!;
  }

  /** Places the number labels: `points[i]` gets the label `i + 1`; points behind the camera get none. */
  placeLabels(points: readonly WorldPoint[]): void {
    const box = this.element.getBoundingClientRect();
    while (this.labels.children.length > points.length) this.labels.lastElementChild!.remove();
    while (this.labels.children.length < points.length) this.labels.append(h('span', {}, String(this.labels.children.length + 1)));
    points.forEach((p, i) => {
      const el = this.labels.children[i] as HTMLElement;
      const at = this.project(p);
      el.hidden = !at;
      if (at) el.style.transform = `translate(${Math.round(at.pixel[0] - box.left + 7)}px, ${Math.round(at.pixel[1] - box.top - 16)}px)`;
    });
  }

  /** The viewing ray through a client (page) position, in world space. */
  rayAt(clientX: number, clientY: number): Ray {
    const ndc = this.toNdc(clientX, clientY);
    const cam = this.camera() as THREE.PerspectiveCamera | THREE.OrthographicCamera;
    cam.updateMatrixWorld();
    const near = new THREE.Vector3(ndc.x, ndc.y, -1).unproject(cam);
    const far = new THREE.Vector3(ndc.x, ndc.y, 1).unproject(cam);
    const dir = far.sub(near).normalize();
    const origin = cam instanceof THREE.OrthographicCamera ? near : cam.position.clone();
    return { origin: origin.toArray() as WorldPoint, direction: dir.toArray() as WorldPoint };
  }

  /** Client (page) position of a world point, and its depth from the camera; null when behind it. */
  project(p: WorldPoint): { pixel: PixelPoint; depth: number } | null {
    const cam = this.camera();
    cam.updateMatrixWorld();
    const v = new THREE.Vector3(...p);
    const depth = v.clone().applyMatrix4(cam.matrixWorldInverse).z * -1;
    if ((cam as THREE.PerspectiveCamera).isPerspectiveCamera && depth <= 0) return null;
    v.project(cam);
    const r = this.canvas.getBoundingClientRect();
    const rect = this.imageRect();
    return { pixel: [r.left + rect.x + ((v.x + 1) / 2) * rect.width, r.top + rect.y + ((1 - v.y) / 2) * rect.height], depth };
  }

  private toNdc(clientX: number, clientY: number): { x: number; y: number } {
    const r = this.canvas.getBoundingClientRect();
    const rect = this.imageRect();
    return { x: ((clientX - r.left - rect.x) / rect.width) * 2 - 1, y: 1 - ((clientY - r.top - rect.y) / rect.height) * 2 };
  }

  /** Frames the view on a box around `points`: its centre becomes the orbit target, the box fills the view. */
  frame(points: WorldPoint[]): void {
    if (!points.length) return;
    const box = new THREE.Box3().setFromPoints(points.map((p) => new THREE.Vector3(...p)));
    const centre = box.getCenter(new THREE.Vector3());
    const size = Math.max(0.5, box.getSize(new THREE.Vector3()).length());
    const dir = this.perspective.position.clone().sub(this.orbit.target).normalize();
    this.orbit.target.copy(centre);
    this.perspective.position.copy(centre).addScaledVector(dir, size * 1.6);
    this.ortho.zoom = 3 / size;
    this.placeOrtho();
    this.orbit.update();
    this.onChange();
  }

  /** Camera position, orbit target and true up vector of the current view (for saving it as the drawing camera). */
  pose(): { position: WorldPoint; target: WorldPoint; up: WorldPoint; fovY: number; viewHeight: number } {
    const cam = this.camera() as THREE.PerspectiveCamera | THREE.OrthographicCamera;
    cam.updateMatrixWorld();
    const up = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 1).normalize();
    const position = cam.position.clone();
    const target = this.kind === 'drawing' && this.drawingFor ? new THREE.Vector3(...this.drawingFor.target) : this.orbit.target.clone();
    const d = position.distanceTo(target);
    let fovY = 40;
    let viewHeight = 3;
    if (cam instanceof THREE.PerspectiveCamera) {
      fovY = cam.fov;
      viewHeight = 2 * d * Math.tan((cam.fov / 2) * (Math.PI / 180));
    } else {
      viewHeight = (cam.top - cam.bottom) / cam.zoom;
    }
    return { position: position.toArray() as WorldPoint, target: target.toArray() as WorldPoint, up: up.toArray() as WorldPoint, fovY, viewHeight };
  }

  dispose(): void {
    this.orbit.dispose();
    this.gizmo.dispose();
    this.renderer?.dispose();
    this.drafts?.dispose();
  }
}
