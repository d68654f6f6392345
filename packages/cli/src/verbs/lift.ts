import { GIVE_WAY_SHARE, LIFT_MODES, MAX_MOTION_FRAMES, plural, readLiftInput, solveLift, serializeDocument, type BehindCameraNotice, type DepthKeptNotice, type LiftDrawnLong, type LiftFlipToCheck, type LiftMode, type LiftOutput } from '@flipbook3d/core';
import { choiceOption, numberOption } from '../options.ts';
import { progressReporter } from '../progress.ts';
import { inputName, readInput } from '../readInput.ts';
import { CliError, type Verb } from '../verb.ts';
import { checkOutputs, writeOutputs, type Output } from '../writeOutput.ts';

const HELP = `Usage: flipbook3d lift IN.json [-o OUT.json] [--mode greedy|refine|auto] [--no-refine-sequence] [--drawing-scale] [--flips-to-check CHECK.json] [--project OUT.flipbook3d] [--max-frames N]

Reads a flipbook3d.lift/1 file (a skeleton, a camera and the 2D drawing of every frame) and
writes the 3D pose of every frame as flipbook3d.pose3d/1 (see docs/lift-format.md).
IN.json may be - for standard input. IN may also be a .flipbook3d project: its posed drawings
(those with drawn targets, in order) are lifted as the app's Solve sequence does, at the rate
they come (the frame rate over their holds) and with the rigid bodies its skeleton stores (a
project made from motion capture has them), one output frame per posed drawing.

Frames whose drawing repeats the one before (every point, pin and flip the same) are a hold and
come out as one pose; auto solves each hold once, at the rate the drawings come. Where nothing
pins or plane-locks a part's root, refine and auto read its depth off how large the part is drawn
under a perspective camera (a figure drawn half as large stands twice as far; frames where the
root is pinned are met); greedy, and every mode under an orthographic camera, keep it from the
frame before.

A skeleton whose points carry the biped's names in any letter case (hips, leftKnee, ..., as the
app's template and from-bvh have them) gets auto's biped priors (knees bend one way, ...) and,
where the drawing is rough, a comparison of each drawing with 857 captured whole poses of
people standing on a +Y floor, which settles which way the body faces and which leg is forward
(README: How the solver works).

Options:
  -o, --output OUT.json  write the poses to OUT.json (atomically: it is complete or untouched;
                         never the input file, nor the file of another output; a device
                         such as /dev/null may take several) instead of standard output
  --mode MODE            overrides the file's options.mode (default auto):
                           greedy  the thesis' InstantConversion exactly, flips inherited
                           refine  greedy plus a global solve of each frame
                           auto    the best the solver can do over the whole sequence
  --no-refine-sequence   auto: skip the last stage, a refinement of every joint over the
                         whole sequence (noise-weighted reprojection + 3D smoothness,
                         lengths exact), which is on by default: closer on noisy
                         drawings, about half as much time again as auto without it
  --refine-sequence      auto: that stage on (the default)
  --drawing-scale        auto: estimate each frame's drawing scale and, where it drifts
                         beyond the limbs' own noise, divide it out
  --project OUT.flipbook3d
                         IN is a project: also write it with every lifted drawing's 3D pose
                         (as the app's Solve sequence does), ready to open or to export
  --flips-to-check CHECK.json
                         auto: write the toward/away choices worth a look to CHECK.json,
                         {"flipsToCheck": [{"frame", "segment": "a>b", "confidence",
                         "risk"}, ...]}: those the solve was under 50% sure of whose two
                         sides lie over 2% of the figure's size apart, frame by frame,
                         riskiest first ((1 - confidence) x that gap, scene units). Give
                         a frame "flips": {"a>b": "toward" | "away"} and lift again. A
                         held drawing's choice is listed once, at the hold's first frame,
                         with "heldThrough": its last (flip each of them to keep the hold).
  --max-frames N         refuse an input of more than N frames (of a project: drawings) at
                         once, before checking or solving any (default ${MAX_MOTION_FRAMES}: over
                         nine hours at 30 fps, as many as import-keypoints reads and export
                         writes)
  -h, --help             show this help

Warnings (a part with no anchor, joints that end behind the camera, segments not kept at their
length, explicit flips not kept, or kept in the picture plane with the frame over 1% of the
figure's drawn size off its drawing), progress, in auto and refine the limbs drawn too long
throughout (proportion errors: in 5% of their frames or more; a limb drawn too long in fewer
stops at its full length there), the frames whose result still leaves a limb short of its drawn
end (the first named), and in auto a one-line count of the flips to check with the three riskiest
go to standard error.
Exit status: 0 done; 2 bad input or usage, with a message naming the field (no output is
written); 1 an output could not be written (a directory or a missing folder is found before
solving, and then none is written), or an internal error.
`;

/** `flipbook3d lift`: parse arguments, read the input, check the flags against it, solve, write the chunks. */
export const liftVerb: Verb = {
  name: 'lift',
  summary: 'solve a flipbook3d.lift/1 file or a project (2D drawings) into flipbook3d.pose3d/1 (3D poses)',
  help: HELP,
  options: {
    output: { type: 'string', short: 'o' },
    mode: { type: 'string' },
    'refine-sequence': { type: 'boolean' },
    'no-refine-sequence': { type: 'boolean' },
    'drawing-scale': { type: 'boolean' },
    'flips-to-check': { type: 'string' },
    project: { type: 'string' },
    'max-frames': { type: 'string', number: true },
  },
  async run({ positionals, values }) {
    if (positionals.length !== 1) {
      throw new CliError(`expected one input file, got ${positionals.length} (see flipbook3d lift --help)`);
    }
    const [input] = positionals;
    const mode = choiceOption(values, 'mode', LIFT_MODES);
    const refineOn = values['refine-sequence'] === true;
    const refineOff = values['no-refine-sequence'] === true;
    if (refineOn && refineOff) throw new CliError('--refine-sequence and --no-refine-sequence: give one or the other');
    const stages = { refineSequence: refineOn ? true : refineOff ? false : undefined, drawingScale: values['drawing-scale'] as boolean | undefined };
    for (const [flag, on] of [['--refine-sequence', refineOn], ['--no-refine-sequence', refineOff], ['--drawing-scale', stages.drawingScale]] as const) {
      if (on && mode !== undefined && mode !== 'auto') throw new CliError(`${flag}: only with --mode auto, got --mode ${mode}`);
    }
    const output = values.output as string | undefined;
    if (output === '') throw new CliError('--output: expected a file name');
    const checkFile = values['flips-to-check'] as string | undefined;
    if (checkFile === '') throw new CliError('--flips-to-check: expected a file name');
    if (checkFile !== undefined && mode !== undefined && mode !== 'auto') throw new CliError(`--flips-to-check: only with --mode auto, got --mode ${mode}`);
    const projectFile = values.project as string | undefined;
    if (projectFile === '') throw new CliError('--project: expected a file name');

    const maxFrames = numberOption(values, 'max-frames', 1, 1e9, true);
    // Before the solve, which can take minutes.
    await checkOutputs([output ?? '-', ...(checkFile !== undefined ? [checkFile] : []), ...(projectFile !== undefined ? [projectFile] : [])], [input]);

    const text = await readInput(input);
    const read = readLiftInput(text, { maxFrames });
    const source = inputName(input);
    if (!read.ok) throw new CliError(`${source}: ${read.error}${'frameCount' in read ? `; --max-frames ${read.frameCount} lifts them all` : ''}`);
    // Checked before solving, which can take minutes. The file's own options.mode decides where
    // --mode does not: the auto-only flags need auto.
    const usedMode = mode ?? read.value.mode;
    if (usedMode !== 'auto') {
      const given = [['--flips-to-check', checkFile !== undefined], ['--refine-sequence', refineOn], ['--no-refine-sequence', refineOff], ['--drawing-scale', stages.drawingScale]] as const;
      const flag = given.find(([, on]) => on)?.[0];
      if (flag) throw new CliError(`${flag}: only in auto mode, and ${source} asks for options.mode ${JSON.stringify(usedMode)} (give --mode auto to override it)`);
    }
    if (projectFile !== undefined && !read.value.project) throw new CliError(`--project: only when lifting a project (.flipbook3d); ${source} is a lift file`);
    // Written all the same (one output frame per input frame), but said: an empty input was
    // written without a word, as the rest pose.
    const { frames } = read.value;
    if (!frames.length) process.stderr.write(`warning: ${source} has no frames; the output has none\n`);
    else if (frames.every((f) => f.targets.every((p) => !p))) process.stderr.write(`warning: ${source} draws no point in any frame; every output frame is the rest pose\n`);
    const lifted = solveLift(read.value, { mode, onProgress: progressReporter('lift'), ...stages });
    for (const notice of lifted.depthKept) process.stderr.write(`${depthKeptWarning(notice, lifted.mode)}\n`);
    if (stages.drawingScale && lifted.depthKept.length) process.stderr.write('note: --drawing-scale: where nothing anchors a part, its drawn size is read as its depth, so no drawing scale is divided out there\n');
    if (lifted.strained) process.stderr.write(`${strainedWarning(lifted.strained)}\n`);
    if (lifted.unmetFlips.length) process.stderr.write(`${unmetFlipsWarning(lifted.unmetFlips)}\n`);
    if (lifted.gaveWay) process.stderr.write(`${gaveWayWarning(lifted.gaveWay)}\n`);
    for (const line of behindCameraWarnings(lifted.behindCamera)) process.stderr.write(`${line}\n`);
    if (lifted.drawnLong.length) process.stderr.write(`${drawnLongNote(lifted.drawnLong)}\n`);
    if (lifted.outOfReach) process.stderr.write(`${outOfReachNote(lifted.outOfReach)}\n`);
    const checks = lifted.flipsToCheck;
    if (checks.length) process.stderr.write(`${flipsToCheckNote(checks)}\n`);
    const outputs: Output[] = [{ path: output ?? '-', chunks: lifted.chunks }];
    if (checkFile !== undefined) outputs.push({ path: checkFile, chunks: [`${JSON.stringify({ flipsToCheck: checks }, null, 1)}\n`] });
    const project = lifted.project;
    if (projectFile !== undefined && project) outputs.push({ path: projectFile, chunks: [serializeDocument(project())] });
    await writeOutputs(outputs, [input]);
  },
};

/** The frames with a segment off its length, the first of them named, in one line. */
export function strainedWarning(n: NonNullable<LiftOutput['strained']>): string {
  return `warning: segments not kept at their length in ${framesNamed(n)} (pins, locks or a cycle the lengths cannot meet; each frame's "strained" lists them): ${JSON.stringify(n.segment)} is ${n.length.toPrecision(4)} for ${n.rest.toPrecision(4)}`;
}

/** The count of the explicit flips the result does not keep and the first three, in one line. */
export function unmetFlipsWarning(unmet: LiftOutput['unmetFlips']): string {
  const named = unmet.slice(0, 3).map((u) => `frames[${u.frame}] ${JSON.stringify(u.segment)} (asked ${u.asked})`).join(', ');
  return `warning: ${plural(unmet.length, 'explicit flip')} not kept (a pin, a lock or the lengths put the limb on the other side, or it is not drawn there): ${named}${unmet.length > 3 ? ', …' : ''}`;
}

/**
 * The frames the drawing gave way in to explicit flips held in the picture plane, the worst with
 * its residual against the figure's drawn size and the limbs held there, in one line.
 */
export function gaveWayWarning(g: NonNullable<LiftOutput['gaveWay']>): string {
  const named = g.segments.slice(0, 3).map((k) => JSON.stringify(k)).join(', ') + (g.segments.length > 3 ? ', …' : '');
  const worst = `frames[${g.worstFrame}], ${g.residualPx.toFixed(1)} px off (${((100 * g.residualPx) / g.sizePx).toFixed(1)}% of the figure's ${Math.round(g.sizePx)} px), ${named} held there`;
  const where = g.frames === 1 ? worst : `${g.frames} frames, over ${100 * GIVE_WAY_SHARE}% of the figure's size off; worst ${worst}`;
  return `warning: the drawing gives way to explicit flips held in the picture plane in ${where}; check those flips against the pins, locks and lengths`;
}

/**
 * One line per joint pinned or plane-locked behind the camera, then one for the joints the solve
 * left there otherwise (up to five named): a pin or lock there is the animator's, so it is kept.
 */
export function behindCameraWarnings(notices: readonly BehindCameraNotice[]): string[] {
  const lines = notices.flatMap((n) => {
    if (n.why === 'pinned') return [`warning: ${JSON.stringify(n.joint)} is pinned behind the camera in ${framesNamed(n)}, where nothing can be seen; check its pin and the camera`];
    if (n.why === 'plane-locked') return [`warning: ${JSON.stringify(n.joint)} is kept on its lock plane behind the camera in ${framesNamed(n)}, where nothing can be seen; check its lock and the camera`];
    return [];
  });
  const others = notices.filter((n) => n.why === null);
  if (others.length) {
    const first = Math.min(...others.map((n) => n.firstFrame));
    const named = others.slice(0, 5).map((n) => JSON.stringify(n.joint)).join(', ');
    lines.push(`warning: ${plural(others.length, 'joint')} behind the camera in some frame (first frames[${first}]), where nothing can be seen: ${named}${others.length > 5 ? ', ...' : ''}`);
  }
  return lines;
}

/** The limbs drawn long throughout and the factor each was divided by, in one line. */
export function drawnLongNote(limbs: readonly LiftDrawnLong[]): string {
  const each = limbs.length === 1 ? 'it is throughout, its drawing divided by the factor (a proportion error)' : 'they are throughout, each drawing divided by its factor (proportion errors)';
  return `note: ${plural(limbs.length, 'limb')} drawn longer than ${each}: ${limbs.map((l) => `${JSON.stringify(l.segment)} ×${l.factor.toFixed(2)}`).join(', ')}`;
}

/** The frames with a limb drawn longer than the result can reach, the first named, in one line. */
export function outOfReachNote(n: NonNullable<LiftOutput['outOfReach']>): string {
  return `note: ${n.limbs === 1 ? 'a limb is' : `${n.limbs} limbs are`} drawn longer than ${n.limbs === 1 ? 'it reaches' : 'they reach'} in ${framesNamed(n)}, left at full length pointing at the drawing: ${JSON.stringify(n.segment)}${n.limbs > 1 ? ' first' : ''}`;
}

/** The count of the flips to check and the three riskiest, in one line. */
export function flipsToCheckNote(checks: readonly LiftFlipToCheck[]): string {
  const riskiest = [...checks].sort((a, b) => b.risk - a.risk).slice(0, 3);
  const named = riskiest.map((c) => `frames[${c.frame}] ${JSON.stringify(c.segment)} (${Math.round(c.confidence * 100)}% sure)`).join(', ');
  return `note: ${plural(checks.length, 'flip')} to check (under 50% sure, sides far enough apart to matter); riskiest: ${named}`;
}

/**
 * One summarised line per joint whose part had no anchor, however many frames it affected. The
 * thesis' conversion (greedy) keeps its depth from the previous frame; refine and auto fit it to
 * the drawing, which under perspective its drawn size tells and under an orthographic camera
 * nothing does.
 */
export function depthKeptWarning(n: DepthKeptNotice, mode: LiftMode): string {
  const frames = framesNamed(n);
  const depth = mode === 'greedy' ? 'kept its depth from the previous frame' : 'its depth follows the drawn size alone (kept where the size hardly changes, and under an orthographic camera)';
  return `warning: no anchor for the part containing ${JSON.stringify(n.joint)} in ${frames}; ${depth}`;
}

/** A notice's frames as the warnings name them: `frames[3]`, or `12 frames (first frames[3])`. */
function framesNamed(n: { frames: number; firstFrame: number }): string {
  return n.frames === 1 ? `frames[${n.firstFrame}]` : `${n.frames} frames (first frames[${n.firstFrame}])`;
}
