import type { ProjectDocument } from './schema.ts';

const isNumberArray = (v: unknown): v is number[] => Array.isArray(v) && v.every((x) => typeof x === 'number');

/** Indented JSON where number arrays, and arrays of them, stay on one line. */
function write(value: unknown, indent: string): string {
  if (isNumberArray(value)) return `[${value.map((x) => JSON.stringify(x)).join(',')}]`;
  if (Array.isArray(value)) {
    if (value.length > 0 && value.every(isNumberArray)) return `[${value.map((a) => write(a, '')).join(',')}]`;
    if (value.length === 0) return '[]';
    const inner = indent + ' ';
    return `[\n${value.map((v) => inner + write(v, inner)).join(',\n')}\n${indent}]`;
  }
  if (value !== null && typeof value === 'object') {
    const entries = Object.entries(value).filter(([, v]) => v !== undefined);
    if (entries.length === 0) return '{}';
    const inner = indent + ' ';
    return `{\n${entries.map(([k, v]) => `${inner}${JSON.stringify(k)}: ${write(v, inner)}`).join(',\n')}\n${indent}}`;
  }
  return JSON.stringify(value);
}

/**
 * The text of a `.flipbook3d` file: indented JSON, except that number arrays (vectors, stroke
 * points) and a stroke's list of points each stay on one line — one line per stroke keeps files
 * small (about 25 bytes per pen sample) yet diffable in git.
 */
export function serializeDocument(doc: ProjectDocument): string {
  return write(doc, '') + '\n';
}
