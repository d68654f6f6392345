import type { ParseArgsConfig } from 'node:util';

/** Parsed arguments of one verb: positionals and option values as `node:util` parseArgs gives them. */
export interface VerbArgs {
  positionals: string[];
  values: Record<string, string | boolean | undefined>;
}

/**
 * One option in `parseArgs` form. `number: true` marks one whose value is a number (read with
 * `numberOption`): after it, `-5` is its value, where after any other a dash starts the next
 * option (`-o -5` is a forgotten file name, not a file named "-5").
 */
export type VerbOption = NonNullable<ParseArgsConfig['options']>[string] & { number?: true };

/**
 * One CLI verb: it parses its arguments, calls one core function and writes the result. The
 * dispatcher handles `--help`, unknown options and exit codes.
 */
export interface Verb {
  name: string;
  /** One line for the tool's help. */
  summary: string;
  /** The verb's full help text. */
  help: string;
  /** Options besides `-h/--help`, in `parseArgs` form, those that take a number marked so. */
  options: Record<string, VerbOption>;
  run(args: VerbArgs): Promise<void>;
}

/** Exit status for bad input or usage: the message names the argument or field. */
export const EXIT_BAD_INPUT = 2;
/** Exit status for everything else that fails: an internal error or an unwritable output. */
export const EXIT_FAILURE = 1;

/** A failure the user can fix, reported as `flipbook3d <verb>: <message>` with its exit status. */
export class CliError extends Error {
  constructor(
    message: string,
    readonly exitCode: number = EXIT_BAD_INPUT,
  ) {
    super(message);
  }
}
