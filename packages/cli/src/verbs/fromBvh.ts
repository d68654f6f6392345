import { BVH_UP_AXES, bvhToScene, plural, POSITION_READINGS, serializeDocument } from '@flipbook3d/core';
import { choiceOption, numberOption, oneInput, outputOption } from '../options.ts';
import { progressReporter } from '../progress.ts';
import { inputName, readInput } from '../readInput.ts';
import { CliError, type Verb } from '../verb.ts';
import { checkOutputs, writeOutputs } from '../writeOutput.ts';

const HELP = `Usage: flipbook3d from-bvh FILE.bvh -o SCENE.flipbook3d [options]

Makes a Flipbook3D scene from motion capture: the clip's skeleton, a stick-figure flipbook
(one hand-drawn drawing per step of the capture, as the drawing camera sees it) and each
drawing's pose (the points' 2D targets and their captured 3D positions). FILE may be - for
standard input.

Options:
  -o, --output SCENE      the scene to write, - for standard output (atomically: it is
                          complete or untouched; never the input file)
  --skeleton KIND         auto: the 19-point biped when the rig's names are known, else every
                          joint (default); major-limbs: the biped or fail; full: every joint
  --names NAMES           biped: biped point names where known (default); bvh: the file's names
  --capture-fps N         the real capture rate (default from the file's Frame Time)
  --step N                capture frames per drawing (default: about 24 screen frames a
                          second, so 24 drawings a second, 12 with --hold 2)
  --hold N                screen frames each drawing is held (default 1; 2 = on twos)
  --fps N                 the scene's frame rate (default real time: capture rate x hold / step)
  --first N, --last N     capture frames to use, inclusive (default the whole clip)
  --view front|side       where the fitted drawing camera looks from (default front)
  --seed N                seed of the hand-drawn wobble (default 19910501)
  --metres-per-unit N     the file's unit in metres (default: guessed from the figure's
                          size); export --unit-scale 100 (centimetres) is --metres-per-unit 0.01
  --up Y|Z                the file's up axis, as export --up writes it (default Y); a Z-up
                          file is turned to the scene's Y up
  --positions auto|add|replace
                          position channels added to the OFFSET (three.js) or replacing it
                          (Blender); default auto: replace where most sit on their OFFSET
  -h, --help              show this help

Progress goes to standard error.
Exit status: 0 done; 2 bad input or usage (no output is written); 1 the output could not be
written (a directory or a missing folder is found before the clip is read), or an internal
error.
`;

/** `flipbook3d from-bvh`: parse arguments, call {@link bvhToScene}, write the scene. */
export const fromBvhVerb: Verb = {
  name: 'from-bvh',
  summary: 'make a scene (skeleton, stick-figure flipbook, poses) from a BVH clip',
  help: HELP,
  options: {
    output: { type: 'string', short: 'o' },
    skeleton: { type: 'string' },
    names: { type: 'string' },
    'capture-fps': { type: 'string', number: true },
    step: { type: 'string', number: true },
    hold: { type: 'string', number: true },
    fps: { type: 'string', number: true },
    first: { type: 'string', number: true },
    last: { type: 'string', number: true },
    view: { type: 'string' },
    seed: { type: 'string', number: true },
    'metres-per-unit': { type: 'string', number: true },
    up: { type: 'string' },
    positions: { type: 'string' },
  },
  async run({ positionals, values }) {
    const input = oneInput(positionals, 'from-bvh', 'BVH file');
    const output = outputOption(values, 'from-bvh');
    const hold = numberOption(values, 'hold', 1, 100, true);
    const seed = numberOption(values, 'seed', 0, 2 ** 32 - 1, true);
    const options = {
      skeleton: choiceOption(values, 'skeleton', ['auto', 'major-limbs', 'full'] as const),
      names: choiceOption(values, 'names', ['biped', 'bvh'] as const),
      captureFps: numberOption(values, 'capture-fps', 1e-3, 10_000),
      step: numberOption(values, 'step', 1, 1e9, true),
      fps: numberOption(values, 'fps', 1, 120),
      firstFrame: numberOption(values, 'first', 0, 1e9, true),
      lastFrame: numberOption(values, 'last', 0, 1e9, true),
      view: choiceOption(values, 'view', ['front', 'side'] as const),
      metresPerUnit: numberOption(values, 'metres-per-unit', 1e-9, 1e9),
      upAxis: choiceOption(values, 'up', BVH_UP_AXES),
      positionChannels: choiceOption(values, 'positions', POSITION_READINGS),
      flipbook: { ...(hold !== undefined ? { hold } : {}), ...(seed !== undefined ? { seed } : {}) },
      name: input === '-' ? 'Motion capture' : input.replace(/^.*[\\/]/, '').replace(/\.bvh$/i, ''),
      onProgress: progressReporter('from-bvh'),
    };
    // Absent options take bvhToScene's defaults.
    const given = Object.fromEntries(Object.entries(options).filter(([, v]) => v !== undefined));
    const where = inputName(input);
    await checkOutputs([output], [input]);
    const result = bvhToScene(await readInput(input), given);
    if (!result.ok) throw new CliError(`${where}: ${result.error}`);
    const { document, majorLimbs, family, captureFrames, positionsReplace } = result.value;
    process.stderr.write(
      `${plural(document.frames.length, 'drawing')} at ${+document.scene.fps.toFixed(3)} fps from capture frames ${captureFrames[0]}-${captureFrames[captureFrames.length - 1]}; ` +
        `${document.scene.skeleton.points.length}-point ${majorLimbs ? 'biped' : 'skeleton'}${family ? ` (${family} rig)` : ''}` +
        `${positionsReplace ? "; position channels replace the OFFSETs, as Blender writes them (--positions add reads them the other way)" : ''}\n`,
    );
    await writeOutputs([{ path: output, chunks: [serializeDocument(document)] }], [input]);
  },
};
