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
 * A per-parse zod error map wording each issue as what was expected and what was found:
 * `missing, expected a finite number`, `expected "toward" or "away", got a string ("left")`.
 * Messages set by a schema itself (`expected [u, v]`) take precedence. Use as
 * `schema.safeParse(value, { error: fieldError })`, then {@link issueMessage}.
 */
export const fieldError: z.core.$ZodErrorMap = (issue) => {
  switch (issue.code) {
    case 'invalid_type':
      return expectation(EXPECTED[issue.expected] ?? issue.expected, issue.input);
    case 'invalid_value':
      return expectation(oneOf(issue.values.map((v) => JSON.stringify(v))), issue.input);
    case 'unrecognized_keys':
      return 'unknown field';
    case 'too_small':
      if (issue.origin === 'string' && issue.minimum === 1) return 'expected a non-empty string';
      if (issue.origin === 'number') return `expected a number >= ${issue.minimum}, got ${describeValue(issue.input)}`;
      return undefined;
    default:
      return undefined;
  }
};

/**
 * One issue of a parse made with {@link fieldError} as a sentence naming the field:
 * `frames[3].points.knee: expected [u, v], got an array of 1`. An unknown key is named itself:
 * `frames[1].pin: unknown field`.
 */
export function issueMessage(issue: z.core.$ZodIssue): string {
  const path = issue.code === 'unrecognized_keys' ? [...issue.path, issue.keys[0]] : issue.path;
  return `${formatPath(path)}: ${issue.message}`;
}

/** `"a"`, `"a" or "b"`, `"a", "b" or "c"`. */
function oneOf(options: string[]): string {
  return options.length <= 2 ? options.join(' or ') : `${options.slice(0, -1).join(', ')} or ${options[options.length - 1]}`;
}
