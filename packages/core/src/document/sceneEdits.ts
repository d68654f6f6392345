import { cameraProblem } from '../camera/camera.ts';
import { isFiniteVec } from '../math/vec3.ts';
import type { DocumentCamera, Grid, ProjectDocument } from './schema.ts';

/** A scene edit's outcome: the new document, or why the request was refused (a sentence). */
export type SceneEditResult = { ok: true; document: ProjectDocument } | { ok: false; message: string };

/**
 * Moves, turns or resizes the construction grid. Refused for non-finite numbers, a size that is
 * not positive, or divisions that are not a whole number from 1 to 400.
 */
export function setGrid(doc: ProjectDocument, patch: Partial<Grid>): SceneEditResult {
  const grid = { ...doc.scene.grid, ...patch };
  if (!isFiniteVec(grid.origin) || !isFiniteVec(grid.rotation)) return { ok: false, message: 'The grid position and rotation must be numbers.' };
  if (!(grid.width > 0 && grid.height > 0 && Number.isFinite(grid.width) && Number.isFinite(grid.height))) {
    return { ok: false, message: 'The grid width and height must be more than 0.' };
  }
  if (!Number.isInteger(grid.divisions) || grid.divisions < 1 || grid.divisions > 400) {
    return { ok: false, message: 'The grid divisions must be a whole number from 1 to 400.' };
  }
  return { ok: true, document: { ...doc, scene: { ...doc.scene, grid } } };
}

/**
 * Sets the drawing camera (the sheet is its image). Refused for a degenerate camera; the sheet
 * size is the caller's to keep, since strokes are in sheet pixels.
 */
export function setDrawingCamera(doc: ProjectDocument, camera: DocumentCamera): SceneEditResult {
  const problem = cameraProblem(camera);
  if (problem) return { ok: false, message: `That camera cannot be used (${problem.replace(/-/g, ' ')}).` };
  return { ok: true, document: { ...doc, scene: { ...doc.scene, camera } } };
}
