import {
  BVH_SCENE_DEFAULTS,
  bvhToScene,
  bvhToSkeleton,
  bvhWithPositionReading,
  documentSkeleton,
  EXPORT_FORMATS,
  exportScene,
  frameRanges,
  keypointFilesToScene,
  parseBvh,
  plural,
  replaceSkeleton,
  skeletonToDocument,
  standAt,
  type BvhPositionReading,
  type BvhUpAxis,
  type ExportFormat,
  type KeypointFormat,
  type KeypointMapping,
  type ProjectDocument,
  type WorldPoint,
} from '@flipbook3d/core';
import { canvasPainter } from '../costume/gltfPainter.ts';
import type { DocumentStore } from '../state/DocumentStore.ts';
import { newId } from '../state/newId.ts';
import type { Session } from '../state/Session.ts';
import { h, icon } from '../ui/dom.ts';
import type { BuildWorkspace } from '../viewport/BuildWorkspace.ts';
import { download, fileStem } from './download.ts';
import { readTextFiles } from './readFiles.ts';
import { ReferenceMotion } from './ReferenceMotion.ts';
import './interchange.css';

/** Two arrows, in and out: the topbar button's icon. */
const INTERCHANGE_ICON = 'M3 7h10l-3-3M17 13H7l3 3';

/** What the panel needs from the app. */
export interface InterchangeHost {
  store: DocumentStore;
  session: Session;
  build: BuildWorkspace;
  /** Redraws the light table (the ghost is one of its underlays). */
  redrawSheet: () => void;
  notify: (message: string) => void;
  error: (message: string) => void;
}

/** What the last export wrote, for the UI's message and for tests. */
export interface ExportRecord {
  fileName: string;
  format: ExportFormat;
  size: number;
  brokenSegments: string[];
  filled: number;
}

const select = (options: readonly (readonly [string, string])[], value: string, name: string) =>
  h('select', { name }, ...options.map(([v, label]) => h('option', { value: v, selected: v === value }, label)));

/**
 * The notice's sentence when a BVH was read Blender's way (position channels replacing the
 * OFFSETs), naming the choice that reads it the other way: a figure read wrongly stands doubled
 * or floats. Empty when it was read by adding.
 */
const blenderReading = (replaced: boolean): string =>
  replaced ? ' Its position channels were read as replacing the OFFSETs, as Blender writes them (Position channels: Add to OFFSET reads them the other way).' : '';

/**
 * Import and export: a dialog with the Export form (glb / gltf / bvh, frame rate, joint names),
 * BVH imports (as the skeleton, as a reference motion shown as a ghost, or as a flipbook of
 * stick-figure drawings) and 2D keypoints (files or a folder) as frames ready to lift. Every
 * import is computed in full first and applied as one undoable edit only if it succeeded, so a
 * refused file leaves the work exactly as it was and says why.
 */
export class InterchangePanel {
  readonly element: HTMLElement;
  /** The topbar button that opens the dialog. */
  readonly button: HTMLButtonElement;
  private card: HTMLElement;
  /** Hidden file inputs; the app adds them to the page. */
  readonly inputs: HTMLInputElement[];
  readonly reference = new ReferenceMotion();
  lastExport: ExportRecord | null = null;
  /** The message of the last refused import, or null after a success. */
  lastError: string | null = null;
  private fields: Record<string, HTMLInputElement | HTMLSelectElement> = {};
  /** An edited keypoint mapping loaded from a JSON file, or null for the biped's. */
  mapping: { name: string; value: KeypointMapping } | null = null;
  private mappingInfo: HTMLElement;
  private referenceInfo: HTMLElement;
  private referenceControls: HTMLElement;

  constructor(private host: InterchangeHost) {
    const f = this.fields;
    const input = (kind: string, attrs: Record<string, unknown>, run: (files: File[]) => Promise<unknown>) => {
      const el = h('input', { type: 'file', hidden: true, dataset: { import: kind }, ...attrs });
      el.addEventListener('change', () => {
        const files = [...(el.files ?? [])];
        el.value = '';
        if (files.length) void run(files);
      });
      return el;
    };
    const bvhSkeleton = input('bvh-skeleton', { accept: '.bvh' }, (fs) => this.importSkeleton(fs[0]));
    const bvhReference = input('bvh-reference', { accept: '.bvh' }, (fs) => this.importReference(fs[0]));
    const bvhFlipbook = input('bvh-flipbook', { accept: '.bvh' }, async (fs) => {
      if (await this.importReference(fs[0])) this.makeFlipbook();
    });
    const keypointFiles = input('keypoints', { accept: '.json,application/json', multiple: true }, (fs) => this.importKeypoints(fs));
    const keypointFolder = input('keypoints-folder', { webkitdirectory: true, multiple: true }, (fs) => this.importKeypoints(fs.filter((x) => x.name.toLowerCase().endsWith('.json'))));
    const mappingFile = input('keypoint-mapping', { accept: '.json,application/json' }, (fs) => this.loadMapping(fs[0]));
    this.inputs = [bvhSkeleton, bvhReference, bvhFlipbook, keypointFiles, keypointFolder, mappingFile];

    f.format = select(EXPORT_FORMATS.map((x) => [x, { glb: 'glTF binary (.glb)', gltf: 'glTF text (.gltf)', bvh: 'BVH (.bvh)' }[x]] as const), 'glb', 'format');
    f.fps = h('input', { type: 'number', name: 'fps', min: '1', max: '1000', step: 'any', placeholder: 'scene' });
    f.naming = select([['skeleton', 'the points’ own'], ['mixamo', 'Mixamo (biped)']], 'skeleton', 'naming');
    f.units = select([['1', 'metres'], ['100', 'centimetres']], '1', 'units');
    f.up = select([['Y', 'Y up'], ['Z', 'Z up']], 'Y', 'up');
    f.majorLimbs = h('input', { type: 'checkbox', name: 'majorLimbs', checked: true });
    f.importUp = select([['Y', 'Y up'], ['Z', 'Z up (Blender, 3ds Max)']], 'Y', 'importUp');
    f.importUp.addEventListener('change', () => this.rereadReference());
    f.importPositions = select([['auto', 'Guess'], ['add', 'Add to OFFSET (three.js, most capture software)'], ['replace', 'Replace OFFSET (Blender)']], 'auto', 'importPositions');
    f.importPositions.addEventListener('change', () => this.rereadReference());
    f.keypointFormat = select([['openpose', 'OpenPose (BODY_25, COCO-18)'], ['coco', 'COCO results (17)'], ['mediapipe', 'MediaPipe Pose (33)']], 'openpose', 'keypointFormat');
    f.imageWidth = h('input', { type: 'number', name: 'imageWidth', min: '1', step: '1', placeholder: 'auto' });
    f.imageHeight = h('input', { type: 'number', name: 'imageHeight', min: '1', step: '1', placeholder: 'auto' });
    f.keypointSkeleton = select([['biped', 'the biped template'], ['project', 'this project’s skeleton']], 'biped', 'keypointSkeleton');
    f.threshold = h('input', { type: 'number', name: 'threshold', min: '0', max: '1', step: '0.05', value: '0.3' });
    f.ghost = h('input', { type: 'checkbox', name: 'ghost', checked: true, onchange: () => this.setGhost((f.ghost as HTMLInputElement).checked) });
    f.ghostFps = h('input', { type: 'number', name: 'ghostFps', min: '1', max: '10000', step: 'any', title: 'The real capture rate (some files’ Frame Time is wrong)', onchange: () => this.setCaptureFps(Number(f.ghostFps.value)) });
    f.ghostOffset = h('input', { type: 'number', name: 'ghostOffset', step: '0.1', value: '0', onchange: () => this.setGhostOffset(Number(f.ghostOffset.value)) });

    const label = (text: string, el: Node) => h('label', {}, text, el);
    const action = (text: string, run: () => void, primary = false) => h('button', { class: primary ? 'primary' : '', onclick: run }, text);
    this.referenceInfo = h('div', { class: 'muted' });
    this.mappingInfo = h('span', { class: 'muted' }, 'Mapping: the biped’s');
    this.referenceControls = h(
      'div',
      { hidden: true },
      h('div', { class: 'row' }, label('Show ghost', f.ghost), label('Start at (s)', f.ghostOffset), label('Capture fps', f.ghostFps)),
      h('div', { class: 'row' }, action('Make a flipbook from it', () => this.makeFlipbook()), action('Remove', () => this.removeReference())),
    );
    const card = h(
      'div',
      { class: 'interchange-card', tabIndex: -1 },
      h('h2', {}, 'Import and export'),
      h('h3', {}, 'Export the animation'),
      h('div', { class: 'row' }, label('Format', f.format), label('Frame rate', f.fps), label('Joint names', f.naming)),
      h('div', { class: 'row' }, label('BVH units', f.units), label('BVH axis', f.up)),
      h('div', { class: 'row' }, action('Export…', () => this.exportNow(), true)),
      h('h3', {}, 'Import motion capture (BVH)'),
      h('div', { class: 'row' }, label('Major limbs only (biped, when the rig is known)', f.majorLimbs), label('File axis', f.importUp), label('Position channels', f.importPositions)),
      h(
        'div',
        { class: 'row' },
        action('As the skeleton…', () => bvhSkeleton.click()),
        action('As a reference motion…', () => bvhReference.click()),
        action('As a flipbook…', () => bvhFlipbook.click()),
      ),
      this.referenceInfo,
      this.referenceControls,
      h('h3', {}, '2D keypoints from a pose estimator'),
      h('div', { class: 'row' }, label('Format', f.keypointFormat), label('Confidence at least', f.threshold)),
      h('div', { class: 'row' }, label('Image width', f.imageWidth), label('height (px)', f.imageHeight)),
      h('div', { class: 'row' }, label('Onto', f.keypointSkeleton), action('Mapping file…', () => mappingFile.click()), this.mappingInfo),
      h('div', { class: 'row' }, action('Files…', () => keypointFiles.click()), action('A folder…', () => keypointFolder.click())),
      h('div', { class: 'row' }, h('span', { class: 'muted' }, 'Every import replaces what it changes as one step: Undo brings your work back.'), h('span', { style: 'flex:1' }), action('Close', () => this.close())),
    );
    this.element = h('div', {
      class: 'interchange',
      role: 'dialog',
      'aria-label': 'Import and export',
      hidden: true,
      onclick: (e: Event) => e.target === this.element && this.close(),
      onkeydown: (e: KeyboardEvent) => {
        if (e.key !== 'Escape') return;
        e.stopPropagation();
        this.close();
      },
    }, card);
    this.card = card;
    this.button = h('button', { class: 'icon-button', title: 'Import and export…', 'aria-label': 'Import and export', onclick: () => this.open() }, icon(INTERCHANGE_ICON));

    host.build.content.scene.add(this.reference.group);
    const sync = () => {
      if (!this.reference.motion) return;
      this.reference.sync3d(host.store.document, host.session.state.frame);
      host.build.invalidate();
    };
    host.store.subscribe(sync);
    host.session.subscribe((_, changed) => changed.has('frame') && sync());
  }

  open(): void {
    this.element.hidden = false;
    // Focus inside, so the keyboard (Tab, Escape to close) works the dialog rather than the page behind it.
    this.card.focus();
  }

  close(): void {
    this.element.hidden = true;
  }

  /** The ghost under drawing `index` on the sheet, for the light table. */
  ghostImage(doc: ProjectDocument, index: number): CanvasImageSource | null {
    return this.reference.image(doc, index);
  }

  // ---- export -------------------------------------------------------------

  /** Exports with the dialog's settings and downloads the file; false (with a message) when there is nothing to export. */
  exportNow(): boolean {
    const f = this.fields;
    const doc = this.host.store.document;
    const format = f.format.value as ExportFormat;
    const fps = f.fps.value.trim() === '' ? undefined : Number(f.fps.value);
    if (fps !== undefined && !(fps > 0 && fps <= 1000)) {
      this.fail('export', 'The frame rate must be above 0 and at most 1000 fps.');
      return false;
    }
    const r = exportScene(doc, {
      format,
      fps,
      naming: f.naming.value as 'skeleton' | 'mixamo',
      unitScale: format === 'bvh' ? Number(f.units.value) : 1,
      upAxis: format === 'bvh' ? (f.up.value as BvhUpAxis) : 'Y',
      painter: canvasPainter(),
    });
    if (!r.ok) {
      this.fail('export', r.error);
      return false;
    }
    const fileName = `${fileStem(doc.name)}.${r.value.extension}`;
    download(r.value.data, fileName, r.value.mimeType);
    const { brokenSegments, motion } = r.value;
    this.lastExport = { fileName, format, size: r.value.data.length, brokenSegments, filled: motion.filled.length };
    this.lastError = null;
    const notes = [
      brokenSegments.length ? `closed loops broken at ${brokenSegments.join(', ')} (every point still moves exactly)` : '',
      motion.filled.length ? `${plural(motion.filled.length, 'unposed drawing')} show${motion.filled.length === 1 ? 's' : ''} the nearest posed one` : '',
      ...r.value.notes,
    ].filter(Boolean);
    this.host.notify(`Exported ${fileName}: ${motion.frames.length} frames at ${+motion.fps.toFixed(3)} fps${notes.length ? `; ${notes.join('; ')}` : ''}.`);
    return true;
  }

  // ---- imports ------------------------------------------------------------

  /** Replaces the skeleton with a BVH rig's, standing on the floor at the origin, as one undo step. */
  async importSkeleton(file: File): Promise<boolean> {
    return this.guard(`import the skeleton from "${file.name}"`, async () => {
      const [{ text }] = await readTextFiles([file]);
      const parsed = parseBvh(text);
      if (!parsed.ok) return parsed.error;
      const clip = bvhWithPositionReading(parsed.clip, this.importPositions());
      const majorLimbs = (this.fields.majorLimbs as HTMLInputElement).checked;
      const upAxis = this.importUpAxis();
      let made = bvhToSkeleton(clip, { majorLimbs, names: 'biped', upAxis });
      if (!made.ok && majorLimbs) made = bvhToSkeleton(clip, { majorLimbs: false, names: 'biped', upAxis });
      if (!made.ok) return made.error;
      if (made.skeleton.joints.length === 0) return 'the file has no joints';
      const rest = made.skeleton.joints.map((j) => j.rest);
      const [dx, dy, dz] = standAt(rest, [0, 0, 0]);
      const placed = { ...made.skeleton, joints: made.skeleton.joints.map((j) => ({ ...j, rest: [j.rest[0] + dx, j.rest[1] + dy, j.rest[2] + dz] as WorldPoint })) };
      const posedBefore = Object.keys(this.host.store.document.scene.poses).length;
      const applied = this.host.build.edit(`Import skeleton ${file.name}`, (d) => replaceSkeleton(d, skeletonToDocument(placed, `${newId()}-`, made.mapping.rigidGroups)));
      if (!applied) return 'the skeleton was refused (see the message)';
      for (const v of this.host.build.viewports) v.frame(this.host.store.document.scene.skeleton.points.map((p) => p.rest));
      // The poses belong to the old skeleton's points; saying nothing of them looked like a loss.
      const dropped = posedBefore - Object.keys(this.host.store.document.scene.poses).length;
      const poses = dropped > 0 ? ` The ${plural(dropped, 'posed drawing')} lost ${dropped === 1 ? 'its pose' : 'their poses'} with it.` : '';
      this.host.notify(`Imported the ${placed.joints.length}-point skeleton of ${file.name}${made.mapping.family ? ` (${made.mapping.family} rig)` : ''}.${blenderReading(clip.restatesOffsets)}${poses} Undo brings back the previous skeleton${dropped > 0 ? ' and poses' : ''}.`);
      return null;
    });
  }

  /** The up axis the BVH imports read their files with (Blender and 3ds Max write Z up). */
  private importUpAxis(): BvhUpAxis {
    return this.fields.importUp.value as BvhUpAxis;
  }

  /** How the BVH imports read position channels: the core's guess, or as the user says. */
  private importPositions(): BvhPositionReading {
    return this.fields.importPositions.value as BvhPositionReading;
  }

  /** Shows a BVH clip as a ghost in the 3D views and on the sheet (not saved in the project). */
  async importReference(file: File): Promise<boolean> {
    return this.guard(`import "${file.name}" as a reference motion`, async () => {
      const [{ text }] = await readTextFiles([file]);
      const problem = this.reference.load(file.name, text, this.referenceSpot(), this.importUpAxis(), this.importPositions());
      if (problem) return problem;
      this.reference.visible = true;
      (this.fields.ghost as HTMLInputElement).checked = true;
      this.refreshReference();
      this.host.notify(`Showing ${file.name} as a reference motion: a ghost in the 3D views and on the sheet.${blenderReading(this.reference.motion!.clip.restatesOffsets)}`);
      return null;
    });
  }

  /**
   * "Make a flipbook from it": the reference motion as stick-figure drawings through the
   * drawing camera, one per screen frame, posed from the capture — replacing the drawings,
   * skeleton and poses as one undo step (the camera, grid and name stay).
   */
  makeFlipbook(): boolean {
    const m = this.reference.motion;
    if (!m) return this.fail('make a flipbook', 'import a reference motion first');
    const doc = this.host.store.document;
    const step = Math.max(1, Math.round(m.captureFps / doc.scene.fps));
    const first = Math.max(0, Math.min(m.clip.frameCount - 1, Math.round(this.reference.timeOffset * m.captureFps)));
    // The core's refusal names its `step`, which the app sets from the scene's frame rate.
    const drawings = Math.ceil((m.clip.frameCount - first) / step);
    if (drawings > BVH_SCENE_DEFAULTS.maxDrawings) {
      return this.fail(
        `make a flipbook from ${m.name}`,
        `at ${doc.scene.fps} fps the clip would make ${drawings} drawings, more than the limit of ${BVH_SCENE_DEFAULTS.maxDrawings}; lower the scene's frame rate, or start later in the clip (Start at); the clip stays loaded as the reference motion`,
      );
    }
    const r = bvhToScene(m.text, {
      camera: doc.scene.camera,
      offset: m.offset,
      upAxis: m.mapping.upAxis,
      // As the ghost was read, so the drawings are the figure the user saw.
      positionChannels: m.clip.restatesOffsets ? 'replace' : 'add',
      captureFps: m.captureFps,
      fps: doc.scene.fps,
      step,
      firstFrame: first,
      name: doc.name,
      flipbook: { idPrefix: `${newId()}-` },
    });
    if (!r.ok) return this.fail(`make a flipbook from ${m.name}`, r.error);
    const made = r.value.document;
    this.host.store.apply(`Make a flipbook from ${m.name}`, (d) => ({ ...made, name: d.name, scene: { ...made.scene, grid: d.scene.grid } }));
    this.host.session.set({ frame: 0 });
    this.lastError = null;
    this.host.notify(`Made ${plural(made.frames.length, 'drawing')} from ${m.name}.${blenderReading(r.value.positionsReplace)} Undo brings back the previous drawings.`);
    return true;
  }

  /** 2D keypoints (one file, several, or a folder's) as frames whose poses hold them as targets, ready to lift. */
  async importKeypoints(files: File[]): Promise<boolean> {
    const what = files.length === 1 ? `"${files[0].name}"` : `${files.length} keypoint files`;
    return this.guard(`import ${what}`, async () => {
      if (files.length === 0) return 'no .json files were chosen';
      const f = this.fields;
      const w = Number(f.imageWidth.value);
      const hgt = Number(f.imageHeight.value);
      const sized = f.imageWidth.value !== '' && f.imageHeight.value !== '';
      if (sized && !(w >= 1 && hgt >= 1 && w <= 100_000 && hgt <= 100_000)) return 'the image size must be from 1 to 100000 pixels a side';
      const threshold = Number(f.threshold.value);
      const read = await readTextFiles(files, 64 * 1024 * 1024);
      const doc = this.host.store.document;
      const own = f.keypointSkeleton.value === 'project';
      if (own && doc.scene.skeleton.points.length === 0) return 'this project has no skeleton to lift onto; build or import one, or choose the biped';
      const r = keypointFilesToScene(read, f.keypointFormat.value as KeypointFormat, {
        read: {
          threshold: Number.isFinite(threshold) ? threshold : 0.3,
          ...(sized ? { imageSize: { width: w, height: hgt } } : {}),
          ...(this.mapping ? { mapping: this.mapping.value } : {}),
        },
        scene: { fps: doc.scene.fps, name: doc.name, idPrefix: `${newId()}-`, ...(own ? { skeleton: documentSkeleton(doc.scene.skeleton).skeleton } : {}) },
      });
      if (!r.ok) return r.error;
      const made = r.document;
      this.host.store.apply('Import keypoints', () => made);
      this.host.session.set({ frame: 0 });
      const estimated = r.imported?.imageSizeEstimated ? ' (the image size was estimated from the points; give it for an exact camera)' : '';
      const fitted = r.proportions === 'fitted' ? ', its limb lengths fitted to them' : '';
      // Keypoints cannot tell people apart: where the person followed changed hands, say where.
      const switched = r.imported ? [...r.imported.retaken, ...r.imported.doubtful].sort((a, b) => a - b) : [];
      const check = switched.length ? ` Check frame${switched.length > 1 ? 's' : ''} ${frameRanges(switched)}: the person taken there may be someone else than the one followed before.` : '';
      this.host.notify(`Imported ${made.frames.length} frames of keypoints as targets on the ${own ? 'project’s skeleton' : 'biped'}${fitted}, ready to lift${estimated}.${check} Undo brings your work back.`);
      return null;
    });
  }

  /** Loads an edited keypoint mapping (target point → keypoint alternatives); it is checked against the files on import. */
  async loadMapping(file: File): Promise<boolean> {
    return this.guard(`use "${file.name}" as the keypoint mapping`, async () => {
      const [{ text }] = await readTextFiles([file], 1024 * 1024);
      let value: unknown;
      try {
        value = JSON.parse(text);
      } catch (e) {
        return `it is not valid JSON (${e instanceof Error ? e.message : String(e)})`;
      }
      if (typeof value !== 'object' || value === null || Array.isArray(value)) return 'expected an object of point name → keypoint alternatives';
      this.mapping = { name: file.name, value: value as KeypointMapping };
      this.mappingInfo.textContent = `Mapping: ${file.name} (${Object.keys(value).length} points)`;
      return null;
    });
  }

  /** Where a reference motion stands: on the floor under the drawing camera's target. */
  private referenceSpot(): WorldPoint {
    const { target } = this.host.store.document.scene.camera;
    return [target[0], 0, target[2]];
  }

  /** A loaded reference motion read again with the File axis or Position channels just chosen: it lay on the floor, or stood doubled. */
  private rereadReference(): void {
    const m = this.reference.motion;
    if (!m) return;
    const problem = this.reference.load(m.name, m.text, this.referenceSpot(), this.importUpAxis(), this.importPositions());
    if (problem) this.fail(`read "${m.name}" again`, problem);
    this.refreshReference();
  }

  private removeReference(): void {
    this.reference.clear();
    this.refreshReference();
  }

  private setGhost(on: boolean): void {
    this.reference.visible = on;
    this.refreshReference();
  }

  private setCaptureFps(fps: number): void {
    const m = this.reference.motion;
    if (m && Number.isFinite(fps) && fps >= 1 && fps <= 10_000) m.captureFps = fps;
    else this.host.notify('The capture rate must be from 1 to 10000 frames per second.');
    this.refreshReference();
  }

  private setGhostOffset(seconds: number): void {
    if (Number.isFinite(seconds) && seconds >= 0) this.reference.timeOffset = seconds;
    this.refreshReference();
  }

  private refreshReference(): void {
    const m = this.reference.motion;
    this.referenceInfo.textContent = m ? `Reference motion: ${m.name} — ${m.clip.frameCount} frames at ${+m.captureFps.toFixed(2)} fps, ${m.skeleton.joints.length} points${m.clip.restatesOffsets ? ', its position channels replacing the OFFSETs (Blender)' : ''}.` : '';
    this.referenceControls.hidden = !m;
    if (m && document.activeElement !== this.fields.ghostFps) this.fields.ghostFps.value = String(+m.captureFps.toFixed(3));
    this.reference.sync3d(this.host.store.document, this.host.session.state.frame);
    this.host.build.invalidate();
    this.host.redrawSheet();
  }

  /** Runs an import; any refusal or exception becomes one clear message, with the work untouched. */
  private async guard(action: string, run: () => Promise<string | null>): Promise<boolean> {
    let problem: string | null;
    try {
      problem = await run();
    } catch (e) {
      problem = e instanceof Error ? e.message : String(e);
    }
    if (problem) return this.fail(action, problem);
    this.lastError = null;
    return true;
  }

  /** Shows `Could not <action>: <problem>. Your current work is unchanged.` as an error toast. */
  private fail(action: string, problem: string): false {
    const sentence = /[.!?]$/.test(problem) ? problem : `${problem}.`;
    this.lastError = `Could not ${action}: ${sentence} Your current work is unchanged.`;
    this.host.error(this.lastError);
    return false;
  }
}

