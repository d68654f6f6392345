import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { documentSkeleton } from './documentSkeleton.ts';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { distance, type WorldPoint } from '../math/vec3.ts';
import { newDocument } from './newDocument.ts';
import { makeObject } from './objectEdits.ts';
import { documentSchema, poseSchema, type ProjectDocument } from './schema.ts';
import {
  addPoint,
  addSegment,
  deletePoints,
  deleteSegments,
  drawSegment,
  lockPoints,
  makeRigidGroup,
  mirroredName,
  mirrorPoints,
  movePoint,
  removeRigidGroup,
  renamePoint,
  replaceSkeleton,
  unlockPoints,
  type SkeletonEditResult,
} from './skeletonEdits.ts';

function ok(r: SkeletonEditResult): ProjectDocument {
  if (!r.ok) throw new Error(`refused: ${r.reason}: ${r.message}`);
  return r.document;
}

/** hip (0,1,0) - knee (0,0.5,0.1) - foot (0,0,0), with a pose on frame f. */
function leg(): ProjectDocument {
  let doc = newDocument('f');
  doc = ok(drawSegment(doc, { at: [0, 1, 0], id: 'hip', name: 'hip' }, { at: [0, 0.5, 0.1], id: 'knee', name: 'knee' }, 's1'));
  doc = ok(drawSegment(doc, { point: 'knee' }, { at: [0, 0, 0], id: 'foot', name: 'foot' }, 's2'));
  // Parsed, so fields later versions add get their defaults.
  const pose = poseSchema.parse({ targets: { hip: [1, 2], foot: [3, 4] }, pins: { foot: [0, 0, 0] }, flips: { s1: 'toward', s2: 'away' }, key: true, positions: { hip: [0, 1, 0], knee: [0, 0.5, 0.1], foot: [0, 0, 0] } });
  return { ...doc, scene: { ...doc.scene, poses: { f: pose } } };
}

/** The leg with a shin guard hung from segment s2 and a hat in the world. */
function costumedLeg(): ProjectDocument {
  const doc = leg();
  const guard = { ...makeObject('guard', 'shin guard', { kind: 'sphere', radius: 0.1 }), parent: { kind: 'segment' as const, id: 's2' }, transform: { position: [0, 0.3, 0.05] as WorldPoint, rotation: [0, 0, 0] as WorldPoint, scale: [1, 1, 1] as WorldPoint } };
  const hat = makeObject('hat', 'hat', { kind: 'sphere', radius: 0.1 });
  return { ...doc, scene: { ...doc.scene, objects: [guard, hat] } };
}

describe('skeleton edits', () => {
  it('draw a segment between new points named point 1, point 2, then continue from an existing point', () => {
    let doc = ok(drawSegment(newDocument('f'), { at: [0, 0, 0], id: 'a' }, { at: [1, 0, 0], id: 'b' }, 's'));
    doc = ok(drawSegment(doc, { point: 'b' }, { at: [1, 1, 0], id: 'c' }, 't'));
    expect(doc.scene.skeleton).toEqual({
      points: [
        { id: 'a', name: 'point 1', rest: [0, 0, 0], lock: null },
        { id: 'b', name: 'point 2', rest: [1, 0, 0], lock: null },
        { id: 'c', name: 'point 3', rest: [1, 1, 0], lock: null },
      ],
      segments: [{ id: 's', a: 'a', b: 'b' }, { id: 't', a: 'b', b: 'c' }],
    });
  });

  it('refuse a zero-length segment whole, leaving no stray point behind', () => {
    const doc = leg();
    const r = drawSegment(doc, { point: 'foot' }, { at: [0, 0, 0], id: 'x' }, 's3');
    expect(r).toEqual({ ok: false, reason: 'zero-length segment', message: 'A segment needs two different places: "foot" and "point 1" would be at the same spot.' });
    expect(doc.scene.skeleton.points.length).toBe(3);
  });

  it('refuse a segment from a point to itself, a second segment between the same points, and unknown points', () => {
    const doc = leg();
    expect(drawSegment(doc, { point: 'hip' }, { point: 'hip' }, 'x')).toMatchObject({ ok: false, reason: 'same point' });
    expect(addSegment(doc, { id: 'x', a: 'knee', b: 'hip' })).toMatchObject({ ok: false, reason: 'duplicate segment', message: '"knee" and "hip" are already joined by a segment.' });
    expect(addSegment(doc, { id: 'x', a: 'nope', b: 'hip' })).toMatchObject({ ok: false, reason: 'unknown point' });
    expect(addSegment(doc, { id: 's1', a: 'foot', b: 'hip' })).toMatchObject({ ok: false, reason: 'duplicate id' });
    expect(ok(addSegment(doc, { id: 's3', a: 'foot', b: 'hip' })).scene.skeleton.segments.length).toBe(3);
  });

  it('add a lone point, refusing a non-finite position and a taken id', () => {
    const doc = ok(addPoint(leg(), { id: 'p', rest: [2, 0, 0] }));
    expect(doc.scene.skeleton.points.at(-1)).toEqual({ id: 'p', name: 'point 1', rest: [2, 0, 0], lock: null });
    expect(addPoint(doc, { id: 'q', rest: [NaN, 0, 0] })).toMatchObject({ ok: false, reason: 'non-finite position' });
    expect(addPoint(doc, { id: 'p', rest: [3, 0, 0] })).toMatchObject({ ok: false, reason: 'duplicate id' });
  });

  it('move a point, refusing a move onto its neighbour; a locked point stays on its plane', () => {
    const doc = leg();
    expect(ok(movePoint(doc, 'knee', [0, 0.5, 0.3])).scene.skeleton.points[1].rest).toEqual([0, 0.5, 0.3]);
    expect(movePoint(doc, 'knee', [0, 0, 0])).toMatchObject({ ok: false, reason: 'zero-length segment' });
    expect(movePoint(doc, 'knee', [0, 0.5, 0.1])).toEqual({ ok: true, document: doc });
    const locked = ok(lockPoints(doc, new Set(['foot']), { point: [0, 0, 0], normal: [0, 2, 0] }));
    expectVecClose(ok(movePoint(locked, 'foot', [0.3, 0.2, 0.1])).scene.skeleton.points[2].rest, [0.3, 0, 0.1], 1e-15);
  });

  it('rename a point, refusing an empty or taken name', () => {
    const doc = leg();
    expect(ok(renamePoint(doc, 'knee', '  leftKnee ')).scene.skeleton.points[1].name).toBe('leftKnee');
    expect(renamePoint(doc, 'knee', '  ')).toMatchObject({ ok: false, reason: 'empty name' });
    expect(renamePoint(doc, 'knee', 'hip')).toEqual({ ok: false, reason: 'duplicate name', message: 'Another point is already called "hip".' });
    expect(renamePoint(doc, 'knee', 'knee')).toEqual({ ok: true, document: doc });
  });

  it('delete a point with its segments and its entries in every pose', () => {
    const doc = ok(deletePoints(leg(), new Set(['knee'])));
    expect(doc.scene.skeleton.points.map((p) => p.id)).toEqual(['hip', 'foot']);
    expect(doc.scene.skeleton.segments).toEqual([]);
    expect(doc.scene.poses.f).toMatchObject({ targets: { hip: [1, 2], foot: [3, 4] }, pins: { foot: [0, 0, 0] }, flips: {}, key: true, positions: { hip: [0, 1, 0], foot: [0, 0, 0] } });
    expect(deletePoints(leg(), new Set(['zz']))).toMatchObject({ ok: false, reason: 'unknown point' });
  });

  it('delete a segment, keeping its points, and its flips', () => {
    const doc = ok(deleteSegments(leg(), new Set(['s2'])));
    expect(doc.scene.skeleton.points.length).toBe(3);
    expect(doc.scene.skeleton.segments.map((s) => s.id)).toEqual(['s1']);
    expect(doc.scene.poses.f.flips).toEqual({ s1: 'toward' });
    expect(deleteSegments(leg(), new Set(['s9']))).toMatchObject({ ok: false, reason: 'unknown segment' });
  });

  it('plane-lock points onto a plane (projecting them onto it) and unlock them', () => {
    const plane = { point: [0, 0, 0.1] as WorldPoint, normal: [0, 0, 1] as WorldPoint };
    const doc = ok(lockPoints(leg(), new Set(['hip', 'knee']), plane));
    expect(doc.scene.skeleton.points[0]).toEqual({ id: 'hip', name: 'hip', rest: [0, 1, 0.1], lock: plane });
    expect(doc.scene.skeleton.points[1].rest).toEqual([0, 0.5, 0.1]);
    expect(lockPoints(leg(), new Set(['knee']), { point: [0, 0, 0], normal: [0, 0, 0] })).toMatchObject({ ok: false, reason: 'non-finite position' });
    // Projecting the knee onto the plane through the foot along the knee-foot line lands on the foot.
    expect(lockPoints(leg(), new Set(['knee']), { point: [0, 0, 0], normal: [0, 0.5, 0.1] })).toMatchObject({ ok: false, reason: 'zero-length segment' });
    const unlocked = ok(unlockPoints(doc, new Set(['hip'])));
    expect(unlocked.scene.skeleton.points.map((p) => p.lock)).toEqual([null, plane, null]);
    expect(unlockPoints(unlocked, new Set(['hip']))).toEqual({ ok: true, document: unlocked });
  });

  it('swap side words when naming mirrored points', () => {
    expect(mirroredName('leftKnee')).toBe('rightKnee');
    expect(mirroredName('RightArm')).toBe('LeftArm');
    expect(mirroredName('LEFT_HAND')).toBe('RIGHT_HAND');
    expect(mirroredName('spine')).toBeNull();
  });

  it('mirror an arm across the midline, sharing the chest on the plane and copying its segments', () => {
    let doc = newDocument('f');
    doc = ok(drawSegment(doc, { at: [0, 1.4, 0], id: 'chest', name: 'chest' }, { at: [0.2, 1.4, 0], id: 'ls', name: 'leftShoulder' }, 'a'));
    doc = ok(drawSegment(doc, { point: 'ls' }, { at: [0.25, 1.1, 0], id: 'le', name: 'leftElbow' }, 'b'));
    doc = ok(lockPoints(doc, new Set(['le']), { point: [0.25, 0, 0], normal: [1, 0, 0] }));
    let n = 0;
    const mirrored = ok(mirrorPoints(doc, new Set(['chest', 'ls', 'le']), { point: [0, 0, 0], normal: [1, 0, 0] }, () => `m${n++}`));
    const { points, segments } = mirrored.scene.skeleton;
    expect(points.slice(3)).toEqual([
      { id: 'm0', name: 'rightShoulder', rest: [-0.2, 1.4, 0], lock: null },
      { id: 'm1', name: 'rightElbow', rest: [-0.25, 1.1, 0], lock: { point: [-0.25, 0, 0], normal: [-1, 0, 0] } },
    ]);
    expect(segments.slice(2)).toEqual([{ id: 'm2', a: 'chest', b: 'm0' }, { id: 'm3', a: 'm0', b: 'm1' }]);
    // Mirroring again makes new names rather than clashing.
    const again = ok(mirrorPoints(mirrored, new Set(['ls']), { point: [0, 0, 0], normal: [1, 0, 0] }, () => `z${n++}`));
    expect(again.scene.skeleton.points.at(-1)!.name).toBe('rightShoulder 2');
    expect(mirrorPoints(doc, new Set(['chest']), { point: [0, 0, 0], normal: [1, 0, 0] }, () => 'x')).toMatchObject({ ok: false, reason: 'nothing to mirror' });
  });

  it('mirror a hand with its rigid body: the copy moves as one too, while a body across the plane with one side unselected is not copied', () => {
    let doc = newDocument('f');
    doc = ok(drawSegment(doc, { at: [0, 1.4, 0], id: 'chest', name: 'chest' }, { at: [0.2, 1.4, 0], id: 'lw', name: 'leftWrist' }, 'a'));
    doc = ok(drawSegment(doc, { point: 'lw' }, { at: [0.3, 1.4, 0.02], id: 'li', name: 'leftIndex' }, 'b'));
    doc = ok(drawSegment(doc, { point: 'lw' }, { at: [0.29, 1.4, -0.03], id: 'lp', name: 'leftPinky' }, 'c'));
    doc = ok(drawSegment(doc, { point: 'chest' }, { at: [-0.2, 1.4, 0], id: 'rw', name: 'rightWrist' }, 'd'));
    const hand = { joint: 'lw', segments: [['lw', 'li'], ['lw', 'lp']] as [string, string][] };
    const shoulders = { joint: 'chest', segments: [['chest', 'lw'], ['chest', 'rw']] as [string, string][] };
    doc = { ...doc, scene: { ...doc.scene, skeleton: { ...doc.scene.skeleton, rigidGroups: [hand, shoulders] } } };
    let n = 0;
    const mirrored = ok(mirrorPoints(doc, new Set(['lw', 'li', 'lp']), { point: [0, 0, 0], normal: [1, 0, 0] }, () => `m${n++}`));
    const names = new Map(mirrored.scene.skeleton.points.map((p) => [p.id, p.name]));
    expect(mirrored.scene.skeleton.rigidGroups!.map((g) => [names.get(g.joint), g.segments.map(([a, b]) => `${names.get(a)}-${names.get(b)}`)])).toEqual([
      ['leftWrist', ['leftWrist-leftIndex', 'leftWrist-leftPinky']],
      ['chest', ['chest-leftWrist', 'chest-rightWrist']],
      ['rightWrist 2', ['rightWrist 2-rightIndex', 'rightWrist 2-rightPinky']],
    ]);
    expect(documentSkeleton(mirrored.scene.skeleton).rigidGroups).toHaveLength(3);
  });

  it('make segments meeting at a point one rigid body, grow it by merging, and remove it', () => {
    let doc = newDocument('f');
    doc = ok(drawSegment(doc, { at: [0, 1, 0], id: 'w', name: 'wrist' }, { at: [0.1, 1, 0], id: 'i', name: 'index' }, 'si'));
    doc = ok(drawSegment(doc, { point: 'w' }, { at: [0.1, 1, 0.03], id: 'm', name: 'middle' }, 'sm'));
    doc = ok(drawSegment(doc, { point: 'w' }, { at: [0.1, 1, -0.03], id: 'p', name: 'pinky' }, 'sp'));
    doc = ok(drawSegment(doc, { point: 'w' }, { at: [0, 0.7, 0], id: 'e', name: 'elbow' }, 'se'));
    doc = ok(drawSegment(doc, { point: 'i' }, { at: [0.15, 1, 0], id: 't', name: 'tip' }, 'st'));
    const two = ok(makeRigidGroup(doc, new Set(['si', 'sm'])));
    expect(two.scene.skeleton.rigidGroups).toEqual([{ joint: 'w', segments: [['w', 'i'], ['w', 'm']] }]);
    expect(documentSkeleton(two.scene.skeleton).rigidGroups).toEqual([{ joint: 0, segments: [0, 1] }]);
    // A knuckle added with one already in the body grows that body rather than making another.
    const three = ok(makeRigidGroup(two, new Set(['sm', 'sp'])));
    expect(three.scene.skeleton.rigidGroups).toEqual([{ joint: 'w', segments: [['w', 'm'], ['w', 'p'], ['w', 'i']] }]);
    // A body at the index point is another body; segments that do not meet at one point, a lone
    // segment and an unknown one are refused.
    expect(ok(makeRigidGroup(three, new Set(['si', 'st']))).scene.skeleton.rigidGroups).toHaveLength(2);
    expect(makeRigidGroup(three, new Set(['sm', 'st']))).toMatchObject({ ok: false, reason: 'not a rigid body' });
    expect(makeRigidGroup(three, new Set(['sm']))).toMatchObject({ ok: false, reason: 'not a rigid body' });
    expect(makeRigidGroup(three, new Set(['sm', 'nope']))).toMatchObject({ ok: false, reason: 'unknown segment' });
    const removed = ok(removeRigidGroup(three, 0));
    expect(removed.scene.skeleton.rigidGroups).toBeUndefined();
    expect(removeRigidGroup(three, 1)).toMatchObject({ ok: false, reason: 'not a rigid body' });
    expect(documentSchema.safeParse(three).success).toBe(true);
  });

  it('let go of a costume piece whose segment they remove: it stands in the world where it was at rest, and the project still loads', () => {
    // Left on a segment that was gone, the project could not be opened again (a deleted forearm
    // took the autosave with it).
    const edits: [string, (doc: ProjectDocument) => SkeletonEditResult][] = [
      ['delete the foot', (doc) => deletePoints(doc, new Set(['foot']))],
      ['delete the shin', (doc) => deleteSegments(doc, new Set(['s2']))],
      ['replace the skeleton', (doc) => replaceSkeleton(doc, { points: [{ id: 'a', name: 'a', rest: [0, 0, 0], lock: null }], segments: [] })],
    ];
    for (const [what, edit] of edits) {
      const before = costumedLeg();
      const r = edit(before);
      if (!r.ok) throw new Error(`${what} refused: ${r.message}`);
      expect(r.note, what).toBe('The costume piece "shin guard" was on a segment that is gone and now stands in the world where it was at rest (Undo puts it back).');
      const [guard, hat] = r.document.scene.objects;
      expect(guard, what).toEqual({ ...before.scene.objects[0], parent: null });
      expect(hat, what).toBe(before.scene.objects[1]);
      expect(documentSchema.safeParse(r.document).success, what).toBe(true);
    }
    const kept = deleteSegments(costumedLeg(), new Set(['s1']));
    expect(kept.ok && kept.note).toBeUndefined();
    expect(kept.ok && kept.document.scene.objects[0].parent).toEqual({ kind: 'segment', id: 's2' });
  });

  it('replace the whole skeleton, dropping poses, and refuse an invalid one', () => {
    const doc = ok(replaceSkeleton(leg(), { points: [{ id: 'a', name: 'a', rest: [0, 0, 0], lock: null }], segments: [] }));
    expect(doc.scene.poses).toEqual({});
    const bad = replaceSkeleton(leg(), { points: [{ id: 'a', name: 'a', rest: [0, 0, 0], lock: null }, { id: 'b', name: 'b', rest: [0, 0, 0], lock: null }], segments: [{ id: 's', a: 'a', b: 'b' }] });
    expect(bad).toMatchObject({ ok: false, reason: 'zero-length segment' });
  });

  it('never leave an invalid document, whatever sequence of edits is tried', () => {
    const cell = fc.integer({ min: -2, max: 2 }).map((k) => k * 0.1);
    const at = fc.tuple(cell, cell, fc.constantFrom(0, 0.1));
    const op = fc.oneof(
      fc.record({ kind: fc.constant('draw' as const), from: fc.oneof(at, fc.nat(20)), to: fc.oneof(at, fc.nat(20)) }),
      fc.record({ kind: fc.constant('move' as const), point: fc.nat(20), to: at }),
      fc.record({ kind: fc.constant('deletePoint' as const), point: fc.nat(20) }),
      fc.record({ kind: fc.constant('deleteSegment' as const), segment: fc.nat(20) }),
      fc.record({ kind: fc.constant('lock' as const), point: fc.nat(20), normal: fc.constantFrom<WorldPoint>([0, 1, 0], [1, 0, 0], [0, 0, 1]) }),
      fc.record({ kind: fc.constant('mirror' as const), point: fc.nat(20) }),
      fc.record({ kind: fc.constant('rename' as const), point: fc.nat(20), name: fc.constantFrom('a', 'b', 'leftA', ' ') }),
      fc.record({ kind: fc.constant('body' as const), segments: fc.array(fc.nat(20), { minLength: 1, maxLength: 4 }) }),
      fc.record({ kind: fc.constant('unbody' as const), index: fc.nat(3) }),
      fc.record({ kind: fc.constant('hang' as const), segment: fc.nat(20) }),
    );
    fc.assert(
      fc.property(fc.array(op, { maxLength: 25 }), (ops) => {
        let doc = newDocument('f');
        let next = 0;
        const id = () => `i${next++}`;
        for (const o of ops) {
          const { points, segments } = doc.scene.skeleton;
          const pt = (k: number) => points[k % Math.max(1, points.length)]?.id ?? 'none';
          const end = (e: number | WorldPoint) => (typeof e === 'number' ? { point: pt(e) } : { at: e, id: id() });
          let r: SkeletonEditResult;
          if (o.kind === 'draw') r = drawSegment(doc, end(o.from), end(o.to), id());
          else if (o.kind === 'move') r = movePoint(doc, pt(o.point), o.to);
          else if (o.kind === 'deletePoint') r = deletePoints(doc, new Set([pt(o.point)]));
          else if (o.kind === 'deleteSegment') r = deleteSegments(doc, new Set([segments[o.segment % Math.max(1, segments.length)]?.id ?? 'none']));
          else if (o.kind === 'lock') r = lockPoints(doc, new Set([pt(o.point)]), { point: [0.05, 0.05, 0.05], normal: o.normal });
          else if (o.kind === 'mirror') r = mirrorPoints(doc, new Set([pt(o.point)]), { point: [0, 0, 0], normal: [1, 0, 0] }, id);
          else if (o.kind === 'body') r = makeRigidGroup(doc, new Set(o.segments.map((k) => segments[k % Math.max(1, segments.length)]?.id ?? 'none')));
          else if (o.kind === 'unbody') r = removeRigidGroup(doc, o.index);
          else if (o.kind === 'hang') {
            // A costume piece on a segment, so that removing segments is tried with pieces on them.
            const seg = segments[o.segment % Math.max(1, segments.length)];
            if (!seg) continue;
            const piece = { ...makeObject(id(), 'piece', { kind: 'sphere', radius: 0.05 }), parent: { kind: 'segment' as const, id: seg.id } };
            r = { ok: true, document: { ...doc, scene: { ...doc.scene, objects: [...doc.scene.objects, piece] } } };
          }
          else r = renamePoint(doc, pt(o.point), o.name);
          if (!r.ok) {
            expect(r.message.length).toBeGreaterThan(0);
            continue;
          }
          doc = r.document;
          const check = documentSchema.safeParse(doc);
          if (!check.success) throw new Error(`${o.kind} left an invalid document: ${JSON.stringify(check.error.issues[0])}`);
          for (const s of doc.scene.skeleton.segments) {
            const a = doc.scene.skeleton.points.find((p) => p.id === s.a)!;
            const b = doc.scene.skeleton.points.find((p) => p.id === s.b)!;
            expect(distance(a.rest, b.rest)).toBeGreaterThan(1e-6);
          }
        }
      }),
      { seed: 56, numRuns: 300 },
    );
  });
});
