import fc from 'fast-check';
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { cameraFrame, pixelRay, projectPoint, type Camera } from '../camera/camera.ts';
import { dot, normalize, sub, type Vec3 } from '../math/vec3.ts';
import { gridFrame, gridPlane, gridToWorld, pickGrid, worldToGrid, type ConstructionGrid } from './gridPicking.ts';

const front: ConstructionGrid = { origin: [0, 1, 0], rotation: [0, 0, 0], width: 2, height: 2, divisions: 20 };
const ray = (origin: Vec3, direction: Vec3) => ({ origin, direction: normalize(direction) });

describe('grid picking', () => {
  it('finds no point for a ray parallel to the grid, or one pointing away from it', () => {
    expect(pickGrid(front, ray([0, 1, 5], [1, 0, 0]))).toEqual({ ok: false, reason: 'parallel' });
    expect(pickGrid(front, ray([0, 1, 5], [0, 1, 1e-12]))).toEqual({ ok: false, reason: 'parallel' });
    expect(pickGrid(front, ray([0, 1, 5], [0, 0, 1]))).toEqual({ ok: false, reason: 'behind' });
  });

  it('finds no point for a ray a hair steeper than parallel: it meets the plane far outside the grid', () => {
    expect(pickGrid(front, ray([0, 1, 5], [0, 1, -1e-10]))).toEqual({ ok: false, reason: 'outside' });
  });

  it('finds no point more than half a cell outside the rectangle, and snaps hits just outside onto the edge', () => {
    expect(pickGrid(front, ray([1.2, 1, 5], [0, 0, -1]))).toEqual({ ok: false, reason: 'outside' });
    const edge = pickGrid(front, ray([1.04, 2.03, 5], [0, 0, -1]));
    expect(edge.ok && edge.grid).toEqual([1, 1]);
  });

  it('snaps a straight-on hit to the nearest 10 cm grid intersection', () => {
    const hit = pickGrid(front, ray([0.234, 1.468, 5], [0, 0, -1]));
    if (!hit.ok) throw new Error(hit.reason);
    expectVecClose(hit.point, [0.2, 1.5, 0], 1e-12);
    expectVecClose(hit.grid, [0.2, 0.5], 1e-12);
    expectVecClose(hit.raw, [0.234, 1.468, 0], 1e-12);
    expect(hit.t).toBeCloseTo(5, 12);
  });

  it('puts grid lines on the edges when the division count is odd', () => {
    const odd = { ...front, divisions: 3 };
    const hit = pickGrid(odd, ray([0.05, 1, 5], [0, 0, -1]));
    // Lines at -1, -1/3, 1/3, 1: the centre is not a line, so 0.05 snaps to 1/3.
    expect(hit.ok && hit.grid[0]).toBeCloseTo(1 / 3, 12);
  });

  it('returns the raw hit clamped to the rectangle when snapping is off', () => {
    const hit = pickGrid(front, ray([0.234, 1.468, 5], [0, 0, -1]), { snap: false });
    expect(hit.ok && hit.point).toEqual([0.234, 1.468, 0]);
  });

  it('turns the grid with three.js Euler XYZ order', () => {
    fc.assert(
      fc.property(fc.tuple(fc.double({ min: -180, max: 180, noNaN: true }), fc.double({ min: -180, max: 180, noNaN: true }), fc.double({ min: -180, max: 180, noNaN: true })), (rotation) => {
        const f = gridFrame({ ...front, rotation });
        const m = new THREE.Matrix4().makeRotationFromEuler(new THREE.Euler(...(rotation.map(THREE.MathUtils.degToRad) as [number, number, number]), 'XYZ'));
        const [x, y, z] = [new THREE.Vector3(), new THREE.Vector3(), new THREE.Vector3()];
        m.extractBasis(x, y, z);
        expectVecClose(f.u, x.toArray(), 1e-12, 'u');
        expectVecClose(f.v, y.toArray(), 1e-12, 'v');
        expectVecClose(f.normal, z.toArray(), 1e-12, 'normal');
      }),
      { seed: 51 },
    );
  });

  it('maps world to grid coordinates and back', () => {
    const grid: ConstructionGrid = { origin: [0.5, 0, -2], rotation: [30, -45, 10], width: 3, height: 2, divisions: 12 };
    const f = gridFrame(grid);
    expectVecClose(worldToGrid(f, gridToWorld(f, [0.75, -0.5])), [0.75, -0.5], 1e-12);
    const plane = gridPlane(grid);
    expect(dot(sub(gridToWorld(f, [1, 1]), plane.point), plane.normal)).toBeCloseTo(0, 12);
  });

  it('picks the very grid intersection whose projection the cursor is on, for any grid pose and camera', () => {
    fc.assert(
      fc.property(
        fc.tuple(fc.double({ min: -60, max: 60, noNaN: true }), fc.double({ min: -60, max: 60, noNaN: true }), fc.double({ min: -180, max: 180, noNaN: true })),
        fc.integer({ min: 2, max: 30 }),
        fc.integer({ min: 0, max: 1000 }),
        fc.integer({ min: 0, max: 1000 }),
        fc.boolean(),
        (rotation, divisions, a, b, ortho) => {
          const grid: ConstructionGrid = { origin: [0.3, 1, -0.2], rotation, width: 2, height: 1.6, divisions };
          const f = gridFrame(grid);
          const k = [a % (divisions + 1), b % (divisions + 1)];
          const g: [number, number] = [-1 + (k[0] * 2) / divisions, -0.8 + (k[1] * 1.6) / divisions];
          const target = gridToWorld(f, g);
          // A camera 5 m out along the grid's normal, looking at its origin.
          const position = [0.3 + f.normal[0] * 5, 1 + f.normal[1] * 5, -0.2 + f.normal[2] * 5] as Vec3;
          const base = { position, target: [0.3, 1, -0.2] as Vec3, up: f.v, width: 800, height: 600 };
          const camera: Camera = ortho ? { ...base, projection: 'orthographic', viewHeight: 3 } : { ...base, projection: 'perspective', fovY: 40 };
          const frame = cameraFrame(camera);
          const px = projectPoint(frame, target)!;
          const hit = pickGrid(grid, pixelRay(frame, [px[0] + 0.2, px[1] - 0.2]));
          if (!hit.ok) throw new Error(hit.reason);
          expectVecClose(hit.point, target, 1e-9);
        },
      ),
      { seed: 52 },
    );
  });
});
