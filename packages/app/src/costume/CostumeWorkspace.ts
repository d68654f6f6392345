import * as THREE from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import {
  addObject,
  drawingStart,
  eulerXYZFromQuat,
  makeObject,
  mat4Decompose,
  mat4InvertAffine,
  mat4Multiply,
  removeObjectInPlace,
  renderCameraAt,
  snapToPoint,
  snapToSegment,
  type Camera,
  type Channel,
  type ObjectEditResult,
  type ProjectDocument,
  type Quat,
  type WorldPoint,
} from '@flipbook3d/core';
import { CurveEditor } from '../animation/CurveEditor.ts';
import { ShotDialog } from '../render/ShotDialog.ts';
import type { DocumentStore } from '../state/DocumentStore.ts';
import { newId } from '../state/newId.ts';
import type { Session } from '../state/Session.ts';
import type { Command } from '../ui/commands.ts';
import { h } from '../ui/dom.ts';
import type { BuildWorkspace } from '../viewport/BuildWorkspace.ts';
import type { Viewport } from '../viewport/Viewport.ts';
import { editChannel } from './channelEdits.ts';
import { CostumeLayer } from './CostumeLayer.ts';
import { CostumePanel } from './CostumePanel.ts';
import { CostumeSession } from './CostumeSession.ts';
import { newObject, type NewObjectKind } from './newObjects.ts';
import { ObjectKeyTrack } from './ObjectKeyTrack.ts';
import './costume.css';

/** Largest image file added as a 2D object (it is kept inside the project as a data URL). */
const MAX_IMAGE_BYTES = 4 * 1024 * 1024;

/**
 * The costume and shot workspace: the scene objects shown in every 3D viewport (following the
 * skeleton and their keys at the current frame), the costume panel, the selection's keys on the
 * timeline and its curve editor, a move/rotate/scale gizmo in the viewport under the pointer
 * (in the View mode, so it never fights skeleton drawing), mesh and image import, and the shot
 * window (play and export). Every change goes through the document store.
 */
export class CostumeWorkspace {
  readonly session = new CostumeSession();
  readonly layer = new CostumeLayer({ glyphs: true, shadows: false, xray: true });
  readonly panel: CostumePanel;
  readonly keys: ObjectKeyTrack;
  readonly curves: CurveEditor;
  readonly shot: ShotDialog;
  private gizmo: TransformControls | null = null;
  private gizmoView: Viewport | null = null;
  private proxy = new THREE.Object3D();
  private meshInput: HTMLInputElement;
  private imageInput: HTMLInputElement;
  readonly inputs: HTMLElement;
  /** The view switches' shortcuts (skeleton, shadows, intersections, render camera), for the key handler and the help. */
  readonly commands: Command[];
  /** While playing: playback's continuous screen time and the skeleton's pose then (see {@link setPlayback}). */
  private playback: { time: number; pose: WorldPoint[] | null } | null = null;

  constructor(
    private store: DocumentStore,
    private appSession: Session,
    private build: BuildWorkspace,
    private notify: (m: string) => void,
  ) {
    build.content.context.add(this.layer.group);
    build.content.scene.add(this.proxy);
    this.shot = new ShotDialog(store, notify);
    this.meshInput = h('input', { type: 'file', accept: '.obj,.gltf,.glb', hidden: true, onchange: () => void this.importMesh() });
    this.imageInput = h('input', { type: 'file', accept: 'image/*', hidden: true, onchange: () => void this.importImage() });
    this.inputs = h('div', { hidden: true }, this.meshInput, this.imageInput);
    this.panel = new CostumePanel(store, appSession, this.session, {
      add: (kind) => this.add(kind),
      importMesh: () => this.meshInput.click(),
      importImage: () => this.imageInput.click(),
      edit: (label, fn, coalesce) => this.edit(label, fn, coalesce),
      snapToSegment: (segmentId, radius) => this.selected && this.edit('Snap onto segment', (d) => snapToSegment(d, this.selected!, segmentId, radius)),
      snapToPoint: (pointId) => this.selected && this.edit('Snap onto point', (d) => snapToPoint(d, this.selected!, pointId)),
      remove: () => this.remove(),
      openShot: () => this.shot.open(),
    });
    this.keys = new ObjectKeyTrack(store, appSession, this.session);
    this.curves = new CurveEditor(store, appSession, this.session);
    this.panel.element.append(this.curves.element);

    store.subscribe((change) => {
      if (this.selected && !change.document.scene.objects.some((o) => o.id === this.selected)) this.session.set({ selected: null });
      this.sync();
    });
    appSession.subscribe((_, changed) => changed.has('frame') && this.sync());
    // Before the sync below, so a shadow switch rebuilds the pieces in that same sync.
    this.session.subscribe(() => this.showView());
    this.session.subscribe(() => this.sync());
    build.skel.subscribe((_, changed) => changed.has('mode') && this.placeGizmo());
    for (const v of build.viewports) {
      v.element.addEventListener('pointerenter', () => this.useGizmoIn(v));
      v.canvas.addEventListener('dblclick', (e) => this.pick(v, e));
    }
    this.commands = this.buildCommands();
    this.showView();
    this.sync();
  }

  /**
   * The view switches in every 3D viewport, with the shot window's own means: shadows through the
   * costume layer (lights that cast them, pieces casting and taking them, the floor under them),
   * and the skeleton — the built one and the posed figure — shown or hidden.
   */
  private showView(): void {
    const { shadows, skeleton } = this.session.state;
    this.layer.setShadows(shadows);
    this.build.content.armature.visible = skeleton;
    this.build.invalidate();
  }

  private buildCommands(): Command[] {
    const flip = (key: 'skeleton' | 'shadows' | 'overlay' | 'follow') => () => this.session.set({ [key]: !this.session.state[key] });
    return [
      { id: 'viewSkeleton', group: 'View', label: 'Show / hide the skeleton in the 3D views', keys: ['Shift+S'], run: flip('skeleton') },
      { id: 'viewShadows', group: 'View', label: "Shadows from the scene's lights in the 3D views", keys: ['Shift+L'], run: flip('shadows') },
      { id: 'viewIntersections', group: 'View', label: 'Tint costume pieces that interpenetrate', keys: ['Shift+I'], run: flip('overlay') },
      { id: 'viewRenderCamera', group: 'View', label: 'Perspective views look through the render camera', keys: ['Shift+C'], run: flip('follow') },
    ];
  }

  get selected(): string | null {
    return this.session.state.selected;
  }

  /** The screen time edits go to: the current drawing's first screen frame. */
  get time(): number {
    return drawingStart(this.store.document, this.appSession.state.frame);
  }

  /**
   * Playback's continuous screen time and the pose the figure shows then (null: the drawing's), or
   * null when it stops: while playing, keys and what rides the skeleton move between screen frames.
   */
  setPlayback(playback: { time: number; pose: WorldPoint[] | null } | null): void {
    this.playback = playback;
    this.sync();
  }

  /** Applies an object edit, or shows why it was refused. */
  edit(label: string, fn: (d: ProjectDocument) => ObjectEditResult, coalesce?: string): boolean {
    const r = fn(this.store.document);
    if (!r.ok) {
      this.notify(r.message);
      return false;
    }
    this.store.apply(label, () => r.document, coalesce);
    return true;
  }

  /** Adds a new object of `kind` and selects it. */
  add(kind: NewObjectKind): string {
    const id = newId();
    const count = this.store.document.scene.objects.length + 1;
    this.edit(`Add ${kind}`, (d) => addObject(d, newObject(kind, id, count, d.scene.camera)));
    this.session.set({ selected: id });
    return id;
  }

  private remove(): void {
    const id = this.selected;
    // Its children hang from its parent after, where they are now.
    if (id && this.edit('Delete object', (d) => removeObjectInPlace(d, id, this.time))) this.session.set({ selected: null });
  }

  /** Places the layer at the current frame (and the following views' cameras), then re-renders the views. */
  private sync(): void {
    const doc = this.store.document;
    // While playing, the views show playback's own time, between screen frames too.
    const pose = this.playback?.pose ?? undefined;
    const scene = this.layer.sync(doc, this.playback?.time ?? this.time, { selected: this.selected, overlay: this.session.state.overlay, pose });
    if (this.session.state.follow) this.follow(renderCameraAt(doc, scene));
    this.placeGizmo();
    this.build.invalidate();
  }

  /** Puts every perspective view's camera where the render camera is (its lens too, if perspective). */
  private follow(cam: Camera): void {
    for (const v of this.build.viewports) {
      if (v.kind !== 'perspective') continue;
      const c = v.camera() as THREE.PerspectiveCamera;
      c.position.set(...cam.position);
      c.up.set(...cam.up);
      v.orbit.target.set(...cam.target);
      c.lookAt(...cam.target);
      if (cam.projection === 'perspective' && c.fov !== cam.fovY) {
        c.fov = cam.fovY;
        c.updateProjectionMatrix();
      }
      c.updateMatrixWorld();
    }
  }

  private async importMesh(): Promise<void> {
    const file = this.meshInput.files?.[0];
    this.meshInput.value = '';
    if (!file) return;
    // Loaded on first use: the glTF loader is a large part of the bundle.
    const { importMeshFile } = await import('./meshImport.ts');
    const r = await importMeshFile(file);
    if (!r.ok) return this.notify(r.error);
    const meshId = newId();
    const id = newId();
    const o = makeObject(id, file.name.replace(/\.[^.]+$/, ''), { kind: 'mesh', mesh: meshId });
    if (r.color) o.material.color = r.color;
    if (r.texture) o.material = { ...o.material, color: '#ffffff', texture: r.texture };
    const done = this.edit('Import mesh', (d) => addObject({ ...d, scene: { ...d.scene, meshes: [...d.scene.meshes, { id: meshId, ...r.mesh }] } }, o));
    if (done) this.session.set({ selected: id });
    for (const n of r.notes) this.notify(n);
  }

  private async importImage(): Promise<void> {
    const file = this.imageInput.files?.[0];
    this.imageInput.value = '';
    if (!file) return;
    if (file.size > MAX_IMAGE_BYTES) return this.notify(`"${file.name}" is larger than ${MAX_IMAGE_BYTES / 1024 / 1024} MB; use a smaller image.`);
    const url = await new Promise<string>((resolve, reject) => {
      const reader = new FileReader();
      reader.onload = () => resolve(String(reader.result));
      reader.onerror = () => reject(reader.error);
      reader.readAsDataURL(file);
    });
    const img = new Image();
    img.src = url;
    await img.decode().catch(() => undefined);
    const aspect = img.naturalWidth && img.naturalHeight ? img.naturalWidth / img.naturalHeight : 1;
    const id = newId();
    const o = makeObject(id, file.name.replace(/\.[^.]+$/, ''), { kind: 'image', image: url, width: 0.5 * aspect, height: 0.5, overlay: false });
    o.material.color = '#ffffff';
    o.transform.position = [0, 1, 0];
    if (this.edit('Add image', (d) => addObject(d, o))) this.session.set({ selected: id });
  }

  /** Double-click in a viewport selects the object under the pointer. */
  private pick(v: Viewport, e: MouseEvent): void {
    const rect = v.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, v.camera());
    this.layer.group.updateMatrixWorld(true);
    const hit = ray.intersectObjects(this.layer.group.children, true).find((x) => {
      for (let o: THREE.Object3D | null = x.object; o; o = o.parent) if (o.userData.objectId && o.visible) return true;
      return false;
    });
    if (!hit) return;
    let o: THREE.Object3D | null = hit.object;
    while (o && !o.userData.objectId) o = o.parent;
    if (o) this.session.set({ selected: o.userData.objectId as string });
  }

  // ---- gizmo ----------------------------------------------------------------

  private useGizmoIn(v: Viewport): void {
    if (this.gizmo?.dragging) return;
    if (!this.gizmo) {
      this.gizmo = new TransformControls(v.camera(), v.canvas);
      this.gizmo.setSize(0.8);
      this.build.content.scene.add(this.gizmo.getHelper());
      this.gizmo.addEventListener('dragging-changed', (e) => {
        const dragging = (e as unknown as { value: boolean }).value;
        if (this.gizmoView) this.gizmoView.orbit.enabled = !dragging;
        if (dragging) this.store.beginGesture();
        else this.store.commitGesture('Move object');
      });
      this.gizmo.addEventListener('objectChange', () => this.gizmoMoved());
    } else if (this.gizmoView !== v) {
      this.gizmo.disconnect();
      this.gizmo.camera = v.camera();
      this.gizmo.connect(v.canvas);
    }
    this.gizmo.camera = v.camera();
    this.gizmoView = v;
    this.placeGizmo();
  }

  /** Puts the proxy the gizmo drags on the selected object (its world placement now). */
  private placeGizmo(): void {
    if (!this.gizmo || this.gizmo.dragging) return;
    const node = this.selected ? this.layer.nodeOf(this.selected) : undefined;
    const on = !!node && this.session.state.gizmo !== 'off' && this.build.skel.state.mode === 'view';
    if (!on) {
      this.gizmo.detach();
      return;
    }
    const d = mat4Decompose(node.matrix.toArray());
    this.proxy.position.set(...d.translation);
    this.proxy.quaternion.set(...d.rotation);
    this.proxy.scale.set(...d.scale);
    this.proxy.updateMatrixWorld(true);
    if (this.session.state.gizmo !== 'off') this.gizmo.setMode(this.session.state.gizmo);
    this.gizmo.attach(this.proxy);
  }

  /**
   * The gizmo moved the proxy to a new world placement W′: the object's new local transform is
   * P⁻¹ · W′, P being its parent's world matrix now (world · local⁻¹), written as position, Euler
   * XYZ rotation and scale — keyed at this frame where those channels have keys.
   */
  private gizmoMoved(): void {
    const id = this.selected;
    const sampled = id ? this.layer.last?.byId.get(id) : undefined;
    if (!id || !sampled) return;
    this.proxy.updateMatrixWorld(true);
    const parent = mat4Multiply(sampled.world, mat4InvertAffine(sampled.local));
    const local = mat4Decompose(mat4Multiply(mat4InvertAffine(parent), this.proxy.matrixWorld.toArray()));
    const r = (v: number) => Math.round(v * 1e5) / 1e5 || 0;
    const values: [Channel, number[]][] = [
      ['position', local.translation.map(r)],
      ['rotation', eulerXYZFromQuat(local.rotation as Quat).map(r)],
      ['scale', local.scale.map(r)],
    ];
    const t = this.time;
    this.store.preview((_, base) => {
      let d = base;
      for (const [channel, value] of values) {
        const res = editChannel(d, id, channel, value, t);
        if (res.ok) d = res.document;
      }
      return d;
    });
  }
}
