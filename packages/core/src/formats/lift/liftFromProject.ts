import { documentSequence } from '../../document/documentSequence.ts';
import { documentSkeleton } from '../../document/documentSkeleton.ts';
import { loadDocument } from '../../document/loadDocument.ts';
import { DOCUMENT_FORMAT } from '../../document/schema.ts';
import type { ParseResult } from './parseJson.ts';
import type { LiftInput } from './parseLift.ts';

/** Whether parsed JSON claims to be a Flipbook3D project (`"format": "flipbook3d"`) rather than a lift file. */
export function isProjectJson(value: unknown): boolean {
  return typeof value === 'object' && value !== null && (value as { format?: unknown }).format === DOCUMENT_FORMAT;
}

/**
 * A `.flipbook3d` project as lift input: its skeleton (with the rigid groups it stores), its
 * drawing camera, its drawings' rate (see `documentSequence`) and the drawn targets, pins and
 * explicit flips of every posed drawing, in order — exactly what the app's "Solve sequence"
 * solves over the whole project.
 * Drawings without drawn targets are left out. Never throws on bad input: a file that does not
 * load (a degenerate camera among the reasons) or a project with nothing posed comes back as a
 * sentence.
 */
export function liftFromProject(value: unknown): ParseResult<LiftInput> {
  const loaded = loadDocument(value);
  if (!loaded.ok) return { ok: false, error: loaded.error.message };
  const doc = loaded.document;
  const view = documentSkeleton(doc.scene.skeleton);
  const { indices, frames, fps } = documentSequence(doc, view);
  if (!frames.length) return { ok: false, error: 'scene.poses: no drawing has drawn targets, so there is nothing to lift' };
  return { ok: true, value: { skeleton: view.skeleton, camera: doc.scene.camera, frames, mode: 'auto', fps, rigidGroups: view.rigidGroups, project: { doc, view, indices } } };
}
