import { loadDocument } from './loadDocument.ts';
import type { DocumentCamera, DocumentPose, DocumentSkeleton, Frame, Grid, ProjectDocument } from './schema.ts';

/** The pose fields an importer fills; later versions' extra pose fields take their defaults. */
export type BuiltPose = Pick<DocumentPose, 'targets' | 'pins' | 'flips' | 'key' | 'positions'>;

/** What an importer makes: a version-3 scene (camera, grid, skeleton, poses) and its drawings. */
export interface BuiltScene {
  name: string;
  fps: number;
  camera: DocumentCamera;
  grid: Grid;
  skeleton: DocumentSkeleton;
  poses: Record<string, BuiltPose>;
  frames: Frame[];
}

/**
 * A current-version document from an importer's scene. The scene is written as a version-3
 * file and loaded like one, so the migrations add whatever later versions hold (costume,
 * keyframe easing) with their defaults, and the result is validated: a problem in what the
 * importer made is reported as a sentence naming the path, not saved.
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
  return loaded.ok ? { ok: true, document: loaded.document } : { ok: false, error: loaded.error.message };
}
