import { describe, expect, it } from 'vitest';
import { liftSpecInputText } from '../../../test-support/liftSpecExample.ts';
import { listMocapClips } from '../../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth } from '../../../test-support/mocapDrawings.ts';
import { mocapLiftText } from '../../../test-support/mocapLift.ts';
import { cameraFrame, projectPoint, type Camera } from '../../camera/camera.ts';
import { distance, type PixelPoint } from '../../math/vec3.ts';
import type { LiftMode } from '../../sequence/solveSequence.ts';
import { readFileSync } from 'node:fs';
import { MAX_MOTION_FRAMES } from '../../document/sceneMotion.ts';
import { liftToPose3d, readLiftInput } from './liftToPose3d.ts';
import { parseLift } from './parseLift.ts';
import { parsePose3d, pose3dFrames, type Pose3dFrame } from './parsePose3d.ts';

const spec = liftSpecInputText();
const input = (() => {
  const r = parseLift(spec);
  if (!r.ok) throw new Error(r.error);
  return r.value;
})();

/** Runs the lift and reads its output back with the independent reader. */
function lift(text: string, mode?: LiftMode): Pose3dFrame[] {
  const r = liftToPose3d(text, { mode });
  if (!r.ok) throw new Error(r.error);
  const read = parsePose3d([...r.value.chunks].join(''));
  if (!read.ok) throw new Error(read.error);
  const frames = pose3dFrames(read.value, input.skeleton);
  if (!frames.ok) throw new Error(frames.error);
  return frames.value;
}

const rms = (camera: Camera, frame: Pose3dFrame, targets: (PixelPoint | undefined)[]) => {
  const cam = cameraFrame(camera);
  let sum = 0;
  let n = 0;
  targets.forEach((t, j) => {
    if (!t) return;
    const p = projectPoint(cam, frame.pose.positions[j])!;
    sum += (p[0] - t[0]) ** 2 + (p[1] - t[1]) ** 2;
    n++;
  });
  return Math.sqrt(sum / n);
};

describe.each(['greedy', 'refine', 'auto'] as const)('liftToPose3d on the spec example in %s mode', (mode) => {
  const frames = lift(spec, mode);

  it('writes one valid pose3d/1 frame per input frame', () => {
    expect(frames).toHaveLength(2);
  });

  it('keeps every segment at its rest length and reports no strain', () => {
    for (const f of frames) {
      expect(f.strained).toEqual([]);
      for (const seg of input.skeleton.segments) {
        const l = distance(f.pose.positions[seg.a], f.pose.positions[seg.b]);
        expect(Math.abs(l - seg.length)).toBeLessThanOrEqual(1e-9 * seg.length);
      }
    }
  });

  it('keeps the hips on their lock plane z = 0 and at their pin in frame 1', () => {
    expect(Math.abs(frames[0].pose.positions[0][2])).toBeLessThanOrEqual(1e-12);
    const hips = frames[1].pose.positions[0];
    expect(distance(hips, [0.1, 1.02, 0])).toBeLessThanOrEqual(1e-12);
  });

  it('reports residualPx as the RMS pixel distance of the written joints from the drawing', () => {
    frames.forEach((f, i) => {
      expect(Math.abs(f.residualPx - rms(input.camera, f, input.frames[i].targets))).toBeLessThanOrEqual(1e-9 * (1 + f.residualPx));
    });
  });
});

describe('liftToPose3d', () => {
  // Greedy only: the example draws knee-ankle longer than the limb, so the global solve lays it in
  // the tangent case, where toward and away are the same pose and either label is right.
  it('honours the explicit flip of knee>ankle in frame 1 in greedy mode', () => {
    expect(lift(spec, 'greedy')[1].pose.flips[1]).toBe('toward');
  });

  it('uses the mode from the file, auto by default, and an override over both', () => {
    const greedyFile = JSON.stringify({ ...JSON.parse(spec), options: { mode: 'greedy' } });
    const mode = (text: string, override?: LiftMode) => {
      const r = liftToPose3d(text, { mode: override });
      return r.ok ? r.value.mode : r.error;
    };
    expect(mode(spec)).toBe('auto');
    expect(mode(greedyFile)).toBe('greedy');
    expect(mode(greedyFile, 'refine')).toBe('refine');
    expect(lift(greedyFile, 'refine')).toEqual(lift(spec, 'refine'));
  });

  it('never ends refine with a larger residual than greedy', () => {
    const greedy = lift(spec, 'greedy');
    const refine = lift(spec, 'refine');
    refine.forEach((f, i) => expect(f.residualPx).toBeLessThanOrEqual(greedy[i].residualPx + 1e-9));
  });

  it('reports progress up to the last frame', () => {
    const calls: [number, number][] = [];
    liftToPose3d(spec, { onProgress: (done, total) => calls.push([done, total]) });
    expect(calls[calls.length - 1]).toEqual([2, 2]);
  });

  it('passes a bad input through as the message naming the field', () => {
    expect(liftToPose3d(spec.replace('"ankle": [960, 860]', '"ankle": [960]'))).toEqual({
      ok: false,
      error: 'frames[0].points.ankle: expected [u, v], got an array of 1',
    });
  });

  it('lists the automatic choices worth a look in auto mode, frame by frame and riskiest first, and none in the frame modes', () => {
    // A jog drawn with 5% limb noise: the solve is unsure of several limbs that matter (6; 11 or
    // more before lift compared drawings with the shipped exemplars, which hold this very clip).
    const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('cmu_02_03_run_jog_makehuman.bvh'))!, 30, 400, { biped: true });
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'orthographic')!;
    const text = mocapLiftText(truth, drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 1), camera);
    const auto = liftToPose3d(text, { mode: 'auto' });
    if (!auto.ok) throw new Error(auto.error);
    const checks = auto.value.flipsToCheck;
    expect(checks.length).toBeGreaterThan(3);
    const keys = new Set(truth.skeleton.segments.map((sg) => `${truth.skeleton.joints[sg.a].name}>${truth.skeleton.joints[sg.b].name}`));
    checks.forEach((c, i) => {
      expect(keys.has(c.segment)).toBe(true);
      expect(c.confidence).toBeLessThan(0.5);
      expect(c.risk).toBeGreaterThan(0);
      const next = checks[i + 1];
      if (next) expect(next.frame > c.frame || (next.frame === c.frame && next.risk <= c.risk)).toBe(true);
    });
    for (const mode of ['greedy', 'refine'] as const) {
      const r = liftToPose3d(text, { mode });
      expect(r.ok && r.value.flipsToCheck).toEqual([]);
    }
    // The same drawings with frames 5–14 held at frame 5's: the hold's choices are listed once, at
    // its first frame, with its last (each was listed in all 10 frames).
    const drawn = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 1);
    const held = liftToPose3d(mocapLiftText(truth, drawn.map((f, t) => (t > 5 && t < 15 ? drawn[5] : f)), camera), { mode: 'auto' });
    if (!held.ok) throw new Error(held.error);
    const inHold = held.value.flipsToCheck.filter((c) => c.frame >= 5 && c.frame < 15);
    expect(inHold.length).toBeGreaterThan(0);
    expect(inHold.every((c) => c.frame === 5 && c.heldThrough === 14)).toBe(true);
    expect(held.value.flipsToCheck.filter((c) => c.frame < 5 || c.frame >= 15).every((c) => c.heldThrough === undefined)).toBe(true);
  });

  it('summarises, per joint, the frames where a part had no anchor', () => {
    // Part a-b-c has no lock or pin and moves every frame after the first; part x-y is locked.
    const doc = {
      format: 'flipbook3d.lift/1',
      camera: { projection: 'orthographic', position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], viewHeight: 2, width: 200, height: 200 },
      skeleton: {
        joints: [
          { name: 'a', rest: [0, 0, 0] },
          { name: 'b', rest: [0.5, 0, 0] },
          { name: 'c', rest: [1, 0, 0] },
          { name: 'x', rest: [0, 1, 0], lock: { point: [0, 0, 0], normal: [0, 0, 1] } },
          { name: 'y', rest: [0, 0.5, 0] },
        ],
        segments: [['a', 'b'], ['b', 'c'], ['x', 'y']],
      },
      frames: [0, 1, 2, 3].map((f) => ({ points: { a: [100 + f, 100], b: [140 + f, 100], c: [180 + f, 100], x: [100, f], y: [100, 50] } })),
    };
    for (const mode of ['greedy', 'refine'] as const) {
      const r = liftToPose3d(JSON.stringify(doc), { mode });
      expect(r.ok && r.value.depthKept).toEqual([{ joint: 'b', frames: 3, firstFrame: 1 }]);
    }
  });
});

describe('readLiftInput frame limit', () => {
  const withFrames = (frames: unknown[]) => JSON.stringify({ ...JSON.parse(spec), frames });
  const blank = { points: {} };

  it('takes maxFrames frames and refuses one more, naming the count and the limit', () => {
    expect(readLiftInput(withFrames([blank, blank, blank]), { maxFrames: 3 })).toMatchObject({ ok: true });
    expect(readLiftInput(withFrames([blank, blank, blank, blank]), { maxFrames: 3 })).toEqual({ ok: false, error: 'frames: 4 frames, more than the limit of 3', frameCount: 4 });
    expect(liftToPose3d(spec, { maxFrames: 1 })).toEqual({ ok: false, error: 'frames: 2 frames, more than the limit of 1' });
  });

  it('refuses one frame past MAX_MOTION_FRAMES by default, counting before it checks any frame', () => {
    // The first frame is malformed: what is refused is the count, before any frame is read.
    const text = withFrames([{ points: 5 }, ...Array.from({ length: MAX_MOTION_FRAMES }, () => blank)]);
    expect(readLiftInput(text)).toEqual({ ok: false, error: `frames: ${MAX_MOTION_FRAMES + 1} frames, more than the limit of ${MAX_MOTION_FRAMES}`, frameCount: MAX_MOTION_FRAMES + 1 });
  });

  it("counts a project's drawings", () => {
    const project = readFileSync(new URL('../../../../../examples/jump.flipbook3d', import.meta.url), 'utf8');
    const drawings = (JSON.parse(project) as { frames: unknown[] }).frames.length;
    expect(readLiftInput(project, { maxFrames: drawings })).toMatchObject({ ok: true });
    expect(readLiftInput(project, { maxFrames: drawings - 1 })).toEqual({ ok: false, error: `frames: ${drawings} drawings, more than the limit of ${drawings - 1}`, frameCount: drawings });
  });
});
