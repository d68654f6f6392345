import type { DocumentCamera, Frame, Grid, ProjectDocument } from './schema.ts';
import { CURRENT_VERSION, DOCUMENT_FORMAT } from './schema.ts';

/** A frame with empty rough and clean cels, shown for one frame of screen time. */
export function emptyFrame(id: string): Frame {
  return { id, hold: 1, layers: { rough: { strokes: [] }, clean: { strokes: [] } } };
}

/**
 * The default drawing camera: 1920 x 1080, 35 degree vertical field of view, 6 m in front of a
 * figure-height target, so a 1.8 m person fills about 60% of the sheet's height.
 */
export function defaultCamera(): DocumentCamera {
  return {
    projection: 'perspective',
    position: [0, 1, 6],
    target: [0, 1, 0],
    up: [0, 1, 0],
    fovY: 35,
    width: 1920,
    height: 1080,
  };
}

/**
 * The default construction grid: 2 m x 2 m in the world's XY plane centred 1 m up, facing the
 * default camera, in 10 cm cells — big enough for a standing figure at the origin.
 */
export function defaultGrid(): Grid {
  return { origin: [0, 1, 0], rotation: [0, 0, 0], width: 2, height: 2, divisions: 20 };
}

/** A blank project: one empty frame at 24 fps, both cel layers visible and unlocked, no skeleton, no objects. */
export function newDocument(firstFrameId: string, name = 'Untitled'): ProjectDocument {
  return {
    format: DOCUMENT_FORMAT,
    version: CURRENT_VERSION,
    name,
    scene: { fps: 24, camera: defaultCamera(), skeleton: { points: [], segments: [] }, grid: defaultGrid(), poses: {}, objects: [], meshes: [], renderCamera: null },
    layerSettings: { rough: { visible: true, locked: false }, clean: { visible: true, locked: false } },
    reference: null,
    frames: [emptyFrame(firstFrameId)],
  };
}
