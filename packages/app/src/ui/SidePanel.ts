import { longestHold, MAX_MOTION_FRAMES, setFps, setHold, setLayerSettings, setReference, type CelLayerId, type PixelSize, type Reference } from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import type { Session } from '../state/Session.ts';
import { h, icon, ICONS } from './dom.ts';
import { showFrameUnderFocus } from './showFrameUnderFocus.ts';
import { footageNote } from '../view/footageNote.ts';

/** Toggle button with an icon whose pressed state mirrors a boolean. */
function toggle(label: string, d: string, onclick: () => void): HTMLButtonElement {
  return h('button', { class: 'icon-toggle', title: label, 'aria-label': label, onclick }, icon(d));
}

function section(title: string, ...children: Node[]): HTMLElement {
  return h('section', { class: 'panel' }, h('h2', {}, title), ...children);
}

function numberField(label: string, attrs: Record<string, unknown>, onchange: (v: number) => void): { row: HTMLElement; input: HTMLInputElement } {
  const input = h('input', { type: 'number', ...attrs, onchange: () => onchange(Number(input.value)) });
  return { row: h('label', { class: 'field' }, h('span', {}, label), input), input };
}

/**
 * The right-hand panel: layers (cels, reference, 3D scene), onion-skin settings, and the current
 * frame's timing. Built once; {@link update} copies state into the controls.
 */
export class SidePanel {
  readonly element: HTMLElement;
  private update: () => void;

  constructor(
    store: DocumentStore,
    session: Session,
    actions: {
      importReference: () => void;
      notify: (m: string) => void;
      /** The loaded footage's size, or null when none is loaded. */
      footageSize: () => PixelSize | null;
      sizeSheetToFootage: () => void;
    },
  ) {
    const layerRow = (id: CelLayerId, title: string) => {
      const eye = toggle(`Show ${title}`, ICONS.eye, () =>
        store.apply(`Toggle ${title} visibility`, (d) => setLayerSettings(d, id, { visible: !d.layerSettings[id].visible })),
      );
      const lock = toggle(`Lock ${title}`, ICONS.lock, () =>
        store.apply(`Toggle ${title} lock`, (d) => setLayerSettings(d, id, { locked: !d.layerSettings[id].locked })),
      );
      const name = h('button', { class: 'layer-name', onclick: () => session.set({ layer: id }) }, title);
      const row = h('div', { class: 'layer-row', dataset: { layer: id } }, eye, lock, name);
      return { row, eye, lock };
    };
    const clean = layerRow('clean', 'Clean');
    const rough = layerRow('rough', 'Rough');

    const refEye = toggle('Show reference', ICONS.eye, () =>
      store.apply('Toggle reference visibility', (d) => (d.reference ? setReference(d, { ...d.reference, visible: !d.reference.visible }) : d)),
    );
    const refName = h('span', { class: 'layer-name muted' }, 'Reference');
    const refImport = h('button', { class: 'icon-toggle', title: 'Import an image sequence or a video (or drop one on the window)', 'aria-label': 'Import reference', onclick: actions.importReference }, icon(ICONS.image));
    const refFile = h('div', { class: 'ref-file muted' });
    const refOpacity = h('input', {
      type: 'range', min: '0', max: '1', step: '0.05', title: 'Reference opacity',
      oninput: () => store.apply('Reference opacity', (d) => (d.reference ? setReference(d, { ...d.reference, opacity: Number(refOpacity.value) }) : d), 'ref-opacity'),
    });
    const refOffset = numberField('Offset', { step: '1', title: 'Footage frame shown on frame 1' }, (v) =>
      store.apply('Reference offset', (d) => (d.reference && Number.isInteger(v) ? setReference(d, { ...d.reference, offset: v }) : d)),
    );
    const refClear = h('button', { class: 'small', onclick: () => store.apply('Remove reference', (d) => setReference(d, null)) }, 'Remove');
    const refFit = h(
      'select',
      {
        name: 'referenceFit',
        title: 'How the footage meets the sheet',
        onchange: () => store.apply('Reference fit', (d) => (d.reference ? setReference(d, { ...d.reference, fit: refFit.value as Reference['fit'] }) : d)),
      },
      h('option', { value: 'contain' }, 'Whole (its own shape)'),
      h('option', { value: 'stretch' }, 'Stretched to the sheet'),
    );
    const refNote = h('div', { class: 'ref-note muted' });
    const refToSheet = h('button', { class: 'small', title: 'Make the sheet (the drawing camera’s image) the footage’s size; drawings and poses move with it', onclick: actions.sizeSheetToFootage }, 'Sheet to footage');
    const refControls = h(
      'div',
      { class: 'ref-controls' },
      refFile,
      h('label', { class: 'field' }, h('span', {}, 'Opacity'), refOpacity),
      refOffset.row,
      h('label', { class: 'field' }, h('span', {}, 'Fit'), refFit),
      refNote,
      h('div', { class: 'ref-actions' }, refToSheet, refClear),
    );
    const refRow = h('div', { class: 'layer-row' }, refEye, h('span', { class: 'icon-spacer' }), refName, refImport);

    const sceneEye = toggle('Show 3D scene', ICONS.eye, () => session.set({ showScene: !session.state.showScene }));
    const sceneRow = h('div', { class: 'layer-row' }, sceneEye, h('span', { class: 'icon-spacer' }), h('span', { class: 'layer-name muted' }, '3D scene (grid)'));

    const onionOn = h('input', { type: 'checkbox', onchange: () => session.set({ onion: { ...session.state.onion, enabled: onionOn.checked } }) });
    const onionField = (key: 'before' | 'after', label: string) =>
      numberField(label, { min: '0', max: '8', step: '1' }, (v) => {
        if (Number.isInteger(v) && v >= 0 && v <= 8) session.set({ onion: { ...session.state.onion, [key]: v } });
        else actions.notify('The onion skin shows from 0 to 8 drawings each way.');
      });
    const before = onionField('before', 'Before');
    const after = onionField('after', 'After');
    const opacity = h('input', {
      type: 'range', min: '0.05', max: '0.9', step: '0.05',
      oninput: () => session.set({ onion: { ...session.state.onion, opacity: Number(opacity.value) } }),
    });
    const colour = (key: 'beforeColor' | 'afterColor') => {
      const input = h('input', { type: 'color', oninput: () => session.set({ onion: { ...session.state.onion, [key]: input.value } }) });
      return input;
    };
    const beforeColor = colour('beforeColor');
    const afterColor = colour('afterColor');

    // The drawing whose exposure the field shows, which is the one its edit sets: a click on the
    // frame strip changes the frame before the field is let go and commits.
    let holdFrame = session.state.frame;
    const hold = numberField('Exposure', { min: '1', max: '99', step: '1', title: 'Frames of screen time this drawing is held' }, (v) => {
      // Checked here, not at export: a hold past it was taken and the project could then never be exported.
      const most = longestHold(store.document, holdFrame);
      if (Number.isInteger(v) && v >= 1 && v <= most) store.apply('Set exposure', (d) => setHold(d, holdFrame, v));
      else if (Number.isInteger(v) && v > most) actions.notify(`Exposure: at most ${most} frames here; longer, the animation would run past the ${MAX_MOTION_FRAMES} frames an export can hold.`);
      else actions.notify('Exposure is a whole number of frames, at least 1.');
    });
    const fps = numberField('Frame rate', { min: '1', max: '120', step: '1' }, (v) => {
      if (v >= 1 && v <= 120) store.apply('Set frame rate', (d) => setFps(d, v));
      else actions.notify('The frame rate must be from 1 to 120 fps.');
    });
    const loop = h('input', { type: 'checkbox', onchange: () => session.set({ loop: loop.checked }) });

    this.element = h(
      'aside',
      { class: 'side-panel' },
      section('Layers', clean.row, rough.row, refRow, refControls, sceneRow),
      section(
        'Onion skin',
        h('label', { class: 'field' }, h('span', {}, 'Show (O)'), onionOn),
        before.row,
        after.row,
        h('label', { class: 'field' }, h('span', {}, 'Opacity'), opacity),
        h('div', { class: 'field' }, h('span', {}, 'Colours'), beforeColor, afterColor),
      ),
      section('Timing', hold.row, fps.row, h('label', { class: 'field' }, h('span', {}, 'Loop'), loop)),
    );

    // A field being typed in keeps what is typed, until it is committed: then it shows the value in
    // force (a refused entry, 0 fps, used to stay in the field over the one in use).
    let committed: EventTarget | null = null;
    /** Shows `v` in `input` unless it is being typed in; whether it shows the state now. */
    const setValue = (input: HTMLInputElement, v: string): boolean => {
      const shows = document.activeElement !== input || input === committed;
      if (shows && input.value !== v) input.value = v;
      return shows;
    };
    this.update = () => {
      const d = store.document;
      const s = session.state;
      for (const [id, l] of [['clean', clean], ['rough', rough]] as const) {
        l.eye.classList.toggle('off', !d.layerSettings[id].visible);
        l.lock.classList.toggle('on', d.layerSettings[id].locked);
        l.row.classList.toggle('active', s.layer === id);
      }
      refEye.disabled = !d.reference;
      refEye.classList.toggle('off', !d.reference?.visible);
      refFile.textContent = d.reference ? `${d.reference.kind === 'video' ? 'Video' : 'Images'}: ${d.reference.name}` : '';
      refFile.title = refFile.textContent;
      refControls.hidden = !d.reference;
      if (d.reference) {
        setValue(refOpacity, String(d.reference.opacity));
        setValue(refOffset.input, String(d.reference.offset));
        refFit.value = d.reference.fit;
      }
      const footage = d.reference && actions.footageSize();
      const note = footage && d.reference ? footageNote(footage, d.scene.camera, d.reference.fit) : null;
      refNote.textContent = note ?? '';
      refNote.hidden = refToSheet.hidden = !note;
      sceneEye.classList.toggle('off', !s.showScene);
      onionOn.checked = s.onion.enabled;
      setValue(before.input, String(s.onion.before));
      setValue(after.input, String(s.onion.after));
      setValue(opacity, String(s.onion.opacity));
      setValue(beforeColor, s.onion.beforeColor);
      setValue(afterColor, s.onion.afterColor);
      if (setValue(hold.input, String(d.frames[s.frame]?.hold ?? 1))) holdFrame = s.frame;
      setValue(fps.input, String(d.scene.fps));
      loop.checked = s.loop;
    };
    store.subscribe(() => this.update());
    session.subscribe((_, changed) => (changed.has('frame') ? showFrameUnderFocus(hold.row, this.update) : this.update()));
    // After the field's own handler, which has made (or refused) the edit.
    this.element.addEventListener('change', (e) => {
      committed = e.target;
      this.update();
      committed = null;
    });
    this.update();
  }

  /** Shows state kept outside the document and session again (reference footage that has loaded). */
  refresh(): void {
    this.update();
  }
}
