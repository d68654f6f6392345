import * as THREE from 'three';
import type { WorldPoint } from '@flipbook3d/core';

/** Screen sizes in CSS pixels: a rod's half width, a ball's radius, a ghost rod's half width. */
const ROD_PX = 2.2;
const BALL_PX = 4.5;
/** How far (CSS pixels) the figure is drawn beyond its points: a ball's radius, with a pixel or two to spare for the draft's coarse pixels. */
export const FIGURE_REACH_PX = BALL_PX + 2.5;
const GHOST_PX = 1.6;
/** A ball is a disc of this many sides facing the camera. */
const SIDES = 10;
const ROD_VERTS = 4;
const BALL_VERTS = SIDES + 1;
const SELECTED = '#4c8dff';
const STRAINED = '#ffb000';
const BALL_COLOUR = 0xffa24c;
const PIN_COLOUR = 0x3fd0ff;

// Scratch values, so placing a figure for a view allocates nothing per rod or ball.
const eye = new THREE.Vector3();
const forward = new THREE.Vector3();
const right = new THREE.Vector3();
const up = new THREE.Vector3();
const axis = new THREE.Vector3();
const toward = new THREE.Vector3();
const side = new THREE.Vector3();
const p = new THREE.Vector3();
const colour = new THREE.Color();
const RIM = Array.from({ length: SIDES }, (_, k) => [Math.cos((2 * Math.PI * k) / SIDES), Math.sin((2 * Math.PI * k) / SIDES)] as const);

/** What one segment of the figure looks like: its toward/away colour and whether it is strained or selected. */
export interface SegmentLook {
  a: number;
  b: number;
  colour: string;
  strained: boolean;
  selected: boolean;
}

/**
 * Rods and balls as one mesh, one draw call, its vertices written on the CPU for each view: a rod
 * is a flat band along its segment turned to face the camera, a ball a disc facing it. The
 * figure is unlit, so a lit-less cylinder or sphere showed nothing but that outline anyway.
 */
class Sticks {
  readonly mesh: THREE.Mesh;
  private geometry = new THREE.BufferGeometry();
  private capacity = { rods: -1, balls: -1 };
  /** Each rod's ends and each ball's centre, from the last {@link set}. */
  private rodEnds: [WorldPoint, WorldPoint][] = [];
  private centres: WorldPoint[] = [];

  constructor(
    material: THREE.MeshBasicMaterial,
    private rodPx: number,
    private ballPx: number,
  ) {
    this.mesh = new THREE.Mesh(this.geometry, material);
    // Its vertices move every drag move and differ per view; there are no bounds to cull by.
    this.mesh.frustumCulled = false;
  }

  /** Sets what to draw: rods between the given ends, balls at the given centres, coloured by `rodColour(i)` / `ballColour(j)` when given. */
  set(rods: [WorldPoint, WorldPoint][], balls: WorldPoint[], rodColour?: (i: number) => THREE.Color, ballColour?: (j: number) => THREE.Color): void {
    this.reserve(rods.length, balls.length);
    this.rodEnds = rods;
    this.centres = balls;
    this.geometry.setDrawRange(0, this.capacity.rods * 6 + balls.length * SIDES * 3);
    const c = this.geometry.getAttribute('color') as THREE.BufferAttribute | undefined;
    if (!c || (!rodColour && !ballColour)) return;
    const fill = (from: number, n: number, col: THREE.Color) => {
      for (let k = from; k < from + n; k++) c.setXYZ(k, col.r, col.g, col.b);
    };
    if (rodColour) rods.forEach((_, i) => fill(i * ROD_VERTS, ROD_VERTS, rodColour(i)));
    const ballsAt = this.capacity.rods * ROD_VERTS;
    if (ballColour) balls.forEach((_, j) => fill(ballsAt + j * BALL_VERTS, BALL_VERTS, ballColour(j)));
    c.needsUpdate = true;
  }

  /** The rods' ends and the balls' centres. */
  points(): WorldPoint[] {
    return [...this.rodEnds.flat(), ...this.centres];
  }

  /** Room for `rods` rods and `balls` balls; the buffers are remade only to grow. */
  private reserve(rods: number, balls: number): void {
    if (rods <= this.capacity.rods && balls <= this.capacity.balls) return;
    const cap = { rods: Math.max(rods, this.capacity.rods), balls: Math.max(balls, this.capacity.balls) };
    this.capacity = cap;
    const verts = cap.rods * ROD_VERTS + cap.balls * BALL_VERTS;
    // Rods first, then balls: the draw range covers every rod slot and the first balls; the rod
    // slots past the count are degenerate (see fit).
    const index: number[] = [];
    for (let i = 0; i < cap.rods; i++) {
      const o = i * ROD_VERTS;
      index.push(o, o + 1, o + 2, o + 2, o + 1, o + 3);
    }
    for (let j = 0; j < cap.balls; j++) {
      const o = cap.rods * ROD_VERTS + j * BALL_VERTS;
      for (let k = 0; k < SIDES; k++) index.push(o, o + 1 + k, o + 1 + ((k + 1) % SIDES));
    }
    this.geometry.dispose();
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setIndex(index);
    this.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(verts * 3), 3).setUsage(THREE.DynamicDrawUsage));
    if (this.mesh.material instanceof THREE.MeshBasicMaterial && this.mesh.material.vertexColors) {
      this.geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(verts * 3).fill(1), 3));
    }
    this.mesh.geometry = this.geometry;
  }

  /**
   * Writes the vertices for one view: each rod `rodPx` CSS pixels either side of its axis at
   * both ends (world size per pixel as in SceneContent.fitToCamera, at each end's depth), each
   * ball a `ballPx` disc, moved toward the eye by its radius where a sphere's front would be.
   */
  fit(camera: THREE.Camera, imageHeightPx: number): void {
    const pos = this.geometry.getAttribute('position') as THREE.BufferAttribute | undefined;
    if (!pos) return;
    const persp = camera instanceof THREE.PerspectiveCamera ? camera : null;
    const ortho = camera instanceof THREE.OrthographicCamera ? camera : null;
    const tan = persp ? (2 * Math.tan((persp.fov / 2) * (Math.PI / 180))) / Math.max(1, imageHeightPx) : 0;
    const perPxOrtho = ortho ? (ortho.top - ortho.bottom) / ortho.zoom / Math.max(1, imageHeightPx) : 0;
    const e = camera.matrixWorld.elements;
    eye.set(e[12], e[13], e[14]);
    right.set(e[0], e[1], e[2]).normalize();
    up.set(e[4], e[5], e[6]).normalize();
    forward.set(-e[8], -e[9], -e[10]).normalize();
    const perPx = (q: THREE.Vector3) => (persp ? Math.max(1e-4, toward.copy(q).sub(eye).dot(forward)) * tan : perPxOrtho);
    const arr = pos.array as Float32Array;
    let o = 0;
    const put = (v: THREE.Vector3) => {
      arr[o++] = v.x;
      arr[o++] = v.y;
      arr[o++] = v.z;
    };
    for (const [a, b] of this.rodEnds) {
      axis.set(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
      // Across the rod and across the line of sight to its middle, so the band faces the eye.
      if (persp) toward.set((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2).sub(eye);
      else toward.copy(forward);
      side.crossVectors(axis, toward);
      if (side.lengthSq() < 1e-20) side.copy(right);
      side.normalize();
      for (let k = 0; k < 2; k++) {
        const end = k ? b : a;
        p.set(end[0], end[1], end[2]);
        const r = this.rodPx * perPx(p);
        put(p.addScaledVector(side, r));
        put(p.addScaledVector(side, -2 * r));
      }
    }
    // Unused rod slots collapse to a point: no area, nothing drawn.
    arr.fill(0, o, this.capacity.rods * ROD_VERTS * 3);
    o = this.capacity.rods * ROD_VERTS * 3;
    for (const c of this.centres) {
      p.set(c[0], c[1], c[2]);
      const r = this.ballPx * perPx(p);
      if (persp) toward.copy(eye).sub(p).normalize();
      else toward.copy(forward).negate();
      p.addScaledVector(toward, r);
      put(p);
      for (const [cx, sy] of RIM) {
        arr[o++] = p.x + r * (cx * right.x + sy * up.x);
        arr[o++] = p.y + r * (cx * right.y + sy * up.y);
        arr[o++] = p.z + r * (cx * right.z + sy * up.z);
      }
    }
    pos.needsUpdate = true;
  }
}

/**
 * The posed skeleton in the 3D viewports, with optional ghosts of the neighbouring frames' poses:
 * rods coloured like the light table's rubber bands (red toward, purple away) and balls at the
 * joints. The figure is one draw call and each ghost another (see Sticks): on SwiftShader, drawn
 * as a cylinder and a sphere mesh per segment and joint (7,000 triangles in 91 draws for the
 * 25-point biped and its ghosts), the figure was most of a draft frame's GPU time.
 * {@link show} and {@link ghost} say what to draw; {@link fitToCamera} writes the vertices for
 * one view just before it draws, since rods and balls keep a fixed screen size in every view.
 */
export class PoseFigure {
  readonly group = new THREE.Group();
  private figure = new Sticks(new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.DoubleSide }), ROD_PX, BALL_PX);
  private ghosts: { group: THREE.Group; sticks: Sticks }[] = [];
  /** The joint positions the figure shows now (null while hidden), for tests. */
  shown: WorldPoint[] | null = null;

  constructor(parent: THREE.Object3D, ghostColours: number[]) {
    parent.add(this.group);
    for (const c of ghostColours) {
      const group = new THREE.Group();
      const sticks = new Sticks(new THREE.MeshBasicMaterial({ color: c, transparent: true, opacity: 0.35, depthWrite: false, side: THREE.DoubleSide }), GHOST_PX, 0);
      group.add(sticks.mesh);
      this.group.add(group);
      this.ghosts.push({ group, sticks });
    }
    this.group.add(this.figure.mesh);
  }

  /** Shows `positions` with one look per segment; `pinned` joints in the pin colour. */
  show(positions: WorldPoint[], looks: SegmentLook[], pinned: ReadonlySet<number>, selectedPoint: number | null): void {
    this.group.visible = true;
    this.shown = positions;
    this.figure.set(
      looks.map((l) => [positions[l.a], positions[l.b]]),
      positions,
      (i) => colour.set(looks[i].selected ? SELECTED : looks[i].strained ? STRAINED : looks[i].colour),
      (j) => colour.set(j === selectedPoint ? SELECTED : pinned.has(j) ? PIN_COLOUR : BALL_COLOUR),
    );
  }

  /** Shows ghost `k` (0 = before, 1 = after) at `positions`, or hides it for null. */
  ghost(k: number, positions: WorldPoint[] | null, segments: [number, number][]): void {
    const g = this.ghosts[k];
    g.group.visible = !!positions;
    if (positions) g.sticks.set(segments.map(([a, b]) => [positions[a], positions[b]]), []);
  }

  hide(): void {
    this.group.visible = false;
    this.shown = null;
  }

  /** Every point the figure and its visible ghosts span (rod ends and ball centres), for bounding it on screen. */
  points(): WorldPoint[] {
    if (!this.group.visible) return [];
    return [this.figure, ...this.ghosts.filter((g) => g.group.visible).map((g) => g.sticks)].flatMap((k) => k.points());
  }

  /** Writes the figure's and the visible ghosts' vertices for one view (see Sticks.fit); called before each view renders. */
  fitToCamera(camera: THREE.Camera, imageHeightPx: number): void {
    if (!this.group.visible) return;
    camera.updateMatrixWorld();
    this.figure.fit(camera, imageHeightPx);
    for (const g of this.ghosts) if (g.group.visible) g.sticks.fit(camera, imageHeightPx);
  }
}
