/// <reference types="node" />
/// <reference path="../../core/src/formats/gltf/gltf-validator.d.ts" />
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseDocument, sceneMotion, type ProjectDocument } from '@flipbook3d/core';
import { describe, expect, it } from 'vitest';
import { expectGltfValid, gltfJointPositions, loadGltfThree, worstError } from '../../core/test-support/exportReaders.ts';
import { settle, useApp } from './browser.ts';
import { documentOf, toastTexts } from './sheet.ts';

const app = useApp();
const demoText = readFileSync(new URL('../../../examples/jump.flipbook3d', import.meta.url), 'utf8');
const jumpBvh = readFileSync(new URL('../../../../shared/data/mocap/facebookresearch__fairmotion/cmu_01_01_playground_forward_jumps.bvh', import.meta.url));
const kataBvh = readFileSync(new URL('../../../../shared/data/mocap/papagina__Auto_Conditioned_RNN_motion/martial_03_kata.bvh', import.meta.url));
const keypointDir = new URL('../../core/src/formats/keypoints/fixtures/openpose_coco18/', import.meta.url);
const demo = (() => {
  const r = parseDocument(demoText);
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
})();

/** Chooses files in one of the interchange dialog's file inputs, as a user picking them would. */
async function choose(kind: string, files: { name: string; buffer: Buffer }[]): Promise<void> {
  await app.page.setInputFiles(`input[data-import="${kind}"]`, files.map((f) => ({ ...f, mimeType: 'application/octet-stream' })));
}
/** The interchange dialog's last refusal message. */
const lastError = () => app.page.evaluate(() => window.__flipbook3d!.app.interchange.lastError);
const toasts = () => app.page.evaluate(() => [...document.querySelectorAll('.toast.error .toast-text')].map((t) => t.textContent));
const infoToasts = () => toastTexts(app.page, 'info');
/** Opens the Import and export dialog from the topbar, unless it is open already. */
async function openDialog(): Promise<void> {
  if (await app.page.locator('.interchange').isHidden()) await app.page.click('button[aria-label="Import and export"]');
}
async function reopenDemo(): Promise<void> {
  await app.page.evaluate((text) => window.__flipbook3d!.app.openText(text, 'jump.flipbook3d'), demoText);
  await settle(app.page);
}

describe('import and export in Chromium', () => {
  it('exports the demo as a GLB download that the Khronos validator passes and three.js plays at the scene’s poses', async () => {
    const { page } = app;
    await openDialog();
    await page.selectOption('.interchange select[name=format]', 'glb');
    const [file] = await Promise.all([page.waitForEvent('download'), page.click('.interchange button.primary')]);
    expect(file.suggestedFilename()).toBe('Jump_demo.glb');
    const path = await file.path();
    const bytes = new Uint8Array(readFileSync(path));
    await expectGltfValid(bytes);
    const motion = sceneMotion(await documentOf(page));
    if (!motion.ok) throw new Error(motion.error);
    expect(motion.value.frames).toHaveLength(demo.frames.reduce((n, f) => n + f.hold, 0));
    const got = gltfJointPositions(await loadGltfThree(bytes), motion.value.skeleton.joints.length);
    expect(worstError(got, motion.value.frames)).toBeLessThan(1e-6);
    expect(await page.evaluate(() => window.__flipbook3d!.app.interchange.lastExport)).toMatchObject({ fileName: 'Jump_demo.glb', format: 'glb', filled: 0 });
  });

  it('exports a BVH with Mixamo names at another frame rate', async () => {
    const { page } = app;
    await page.selectOption('.interchange select[name=format]', 'bvh');
    await page.selectOption('.interchange select[name=naming]', 'mixamo');
    await page.fill('.interchange input[name=fps]', '12');
    const [file] = await Promise.all([page.waitForEvent('download'), page.click('.interchange button.primary')]);
    const text = readFileSync(await file.path(), 'utf8');
    expect(text).toMatch(/^ROOT mixamorig:Hips$/m);
    // 19 drawings on twos at 24 fps: 38 screen frames, 19 at 12 fps.
    expect(text).toMatch(/^Frames: 19$/m);
    expect(text).toMatch(/^Frame Time: 0\.0833/m);
    await page.fill('.interchange input[name=fps]', '');
    await page.click('.interchange button:text("Close")');
  });

  it('refuses an export rate that leaves the jump one frame, as the CLI does, and downloads nothing', async () => {
    const { page } = app;
    await openDialog();
    await page.selectOption('.interchange select[name=format]', 'glb');
    await page.fill('.interchange input[name=fps]', '0.5');
    const downloads: string[] = [];
    const onDownload = (d: { suggestedFilename(): string }) => downloads.push(d.suggestedFilename());
    page.on('download', onDownload);
    await page.click('.interchange button.primary');
    expect(await lastError()).toBe('Could not export: fps: at 0.5 fps the 1.58 s animation would be 1 frame, a still of its first drawing; give at least 0.948 fps (2 frames). Your current work is unchanged.');
    await page.fill('.interchange input[name=fps]', '0.948');
    const [file] = await Promise.all([page.waitForEvent('download'), page.click('.interchange button.primary')]);
    page.off('download', onDownload);
    expect(downloads).toEqual(['Jump_demo.glb']);
    const bytes = new Uint8Array(readFileSync(await file.path()));
    await expectGltfValid(bytes);
    expect(await infoToasts()).toContain('Exported Jump_demo.glb: 2 frames at 0.948 fps;');
    await page.fill('.interchange input[name=fps]', '');
    await page.click('.interchange button:text("Close")');
  });

  it('imports a BVH rig as the skeleton in one undoable step', async () => {
    const { page } = app;
    const before = await documentOf(page);
    await choose('bvh-skeleton', [{ name: 'martial_03_kata.bvh', buffer: kataBvh }]);
    await page.waitForFunction(() => window.__flipbook3d!.app.store.undoLabel?.startsWith('Import skeleton'));
    const after = await documentOf(page);
    expect(after.scene.skeleton.points.map((p) => p.name)).toEqual(expect.arrayContaining(['hips', 'leftKnee', 'rightWrist', 'head']));
    expect(after.scene.skeleton.points).toHaveLength(19);
    // Standing on the floor at the origin, like a template.
    expect(Math.min(...after.scene.skeleton.points.map((p) => p.rest[1]))).toBeCloseTo(0, 9);
    expect(after.frames).toEqual(before.frames);
    // The demo's poses belong to the old skeleton's points, and go with it: said, not silent.
    expect(Object.keys(after.scene.poses)).toHaveLength(0);
    expect(await infoToasts()).toContain('The 19 posed drawings lost their poses with it. Undo brings back the previous skeleton and poses.');
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
    expect(await documentOf(page)).toEqual(before);
  });

  it('reads its own BVH export back as the skeleton it was written from', async () => {
    const { page } = app;
    const before = await documentOf(page);
    await openDialog();
    await page.selectOption('.interchange select[name=format]', 'bvh');
    await page.selectOption('.interchange select[name=naming]', 'skeleton');
    const [file] = await Promise.all([page.waitForEvent('download'), page.click('.interchange button.primary')]);
    await page.click('.interchange button:text("Close")');
    // It used to come back as 24 points, each renamed (`hips_bvh`), five of them End Sites.
    await choose('bvh-skeleton', [{ name: 'demo.bvh', buffer: readFileSync(await file.path()) }]);
    await page.waitForFunction(() => window.__flipbook3d!.app.store.undoLabel === 'Import skeleton demo.bvh');
    const names = (d: ProjectDocument) => d.scene.skeleton.points.map((p) => p.name).sort();
    expect(names(await documentOf(page))).toEqual(names(before));
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
  });

  it('refuses a flipbook of more drawings than it makes, naming what the app can change', async () => {
    const { page } = app;
    // 5,001 frames at 24 fps: one drawing each at the demo's 24 fps, one over the limit.
    const frames = Array.from({ length: 5001 }, (_, i) => `0 ${1 + 0.001 * i} 0 0 0 0 0 0 0`).join('\n');
    const bvh = `HIERARCHY\nROOT hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n\tJOINT knee\n\t{\n\t\tOFFSET 0 -0.5 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -0.5 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 5001\nFrame Time: 0.0416667\n${frames}\n`;
    const before = await documentOf(page);
    await page.evaluate(() => (window.__flipbook3d!.app.interchange.lastError = null));
    await choose('bvh-flipbook', [{ name: 'long.bvh', buffer: Buffer.from(bvh) }]);
    await page.waitForFunction(() => window.__flipbook3d!.app.interchange.lastError !== null);
    expect(await lastError()).toBe(
      "Could not make a flipbook from long.bvh: at 24 fps the clip would make 5001 drawings, more than the limit of 5000; lower the scene's frame rate, or start later in the clip (Start at); the clip stays loaded as the reference motion. Your current work is unchanged.",
    );
    expect(await documentOf(page)).toEqual(before);
    await page.evaluate(() => document.querySelectorAll<HTMLButtonElement>('.toast.error .toast-close').forEach((b) => b.click()));
  });

  it('refuses a corrupt BVH, a truncated one and a damaged keypoint folder with a message, keeping the work', async () => {
    const { page } = app;
    const before = await documentOf(page);
    const cases: [string, { name: string; buffer: Buffer }[], RegExp][] = [
      ['bvh-skeleton', [{ name: 'broken.bvh', buffer: Buffer.from('HIERARCHY\nROOT hips\n{\n  OFFSET 0 0 zero\n') }], /^Could not import the skeleton from "broken\.bvh": .+ Your current work is unchanged\.$/],
      ['bvh-reference', [{ name: 'half.bvh', buffer: jumpBvh.subarray(0, 5000) }], /^Could not import "half\.bvh" as a reference motion: .+ Your current work is unchanged\.$/],
      ['bvh-flipbook', [{ name: 'image.bvh', buffer: Buffer.from([0x89, 0x50, 0x4e, 0x47, 0, 0, 0xff]) }], /^Could not import "image\.bvh" as a reference motion: /],
      ['keypoints', [
        { name: 'walk_1_keypoints.json', buffer: readFileSync(new URL('walk_1_keypoints.json', keypointDir)) },
        { name: 'walk_2_keypoints.json', buffer: Buffer.from('{"people": [{"pose_keypoints_2d": [1, 2') },
      ], /^Could not import 2 keypoint files: walk_2_keypoints\.json: .+ Your current work is unchanged\.$/],
    ];
    for (const [kind, files, message] of cases) {
      await page.evaluate(() => (window.__flipbook3d!.app.interchange.lastError = null));
      await choose(kind, files);
      await page.waitForFunction(() => window.__flipbook3d!.app.interchange.lastError !== null);
      expect(await lastError()).toMatch(message);
      expect((await toasts()).at(-1)).toMatch(message);
      expect(await documentOf(page)).toEqual(before);
    }
    // The messages stand clear of the open dialog's buttons, which they used to cover, and Escape closes it.
    await openDialog();
    expect(await page.locator('.interchange').isVisible()).toBe(true);
    const covered = await page.evaluate(() =>
      [...document.querySelectorAll('.interchange button')].some((b) => {
        const r = b.getBoundingClientRect();
        return [...document.querySelectorAll('.toast')].some((t) => {
          const q = t.getBoundingClientRect();
          return q.left < r.right && q.right > r.left && q.top < r.bottom && q.bottom > r.top;
        });
      }),
    );
    expect(covered).toBe(false);
    await page.click('.interchange h2');
    await page.keyboard.press('Escape');
    expect(await page.locator('.interchange').isHidden()).toBe(true);
    // Error messages stay until dismissed, as a user would.
    await page.evaluate(() => document.querySelectorAll<HTMLButtonElement>('.toast.error .toast-close').forEach((b) => b.click()));
  });

  it('reads a Z-up BVH, as Blender writes it, standing up when told the file\'s axis: as the skeleton and as a flipbook', async () => {
    const { page } = app;
    const before = await documentOf(page);
    const height = (d: ProjectDocument) => {
      const ys = d.scene.skeleton.points.map((p) => p.rest[1]);
      return Math.max(...ys) - Math.min(...ys);
    };
    await openDialog();
    await page.selectOption('.interchange select[name=format]', 'bvh');
    await page.selectOption('.interchange select[name=naming]', 'skeleton');
    await page.selectOption('.interchange select[name=up]', 'Z');
    const [file] = await Promise.all([page.waitForEvent('download'), page.click('.interchange button.primary')]);
    await page.selectOption('.interchange select[name=up]', 'Y');
    const zUp = { name: 'z-up.bvh', buffer: readFileSync(await file.path()) };
    // Read as Y up, the figure lies along the floor.
    await choose('bvh-skeleton', [zUp]);
    await page.waitForFunction(() => window.__flipbook3d!.app.store.undoLabel === 'Import skeleton z-up.bvh');
    expect(height(await documentOf(page))).toBeLessThan(0.5 * height(before));
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
    await page.selectOption('.interchange select[name=importUp]', 'Z');
    await choose('bvh-skeleton', [zUp]);
    await page.waitForFunction(() => window.__flipbook3d!.app.store.undoLabel === 'Import skeleton z-up.bvh');
    expect(height(await documentOf(page))).toBeCloseTo(height(before), 3);
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
    await choose('bvh-flipbook', [zUp]);
    await page.waitForFunction(() => window.__flipbook3d!.app.store.undoLabel === 'Make a flipbook from z-up.bvh');
    const made = await documentOf(page);
    expect(height(made)).toBeCloseTo(height(before), 3);
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
    expect(await documentOf(page)).toEqual(before);
    // The reference motion it made the flipbook from is read again when the axis changes.
    const axis = () => page.evaluate(() => window.__flipbook3d!.app.interchange.reference.motion?.mapping.upAxis);
    expect(await axis()).toBe('Z');
    await page.selectOption('.interchange select[name=importUp]', 'Y');
    expect(await axis()).toBe('Y');
    await page.click('.interchange button:text("Remove")');
    await page.click('.interchange button:text("Close")');
  });

  it("reads Blender's export as Blender writes it and says so, and Position channels: Add to OFFSET reads it doubled: as the skeleton, a reference and a flipbook", async () => {
    const { page } = app;
    const before = await documentOf(page);
    const blender = { name: 'blender.bvh', buffer: readFileSync(new URL('../../core/src/formats/bvh/fixtures/blender-3.4-default-export.bvh', import.meta.url)) };
    const measure = (points: readonly { name: string; rest: readonly number[] }[]) => {
      const at = (name: string) => points.find((p) => p.name === name)!.rest;
      const ys = points.map((p) => p.rest[1]);
      const [hip, knee] = [at('leftHip'), at('leftKnee')];
      return { height: Math.max(...ys) - Math.min(...ys), thigh: Math.hypot(knee[0] - hip[0], knee[1] - hip[1], knee[2] - hip[2]) };
    };
    const lastNotice = () => page.evaluate(() => [...document.querySelectorAll('.toast.info .toast-text')].at(-1)?.textContent);
    const said = "Its position channels were read as replacing the OFFSETs, as Blender writes them (Position channels: Add to OFFSET reads them the other way).";
    const imported = async (kind: string, label: string) => {
      await choose(kind, [blender]);
      await page.waitForFunction((l) => window.__flipbook3d!.app.store.undoLabel === l, label);
      return measure((await documentOf(page)).scene.skeleton.points);
    };
    await openDialog();
    await page.selectOption('.interchange select[name=importUp]', 'Z');
    // Guessed: Blender's way, the CMU figure's 1.499 m (its thigh the LeftLeg OFFSET, 7.158 file units at 0.0622 m).
    const guessed = await imported('bvh-skeleton', 'Import skeleton blender.bvh');
    expect(guessed.height).toBeCloseTo(1.4989, 3);
    expect(guessed.thigh).toBeCloseTo(0.4451, 3);
    expect(await lastNotice()).toContain(`(cgspeed-motionbuilder rig). ${said}`);
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
    // Added, every bone with position channels comes out twice its length.
    await page.selectOption('.interchange select[name=importPositions]', 'add');
    const added = await imported('bvh-skeleton', 'Import skeleton blender.bvh');
    expect(added.thigh).toBeCloseTo(2 * guessed.thigh, 6);
    expect(added.height).toBeCloseTo(2.6624, 3);
    expect(await lastNotice()).not.toContain('position channels');
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());

    // As a flipbook: the reference it is made from is read by adding too, and so are the drawings.
    const reference = () => page.evaluate(() => {
      const m = window.__flipbook3d!.app.interchange.reference.motion!;
      return { replaced: m.clip.restatesOffsets, points: m.skeleton.joints.map((j) => ({ name: j.name, rest: j.rest })) };
    });
    expect((await imported('bvh-flipbook', 'Make a flipbook from blender.bvh')).thigh).toBeCloseTo(added.thigh, 6);
    expect(await reference()).toMatchObject({ replaced: false });
    expect(measure((await reference()).points).thigh).toBeCloseTo(added.thigh, 6);
    expect(await lastNotice()).toMatch(/^Made \d+ drawings? from blender\.bvh\. Undo brings/);
    // Choosing the guess again reads the loaded reference again, and its flipbook follows.
    await page.selectOption('.interchange select[name=importPositions]', 'auto');
    expect(await reference()).toMatchObject({ replaced: true });
    expect(measure((await reference()).points).thigh).toBeCloseTo(guessed.thigh, 6);
    expect(await page.textContent('.interchange .muted')).toContain("19 points, its position channels replacing the OFFSETs (Blender).");
    await page.click('.interchange button:text("Make a flipbook from it")');
    await page.waitForFunction((s) => !!document.querySelector('.toast.info:last-child .toast-text')?.textContent?.includes(s), said);
    const remade = measure((await documentOf(page)).scene.skeleton.points);
    expect(remade.thigh).toBeCloseTo(guessed.thigh, 6);
    expect(await lastNotice()).toMatch(/^Made \d+ drawings? from blender\.bvh\. Its position channels were read as replacing the OFFSETs, as Blender writes them \(Position channels: Add to OFFSET reads them the other way\)\. Undo brings back the previous drawings\.$/);
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
    expect(await documentOf(page)).toEqual(before);
    await page.selectOption('.interchange select[name=importUp]', 'Y');
    await page.click('.interchange button:text("Remove")');
    await page.click('.interchange button:text("Close")');
  });

  it('shows a BVH as a reference motion: a ghost in the 3D views and on the sheet, then makes a flipbook from it', async () => {
    const { page } = app;
    await choose('bvh-reference', [{ name: 'jump.bvh', buffer: jumpBvh }]);
    await page.waitForFunction(() => window.__flipbook3d!.app.interchange.reference.motion !== null);
    const shown = await page.evaluate(() => {
      const a = window.__flipbook3d!.app;
      const r = a.interchange.reference;
      const img = a.interchange.ghostImage(a.store.document, 3) as HTMLCanvasElement | null;
      // Some pixel of the ghost is orange: drawn through the drawing camera onto the sheet's picture.
      const data = img?.getContext('2d')?.getImageData(0, 0, img.width, img.height).data;
      let orange = 0;
      if (data) for (let i = 0; i < data.length; i += 4) if (data[i + 3] > 0 && data[i] > 200 && data[i + 2] < 120) orange++;
      return { visible: r.group.visible, inScene: a.build.content.scene.children.includes(r.group), width: img?.width, orange, capture: r.captureFrame(a.store.document, 3) };
    });
    // Drawing 3 starts at screen frame 6 (on twos): 6/24 s into the 120 fps capture.
    expect(shown).toMatchObject({ visible: true, inScene: true, width: demo.scene.camera.width, capture: 30 });
    expect(shown.orange).toBeGreaterThan(100);
    // A file whose Frame Time is wrong: the real capture rate, typed in, retimes the ghost.
    await openDialog();
    await page.fill('.interchange input[name=ghostFps]', '60');
    await page.press('.interchange input[name=ghostFps]', 'Enter');
    expect(await page.evaluate(() => window.__flipbook3d!.app.interchange.reference.captureFrame(window.__flipbook3d!.app.store.document, 3))).toBe(15);
    await page.fill('.interchange input[name=ghostFps]', '120');
    await page.press('.interchange input[name=ghostFps]', 'Enter');

    const before = await documentOf(page);
    await openDialog();
    await page.click('.interchange button:text("Make a flipbook from it")');
    await page.waitForFunction(() => window.__flipbook3d!.app.store.undoLabel === 'Make a flipbook from jump.bvh');
    const made = await documentOf(page);
    // 24 fps from the 120 fps capture: every 5th frame, the whole clip.
    const frames = Number(/^Frames:\s*(\d+)/m.exec(jumpBvh.toString('utf8'))![1]);
    expect(made.frames.length).toBe(Math.ceil(frames / 5));
    expect(made.scene.camera).toEqual(before.scene.camera);
    expect(made.frames[10].layers.clean.strokes.length).toBeGreaterThan(5);
    const motion = sceneMotion(made as ProjectDocument);
    expect(motion.ok && motion.value.filled).toEqual([]);
    await page.evaluate(() => window.__flipbook3d!.app.store.undo());
    expect(await documentOf(page)).toEqual(before);
    await page.click('.interchange button:text("Close")');
  });

  it('imports a folder of OpenPose keypoints as frames whose poses hold the points as targets', async () => {
    const { page } = app;
    await reopenDemo();
    await openDialog();
    await page.fill('.interchange input[name=imageWidth]', '640');
    await page.fill('.interchange input[name=imageHeight]', '480');
    await app.page.setInputFiles('input[data-import="keypoints-folder"]', fileURLToPath(keypointDir));
    await page.waitForFunction(() => window.__flipbook3d!.app.store.undoLabel === 'Import keypoints');
    const doc = await documentOf(page);
    expect(doc.frames).toHaveLength(3);
    expect([doc.scene.camera.width, doc.scene.camera.height]).toEqual([640, 480]);
    expect(doc.scene.skeleton.points).toHaveLength(19);
    const first = doc.scene.poses[doc.frames[0].id];
    expect(Object.keys(first.targets).length).toBeGreaterThan(5);
    expect(first.positions).toEqual({});
    expect(await lastError()).toBeNull();
  });

  it('lifts keypoints onto the project’s own skeleton through an edited mapping file, and refuses a mapping naming no keypoint', async () => {
    const { page } = app;
    await reopenDemo();
    await openDialog();
    const mapping = { hips: [{ from: ['RHip', 'LHip'] }], neck: [{ from: ['Neck'] }], head: [{ from: ['Nose'] }] };
    await choose('keypoint-mapping', [{ name: 'mine.json', buffer: Buffer.from(JSON.stringify(mapping)) }]);
    await page.waitForFunction(() => window.__flipbook3d!.app.interchange.mapping !== null);
    await page.selectOption('.interchange select[name=keypointSkeleton]', 'project');
    const before = await documentOf(page);
    await app.page.setInputFiles('input[data-import="keypoints-folder"]', fileURLToPath(keypointDir));
    await page.waitForFunction(() => window.__flipbook3d!.app.store.undoLabel === 'Import keypoints');
    const doc = await documentOf(page);
    expect(doc.scene.skeleton.points.map((p) => [p.name, p.rest])).toEqual(before.scene.skeleton.points.map((p) => [p.name, p.rest]));
    const named = (frame: number) => {
      const t = doc.scene.poses[doc.frames[frame].id].targets;
      return Object.keys(t).map((id) => doc.scene.skeleton.points.find((p) => p.id === id)!.name).sort();
    };
    expect(named(0)).toEqual(['head', 'hips', 'neck']);

    await reopenDemo();
    const kept = await documentOf(page);
    await page.evaluate(() => (window.__flipbook3d!.app.interchange.lastError = null));
    await choose('keypoint-mapping', [{ name: 'typo.json', buffer: Buffer.from(JSON.stringify({ hips: [{ from: ['MidHipp'] }] })) }]);
    await page.waitForFunction(() => window.__flipbook3d!.app.interchange.mapping?.name === 'typo.json');
    await app.page.setInputFiles('input[data-import="keypoints-folder"]', fileURLToPath(keypointDir));
    await page.waitForFunction(() => window.__flipbook3d!.app.interchange.lastError !== null);
    expect(await lastError()).toMatch(/^Could not import 3 keypoint files: mapping\.hips.*MidHipp.* Your current work is unchanged\.$/);
    expect(await documentOf(page)).toEqual(kept);
  });
});
