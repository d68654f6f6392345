import { CliError, type VerbArgs } from './verb.ts';

type Values = VerbArgs['values'];

/** The string value of `--name`, or undefined when absent. */
function text(values: Values, name: string): string | undefined {
  const v = values[name];
  return typeof v === 'string' ? v : undefined;
}

/** A number as a person writes one: digits, a point, an exponent. */
const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

/**
 * `--name` as a finite number in [min, max], or undefined when absent; anything else is a usage
 * error naming the option. Declare the option `number: true` (see `VerbOption`) so a negative
 * value reaches this check.
 */
export function numberOption(values: Values, name: string, min: number, max: number, whole = false): number | undefined {
  const raw = text(values, name);
  if (raw === undefined) return undefined;
  // Decimal only: Number() also reads "0x10", "0b1", "Infinity" and " 5", which no one means here.
  const n = DECIMAL.test(raw) ? Number(raw) : NaN;
  if (!(Number.isFinite(n) && n >= min && n <= max && (!whole || Number.isInteger(n)))) {
    throw new CliError(`--${name}: expected ${whole ? 'a whole number' : 'a number'} from ${min} to ${max}, got ${JSON.stringify(raw)}`);
  }
  return n;
}

/**
 * `--name` as one of `choices` in any case (`--up z` is `--up Z`: a shell user should not have to
 * remember which options are capitals), or undefined when absent.
 */
export function choiceOption<T extends string>(values: Values, name: string, choices: readonly T[]): T | undefined {
  const raw = text(values, name);
  if (raw === undefined) return undefined;
  const choice = choices.find((c) => c.toLowerCase() === raw.toLowerCase());
  if (choice === undefined) throw new CliError(`--${name}: expected ${choices.join(', ')}, got ${JSON.stringify(raw)}`);
  return choice;
}

/** The required `-o/--output` file name. */
export function outputOption(values: Values, verb: string): string {
  const out = text(values, 'output');
  if (out === undefined || out === '') throw new CliError(`--output: expected a file name (see flipbook3d ${verb} --help)`);
  return out;
}

/** The one input path a verb takes. */
export function oneInput(positionals: string[], verb: string, what = 'input file'): string {
  if (positionals.length !== 1) throw new CliError(`expected one ${what}, got ${positionals.length} (see flipbook3d ${verb} --help)`);
  return positionals[0];
}
