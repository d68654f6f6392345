/// <reference types="node" />
/**
 * Test helper: the JSON examples of the lift format's spec, read from the spec itself so the
 * tests follow the document outside tools rely on: the repository's copy, `docs/lift-format.md`,
 * which a test holds to the shared original (`shared/spec/lift-format.md`, beside the repository).
 */
import { readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

/** Absolute path of the repository's copy of the lift format spec. */
export const LIFT_SPEC_PATH = resolve(dirname(fileURLToPath(import.meta.url)), '../../../docs/lift-format.md');
/** Absolute path of the shared original it is a copy of. */
export const SHARED_LIFT_SPEC_PATH = resolve(dirname(fileURLToPath(import.meta.url)), '../../../../shared/spec/lift-format.md');

function specJsonBlocks(): string[] {
  const spec = readFileSync(LIFT_SPEC_PATH, 'utf8');
  return [...spec.matchAll(/```json\n([\s\S]*?)```/g)].map((m) => m[1]);
}

/** The spec's `flipbook3d.lift/1` input example, as text. */
export function liftSpecInputText(): string {
  return specJsonBlocks()[0];
}

/** The spec's `flipbook3d.pose3d/1` output example, as text. */
export function liftSpecOutputText(): string {
  return specJsonBlocks()[1];
}
