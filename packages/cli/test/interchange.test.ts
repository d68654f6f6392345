/// <reference path="../../core/src/formats/gltf/gltf-validator.d.ts" />
import { existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, truncateSync, writeFileSync, mkdirSync, copyFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { bipedTemplate, bvhToScene, exportJointNames, importKeypoints, parseDocument, sceneMotion, serializeDocument, keypointFilesToScene, sub, type ProjectDocument, type WorldPoint } from '@flipbook3d/core';
import { afterAll, describe, expect, it } from 'vitest';
import { expectGltfValid, gltfJointPositions, loadGltfThree, readBvhOurs, readBvhThree, worstError, worstNamedError } from '../../core/test-support/exportReaders.ts';
import { listMocapClips } from '../../core/test-support/mocapClips.ts';
import { exportVerb } from '../src/verbs/export.ts';
import { fromBvhVerb } from '../src/verbs/fromBvh.ts';
import { importKeypointsVerb } from '../src/verbs/importKeypoints.ts';
import { run } from './runBin.ts';

const dir = mkdtempSync(join(tmpdir(), 'flipbook3d-interchange-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
let count = 0;
const path = (ext: string) => join(dir, `f${count++}.${ext}`);
const file = (text: string, ext: string) => {
  const p = path(ext);
  writeFileSync(p, text);
  return p;
};
/** Temporary files an atomic write of `out` may have left beside it. */
const leftoversOf = (out: string) => readdirSync(dirname(out)).filter((n) => n.startsWith(`.${basename(out)}.`));
const expectNoOutput = (out: string) => {
  expect(existsSync(out)).toBe(false);
  expect(leftoversOf(out)).toEqual([]);
};

const clips = listMocapClips();
const jump = clips.find((c) => c.file.endsWith('fairmotion/cmu_01_01_playground_forward_jumps.bvh'))!;
/** A Daz-rig clip whose header frame time is right: a second family through the same verbs. */
const kata = clips.find((c) => c.file.endsWith('martial_03_kata.bvh'))!;
const fixtures = fileURLToPath(new URL('../../core/src/formats/keypoints/fixtures/', import.meta.url));
const load = (p: string): ProjectDocument => {
  const r = parseDocument(readFileSync(p, 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
};

describe.concurrent('flipbook3d interchange verbs: help', () => {
  it.each([exportVerb, fromBvhVerb, importKeypointsVerb])('prints the help of $name and exits 0', async (verb) => {
    expect(await run([verb.name, '--help'])).toEqual({ code: 0, stdout: verb.help, stderr: '' });
  });
});

describe.concurrent('flipbook3d from-bvh', () => {
  it('writes exactly the scene bvhToScene makes, and says what it made', async () => {
    const out = path('flipbook3d');
    const r = await run(['from-bvh', jump.path, '-o', out, '--first', '20', '--last', '200', '--view', 'side', '--hold', '2']);
    expect(r.code).toBe(0);
    // Progress lines appear only on a slow run.
    const messages = r.stderr.split('\n').filter((l) => !/^from-bvh: \d+\/\d+ frames$/.test(l));
    expect(messages).toEqual(['19 drawings at 24 fps from capture frames 20-200; 19-point biped (cgspeed-motionbuilder rig)', '']);
    const made = bvhToScene(readFileSync(jump.path, 'utf8'), {
      firstFrame: 20,
      lastFrame: 200,
      view: 'side',
      flipbook: { hold: 2 },
      name: 'cmu_01_01_playground_forward_jumps',
    });
    if (!made.ok) throw new Error(made.error);
    expect(readFileSync(out, 'utf8')).toBe(serializeDocument(made.value.document));
    expect(made.value.document.frames.every((f) => f.hold === 2)).toBe(true);
  });

  it('counts one drawing as one', async () => {
    const r = await run(['from-bvh', jump.path, '-o', path('flipbook3d'), '--first', '5', '--last', '5']);
    expect(r).toEqual({ code: 0, stdout: '', stderr: '1 drawing at 24 fps from capture frames 5-5; 19-point biped (cgspeed-motionbuilder rig)\n' });
  });

  it('keeps every joint with --skeleton full and takes the true capture rate from --capture-fps', async () => {
    const out = path('flipbook3d');
    const r = await run(['from-bvh', kata.path, '-o', out, '--skeleton', 'full', '--names', 'bvh', '--capture-fps', String(kata.trueFps), '--step', '40']);
    expect(r.code).toBe(0);
    const doc = load(out);
    expect(doc.scene.skeleton.points.length).toBeGreaterThan(19);
    expect(doc.scene.fps).toBeCloseTo(kata.trueFps / 40, 9);
    expect(doc.frames).toHaveLength(Math.ceil(kata.frames / 40));
  });

  it.each([
    ['a truncated file', 'HIERARCHY\nROOT hips\n{\n  OFFSET 0 0', /^flipbook3d from-bvh: .*\.bvh: /],
    ['not a BVH at all', '{"format":"flipbook3d"}', /^flipbook3d from-bvh: .*\.bvh: /],
  ])('exits 2 on %s and writes nothing', async (_label, text, message) => {
    const out = path('flipbook3d');
    const r = await run(['from-bvh', file(text, 'bvh'), '-o', out]);
    expect(r).toMatchObject({ code: 2, stdout: '' });
    expect(r.stderr).toMatch(message);
    expectNoOutput(out);
  });

  it('refuses a UTF-16 clip, naming the encoding', async () => {
    const input = path('bvh');
    writeFileSync(input, Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(readFileSync(jump.path, 'utf8'), 'utf16le')]));
    const out = path('flipbook3d');
    expect(await run(['from-bvh', input, '-o', out])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d from-bvh: ${input}: the text is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8\n` });
    expectNoOutput(out);
  });

  it('refuses a directory or a missing folder as the output before reading the clip', async () => {
    // No "N drawings at …" line: the clip is not converted.
    const missing = join(dir, 'no-such-folder', 'scene.flipbook3d');
    expect(await run(['from-bvh', jump.path, '-o', dir])).toEqual({ code: 1, stdout: '', stderr: `flipbook3d from-bvh: cannot write ${dir}: is a directory\n` });
    expect(await run(['from-bvh', jump.path, '-o', missing])).toEqual({ code: 1, stdout: '', stderr: `flipbook3d from-bvh: cannot write ${missing}: no such file or directory\n` });
    expect(await run(['from-bvh', jump.path, '-o', jump.path])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d from-bvh: ${jump.path}: that is the input file; writing it would destroy it (choose another output)\n` });
  });

  it("reads Blender's export as Blender writes it and says so; --positions add reads it the other way", async () => {
    // Blender 3.4's default export of this very clip (3 frames; core's fixtures/README.md).
    const blender = fileURLToPath(new URL('../../core/src/formats/bvh/fixtures/blender-3.4-default-export.bvh', import.meta.url));
    const read = async (...args: string[]) => {
      const out = path('flipbook3d');
      const r = await run(['from-bvh', blender, '-o', out, '--up', 'Z', '--step', '1', '--metres-per-unit', '1', ...args]);
      expect(r.code).toBe(0);
      const m = sceneMotion(load(out));
      if (!m.ok) throw new Error(m.error);
      return { stderr: r.stderr, limbs: m.value.skeleton.segments.reduce((sum, seg) => sum + seg.length, 0) };
    };
    const [auto, added, replaced] = await Promise.all([read(), read('--positions', 'add'), read('--positions', 'replace')]);
    expect(auto.stderr).toContain('; position channels replace the OFFSETs, as Blender writes them (--positions add reads them the other way)\n');
    expect(added.stderr).not.toContain('position channels');
    expect(replaced).toEqual(auto);
    // Added, the limbs of every bone Blender did not connect to its parent come out twice as long.
    expect(added.limbs / auto.limbs).toBeGreaterThan(1.3);
  });

  it.each([
    [['--positions', 'both'], '--positions: expected auto, add, replace, got "both"'],
    [['--step', '0'], '--step: expected a whole number from 1 to 1000000000, got "0"'],
    [['--view', 'top'], '--view: expected front, side, got "top"'],
    [['--up', 'X'], '--up: expected Y, Z, got "X"'],
    [['--first', '999999'], `${jump.path}: firstFrame: expected a frame from 0 to ${jump.frames - 1}, got 999999`],
    [['--step', '1', '--hold', '2'], `${jump.path}: fps: the scene would play at 240 frames per second; expected 1 to 120 (set fps, or change step)`],
  ])('exits 2 on bad options %j naming the option', async (args, message) => {
    const out = path('flipbook3d');
    const r = await run(['from-bvh', jump.path, '-o', out, ...args]);
    expect(r).toEqual({ code: 2, stdout: '', stderr: `flipbook3d from-bvh: ${message}\n` });
    expectNoOutput(out);
  });
});

describe.concurrent('flipbook3d export', () => {
  // One scene for every export test: the jump, 24 drawings, on twos.
  const scene = path('flipbook3d');
  const made = bvhToScene(readFileSync(jump.path, 'utf8'), { lastFrame: 230, flipbook: { hold: 2 } });
  if (!made.ok) throw new Error(made.error);
  writeFileSync(scene, serializeDocument(made.value.document));
  const motion = sceneMotion(made.value.document);
  if (!motion.ok) throw new Error(motion.error);
  const { frames, skeleton } = motion.value;
  const tol = 1e-4 * 1.7;

  it('refuses a directory as the output before reading the scene', async () => {
    // A broken scene is not reported: the output is checked first.
    const broken = path('flipbook3d');
    writeFileSync(broken, '{');
    expect(await run(['export', broken, '--format', 'glb', '-o', dir])).toEqual({ code: 1, stdout: '', stderr: `flipbook3d export: cannot write ${dir}: is a directory\n` });
  });

  it('reads a project saved as UTF-8 with a byte-order mark, as Windows Notepad saves it, as the same project without', async () => {
    const marked = path('flipbook3d');
    writeFileSync(marked, Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), readFileSync(scene)]));
    const [withMark, without] = [path('bvh'), path('bvh')];
    // It was refused as corrupt: "not valid JSON (Unexpected token '\ufeff')".
    expect(await run(['export', marked, '--format', 'bvh', '-o', withMark])).toEqual({ code: 0, stdout: '', stderr: '' });
    expect(await run(['export', scene, '--format', 'bvh', '-o', without])).toEqual({ code: 0, stdout: '', stderr: '' });
    expect(readFileSync(withMark, 'utf8')).toBe(readFileSync(without, 'utf8'));
  });

  it('refuses a project saved as UTF-16 without a byte-order mark, saying so rather than calling it corrupt', async () => {
    const out = path('glb');
    for (const bigEndian of [false, true]) {
      const le = Buffer.from(readFileSync(scene, 'utf8'), 'utf16le');
      const input = path('flipbook3d');
      writeFileSync(input, bigEndian ? le.swap16() : le);
      expect(await run(['export', input, '-o', out])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d export: ${input}: the text has zero bytes in it (UTF-16 without a byte-order mark, or not text at all); save it as UTF-8\n` });
    }
    expectNoOutput(out);
  });

  it('writes a GLB the Khronos validator passes and three.js plays back at every point', async () => {
    const out = path('glb');
    expect(await run(['export', scene, '--format', 'glb', '-o', out])).toEqual({ code: 0, stdout: '', stderr: '' });
    const bytes = new Uint8Array(readFileSync(out));
    await expectGltfValid(bytes);
    const gltf = await loadGltfThree(bytes);
    expect(worstError(gltfJointPositions(gltf, skeleton.joints.length), frames)).toBeLessThan(1e-6);
    expect(frames).toHaveLength(48);
  });

  it('says on standard error which scene objects the file could not hold, and still writes a valid file', async () => {
    const out = path('glb');
    const v5 = fileURLToPath(new URL('../../core/src/document/fixtures/v5.flipbook3d', import.meta.url));
    const r = await run(['export', v5, '-o', out]);
    expect(r).toMatchObject({ code: 0, stdout: '' });
    expect(r.stderr.split('\n').filter(Boolean)).toEqual([
      'note: "Clean cel" (cel layer) was left out: only the app can draw its drawings',
      'note: "Title" (text) is an overlay on the shot\'s screen, which glTF has no place for; it was left out',
    ]);
    await expectGltfValid(new Uint8Array(readFileSync(out)));
  });

  it('writes a .gltf (format from the extension) and resamples with --fps', async () => {
    const out = path('gltf');
    expect(await run(['export', scene, '-o', out, '--fps', '12'])).toMatchObject({ code: 0 });
    const text = readFileSync(out, 'utf8');
    await expectGltfValid(text);
    const got = gltfJointPositions(await loadGltfThree(text), skeleton.joints.length);
    // On twos at 24 fps, 12 fps shows each drawing once.
    expect(worstError(got, frames.filter((_, k) => k % 2 === 0))).toBeLessThan(1e-6);
  });

  it('refuses an --fps that leaves the demo jump one frame, naming the lowest rate for two, and writes two at that rate', async () => {
    const demo = fileURLToPath(new URL('../../../examples/jump.flipbook3d', import.meta.url));
    const out = path('glb');
    expect(await run(['export', demo, '-o', out, '--fps', '0.5'])).toEqual({
      code: 2,
      stdout: '',
      stderr: `flipbook3d export: ${demo}: fps: at 0.5 fps the 1.58 s animation would be 1 frame, a still of its first drawing; give at least 0.948 fps (2 frames)\n`,
    });
    expectNoOutput(out);
    expect(await run(['export', demo, '-o', out, '--fps', '0.948'])).toMatchObject({ code: 0 });
    const bytes = new Uint8Array(readFileSync(out));
    await expectGltfValid(bytes);
    const doc = load(demo);
    const got = gltfJointPositions(await loadGltfThree(bytes), doc.scene.skeleton.points.length);
    const want = sceneMotion(doc, { fps: 0.948 });
    if (!want.ok) throw new Error(want.error);
    // 0 s and 1.05 s: the first drawing and the one on screen at screen frame 25.
    expect(want.value.drawing).toEqual([0, 12]);
    expect(worstError(got, want.value.frames)).toBeLessThan(1e-6);
    const bvh = path('bvh');
    expect(await run(['export', demo, '-o', bvh, '--fps', '0.948'])).toMatchObject({ code: 0 });
    expect([...readBvhThree(readFileSync(bvh, 'utf8')).values()][0]).toHaveLength(2);
  });

  it('writes a BVH with Mixamo names that our reader and three.js read back to the same positions', async () => {
    const out = path('bvh');
    const r = await run(['export', scene, '--format', 'bvh', '-o', out, '--names', 'mixamo']);
    expect(r.code).toBe(0);
    const text = readFileSync(out, 'utf8');
    expect(text).toMatch(/^ROOT mixamorig:Hips$/m);
    const names = exportJointNames(skeleton, 'mixamo');
    expect(names).toContain('mixamorig:LeftUpLeg');
    expect(worstNamedError(names, frames, readBvhOurs(text))).toBeLessThan(tol);
    expect(worstNamedError(names, frames, readBvhThree(text))).toBeLessThan(tol);
  });

  it('writes centimetres, Z up, with --unit-scale 100 --up Z', async () => {
    const out = path('bvh');
    expect(await run(['export', scene, '-o', out, '--unit-scale', '100', '--up', 'Z'])).toMatchObject({ code: 0 });
    const hips = readBvhOurs(readFileSync(out, 'utf8')).get('hips')!;
    const [x, y, z] = frames[5][0];
    expect(hips[5][0]).toBeCloseTo(100 * x, 3);
    expect(hips[5][1]).toBeCloseTo(-100 * z, 3);
    expect(hips[5][2]).toBeCloseTo(100 * y, 3);
  });

  it('comes back standing through from-bvh --up Z from a Z-up export, and lying down without it', async () => {
    const zUp = path('bvh');
    expect(await run(['export', scene, '-o', zUp, '--up', 'Z'])).toMatchObject({ code: 0 });
    const yUp = path('bvh');
    expect(await run(['export', scene, '-o', yUp])).toMatchObject({ code: 0 });
    // --step 1: one drawing per frame of the file, so frame k is the scene's screen frame k.
    const read = async (bvh: string, ...args: string[]): Promise<Map<string, WorldPoint[]>> => {
      const out = path('flipbook3d');
      expect(await run(['from-bvh', bvh, '-o', out, '--step', '1', ...args])).toMatchObject({ code: 0 });
      const m = sceneMotion(load(out));
      if (!m.ok) throw new Error(m.error);
      return new Map(m.value.skeleton.joints.map((j, k) => [j.name, m.value.frames.map((pos) => pos[k])]));
    };
    // The axis in either case: `--up z` is `--up Z`.
    const [upright, lying, viaY] = await Promise.all([read(zUp, '--up', 'z'), read(zUp), read(yUp, '--up', 'Y')]);
    const names = skeleton.joints.map((j) => j.name);
    // The file holds six decimals of a metre (offsets and angles), which chains of joints add up
    // to 1.8 µm at worst here; from-bvh then keeps 0.1 µm. The turn itself is exact: a Z-up file
    // gives what a Y-up one does, but for a coordinate rounded to the other side of that 0.1 µm.
    expect(worstNamedError(names, frames, upright)).toBeLessThan(5e-6);
    expect(worstNamedError(names, frames, viaY)).toBeLessThan(5e-6);
    const viaYFrames = names.map((n) => viaY.get(n)!);
    expect(worstNamedError(names, frames.map((_, f) => viaYFrames.map((track) => track[f])), upright)).toBeLessThan(2e-7);
    // Read as Y up, the file's up (+Z) is the scene's depth: the figure lies down.
    expect(worstNamedError(names, frames, lying)).toBeGreaterThan(1);
    const rise = (tracks: Map<string, WorldPoint[]>) => sub(tracks.get('head')![0], tracks.get('leftAnkle')![0]);
    expect(rise(upright)[1]).toBeGreaterThan(1.2);
    expect(Math.abs(rise(lying)[1])).toBeLessThan(0.3);
    expect(rise(lying)[2]).toBeGreaterThan(1.2);
  });

  it('warns about unposed drawings, still exporting them as the nearest posed one', async () => {
    const doc = structuredClone(made.value.document);
    delete doc.scene.poses[doc.frames[3].id];
    const out = path('glb');
    const r = await run(['export', file(serializeDocument(doc), 'flipbook3d'), '-o', out]);
    expect(r).toEqual({ code: 0, stdout: '', stderr: `warning: 1 drawing has no 3D pose and shows the nearest posed one: ${doc.frames[3].id}\n` });
  });

  it.each([
    ['a corrupt scene', '{"format":"flipbook3d","version":3,', /The file is not valid JSON/],
    ['a scene with nothing posed', 'unposed', /no drawing has a 3D pose yet/],
    ['a BVH given as the scene', 'HIERARCHY', /The file is not valid JSON/],
  ])('exits 2 on %s and writes nothing', async (_label, text, message) => {
    const input = text === 'unposed' ? file(serializeDocument({ ...made.value.document, scene: { ...made.value.document.scene, poses: {} } }), 'flipbook3d') : file(text, 'flipbook3d');
    const out = path('glb');
    const r = await run(['export', input, '-o', out]);
    expect(r).toMatchObject({ code: 2, stdout: '' });
    expect(r.stderr).toMatch(message);
    expectNoOutput(out);
  });

  it.each([
    [['--format', 'fbx'], '--format: expected glb, gltf, bvh, got "fbx"'],
    [['--fps', 'fast'], '--fps: expected a number from 0.001 to 1000, got "fast"'],
    [['--fps', '-24'], '--fps: expected a number from 0.001 to 1000, got "-24"'],
    [['--names', 'unreal'], '--names: expected skeleton, mixamo, got "unreal"'],
  ])('exits 2 on %j naming the option', async (args, message) => {
    const out = path('glb');
    expect(await run(['export', scene, '-o', out, ...args])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d export: ${message}\n` });
    expectNoOutput(out);
  });

  it('exits 2 when neither --format nor the extension says the format, or -o is missing', async () => {
    const out = path('dat');
    expect(await run(['export', scene, '-o', out])).toEqual({ code: 2, stdout: '', stderr: 'flipbook3d export: --format: expected glb, gltf, bvh (the output\'s extension does not say)\n' });
    expect(await run(['export', scene])).toEqual({ code: 2, stdout: '', stderr: 'flipbook3d export: --output: expected a file name (see flipbook3d export --help)\n' });
    expectNoOutput(out);
  });
});

describe.concurrent('flipbook3d import-keypoints', () => {
  const folder = join(fixtures, 'openpose_coco18');
  const folderFiles = readdirSync(folder).map((name) => ({ name, text: readFileSync(join(folder, name), 'utf8') }));

  it('makes the scene keypointFilesToScene makes from a folder of OpenPose frames', async () => {
    const out = path('flipbook3d');
    // The keyword in any case, as every name an option takes.
    const r = await run(['import-keypoints', folder, '--format', 'OpenPose', '--skeleton', 'Biped', '-o', out, '--image-size', '640x480']);
    expect(r.code).toBe(0);
    expect(r.stderr).toBe('3 frames of openpose-coco18 keypoints on a 640x480 sheet; 1 with nobody detected; limb lengths kept (fitting them takes 10 frames or more)\n');
    const want = keypointFilesToScene(folderFiles, 'openpose', { read: { imageSize: { width: 640, height: 480 } }, scene: { name: 'openpose_coco18' } });
    if (!want.ok) throw new Error(want.error);
    expect(readFileSync(out, 'utf8')).toBe(serializeDocument(want.document));
    const doc = load(out);
    expect([doc.scene.camera.width, doc.scene.camera.height]).toEqual([640, 480]);
    expect(Object.keys(doc.scene.poses[doc.frames[0].id].targets).length).toBeGreaterThan(5);
  });

  it('refuses a directory or a missing folder as the output before reading the keypoints', async () => {
    // A broken keypoint file is not reported: the output is checked first.
    const broken = path('json');
    writeFileSync(broken, '{');
    const missing = join(dir, 'no-such-folder', 'scene.flipbook3d');
    expect(await run(['import-keypoints', broken, '--format', 'openpose', '-o', dir])).toEqual({ code: 1, stdout: '', stderr: `flipbook3d import-keypoints: cannot write ${dir}: is a directory\n` });
    expect(await run(['import-keypoints', broken, '--format', 'openpose', '-o', missing])).toEqual({ code: 1, stdout: '', stderr: `flipbook3d import-keypoints: cannot write ${missing}: no such file or directory\n` });
  });

  it('fits the biped\'s limb lengths to footage long enough to read them, and keeps them with --proportions keep', async () => {
    const long = join(dir, `long${count++}`);
    mkdirSync(long);
    const seen = readdirSync(folder).find((name) => readFileSync(join(folder, name), 'utf8').includes('pose_keypoints_2d": [')) ?? readdirSync(folder)[0];
    for (let k = 0; k < 12; k++) copyFileSync(join(folder, seen), join(long, `f_${k}_keypoints.json`));
    const fitted = path('flipbook3d');
    const r = await run(['import-keypoints', long, '--format', 'openpose', '-o', fitted, '--image-size', '640x480']);
    expect(r).toMatchObject({ code: 0, stderr: "12 frames of openpose-coco18 keypoints on a 640x480 sheet; limb lengths fitted to them (--proportions keep for the skeleton's own)\n" });
    const kept = path('flipbook3d');
    expect(await run(['import-keypoints', long, '--format', 'openpose', '-o', kept, '--image-size', '640x480', '--proportions', 'keep'])).toMatchObject({ code: 0, stderr: '12 frames of openpose-coco18 keypoints on a 640x480 sheet\n' });
    const rests = (file: string) => load(file).scene.skeleton.points.map((p) => p.rest);
    expect(rests(kept)).toEqual(bipedTemplate().joints.map((j) => j.rest));
    expect(rests(fitted)).not.toEqual(rests(kept));
    expect(await run(['import-keypoints', long, '--format', 'openpose', '-o', path('flipbook3d'), '--proportions', 'maybe'])).toEqual({ code: 2, stdout: '', stderr: 'flipbook3d import-keypoints: --proportions: expected fit, keep, got "maybe"\n' });
  });

  it('names a single broken file once, by its path', async () => {
    const broken = join(dir, `broken${count++}.json`);
    writeFileSync(broken, '[{"image_id": 1, "keypoints": [1, 2]}]');
    expect(await run(['import-keypoints', broken, '--format', 'coco', '-o', path('flipbook3d')])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d import-keypoints: ${broken}: [0].keypoints: has 2 numbers, expected 51 (17 keypoints × x, y, v)\n` });
  });

  it('refuses a UTF-16 keypoint file in a folder, naming it and the encoding', async () => {
    const folder = join(dir, `utf16-${count++}`);
    mkdirSync(folder);
    writeFileSync(join(folder, 'f_0_keypoints.json'), JSON.stringify({ people: [] }));
    const utf16 = join(folder, 'f_1_keypoints.json');
    writeFileSync(utf16, Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(JSON.stringify({ people: [] }), 'utf16le')]));
    expect(await run(['import-keypoints', folder, '--format', 'openpose', '-o', path('flipbook3d'), '--image-size', '640x480'])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d import-keypoints: ${utf16}: the text is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8\n` });
  });

  it('says in how many frames it followed one of several people', async () => {
    const crowd = join(dir, `crowd${count++}`);
    mkdirSync(crowd);
    const flat = (x: number) => Array.from({ length: 18 }, (_, i) => [x + 100 * (i % 2), 100 + 300 * (i / 17), 0.9]).flat();
    for (let k = 0; k < 2; k++) writeFileSync(join(crowd, `f_${k}_keypoints.json`), JSON.stringify({ people: [{ pose_keypoints_2d: flat(100) }, { pose_keypoints_2d: flat(400) }] }));
    const r = await run(['import-keypoints', crowd, '--format', 'openpose', '-o', path('flipbook3d'), '--image-size', '640x480']);
    expect(r).toMatchObject({ code: 0, stderr: '2 frames of openpose-coco18 keypoints on a 640x480 sheet; 2 with several people, one followed through them; limb lengths kept (fitting them takes 10 frames or more)\n' });
    // The subject gone for ten frames while someone else stays: the other is taken, and it says so.
    const gone = join(dir, `gone${count++}`);
    mkdirSync(gone);
    for (let k = 0; k < 14; k++) writeFileSync(join(gone, `f_${k}_keypoints.json`), JSON.stringify({ people: k < 2 ? [{ pose_keypoints_2d: flat(100) }, { pose_keypoints_2d: flat(450) }] : [{ pose_keypoints_2d: flat(450) }] }));
    const r2 = await run(['import-keypoints', gone, '--format', 'openpose', '-o', path('flipbook3d'), '--image-size', '640x480', '--proportions', 'keep']);
    expect(r2).toMatchObject({ code: 0, stderr: '14 frames of openpose-coco18 keypoints on a 640x480 sheet; 10 without the person followed; 2 with several people, one followed through them; the person followed lost, the largest in view taken instead at 1 frame (first f_12_keypoints.json)\n' });
  });

  it('reads one COCO results file, and one MediaPipe file given the image size', async () => {
    const coco = path('flipbook3d');
    expect(await run(['import-keypoints', join(fixtures, 'coco_person_keypoints_results.json'), '--format', 'coco', '-o', coco])).toMatchObject({ code: 0 });
    expect(load(coco).frames.length).toBeGreaterThan(0);
    const mp = path('flipbook3d');
    expect(await run(['import-keypoints', join(fixtures, 'mediapipe_pose_landmarks.json'), '--format', 'mediapipe', '--image-size', '1280x720', '-o', mp])).toMatchObject({ code: 0 });
    const doc = load(mp);
    const [x, y] = Object.values(doc.scene.poses[doc.frames[0].id].targets)[0];
    expect(x).toBeGreaterThan(0);
    expect(x).toBeLessThan(1280);
    expect(y).toBeLessThan(720);
  });

  it('exits 2 naming the file and field of a corrupt frame in a folder, writing nothing', async () => {
    const bad = join(dir, `bad${count++}`);
    mkdirSync(bad);
    for (const name of readdirSync(folder)) copyFileSync(join(folder, name), join(bad, name));
    writeFileSync(join(bad, 'walk_3_keypoints.json'), '{"people": [{"pose_keypoints_2d": [1, 2, "x"]}]}');
    const out = path('flipbook3d');
    const r = await run(['import-keypoints', bad, '--format', 'openpose', '-o', out]);
    expect(r).toMatchObject({ code: 2, stdout: '' });
    expect(r.stderr).toMatch(/^flipbook3d import-keypoints: .*: walk_3_keypoints\.json: people\[0\]\.pose_keypoints_2d/);
    expectNoOutput(out);
  });

  it('refuses a file over the size limit without reading it', async () => {
    const huge = path('json');
    writeFileSync(huge, '');
    truncateSync(huge, 200 * 1024 * 1024); // sparse: no disk space used
    const out = path('flipbook3d');
    const r = await run(['import-keypoints', huge, '--format', 'coco', '-o', out]);
    expect(r).toEqual({ code: 2, stdout: '', stderr: `flipbook3d import-keypoints: ${huge}: ${200 * 1024 * 1024} bytes, more than the limit of ${64 * 1024 * 1024} characters\n` });
    expectNoOutput(out);
  });

  it.each([
    [['--format', 'mediapipe'], 'mediapipe_pose_landmarks.json', '--image-size: MediaPipe landmarks are fractions of the image size; give it in pixels, e.g. --image-size 1920x1080'],
    [['--format', 'openpose', '--skeleton', 'quadruped'], 'openpose_body25_000000000000_keypoints.json', 'cannot read quadruped: no such file or directory'],
    [['--format', 'openpose', '--threshold', '2'], 'openpose_body25_000000000000_keypoints.json', '--threshold: expected a number from 0 to 1, got "2"'],
    [['--format', 'openpose', '--image-size', 'big'], 'openpose_body25_000000000000_keypoints.json', '--image-size: expected WIDTHxHEIGHT in pixels (1 to 100000), e.g. 1920x1080, got "big"'],
    [[], 'openpose_body25_000000000000_keypoints.json', '--format: expected openpose, coco or mediapipe (see flipbook3d import-keypoints --help)'],
  ])('exits 2 on %j naming the problem', async (args, name, message) => {
    const out = path('flipbook3d');
    const input = join(fixtures, name);
    const r = await run(['import-keypoints', input, '-o', out, ...args]);
    expect(r.code).toBe(2);
    expect(r.stderr).toBe(`flipbook3d import-keypoints: ${/^(--|cannot)/.test(message) ? '' : `${input}: `}${message}\n`);
    expectNoOutput(out);
  });

  it('lifts onto another skeleton with --skeleton SCENE, its rigid groups kept, and an edited --mapping', async () => {
    const stick = bvhToScene(readFileSync(jump.path, 'utf8'), { lastFrame: 0 });
    if (!stick.ok) throw new Error(stick.error);
    const doc = structuredClone(stick.value.document);
    doc.scene.skeleton = {
      points: [
        { id: 'a', name: 'pelvis', rest: [0, 1, 0], lock: null },
        { id: 'b', name: 'neck', rest: [0, 1.5, 0], lock: null },
        { id: 'c', name: 'nose', rest: [0, 1.6, 0.1], lock: null },
      ],
      segments: [{ id: 's', a: 'a', b: 'b' }, { id: 't', a: 'b', b: 'c' }],
      rigidGroups: [{ joint: 'b', segments: [['a', 'b'], ['b', 'c']] }],
    };
    doc.scene.poses = {};
    const scene = file(serializeDocument(doc), 'flipbook3d');
    const mapping = { pelvis: [{ from: ['MidHip'] }], neck: [{ from: ['Neck'] }], nose: [{ from: ['Nose'] }] };
    const input = join(fixtures, 'openpose_body25_000000000000_keypoints.json');
    const out = path('flipbook3d');
    const r = await run(['import-keypoints', input, '--format', 'openpose', '--skeleton', scene, '--mapping', file(JSON.stringify(mapping), 'json'), '-o', out]);
    expect(r.code).toBe(0);
    const made = load(out);
    expect(made.scene.skeleton.points.map((p) => p.name)).toEqual(['pelvis', 'neck', 'nose']);
    // The scene's rigid body comes along, for the solve.
    expect(made.scene.skeleton.rigidGroups).toEqual([{ joint: 'p1', segments: [['p1', 'p0'], ['p1', 'p2']] }]);
    const want = importKeypoints([{ name: basename(input), text: readFileSync(input, 'utf8') }], 'openpose', { mapping });
    if (!want.ok) throw new Error(want.error);
    const [pelvis, neck, nose] = want.value.frames[0].points;
    expect(made.scene.poses[made.frames[0].id].targets).toEqual({ p0: pelvis, p1: neck, p2: nose });
    expect(pelvis && neck && nose).toBeTruthy();

    const wrong = await run(['import-keypoints', input, '--format', 'openpose', '--skeleton', scene, '--mapping', file(JSON.stringify({ pelvis: [{ from: ['Tail'] }] }), 'json'), '-o', out + '2']);
    expect(wrong.code).toBe(2);
    expect(wrong.stderr).toMatch(/^flipbook3d import-keypoints: .*: mapping\.pelvis.*Tail/);
    expectNoOutput(out + '2');
  });

  it('exits 2 on a missing path and on a folder without .json files', async () => {
    const out = path('flipbook3d');
    const missing = join(dir, 'nowhere');
    expect(await run(['import-keypoints', missing, '--format', 'coco', '-o', out])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d import-keypoints: cannot read ${missing}: no such file or directory\n` });
    const empty = join(dir, `empty${count++}`);
    mkdirSync(empty);
    expect(await run(['import-keypoints', empty, '--format', 'coco', '-o', out])).toEqual({ code: 2, stdout: '', stderr: `flipbook3d import-keypoints: ${empty}: the folder has no .json files\n` });
    expectNoOutput(out);
  });
});
