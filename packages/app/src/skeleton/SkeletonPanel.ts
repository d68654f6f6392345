import {
  resolveRigidGroups,
  segmentByEnds,
  segmentRestLength,
  SKELETON_TEMPLATES,
  type Grid,
  type SkeletonTemplate,
} from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import { h } from '../ui/dom.ts';
import type { Layout, SkeletonMode, SkeletonSession } from './SkeletonSession.ts';

/** What the panel asks the workspace to do. */
export interface SkeletonPanelActions {
  setGrid(patch: Partial<Grid>, label: string): void;
  loadTemplate(template: SkeletonTemplate): void;
  rename(pointId: string, name: string): void;
  deleteSelection(): void;
  lockSelection(): void;
  unlockSelection(): void;
  mirrorSelection(plane: MirrorPlane): void;
  /** Make the selected segments one rigid body (they meet at one point). */
  makeRigidBody(): void;
  /** Remove rigid body `index` of the skeleton's list. */
  removeRigidBody(index: number): void;
  /** The list row under the pointer, to highlight its point or segment in the views. */
  hover(point: string | null, segment: string | null): void;
  notify(message: string): void;
}

/** Planes a selection can be mirrored across. */
export type MirrorPlane = 'grid' | 'x' | 'z';

export const MODES: { mode: SkeletonMode; label: string; key: string; hint: string }[] = [
  { mode: 'view', label: 'View', key: 'Q', hint: 'Drag to orbit, right-drag to pan, wheel or pinch to zoom' },
  { mode: 'draw', label: 'Draw', key: 'S', hint: 'Drag from grid point to grid point to add a segment; near a node the line locks onto it' },
  { mode: 'move', label: 'Move', key: 'M', hint: 'Drag a node across the grid plane; click to select' },
  { mode: 'edit', label: 'Delete', key: 'X', hint: 'Click a node or segment to delete it' },
  { mode: 'grid', label: 'Grid', key: 'T', hint: 'Drag the gizmo to move the grid; T again switches move / turn' },
];

export const LAYOUTS: { layout: Layout; label: string }[] = [
  { layout: 'sheet', label: 'Light table' },
  { layout: 'sheet+3d', label: 'Table + 3D' },
  { layout: '2', label: '2 views' },
  { layout: '4', label: '4 views' },
];

const fmt = (v: number) => String(Math.round(v * 1e4) / 1e4);

function section(title: string, ...children: Node[]): HTMLElement {
  return h('section', { class: 'panel' }, h('h2', {}, title), ...children);
}

/**
 * The skeleton panel: layout and mode, templates, the numbered lists of points, segments and
 * rigid bodies with the selection's operations (rename, delete, plane-lock, unlock, mirror, make
 * a rigid body), the grid's numeric fields with snap-to-axes buttons, and the drawing camera's lens.
 */
export class SkeletonPanel {
  readonly element: HTMLElement;
  private refresh: () => void;

  constructor(store: DocumentStore, skel: SkeletonSession, actions: SkeletonPanelActions) {
    const layoutButtons = LAYOUTS.map(({ layout, label }) =>
      h('button', { class: 'small seg', dataset: { layout }, onclick: () => skel.set({ layout }) }, label),
    );
    const modeButtons = MODES.map(({ mode, label, key, hint }) =>
      h('button', { class: 'small seg', dataset: { mode }, title: `${hint} (${key})`, onclick: () => skel.set({ mode }) }, `${label} `, h('kbd', {}, key)),
    );
    const hint = h('p', { class: 'muted hint' });

    const templateSelect = h('select', { class: 'grow', 'aria-label': 'Skeleton template' }, ...SKELETON_TEMPLATES.map((t) => h('option', { value: t.id }, t.label)));
    const loadTemplate = h('button', {
      class: 'small',
      onclick: () => {
        const t = SKELETON_TEMPLATES.find((x) => x.id === templateSelect.value);
        if (t) actions.loadTemplate(t);
      },
    }, 'Load');

    const pointList = h('ol', { class: 'skel-list', dataset: { list: 'points' } });
    const segmentList = h('ol', { class: 'skel-list', dataset: { list: 'segments' } });
    const nameInput = h('input', { class: 'grow', 'aria-label': 'Point name', placeholder: 'Name' });
    const renameRow = h('div', { class: 'row' }, nameInput, h('button', { class: 'small', onclick: () => rename() }, 'Rename'));
    const rename = () => {
      const [id] = skel.state.points;
      if (id) actions.rename(id, nameInput.value);
    };
    nameInput.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') rename();
    });
    const mirrorPlane = h('select', { 'aria-label': 'Mirror plane' },
      h('option', { value: 'x' }, 'across x = 0'),
      h('option', { value: 'z' }, 'across z = 0'),
      h('option', { value: 'grid' }, "across the grid's plane"),
    );
    const selectionTools = h(
      'div',
      { class: 'skel-actions' },
      renameRow,
      h('div', { class: 'row' },
        h('button', { class: 'small', dataset: { action: 'delete-selection' }, onclick: () => actions.deleteSelection() }, 'Delete'),
        h('button', { class: 'small', dataset: { action: 'lock' }, title: "Confine the selected points to the grid's current plane", onclick: () => actions.lockSelection() }, 'Plane-lock'),
        h('button', { class: 'small', dataset: { action: 'unlock' }, onclick: () => actions.unlockSelection() }, 'Unlock'),
      ),
      h('div', { class: 'row' },
        h('button', { class: 'small', dataset: { action: 'mirror' }, onclick: () => actions.mirrorSelection(mirrorPlane.value as MirrorPlane) }, 'Mirror'),
        mirrorPlane,
      ),
    );
    const makeBody = h('button', {
      class: 'small',
      dataset: { action: 'rigid-body' },
      title: 'The selected segments meet at one point and move as one body: the sequence solve flips them together',
      onclick: () => actions.makeRigidBody(),
    }, 'Make rigid body');
    selectionTools.append(h('div', { class: 'row' }, makeBody));
    const bodyList = h('ol', { class: 'skel-list', dataset: { list: 'bodies' } });
    const selectionLabel = h('div', { class: 'muted' });

    const num = (label: string, get: (g: Grid) => number, patch: (g: Grid, v: number) => Partial<Grid>, step: string) => {
      const input = h('input', { type: 'number', step, dataset: { grid: label } });
      input.addEventListener('change', () => {
        const v = Number(input.value);
        if (input.value.trim() === '' || !Number.isFinite(v)) {
          actions.notify('Grid fields take numbers.');
          input.value = fmt(get(store.document.scene.grid));
          return;
        }
        actions.setGrid(patch(store.document.scene.grid, v), 'Edit grid');
        // The grid in force, which a refused value (0 divisions) left as it was.
        input.value = fmt(get(store.document.scene.grid));
      });
      return { input, get };
    };
    const vec = (key: 'origin' | 'rotation', i: number) => (g: Grid, v: number) => {
      const next = [...g[key]] as [number, number, number];
      next[i] = v;
      return { [key]: next };
    };
    const fields = [
      ...[0, 1, 2].map((i) => num(`origin.${i}`, (g) => g.origin[i], vec('origin', i), '0.05')),
      ...[0, 1, 2].map((i) => num(`rotation.${i}`, (g) => g.rotation[i], vec('rotation', i), '5')),
      num('width', (g) => g.width, (_, v) => ({ width: v }), '0.1'),
      num('height', (g) => g.height, (_, v) => ({ height: v }), '0.1'),
      num('divisions', (g) => g.divisions, (_, v) => ({ divisions: v }), '1'),
    ];
    const triple = (label: string, items: HTMLInputElement[]) => h('div', { class: 'field triple' }, h('span', {}, label), ...items);
    const snap = (label: string, rotation: [number, number, number], title: string) =>
      h('button', { class: 'small', title, dataset: { snap: label }, onclick: () => actions.setGrid({ rotation }, `Snap grid to ${label}`) }, label);
    const square = h('button', {
      class: 'small',
      title: 'Round the rotation to the nearest world axes',
      onclick: () => actions.setGrid({ rotation: store.document.scene.grid.rotation.map((a) => Math.round(a / 90) * 90) as [number, number, number] }, 'Square grid to axes'),
    }, 'Square');

    this.element = h(
      'div',
      { class: 'skeleton-panel' },
      section('3D views', h('div', { class: 'seg-row' }, ...layoutButtons)),
      section(
        'Skeleton',
        h('div', { class: 'seg-row' }, ...modeButtons),
        hint,
        h('div', { class: 'row' }, templateSelect, loadTemplate),
        h('h3', {}, 'Points'),
        pointList,
        h('h3', {}, 'Segments'),
        segmentList,
        h('h3', { title: 'Segments at one point that move as one body (a pelvis, a hand): the sequence solve chooses their toward / away states together' }, 'Rigid bodies'),
        bodyList,
        selectionLabel,
        selectionTools,
      ),
      section(
        'Construction grid',
        triple('Position', fields.slice(0, 3).map((f) => f.input)),
        triple('Rotation °', fields.slice(3, 6).map((f) => f.input)),
        h('label', { class: 'field' }, h('span', {}, 'Width m'), fields[6].input),
        h('label', { class: 'field' }, h('span', {}, 'Height m'), fields[7].input),
        h('label', { class: 'field' }, h('span', {}, 'Divisions'), fields[8].input),
        h('div', { class: 'row' }, snap('XY', [0, 0, 0], 'Face the front (world XY plane)'), snap('YZ', [0, 90, 0], 'Face the side (world YZ plane)'), snap('XZ', [-90, 0, 0], 'Lie on the floor (world XZ plane)'), square),
      ),
    );

    const projection = h('select', { 'aria-label': 'Drawing camera projection', onchange: () => skel.set({ camera: { ...skel.state.camera, projection: projection.value as 'perspective' | 'orthographic' } }) },
      h('option', { value: 'perspective' }, 'Perspective'),
      h('option', { value: 'orthographic' }, 'Orthographic'),
    );
    const lens = h('select', { 'aria-label': 'Lens', onchange: () => skel.set({ camera: { ...skel.state.camera, lensMm: Number(lens.value) } }) },
      ...[18, 24, 35, 50, 85, 135].map((mm) => h('option', { value: String(mm) }, `${mm} mm`)),
    );
    const cameraInfo = h('div', { class: 'muted' });
    this.element.append(
      section(
        'Drawing camera',
        h('label', { class: 'field' }, h('span', {}, 'Projection'), projection),
        h('label', { class: 'field' }, h('span', {}, 'Lens'), lens),
        h('p', { class: 'muted hint' }, 'Orbit a view to the angle you want, then press its "Use as drawing camera" button.'),
        cameraInfo,
      ),
    );

    let renderedSkeleton: unknown = null;
    let renderedPoints: unknown = null;
    let renderedSegments: unknown = null;
    this.refresh = () => {
      const doc = store.document;
      const s = skel.state;
      for (const b of layoutButtons) b.classList.toggle('active', b.dataset.layout === s.layout);
      for (const b of modeButtons) b.classList.toggle('active', b.dataset.mode === s.mode);
      hint.textContent = MODES.find((m) => m.mode === s.mode)?.hint ?? '';
      const sk = doc.scene.skeleton;
      if (renderedSkeleton !== sk || renderedPoints !== s.points || renderedSegments !== s.segments) {
        renderedSkeleton = sk;
        renderedPoints = s.points;
        renderedSegments = s.segments;
        const number = new Map(sk.points.map((p, i) => [p.id, i + 1]));
        pointList.replaceChildren(
          ...sk.points.map((p, i) =>
            h('li', {
              class: s.points.has(p.id) ? 'selected' : '',
              dataset: { point: p.id },
              onclick: (e: MouseEvent) => toggleSelect(skel, 'points', p.id, e.shiftKey),
              onpointerenter: () => actions.hover(p.id, null),
              onpointerleave: () => actions.hover(null, null),
            }, h('span', { class: 'num' }, String(i + 1)), p.name, p.lock ? h('span', { class: 'badge', title: 'Plane-locked' }, 'locked') : null),
          ),
        );
        segmentList.replaceChildren(
          ...sk.segments.map((seg, i) =>
            h('li', {
              class: s.segments.has(seg.id) ? 'selected' : '',
              dataset: { segment: seg.id },
              onclick: (e: MouseEvent) => toggleSelect(skel, 'segments', seg.id, e.shiftKey),
              onpointerenter: () => actions.hover(null, seg.id),
              onpointerleave: () => actions.hover(null, null),
            }, h('span', { class: 'num' }, String(i + 1)), `${number.get(seg.a)}–${number.get(seg.b)}`, h('span', { class: 'muted' }, ` ${fmt(segmentRestLength(sk, seg.id))} m`)),
          ),
        );
        const nameOf = new Map(sk.points.map((p) => [p.id, p.name]));
        const segmentOf = segmentByEnds(sk);
        const segmentIds = (pairs: [string, string][]) =>
          pairs.flatMap(([a, b]) => {
            const index = segmentOf(a, b);
            return index === undefined ? [] : [sk.segments[index].id];
          });
        bodyList.replaceChildren(
          ...(sk.rigidGroups ?? []).map((g, i) => {
            const ids = segmentIds(g.segments);
            // A body left with fewer than two of its segments (an edit removed them) is not solved as one.
            const active = resolveRigidGroups({ ...sk, rigidGroups: [g] }).length === 1;
            return h('li', {
              class: ids.length && ids.every((id) => s.segments.has(id)) ? 'selected' : '',
              dataset: { body: String(i) },
              title: 'Click to select its segments',
              onclick: () => skel.set({ points: new Set(), segments: new Set(ids) }),
            },
              h('span', { class: 'num' }, String(i + 1)),
              `at ${nameOf.get(g.joint) ?? '?'}: ${g.segments.map(([a, b]) => `${number.get(a) ?? '?'}–${number.get(b) ?? '?'}`).join(', ')}`,
              active ? null : h('span', { class: 'badge muted', title: 'Fewer than two of its segments are left: not solved as one' }, 'inactive'),
              h('button', {
                class: 'small remove',
                'aria-label': `Remove rigid body ${i + 1}`,
                title: 'Remove this rigid body (its segments stay)',
                onclick: (e: MouseEvent) => (e.stopPropagation(), actions.removeRigidBody(i)),
              }, '×'),
            );
          }),
        );
      }
      projection.value = s.camera.projection;
      lens.value = String(s.camera.lensMm);
      lens.disabled = s.camera.projection === 'orthographic';
      const cam = doc.scene.camera;
      cameraInfo.textContent = `Now: ${cam.projection === 'perspective' ? `perspective, ${fmt(cam.fovY)}° field of view` : `orthographic, ${fmt(cam.viewHeight)} m high`}, at (${cam.position.map(fmt).join(', ')})`;
      const n = s.points.size + s.segments.size;
      selectionLabel.textContent = n ? `Selected: ${s.points.size} point(s), ${s.segments.size} segment(s)` : 'Click a point or segment (here or in a view) to select it; Shift adds.';
      selectionTools.hidden = n === 0;
      renameRow.hidden = s.points.size !== 1;
      makeBody.hidden = s.segments.size < 2;
      const [only] = s.points;
      const point = sk.points.find((p) => p.id === only);
      if (point && document.activeElement !== nameInput) nameInput.value = point.name;
      for (const f of fields) {
        const v = fmt(f.get(doc.scene.grid));
        if (document.activeElement !== f.input && f.input.value !== v) f.input.value = v;
      }
    };
    store.subscribe(() => this.refresh());
    skel.subscribe(() => this.refresh());
    this.refresh();
  }
}

function toggleSelect(skel: SkeletonSession, key: 'points' | 'segments', id: string, additive: boolean): void {
  const other = key === 'points' ? 'segments' : 'points';
  const current = skel.state[key];
  if (additive) {
    const next = new Set(current);
    if (next.has(id)) next.delete(id);
    else next.add(id);
    skel.set({ [key]: next });
  } else skel.set({ [key]: new Set([id]), [other]: new Set() });
}
