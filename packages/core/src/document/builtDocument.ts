import { z } from 'zod';
import { loadDocument } from './loadDocument.ts';
import { rigidGroupSchema, type DocumentCamera, type DocumentPose, type DocumentSkeleton, type Frame, type Grid, type ProjectDocument } from './schema.ts';

/** The pose fields an importer fills; later versions' extra pose fields take their defaults. */
export type BuiltPose = Pick<DocumentPose, 'targets' | 'pins' | 'flips' | 'key' | 'positions'>;

/** What an importer makes: a version-3 scene (camera, grid, skeleton, poses) and its drawings, plus the skeleton's rigid groups (version 6). */
export interface BuiltScene {
  name: string;
  fps: number;
  camera: DocumentCamera;
  grid: Grid;
  skeleton: DocumentSkeleton;
  poses: Record<string, BuiltPose>;
  frames: Frame[];
}

/** Why an importer's scene was refused: the input, not a saved project, is what the user has. */
const invalidScene = (path: string, detail: string): string => `the scene made from it would be invalid: ${path}: ${detail}`;

/**
 * A current-version document from an importer's scene. The scene is written as a version-3
 * file and loaded like one, so the migrations add whatever later versions hold (costume,
 * keyframe easing) with their defaults, and the result is validated: a problem in what the
 * importer made is reported as a sentence naming the path, not saved. The skeleton's rigid groups,
 * which version 3 had no place for, are validated and put back after the migrations.
 */
export function builtDocument(scene: BuiltScene): { ok: true; document: ProjectDocument } | { ok: false; error: string } {
  const loaded = loadDocument({
    format: 'flipbook3d',
    version: 3,
    name: scene.name,
    scene: { fps: scene.fps, camera: scene.camera, skeleton: scene.skeleton, grid: scene.grid, poses: scene.poses },
    layerSettings: { rough: { visible: true, locked: false }, clean: { visible: true, locked: false } },
    reference: null,
    frames: scene.frames,
  });
  if (!loaded.ok) return { ok: false, error: loaded.error.path !== undefined && loaded.error.detail !== undefined ? invalidScene(loaded.error.path, loaded.error.detail) : loaded.error.message };
  const groups = scene.skeleton.rigidGroups;
  if (!groups?.length) return { ok: true, document: loaded.document };
  const checked = z.array(rigidGroupSchema).safeParse(groups);
  if (!checked.success) {
    const issue = checked.error.issues[0];
    return { ok: false, error: invalidScene(['scene', 'skeleton', 'rigidGroups', ...issue.path].join('.'), issue.message) };
  }
  const doc = loaded.document;
  return { ok: true, document: { ...doc, scene: { ...doc.scene, skeleton: { ...doc.scene.skeleton, rigidGroups: checked.data } } } };
}
