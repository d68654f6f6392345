import * as THREE from 'three';
import {
  bvhSkeletonPositions,
  bvhToSkeleton,
  bvhWithPositionReading,
  cameraFrame,
  drawingStart,
  parseBvh,
  projectPoint,
  standAt,
  strokeChains,
  type BvhClip,
  type BvhPositionReading,
  type BvhSkeletonMapping,
  type BvhUpAxis,
  type DocumentCamera,
  type JointId,
  type ProjectDocument,
  type Skeleton,
  type WorldPoint,
} from '@flipbook3d/core';

/** The ghost's colour: an orange that reads on the dark 3D views and on the white sheet. */
const GHOST = '#ff7a1a';

/** A loaded reference motion: the clip, its skeleton and where it stands in the scene. */
export interface LoadedMotion {
  name: string;
  /** The BVH text, kept to make a flipbook from it. */
  text: string;
  /** As read on import: its `restatesOffsets` is the position reading the ghost shows. */
  clip: BvhClip;
  skeleton: Skeleton;
  mapping: BvhSkeletonMapping;
  /** The capture rate, frames per second. */
  captureFps: number;
  /** Added to every captured position: stands the figure's first frame at the drawing camera's target. */
  offset: WorldPoint;
  chains: JointId[][];
}

/**
 * A BVH clip shown as a reference motion (session state, not saved in the project): a ghost
 * stick figure in the 3D viewports, and the same figure projected through the drawing camera
 * as a picture on the sheet to draw over. Drawing i shows the capture at its screen time
 * (`drawingStart / fps`), shifted by `offset` seconds.
 */
export class ReferenceMotion {
  motion: LoadedMotion | null = null;
  visible = true;
  /** Seconds of capture skipped before drawing 0. */
  timeOffset = 0;
  /** The 3D ghost; add it to a three.js scene. */
  readonly group = new THREE.Group();
  private lines = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: GHOST, transparent: true, opacity: 0.75, depthTest: false }));
  private canvas: HTMLCanvasElement | null = null;
  private drawnFor: { camera: DocumentCamera; capture: number; motion: LoadedMotion } | null = null;

  constructor() {
    this.group.name = 'reference-motion';
    this.lines.renderOrder = 5;
    this.group.add(this.lines);
    this.group.visible = false;
  }

  /**
   * Parses a clip whose figure stands along `upAxis`, its position channels read as `positions`
   * says, and makes it the reference motion, standing at `spot` (the drawing camera's target on
   * the floor). Returns an error sentence and leaves the current one on bad input.
   */
  load(name: string, text: string, spot: WorldPoint, upAxis: BvhUpAxis, positions: BvhPositionReading): string | null {
    const parsed = parseBvh(text);
    if (!parsed.ok) return parsed.error;
    const clip = bvhWithPositionReading(parsed.clip, positions);
    if (clip.frameCount === 0) return 'the file has no motion frames';
    let made = bvhToSkeleton(clip, { majorLimbs: true, names: 'biped', upAxis });
    if (!made.ok) made = bvhToSkeleton(clip, { majorLimbs: false, names: 'bvh', upAxis });
    if (!made.ok) return made.error;
    if (made.skeleton.joints.length === 0) return 'the file has no joints';
    const first = bvhSkeletonPositions(clip, made.mapping, 0);
    const fps = 1 / clip.frameTime;
    this.motion = {
      name,
      text,
      clip,
      skeleton: made.skeleton,
      mapping: made.mapping,
      captureFps: Math.abs(fps - Math.round(fps)) < 0.01 ? Math.round(fps) : fps,
      offset: standAt(first, spot),
      chains: strokeChains(made.skeleton, first),
    };
    this.drawnFor = null;
    return null;
  }

  clear(): void {
    this.motion = null;
    this.drawnFor = null;
    this.group.visible = false;
  }

  /** The capture frame drawing `index` shows. */
  captureFrame(doc: ProjectDocument, index: number): number {
    const m = this.motion!;
    const t = drawingStart(doc, index) / doc.scene.fps + this.timeOffset;
    return Math.max(0, Math.min(m.clip.frameCount - 1, Math.round(t * m.captureFps)));
  }

  /** The ghost's joint positions for drawing `index`, in scene metres. */
  positions(doc: ProjectDocument, index: number): WorldPoint[] {
    const m = this.motion!;
    const [ox, oy, oz] = m.offset;
    return bvhSkeletonPositions(m.clip, m.mapping, this.captureFrame(doc, index)).map((p): WorldPoint => [p[0] + ox, p[1] + oy, p[2] + oz]);
  }

  /** Poses the 3D ghost for drawing `index` (hidden when there is no motion or it is switched off). */
  sync3d(doc: ProjectDocument, index: number): void {
    this.group.visible = !!this.motion && this.visible;
    if (!this.group.visible) return;
    const p = this.positions(doc, index);
    const xyz = this.motion!.skeleton.segments.flatMap((s) => [...p[s.a], ...p[s.b]]);
    this.lines.geometry.setAttribute('position', new THREE.Float32BufferAttribute(xyz, 3));
    this.lines.geometry.computeBoundingSphere();
  }

  /**
   * The ghost seen through the drawing camera at sheet size, for the sheet to draw under the
   * drawings; null when there is no motion or it is switched off.
   */
  image(doc: ProjectDocument, index: number): CanvasImageSource | null {
    if (!this.motion || !this.visible) return null;
    const camera = doc.scene.camera;
    const capture = this.captureFrame(doc, index);
    const d = this.drawnFor;
    if (this.canvas && d && d.camera === camera && d.capture === capture && d.motion === this.motion) return this.canvas;
    this.canvas ??= document.createElement('canvas');
    const c = this.canvas;
    c.width = camera.width;
    c.height = camera.height;
    const ctx = c.getContext('2d')!;
    ctx.clearRect(0, 0, c.width, c.height);
    const view = cameraFrame(camera);
    const px = this.positions(doc, index).map((p) => projectPoint(view, p));
    ctx.strokeStyle = GHOST;
    ctx.globalAlpha = 0.55;
    ctx.lineWidth = Math.max(2, camera.height / 270);
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    for (const chain of this.motion.chains) {
      ctx.beginPath();
      let open = false;
      for (const j of chain) {
        const q = px[j];
        if (!q) {
          open = false;
          continue;
        }
        if (open) ctx.lineTo(q[0], q[1]);
        else ctx.moveTo(q[0], q[1]);
        open = true;
      }
      ctx.stroke();
    }
    this.drawnFor = { camera, capture, motion: this.motion };
    return c;
  }
}
