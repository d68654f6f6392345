import type { z } from 'zod';
import { checkMigrationChain, MIGRATIONS, type Migration } from './migrations.ts';
import { CURRENT_VERSION, DOCUMENT_FORMAT, documentSchema, type ProjectDocument } from './schema.ts';

/** Why a file was refused. The message is a full sentence fit to show the user as is. */
export interface DocumentError {
  kind: 'not-json' | 'not-a-project' | 'newer-version' | 'invalid';
  message: string;
  /** For `invalid`: the dotted path of the first problem, e.g. `frames.3.layers.rough.strokes.0.points`. */
  path?: string;
  /** For `invalid`: what is wrong there, without the path. */
  detail?: string;
}

/** The outcome of loading: a current-version document (with the migrations applied), or why not. */
export type LoadResult =
  | { ok: true; document: ProjectDocument; migrated: string[] }
  | { ok: false; error: DocumentError };

/**
 * Parses the text of a `.flipbook3d` file. Never throws on bad input: invalid JSON (corrupt or
 * truncated), a non-project, a newer version or a schema violation all come back as an error.
 */
export function parseDocument(text: string): LoadResult {
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    const detail = e instanceof Error ? e.message : String(e);
    return {
      ok: false,
      error: { kind: 'not-json', message: `The file is not valid JSON, so it is corrupt or truncated (${detail}).` },
    };
  }
  return loadDocument(value);
}

/**
 * Validates and upgrades already-parsed JSON to the current version: checks `format`, refuses
 * newer versions, validates against the file's own version schema (so error paths point into the
 * file as written), runs each migration in order, then validates the result.
 */
export function loadDocument(value: unknown, migrations: readonly Migration[] = MIGRATIONS): LoadResult {
  checkMigrationChain(migrations);
  if (typeof value !== 'object' || value === null || Array.isArray(value) || (value as { format?: unknown }).format !== DOCUMENT_FORMAT) {
    return {
      ok: false,
      error: { kind: 'not-a-project', message: `This is not a Flipbook3D project: it has no "format": "${DOCUMENT_FORMAT}" field.` },
    };
  }
  const version = (value as { version?: unknown }).version;
  if (typeof version !== 'number' || !Number.isInteger(version) || version < 1) {
    return invalid('version', `expected a whole number from 1 to ${CURRENT_VERSION}, got ${JSON.stringify(version) ?? 'nothing'}`);
  }
  if (version > CURRENT_VERSION) {
    return {
      ok: false,
      error: {
        kind: 'newer-version',
        message: `This project was saved by a newer Flipbook3D (document version ${version}); this app reads versions up to ${CURRENT_VERSION}. Update the app to open it.`,
      },
    };
  }
  let doc: unknown = value;
  const migrated: string[] = [];
  for (const m of migrations.slice(version - 1)) {
    const checked = m.schema.safeParse(doc);
    if (!checked.success) return fromIssues(checked.error.issues, m.from);
    doc = m.migrate(checked.data as never);
    migrated.push(m.name);
  }
  const checked = documentSchema.safeParse(doc);
  if (!checked.success) return fromIssues(checked.error.issues, CURRENT_VERSION);
  return { ok: true, document: checked.data, migrated };
}

/** The sentence a damaged project is refused with: the path of what is wrong, and what. */
export const damagedMessage = (path: string, detail: string): string => `The project is damaged: ${path}: ${detail}.`;

function invalid(path: string, detail: string): LoadResult {
  return { ok: false, error: { kind: 'invalid', path, detail, message: damagedMessage(path, detail) } };
}

function fromIssues(issues: z.core.$ZodIssue[], version: number): LoadResult {
  const first = issues[0];
  const path = first.path.map(String).join('.') || '(document)';
  const more = issues.length > 1 ? ` (and ${issues.length - 1} more problem${issues.length > 2 ? 's' : ''})` : '';
  const result = invalid(path, `${first.message}${more}`);
  if (!result.ok && version !== CURRENT_VERSION) result.error.message += ` [version ${version} file]`;
  return result;
}
