import * as THREE from 'three';
import type { DocumentCamera, ProjectDocument } from '@flipbook3d/core';

/** A three.js camera that sees exactly what the document's drawing camera sees (lift-spec look-at). */
export function threeCamera(camera: DocumentCamera): THREE.Camera {
  const aspect = camera.width / camera.height;
  const c =
    camera.projection === 'perspective'
      ? new THREE.PerspectiveCamera(camera.fovY, aspect, 0.01, 1000)
      : new THREE.OrthographicCamera((-camera.viewHeight * aspect) / 2, (camera.viewHeight * aspect) / 2, camera.viewHeight / 2, -camera.viewHeight / 2, -1000, 1000);
  c.position.set(...camera.position);
  c.up.set(...camera.up);
  c.lookAt(...camera.target);
  c.updateMatrixWorld();
  return c;
}

/**
 * Ground-plane lines every `spacing` metres out to `half` metres from the origin, each split
 * into spacing-long pieces: a line that passes beside or behind the camera is then clipped per
 * short piece, which some software rasterisers get wrong for one long segment.
 */
function groundGrid(half: number, spacing: number): THREE.LineSegments {
  const positions: number[] = [];
  const colours: number[] = [];
  const minor = new THREE.Color(0xb9cde0);
  const major = new THREE.Color(0x7aa2c8);
  for (let i = -half; i <= half; i += spacing) {
    const c = i === 0 ? major : minor;
    for (let j = -half; j < half; j += spacing) {
      positions.push(i, 0, j, i, 0, j + spacing, j, 0, i, j + spacing, 0, i);
      for (let k = 0; k < 4; k++) colours.push(c.r, c.g, c.b);
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
  return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
}

/**
 * The 3D scene behind the drawings, rendered through the drawing camera: for now the
 * construction grid (1 m squares on the ground, the world axes). Later features add the
 * skeleton and background objects to {@link scene}. Rendered once per camera change into a
 * half-sheet-sized canvas that the light table draws like any underlay.
 */
export class SceneBackdrop {
  readonly scene = new THREE.Scene();
  private renderer: THREE.WebGLRenderer | null = null;
  private canvas: HTMLCanvasElement | null = null;
  /** A 2D copy of the last render: drawing a WebGL canvas reads it back from the GPU every time. */
  private copy = document.createElement('canvas');
  private renderedFor: DocumentCamera | null = null;
  private failed = false;

  invalidate(): void {
    this.renderedFor = null;
  }

  constructor() {
    this.scene.add(groundGrid(10, 1));
    this.scene.add(new THREE.AxesHelper(1));
  }

  /**
   * The scene as seen by the document's camera, or null where WebGL is unavailable. Code that
   * changes {@link scene} calls {@link invalidate} so the next call renders again.
   */
  image(doc: ProjectDocument): HTMLCanvasElement | null {
    if (this.failed) return null;
    const camera = doc.scene.camera;
    if (this.renderedFor === camera) return this.copy;
    try {
      if (!this.renderer) {
        this.canvas = document.createElement('canvas');
        this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, alpha: true, preserveDrawingBuffer: true });
        this.renderer.setClearColor(0x000000, 0);
      }
      // Half resolution: WebGL lines are one pixel wide, and the sheet is usually shown at
      // about half size, so full-resolution grid lines would thin out to nothing.
      this.renderer.setSize(Math.ceil(camera.width / 2), Math.ceil(camera.height / 2), false);
      this.renderer.render(this.scene, threeCamera(camera));
      this.copy.width = this.canvas!.width;
      this.copy.height = this.canvas!.height;
      this.copy.getContext('2d')!.drawImage(this.canvas!, 0, 0);
      this.renderedFor = camera;
      return this.copy;
    } catch {
      // No WebGL (old hardware, locked-down browser): the light table works without the grid.
      this.failed = true;
      return null;
    }
  }
}
