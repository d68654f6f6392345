import { readdir, stat } from 'node:fs/promises';
import { join } from 'node:path';
import { documentSkeleton, KEYPOINT_IMPORT_DEFAULTS, keypointFilesToScene, parseDocument, parseJson, plural, serializeDocument, type KeypointFile, type KeypointFormat, type KeypointMapping, type RigidGroup, type Skeleton } from '@flipbook3d/core';
import { choiceOption, numberOption, oneInput, outputOption } from '../options.ts';
import { progressReporter } from '../progress.ts';
import { readInput, systemReason } from '../readInput.ts';
import { CliError, type Verb } from '../verb.ts';
import { checkOutputs, writeOutputs } from '../writeOutput.ts';

const HELP = `Usage: flipbook3d import-keypoints DIR_OR_FILE --format openpose|coco|mediapipe -o SCENE.flipbook3d [options]

Makes a scene ready to lift from a 2D pose estimator's output: one frame per detected frame,
whose pose holds the keypoints as 2D targets on the biped skeleton, a drawing camera the size
of the footage, and the keypoints traced as a pencil stick figure on the rough layer. Where the
estimator saw several people, one is followed: the largest in the first frame, then in each
frame the one nearest where they should be, moving on as they were (nobody where no one is
within half their size; after 10 frames without them, the largest in view again).
DIR_OR_FILE is one JSON file, or a folder whose .json files are taken in natural name order
(frame_2 before frame_10).

Options:
  --format FORMAT       openpose: OpenPose JSON, BODY_25 or COCO-18, one file per frame;
                        coco: COCO keypoint results (17 joints); mediapipe: MediaPipe Pose
                        landmarks (33), needs --image-size
  -o, --output SCENE    the scene to write, - for standard output (atomically: it is
                        complete or untouched)
  --skeleton SKELETON   the skeleton to lift onto: biped (default), or a .flipbook3d scene
                        whose skeleton to use (give --mapping onto its point names)
  --mapping FILE.json   which keypoints place each skeleton point, e.g.
                        {"head": [{"from": ["LEar", "REar"]}, {"from": ["Nose"]}]}
                        (default: the biped mapping for the files' model)
  --proportions fit|keep
                        fit the skeleton's limb lengths to the keypoints, its overall size
                        kept (the default for the biped: the person filmed is not the
                        template; it takes 10 frames or more), or keep them (the default
                        for a --skeleton scene)
  --threshold N         keypoints less confident than N (0 to 1) are missing (default ${KEYPOINT_IMPORT_DEFAULTS.threshold})
  --image-size WxH      the footage's size in pixels, e.g. 1920x1080 (default: the points' extent)
  --fps N               the footage's frame rate (default 30)
  -h, --help            show this help

Limits: ${KEYPOINT_IMPORT_DEFAULTS.maxFiles} files, ${KEYPOINT_IMPORT_DEFAULTS.maxFileLength / 1024 / 1024} MiB a file.
Exit status: 0 done; 2 bad input or usage (no output is written); 1 the output could not be
written, or an internal error.
`;

const MAX_BYTES = KEYPOINT_IMPORT_DEFAULTS.maxFileLength;

/** The file, or the folder's .json files; unreadable, oversized or too many files are the user's error. */
async function readKeypointFiles(path: string): Promise<KeypointFile[]> {
  let info;
  try {
    info = await stat(path);
  } catch (e) {
    throw new CliError(`cannot read ${path}: ${systemReason(e)}`);
  }
  let paths: { name: string; path: string }[];
  if (info.isDirectory()) {
    const names = (await readdir(path)).filter((n) => n.toLowerCase().endsWith('.json') && !n.startsWith('.'));
    if (names.length === 0) throw new CliError(`${path}: the folder has no .json files`);
    if (names.length > KEYPOINT_IMPORT_DEFAULTS.maxFiles) throw new CliError(`${path}: ${names.length} .json files, more than the limit of ${KEYPOINT_IMPORT_DEFAULTS.maxFiles}`);
    paths = names.map((name) => ({ name, path: join(path, name) }));
  } else {
    paths = [{ name: path.replace(/^.*[\\/]/, ''), path }];
  }
  const progress = progressReporter('import-keypoints: reading');
  const files: KeypointFile[] = [];
  // Bytes bound characters from above for UTF-8, so this refuses before reading a huge file.
  const limit = { bytes: MAX_BYTES * 3, says: `the limit of ${MAX_BYTES} characters` };
  for (const [i, f] of paths.entries()) {
    files.push({ name: f.name, text: await readInput(f.path, limit) });
    progress(i + 1, paths.length);
  }
  return files;
}

/** `--skeleton`: undefined for the biped, else the skeleton of the named scene file, with its rigid groups. */
async function skeletonOption(raw: string | boolean | undefined): Promise<{ skeleton: Skeleton; rigidGroups: RigidGroup[] } | undefined> {
  if (raw === undefined || (typeof raw === 'string' && raw.toLowerCase() === 'biped')) return undefined;
  if (typeof raw !== 'string' || raw === '') throw new CliError('--skeleton: expected biped or a .flipbook3d scene file');
  const loaded = parseDocument(await readInput(raw));
  if (!loaded.ok) throw new CliError(`--skeleton: ${raw}: ${loaded.error.message}`);
  if (loaded.document.scene.skeleton.points.length === 0) throw new CliError(`--skeleton: ${raw}: the scene has no skeleton`);
  const { skeleton, rigidGroups } = documentSkeleton(loaded.document.scene.skeleton);
  return { skeleton, rigidGroups };
}

/** `--mapping FILE.json`: the JSON object (checked against the keypoint layout by the import). */
async function mappingOption(raw: string | boolean | undefined): Promise<KeypointMapping | undefined> {
  if (raw === undefined) return undefined;
  if (typeof raw !== 'string' || raw === '') throw new CliError('--mapping: expected a JSON file');
  const parsed = parseJson(await readInput(raw));
  if (!parsed.ok) throw new CliError(`--mapping: ${raw}: ${parsed.error}`);
  return parsed.value as KeypointMapping;
}

/** `--image-size WxH` as pixels. */
function imageSize(raw: string | boolean | undefined): { width: number; height: number } | undefined {
  if (typeof raw !== 'string') return undefined;
  const m = /^\s*(\d+(?:\.\d+)?)\s*[x×]\s*(\d+(?:\.\d+)?)\s*$/i.exec(raw);
  const size = m ? { width: Number(m[1]), height: Number(m[2]) } : null;
  if (!size || !(size.width >= 1 && size.height >= 1 && size.width <= 100_000 && size.height <= 100_000)) {
    throw new CliError(`--image-size: expected WIDTHxHEIGHT in pixels (1 to 100000), e.g. 1920x1080, got ${JSON.stringify(raw)}`);
  }
  return size;
}

/** `flipbook3d import-keypoints`: read the files, call {@link keypointFilesToScene}, write the scene. */
export const importKeypointsVerb: Verb = {
  name: 'import-keypoints',
  summary: 'make a scene ready to lift from OpenPose, COCO or MediaPipe 2D keypoints',
  help: HELP,
  options: {
    output: { type: 'string', short: 'o' },
    format: { type: 'string' },
    skeleton: { type: 'string' },
    threshold: { type: 'string', number: true },
    'image-size': { type: 'string' },
    fps: { type: 'string', number: true },
    mapping: { type: 'string' },
    proportions: { type: 'string' },
  },
  async run({ positionals, values }) {
    const input = oneInput(positionals, 'import-keypoints', 'file or folder');
    const output = outputOption(values, 'import-keypoints');
    const format = choiceOption<KeypointFormat>(values, 'format', ['openpose', 'coco', 'mediapipe']);
    if (!format) throw new CliError('--format: expected openpose, coco or mediapipe (see flipbook3d import-keypoints --help)');
    const rig = await skeletonOption(values.skeleton);
    const mapping = await mappingOption(values.mapping);
    const threshold = numberOption(values, 'threshold', 0, 1);
    const size = imageSize(values['image-size']);
    const fps = numberOption(values, 'fps', 1, 120);
    const proportions = choiceOption(values, 'proportions', ['fit', 'keep']);
    if (format === 'mediapipe' && !size) throw new CliError('--image-size: MediaPipe landmarks are fractions of the image size; give it in pixels, e.g. --image-size 1920x1080');
    // Before the reading and the following of people, which take long on a big folder.
    await checkOutputs([output], [input]);
    const files = await readKeypointFiles(input);
    const result = keypointFilesToScene(files, format, {
      read: { ...(threshold !== undefined ? { threshold } : {}), ...(size ? { imageSize: size } : {}), ...(mapping ? { mapping } : {}) },
      scene: { ...(fps !== undefined ? { fps } : {}), ...(rig ?? {}), ...(proportions ? { fitProportions: proportions === 'fit' } : {}), name: input.replace(/[\\/]+$/, '').replace(/^.*[\\/]/, '') || 'Keypoints' },
    });
    // An error names the file it is in: one file given is named once, by its path.
    const named = files.length === 1 && files[0].name !== input && !result.ok && result.error.startsWith(`${files[0].name}: `);
    if (!result.ok) throw new CliError(named ? `${input}${result.error.slice(files[0].name.length)}` : `${input}: ${result.error}`);
    const imp = result.imported!;
    const missing = imp.frames.filter((f) => f.points.every((p) => p === null)).length;
    const lengths = { fitted: "; limb lengths fitted to them (--proportions keep for the skeleton's own)", 'too few frames': '; limb lengths kept (fitting them takes 10 frames or more)', kept: '' }[result.proportions];
    await writeOutputs([{ path: output, chunks: [serializeDocument(result.document)] }], [input]);
    process.stderr.write(
      `${plural(imp.frames.length, 'frame')} of ${imp.layout} keypoints on a ${imp.imageSize.width}x${imp.imageSize.height} sheet${imp.imageSizeEstimated ? ' (estimated from the points; give --image-size)' : ''}` +
        `${missing ? `; ${missing} ${imp.crowded ? 'without the person followed' : 'with nobody detected'}` : ''}${imp.crowded ? `; ${imp.crowded} with several people, one followed through them` : ''}` +
        `${imp.retaken.length ? `; the person followed lost, the largest in view taken instead at ${plural(imp.retaken.length, 'frame')} (first ${imp.frames[imp.retaken[0]].source})` : ''}` +
        `${imp.doubtful.length ? `; the person taken may be someone else at ${plural(imp.doubtful.length, 'frame')} (first ${imp.frames[imp.doubtful[0]].source}: found after frames unseen, or far from where the one followed should be)` : ''}${lengths}\n`,
    );
  },
};
