import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { cameraFrame, projectPoint } from '../camera/camera.ts';
import type { PixelPoint, WorldPoint } from '../math/vec3.ts';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { bipedTemplate } from '../skeleton/templates.ts';
import { flipbookFromMotion } from './flipbookFromMotion.ts';
import { defaultCamera } from './newDocument.ts';
import { strokeSchema } from './schema.ts';

const biped = bipedTemplate();
const rest = biped.joints.map((j) => j.rest);
/** The biped walking sideways 5 cm per frame. */
const walk = (n: number): WorldPoint[][] => Array.from({ length: n }, (_, f) => rest.map((p): WorldPoint => [p[0] + 0.05 * f, p[1], p[2]]));
const camera = defaultCamera();
const view = cameraFrame(camera);

/** Distance from a pixel to the polyline through `path`. */
function distanceToPath(p: PixelPoint, path: PixelPoint[]): number {
  let best = Infinity;
  for (let i = 1; i < path.length; i++) {
    const [ax, ay] = path[i - 1];
    const [bx, by] = path[i];
    const dx = bx - ax;
    const dy = by - ay;
    const t = Math.max(0, Math.min(1, ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy || 1)));
    best = Math.min(best, Math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy));
  }
  return best;
}

describe('flipbookFromMotion', () => {
  it('makes no drawings from no frames, and refuses a frame with the wrong number of points', () => {
    expect(flipbookFromMotion(biped, [], camera)).toEqual([]);
    expect(() => flipbookFromMotion(biped, [rest.slice(1)], camera)).toThrow('flipbookFromMotion: frame 0 has 18 positions for 19 joints');
  });

  it('draws each frame as a stick figure on the clean layer through the projected joints, with a head loop and a floor shadow', () => {
    const frames = flipbookFromMotion(biped, walk(3), camera, { hold: 2, idPrefix: 'w' });
    expect(frames.map((f) => [f.id, f.hold])).toEqual([['w00', 2], ['w01', 2], ['w02', 2]]);
    frames.forEach((frame, f) => {
      const clean = frame.layers.clean.strokes;
      // 8 lines (see strokeChains) and the head.
      expect(clean).toHaveLength(9);
      for (const s of clean) expect(strokeSchema.safeParse(s).success).toBe(true);
      const pixels = walk(3)[f].map((p) => projectPoint(view, p)!);
      // Every joint is drawn over: some line passes within the wobble (1.2 px) plus jitter of it.
      pixels.forEach((px, j) => {
        const nearest = Math.min(...clean.slice(0, 8).map((s) => distanceToPath(px, s.points.map((q) => [q[0], q[1]]))));
        expect(nearest, biped.joints[j].name).toBeLessThan(2);
      });
      expect(frame.layers.rough.strokes).toHaveLength(1);
      expect(frame.layers.rough.strokes[0].color).toBe('#8a8f99');
    });
  });

  it('draws the same lines for the same seed and different ones for another seed', () => {
    const a = flipbookFromMotion(biped, walk(2), camera, { seed: 1 });
    expect(flipbookFromMotion(biped, walk(2), camera, { seed: 1 })).toEqual(a);
    expect(flipbookFromMotion(biped, walk(2), camera, { seed: 2 })).not.toEqual(a);
  });

  it('draws the far limbs thinner than the near ones', () => {
    // Seen from the figure's left (+X), the right arm is behind the body.
    const side = { ...camera, position: [6, 1, 0] as WorldPoint };
    const [frame] = flipbookFromMotion(biped, [rest], side, { shadow: false });
    const [, , left, right] = frame.layers.clean.strokes;
    expect(left.size).toBe(5.5);
    expect(right.size).toBe(4.4);
  });

  it('splits a line where a joint is behind the camera instead of drawing through it', () => {
    const three = makeSkeleton({
      joints: [{ name: 'a', rest: [-1, 0, 0] }, { name: 'b', rest: [0, 0, 0] }, { name: 'c', rest: [1, 0, 0] }, { name: 'd', rest: [2, 0, 0] }],
      segments: [['a', 'b'], ['b', 'c'], ['c', 'd']],
    });
    const cam = { ...camera, position: [0, 0, 5] as WorldPoint, target: [0, 0, 0] as WorldPoint };
    const pose: WorldPoint[] = [[-1, 0, 0], [0, 0, 0], [0, 0, 6], [1, 0, 0]];
    const [frame] = flipbookFromMotion(three, [pose], cam, { shadow: false });
    // c is behind the camera: a-b is drawn; d alone is not worth a dot.
    expect(frame.layers.clean.strokes).toHaveLength(1);
  });

  it('never writes a non-finite or out-of-range pen sample for random motions (seeded)', () => {
    const coord = fc.double({ min: -2, max: 2, noNaN: true });
    fc.assert(
      fc.property(fc.array(fc.array(fc.tuple(coord, coord, coord), { minLength: 19, maxLength: 19 }), { minLength: 1, maxLength: 3 }), fc.nat(), (motion, seed) => {
        for (const frame of flipbookFromMotion(biped, motion as WorldPoint[][], camera, { seed })) {
          for (const s of [...frame.layers.clean.strokes, ...frame.layers.rough.strokes]) expect(strokeSchema.safeParse(s).success).toBe(true);
        }
      }),
      { seed: 11, numRuns: 60 },
    );
  });
});
