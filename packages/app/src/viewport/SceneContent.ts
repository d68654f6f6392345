import * as THREE from 'three';
import type { DocumentCamera, DocumentSkeleton, Frame, Grid, ProjectDocument, WorldPoint } from '@flipbook3d/core';
import { fillStrokes } from '../view/strokePaths.ts';

const DEG = Math.PI / 180;

/** Colours of the skeleton, chosen to read on the dark viewport background and in screenshots. */
export const SKELETON_COLOURS: Palette = {
  point: 0xffa24c,
  segment: 0xf2f2f2,
  selected: 0x4c8dff,
  hover: 0xffe14c,
  remove: 0xff4c4c,
  locked: 0x3fd08a,
  band: 0xffe14c,
  grid: 0x5d7fa8,
  gridEdge: 0x9cc0ea,
};

/** The same roles in colours that read on the light table's white paper, under the pencil lines. */
export const PAPER_COLOURS: Palette = {
  point: 0xe58a3a,
  segment: 0x8d9bb8,
  selected: 0x4c8dff,
  hover: 0xd8b400,
  remove: 0xff4c4c,
  locked: 0x2fae6f,
  band: 0xd8b400,
  grid: 0xc9d6e6,
  gridEdge: 0xa9bfd9,
};

/** Colours by role. */
export interface Palette {
  point: number;
  segment: number;
  selected: number;
  hover: number;
  remove: number;
  locked: number;
  band: number;
  grid: number;
  gridEdge: number;
}

/** What the pointer is over or dragging, drawn on top of the skeleton. */
export interface Highlight {
  hoverPoint: string | null;
  hoverSegment: string | null;
  /** The hover means "this will be deleted" (edit mode). */
  removing: boolean;
  /** The snapped grid point under the cursor (draw mode). */
  cursor: WorldPoint | null;
  /** The rubber-band segment being drawn. */
  band: [WorldPoint, WorldPoint] | null;
}

export const NO_HIGHLIGHT: Highlight = { hoverPoint: null, hoverSegment: null, removing: false, cursor: null, band: null };

/** Sets a three.js object's placement to the grid's origin and Euler XYZ rotation (degrees). */
export function placeGrid(object: THREE.Object3D, grid: Grid): void {
  object.position.set(...grid.origin);
  object.rotation.set(grid.rotation[0] * DEG, grid.rotation[1] * DEG, grid.rotation[2] * DEG, 'XYZ');
  object.updateMatrixWorld();
}

function gridLines(grid: Grid, colours: Palette): THREE.Group {
  const group = new THREE.Group();
  const inner: number[] = [];
  const hw = grid.width / 2;
  const hh = grid.height / 2;
  for (let k = 1; k < grid.divisions; k++) {
    const u = -hw + (k * grid.width) / grid.divisions;
    const v = -hh + (k * grid.height) / grid.divisions;
    inner.push(u, -hh, 0, u, hh, 0, -hw, v, 0, hw, v, 0);
  }
  const lines = new THREE.BufferGeometry();
  lines.setAttribute('position', new THREE.Float32BufferAttribute(inner, 3));
  group.add(new THREE.LineSegments(lines, new THREE.LineBasicMaterial({ color: colours.grid, transparent: true, opacity: 0.7 })));
  const edge = new THREE.BufferGeometry().setFromPoints([
    new THREE.Vector3(-hw, -hh, 0), new THREE.Vector3(hw, -hh, 0), new THREE.Vector3(hw, hh, 0), new THREE.Vector3(-hw, hh, 0), new THREE.Vector3(-hw, -hh, 0),
  ]);
  group.add(new THREE.Line(edge, new THREE.LineBasicMaterial({ color: colours.gridEdge })));
  const fill = new THREE.Mesh(
    new THREE.PlaneGeometry(grid.width, grid.height),
    new THREE.MeshBasicMaterial({ color: colours.grid, transparent: true, opacity: 0.08, side: THREE.DoubleSide, depthWrite: false }),
  );
  group.add(fill);
  return group;
}

function floor(): THREE.Group {
  const g = new THREE.Group();
  const grid = new THREE.GridHelper(10, 10, 0x3a4250, 0x2a3038);
  g.add(grid, new THREE.AxesHelper(0.5));
  return g;
}

const UP = new THREE.Vector3(0, 1, 0);

/**
 * A cylinder from `a` to `b` (a visible segment: WebGL lines are one pixel wide), `px` screen
 * pixels thick whatever the zoom: {@link SceneContent.fitToCamera} scales its radius per view.
 */
function rod(a: WorldPoint, b: WorldPoint, px: number, material: THREE.Material): THREE.Mesh {
  const va = new THREE.Vector3(...a);
  const vb = new THREE.Vector3(...b);
  const d = vb.clone().sub(va);
  const mesh = new THREE.Mesh(new THREE.CylinderGeometry(1, 1, Math.max(d.length(), 1e-6), 8, 1), material);
  mesh.position.copy(va).addScaledVector(d, 0.5);
  if (d.lengthSq() > 0) mesh.quaternion.setFromUnitVectors(UP, d.normalize());
  mesh.userData.px = px;
  mesh.userData.rod = true;
  return mesh;
}

/** A ball `px` screen pixels in radius at `p` (scaled per view like {@link rod}). */
function ball(p: WorldPoint, px: number, material: THREE.Material): THREE.Mesh {
  const mesh = new THREE.Mesh(SPHERE, material);
  mesh.position.set(...p);
  mesh.userData.px = px;
  return mesh;
}

const SPHERE = new THREE.SphereGeometry(1, 16, 12);

/**
 * The 3D scene every viewport renders: the floor, the construction grid, the skeleton, the
 * pointer's highlights and the current drawing on a sheet in the drawing camera's view. Rebuilt
 * from the document on change; cheap, since a skeleton has tens of parts.
 */
export class SceneContent {
  readonly scene = new THREE.Scene();
  /** Placed at the grid's origin and rotation; the gizmo moves this object. */
  readonly grid = new THREE.Group();
  private gridShape: THREE.Group | null = null;
  private gridFor: Grid | null = null;
  /** Show the skeleton as built (off while the posed figure stands in for it). */
  showRest = true;
  /**
   * The skeleton in every view: the built one here and the posed figure (which the pose
   * workspace hangs in it). Hidden, it leaves the costume and the shot; the tools' highlights stay.
   */
  readonly armature = new THREE.Group();
  /**
   * What the views show as context only — the costume and its lights: left out of the draft
   * frames drawn while the animator drags (see BuildWorkspace.setInteracting).
   */
  readonly context = new THREE.Group();
  /**
   * Further parts sized per view, called at the end of {@link fitToCamera} (the posed figure,
   * whose instanced rods and balls are placed for each view's camera just before it draws).
   */
  readonly fitters: ((camera: THREE.Camera, imageHeightPx: number) => void)[] = [];
  /**
   * What moves in the {@link armature} while a drag is under way: the world points it spans and
   * how far (CSS pixels) it is drawn beyond them (the posed figure's), so the views' drafts can
   * redraw the armature alone over the box it covers (see Viewport.render). Null: drafts draw the
   * whole scene, without the costume.
   */
  moving: { points(): readonly WorldPoint[]; reachPx: number } | null = null;
  private skeletonGroup = new THREE.Group();
  private highlightGroup = new THREE.Group();
  private sheet: THREE.Group = new THREE.Group();
  private sheetCanvas = document.createElement('canvas');
  private sheetTexture = new THREE.CanvasTexture(this.sheetCanvas);
  private sheetFor: { frame: Frame | null; camera: DocumentCamera | null } = { frame: null, camera: null };
  private colours: Palette;
  /** Materials by role, shared by all parts. */
  private mat: Record<'point' | 'locked' | 'segment' | 'selected' | 'hover' | 'remove' | 'band', THREE.MeshBasicMaterial>;

  /**
   * `paper`: the light table's underlay — no background, floor, highlights or drawing (the light
   * table has its own) and colours that read on white paper.
   */
  constructor(options: { paper?: boolean } = {}) {
    const c = options.paper ? PAPER_COLOURS : SKELETON_COLOURS;
    this.colours = c;
    this.mat = {
      point: new THREE.MeshBasicMaterial({ color: c.point }),
      locked: new THREE.MeshBasicMaterial({ color: c.locked }),
      segment: new THREE.MeshBasicMaterial({ color: c.segment }),
      selected: new THREE.MeshBasicMaterial({ color: c.selected }),
      hover: new THREE.MeshBasicMaterial({ color: c.hover, depthTest: false, transparent: true }),
      remove: new THREE.MeshBasicMaterial({ color: c.remove, depthTest: false, transparent: true }),
      band: new THREE.MeshBasicMaterial({ color: c.band, depthTest: false, transparent: true, opacity: 0.9 }),
    };
    if (options.paper) this.scene.add(this.grid, this.skeletonGroup);
    else {
      this.scene.background = new THREE.Color(0x15171b);
      this.armature.add(this.skeletonGroup);
      this.scene.add(floor(), this.grid, this.armature, this.highlightGroup, this.sheet, this.context);
    }
    this.highlightGroup.renderOrder = 5;
    this.sheetCanvas.width = 960;
    this.sheetCanvas.height = 540;
    this.sheetTexture.colorSpace = THREE.SRGBColorSpace;
  }

  /** Shows the grid's lattice for `grid`, and places it unless the gizmo is dragging it. */
  syncGrid(grid: Grid, dragging: boolean): void {
    if (grid === this.gridFor) return;
    const sizeChanged = !this.gridFor || ['width', 'height', 'divisions'].some((k) => this.gridFor![k as keyof Grid] !== grid[k as keyof Grid]);
    this.gridFor = grid;
    if (sizeChanged) {
      if (this.gridShape) this.grid.remove(this.gridShape);
      this.gridShape = gridLines(grid, this.colours);
      this.grid.add(this.gridShape);
    }
    if (!dragging) placeGrid(this.grid, grid);
  }

  /** Rebuilds the skeleton's points (spheres) and segments (rods); selected parts in the accent colour. */
  syncSkeleton(skeleton: DocumentSkeleton, selection: { points: ReadonlySet<string>; segments: ReadonlySet<string> }): void {
    this.clear(this.skeletonGroup);
    this.skeletonGroup.visible = this.highlightGroup.visible = this.showRest;
    const at = new Map(skeleton.points.map((p) => [p.id, p.rest]));
    for (const s of skeleton.segments) {
      const m = rod(at.get(s.a)!, at.get(s.b)!, 1.8, selection.segments.has(s.id) ? this.mat.selected : this.mat.segment);
      m.userData.segment = s.id;
      this.skeletonGroup.add(m);
    }
    for (const p of skeleton.points) {
      const material = selection.points.has(p.id) ? this.mat.selected : p.lock ? this.mat.locked : this.mat.point;
      const m = ball(p.rest, 5, material);
      m.userData.point = p.id;
      this.skeletonGroup.add(m);
    }
  }

  /** Draws hover, snap cursor and rubber band over everything else. */
  syncHighlight(skeleton: DocumentSkeleton, h: Highlight): void {
    this.clear(this.highlightGroup);
    const mat = h.removing ? this.mat.remove : this.mat.hover;
    const point = h.hoverPoint ? skeleton.points.find((p) => p.id === h.hoverPoint) : undefined;
    if (point) {
      this.highlightGroup.add(ball(point.rest, 8, mat));
    }
    const seg = h.hoverSegment ? skeleton.segments.find((s) => s.id === h.hoverSegment) : undefined;
    if (seg) {
      const at = new Map(skeleton.points.map((p) => [p.id, p.rest]));
      this.highlightGroup.add(rod(at.get(seg.a)!, at.get(seg.b)!, 3.5, mat));
    }
    if (h.cursor && !point) {
      this.highlightGroup.add(ball(h.cursor, 4, this.mat.band));
    }
    if (h.band) this.highlightGroup.add(rod(h.band[0], h.band[1], 1.5, this.mat.band));
    for (const o of this.highlightGroup.children) o.renderOrder = 5;
  }

  /**
   * Sizes points and segments for one view, so a node stays a few pixels across at any zoom:
   * world size per pixel is depth · 2 tan(fov / 2) / image height (perspective) or the view
   * height over the image height (orthographic).
   */
  fitToCamera(camera: THREE.Camera, imageHeightPx: number): void {
    camera.updateMatrixWorld();
    const persp = camera instanceof THREE.PerspectiveCamera ? camera : null;
    const ortho = camera instanceof THREE.OrthographicCamera ? camera : null;
    const perPxOrtho = ortho ? (ortho.top - ortho.bottom) / ortho.zoom / imageHeightPx : 0;
    const tan = persp ? 2 * Math.tan((persp.fov / 2) * (Math.PI / 180)) / imageHeightPx : 0;
    const v = new THREE.Vector3();
    for (const group of [this.skeletonGroup, this.highlightGroup]) {
      for (const o of group.children) {
        const px = o.userData.px as number | undefined;
        if (!px) continue;
        const perPx = persp ? Math.max(1e-4, -v.copy(o.position).applyMatrix4(camera.matrixWorldInverse).z) * tan : perPxOrtho;
        const r = px * perPx;
        if (o.userData.rod) o.scale.set(r, 1, r);
        else o.scale.setScalar(r);
      }
    }
    for (const fit of this.fitters) fit(camera, imageHeightPx);
  }

  /**
   * Shows the current drawing on a sheet filling the drawing camera's view at its target
   * distance, so from the drawing camera the strokes lie exactly where they were drawn.
   */
  syncSheet(doc: ProjectDocument, frameIndex: number, visible: boolean): void {
    this.sheet.visible = visible;
    const frame = doc.frames[frameIndex] ?? null;
    const camera = doc.scene.camera;
    if (!visible || (this.sheetFor.frame === frame && this.sheetFor.camera === camera)) return;
    if (this.sheetFor.camera !== camera) this.placeSheet(camera);
    if (this.sheetFor.frame !== frame) this.paintSheet(camera, frame);
    this.sheetFor = { frame, camera };
  }

  private placeSheet(camera: DocumentCamera): void {
    this.clear(this.sheet);
    const eye = new THREE.Vector3(...camera.position);
    const target = new THREE.Vector3(...camera.target);
    const d = eye.distanceTo(target);
    const h = camera.projection === 'perspective' ? 2 * d * Math.tan((camera.fovY / 2) * DEG) : camera.viewHeight;
    const w = (h * camera.width) / camera.height;
    const plane = new THREE.Mesh(
      new THREE.PlaneGeometry(w, h),
      // Drawn first, in the opaque pass, without depth: the skeleton always shows on top of the drawing.
      new THREE.MeshBasicMaterial({ map: this.sheetTexture, alphaTest: 0.15, depthTest: false, depthWrite: false, side: THREE.DoubleSide }),
    );
    const border = new THREE.LineLoop(
      new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(-w / 2, -h / 2, 0), new THREE.Vector3(w / 2, -h / 2, 0), new THREE.Vector3(w / 2, h / 2, 0), new THREE.Vector3(-w / 2, h / 2, 0)]),
      new THREE.LineBasicMaterial({ color: 0x8a8f99, transparent: true, opacity: 0.6 }),
    );
    plane.renderOrder = -1;
    this.sheet.add(plane, border);
    // The sheet faces the camera: local +Z toward the eye, +Y along the camera's true up.
    this.sheet.position.copy(target);
    this.sheet.up.set(...camera.up);
    this.sheet.lookAt(eye);
    this.sheet.updateMatrixWorld();
  }

  private paintSheet(camera: DocumentCamera, frame: Frame | null): void {
    const c = this.sheetCanvas;
    const ctx = c.getContext('2d')!;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, c.width, c.height);
    if (frame) {
      ctx.setTransform(c.width / camera.width, 0, 0, c.height / camera.height, 0, 0);
      // Light ink so the skeleton reads on top of the drawing.
      fillStrokes(ctx, frame.layers.rough.strokes, null, '#9aa1ad');
      fillStrokes(ctx, frame.layers.clean.strokes, null, '#d8dbe2');
    }
    this.sheetTexture.needsUpdate = true;
  }

  private clear(group: THREE.Group): void {
    for (const child of [...group.children]) {
      group.remove(child);
      child.traverse((o) => {
        if (o instanceof THREE.Mesh || o instanceof THREE.Line) o.geometry.dispose();
      });
    }
  }
}
