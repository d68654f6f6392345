import type { ProjectDocument } from './schema.ts';

/** A vector, a stroke point, or a rigid group's segment (its two end points' ids). */
const isFlatArray = (v: unknown): v is (number | string)[] => Array.isArray(v) && v.every((x) => typeof x === 'number' || typeof x === 'string');

/** Indented JSON where arrays of numbers or ids, and arrays of them, stay on one line. */
function write(value: unknown, indent: string): string {
  if (isFlatArray(value)) return `[${value.map((x) => JSON.stringify(x)).join(',')}]`;
  if (Array.isArray(value)) {
    if (value.length > 0 && value.every(isFlatArray)) return `[${value.map((a) => write(a, '')).join(',')}]`;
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
 * small (about 25 bytes per pen sample) yet diffable in git — and so does a rigid group's list of
 * segments (pairs of point ids).
 */
export function serializeDocument(doc: ProjectDocument): string {
  return write(doc, '') + '\n';
}
