/// <reference types="node" />
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { listMocapClips, readMocapClip } from '../../test-support/mocapClips.ts';
import { closedQuad } from '../../test-support/skeletonFixtures.ts';
import { bvhFramePositions } from '../../src/formats/bvh/bvhForwardKinematics.ts';
import { bvhSkeletonPositions, bvhToSkeleton } from '../../src/formats/bvh/bvhToSkeleton.ts';
import { bvhToScene } from '../../src/formats/bvh/bvhToScene.ts';
import { sceneMotion } from '../../src/document/sceneMotion.ts';
import { fromBvhAxes } from '../../src/formats/bvh/bvhUpAxis.ts';
import { parseBvh } from '../../src/formats/bvh/parseBvh.ts';
import { writeBvh } from '../../src/formats/bvh/writeBvh.ts';
import { figureHeight } from '../../src/formats/checkMotion.ts';
import type { JointNaming } from '../../src/formats/jointNames.ts';
import { writeGlb } from '../../src/formats/gltf/writeGltf.ts';
import { length, type WorldPoint } from '../../src/math/vec3.ts';
import type { Skeleton } from '../../src/skeleton/skeleton.ts';

/**
 * Blender as a third reader of our BVH and glTF. Needs the Debian packages `blender` and
 * `python3-numpy`; without a `blender` on PATH the tests are skipped, saying so.
 */
const hasBlender = spawnSync('blender', ['-b', '--factory-startup', '--version'], { encoding: 'utf8' }).status === 0;
if (!hasBlender) console.warn('blenderImport.test.ts: SKIPPED — no `blender` on PATH (apt-get install -y blender python3-numpy)');

const script = join(dirname(fileURLToPath(import.meta.url)), 'blenderImport.py');
const exportScript = join(dirname(fileURLToPath(import.meta.url)), 'blenderExport.py');
const rigsScript = join(dirname(fileURLToPath(import.meta.url)), 'blenderRigs.py');
const work = mkdtempSync(join(tmpdir(), 'flipbook3d-blender-'));
afterAll(() => rmSync(work, { recursive: true, force: true }));

/** Blender's world is Z-up: its importers map file (x, y, z) to (x, −z, y). */
const toBlender = (p: WorldPoint): WorldPoint => [p[0], -p[2], p[1]];

function runBlender(name: string, skeleton: Skeleton, frames: WorldPoint[][], fps: number, naming: JointNaming = 'skeleton') {
  const bvh = writeBvh(skeleton, { frames, fps }, { decimals: 7, naming });
  const glb = writeGlb(skeleton, { frames, fps }, { naming });
  const job = { bvh: join(work, `${name}.bvh`), gltf: join(work, `${name}.glb`), fps, frames: frames.length };
  writeFileSync(job.bvh, bvh.text);
  writeFileSync(job.gltf, glb.bytes);
  writeFileSync(join(work, `${name}.json`), JSON.stringify(job));
  execFileSync(
    'blender',
    ['-b', '--factory-startup', '--python-exit-code', '2', '--python', script, '--', join(work, `${name}.json`), join(work, `${name}.out.json`)],
    { stdio: 'pipe', timeout: 120_000 },
  );
  const read = JSON.parse(readFileSync(join(work, `${name}.out.json`), 'utf8')) as Record<'bvh' | 'gltf', Record<string, WorldPoint[]>>;
  return { read, bvhNames: bvh.jointNames, gltfNames: glb.jointNames, stretched: bvh.stretchedJoints };
}

function worstError(names: string[], frames: WorldPoint[][], bones: Record<string, WorldPoint[]>): number {
  let worst = 0;
  names.forEach((name, j) => {
    const got = bones[name];
    if (!got) throw new Error(`Blender has no bone "${name}" (has ${Object.keys(bones).slice(0, 8).join(', ')}…)`);
    expect(got.length).toBe(frames.length);
    frames.forEach((pos, f) => {
      const e = toBlender(pos[j]);
      worst = Math.max(worst, Math.hypot(got[f][0] - e[0], got[f][1] - e[1], got[f][2] - e[2]));
    });
  });
  return worst;
}

describe.skipIf(!hasBlender)('Blender 3.4 imports our BVH and glTF with the same joint positions', () => {
  it('on a real walk clip (bvhToSkeleton, every point, every 4th frame), to 1e-4 of the figure height', () => {
    const info = listMocapClips().find((c) => c.file === 'TMoCo__InverseKinematics/cmu_02_01_walk.bvh')!;
    const parsed = parseBvh(readMocapClip(info));
    if (!parsed.ok) throw new Error(parsed.error);
    const made = bvhToSkeleton(parsed.clip);
    if (!made.ok) throw new Error(made.error);
    const frames: WorldPoint[][] = [];
    for (let f = 0; f < parsed.clip.frameCount; f += 4) frames.push(bvhSkeletonPositions(parsed.clip, made.mapping, f));
    const { read, bvhNames, gltfNames } = runBlender('walk', made.skeleton, frames, info.trueFps / 4);
    const tol = 1e-4 * figureHeight(made.skeleton);
    expect(worstError(bvhNames, frames, read.bvh)).toBeLessThan(tol);
    expect(worstError(gltfNames, frames, read.gltf)).toBeLessThan(tol);
  });

  it('on an iClone clip as the Mixamo-named biped, whose skipped collar bones make segments stretch', () => {
    const info = listMocapClips().find((c) => c.file === 'DragonForgedTheArtist__IClone-CMU-Mocap/cmu_02_05_punch_strike_cc.bvh')!;
    const parsed = parseBvh(readMocapClip(info));
    if (!parsed.ok) throw new Error(parsed.error);
    const made = bvhToSkeleton(parsed.clip, { majorLimbs: true });
    if (!made.ok) throw new Error(made.error);
    const frames: WorldPoint[][] = [];
    for (let f = 0; f < parsed.clip.frameCount; f += 6) frames.push(bvhSkeletonPositions(parsed.clip, made.mapping, f));
    const { read, bvhNames, gltfNames, stretched } = runBlender('punch', made.skeleton, frames, info.trueFps / 6, 'mixamo');
    expect(stretched.length).toBeGreaterThan(0);
    const tol = 1e-4 * figureHeight(made.skeleton);
    expect(worstError(bvhNames, frames, read.bvh)).toBeLessThan(tol);
    expect(worstError(gltfNames, frames, read.gltf)).toBeLessThan(tol);
  });

  it('on a closed quad exported with one segment broken', () => {
    const s = closedQuad();
    const frames = [0, 1, 2].map((k) => s.joints.map((j): WorldPoint => [j.rest[0] * Math.cos(k) - j.rest[2] * Math.sin(k), j.rest[1] + k, j.rest[0] * Math.sin(k) + j.rest[2] * Math.cos(k)]));
    const { read } = runBlender('quad', s, frames, 24);
    expect(worstError(['a', 'b', 'c', 'd'], frames, read.bvh)).toBeLessThan(1e-4);
    expect(worstError(['a', 'b', 'c', 'd'], frames, read.gltf)).toBeLessThan(1e-4);
  });
});

describe.skipIf(!hasBlender)('Flipbook3D reads Blender 3.4’s default BVH export as the clip it came from', () => {
  it('on a real walk clip: every joint in every frame to 1e-5 of the figure’s size, so every bone its length', () => {
    const info = listMocapClips().find((c) => c.file === 'TMoCo__InverseKinematics/cmu_02_01_walk.bvh')!;
    const original = parseBvh(readMocapClip(info));
    if (!original.ok) throw new Error(original.error);
    const out = join(work, 'walk-default-export.bvh');
    execFileSync('blender', ['-b', '--factory-startup', '--python-exit-code', '2', '--python', exportScript, '--', info.path, out], { stdio: 'pipe', timeout: 120_000 });
    const exported = parseBvh(readFileSync(out, 'utf8'));
    if (!exported.ok) throw new Error(exported.error);
    // Blender's default: position channels on every bone not connected to its parent, restating the OFFSET.
    expect(exported.clip.restatesOffsets).toBe(true);
    expect(exported.clip.joints.filter((j) => j.parent >= 0 && j.channels.includes('Xposition')).length).toBeGreaterThan(10);
    expect(exported.clip.joints.map((j) => j.name)).toEqual(original.clip.joints.map((j) => j.name));
    // Blender writes its own Z-up space, and one frame more than the clip's (the last again).
    expect(exported.clip.frameCount).toBeGreaterThanOrEqual(original.clip.frameCount);
    let worst = 0;
    let size = 0;
    for (let f = 0; f < original.clip.frameCount; f++) {
      const ours = bvhFramePositions(exported.clip, f);
      const theirs = bvhFramePositions(original.clip, f);
      original.clip.joints.forEach((joint, j) => {
        // Blender gives an End Site of OFFSET 0 0 0 a length of its own (0.1 here): not the clip's.
        if (joint.endSite && length(joint.offset) === 0) return;
        const p = fromBvhAxes([ours[j * 3], ours[j * 3 + 1], ours[j * 3 + 2]], 'Z');
        size = Math.max(size, Math.hypot(theirs[j * 3], theirs[j * 3 + 1], theirs[j * 3 + 2]));
        worst = Math.max(worst, Math.hypot(p[0] - theirs[j * 3], p[1] - theirs[j * 3 + 1], p[2] - theirs[j * 3 + 2]));
      });
    }
    expect(worst / size).toBeLessThan(1e-5);
    // The skeleton from-bvh makes, in file units: the same height and bone lengths.
    const lengths = (clip: typeof original.clip, upAxis: 'Y' | 'Z') => {
      const made = bvhToSkeleton(clip, { majorLimbs: true, metresPerUnit: 1, upAxis });
      if (!made.ok) throw new Error(made.error);
      return { height: made.mapping.figureHeight, segments: made.skeleton.segments.map((s) => s.length) };
    };
    const a = lengths(exported.clip, 'Z');
    const b = lengths(original.clip, 'Y');
    expect(a.height).toBeCloseTo(b.height, 4);
    a.segments.forEach((l, i) => expect(l).toBeCloseTo(b.segments[i], 4));
  });
});

describe.skipIf(!hasBlender)('Flipbook3D reads Blender 3.4’s default BVH export of rigs unlike the CMU clips as Blender poses them', () => {
  // Made once: blenderRigs.py says what each rig is.
  let rigsMade = false;
  const rig = (name: string) => {
    if (!rigsMade) execFileSync('blender', ['-b', '--factory-startup', '--python-exit-code', '2', '--python', rigsScript, '--', work], { stdio: 'pipe', timeout: 120_000 });
    rigsMade = true;
    const posed = JSON.parse(readFileSync(join(work, `${name}.json`), 'utf8')) as { frames: Record<string, { head: WorldPoint; tail: WorldPoint }>[] };
    return { text: readFileSync(join(work, `${name}.bvh`), 'utf8'), posed };
  };

  it.each([
    // Only the root has position channels: read by adding, the figure floated its rest height (1 m).
    ['connected'],
    // The hips' channels walk 2 m over a root bone on the floor: read by adding, the hips stood 2 m up.
    ['root-walks-hips'],
    // A bone whose head sits on the hips' head gets channels holding 0: from-bvh refused the file.
    ['twist-bone'],
  ])('%s: every point of every frame to 1e-5 m, through from-bvh’s scene', (name) => {
    const { text, posed } = rig(name);
    const made = bvhToScene(text, { upAxis: 'Z', names: 'bvh', metresPerUnit: 1, step: 1, skeleton: 'full' });
    if (!made.ok) throw new Error(made.error);
    const motion = sceneMotion(made.value.document);
    if (!motion.ok) throw new Error(motion.error);
    const { skeleton, frames } = motion.value;
    expect(frames.length).toBe(posed.frames.length);
    let worst = 0;
    let compared = 0;
    frames.forEach((points, f) => {
      skeleton.joints.forEach((joint, j) => {
        // An End Site is named after its bone and stands at the bone's tail.
        const end = joint.name.endsWith('_End');
        const bone = posed.frames[f][end ? joint.name.slice(0, -'_End'.length) : joint.name];
        if (!bone) return;
        const want = fromBvhAxes(end ? bone.tail : bone.head, 'Z');
        worst = Math.max(worst, Math.hypot(points[j][0] - want[0], points[j][1] - want[1], points[j][2] - want[2]));
        compared++;
      });
    });
    expect(compared).toBeGreaterThan(10 * frames.length);
    expect(worst).toBeLessThan(1e-5);
  });
});
