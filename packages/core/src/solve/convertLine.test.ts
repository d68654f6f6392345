import { describe, expect, it } from 'vitest';
import { cameraFrame, pixelRay, projectPoint, type Camera } from '../camera/camera.ts';
import { distance, type WorldPoint } from '../math/vec3.ts';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { convertLine, flipOf } from './convertLine.ts';

const ortho: Camera = {
  projection: 'orthographic',
  position: [0, 0, 10],
  target: [0, 0, 0],
  up: [0, 1, 0],
  viewHeight: 4,
  width: 800,
  height: 800,
};
const persp: Camera = { ...ortho, projection: 'perspective', fovY: 40 } as Camera;

describe('convertLine (the thesis NewConvertLine)', () => {
  it('finds exactly the two solutions of a bar drawn at 60° in the picture and foreshortened to 45° (Figures 11–12)', () => {
    const cam = cameraFrame(ortho);
    const a: WorldPoint = [0, 0, 0];
    const L = 1;
    const drawn = L * Math.cos(Math.PI / 4);
    const inPlane = [Math.cos(Math.PI / 3) * drawn, Math.sin(Math.PI / 3) * drawn];
    const pa = projectPoint(cam, a)!;
    const ray = pixelRay(cam, [pa[0] + inPlane[0] * 200, pa[1] - inPlane[1] * 200]);
    const toward = convertLine(a, ray, L, 'toward');
    const away = convertLine(a, ray, L, 'away');
    const depth = L * Math.sin(Math.PI / 4);
    // The camera looks down -Z from +Z: nearer the viewer is larger z.
    expectVecClose(toward.point, [inPlane[0], inPlane[1], depth], 1e-12, 'toward');
    expectVecClose(away.point, [inPlane[0], inPlane[1], -depth], 1e-12, 'away');
    expect(toward.kind).toBe('two-roots');
    expect(toward.rootGap).toBeCloseTo(2 * depth, 12);
    // alpha = acos(L_drawn / L_true) = 45°
    expect(Math.acos(drawn / L)).toBeCloseTo(Math.PI / 4, 14);
  });

  it('gives a single root for a limb lying in the screen plane, to full precision', () => {
    const cam = cameraFrame(ortho);
    const a: WorldPoint = [0.3, -0.2, 0.7];
    const b: WorldPoint = [0.3 + 1.25, -0.2, 0.7];
    const ray = pixelRay(cam, projectPoint(cam, b)!);
    for (const flip of ['toward', 'away'] as const) {
      const end = convertLine(a, ray, 1.25, flip);
      expectVecClose(end.point, b, 1e-7, flip);
      expect(Math.abs(distance(end.point, a) - 1.25)).toBeLessThan(1e-12);
    }
  });

  it('keeps the digits near the tangent case where the textbook quadratic loses half of them', () => {
    const cam = cameraFrame(persp);
    const a: WorldPoint = [0.1, 0.2, 0];
    // Tilt by 1e-7 rad out of the plane perpendicular to the view direction at b.
    const tilt = 1e-7;
    const b: WorldPoint = [0.1 + Math.cos(tilt), 0.2, Math.sin(tilt)];
    const ray = pixelRay(cam, projectPoint(cam, b)!);
    const flip = flipOf(cam, a, b, 0)!;
    const end = convertLine(a, ray, 1, flip);
    expect(Math.abs(distance(end.point, a) - 1)).toBeLessThan(1e-14);
    expectVecClose(end.point, b, 1e-9, 'recovered');
  });

  it('points an over-long drawn limb at the drawn end at its full length, no further', () => {
    const cam = cameraFrame(ortho);
    const a: WorldPoint = [0, 0, 0];
    const ray = pixelRay(cam, projectPoint(cam, [3, 4, 0])!);
    const end = convertLine(a, ray, 1, 'toward');
    expect(end.kind).toBe('too-long');
    expectVecClose(end.point, [0.6, 0.8, 0], 1e-12, 'clamped');
  });

  it('places the toward root nearer the viewer in perspective, by the lift definition', () => {
    const cam = cameraFrame(persp);
    const a: WorldPoint = [0.2, 0.1, 0.3];
    const b: WorldPoint = [0.9, 0.6, 1.1];
    const ray = pixelRay(cam, projectPoint(cam, b)!);
    const L = distance(a, b);
    const t = convertLine(a, ray, L, 'toward');
    const w = convertLine(a, ray, L, 'away');
    expect(flipOf(cam, a, t.point, 0)).toBe('toward');
    expect(flipOf(cam, a, w.point, 0)).toBe('away');
    expect(distance(t.point, ortho.position)).toBeLessThan(distance(w.point, ortho.position));
    const truth = flipOf(cam, a, b, 0) === 'toward' ? t : w;
    expectVecClose(truth.point, b, 1e-12, 'truth');
  });
});
