import { skeletonToDocument } from '../../document/documentSkeleton.ts';
import { drawingNumber, stickFigureStrokes } from '../../document/flipbookFromMotion.ts';
import { defaultCamera, defaultGrid } from '../../document/newDocument.ts';
import { builtDocument, type BuiltPose } from '../../document/builtDocument.ts';
import type { DocumentPose, Frame, ProjectDocument } from '../../document/schema.ts';
import { seededRandom } from '../../math/seededRandom.ts';
import type { PixelPoint } from '../../math/vec3.ts';
import type { RigidGroup } from '../../skeleton/rigidGroups.ts';
import type { Skeleton } from '../../skeleton/skeleton.ts';
import { fitProportions } from '../../skeleton/fitProportions.ts';
import { strokeChains } from '../../skeleton/strokeChains.ts';
import { bipedRigidGroups, bipedTemplate } from '../../skeleton/templates.ts';
import { importKeypoints, type KeypointFile, type KeypointFormat, type KeypointImport, type KeypointImportOptions } from './importKeypoints.ts';

/** Options of {@link keypointsToScene}; defaults in {@link KEYPOINTS_SCENE_DEFAULTS}. */
export interface KeypointsSceneOptions {
  /** The skeleton to lift onto; its point names must include every mapped keypoint name. Default the biped template. */
  skeleton: Skeleton | undefined;
  /** The given skeleton's rigid bodies (a capture's, kept with a scene's skeleton), stored with it for the solve; the biped template brings its own pelvis. */
  rigidGroups: RigidGroup[];
  /** Frame rate of the footage the keypoints came from. */
  fps: number;
  /** Frame ids are this prefix and the frame number. */
  idPrefix: string;
  /**
   * Fit the skeleton's limb lengths to the keypoints ({@link fitProportions}): the person filmed
   * is not the template. Undefined: for the biped template, not for a given skeleton (a capture's
   * or a scene's, whose lengths are meant).
   */
  fitProportions: boolean | undefined;
  /** Trace the keypoints as a stick figure on the rough layer, to see them and draw over them. */
  trace: boolean;
  /** Seed of the trace's hand wobble. */
  seed: number;
  name: string;
}

/** Defaults for {@link KeypointsSceneOptions}. */
export const KEYPOINTS_SCENE_DEFAULTS: KeypointsSceneOptions = {
  skeleton: undefined,
  rigidGroups: [],
  fitProportions: undefined,
  fps: 30,
  idPrefix: 'k',
  trace: true,
  seed: 19910501,
  name: 'Keypoints',
};

/**
 * What became of the skeleton's limb lengths: fitted to the keypoints, kept as asked (or as a
 * given skeleton's default), or kept because fitting was wanted but the keypoints were too few
 * to read them (see `fitProportions`).
 */
export type KeypointProportions = 'fitted' | 'kept' | 'too few frames';

/** The project and what became of its limb lengths, or why it could not be made (a sentence). */
export type KeypointsSceneResult = { ok: true; document: ProjectDocument; proportions: KeypointProportions } | { ok: false; error: string };

/**
 * A project ready to lift from imported 2D keypoints: one frame per keypoint frame, whose pose
 * holds the keypoints as targets (no 3D positions yet), the biped template (or the given
 * skeleton) as the skeleton, its limb lengths fitted to the keypoints (see `fitProportions`),
 * and a drawing camera whose sheet is the footage's image size. A point below the confidence
 * threshold simply has no target in that frame. With `trace`, the rough layer shows the
 * keypoints as a pencil stick figure.
 */
export function keypointsToScene(imported: KeypointImport, options: Partial<KeypointsSceneOptions> = {}): KeypointsSceneResult {
  const o = { ...KEYPOINTS_SCENE_DEFAULTS, ...options };
  if (!(Number.isFinite(o.fps) && o.fps >= 1 && o.fps <= 120)) return { ok: false, error: `fps: expected a frame rate from 1 to 120, got ${o.fps}` };
  if (imported.frames.length === 0) return { ok: false, error: 'the keypoints hold no frames' };
  const given = o.skeleton ?? bipedTemplate();
  const byName = new Map(given.joints.map((p, j) => [p.name, j]));
  const jointOf: number[] = [];
  for (const name of imported.joints) {
    const j = byName.get(name);
    if (j === undefined) return { ok: false, error: `mapping: "${name}" is not a point of the skeleton (points: ${given.joints.map((p) => p.name).join(', ')})` };
    jointOf.push(j);
  }
  const pixels = imported.frames.map((f) => {
    const at: (PixelPoint | undefined)[] = given.joints.map(() => undefined);
    f.points.forEach((p, i) => p && (at[jointOf[i]] = p));
    return at;
  });
  const wanted = o.fitProportions ?? !o.skeleton;
  const fit = wanted ? fitProportions(given, pixels) : null;
  const skeleton = fit?.skeleton ?? given;
  const doc = skeletonToDocument(skeleton, '', o.skeleton ? o.rigidGroups : bipedRigidGroups(skeleton));
  const width = Math.max(1, Math.ceil(imported.imageSize.width));
  const height = Math.max(1, Math.ceil(imported.imageSize.height));
  if (!(width <= 100_000 && height <= 100_000)) return { ok: false, error: `imageSize: ${width}×${height} pixels is larger than 100000 on a side` };
  const chains = strokeChains(skeleton);
  const random = seededRandom(o.seed);
  const weight = skeleton.joints.map(() => 1);
  const frames: Frame[] = [];
  const poses: Record<string, BuiltPose> = {};
  pixels.forEach((at, k) => {
    const id = `${o.idPrefix}${drawingNumber(k, imported.frames.length)}`;
    const targets: DocumentPose['targets'] = {};
    at.forEach((p, j) => p && (targets[doc.points[j].id] = [p[0], p[1]]));
    const rough = o.trace ? stickFigureStrokes(skeleton, chains, at.map((p) => p ?? null), weight, random, { color: '#8a8f99', lineWidth: 3, wobble: 0.6, idPrefix: `${id}r` }) : [];
    frames.push({ id, hold: 1, layers: { rough: { strokes: rough }, clean: { strokes: [] } } });
    poses[id] = { targets, pins: {}, flips: {}, key: true, positions: {} };
  });
  const built = builtDocument({ name: o.name, fps: o.fps, camera: { ...defaultCamera(), width, height }, grid: defaultGrid(), skeleton: doc, poses, frames });
  return built.ok ? { ...built, proportions: fit ? 'fitted' : wanted ? 'too few frames' : 'kept' } : built;
}

/**
 * {@link importKeypoints} then {@link keypointsToScene}: pose-estimator files (one, or a
 * folder's) straight to a project ready to lift. Never throws on bad input.
 */
export function keypointFilesToScene(
  files: KeypointFile[],
  format: KeypointFormat,
  options: { read?: Partial<KeypointImportOptions>; scene?: Partial<KeypointsSceneOptions> } = {},
): KeypointsSceneResult & { imported?: KeypointImport } {
  const read = importKeypoints(files, format, options.read);
  if (!read.ok) return read;
  const made = keypointsToScene(read.value, options.scene);
  return made.ok ? { ...made, imported: read.value } : made;
}
