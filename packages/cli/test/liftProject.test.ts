import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import {
  bipedKnowledge,
  bvhToScene,
  bvhToSkeleton,
  documentSequence,
  documentSkeleton,
  liftFromProject,
  liftToPose3d,
  makeProblem,
  parseBvh,
  parseDocument,
  parsePose3d,
  pose3dChunks,
  serializeDocument,
  solveAuto,
  type ProjectDocument,
} from '@flipbook3d/core';
import { afterAll, describe, expect, it } from 'vitest';
import { liftSpecInputText } from '../../core/test-support/liftSpecExample.ts';
import { listMocapClips, readMocapClip } from '../../core/test-support/mocapClips.ts';
import { benchmarkCameras, loadMocapTruth } from '../../core/test-support/mocapDrawings.ts';
import { run } from './runBin.ts';

const dir = mkdtempSync(join(tmpdir(), 'flipbook3d-lift-project-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

/** A Daz rig with hands and twist bones: its full skeleton has rigid bodies (knuckles, chest, twist bones) the capture shows. */
const kata = listMocapClips().find((c) => c.file.endsWith('martial_03_kata.bvh'))!;
/** 60 drawings, every 4th capture frame: enough for the sequence solve, small enough to stay quick. */
const STEP = 4;
const LAST = 59 * STEP;

const load = (path: string): ProjectDocument => {
  const r = parseDocument(readFileSync(path, 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
};

describe('flipbook3d lift of a project made from motion capture', () => {
  const project = join(dir, 'kata.flipbook3d');
  const converted = run(['from-bvh', kata.path, '-o', project, '--skeleton', 'full', '--capture-fps', String(kata.trueFps), '--step', String(STEP), '--last', String(LAST)]);
  const parsed = parseBvh(readMocapClip(kata));
  if (!parsed.ok) throw new Error(parsed.error);
  const made = bvhToSkeleton(parsed.clip, { majorLimbs: false, names: 'biped', restFrame: 0 });
  if (!made.ok) throw new Error(made.error);

  it('stores the rigid groups bvhToSkeleton reads off the clip, in the project file', async () => {
    expect((await converted).code).toBe(0);
    const doc = load(project);
    expect(doc.frames).toHaveLength(60);
    expect(made.mapping.rigidGroups.length).toBeGreaterThan(20);
    expect(doc.scene.skeleton.rigidGroups).toHaveLength(made.mapping.rigidGroups.length);
    expect(documentSkeleton(doc.scene.skeleton).rigidGroups).toEqual(made.mapping.rigidGroups);
  });

  it('--mode auto gives exactly the poses of solveAuto called with those rigid groups, the biped\'s priors and exemplars and the project\'s frame rate', async () => {
    expect((await converted).code).toBe(0);
    const out = join(dir, 'kata.pose3d.json');
    const r = await run(['lift', project, '--mode', 'auto', '-o', out]);
    expect(r.code).toBe(0);
    const doc = load(project);
    const view = documentSkeleton(doc.scene.skeleton);
    const { frames, fps } = documentSequence(doc, view);
    const solved = solveAuto(makeProblem(view.skeleton, doc.scene.camera), frames, {
      fps,
      ...bipedKnowledge(view.skeleton),
      rigidGroups: made.mapping.rigidGroups,
    });
    const text = readFileSync(out, 'utf8');
    expect(text).toBe([...pose3dChunks(view.skeleton, solved.frames)].join(''));
    expect(parsePose3d(text).ok).toBe(true);
  });

  it('hands the solver the project\'s rigid groups and frame rate on the way', async () => {
    expect((await converted).code).toBe(0);
    const doc = load(project);
    const input = liftFromProject(JSON.parse(readFileSync(project, 'utf8')));
    if (!input.ok) throw new Error(input.error);
    expect(input.value.rigidGroups).toEqual(made.mapping.rigidGroups);
    expect(input.value.fps).toBe(doc.scene.fps);
    expect(input.value.frames).toHaveLength(60);
  });

  it('writes the project back with --project, every lifted drawing holding its pose, for export to read', async () => {
    expect((await converted).code).toBe(0);
    const poses = join(dir, 'kata-back.pose3d.json');
    const back = join(dir, 'kata-back.flipbook3d');
    // The capture's poses taken out, as a project fresh from keypoints has none to show.
    const doc = load(project);
    const blank = join(dir, 'kata-blank.flipbook3d');
    writeFileSync(blank, serializeDocument({ ...doc, scene: { ...doc.scene, poses: Object.fromEntries(Object.entries(doc.scene.poses).map(([id, p]) => [id, { ...p, positions: {} }])) } }));
    expect(await run(['lift', blank, '-o', poses, '--project', back])).toMatchObject({ code: 0 });
    const lifted = parsePose3d(readFileSync(poses, 'utf8'));
    if (!lifted.ok) throw new Error(lifted.error);
    const written = load(back);
    expect(written.frames).toEqual(doc.frames);
    written.frames.forEach((f, k) => {
      const pose = written.scene.poses[f.id];
      expect(pose.targets).toEqual(doc.scene.poses[f.id].targets);
      for (const p of written.scene.skeleton.points) expect(pose.positions[p.id]).toEqual(lifted.value.frames[k].joints[p.name]);
    });
    expect(await run(['export', back, '-o', join(dir, 'kata-back.glb')])).toMatchObject({ code: 0 });
    // A lift file has no project to write.
    const liftFile = join(dir, 'kata.lift.json');
    writeFileSync(liftFile, liftSpecInputText());
    expect(await run(['lift', liftFile, '--project', join(dir, 'nothing.flipbook3d')])).toEqual({
      code: 2,
      stdout: '',
      stderr: `flipbook3d lift: --project: only when lifting a project (.flipbook3d); ${liftFile} is a lift file\n`,
    });
  });

  it('refuses a project with nothing posed, naming why', async () => {
    expect((await converted).code).toBe(0);
    const doc = load(project);
    const blank = serializeDocument({ ...doc, scene: { ...doc.scene, poses: {} } });
    expect(liftToPose3d(blank)).toEqual({ ok: false, error: 'scene.poses: no drawing has drawn targets, so there is nothing to lift' });
  });
});

describe('flipbook3d lift of a project: what the stored rigid groups are worth', () => {
  /** An iClone rig turning as it dribbles, seen from the front: the chest and hands are rigid bodies whose mirror images the drawing cannot tell apart limb by limb. */
  const dribble = listMocapClips().find((c) => c.file.endsWith('cmu_06_10_basketball_dribble_left_turns_cc.bvh'))!;
  // The accuracy bench's skeleton (every joint, no End Sites) and its front camera, over the first 2 s at 30 fps.
  const truth = loadMocapTruth(dribble, 30, 60);
  const front = benchmarkCameras(truth).find((c) => c.name === 'front')!.camera;
  const step = dribble.trueFps / 30;

  /**
   * The project `from-bvh` would make with these options, its hips pinned where they are (as the
   * bench pins them) and without the flips it reads off the capture, which would tell the solver
   * every answer: an animator's drawings of the clip, not yet corrected.
   */
  const pinnedProject = (): ProjectDocument => {
    const r = bvhToScene(readMocapClip(dribble), { skeleton: 'full', names: 'bvh', endSites: false, camera: front, captureFps: dribble.trueFps, step, lastFrame: 59 * step });
    if (!r.ok) throw new Error(r.error);
    const doc = r.value.document;
    const hips = doc.scene.skeleton.points[truth.root].id;
    const poses = Object.fromEntries(Object.entries(doc.scene.poses).map(([id, p]) => [id, { ...p, pins: { [hips]: p.positions[hips] }, flips: {} }]));
    return { ...doc, scene: { ...doc.scene, poses } };
  };
  /** Mean distance (mm) between `lift --mode auto`'s joints and the capture's, for the project written to a file. */
  const liftError = async (doc: ProjectDocument, name: string): Promise<number> => {
    const input = join(dir, `${name}.flipbook3d`);
    writeFileSync(input, serializeDocument(doc));
    const r = await run(['lift', input, '--mode', 'auto']);
    expect(r.code).toBe(0);
    const poses = parsePose3d(r.stdout);
    if (!poses.ok) throw new Error(poses.error);
    let sum = 0;
    let n = 0;
    doc.frames.forEach((f, k) => {
      for (const p of doc.scene.skeleton.points) {
        const a = doc.scene.poses[f.id].positions[p.id];
        const b = poses.value.frames[k].joints[p.name];
        sum += Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
        n++;
      }
    });
    return (sum / n) * 1000;
  };

  it('lifts exact drawings of the clip to within a millimetre of the capture with them, and over 5 mm off without', async () => {
    const doc = pinnedProject();
    expect(doc.scene.skeleton.rigidGroups?.length).toBeGreaterThan(20);
    const without = { ...doc, scene: { ...doc.scene, skeleton: { ...doc.scene.skeleton, rigidGroups: undefined } } };
    const [withGroups, withoutGroups] = await Promise.all([liftError(doc, 'dribble'), liftError(without, 'dribble-without')]);
    // Measured: 0.69 mm with the groups, 8.9 mm without (every joint, fingers too, averaged over 60 drawings).
    expect(withGroups).toBeLessThan(1.5);
    expect(withoutGroups).toBeGreaterThan(5);
  });
});
