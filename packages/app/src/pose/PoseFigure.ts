import * as THREE from 'three';
import type { WorldPoint } from '@flipbook3d/core';

const UP = new THREE.Vector3(0, 1, 0);
const ROD = new THREE.CylinderGeometry(1, 1, 1, 8, 1);
const BALL = new THREE.SphereGeometry(1, 14, 10);
const v = new THREE.Vector3();
const size = new THREE.Vector4();

/** What one segment of the figure looks like: its toward/away colour and whether it is strained or selected. */
export interface SegmentLook {
  a: number;
  b: number;
  colour: string;
  strained: boolean;
  selected: boolean;
}

/**
 * Scales a rod or ball to `px` screen pixels in whatever view is drawing it, just before it is
 * drawn (three.js calls this per object per view), so one figure serves every viewport.
 */
function screenSized(mesh: THREE.Mesh, px: number, rod: boolean): void {
  mesh.onBeforeRender = (renderer, _scene, camera) => {
    renderer.getViewport(size);
    const heightPx = Math.max(1, size.w);
    let perPx: number;
    if (camera instanceof THREE.PerspectiveCamera) {
      const depth = Math.max(1e-4, -v.setFromMatrixPosition(mesh.matrixWorld).applyMatrix4(camera.matrixWorldInverse).z);
      perPx = (depth * 2 * Math.tan((camera.fov / 2) * (Math.PI / 180))) / heightPx;
    } else {
      const o = camera as THREE.OrthographicCamera;
      perPx = (o.top - o.bottom) / o.zoom / heightPx;
    }
    const r = px * perPx;
    if (rod) mesh.scale.set(r, mesh.scale.y, r);
    else mesh.scale.setScalar(r);
    mesh.updateMatrixWorld();
  };
}

/**
 * The posed skeleton in the 3D viewports, with optional ghosts of the neighbouring frames' poses:
 * rods coloured like the light table's rubber bands (red toward, purple away) and balls at the
 * joints. Meshes are kept and moved, never rebuilt, so a drag costs only the matrix updates.
 */
export class PoseFigure {
  readonly group = new THREE.Group();
  private rods: THREE.Mesh[] = [];
  private balls: THREE.Mesh[] = [];
  private ghosts: { group: THREE.Group; rods: THREE.Mesh[] }[] = [];
  private ballMat = new THREE.MeshBasicMaterial({ color: 0xffa24c });
  private pinMat = new THREE.MeshBasicMaterial({ color: 0x3fd0ff });
  private selectedMat = new THREE.MeshBasicMaterial({ color: 0x4c8dff });
  /** The joint positions the figure shows now (null while hidden), for tests. */
  shown: WorldPoint[] | null = null;

  constructor(parent: THREE.Object3D, ghostColours: number[]) {
    parent.add(this.group);
    for (const colour of ghostColours) {
      const group = new THREE.Group();
      group.userData.colour = colour;
      this.group.add(group);
      this.ghosts.push({ group, rods: [] });
    }
  }

  /** Shows `positions` with one look per segment; `pinned` joints in the pin colour. */
  show(positions: WorldPoint[], looks: SegmentLook[], pinned: ReadonlySet<number>, selectedPoint: number | null): void {
    this.group.visible = true;
    this.shown = positions;
    while (this.rods.length < looks.length) {
      const m = new THREE.Mesh(ROD, new THREE.MeshBasicMaterial());
      screenSized(m, 2.2, true);
      this.rods.push(m);
      this.group.add(m);
    }
    while (this.balls.length < positions.length) {
      const m = new THREE.Mesh(BALL, this.ballMat);
      screenSized(m, 4.5, false);
      this.balls.push(m);
      this.group.add(m);
    }
    this.rods.forEach((m, i) => {
      const look = looks[i];
      m.visible = !!look;
      if (!look) return;
      place(m, positions[look.a], positions[look.b]);
      const mat = m.material as THREE.MeshBasicMaterial;
      mat.color.set(look.selected ? '#4c8dff' : look.strained ? '#ffb000' : look.colour);
    });
    this.balls.forEach((m, j) => {
      m.visible = j < positions.length;
      if (!m.visible) return;
      m.position.set(...positions[j]);
      m.material = j === selectedPoint ? this.selectedMat : pinned.has(j) ? this.pinMat : this.ballMat;
    });
  }

  /** Shows ghost `k` (0 = before, 1 = after) at `positions`, or hides it for null. */
  ghost(k: number, positions: WorldPoint[] | null, segments: [number, number][]): void {
    const g = this.ghosts[k];
    g.group.visible = !!positions;
    if (!positions) return;
    while (g.rods.length < segments.length) {
      const m = new THREE.Mesh(ROD, new THREE.MeshBasicMaterial({ color: g.group.userData.colour as number, transparent: true, opacity: 0.35, depthWrite: false }));
      screenSized(m, 1.6, true);
      g.rods.push(m);
      g.group.add(m);
    }
    g.rods.forEach((m, i) => {
      m.visible = i < segments.length;
      if (m.visible) place(m, positions[segments[i][0]], positions[segments[i][1]]);
    });
  }

  hide(): void {
    this.group.visible = false;
    this.shown = null;
  }
}

/** Puts a unit rod between a and b. */
function place(m: THREE.Mesh, a: WorldPoint, b: WorldPoint): void {
  const d = v.set(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
  const len = Math.max(d.length(), 1e-6);
  m.position.set((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2);
  m.quaternion.setFromUnitVectors(UP, d.normalize());
  m.scale.y = len;
}
