import { constants } from 'node:buffer';
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, truncateSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { cameraFrame, liftToPose3d, parseLift, parsePose3d, pose3dFrames, toCameraSpace, type LiftMode } from '@flipbook3d/core';
import { afterAll, describe, expect, it } from 'vitest';
import { liftSpecInputText } from '../../core/test-support/liftSpecExample.ts';
import { seededNormal } from '../../core/test-support/mocapDrawings.ts';
import { toolHelp } from '../src/runCli.ts';
import { flipsToCheckNote, gaveWayWarning, liftVerb } from '../src/verbs/lift.ts';
import { BIN, REPO, run } from './runBin.ts';
import { syntheticLiftText } from './syntheticLift.ts';

const dir = mkdtempSync(join(tmpdir(), 'flipbook3d-cli-'));
/** All `lift` says of the spec's example: its hand-made drawing is longer than its skeleton reaches (37-39 px off). */
const SPEC_NOTE = 'note: 2 limbs are drawn longer than they reach in 2 frames (first frames[0]), left at full length pointing at the drawing: "hips>knee" first\n';
afterAll(() => rmSync(dir, { recursive: true, force: true }));

let fileCount = 0;
/** Writes `text` to a fresh file in the test folder and returns its path. */
const file = (text: string, name = `in${fileCount++}.json`) => {
  const path = join(dir, name);
  writeFileSync(path, text);
  return path;
};
const outPath = () => join(dir, `out${fileCount++}.json`);
/** Temporary files an atomic write of `out` may have left beside it (tests run concurrently, so by name). */
const leftoversOf = (out: string) => readdirSync(dirname(out)).filter((n) => n.startsWith(`.${basename(out)}.`));
const coreText = (text: string, mode?: LiftMode) => {
  const r = liftToPose3d(text, { mode });
  if (!r.ok) throw new Error(r.error);
  return [...r.value.chunks].join('');
};
/** Lifts `fixtures/<name>.lift.json` with `args`, expecting exit 0: its path, standard error and the output's frames. */
const liftFixture = async (name: string, args: string[] = []) => {
  const input = fileURLToPath(new URL(`./fixtures/${name}.lift.json`, import.meta.url));
  const out = outPath();
  const r = await run(['lift', input, ...args, '-o', out]);
  expect(r.code, `${name} ${args.join(' ')}`).toBe(0);
  const poses = parsePose3d(readFileSync(out, 'utf8'));
  if (!poses.ok) throw new Error(poses.error);
  return { input, stderr: r.stderr, frames: poses.value.frames };
};

const spec = liftSpecInputText();
const specFile = file(spec, 'spec.lift.json');

describe.concurrent('flipbook3d help', () => {
  it('prints the tool help for --help and exits 0', async () => {
    expect(await run(['--help'])).toEqual({ code: 0, stdout: toolHelp(), stderr: '' });
  });

  it('prints the verb help for lift --help and for help lift', async () => {
    expect(await run(['lift', '--help'])).toEqual({ code: 0, stdout: liftVerb.help, stderr: '' });
    expect(await run(['help', 'lift'])).toEqual({ code: 0, stdout: liftVerb.help, stderr: '' });
    expect(await run(['help', 'nosuch'])).toEqual({ code: 2, stdout: '', stderr: 'flipbook3d help: unknown verb "nosuch" (verbs: lift, export, from-bvh, import-keypoints)\n' });
  });

  it('runs through npx from the repository root with no build step', async () => {
    const r = await run(['flipbook3d', 'lift', '--help'], { command: ['npx', '--no-install'] });
    expect(r).toMatchObject({ code: 0, stdout: liftVerb.help });
  });

  it('exits 2 with the help on standard error when no verb is given', async () => {
    expect(await run([])).toEqual({ code: 2, stdout: '', stderr: toolHelp() });
  });

  it('exits 2 naming an unknown verb', async () => {
    expect(await run(['lfit'])).toEqual({ code: 2, stdout: '', stderr: 'flipbook3d: unknown verb "lfit" (verbs: lift, export, from-bvh, import-keypoints; see flipbook3d --help)\n' });
  });
});

describe.concurrent('flipbook3d lift on good input', () => {
  it('writes the pose3d/1 file given by -o, and nothing else', async () => {
    const out = outPath();
    expect(await run(['lift', specFile, '-o', out])).toEqual({ code: 0, stdout: '', stderr: SPEC_NOTE });
    const text = readFileSync(out, 'utf8');
    expect(text).toBe(coreText(spec));
    const read = parsePose3d(text);
    const input = parseLift(spec);
    if (!read.ok || !input.ok) throw new Error('unreadable');
    const frames = pose3dFrames(read.value, input.value.skeleton);
    expect(frames.ok && frames.value).toHaveLength(2);
    expect(leftoversOf(out)).toEqual([]);
  });

  it('writes the same text to standard output when -o is absent', async () => {
    expect(await run(['lift', specFile])).toEqual({ code: 0, stdout: coreText(spec), stderr: SPEC_NOTE });
  });

  it('reads standard input for -', async () => {
    expect(await run(['lift', '-'], { stdin: spec })).toEqual({ code: 0, stdout: coreText(spec), stderr: SPEC_NOTE });
  });

  it('lets --mode override the file, and --output=FILE replace an existing file', async () => {
    const out = file('old contents');
    expect(await run(['lift', specFile, '--mode', 'greedy', `--output=${out}`])).toMatchObject({ code: 0 });
    expect(readFileSync(out, 'utf8')).toBe(coreText(spec, 'greedy'));
    expect(coreText(spec, 'greedy')).not.toBe(coreText(spec));
  });

  it('refines the sequence by default, and not with --no-refine-sequence: each file is what the core writes', async () => {
    // A jittered drawing: an exact one (or one of fewer than three frames) the stage leaves alone.
    const doc = JSON.parse(syntheticLiftText(40, 7, 'auto')) as { frames: { points: Record<string, [number, number]> }[] };
    const randn = seededNormal(5);
    for (const f of doc.frames) for (const p of Object.values(f.points)) p.splice(0, 2, p[0] + 3 * randn(), p[1] + 3 * randn());
    const text = JSON.stringify(doc);
    const input = file(text, 'jittered.lift.json');
    const [on, off] = [outPath(), outPath()];
    expect(await run(['lift', input, '-o', on])).toMatchObject({ code: 0 });
    expect(await run(['lift', input, '--no-refine-sequence', '-o', off])).toMatchObject({ code: 0 });
    const refined = liftToPose3d(text, { refineSequence: true });
    const plain = liftToPose3d(text, { refineSequence: false });
    if (!refined.ok || !plain.ok) throw new Error('core lift failed');
    expect(readFileSync(on, 'utf8')).toBe([...refined.value.chunks].join(''));
    expect(readFileSync(off, 'utf8')).toBe([...plain.value.chunks].join(''));
    expect(readFileSync(on, 'utf8')).not.toBe(readFileSync(off, 'utf8'));
  });

  it('passes --refine-sequence and --drawing-scale to auto: the file is what the core writes with them', async () => {
    const out = outPath();
    // The mode in any case: `--mode AUTO` is `--mode auto`.
    expect(await run(['lift', specFile, '--mode', 'AUTO', '--refine-sequence', '--drawing-scale', '-o', out])).toMatchObject({ code: 0 });
    const r = liftToPose3d(spec, { mode: 'auto', refineSequence: true, drawingScale: true });
    if (!r.ok) throw new Error(r.error);
    expect(readFileSync(out, 'utf8')).toBe([...r.value.chunks].join(''));
  });

  it('prints one summarised warning per joint whose part had no anchor', async () => {
    const doc = {
      format: 'flipbook3d.lift/1',
      camera: { projection: 'orthographic', position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], viewHeight: 2, width: 200, height: 200 },
      skeleton: { joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [0.5, 0, 0] }, { name: 'c', rest: [1, 0, 0] }], segments: [['a', 'b'], ['b', 'c']] },
      frames: [0, 1, 2, 3].map((f) => ({ points: { a: [100 + f, 100], b: [140 + f, 100], c: [180 + f, 100] } })),
    };
    const r = await run(['lift', file(JSON.stringify(doc)), '-o', outPath()]);
    // Nothing pins the part's depth, so which way each limb leans is a guess: noted.
    expect(r).toEqual({
      code: 0,
      stdout: '',
      stderr:
        'warning: no anchor for the part containing "b" in 3 frames (first frames[1]); its depth follows the drawn size alone (kept where the size hardly changes, and under an orthographic camera)\n' +
        'note: 8 flips to check (under 50% sure, sides far enough apart to matter); riskiest: frames[1] "a>b" (0% sure), frames[2] "a>b" (0% sure), frames[2] "b>c" (0% sure)\n',
    });
    // The drawing scale has nothing to divide out where the drawn size is the depth.
    const scaled = await run(['lift', file(JSON.stringify(doc)), '-o', outPath(), '--drawing-scale']);
    expect(scaled.stderr).toContain('note: --drawing-scale: where nothing anchors a part, its drawn size is read as its depth, so no drawing scale is divided out there\n');
  });

  it('does not count a frame where a pin on any joint of the part anchors it, in any mode', async () => {
    // auto's walk starts from the root's pins alone, and warned of frames[2] too, whose pin on c
    // holds the part there (QA16 13: a wrist pinned in every third frame, all 30 frames warned of).
    const doc = {
      format: 'flipbook3d.lift/1',
      camera: { projection: 'orthographic', position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], viewHeight: 2, width: 200, height: 200 },
      skeleton: { joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [0.5, 0, 0] }, { name: 'c', rest: [1, 0, 0] }], segments: [['a', 'b'], ['b', 'c']] },
      frames: [0, 1, 2, 3].map((f) => ({ points: { a: [100 + f, 100], b: [140 + f, 100], c: [180 + f, 100] }, ...(f === 2 ? { pins: { c: [0.82, 0, 0] } } : {}) })),
    };
    const input = file(JSON.stringify(doc));
    for (const mode of ['greedy', 'refine', 'auto']) {
      const r = await run(['lift', input, '--mode', mode, '-o', outPath()]);
      expect(r.stderr, mode).toContain('warning: no anchor for the part containing "b" in 2 frames (first frames[1]);');
    }
  });

  it('says so when the input has no frames, or draws no point in any: the output is written all the same', async () => {
    const doc = {
      format: 'flipbook3d.lift/1',
      camera: { projection: 'orthographic', position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], viewHeight: 2, width: 200, height: 200 },
      skeleton: { joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [0.5, 0, 0] }], segments: [['a', 'b']] },
      frames: [] as { points: Record<string, number[]> }[],
    };
    const none = file(JSON.stringify(doc), 'none.json');
    const r = await run(['lift', none, '-o', outPath()]);
    expect([r.code, r.stderr]).toEqual([0, `warning: ${none} has no frames; the output has none\n`]);
    const empty = file(JSON.stringify({ ...doc, frames: [{ points: {} }, { points: {} }] }), 'empty.json');
    const e = await run(['lift', empty, '-o', outPath()]);
    expect(e.code).toBe(0);
    expect(e.stderr.split('\n')[0]).toBe(`warning: ${empty} draws no point in any frame; every output frame is the rest pose`);
  });

  it('warns of an explicit flip the result cannot keep: a pin puts the limb on the other side', async () => {
    // c is pinned behind b (farther from the camera at +z), and its flip asks for it in front.
    const doc = {
      format: 'flipbook3d.lift/1',
      camera: { projection: 'orthographic', position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], viewHeight: 2, width: 200, height: 200 },
      skeleton: { joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [0.5, 0, 0] }, { name: 'c', rest: [1, 0, 0] }], segments: [['a', 'b'], ['b', 'c']] },
      frames: [0, 1].map(() => ({ points: { a: [100, 100], b: [150, 100], c: [190, 100] }, pins: { a: [0, 0, 0], c: [0.9, 0, -0.3] }, flips: { 'b>c': 'toward' } })),
    };
    const out = outPath();
    for (const mode of ['auto', 'refine', 'greedy']) {
      const r = await run(['lift', file(JSON.stringify(doc)), '--mode', mode, '-o', out]);
      expect(r.code).toBe(0);
      expect(r.stderr.split('\n')[0]).toBe('warning: 2 explicit flips not kept (a pin, a lock or the lengths put the limb on the other side, or it is not drawn there): frames[0] "b>c" (asked toward), frames[1] "b>c" (asked toward)');
      expect(JSON.parse(readFileSync(out, 'utf8')).frames.map((f: { flips: Record<string, string> }) => f.flips['b>c'])).toEqual(['away', 'away']);
    }
  });

  it('warns naming a joint pinned or plane-locked behind the camera, and every joint that ends there, in every mode', async () => {
    // The pin and the lock are the animator's, so the solve keeps them: every frame the image's
    // diagonal off, exit 0 and not a word.
    const base = {
      format: 'flipbook3d.lift/1',
      camera: { projection: 'perspective', position: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0], fovY: 40, width: 200, height: 200 },
      skeleton: { joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [0.5, 0, 0] }, { name: 'c', rest: [0.5, 0.5, 0] }], segments: [['a', 'b'], ['b', 'c']] },
      frames: [0, 1].map(() => ({ points: { a: [100, 100], b: [130, 100], c: [130, 70] } })),
    };
    const pinned = { ...base, frames: [{ ...base.frames[0], pins: { a: [0, 0, 8] } }, base.frames[1]] };
    const locked = { ...base, skeleton: { ...base.skeleton, joints: base.skeleton.joints.map((j) => (j.name === 'b' ? { ...j, lock: { point: [0, 0, 9], normal: [0, 0, 1] } } : j)) } };
    for (const mode of ['auto', 'refine', 'greedy']) {
      const pin = await run(['lift', file(JSON.stringify(pinned)), '--mode', mode, '-o', outPath()]);
      expect(pin.code).toBe(0);
      // Frame by frame, frames[1] starts where the pin put frames[0]; auto places frames[1] from
      // its drawing ("a", pinned in one frame of two, is not its root), so "a" is behind only there.
      expect(pin.stderr.split('\n').slice(0, 2)).toEqual([
        'warning: "a" is pinned behind the camera in frames[0], where nothing can be seen; check its pin and the camera',
        mode === 'auto'
          ? 'warning: 2 joints behind the camera in some frame (first frames[0]), where nothing can be seen: "b", "c"'
          : 'warning: 3 joints behind the camera in some frame (first frames[0]), where nothing can be seen: "a", "b", "c"',
      ]);
      const lock = await run(['lift', file(JSON.stringify(locked)), '--mode', mode, '-o', outPath()]);
      expect(lock.code).toBe(0);
      expect(lock.stderr.split('\n')).toContain('warning: "b" is kept on its lock plane behind the camera in 2 frames (first frames[0]), where nothing can be seen; check its lock and the camera');
    }
  });

  it('solves a rest pose behind the camera in front of it, onto its drawing, without a warning (QA15 section 5)', async () => {
    // The QA's biped drawn exactly by a camera looking the other way from its rest pose, 5 m
    // behind it: every frame came out the image's diagonal (2203 px) off, exit 0, nothing said.
    const { stderr, frames } = await liftFixture('rest-behind-camera');
    expect(stderr).not.toContain('behind the camera');
    expect(Math.max(...frames.map((f) => f.residualPx))).toBeLessThan(0.01);
  });

  it('notes a limb drawn too long throughout, solved as a proportion error at the figure\'s depth (QA15 section 3)', async () => {
    // The QA's biped drawn exactly, its left shin 21% too long in every frame, nothing pinned:
    // the figure came up to 0.5 m nearer the camera to let the shin reach, and nothing was said.
    // Measured: the hips within 3 cm of their depth (5.03 m) in every frame.
    const { input, stderr, frames } = await liftFixture('shin-drawn-long');
    expect(stderr).toContain('\nnote: 1 limb drawn longer than it is throughout, its drawing divided by the factor (a proportion error): "leftKnee>leftAnkle" ×1.40\n');
    const lift = JSON.parse(readFileSync(input, 'utf8'));
    const view = cameraFrame(lift.camera);
    for (const f of frames) expect(Math.abs(toCameraSpace(view, f.joints.hips)[2] - 5.03)).toBeLessThan(0.05);
  });

  it('notes a limb drawn longer than it reaches in one drawing, naming the frame, and nothing of the kind on the drawing as made', async () => {
    // The demo with its left wrist dragged 110 px in its fifth drawing (QA18): nothing was said
    // of that drawing, 9.6 px off, once the forearm was no longer read as drawn long throughout.
    const demo = JSON.parse(readFileSync(join(REPO, 'examples/jump.flipbook3d'), 'utf8'));
    const dragged = join(dir, 'dragged.flipbook3d');
    demo.scene.poses.jump04.targets.p15 = [937.99, 488.83];
    writeFileSync(dragged, JSON.stringify(demo));
    const note = 'note: a limb is drawn longer than it reaches in frames[4], left at full length pointing at the drawing: "leftElbow>leftWrist"';
    const drag = await run(['lift', dragged, '-o', join(dir, 'dragged.json')]);
    expect(drag.code).toBe(0);
    expect(drag.stderr.split('\n')).toContain(note);
    const made = await run(['lift', join(REPO, 'examples/jump.flipbook3d'), '-o', join(dir, 'made.json')]);
    expect(made.code).toBe(0);
    expect(made.stderr).not.toContain('drawn longer than');
  });

  it('fits an exact drawing whose plane-locked root is undrawn in some frames, as refine does or closer, and reads no limb as drawn too long (QA15 section 13)', async () => {
    // The QA's random tree: auto came out 6-14 px off in every frame (refine 1.07 px at worst),
    // with 4 limbs noted as drawn up to 1.74x too long and "no anchor for the part containing j2"
    // in the 6 frames that leave the locked j0 undrawn. Measured 0.07 px at worst.
    const worst = async (mode: string) => {
      const { stderr, frames } = await liftFixture('random-tree-locked-root', ['--mode', mode]);
      expect(stderr).not.toContain('no anchor');
      return { px: Math.max(...frames.map((f) => f.residualPx)), stderr };
    };
    const auto = await worst('auto');
    expect(auto.stderr).not.toContain('drawn longer');
    expect(auto.px).toBeLessThan(0.1);
    expect(auto.px).toBeLessThan((await worst('refine')).px);
  });

  it('keeps every length where pins or a cycle leave no room for the flips given, and warns that those flips are not kept', async () => {
    // QA16's files: the biped with both ankles pinned at their true places and the left leg given
    // its wrong sides (16 segments strained, nothing said); a triangle whose three flips no pose
    // can meet (sides 7-11 m long for 0.36 m).
    for (const name of ['ankles-pinned-leg-flipped', 'triangle-all-toward']) {
      for (const mode of ['refine', 'auto']) {
        const { stderr, frames } = await liftFixture(name, ['--mode', mode]);
        expect(stderr, `${name}, ${mode}`).toMatch(/explicit flips? not kept/);
        for (const f of frames) expect(f.strained, `${name}, ${mode}`).toEqual([]);
      }
    }
  });

  it('warns of segments it could not keep at their length, naming the first', async () => {
    // Two pins a metre apart on a half-metre segment: every mode strains it, and said nothing.
    const doc = {
      format: 'flipbook3d.lift/1',
      camera: { projection: 'orthographic', position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], viewHeight: 2, width: 200, height: 200 },
      skeleton: { joints: [{ name: 'a', rest: [0, 0, 0] }, { name: 'b', rest: [0.5, 0, 0] }], segments: [['a', 'b']] },
      frames: [0, 1, 2].map((f) => ({ points: { a: [100, 100], b: [150, 100] }, ...(f === 1 ? { pins: { a: [0, 0, 0], b: [1, 0, 0] } } : {}) })),
    };
    const input = file(JSON.stringify(doc));
    for (const mode of ['greedy', 'refine', 'auto']) {
      const r = await run(['lift', input, '--mode', mode, '-o', outPath()]);
      expect(r.code).toBe(0);
      expect(r.stderr, mode).toContain('warning: segments not kept at their length in ');
      expect(r.stderr, mode).toContain('"a>b" is 1.000 for 0.5000');
    }
  });

  it('warns where explicit flips held in the picture plane put the drawing over 1% of the drawn figure off, naming the worst frame', async () => {
    // QA16: the drawing gave way by 160 px with no word. Both ankles pinned and the left leg given
    // its wrong sides: the thigh is held in the plane, the frame 36.9 px off a 549 px figure.
    const line = 'warning: the drawing gives way to explicit flips held in the picture plane in frames[0], 36.9 px off (6.7% of the figure\'s 549 px), "leftHip>leftKnee" held there; check those flips against the pins, locks and lengths\n';
    for (const mode of ['refine', 'auto']) expect((await liftFixture('ankles-pinned-leg-flipped', ['--mode', mode])).stderr, mode).toContain(line);
    // greedy holds no flip in the plane (flips that fit the drawing cost it nothing: see the next test).
    expect((await liftFixture('ankles-pinned-leg-flipped', ['--mode', 'greedy'])).stderr).not.toContain('gives way');
    expect(gaveWayWarning({ frames: 7, worstFrame: 8, residualPx: 12.63, sizePx: 565.2, segments: ['a>b', 'b>c', 'c>d', 'd>e'] })).toBe(
      'warning: the drawing gives way to explicit flips held in the picture plane in 7 frames, over 1% of the figure\'s size off; worst frames[8], 12.6 px off (2.2% of the figure\'s 565 px), "a>b", "b>c", "c>d", … held there; check those flips against the pins, locks and lengths',
    );
  });

  it('keeps every length in auto with a pin metres from where the drawing puts the figure, as refine does', async () => {
    // QA16's exact biped, root free, the right wrist pinned 3 m to the side in frame 1: the refit
    // from the walk's pose did not travel that far and came back with all 18 lengths bent.
    const { frames } = await liftFixture('wrist-pinned-far');
    for (const f of frames) expect(f.strained).toEqual([]);
  });

  it('meets a pin and the flips given on its path on an exact drawing, the limbs on the asked sides, not held in the picture plane', async () => {
    // QA16's exact biped, root free, the left wrist pinned at its true place in frames 3 and 9 and
    // the arm above it given the sides it is not on: the refit from the walk's side could only hold
    // the arm in the picture plane, 14.0 and 11.9 px off there, where refine fits both exactly.
    // The same in two frames, too few to read the drawing as exact: 12 px off. Measured 0.00.
    for (const name of ['wrist-pinned-wrong-flips', 'wrist-pinned-wrong-flips-two-frames']) {
      const { stderr, frames } = await liftFixture(name);
      expect(stderr).not.toContain('not kept');
      expect(stderr).not.toContain('gives way');
      expect(Math.max(...frames.map((f) => f.residualPx)), name).toBeLessThan(0.5);
    }
  });

  it('meets two pins in one frame together: both wrists pinned at their true places', async () => {
    // QA16's exact biped, root free, both wrists pinned in frame 6: the second pin's side choice
    // undid the first's, 15.8 px off there (either pin alone: 0.01-0.2 px), then 1.35 px, the
    // refit stuck near the walk's pose. Measured 0.0008 px there, 0.07 at worst elsewhere.
    const { frames } = await liftFixture('both-wrists-pinned');
    expect(frames[6].residualPx).toBeLessThan(0.01);
    expect(Math.max(...frames.map((f) => f.residualPx))).toBeLessThan(0.1);
  });

  it('meets one true pin on an exact drawing as refine does, where the walk put the figure far from it (QA16 section 5)', async () => {
    // QA16's random trees drawn exactly, root free, one joint pinned at its true place in one
    // frame: the walk put the root 0.2 m deeper than the pin says, and the refit from there stuck
    // 12.94 and 6.88 px off (refine, and auto without the pin: 0.00). Measured 0 px; every other
    // frame as it was.
    for (const [name, pinned] of [['three-joints-pinned-once', 8], ['five-joints-pinned-first-frame', 0]] as const) {
      const { frames } = await liftFixture(name);
      expect(frames[pinned].residualPx, name).toBeLessThan(0.001);
    }
  });

  it('writes the flips to check with --flips-to-check, as the core lists them, and refuses it in the frame modes', async () => {
    const doc = {
      format: 'flipbook3d.lift/1',
      camera: { projection: 'orthographic', position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], viewHeight: 2, width: 200, height: 200 },
      skeleton: { joints: [{ name: 'a', rest: [0, 0, 0], lock: { point: [0, 0, 0], normal: [0, 0, 1] } }, { name: 'b', rest: [0.5, 0, 0] }, { name: 'c', rest: [1, 0, 0] }], segments: [['a', 'b'], ['b', 'c']] },
      frames: [0, 1, 2, 3].map((f) => ({ points: { a: [100, 100], b: [140 + f, 100], c: [180 + 2 * f, 100] } })),
    };
    const input = file(JSON.stringify(doc));
    const check = outPath();
    const r = await run(['lift', input, '-o', outPath(), '--flips-to-check', check]);
    expect(r).toMatchObject({ code: 0, stdout: '' });
    const core = liftToPose3d(JSON.stringify(doc));
    if (!core.ok) throw new Error(core.error);
    expect(core.value.flipsToCheck.length).toBeGreaterThan(0);
    expect(JSON.parse(readFileSync(check, 'utf8'))).toEqual({ flipsToCheck: core.value.flipsToCheck });
    // The note's wording is pinned by the test above.
    expect(r.stderr).toBe(`${flipsToCheckNote(core.value.flipsToCheck)}\n`);
    expect(await run(['lift', input, '--mode', 'greedy', '--flips-to-check', outPath()])).toEqual({ code: 2, stdout: '', stderr: 'flipbook3d lift: --flips-to-check: only with --mode auto, got --mode greedy\n' });
    // A file that asks for greedy itself is refused the same way, rather than an empty list written as if nothing needed a look.
    const greedy = file(JSON.stringify({ ...doc, options: { mode: 'greedy' } }));
    const unwritten = outPath();
    expect(await run(['lift', greedy, '-o', outPath(), '--flips-to-check', unwritten])).toEqual({
      code: 2,
      stdout: '',
      stderr: `flipbook3d lift: --flips-to-check: only in auto mode, and ${greedy} asks for options.mode "greedy" (give --mode auto to override it)\n`,
    });
    expect(existsSync(unwritten)).toBe(false);
  });

  it('writes the poses and the flips to check together or not at all, never over its input, and to standard output with -o -', async () => {
    const poses = outPath();
    writeFileSync(poses, 'SENTINEL');
    const r = await run(['lift', specFile, '-o', poses, '--flips-to-check', join(dir, 'no-such-folder', 'check.json')]);
    expect(r.code).toBe(1);
    expect(readFileSync(poses, 'utf8')).toBe('SENTINEL');
    expect(await run(['lift', specFile, '-o', poses, '--flips-to-check', poses])).toMatchObject({ code: 2, stderr: `flipbook3d lift: ${poses}: given for two outputs\n` });
    expect(await run(['lift', specFile, '-o', '/dev/null', '--flips-to-check', '/dev/null'])).toMatchObject({ code: 0, stdout: '' });
    expect(await run(['lift', specFile, '-o', specFile])).toMatchObject({ code: 2, stderr: `flipbook3d lift: ${specFile}: that is the input file; writing it would destroy it (choose another output)\n` });
    expect(readFileSync(specFile, 'utf8')).toBe(spec);
    const piped = await run(['lift', specFile, '-o', '-']);
    expect(piped.code).toBe(0);
    expect(piped.stdout).toBe(coreText(spec));
    expect(existsSync('-')).toBe(false);
  });
});

describe.concurrent('flipbook3d lift on bad input', () => {
  const cases: [string, string, string][] = [
    ['text that is not JSON', spec.slice(0, 200), "not valid JSON: line 8, column 4: unexpected end of text (expected ',' or '}' after a property value)"],
    ['an unknown joint', spec.replace('"ankle": [985, 850]', '"ankel": [985, 850]'), 'frames[1].points.ankel: no joint of that name in skeleton.joints'],
    ['a non-finite number', spec.replace('"pins":  { "hips": [0.1, 1.02, 0.0] }', '"pins":  { "hips": [0.1, 1e999, 0.0] }'), 'frames[1].pins.hips[1]: expected a finite number, got Infinity (a number too large for a double)'],
    ['a degenerate camera', spec.replace('"target": [0, 1, 0]', '"target": [0, 1, 6]'), 'camera.target: equals camera.position, so the camera looks nowhere'],
    ['a position too far to square', spec.replace('"pins":  { "hips": [0.1, 1.02, 0.0] }', '"pins":  { "hips": [0.1, 1e200, 0.0] }'), 'frames[1].pins.hips[1]: expected a coordinate of at most 1e9 in size, got 1e+200'],
    ['a vanishing field of view', spec.replace('"fovY": 35', '"fovY": 1e-300'), 'camera.fovY: expected at least 0.01 degrees, got 1e-300'],
    ['an image too large to hold', spec.replace('"width": 1920', '"width": 1e300'), 'camera.width: expected at most 1e9 pixels, got 1e+300'],
    ['a point that is not [u, v]', spec.replace('"knee": [975, 700]', '"knee": [975, 700, 1]'), 'frames[0].points.knee: expected [u, v], got an array of 3'],
    ['a segment without length', spec.replace('"rest": [0, 0.1, 0]', '"rest": [0, 0.55, 0.05]'), 'skeleton.segments[1]: joins "knee" and "ankle", whose rest positions are 0 apart (at least 0.000001 needed)'],
    ['a NaN, as Python writes one', spec.replace('"knee": [975, 700]', '"knee": [NaN, 700]'), "not valid JSON: line 18, column 48: expected a value, got NaN: JSON has no NaN or Infinity (Python's json.dump writes them unless given allow_nan=False)"],
  ];

  it.each(cases)('refuses %s: exit 2, the field named, no output file', async (_, text, message) => {
    const input = file(text);
    const out = outPath();
    expect(await run(['lift', input, '-o', out])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d lift: ${input}: ${message}\n` });
    expect(() => statSync(out)).toThrow();
    expect(leftoversOf(out)).toEqual([]);
  });

  it.each(cases)('refuses %s and leaves an existing output file untouched', async (_, text) => {
    const out = file('{"keep": "me"}');
    const before = statSync(out).mtimeMs;
    expect(await run(['lift', file(text), '-o', out])).toMatchObject({ code: 2, stdout: '' });
    expect(readFileSync(out, 'utf8')).toBe('{"keep": "me"}');
    expect(statSync(out).mtimeMs).toBe(before);
  });

  it('refuses UTF-16 text, as Windows PowerShell writes it, naming the encoding', async () => {
    const utf16 = Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(spec, 'utf16le')]);
    const input = join(dir, `utf16-${fileCount++}.json`);
    writeFileSync(input, utf16);
    const out = outPath();
    const why = 'the text is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8';
    expect(await run(['lift', input, '-o', out])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d lift: ${input}: ${why}\n` });
    expect(existsSync(out)).toBe(false);
    // It used to read as UTF-8 and say: not valid JSON: line 1, column 1: expected a value, got "\ufffd".
    expect(await run(['lift', '-'], { stdin: utf16 })).toEqual({ code: 2, stdout: '', stderr: `flipbook3d lift: standard input: ${why}\n` });
  });

  it('refuses an input longer than a JavaScript string without reading it (it was an internal error)', async () => {
    const huge = join(dir, `huge-${fileCount++}.json`);
    writeFileSync(huge, '');
    const limit = constants.MAX_STRING_LENGTH;
    truncateSync(huge, limit + 1); // sparse: no disk space used
    expect(await run(['lift', huge, '-o', outPath()])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d lift: ${huge}: ${limit + 1} bytes, more than the ${limit} a text input can hold\n` });
  });

  it('refuses bad input read from standard input, naming it', async () => {
    expect(await run(['lift', '-'], { stdin: '{' })).toEqual({
      code: 2,
      stdout: '',
      stderr: "flipbook3d lift: standard input: not valid JSON: line 1, column 2: unexpected end of text (expected a property name in double quotes or '}')\n",
    });
  });

  const usage: [string, string[], string][] = [
    ['an unknown mode', ['lift', 'x.json', '--mode', 'fast'], '--mode: expected greedy, refine, auto, got "fast"'],
    ['no input file', ['lift'], 'expected one input file, got 0 (see flipbook3d lift --help)'],
    ['--refine-sequence with another mode', ['lift', 'x.json', '--mode', 'refine', '--refine-sequence'], '--refine-sequence: only with --mode auto, got --mode refine'],
    ['--no-refine-sequence with another mode', ['lift', 'x.json', '--mode', 'greedy', '--no-refine-sequence'], '--no-refine-sequence: only with --mode auto, got --mode greedy'],
    ['both --refine-sequence and --no-refine-sequence', ['lift', 'x.json', '--refine-sequence', '--no-refine-sequence'], '--refine-sequence and --no-refine-sequence: give one or the other'],
    ['two input files', ['lift', 'a.json', 'b.json'], 'expected one input file, got 2 (see flipbook3d lift --help)'],
    ['a missing input file', ['lift', 'no-such-file.json'], 'cannot read no-such-file.json: no such file or directory'],
    ['a frame limit of zero', ['lift', 'x.json', '--max-frames', '0'], '--max-frames: expected a whole number from 1 to 1000000000, got "0"'],
    ['a negative frame limit (not "ambiguous")', ['lift', 'x.json', '--max-frames', '-5'], '--max-frames: expected a whole number from 1 to 1000000000, got "-5"'],
    ['a fractional frame limit', ['lift', 'x.json', '--max-frames', '2.5'], '--max-frames: expected a whole number from 1 to 1000000000, got "2.5"'],
    ['a frame limit in hexadecimal', ['lift', 'x.json', '--max-frames', '0x10'], '--max-frames: expected a whole number from 1 to 1000000000, got "0x10"'],
    ['a negative fractional frame limit after -o', ['lift', 'x.json', '-o', 'y.json', '--max-frames', '-1e-3'], '--max-frames: expected a whole number from 1 to 1000000000, got "-1e-3"'],
    ['a frame limit with a space before it', ['lift', 'x.json', '--max-frames', ' 5'], '--max-frames: expected a whole number from 1 to 1000000000, got " 5"'],
  ];
  it.each(usage)('exits 2 on %s', async (_, args, message) => {
    expect(await run(args)).toEqual({ code: 2, stdout: '', stderr: `flipbook3d lift: ${message}\n` });
  });

  it('refuses a negative number after -o as a forgotten file name, writing no file named by it', async () => {
    // Only the options that take a number read "-5" as their value: this wrote a file "-5".
    const r = await run(['lift', specFile, '-o', '-5']);
    const written = join(REPO, '-5');
    const wrote = existsSync(written);
    rmSync(written, { force: true });
    expect(wrote).toBe(false);
    expect(r).toEqual({
      code: 2,
      stdout: '',
      stderr: "flipbook3d lift: Option '-o' argument is ambiguous.\nDid you forget to specify the option argument for '-o'?\nTo specify an option argument starting with a dash use '--output=-XYZ' or '-o-XYZ'. (see flipbook3d lift --help)\n",
    });
  });

  it('refuses more frames than --max-frames, naming the count, the limit and the option, and takes exactly as many', async () => {
    const input = file(syntheticLiftText(12, 3));
    const out = outPath();
    expect(await run(['lift', input, '-o', out, '--max-frames', '11'])).toEqual({
      code: 2,
      stdout: '',
      stderr: `flipbook3d lift: ${input}: frames: 12 frames, more than the limit of 11; --max-frames 12 lifts them all\n`,
    });
    expect(() => statSync(out)).toThrow();
    expect(leftoversOf(out)).toEqual([]);
    expect(await run(['lift', input, '-o', out, '--max-frames', '12'])).toMatchObject({ code: 0, stdout: '' });
    expect(JSON.parse(readFileSync(out, 'utf8')).frames).toHaveLength(12);
  });

  it('refuses one frame past the default limit of 1000000 at once, before checking any frame', async () => {
    // 1,000,001 empty frames, the first malformed: 13 MB, refused for its count alone.
    const doc = JSON.parse(spec) as { frames: unknown[] };
    const frames = `[{"points":5}${',{"points":{}}'.repeat(1_000_000)}]`;
    const input = file(JSON.stringify({ ...doc, frames: [] }).replace('"frames":[]', `"frames":${frames}`));
    expect(await run(['lift', input, '-o', outPath()])).toEqual({
      code: 2,
      stdout: '',
      stderr: `flipbook3d lift: ${input}: frames: 1000001 frames, more than the limit of 1000000; --max-frames 1000001 lifts them all\n`,
    });
  });

  it('exits 2 on an unknown option, naming it', async () => {
    const r = await run(['lift', specFile, '--frobnicate']);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/^flipbook3d lift: Unknown option '--frobnicate'.*\(see flipbook3d lift --help\)\n$/);
  });

  it('refuses a directory or a missing folder as any output before solving, writing none of them', async () => {
    // In auto mode a solve ends with a note on the flips to check: here none is printed, as none runs.
    const input = file(syntheticLiftText(40, 7, 'auto'));
    const poses = outPath();
    for (const [args, bad] of [
      [['-o', poses, '--flips-to-check', dir], dir],
      [['-o', poses, '--flips-to-check', join(dir, 'no-such-folder', 'check.json')], join(dir, 'no-such-folder', 'check.json')],
      [['-o', dir], dir],
    ] as const) {
      expect(await run(['lift', input, ...args])).toEqual({ code: 1, stdout: '', stderr: `flipbook3d lift: cannot write ${bad}: ${bad === dir ? 'is a directory' : 'no such file or directory'}\n` });
      expect(existsSync(poses)).toBe(false);
      expect(leftoversOf(poses)).toEqual([]);
    }
  });

  it('exits 1 when the output cannot be written, leaving nothing behind', async () => {
    const out = join(dir, 'no-such-folder', 'out.json');
    expect(await run(['lift', specFile, '-o', out])).toEqual({ code: 1, stdout: '', stderr: `flipbook3d lift: cannot write ${out}: no such file or directory\n` });
    expect(readdirSync(dir).filter((n) => n.includes('out.json'))).toEqual([]);
  });
});

describe('flipbook3d lift writing to a pipe', () => {
  it('exits 1 with a plain message when the reader closes the pipe early', async () => {
    const input = file(syntheticLiftText(300, 100));
    const child = spawn(process.execPath, [BIN, 'lift', input], { cwd: REPO });
    const err: Buffer[] = [];
    child.stderr.on('data', (b: Buffer) => err.push(b));
    // Stop reading after the first chunk, as `| head -c 100` would; the output is far larger than a pipe buffer.
    child.stdout.once('data', () => child.stdout.destroy());
    const code = await new Promise((resolve) => child.on('close', resolve));
    // A solve that takes over a second (a loaded machine) also prints progress lines first.
    const lines = Buffer.concat(err).toString('utf8').split('\n');
    expect({ code, lines: lines.filter((line) => !/^lift: \d+\/300 frames$/.test(line)) }).toEqual({
      code: 1,
      lines: ['flipbook3d lift: cannot write standard output: the reader closed the pipe', ''],
    });
  });
});

describe('flipbook3d lift on a large input', () => {
  it('solves 10,000 frames of a 100-joint skeleton and writes output that parses', async () => {
    const input = file(syntheticLiftText(10_000, 100));
    const out = outPath();
    const r = await run(['lift', input, '-o', out]);
    expect(r.code).toBe(0);
    // Standard error carries progress lines only.
    for (const line of r.stderr.split('\n').filter(Boolean)) expect(line).toMatch(/^lift: \d+\/10000 frames$/);
    const doc = JSON.parse(readFileSync(out, 'utf8'));
    expect(doc.format).toBe('flipbook3d.pose3d/1');
    expect(doc.frames).toHaveLength(10_000);
    let worst = 0;
    for (const f of doc.frames) {
      expect(Object.keys(f.joints)).toHaveLength(100);
      expect(Object.keys(f.flips)).toHaveLength(99);
      expect(f.strained).toEqual([]);
      worst = Math.max(worst, f.residualPx);
    }
    // Every frame is an exact projection of the turning tree, so the solve matches it.
    expect(worst).toBeLessThan(1e-6);
  });
});
