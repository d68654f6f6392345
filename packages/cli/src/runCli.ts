import { parseArgs } from 'node:util';
import { CliError, EXIT_BAD_INPUT, EXIT_FAILURE, type Verb } from './verb.ts';
import { VERBS } from './verbs.ts';

/** The tool's help text, listing every verb. */
export function toolHelp(verbs: readonly Verb[] = VERBS): string {
  const width = Math.max(...verbs.map((v) => v.name.length));
  return [
    'flipbook3d: lift 2D stick-figure drawings into 3D poses (Flipbook3D)',
    '',
    'Usage: flipbook3d <verb> [arguments]',
    '       flipbook3d <verb> --help',
    '',
    'Verbs:',
    ...verbs.map((v) => `  ${v.name.padEnd(width)}  ${v.summary}`),
    '',
    'Exit status: 0 done; 2 bad input or usage (the message names the field); 1 anything else.',
    '',
  ].join('\n');
}

/**
 * Runs one command line (without the node and script arguments) and returns the exit status.
 * Messages go to standard error; only a verb's output goes to standard output.
 */
export async function runCli(argv: string[], verbs: readonly Verb[] = VERBS): Promise<number> {
  const [name, ...rest] = argv;
  if (name === undefined) {
    process.stderr.write(toolHelp(verbs));
    return EXIT_BAD_INPUT;
  }
  if (name === '-h' || name === '--help' || name === 'help') {
    const asked = name === 'help' ? rest[0] : undefined;
    const verb = asked !== undefined ? verbs.find((v) => v.name === asked) : undefined;
    if (asked !== undefined && !verb) {
      process.stderr.write(`flipbook3d help: unknown verb ${JSON.stringify(asked)} (verbs: ${verbs.map((v) => v.name).join(', ')})\n`);
      return EXIT_BAD_INPUT;
    }
    process.stdout.write(verb ? verb.help : toolHelp(verbs));
    return 0;
  }
  const verb = verbs.find((v) => v.name === name);
  if (!verb) {
    process.stderr.write(`flipbook3d: unknown verb ${JSON.stringify(name)} (verbs: ${verbs.map((v) => v.name).join(', ')}; see flipbook3d --help)\n`);
    return EXIT_BAD_INPUT;
  }
  try {
    let parsed;
    try {
      parsed = parseArgs({ args: negativeNumbersAsValues(rest, verb.options), options: { ...verb.options, help: { type: 'boolean', short: 'h' } }, allowPositionals: true, strict: true });
    } catch (e) {
      throw new CliError(`${e instanceof Error ? e.message : String(e)} (see flipbook3d ${verb.name} --help)`);
    }
    if (parsed.values.help) {
      process.stdout.write(verb.help);
      return 0;
    }
    await verb.run(parsed);
    return 0;
  } catch (e) {
    if (e instanceof CliError) {
      process.stderr.write(`flipbook3d ${verb.name}: ${e.message}\n`);
      return e.exitCode;
    }
    process.stderr.write(`flipbook3d ${verb.name}: internal error: ${e instanceof Error ? (e.stack ?? e.message) : String(e)}\n`);
    return EXIT_FAILURE;
  }
}

/**
 * `--name -5` as `--name=-5` for an option that takes a number: parseArgs refuses a value that
 * starts with a dash as ambiguous (it could be a forgotten argument followed by a flag), but no
 * flag looks like a number, so the verb's own check can say what range the option expects. Only
 * there: after `-o` a forgotten file name is likelier than a file named "-5".
 */
function negativeNumbersAsValues(args: readonly string[], options: Verb['options']): string[] {
  const out: string[] = [];
  for (let i = 0; i < args.length; i++) {
    const arg = args[i];
    out.push(arg);
    if (arg === '--') return [...out, ...args.slice(i + 1)];
    const name = arg.startsWith('--') ? arg.slice(2) : Object.keys(options).find((n) => arg === `-${options[n].short}`);
    if (name === undefined || !options[name]?.number || i + 1 === args.length) continue;
    const value = args[++i];
    const negative = value.length > 1 && value.startsWith('-') && !Number.isNaN(Number(value));
    if (negative) out[out.length - 1] = `--${name}=${value}`;
    else out.push(value);
  }
  return out;
}
