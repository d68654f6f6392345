import { sceneMotion, type SceneMotion } from '../document/sceneMotion.ts';
import type { ProjectDocument } from '../document/schema.ts';
import { BVH_UP_AXES, type BvhUpAxis } from './bvh/bvhUpAxis.ts';
import { BVH_WRITE_DEFAULTS, writeBvh } from './bvh/writeBvh.ts';
import { sceneGltfObjects, type GltfPainter } from './gltf/sceneGltfObjects.ts';
import { writeGlb, writeGltf } from './gltf/writeGltf.ts';
import type { JointNaming } from './jointNames.ts';
import { withDefaults } from '../options/withDefaults.ts';

/** The file formats a scene exports to. */
export const EXPORT_FORMATS = ['glb', 'gltf', 'bvh'] as const;
/** One of {@link EXPORT_FORMATS}. */
export type ExportFormat = (typeof EXPORT_FORMATS)[number];

/** Options of {@link exportScene}; defaults in {@link EXPORT_SCENE_DEFAULTS}. */
export interface ExportSceneOptions {
  format: ExportFormat;
  /** Frame rate of the exported animation; default the scene's. */
  fps: number | undefined;
  /** Joint names: the skeleton's own, or Mixamo names for the biped's points. */
  naming: JointNaming;
  /** BVH only: file units per metre (100 writes centimetres). */
  unitScale: number;
  /** BVH only: the file's up axis. */
  upAxis: BvhUpAxis;
  /** glTF only: draws text and cel layers as pictures (the app passes one; without it they are left out and noted). */
  painter: GltfPainter | null;
}

/** Defaults for {@link ExportSceneOptions}. */
export const EXPORT_SCENE_DEFAULTS: ExportSceneOptions = { format: 'glb', fps: undefined, naming: 'skeleton', unitScale: 1, upAxis: 'Y', painter: null };

/** An exported file and what the user should be told about it. */
export interface SceneExport {
  /** The file's bytes (GLB) or text (glTF, BVH). */
  data: Uint8Array | string;
  /** File name extension without the dot. */
  extension: ExportFormat;
  /** MIME type for a download. */
  mimeType: string;
  /** Segments left out of the hierarchy to break cycles, as `"a>b"` keys (their points still move right). */
  brokenSegments: string[];
  /** By joint id (document point order): the joint's name in the file. */
  jointNames: string[];
  /** BVH only: joints that got position channels because the motion stretches their segment. */
  stretchedJoints: string[];
  /** The motion written. */
  motion: SceneMotion;
  /** Sentences about scene objects that were left out of the file (see sceneGltfObjects), to tell the user. */
  notes: string[];
}

/** The file, or why the scene cannot be exported (a sentence). */
export type SceneExportResult = { ok: true; value: SceneExport } | { ok: false; error: string };

const MIME: Record<ExportFormat, string> = { glb: 'model/gltf-binary', gltf: 'model/gltf+json', bvh: 'application/octet-stream' };

/**
 * A scene's animation as a glTF 2.0 (binary or text) or BVH file: the skeleton and every screen
 * frame's pose from {@link sceneMotion}; in glTF also the scene's objects ({@link sceneGltfObjects},
 * with `painter` drawing text and cel layers), and `notes` say what the file could not hold.
 * Fails with a sentence when the scene has nothing to export or an option is out of range.
 */
export function exportScene(doc: ProjectDocument, options: Partial<ExportSceneOptions> = {}): SceneExportResult {
  const o = withDefaults(EXPORT_SCENE_DEFAULTS, options);
  if (!EXPORT_FORMATS.includes(o.format)) return { ok: false, error: `format: expected ${EXPORT_FORMATS.join(', ')}, got ${JSON.stringify(o.format)}` };
  if (!(Number.isFinite(o.unitScale) && o.unitScale > 0)) return { ok: false, error: `unitScale: expected a positive number, got ${o.unitScale}` };
  if (!BVH_UP_AXES.includes(o.upAxis)) return { ok: false, error: `upAxis: expected ${BVH_UP_AXES.join(' or ')}, got ${JSON.stringify(o.upAxis)}` };
  const made = sceneMotion(doc, { fps: o.fps });
  if (!made.ok) return made;
  const motion = made.value;
  const { skeleton } = motion;
  const input = { frames: motion.frames, fps: motion.fps };
  if (o.format === 'bvh') {
    // Six decimals of a metre is a micrometre; in millimetres or smaller units the same precision needs more.
    const decimals = Math.min(15, BVH_WRITE_DEFAULTS.decimals + Math.max(0, Math.ceil(-Math.log10(o.unitScale))));
    const r = writeBvh(skeleton, input, { naming: o.naming, unitScale: o.unitScale, upAxis: o.upAxis, decimals });
    const n = doc.scene.objects.length;
    const notes = n ? [`BVH holds the skeleton's motion only; the ${n} scene object${n === 1 ? ' was' : 's were'} left out (glTF carries them)`] : [];
    return { ok: true, value: { data: r.text, extension: 'bvh', mimeType: MIME.bvh, brokenSegments: r.brokenSegments, jointNames: r.jointNames, stretchedJoints: r.stretchedJoints, motion, notes } };
  }
  // The costume, props, cameras and lights ride along as their own animated nodes.
  const baked = sceneGltfObjects(doc, motion, o.painter);
  const gltfOptions = { naming: o.naming, animationName: doc.name || 'flipbook', objects: baked.objects };
  const r = o.format === 'glb' ? writeGlb(skeleton, input, gltfOptions) : writeGltf(skeleton, input, gltfOptions);
  const data = 'bytes' in r ? r.bytes : r.text;
  return { ok: true, value: { data, extension: o.format, mimeType: MIME[o.format], brokenSegments: r.brokenSegments, jointNames: r.jointNames, stretchedJoints: [], motion, notes: baked.notes } };
}
