import * as THREE from 'three';
import {
  costumeIntersections,
  isPrimitiveShape,
  primitiveMesh,
  sceneSampler,
  type ProjectDocument,
  type SampledScene,
  type SceneObject,
  type SceneSampler,
  type Stroke,
  type WorldPoint,
} from '@flipbook3d/core';
import { EDITOR_FLOOR, shadowFloor } from '../render/shadows.ts';
import { paintCel } from './celPicture.ts';
import { textCanvas, textQuad } from './textPicture.ts';

/** Per object: the three.js object placed each frame, and the material its colour goes to. */
interface Built {
  node: THREE.Object3D;
  material: THREE.MeshStandardMaterial | THREE.MeshBasicMaterial | null;
  light: THREE.Light | null;
  /** A 3D cel layer's picture, repainted when the strokes on show change. */
  cel?: { canvas: HTMLCanvasElement; texture: THREE.CanvasTexture; painted: readonly Stroke[] | null };
}

/** Where the costume draws among the editor's views' parts: after the sheet (−1), before the skeleton (0). */
const COSTUME_ORDER = -0.5;

/** The last sampler, shared per document so the editor and the shot renderer build it once. */
let cached: { doc: ProjectDocument; sampler: SceneSampler } | null = null;

/** The document's scene sampler (segment motion over every drawing), rebuilt when the document changes. */
export function samplerFor(doc: ProjectDocument): SceneSampler {
  if (cached?.doc !== doc) cached = { doc, sampler: sceneSampler(doc) };
  return cached.sampler;
}

/** A three.js geometry from core's flat mesh lists. */
export function bufferGeometry(m: { positions: number[]; normals: number[]; indices: number[]; uvs?: number[] | null }): THREE.BufferGeometry {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(m.positions, 3));
  g.setAttribute('normal', new THREE.Float32BufferAttribute(m.normals, 3));
  if (m.uvs) g.setAttribute('uv', new THREE.Float32BufferAttribute(m.uvs, 2));
  g.setIndex(m.indices);
  return g;
}

/** A text label as a transparent texture on its quad (see textCanvas). */
function textPlane(text: string, size: number, material: THREE.MeshBasicMaterial): THREE.Mesh {
  const c = textCanvas(text);
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  material.map = tex;
  material.transparent = true;
  const quad = textQuad(c, size);
  return new THREE.Mesh(new THREE.PlaneGeometry(quad.width, quad.height), material);
}

/** A small wire pyramid showing a camera object's view direction (down local −Z). */
function cameraGlyph(): THREE.LineSegments {
  const s = 0.12;
  const pts = [0, 0, 0, -s, -s * 0.6, -2 * s, 0, 0, 0, s, -s * 0.6, -2 * s, 0, 0, 0, s, s * 0.6, -2 * s, 0, 0, 0, -s, s * 0.6, -2 * s,
    -s, -s * 0.6, -2 * s, s, -s * 0.6, -2 * s, s, -s * 0.6, -2 * s, s, s * 0.6, -2 * s, s, s * 0.6, -2 * s, -s, s * 0.6, -2 * s, -s, s * 0.6, -2 * s, -s, -s * 0.6, -2 * s,
    -s * 0.5, s * 0.7, -2 * s, 0, s * 1.1, -2 * s, 0, s * 1.1, -2 * s, s * 0.5, s * 0.7, -2 * s];
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x9fd0ff }));
}

/**
 * The scene objects as three.js objects: costume pieces and props as lit meshes, 2D polygons as
 * flat meshes, images, text and cel layers as unlit pictures on planes (a cel's picture is
 * repainted when the drawing it shows changes), lights as real lights, cameras as small glyphs
 * (`glyphs`, for the editor's views; the shot leaves them out). `sync` places everything at a
 * screen time from the core sampler — the same world matrices the glTF export writes — and can
 * tint interpenetrating pieces red. A scene without lights gets a soft default rig so pieces are
 * never black.
 *
 * With `xray` (the editor's views) the costume is drawn first and the depth buffer cleared
 * after it, so the skeleton, the posed figure and their handles always show through it — the
 * animator works on the armature, the costume is context.
 */
export class CostumeLayer {
  readonly group = new THREE.Group();
  private built = new Map<string, Built>();
  private builtFrom: { objects: SceneObject[]; meshes: unknown; camera: unknown } | null = null;
  private defaultLights = new THREE.Group();
  /** The editor's floor (x-ray layers), shown while shadows are on: the shot's, darker. */
  private floor: THREE.Mesh | null = null;
  private selection: THREE.BoxHelper | null = null;
  /** Ids of pieces found interpenetrating on the last sync (when the overlay is on). */
  intersecting = new Set<string>();
  /** The last sampled scene. */
  last: SampledScene | null = null;

  constructor(private options: { glyphs: boolean; shadows: boolean; xray: boolean }) {
    if (options.xray) {
      // A no-op triangle whose draw call clears depth between the costume and everything else.
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute([0, 0, 0, 0, 0, 0, 0, 0, 0], 3));
      const clear = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ colorWrite: false, depthWrite: false, depthTest: false }));
      clear.frustumCulled = false;
      clear.renderOrder = COSTUME_ORDER + 0.25;
      clear.onBeforeRender = (renderer) => renderer.clearDepth();
      this.group.add(clear);
      // Drawn first, before the drawing's sheet (−1): the drawing shows over the floor, and the
      // costume, depth-tested against it, stands on it.
      this.floor = shadowFloor(EDITOR_FLOOR);
      this.floor.renderOrder = COSTUME_ORDER - 1.5;
      this.floor.visible = options.shadows;
      this.group.add(this.floor);
    }
    const hemi = new THREE.HemisphereLight(0xffffff, 0x404650, 1.6);
    const key = new THREE.DirectionalLight(0xffffff, 1.4);
    key.position.set(2, 4, 3);
    this.defaultLights.add(hemi, key);
    this.group.add(this.defaultLights);
  }

  /** Whether lights cast shadows and pieces cast and take them (the shot's look), from the next sync on. */
  get shadows(): boolean {
    return this.options.shadows;
  }

  /** Turns shadows on or off: the pieces and lights are rebuilt on the next {@link sync}. */
  setShadows(on: boolean): void {
    if (on === this.options.shadows) return;
    this.options.shadows = on;
    this.builtFrom = null;
    if (this.floor) this.floor.visible = on;
  }

  /** The three.js object showing scene object `id`, for gizmos and tests. */
  nodeOf(id: string): THREE.Object3D | undefined {
    return this.built.get(id)?.node;
  }

  /**
   * Places every object at screen time `time`. Rebuilds the three.js objects only when the
   * objects or meshes changed; `selected` gets a box outline; `overlay` checks intersections;
   * `pose` puts what rides the skeleton on that pose instead of the drawing's (playback between drawings).
   */
  sync(doc: ProjectDocument, time: number, options: { selected?: string | null; overlay?: boolean; pose?: WorldPoint[] } = {}): SampledScene {
    // The drawing camera sizes the cels (its aspect), so a new camera rebuilds them too.
    const from = this.builtFrom;
    if (!from || from.objects !== doc.scene.objects || from.meshes !== doc.scene.meshes || from.camera !== doc.scene.camera) this.rebuild(doc);
    const scene = samplerFor(doc).sample(time, options.pose);
    this.last = scene;
    this.intersecting = new Set();
    if (options.overlay) {
      for (const hit of costumeIntersections(scene, doc.scene.skeleton, doc.scene.meshes)) {
        this.intersecting.add(hit.a);
        this.intersecting.add(hit.b);
      }
    }
    for (const s of scene.objects) {
      const b = this.built.get(s.object.id);
      if (!b) continue;
      b.node.matrix.fromArray(s.world);
      b.node.matrixWorldNeedsUpdate = true;
      b.node.visible = s.visible;
      const colour = new THREE.Color().setRGB(s.color[0], s.color[1], s.color[2], THREE.SRGBColorSpace);
      if (b.material) {
        b.material.color.copy(colour);
        if (b.material instanceof THREE.MeshStandardMaterial) b.material.emissive.setHex(this.intersecting.has(s.object.id) ? 0xaa1010 : 0x000000);
      }
      if (b.light) b.light.color.copy(colour);
      if (b.cel && s.cel && b.cel.painted !== s.cel.strokes) {
        paintCel(b.cel.canvas, s.cel);
        b.cel.texture.needsUpdate = true;
        b.cel.painted = s.cel.strokes;
      }
    }
    this.defaultLights.visible = !doc.scene.objects.some((o) => o.shape.kind === 'light');
    if (this.selection) {
      this.group.remove(this.selection);
      this.selection.dispose();
      this.selection = null;
    }
    const sel = options.selected ? this.built.get(options.selected) : undefined;
    if (sel && this.options.glyphs) {
      this.group.updateMatrixWorld(true);
      this.selection = new THREE.BoxHelper(sel.node, 0x4c8dff);
      this.group.add(this.selection);
    }
    return scene;
  }

  private rebuild(doc: ProjectDocument): void {
    for (const b of this.built.values()) {
      this.group.remove(b.node);
      b.node.traverse((o) => {
        if (o instanceof THREE.Mesh || o instanceof THREE.Line) {
          o.geometry.dispose();
          (o.material as THREE.Material).dispose();
        }
      });
    }
    this.built.clear();
    const meshes = new Map(doc.scene.meshes.map((m) => [m.id, m]));
    for (const o of doc.scene.objects) {
      const b = this.build(o, meshes, doc.scene.camera);
      b.node.matrixAutoUpdate = false;
      b.node.name = o.name;
      b.node.userData.objectId = o.id;
      if (this.options.xray) b.node.traverse((x) => (x.renderOrder = COSTUME_ORDER));
      this.group.add(b.node);
      this.built.set(o.id, b);
    }
    this.builtFrom = { objects: doc.scene.objects, meshes: doc.scene.meshes, camera: doc.scene.camera };
  }

  private build(o: SceneObject, meshes: Map<string, ProjectDocument['scene']['meshes'][number]>, sheet: { width: number; height: number }): Built {
    const shape = o.shape;
    const lit = () => {
      const m = new THREE.MeshStandardMaterial({ roughness: 0.7, metalness: 0, opacity: o.material.opacity, transparent: o.material.opacity < 1 });
      if (o.material.texture) {
        // A texture kept in the project as a data URL (imported with a glTF mesh). glTF's uv
        // origin is the top-left, as the loader that produced these uvs assumed.
        const tex = new THREE.TextureLoader().load(o.material.texture);
        tex.colorSpace = THREE.SRGBColorSpace;
        tex.flipY = false;
        m.map = tex;
      }
      return m;
    };
    const solid = (geometry: THREE.BufferGeometry, material: THREE.MeshStandardMaterial): Built => {
      const mesh = new THREE.Mesh(geometry, material);
      mesh.castShadow = mesh.receiveShadow = this.options.shadows;
      return { node: mesh, material, light: null };
    };
    if (isPrimitiveShape(shape)) return solid(bufferGeometry(primitiveMesh(shape)), lit());
    switch (shape.kind) {
      case 'mesh': {
        const m = meshes.get(shape.mesh);
        return m ? solid(bufferGeometry(m), lit()) : { node: new THREE.Object3D(), material: null, light: null };
      }
      case 'polygon': {
        const material = lit();
        material.side = THREE.DoubleSide;
        const node = shape.overlay ? new THREE.Object3D() : solid(new THREE.ShapeGeometry(new THREE.Shape(shape.points.map(([x, y]) => new THREE.Vector2(x, y)))), material).node;
        return { node, material, light: null };
      }
      case 'text': {
        const material = new THREE.MeshBasicMaterial({ side: THREE.DoubleSide, depthWrite: false });
        return { node: shape.overlay ? new THREE.Object3D() : textPlane(shape.text, shape.size, material), material, light: null };
      }
      case 'image': {
        const material = new THREE.MeshBasicMaterial({ side: THREE.DoubleSide, transparent: true });
        if (!shape.overlay) {
          const tex = new THREE.TextureLoader().load(shape.image);
          tex.colorSpace = THREE.SRGBColorSpace;
          material.map = tex;
        }
        const node = shape.overlay ? new THREE.Object3D() : new THREE.Mesh(new THREE.PlaneGeometry(shape.width, shape.height), material);
        return { node, material, light: null };
      }
      case 'cel': {
        // Unlit like the light table, transparent between the strokes; depth is not written so
        // a cel never hides what stands behind its empty paper.
        const material = new THREE.MeshBasicMaterial({ side: THREE.DoubleSide, transparent: true, depthWrite: false, opacity: o.material.opacity });
        if (shape.overlay) return { node: new THREE.Object3D(), material, light: null };
        const canvas = document.createElement('canvas');
        const texture = new THREE.CanvasTexture(canvas);
        texture.colorSpace = THREE.SRGBColorSpace;
        material.map = texture;
        const plane = new THREE.Mesh(new THREE.PlaneGeometry(shape.width, (shape.width * sheet.height) / sheet.width), material);
        return { node: plane, material, light: null, cel: { canvas, texture, painted: null } };
      }
      case 'camera':
        return { node: this.options.glyphs ? cameraGlyph() : new THREE.Object3D(), material: null, light: null };
      case 'light': {
        const node = new THREE.Object3D();
        let light: THREE.Light;
        if (shape.light === 'ambient') light = new THREE.AmbientLight(0xffffff, shape.intensity);
        else if (shape.light === 'point') {
          const p = new THREE.PointLight(0xffffff, shape.intensity, 0, 2);
          p.castShadow = this.options.shadows && shape.castShadow;
          light = p;
        } else {
          const d = new THREE.DirectionalLight(0xffffff, shape.intensity);
          d.castShadow = this.options.shadows && shape.castShadow;
          d.shadow.mapSize.set(1024, 1024);
          Object.assign(d.shadow.camera, { left: -3, right: 3, top: 3, bottom: -3, near: 0.1, far: 30 });
          // Shines down the object's −Z: it sits at the object's origin (three.js puts a new
          // directional light one metre up) and its target rides one metre ahead.
          d.position.set(0, 0, 0);
          d.target.position.set(0, 0, -1);
          node.add(d.target);
          light = d;
        }
        node.add(light);
        if (this.options.glyphs) node.add(new THREE.Mesh(new THREE.SphereGeometry(0.05, 8, 6), new THREE.MeshBasicMaterial({ color: 0xffe14c })));
        return { node, material: null, light };
      }
      case 'group':
        return { node: new THREE.Object3D(), material: null, light: null };
    }
  }
}
