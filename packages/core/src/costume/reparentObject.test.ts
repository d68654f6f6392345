import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { makeKey } from '../animation/sampleTrack.ts';
import { sceneSampler } from '../animation/sceneSampler.ts';
import { emptyFrame, newDocument } from '../document/newDocument.ts';
import { addObject, makeObject, removeObject, type ObjectEditResult } from '../document/objectEdits.ts';
import type { ObjectParent, SceneObject } from '../document/objectSchema.ts';
import type { ProjectDocument } from '../document/schema.ts';
import { mat4Compose, mat4Multiply, quatFromEulerXYZ, type Mat4 } from '../math/mat4.ts';
import type { Vec3, WorldPoint } from '../math/vec3.ts';
import { localTransformFor, nearestTurns, removeObjectInPlace, reparentObject } from './reparentObject.ts';

function must(r: ObjectEditResult): ProjectDocument {
  if (!r.ok) throw new Error(r.message);
  return r.document;
}

const pose = (positions: Record<string, WorldPoint>) => ({ targets: {}, pins: {}, flips: {}, key: true, easeIn: 0, easeOut: 0, hold: false, positions });

/**
 * An arm (shoulder, elbow, wrist) over three drawings held 2, 3 and 1 screen frames, posed
 * differently on each, so a segment parent moves and turns between key times.
 */
function arm(): ProjectDocument {
  const doc = newDocument('f0');
  doc.frames = [{ ...emptyFrame('f0'), hold: 2 }, { ...emptyFrame('f1'), hold: 3 }, emptyFrame('f2')];
  doc.scene.skeleton = {
    points: [
      { id: 'sh', name: 'shoulder', rest: [0, 1.5, 0], lock: null },
      { id: 'el', name: 'elbow', rest: [0.3, 1.5, 0], lock: null },
      { id: 'wr', name: 'wrist', rest: [0.3, 1.2, 0.4], lock: null },
    ],
    segments: [
      { id: 'upper', a: 'sh', b: 'el' },
      { id: 'fore', a: 'el', b: 'wr' },
    ],
  };
  doc.scene.poses = {
    f0: pose({ sh: [0, 1.5, 0], el: [0.3, 1.5, 0], wr: [0.3, 1.2, 0.4] }),
    f1: pose({ sh: [0, 1.5, 0], el: [0.2, 1.3, 0.2], wr: [-0.2, 1.1, 0.5] }),
    f2: pose({ sh: [0.1, 1.4, 0], el: [0.1, 1.7, 0.1], wr: [0.5, 1.8, 0.1] }),
  };
  return doc;
}

/** The arm with a turned, scaled group on the forearm and a box hanging from the world. */
function scene(box: Partial<SceneObject> = {}): ProjectDocument {
  let doc = must(addObject(arm(), { ...makeObject('g', 'Group', { kind: 'group' }), parent: { kind: 'segment', id: 'fore' }, transform: { position: [0.3, 1.3, 0.2], rotation: [20, -35, 60], scale: [1.5, 1.5, 1.5] } }));
  doc = must(addObject(doc, { ...makeObject('box', 'Box', { kind: 'box', size: [0.1, 0.2, 0.3] }), transform: { position: [1, 0.5, -0.5], rotation: [10, 20, 30], scale: [1, 2, 0.5] }, ...box }));
  return doc;
}

const worldOf = (doc: ProjectDocument, id: string, time: number): Mat4 => sceneSampler(doc).sample(time).byId.get(id)!.world;

function expectSameMatrix(a: Mat4, b: Mat4, tol: number, label: string): void {
  expectVecClose(a, b, tol, label);
}

const PARENTS: ObjectParent[] = [null, { kind: 'segment', id: 'upper' }, { kind: 'segment', id: 'fore' }, { kind: 'object', id: 'g' }];

describe('localTransformFor', () => {
  it('gives the local transform a hand computation gives: under a parent at (1, 0, 0) turned 90° about z, the world point (1, 1, 0) unturned is local (1, 0, 0) turned −90°', () => {
    const parent = mat4Compose([1, 0, 0], quatFromEulerXYZ([0, 0, 90]), [1, 1, 1]);
    const world = mat4Compose([1, 1, 0], quatFromEulerXYZ([0, 0, 0]), [1, 1, 1]);
    const l = localTransformFor(parent, world);
    expectVecClose(l.position, [1, 0, 0], 1e-12, 'position');
    expectVecClose(l.rotation, [0, 0, -90], 1e-12, 'rotation');
    expectVecClose(l.scale, [1, 1, 1], 1e-12, 'scale');
  });

  it('divides out a parent\'s uniform scale: a world scale of 3 under a parent scaled 2 is a local scale of 1.5', () => {
    const l = localTransformFor(mat4Compose([0, 0, 0], [0, 0, 0, 1], [2, 2, 2]), mat4Compose([2, 4, 6], [0, 0, 0, 1], [3, 3, 3]));
    expectVecClose(l.position, [1, 2, 3], 1e-12, 'position');
    expectVecClose(l.scale, [1.5, 1.5, 1.5], 1e-12, 'scale');
  });

  it('rebuilds the world matrix, for any rigid or uniformly scaled parent and any child (seeded)', () => {
    const v3 = (m: number) => fc.tuple(fc.double({ min: -m, max: m, noNaN: true }), fc.double({ min: -m, max: m, noNaN: true }), fc.double({ min: -m, max: m, noNaN: true })) as fc.Arbitrary<Vec3>;
    fc.assert(
      fc.property(v3(5), v3(180), fc.double({ min: 0.2, max: 3, noNaN: true }), v3(5), v3(180), fc.tuple(fc.double({ min: 0.2, max: 3, noNaN: true }), fc.double({ min: 0.2, max: 3, noNaN: true }), fc.double({ min: 0.2, max: 3, noNaN: true })), (pt, pr, ps, wt, wr, ws) => {
        const parent = mat4Compose(pt, quatFromEulerXYZ(pr), [ps, ps, ps]);
        const world = mat4Compose(wt, quatFromEulerXYZ(wr), ws as Vec3);
        const l = localTransformFor(parent, world);
        expectSameMatrix(mat4Multiply(parent, mat4Compose(l.position, quatFromEulerXYZ(l.rotation), l.scale)), world, 1e-9, 'P · L');
      }),
      { seed: 8, numRuns: 300 },
    );
  });

  it('refuses a parent scaled to zero', () => {
    expect(() => localTransformFor(mat4Compose([0, 0, 0], [0, 0, 0, 1], [0, 1, 1]), mat4Compose([0, 0, 0], [0, 0, 0, 1], [1, 1, 1]))).toThrow(/singular/);
  });
});

describe('nearestTurns', () => {
  it('moves each angle by whole turns to lie nearest its reference', () => {
    expect(nearestTurns([350, -190, 10], [0, 0, 0])).toEqual([-10, 170, 10]);
    expect(nearestTurns([-10, 0, 0], [700, -360, 180.5])).toEqual([710, -360, 360]);
  });
});

describe('reparentObject', () => {
  it('attaches, detaches and moves an unkeyed box between parents without moving it at the current frame, to 1e-9, on every frame and to every parent', () => {
    for (const time of [0, 3, 5]) {
      for (const from of PARENTS) {
        const doc = must(reparentObject(scene(), 'box', from, 1));
        const was = worldOf(doc, 'box', time);
        for (const to of PARENTS) {
          const moved = must(reparentObject(doc, 'box', to, time));
          const box = moved.scene.objects.find((o) => o.id === 'box')!;
          expect(box.parent).toEqual(to);
          expectSameMatrix(worldOf(moved, 'box', time), was, 1e-9, `${JSON.stringify(from)} → ${JSON.stringify(to)} at ${time}`);
        }
      }
    }
  });

  it('keeps the box\'s local numbers and place when the parent does not change', () => {
    const doc = scene();
    expect(reparentObject(doc, 'box', null, 3)).toEqual({ ok: true, document: doc });
  });

  it('changes the local numbers when the parent does (the old behaviour, which kept them, made the box jump)', () => {
    const doc = must(reparentObject(scene(), 'box', { kind: 'segment', id: 'fore' }, 3));
    const box = doc.scene.objects.find((o) => o.id === 'box')!;
    expect(box.transform.position).not.toEqual([1, 0.5, -0.5]);
  });

  it('carries the box\'s children along: a child of the box stays put in the world too', () => {
    let doc = scene();
    doc = must(addObject(doc, { ...makeObject('eye', 'Eye', { kind: 'sphere', radius: 0.02 }), parent: { kind: 'object', id: 'box' }, transform: { position: [0.1, 0.2, 0.3], rotation: [0, 0, 0], scale: [1, 1, 1] } }));
    const was = worldOf(doc, 'eye', 2);
    expectSameMatrix(worldOf(must(reparentObject(doc, 'box', { kind: 'segment', id: 'upper' }, 2)), 'eye', 2), was, 1e-9, 'child');
  });

  it('re-expresses fully keyed placements relative to the new parent at every key time, and keys the current frame', () => {
    const keyed = scene({
      tracks: {
        ...makeObject('x', 'x', { kind: 'group' }).tracks,
        position: [makeKey(0, [1, 0.5, -0.5], { interpolation: 'smooth', easeOut: 0.5 }), makeKey(5, [0.2, 1, 0])],
        rotation: [makeKey(0, [0, 0, 0], { interpolation: 'smooth', easeOut: 0.5 }), makeKey(5, [0, 350, 0])],
        scale: [makeKey(0, [1, 1, 1], { interpolation: 'smooth', easeOut: 0.5 }), makeKey(5, [2, 2, 2])],
      },
    });
    const before = [0, 3, 5].map((t) => worldOf(keyed, 'box', t));
    const moved = must(reparentObject(keyed, 'box', { kind: 'segment', id: 'fore' }, 3));
    const box = moved.scene.objects.find((o) => o.id === 'box')!;
    // Each channel now has its old keys (shaping kept) and a new one at the current frame, shaped like the key before it.
    for (const c of ['position', 'rotation', 'scale'] as const) {
      expect(box.tracks[c].map((k) => k.time)).toEqual([0, 3, 5]);
      expect(box.tracks[c][0].easeOut).toBe(0.5);
      expect(box.tracks[c][1]).toMatchObject({ interpolation: 'smooth', easeOut: 0.5 });
    }
    [0, 3, 5].forEach((t, i) => expectSameMatrix(worldOf(moved, 'box', t), before[i], 1e-9, `at key time ${t}`));
    // The old 350° turn is still a turn of about 350° on the new curve (not −10°), relative to where it starts.
    const r = box.tracks.rotation;
    expect(r[2].value[1] - r[0].value[1]).toBeGreaterThan(180);
  });

  it('with only position keyed: stays wholly put at the current frame, and keeps its origin in place at the other key times', () => {
    const keyed = scene({ tracks: { ...makeObject('x', 'x', { kind: 'group' }).tracks, position: [makeKey(0, [1, 0.5, -0.5]), makeKey(5, [0.2, 1, 0])] } });
    const moved = must(reparentObject(keyed, 'box', { kind: 'object', id: 'g' }, 3));
    const box = moved.scene.objects.find((o) => o.id === 'box')!;
    expect(box.tracks.rotation).toEqual([]);
    expect(box.tracks.position.map((k) => k.time)).toEqual([0, 3, 5]);
    expectSameMatrix(worldOf(moved, 'box', 3), worldOf(keyed, 'box', 3), 1e-9, 'current frame');
    for (const t of [0, 5]) expectVecClose(worldOf(moved, 'box', t).slice(12, 15), worldOf(keyed, 'box', t).slice(12, 15), 1e-9, `origin at ${t}`);
  });

  it('leaves visibility, colour and twist keys as they were', () => {
    const tracks = { ...makeObject('x', 'x', { kind: 'group' }).tracks, visible: [makeKey(0, [1], { interpolation: 'step' }), makeKey(4, [0], { interpolation: 'step' })], twist: [makeKey(0, [15])] };
    const moved = must(reparentObject(scene({ tracks }), 'box', { kind: 'segment', id: 'upper' }, 2));
    const box = moved.scene.objects.find((o) => o.id === 'box')!;
    expect([box.tracks.visible, box.tracks.twist]).toEqual([tracks.visible, tracks.twist]);
  });

  it('refuses a loop of parents, an unknown object and a parent scaled to zero', () => {
    const doc = must(reparentObject(scene(), 'box', { kind: 'object', id: 'g' }, 0));
    const loop = reparentObject(doc, 'g', { kind: 'object', id: 'box' }, 0);
    expect(loop.ok).toBe(false);
    if (!loop.ok) expect(loop.message).toMatch(/parents form a loop/);
    expect(reparentObject(doc, 'zz', null, 0)).toEqual({ ok: false, message: 'There is no object "zz".' });
    const flat = must(addObject(doc, { ...makeObject('flat', 'Flat', { kind: 'group' }), transform: { position: [0, 0, 0], rotation: [0, 0, 0], scale: [1, 0, 1] } }));
    expect(reparentObject(flat, 'box', { kind: 'object', id: 'flat' }, 0)).toEqual({ ok: false, message: 'That parent is scaled to zero, so nothing hung from it can stay where it is.' });
  });
});

describe('removeObjectInPlace', () => {
  it('deletes a group on the forearm while its keyed child stays where it is on the current frame (plain removal moves it)', () => {
    const doc = must(reparentObject(scene({ tracks: { ...makeObject('x', 'x', { kind: 'group' }).tracks, position: [makeKey(0, [1, 0.5, -0.5]), makeKey(5, [0.2, 1, 0])] } }), 'box', { kind: 'object', id: 'g' }, 0));
    const was = worldOf(doc, 'box', 3);
    const kept = must(removeObjectInPlace(doc, 'g', 3));
    expect(kept.scene.objects.map((o) => [o.id, o.parent])).toEqual([['box', { kind: 'segment', id: 'fore' }]]);
    expectSameMatrix(worldOf(kept, 'box', 3), was, 1e-9, 'in place');
    const moved = worldOf(must(removeObject(doc, 'g')), 'box', 3);
    expect(Math.hypot(moved[12] - was[12], moved[13] - was[13], moved[14] - was[14])).toBeGreaterThan(0.1);
    expect(removeObjectInPlace(doc, 'zz', 0)).toEqual({ ok: false, message: 'There is no object "zz".' });
  });
});
