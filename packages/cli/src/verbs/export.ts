import { BVH_UP_AXES, EXPORT_FORMATS, exportScene, parseDocument, type ExportFormat } from '@flipbook3d/core';
import { choiceOption, numberOption, oneInput, outputOption } from '../options.ts';
import { inputName, readInput } from '../readInput.ts';
import { CliError, type Verb } from '../verb.ts';
import { checkOutputs, writeOutputs } from '../writeOutput.ts';

const HELP = `Usage: flipbook3d export SCENE.flipbook3d -o FILE [--format glb|gltf|bvh] [--fps N] [--names mixamo]

Exports a scene's skeleton and the 3D pose of every screen frame (each drawing held for its
exposure) as an animation: glTF 2.0 binary (.glb) or text (.gltf) — a skin of one joint per
skeleton point, with a stick-figure mesh — or BVH. SCENE may be - for standard input.

Options:
  --format FORMAT     glb, gltf or bvh (default: from the output's extension)
  -o, --output FILE   the file to write, - for standard output (atomically: it is
                      complete or untouched; never the input file)
  --fps N             frame rate of the animation (default the scene's; above 0, at
                      most 1000); frame k shows what is on screen at k / N seconds, and
                      a rate leaving several drawings fewer than 2 frames is refused
  --names NAMING      skeleton: the points' own names (default); mixamo: Mixamo names
                      (mixamorig:Hips...) for the biped's points, rooted at the hips
  --unit-scale N      BVH only: file units per metre (default 1; 100 writes centimetres)
  --up Y|Z            BVH only: the file's up axis (default Y)
  -h, --help          show this help

Standard error lists segments left out of the hierarchy to break a closed loop (every point
still moves exactly), joints given position channels because their segment stretches,
drawings without a 3D pose (they show the nearest posed drawing), and scene objects the file
cannot hold (ambient lights, overlays; text and cel layers, which only the app can draw).
Exit status: 0 done; 2 bad input or usage (no output is written); 1 the output could not be
written, or an internal error.
`;

/** `flipbook3d export`: parse arguments, call {@link exportScene}, write the file. */
export const exportVerb: Verb = {
  name: 'export',
  summary: 'export a scene as a glTF (.glb, .gltf) or BVH animation',
  help: HELP,
  options: {
    output: { type: 'string', short: 'o' },
    format: { type: 'string' },
    fps: { type: 'string', number: true },
    names: { type: 'string' },
    'unit-scale': { type: 'string', number: true },
    up: { type: 'string' },
  },
  async run({ positionals, values }) {
    const input = oneInput(positionals, 'export', 'scene file');
    const output = outputOption(values, 'export');
    let format = choiceOption<ExportFormat>(values, 'format', EXPORT_FORMATS);
    if (!format) {
      const ext = /\.([a-z]+)$/i.exec(output)?.[1]?.toLowerCase();
      if (!ext || !EXPORT_FORMATS.includes(ext as ExportFormat)) throw new CliError(`--format: expected ${EXPORT_FORMATS.join(', ')} (the output's extension does not say)`);
      format = ext as ExportFormat;
    }
    const fps = numberOption(values, 'fps', 1e-3, 1000);
    const naming = choiceOption(values, 'names', ['skeleton', 'mixamo'] as const);
    const unitScale = numberOption(values, 'unit-scale', 1e-9, 1e9);
    const upAxis = choiceOption(values, 'up', BVH_UP_AXES);
    if (format !== 'bvh' && (unitScale !== undefined || upAxis !== undefined)) throw new CliError('--unit-scale and --up apply to BVH only (glTF is in metres, +Y up)');

    await checkOutputs([output], [input]);
    const where = inputName(input);
    const loaded = parseDocument(await readInput(input));
    if (!loaded.ok) throw new CliError(`${where}: ${loaded.error.message}`);
    const result = exportScene(loaded.document, { format, fps, naming, unitScale, upAxis });
    if (!result.ok) throw new CliError(`${where}: ${result.error}`);
    const { brokenSegments, stretchedJoints, motion, notes } = result.value;
    for (const n of notes) process.stderr.write(`note: ${n}\n`);
    if (brokenSegments.length) process.stderr.write(`note: closed loops broken at ${brokenSegments.join(', ')} (those points still move exactly)\n`);
    if (stretchedJoints.length) process.stderr.write(`note: position channels for stretching segments at ${stretchedJoints.join(', ')}\n`);
    if (motion.filled.length) {
      const ids = motion.filled.map((i) => loaded.document.frames[i].id);
      process.stderr.write(`warning: ${ids.length} drawing${ids.length === 1 ? ' has' : 's have'} no 3D pose and show${ids.length === 1 ? 's' : ''} the nearest posed one: ${ids.slice(0, 10).join(', ')}${ids.length > 10 ? ', ...' : ''}\n`);
    }
    await writeOutputs([{ path: output, chunks: [result.value.data] }], [input]);
  },
};
