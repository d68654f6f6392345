import type { ProjectDocument } from './schema.ts';

/**
 * The text of a `.flipbook3d` file: indented JSON with every all-number array (stroke points,
 * vectors) kept on one line, so files stay small yet diff well in git.
 */
export function serializeDocument(doc: ProjectDocument): string {
  const text = JSON.stringify(doc, null, 1);
  // Collapses `[\n 1,\n 2\n]` whose items are all plain numbers; strings never match because
  // the item pattern excludes quotes, so string contents are left alone.
  return text.replace(/\[\s*(-?[\d.eE+-]+(?:,\s*-?[\d.eE+-]+)*)\s*\]/g, (_, items: string) => `[${items.replace(/\s+/g, '')}]`) + '\n';
}
