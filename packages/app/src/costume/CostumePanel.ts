import {
  CHANNELS,
  drawingStart,
  hexToRgb,
  INTERPOLATIONS,
  makeKey,
  reparentObject,
  rgbToHex,
  sampleTrack,
  updateObject,
  type Channel,
  type Interpolation,
  type Key,
  type ObjectEditResult,
  type ProjectDocument,
  type SceneObject,
  type Vec3,
} from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import type { Session } from '../state/Session.ts';
import { h } from '../ui/dom.ts';
import { showFrameUnderFocus } from '../ui/showFrameUnderFocus.ts';
import type { CostumeSession, CostumeSessionState } from './CostumeSession.ts';
import { editChannel } from './channelEdits.ts';
import { NEW_OBJECT_KINDS, type NewObjectKind } from './newObjects.ts';

/** What the panel asks its workspace to do. */
export interface CostumePanelActions {
  add(kind: NewObjectKind): void;
  importMesh(): void;
  importImage(): void;
  edit(label: string, fn: (d: ProjectDocument) => ObjectEditResult, coalesce?: string): void;
  snapToSegment(segmentId: string, radius: number | undefined): void;
  snapToPoint(pointId: string): void;
  remove(): void;
  openShot(): void;
}

const fmt = (v: number) => String(Math.round(v * 1e4) / 1e4);

/** The value a channel shows at `time`: its keys' curve, or the object's own value. */
export function channelValue(o: SceneObject, channel: Channel, time: number): number[] {
  const keyed = sampleTrack(o.tracks[channel], time);
  if (keyed) return keyed;
  switch (channel) {
    case 'position':
    case 'rotation':
    case 'scale':
      return [...o.transform[channel]];
    case 'visible':
      return [o.visible ? 1 : 0];
    case 'color':
      return [...hexToRgb(o.material.color)];
    case 'twist':
      return [0];
  }
}

/**
 * The costume panel: add solids, groups, cameras, lights and 2D objects or import meshes; the
 * object list; and the selected object's editor — name, parent (world, an object, or a segment:
 * the segment hookup), snapping onto a segment or a point, shape sizes, transform, colour,
 * visibility and twist, keys for each channel with their interpolation, eases and TCB, and the
 * render camera. A channel that has keys is edited by keying it at the current frame (auto-key);
 * one without keys edits the object's own value.
 */
export class CostumePanel {
  readonly element: HTMLElement;
  private body: HTMLElement;
  /** The project as the list and editor were last built from. */
  private shown: ProjectDocument | null = null;
  /** The field last typed in: what it holds outlives a rebuild under it. */
  private typedIn: EventTarget | null = null;

  constructor(
    private store: DocumentStore,
    private session: Session,
    private costume: CostumeSession,
    private actions: CostumePanelActions,
  ) {
    const kind = h('select', { class: 'costume-kind', 'aria-label': 'Kind of object to add' }, ...NEW_OBJECT_KINDS.map((k) => h('option', { value: k.kind }, k.label)));
    this.body = h('div', { class: 'costume-body' });
    const gizmo = h('select', { dataset: { field: 'gizmo' }, onchange: () => costume.set({ gizmo: gizmo.value as CostumeSessionState['gizmo'] }) },
      h('option', { value: 'translate' }, 'move'), h('option', { value: 'rotate' }, 'turn'), h('option', { value: 'scale' }, 'scale'), h('option', { value: 'off' }, 'off'));
    gizmo.value = costume.state.gizmo;
    this.element = h(
      'section',
      { class: 'panel costume-panel', dataset: { panel: 'costume' } },
      h('h2', {}, 'Costume & shot'),
      h('div', { class: 'row' },
        kind,
        h('button', { class: 'small', dataset: { action: 'add-object' }, onclick: () => actions.add(kind.value as NewObjectKind) }, 'Add'),
        h('button', { class: 'small', title: 'Import an OBJ, glTF or GLB mesh', onclick: () => actions.importMesh() }, 'Mesh…'),
        h('button', { class: 'small', title: 'Add an image (PNG, JPEG) as a flat 2D object', onclick: () => actions.importImage() }, 'Image…'),
      ),
      h('div', { class: 'row' },
        h('label', { class: 'view3d-check', title: 'The gizmo on the selected object, in the View mode of the 3D views' }, 'Gizmo', gizmo),
        h('label', { class: 'view3d-check', title: 'Show the skeleton in the 3D views (Shift+S)' }, this.checkbox('skeleton', () => costume.state.skeleton, (v) => costume.set({ skeleton: v })), 'Skeleton'),
        h('label', { class: 'view3d-check', title: "Shadows from the scene's lights in the 3D views, as in the shot (Shift+L)" }, this.checkbox('shadows', () => costume.state.shadows, (v) => costume.set({ shadows: v })), 'Shadows'),
        h('label', { class: 'view3d-check', title: 'Tint costume pieces that interpenetrate (Shift+I)' }, this.checkbox('overlay', () => costume.state.overlay, (v) => costume.set({ overlay: v })), 'Show intersections'),
        h('label', { class: 'view3d-check', title: 'Perspective views look through the render camera: play to see the shot there (Shift+C)' }, this.checkbox('follow', () => costume.state.follow, (v) => costume.set({ follow: v })), 'Views through render camera'),
        h('button', { class: 'small', dataset: { action: 'open-shot' }, onclick: () => actions.openShot() }, 'Play / export shot…'),
      ),
      this.body,
    );
    store.subscribe(() => this.refresh());
    // The editor's controls write to the frame it was built on: it is rebuilt on every frame
    // change, a field being typed in committed first.
    session.subscribe((_, changed) => changed.has('frame') && showFrameUnderFocus(this.body, () => this.refresh()));
    costume.subscribe(() => this.refresh());
    // A field committed with Enter keeps the focus, and refresh leaves a focused field alone, so
    // the editor went on showing the object as it was (a key button ◇ over a key just made).
    // After a field's change that edited the project, once the focus has settled, the editor is
    // rebuilt and the focus put back where it is — if it is on a field (Enter keeps it, Tab moves
    // it on): not under a press on a button, which the rebuild would take away before its click.
    // (Caught before the field's own handler, to see whether that edits; a field that only holds
    // a value for a button, such as the snap radius, keeps what was typed. One let go by a frame
    // change has been rebuilt already, its text selected for the new frame, which a rebuild now
    // would take away.)
    // The rebuild may come after the focus has moved on to another field (a busy page runs the
    // timer late): text typed there since is carried into the rebuilt field, and one not typed in
    // yet has its text selected, as Tab leaves it (a caret put back at the start would have the
    // next keys typed in front of the old value).
    this.body.addEventListener('input', (e) => (this.typedIn = e.target));
    this.body.addEventListener(
      'change',
      (e) => {
        if (!(e.target instanceof HTMLInputElement)) return;
        const before = this.store.document;
        setTimeout(() => {
          const now = document.activeElement;
          if (this.store.document === before || this.shown === this.store.document || !(now instanceof HTMLInputElement) || !this.body.contains(now) || !now.dataset.field) return;
          const field = now.dataset.field;
          const typed = now !== e.target && now === this.typedIn ? now.value : null;
          this.refresh(true);
          const again = this.body.querySelector<HTMLInputElement>(`input[data-field="${field}"]`);
          again?.focus();
          if (again && typed !== null) {
            again.value = typed;
            this.typedIn = again;
          } else if (again && now !== e.target) again.select();
        });
      },
      true,
    );
    this.refresh();
  }

  private checkbox(name: string, get: () => boolean, set: (v: boolean) => void): HTMLInputElement {
    const c = h('input', { type: 'checkbox', checked: get(), dataset: { toggle: name }, onchange: () => set(c.checked) });
    // Shortcuts flip the same switches.
    this.costume.subscribe(() => (c.checked = get()));
    return c;
  }

  private get time(): number {
    return drawingStart(this.store.document, this.session.state.frame);
  }

  /** Rebuilds the list and editor, unless the user is typing in them (and not `force`d). */
  refresh(force = false): void {
    const focused = document.activeElement;
    if (!force && focused instanceof HTMLInputElement && this.body.contains(focused) && (focused.type === 'text' || focused.type === 'number')) return;
    const doc = this.store.document;
    this.shown = doc;
    const sel = doc.scene.objects.find((o) => o.id === this.costume.state.selected) ?? null;
    const list = h(
      'div',
      { class: 'costume-list' },
      ...doc.scene.objects.map((o) =>
        h('button', { class: `costume-item${o.id === sel?.id ? ' active' : ''}`, dataset: { object: o.id }, onclick: () => this.costume.set({ selected: o.id }) },
          `${o.name}`, h('span', { class: 'muted' }, ` ${o.shape.kind}${doc.scene.renderCamera === o.id ? ' · render' : ''}`)),
      ),
    );
    const renderSelect = h('select', {
      dataset: { field: 'renderCamera' },
      onchange: () => this.actions.edit('Set render camera', (d) => ({ ok: true, document: { ...d, scene: { ...d.scene, renderCamera: renderSelect.value || null } } })),
    }, h('option', { value: '' }, 'Drawing camera'), ...doc.scene.objects.filter((o) => o.shape.kind === 'camera').map((o) => h('option', { value: o.id }, o.name)));
    renderSelect.value = doc.scene.renderCamera ?? '';
    this.body.replaceChildren(
      h('label', { class: 'field' }, h('span', {}, 'Render through'), renderSelect),
      list,
      sel ? this.editor(doc, sel) : h('p', { class: 'muted' }, 'Add an object, or pick one in the list or a view.'),
    );
  }

  private editor(doc: ProjectDocument, o: SceneObject): HTMLElement {
    const t = this.time;
    const id = o.id;
    // The object as it is now, for what a control writes: the editor is not rebuilt while a field
    // has focus (a field committed with Enter keeps it), and writing from `o` put back what the
    // edits since had changed (ease in set, then ease out set, put ease in back).
    const cur = () => this.store.document.scene.objects.find((x) => x.id === id) ?? o;
    const edit = (label: string, patch: Partial<SceneObject>) => this.actions.edit(label, (d) => updateObject(d, id, patch), `${label}:${id}`);
    const text = (field: string, value: string, onchange: (v: string) => void) => {
      const input = h('input', { type: 'text', value, dataset: { field }, onchange: () => onchange(input.value) });
      return input;
    };
    const num = (field: string, value: number, onchange: (v: number) => void, step = '0.01') => {
      // An emptied field (or one holding "-", which a number input reports as empty) is no number:
      // it gets its value back rather than committing the 0 that Number('') is.
      const commit = () => {
        const v = input.value.trim() === '' ? NaN : Number(input.value);
        if (Number.isFinite(v)) onchange(v);
        else input.value = fmt(value);
      };
      const input = h('input', { type: 'number', step, value: fmt(value), dataset: { field }, onchange: commit });
      return input;
    };
    const row = (label: string, ...inputs: Node[]) => h('div', { class: 'field costume-field' }, h('span', {}, label), ...inputs);

    const setChannel = (channel: Channel, value: number[]) => this.actions.edit(`Set ${channel}`, (d) => editChannel(d, id, channel, value, t), `${channel}:${id}`);
    const vecRow = (channel: 'position' | 'rotation' | 'scale', label: string) => {
      const v = channelValue(o, channel, t);
      // The other components as they are when this one changes: the panel is not rebuilt while a field has focus.
      const now = () => channelValue(this.store.document.scene.objects.find((x) => x.id === id) ?? o, channel, t);
      return row(label, ...v.map((x, k) => num(`${channel}.${k}`, x, (nv) => setChannel(channel, now().map((old, m) => (m === k ? nv : old))), channel === 'rotation' ? '1' : '0.01')));
    };
    const keyButtons = h(
      'div',
      { class: 'costume-keys' },
      ...(Object.keys(CHANNELS) as Channel[]).map((channel) => {
        const has = o.tracks[channel].some((k) => Math.abs(k.time - t) < 1e-6);
        return h('button', {
          class: `small${has ? ' on' : ''}`,
          dataset: { key: channel },
          title: has ? `Delete the ${channel} key at this frame` : `Key ${channel} at this frame`,
          // As labelled: ◆ deletes the key, ◇ keys the value now (over a key made since, by typing).
          onclick: () => {
            const { tracks } = cur();
            const others = tracks[channel].filter((k) => Math.abs(k.time - t) >= 1e-6);
            if (has) edit(`Delete ${channel} key`, { tracks: { ...tracks, [channel]: others } });
            else {
              const key = makeKey(t, channelValue(cur(), channel, t), { interpolation: channel === 'visible' ? 'step' : 'smooth' });
              edit(`Key ${channel}`, { tracks: { ...tracks, [channel]: [...others, key].sort((a, b) => a.time - b.time) } });
            }
          },
        }, `${has ? '◆' : '◇'} ${channel}`);
      }),
    );

    // The keys at this frame: one set of interpolation controls applies to all of them.
    const here = (Object.keys(CHANNELS) as Channel[]).flatMap((c) => o.tracks[c].filter((k) => Math.abs(k.time - t) < 1e-6).map((k) => ({ c, k })));
    const shapeKeys = (patch: Partial<Key>) => {
      const tracks = { ...cur().tracks };
      for (const c of Object.keys(CHANNELS) as Channel[]) tracks[c] = tracks[c].map((k) => (Math.abs(k.time - t) < 1e-6 ? { ...k, ...patch, interpolation: c === 'visible' ? 'step' : (patch.interpolation ?? k.interpolation) } : k));
      edit('Shape keys', { tracks });
    };
    let keyShape: Node = h('p', { class: 'muted' }, 'No key on this frame.');
    if (here.length) {
      const k0 = here.find((x) => x.c !== 'visible')?.k ?? here[0].k;
      const interp = h('select', { dataset: { field: 'interpolation' }, onchange: () => shapeKeys({ interpolation: interp.value as Interpolation }) }, ...INTERPOLATIONS.map((i) => h('option', { value: i }, i)));
      interp.value = k0.interpolation;
      keyShape = h('div', {},
        row('Interpolation', interp),
        row('Ease in / out', num('easeIn', k0.easeIn, (v) => shapeKeys({ easeIn: clamp(v, 0, 1) }), '0.1'), num('easeOut', k0.easeOut, (v) => shapeKeys({ easeOut: clamp(v, 0, 1) }), '0.1')),
        row('T / C / B', num('tension', k0.tension, (v) => shapeKeys({ tension: clamp(v, -1, 1) }), '0.1'), num('continuity', k0.continuity, (v) => shapeKeys({ continuity: clamp(v, -1, 1) }), '0.1'), num('bias', k0.bias, (v) => shapeKeys({ bias: clamp(v, -1, 1) }), '0.1')),
      );
    }

    const parent = h('select', {
      dataset: { field: 'parent' },
      onchange: () => {
        const [kind, pid] = parent.value.split(':');
        // The object stays where it is on this frame: its transform (and keys) are re-expressed from the new parent.
        this.actions.edit('Set parent', (d) => reparentObject(d, id, kind === 'world' ? null : { kind: kind as 'object' | 'segment', id: pid }, t));
      },
    },
    h('option', { value: 'world:' }, 'World'),
    ...doc.scene.objects.filter((x) => x.id !== id).map((x) => h('option', { value: `object:${x.id}` }, `Object: ${x.name}`)),
    ...doc.scene.skeleton.segments.map((s) => h('option', { value: `segment:${s.id}` }, `Segment: ${pointName(doc, s.a)}–${pointName(doc, s.b)}`)));
    parent.value = o.parent ? `${o.parent.kind}:${o.parent.id}` : 'world:';

    const segSelect = h('select', { dataset: { field: 'snapSegment' } }, ...doc.scene.skeleton.segments.map((s) => h('option', { value: s.id }, `${pointName(doc, s.a)}–${pointName(doc, s.b)}`)));
    if (o.parent?.kind === 'segment') segSelect.value = o.parent.id;
    const pointSelect = h('select', { dataset: { field: 'snapPoint' } }, ...doc.scene.skeleton.points.map((p) => h('option', { value: p.id }, p.name)));
    const round = o.shape.kind === 'sphere' || o.shape.kind === 'cylinder' || o.shape.kind === 'capsule' || o.shape.kind === 'cone';
    const snapRadius = h('input', { type: 'number', step: '0.01', value: round ? fmt((o.shape as { radius: number }).radius) : '', dataset: { field: 'snapRadius' }, placeholder: 'radius' });

    const colour = h('input', { type: 'color', value: rgbToHex(channelValue(o, 'color', t) as Vec3), dataset: { field: 'color' }, onchange: () => setChannel('color', [...hexToRgb(colour.value)]) });
    const visible = h('input', { type: 'checkbox', checked: channelValue(o, 'visible', t)[0] >= 0.5, dataset: { field: 'visible' }, onchange: () => setChannel('visible', [visible.checked ? 1 : 0]) });

    return h(
      'div',
      { class: 'costume-editor', dataset: { selected: id } },
      row('Name', text('name', o.name, (v) => edit('Rename object', { name: v.trim() || o.name }))),
      row('Parent', parent),
      segSelect.options.length ? row('Snap onto', segSelect, snapRadius, h('button', { class: 'small', dataset: { action: 'snap-segment' }, onclick: () => this.actions.snapToSegment(segSelect.value, snapRadius.value === '' ? undefined : Number(snapRadius.value)) }, 'Segment')) : null,
      pointSelect.options.length ? row('Snap onto', pointSelect, h('button', { class: 'small', dataset: { action: 'snap-point' }, onclick: () => this.actions.snapToPoint(pointSelect.value) }, 'Point')) : null,
      this.shapeFields(o, num, row, (patch) => edit('Change shape', { shape: { ...cur().shape, ...patch } as SceneObject['shape'] }), () => cur().shape),
      vecRow('position', 'Position (m)'),
      vecRow('rotation', 'Rotation (°)'),
      vecRow('scale', 'Scale'),
      o.parent?.kind === 'segment' ? row('Twist (°)', num('twist', channelValue(o, 'twist', t)[0], (v) => setChannel('twist', [v]), '1')) : null,
      row('Colour, shown', colour, visible),
      row('Opacity', num('opacity', o.material.opacity, (v) => edit('Opacity', { material: { ...o.material, opacity: clamp(v, 0, 1) } }), '0.1')),
      h('div', { class: 'muted small-print' }, `Keys at screen frame ${t}:`),
      keyButtons,
      keyShape,
      h('div', { class: 'row' },
        o.shape.kind === 'camera' ? h('button', { class: 'small', onclick: () => this.actions.edit('Set render camera', (d) => ({ ok: true, document: { ...d, scene: { ...d.scene, renderCamera: id } } })) }, 'Render through it') : null,
        h('button', { class: 'small danger', dataset: { action: 'delete-object' }, onclick: () => this.actions.remove() }, 'Delete object')),
    );
  }

  private shapeFields(
    o: SceneObject,
    num: (field: string, value: number, onchange: (v: number) => void, step?: string) => HTMLInputElement,
    row: (label: string, ...inputs: Node[]) => HTMLElement,
    /** Merges `patch` into the shape as it is now. */
    set: (patch: Partial<Record<string, unknown>>) => void,
    /** The shape as it is now. */
    now: () => SceneObject['shape'],
  ): HTMLElement | null {
    const s = o.shape;
    const pos = (v: number) => Math.max(1e-4, v);
    switch (s.kind) {
      case 'sphere':
        return row('Radius', num('radius', s.radius, (v) => set({ radius: pos(v) })));
      case 'cylinder':
      case 'capsule':
      case 'cone':
        return row('Radius, length', num('radius', s.radius, (v) => set({ radius: pos(v) })), num('length', s.length, (v) => set({ length: pos(v) })));
      case 'box':
        return row('Size', ...s.size.map((x, k) => num(`size.${k}`, x, (v) => set({ size: (now() as typeof s).size.map((y, m) => (m === k ? pos(v) : y)) as Vec3 }))));
      case 'camera': {
        const proj = h('select', { dataset: { field: 'projection' }, onchange: () => set({ projection: proj.value as 'perspective' | 'orthographic' }) }, h('option', { value: 'perspective' }, 'Perspective'), h('option', { value: 'orthographic' }, 'Orthographic'));
        proj.value = s.projection;
        return h('div', {}, row('Projection', proj), row('FOV° / view height', num('fovY', s.fovY, (v) => set({ fovY: clamp(v, 1, 170) }), '1'), num('viewHeight', s.viewHeight, (v) => set({ viewHeight: pos(v) }))));
      }
      case 'light': {
        const kind = h('select', { dataset: { field: 'light' }, onchange: () => set({ light: kind.value as 'directional' | 'point' | 'ambient' }) }, ...['directional', 'point', 'ambient'].map((k) => h('option', { value: k }, k)));
        kind.value = s.light;
        const shadow = h('input', { type: 'checkbox', checked: s.castShadow, dataset: { field: 'castShadow' }, onchange: () => set({ castShadow: shadow.checked }) });
        return h('div', {}, row('Light', kind, shadow, h('span', {}, 'shadows')), row('Intensity', num('intensity', s.intensity, (v) => set({ intensity: Math.max(0, v) }), '0.1')));
      }
      case 'text': {
        const input = h('input', { type: 'text', value: s.text, dataset: { field: 'text' }, onchange: () => set({ text: input.value }) });
        const overlay = h('input', { type: 'checkbox', checked: s.overlay, dataset: { field: 'overlay' }, onchange: () => set({ overlay: overlay.checked }) });
        return h('div', {}, row('Text', input), row('Size, overlay', num('size', s.size, (v) => set({ size: pos(v) })), overlay));
      }
      case 'cel': {
        const layer = h('select', { dataset: { field: 'celLayer' }, onchange: () => set({ layer: layer.value as 'rough' | 'clean' }) }, h('option', { value: 'clean' }, 'clean'), h('option', { value: 'rough' }, 'rough'));
        layer.value = s.layer;
        const overlay = h('input', { type: 'checkbox', checked: s.overlay, dataset: { field: 'overlay' }, onchange: () => set({ overlay: overlay.checked }) });
        return h('div', {},
          row('Drawing layer', layer),
          row(s.overlay ? 'Width (screen heights)' : 'Width (m)', num('celWidth', s.width, (v) => set({ width: pos(v) }))),
          row('Offset (frames), overlay', num('celOffset', s.offset, (v) => set({ offset: Math.round(v) }), '1'), overlay));
      }
      case 'image':
      case 'polygon': {
        const overlay = h('input', { type: 'checkbox', checked: s.overlay, dataset: { field: 'overlay' }, onchange: () => set({ overlay: overlay.checked }) });
        return row('Overlay on the shot', overlay);
      }
      default:
        return null;
    }
  }
}

function clamp(v: number, lo: number, hi: number): number {
  return Math.max(lo, Math.min(hi, v));
}

function pointName(doc: ProjectDocument, id: string): string {
  return doc.scene.skeleton.points.find((p) => p.id === id)?.name ?? id;
}
