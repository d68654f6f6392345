/// <reference types="node" />
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../../test-support/closeTo.ts';
import type { PixelPoint } from '../../math/vec3.ts';
import { BIPED_JOINTS } from '../bvh/bipedJoints.ts';
import { importKeypoints, type KeypointFile, type KeypointImport, type KeypointFormat } from './importKeypoints.ts';
import { naturalCompare } from './naturalCompare.ts';

const here = join(dirname(fileURLToPath(import.meta.url)), 'fixtures');
const fixture = (name: string): KeypointFile => ({ name, text: readFileSync(join(here, name), 'utf8') });
const folder = (dir: string): KeypointFile[] =>
  readdirSync(join(here, dir)).map((name) => ({ name, text: readFileSync(join(here, dir, name), 'utf8') }));

function ok(r: ReturnType<typeof importKeypoints>): KeypointImport {
  if (!r.ok) throw new Error(r.error);
  return r.value;
}
/** Points of one frame by joint name, missing ones as null. */
const byName = (imp: KeypointImport, frame: number): Record<string, PixelPoint | null> =>
  Object.fromEntries(imp.joints.map((j, k) => [j, imp.frames[frame].points[k]]));
const expectPoint = (got: PixelPoint | null | undefined, want: PixelPoint, label: string) => {
  expect(got, label).not.toBeNull();
  expectVecClose(got!, want, 1e-9, label);
};

describe('importKeypoints', () => {
  it('reads an OpenPose BODY_25 frame onto the biped: mid-hip, blended spine and neck, confidence threshold, toe fallback', () => {
    const imp = ok(importKeypoints([fixture('openpose_body25_000000000000_keypoints.json')], 'openpose'));
    expect(imp.layout).toBe('openpose-body25');
    expect(imp.joints).toEqual(BIPED_JOINTS);
    const p = byName(imp, 0);
    expectPoint(p.hips, [320, 270], 'hips = MidHip');
    expectPoint(p.spine, [320, 230], 'spine = a third of the way from the hips to the shoulders');
    expectPoint(p.chest, [320, 150], 'chest = mid shoulders');
    // LEar is (0, 0, 0) — undetected — so the neck and head fall back to the right ear alone.
    expectPoint(p.neck, [312, 124], 'neck = halfway from mid shoulders to the right ear');
    expectPoint(p.head, [304, 98], 'head = right ear');
    expect(p.leftWrist, 'confidence 0.2 < 0.3').toBeNull();
    expectPoint(p.leftToe, [355, 444], 'left toe = mid big/small toe');
    expectPoint(p.rightToe, [290, 445], 'right small toe unsure, so the big toe');
    expect(imp.imageSizeEstimated).toBe(true);
    // The smallest size holding every kept point (the unsure wrist at x = 375 is not kept).
    expect(imp.imageSize).toEqual({ width: 370, height: 445 });
    // A lower threshold keeps the unsure wrist.
    expectPoint(byName(ok(importKeypoints([fixture('openpose_body25_000000000000_keypoints.json')], 'openpose', { threshold: 0.1 })), 0).leftWrist, [375, 260], 'wrist');
  });

  it('reads a folder of OpenPose COCO-18 files in natural frame order, a frame with nobody as all-missing', () => {
    const imp = ok(importKeypoints(folder('openpose_coco18'), 'openpose', { imageSize: { width: 640, height: 360 } }));
    expect(imp.layout).toBe('openpose-coco18');
    expect(imp.frames.map((f) => f.source)).toEqual(['walk_1_keypoints.json', 'walk_2_keypoints.json', 'walk_10_keypoints.json']);
    expect(imp.frames[1].points.every((p) => p === null)).toBe(true);
    expectPoint(byName(imp, 0).hips, [100, 100], 'hips = mid of the hips (COCO-18 has no mid-hip)');
    expectPoint(byName(imp, 2).chest, [102, 60], 'chest = mid shoulders');
    expect(byName(imp, 2).leftAnkle).toBeNull();
    expect(byName(imp, 0).leftToe, 'COCO-18 has no toes').toBeUndefined();
    expect(imp.imageSize).toEqual({ width: 640, height: 360 });
  });

  it('reads COCO results: one frame per image in id order, the best-scoring person, other categories ignored', () => {
    const imp = ok(importKeypoints([fixture('coco_person_keypoints_results.json')], 'coco'));
    expect(imp.frames.map((f) => f.source)).toEqual(['3', '12']);
    const p = byName(imp, 1);
    expectPoint(p.hips, [200, 160], 'hips');
    expectPoint(p.spine, [200, 400 / 3], 'spine');
    expectPoint(p.neck, [200, 64], 'neck');
    expectPoint(p.head, [200, 48], 'head');
    expect(p.rightWrist).toBeNull();
    expect(byName(imp, 0).rightAnkle, 'visibility 0 in image 3').toBeNull();
    expectPoint(byName(imp, 0).leftShoulder, [80, 80], 'image 3 is the person, not the category-2 detection');
  });

  it('reads MediaPipe landmarks scaled by the image size, in every JSON shape its APIs dump', () => {
    const file = fixture('mediapipe_pose_landmarks.json');
    const landmarks = JSON.parse(file.text) as unknown[];
    const size = { width: 640, height: 480 };
    const check = (imp: KeypointImport, frame: number) => {
      const p = byName(imp, frame);
      expectPoint(p.leftShoulder, [0.44 * 640, 0.3 * 480], 'left shoulder');
      expectPoint(p.head, [0.46 * 640, 0.2 * 480], 'head = left ear (right ear hidden)');
      expectPoint(p.neck, [0.48 * 640, 0.25 * 480], 'neck');
      expectPoint(p.leftToe, [0.48 * 640, 0.89 * 480], 'toe = foot index');
      expect(p.rightWrist).toBeNull();
    };
    check(ok(importKeypoints([file], 'mediapipe', { imageSize: size })), 0);
    const shapes = [
      { pose_landmarks: { landmark: landmarks } },
      { landmarks: [landmarks] },
      { frames: [{ landmarks: [] }, { poseLandmarks: landmarks }] },
    ];
    for (const shape of shapes) {
      const imp = ok(importKeypoints([{ name: 'm.json', text: JSON.stringify(shape) }], 'mediapipe', { imageSize: size }));
      check(imp, imp.frames.length - 1);
      expect(imp.imageSizeEstimated).toBe(false);
    }
    const many = ok(importKeypoints([{ name: 'm.json', text: JSON.stringify(shapes[2]) }], 'mediapipe', { imageSize: size }));
    expect(many.frames.map((f) => f.source)).toEqual(['m.json#0', 'm.json#1']);
    expect(many.frames[0].points.every((p) => p === null)).toBe(true);
  });

  it('maps onto another skeleton with an edited mapping, weights included', () => {
    const mapping = { snout: [{ from: ['Nose'] }], belly: [{ from: ['Neck', 'MidHip'], weights: [1, 3] }] };
    const imp = ok(importKeypoints([fixture('openpose_body25_000000000000_keypoints.json')], 'openpose', { mapping }));
    expect(imp.joints).toEqual(['snout', 'belly']);
    expectVecClose(imp.frames[0].points[1]!, [320, 240], 1e-12);
  });

  it.each([
    [[{ name: 'a.json', text: '{"people": [{"pose_keypoints_2d": [1, 2' }], 'openpose', {}, "a.json: not valid JSON: line 1, column 40: unexpected end of text (expected ',' or ']' after an array element)"],
    [[{ name: 'a.json', text: '{"people": [{"pose_keypoints_2d": [1, 2, "abc"]}]}' }], 'openpose', {}, 'a.json: people[0].pose_keypoints_2d: has 3 numbers, expected 75 (BODY_25) or 54 (COCO-18) — 3 per keypoint'],
    [[{ name: 'a.json', text: `{"people": [{"pose_keypoints_2d": [${'1,'.repeat(53)}"abc"]}]}` }], 'openpose', {}, 'a.json: people[0].pose_keypoints_2d[53]: expected a number, got a string ("abc")'],
    [[{ name: 'a.json', text: '{"people": {}}' }], 'openpose', {}, 'a.json: people: expected an array, got an object'],
    [[{ name: 'a.json', text: '{"people": []}' }], 'openpose', {}, 'no person was detected in any file, so the keypoint layout is unknown'],
    [[{ name: 'a.json', text: '{"people": [{"pose_keypoints_2d": []}]}' }], 'openpose', {}, 'no person was detected in any file, so the keypoint layout is unknown'],
    [[{ name: 'c.json', text: '[{"image_id": 1, "keypoints": [1, 2, 3]}]' }], 'coco', {}, 'c.json: [0].keypoints: has 3 numbers, expected 51 (17 keypoints × x, y, v)'],
    [[{ name: 'c.json', text: '[{"image_id": null, "keypoints": []}]' }], 'coco', {}, 'c.json: [0].image_id: expected a number or a string, got null'],
    [[{ name: 'c.json', text: '{"images": []}' }], 'coco', {}, 'c.json: (top level): expected a list of keypoint results or an object with "annotations", got an object'],
    [[{ name: 'm.json', text: '[]' }], 'mediapipe', {}, 'MediaPipe landmarks are fractions of the image size; give the image size in pixels (imageSize)'],
    [[{ name: 'm.json', text: '[{"x": 0.5}]' }], 'mediapipe', { imageSize: { width: 10, height: 10 } }, 'm.json: (top level): has 1 landmarks, expected 33 (MediaPipe Pose)'],
    [[{ name: 'big.json', text: ' '.repeat(101) }], 'openpose', { maxFileLength: 100 }, 'big.json: 101 characters, more than the limit of 100'],
    [[], 'openpose', {}, 'no files given'],
    [[{ name: 'deep.json', text: '['.repeat(200_000) + ']'.repeat(200_000) }], 'openpose', {}, 'deep.json: (top level): expected an object, got an array of 1'],
    [[{ name: 'inf.json', text: `{"people": [{"pose_keypoints_2d": [1e999${',1'.repeat(74)}]}]}` }], 'openpose', {}, 'inf.json: people[0].pose_keypoints_2d[0]: expected a number, got the number Infinity'],
    [[{ name: 'a.json', text: '{}' }], 'kinect', {}, 'unknown keypoint format "kinect" (expected openpose, coco or mediapipe)'],
  ] as [KeypointFile[], KeypointFormat, object, string][])('refuses bad input with a message naming the place (%#)', (files, format, options, message) => {
    const r = importKeypoints(files, format, options);
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.error).toContain(message);
  });

  it('follows one person through OpenPose frames that list two in changing order, and COCO images with two detections', () => {
    // The subject walks right 10 px a frame; a smaller bystander stands still. Files list them in either order.
    const flat = (x: number, size: number) => Array.from({ length: 18 }, (_, i) => [x + size * 100 * (i % 2), 100 + size * 300 * (i / 17), 0.9]).flat();
    const files = Array.from({ length: 6 }, (_, t) => {
      const people = [{ pose_keypoints_2d: flat(100 + 10 * t, 1) }, { pose_keypoints_2d: flat(600, 0.5) }];
      return { name: `f_${t}_keypoints.json`, text: JSON.stringify({ people: t % 2 ? people.reverse() : people }) };
    });
    const imp = ok(importKeypoints(files, 'openpose'));
    expect(imp.crowded).toBe(6);
    imp.frames.forEach((f, t) => f.points.forEach((p, k) => p && expect(p[0] - imp.frames[0].points[k]![0]).toBeCloseTo(10 * t, 9)));
    const coco = files.flatMap((_, t) => [
      { image_id: t, category_id: 1, score: t % 2 ? 0.9 : 0.5, keypoints: flat(100 + 10 * t, 1).map((v, i) => (i % 3 === 2 ? 2 : v)).slice(0, 51) },
      { image_id: t, category_id: 1, score: t % 2 ? 0.5 : 0.9, keypoints: flat(600, 0.5).map((v, i) => (i % 3 === 2 ? 2 : v)).slice(0, 51) },
    ]);
    const fromCoco = ok(importKeypoints([{ name: 'results.json', text: JSON.stringify(coco) }], 'coco'));
    fromCoco.frames.forEach((f, t) => f.points.forEach((p, k) => p && expect(p[0] - fromCoco.frames[0].points[k]![0]).toBeCloseTo(10 * t, 9)));
    // Keypoints none of which is confident enough leave nobody to lift.
    const faint = files.map((f) => ({ ...f, text: f.text.replace(/0\.9/g, '0.1') }));
    expect(importKeypoints(faint, 'openpose')).toEqual({ ok: false, error: 'no keypoint the mapping reads is 0.3 confident or more in any frame: nobody to lift (a lower threshold?)' });
    // Two models in one file are refused, naming the person.
    const mixed = { name: 'mixed.json', text: JSON.stringify({ people: [{ pose_keypoints_2d: flat(0, 1) }, { pose_keypoints_2d: [...flat(0, 1), ...flat(0, 1)].slice(0, 75) }] }) };
    expect(importKeypoints([mixed], 'openpose')).toEqual({ ok: false, error: "mixed.json: people[1].pose_keypoints_2d: has 75 numbers, but an earlier person's has 54; one model per file" });
  });

  it('refuses a folder mixing BODY_25 and COCO-18 files, and a mapping naming an unknown keypoint', () => {
    const mixed = importKeypoints([fixture('openpose_body25_000000000000_keypoints.json'), ...folder('openpose_coco18')], 'openpose');
    expect(mixed).toEqual({ ok: false, error: 'walk_1_keypoints.json: holds openpose-coco18 keypoints but openpose_body25_000000000000_keypoints.json holds openpose-body25; use one model per import' });
    const bad = importKeypoints([fixture('openpose_body25_000000000000_keypoints.json')], 'openpose', { mapping: { head: [{ from: ['Nose', 'Forehead'] }] } });
    expect(bad).toEqual({ ok: false, error: 'mapping.head[0].from[1]: "Forehead" is not a openpose-body25 keypoint' });
  });

  it('refuses a point more than a frame outside the image, naming it (the scene drawn through it would not fit in memory)', () => {
    const file = fixture('openpose_body25_000000000000_keypoints.json');
    const json = JSON.parse(file.text);
    // MidHip is BODY_25 keypoint 8: (x, y, confidence) at 24..26.
    json.people[0].pose_keypoints_2d[24] = 1e6;
    const far = { name: 'far.json', text: JSON.stringify(json) };
    expect(importKeypoints([far], 'openpose', { imageSize: { width: 1920, height: 1080 } })).toEqual({ ok: false, error: 'far.json: hips at (1000000, 270) lies more than a frame outside the 1920x1080 image' });
    // Just off the frame is what detectors do: kept.
    json.people[0].pose_keypoints_2d[24] = -40;
    expect(importKeypoints([{ name: 'near.json', text: JSON.stringify(json) }], 'openpose', { imageSize: { width: 1920, height: 1080 } }).ok).toBe(true);
  });

  it('never throws or hangs on arbitrary text, arbitrary JSON, or damaged real files (fuzz)', () => {
    const real = [
      ['openpose', fixture('openpose_body25_000000000000_keypoints.json').text],
      ['coco', fixture('coco_person_keypoints_results.json').text],
      ['mediapipe', fixture('mediapipe_pose_landmarks.json').text],
    ] as const;
    const damaged = fc.tuple(fc.constantFrom(...real), fc.nat(), fc.nat(), fc.string({ maxLength: 8 })).map(([[format, text], a, b, insert]) => {
      const i = a % (text.length + 1);
      const j = Math.min(text.length, i + (b % 40));
      return [format, text.slice(0, i) + insert + text.slice(j)] as const;
    });
    const anyJson = fc.tuple(fc.constantFrom<KeypointFormat>('openpose', 'coco', 'mediapipe'), fc.jsonValue({ maxDepth: 4 }).map((v) => JSON.stringify(v) ?? 'null'));
    const anyText = fc.tuple(fc.constantFrom<KeypointFormat>('openpose', 'coco', 'mediapipe'), fc.string({ maxLength: 200 }));
    fc.assert(
      fc.property(fc.oneof(damaged, anyJson, anyText), ([format, text]) => {
        const r = importKeypoints([{ name: 'f.json', text }], format, { imageSize: { width: 640, height: 480 } });
        if (r.ok) {
          for (const f of r.value.frames) for (const p of f.points) if (p) expect(p.every(Number.isFinite)).toBe(true);
        } else expect(r.error.length).toBeGreaterThan(0);
      }),
      { seed: 42, numRuns: 1500 },
    );
  });
});

describe('naturalCompare', () => {
  it('orders digit runs by value and stays a total order', () => {
    const names = ['f10.json', 'f2.json', 'f02.json', 'f1.json', 'g.json', 'f1a.json'];
    expect([...names].sort(naturalCompare)).toEqual(['f1.json', 'f1a.json', 'f02.json', 'f2.json', 'f10.json', 'g.json']);
  });
});
