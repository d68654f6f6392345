import type { z } from 'zod';
import { describeValue, expectation } from './liftSchema.ts';

/**
 * Formats a path into a JSON document the way a reader would write it in code:
 * `frames[3].points.knee`, `frames[1].flips["knee>ankle"]`. Keys that are not identifiers are
 * quoted in brackets so the path stays unambiguous.
 */
export function formatPath(path: readonly PropertyKey[]): string {
  let out = '';
  for (const key of path) {
    if (typeof key === 'number') out += `[${key}]`;
    else if (typeof key === 'string' && /^[A-Za-z_$][\w$]*$/.test(key)) out += out ? `.${key}` : key;
    else out += `[${JSON.stringify(String(key))}]`;
  }
  return out || '(document)';
}

const EXPECTED: Record<string, string> = {
  number: 'a finite number',
  string: 'a string',
  object: 'an object',
  record: 'an object',
  array: 'an array',
  tuple: 'an array',
  boolean: 'true or false',
};

/**
 * One zod issue as a user-facing sentence naming the field: `camera.fovY: missing, expected a
 * finite number`. Issues whose schema set its own message keep it.
 *
 * Needs the issue's `input`, so parse with `{ reportInput: true }`.
 */
export function issueMessage(issue: z.core.$ZodIssue): string {
  const at = formatPath(issue.path);
  switch (issue.code) {
    case 'invalid_type': {
      if (!/^Invalid input/.test(issue.message)) return `${at}: ${issue.message}`;
      return `${at}: ${expectation(EXPECTED[issue.expected] ?? issue.expected, issue.input)}`;
    }
    case 'invalid_value':
      return `${at}: ${expectation(oneOf(issue.values.map((v) => JSON.stringify(v))), issue.input)}`;
    case 'unrecognized_keys':
      return `${formatPath([...issue.path, issue.keys[0]])}: unknown field`;
    case 'too_small':
      if (issue.origin === 'string' && issue.minimum === 1) return `${at}: expected a non-empty string`;
      if (issue.origin === 'number') return `${at}: expected a number >= ${issue.minimum}, got ${describeValue(issue.input)}`;
      return `${at}: ${issue.message}`;
    default:
      return `${at}: ${issue.message}`;
  }
}

/** `"a"`, `"a" or "b"`, `"a", "b" or "c"`. */
function oneOf(options: string[]): string {
  return options.length <= 2 ? options.join(' or ') : `${options.slice(0, -1).join(', ')} or ${options[options.length - 1]}`;
}
