import * as THREE from 'three';
import { renderCameraAt, type ProjectDocument, type SampledScene } from '@flipbook3d/core';
import { fillCel } from '../costume/celPicture.ts';
import { CostumeLayer, samplerFor } from '../costume/CostumeLayer.ts';
import { threeCamera } from '../view/SceneBackdrop.ts';
import { SHOT_FLOOR, shadowFloor, useShadows } from './shadows.ts';

/** Options of one rendered frame of the shot. */
export interface ShotFrameOptions {
  width: number;
  height: number;
  /** Draw the skeleton's segments over the costume. */
  skeleton: boolean;
}

const images = new Map<string, HTMLImageElement>();

/** An image for a data URL (or other URL), cached; resolves once it has loaded. */
export function overlayImage(src: string): Promise<HTMLImageElement> {
  let img = images.get(src);
  if (!img) {
    img = new Image();
    img.src = src;
    images.set(src, img);
  }
  const ready = img;
  return ready.complete && ready.naturalWidth ? Promise.resolve(ready) : new Promise((resolve, reject) => {
    ready.addEventListener('load', () => resolve(ready), { once: true });
    ready.addEventListener('error', () => reject(new Error('an overlay image could not be loaded')), { once: true });
  });
}

/**
 * Draws the 2D overlay objects over a rendered frame: each is placed by its world matrix in
 * the frame's screen space — x, y from −1 to 1 with +Y up — and sized in frame heights.
 */
export function drawOverlays(ctx: CanvasRenderingContext2D, scene: SampledScene, width: number, height: number): void {
  for (const s of scene.objects) {
    const shape = s.object.shape;
    if (!s.visible || !('overlay' in shape) || !shape.overlay) continue;
    const m = s.world;
    ctx.save();
    ctx.setTransform(height * m[0], -height * m[1], height * m[4], -height * m[5], ((m[12] + 1) / 2) * width, ((1 - m[13]) / 2) * height);
    ctx.globalAlpha = s.object.material.opacity;
    const [r, g, b] = s.color.map((c) => Math.round(c * 255));
    ctx.fillStyle = `rgb(${r}, ${g}, ${b})`;
    if (shape.kind === 'text') {
      ctx.scale(1, -1);
      ctx.font = `${shape.size}px sans-serif`;
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(shape.text, 0, 0);
    } else if (shape.kind === 'polygon') {
      ctx.beginPath();
      shape.points.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
      ctx.closePath();
      ctx.fill();
    } else if (shape.kind === 'image') {
      const img = images.get(shape.image);
      if (img?.complete && img.naturalWidth) {
        ctx.scale(1, -1);
        ctx.drawImage(img, -shape.width / 2, -shape.height / 2, shape.width, shape.height);
      }
    } else if (shape.kind === 'cel' && s.cel) {
      const { width: w, height: h } = s.cel.size;
      ctx.scale(1, -1);
      ctx.translate(-w / 2, -h / 2);
      fillCel(ctx, s.cel, w, h, s.color);
    }
    ctx.restore();
  }
}

/**
 * Renders the shot: the costume, props, 2D objects and lights through the render camera (or the
 * drawing camera), with shadows on a floor, optionally the skeleton, then the overlays — into a
 * 2D canvas of the asked size. One WebGL context, reused for every frame.
 */
export class ShotRenderer {
  readonly canvas = document.createElement('canvas');
  private gl: THREE.WebGLRenderer;
  private scene = new THREE.Scene();
  private layer = new CostumeLayer({ glyphs: false, shadows: true, xray: false });
  private bones = new THREE.Group();
  private boneMaterial = new THREE.MeshBasicMaterial({ color: 0xffa24c });

  constructor() {
    this.gl = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    useShadows(this.gl);
    this.gl.outputColorSpace = THREE.SRGBColorSpace;
    this.scene.background = new THREE.Color(0xdfe4ea);
    this.scene.add(shadowFloor(SHOT_FLOOR), this.layer.group, this.bones);
  }

  /** Renders screen time `time` (screen frames) and returns the 2D canvas holding it. */
  render(doc: ProjectDocument, time: number, o: ShotFrameOptions): HTMLCanvasElement {
    const scene = this.layer.sync(doc, time);
    this.syncBones(doc, scene, o.skeleton);
    const cam = threeCamera({ ...renderCameraAt(doc, scene), width: o.width, height: o.height });
    this.gl.setSize(o.width, o.height, false);
    this.gl.render(this.scene, cam);
    if (this.canvas.width !== o.width || this.canvas.height !== o.height) {
      this.canvas.width = o.width;
      this.canvas.height = o.height;
    }
    const ctx = this.canvas.getContext('2d')!;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.gl.domElement, 0, 0);
    drawOverlays(ctx, scene, o.width, o.height);
    return this.canvas;
  }

  /** Waits for every overlay image of the document to load, so exported frames have them. */
  async preload(doc: ProjectDocument): Promise<void> {
    await Promise.all(doc.scene.objects.flatMap((x) => (x.shape.kind === 'image' ? [overlayImage(x.shape.image).catch(() => undefined)] : [])));
  }

  private syncBones(doc: ProjectDocument, scene: SampledScene, show: boolean): void {
    for (const c of [...this.bones.children]) {
      this.bones.remove(c);
      (c as THREE.Mesh).geometry.dispose();
    }
    this.bones.visible = show;
    if (!show) return;
    const view = samplerFor(doc).skeleton;
    const up = new THREE.Vector3(0, 1, 0);
    for (const seg of view.skeleton.segments) {
      const a = new THREE.Vector3(...scene.pose[seg.a]);
      const b = new THREE.Vector3(...scene.pose[seg.b]);
      const d = b.clone().sub(a);
      const rod = new THREE.Mesh(new THREE.CylinderGeometry(0.012, 0.012, Math.max(d.length(), 1e-6), 6), this.boneMaterial);
      rod.position.copy(a).addScaledVector(d, 0.5);
      if (d.lengthSq() > 0) rod.quaternion.setFromUnitVectors(up, d.normalize());
      this.bones.add(rod);
    }
  }

  dispose(): void {
    this.gl.dispose();
  }
}
