/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseDocument, projectPoint, solveAuto, type ProjectDocument } from '@flipbook3d/core';
import { dragSolve, flipOverFrames, framePose, pinSolve, poseRig, sequenceInput, setPose, toEntry } from './posing.ts';
import { changesSince, reuseOf, type SolvedSequence } from './solvedSequence.ts';

/** The demo as shipped: every drawing posed. */
function demo(): ProjectDocument {
  const r = parseDocument(readFileSync(new URL('../../../../examples/jump.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
}

const doc0 = demo();
const rig = poseRig(doc0)!;
const joint = (name: string) => rig.view.skeleton.joints.findIndex((j) => j.name === name);
const thigh = rig.view.skeleton.segments.findIndex((s) => s.a === joint('leftHip') && s.b === joint('leftKnee'));
const [from, to] = [1, 12];

/** The demo solved over frames 2–13, as the app remembers a sequence solve. */
function solved(doc: ProjectDocument): SolvedSequence {
  const { indices, frames, fps } = sequenceInput(rig, doc, from, to);
  const result = solveAuto(rig.problem, frames, { fps });
  return { from, to, frameIds: indices.map((i) => doc.frames[i].id), frames, skeleton: doc.scene.skeleton, camera: doc.scene.camera, result, applied: doc };
}
const last = solved(doc0);
const changes = (doc: ProjectDocument) => {
  const { indices, frames } = sequenceInput(rig, doc, from, to);
  return changesSince(last, doc, indices, frames);
};

describe('what changed since the last sequence solve', () => {
  it('is nothing for the project it solved, and the whole last result can be reused', () => {
    expect(changes(doc0)).toEqual({ segments: [], pins: false });
    expect(reuseOf(last, changes(doc0))).toEqual({ result: last.result, segments: [] });
  });

  it('is the limb flipped, in frames in range, and the re-solve reuses the rest', () => {
    const flipped = flipOverFrames(rig, doc0, thigh, 3, 5).doc;
    expect(changes(flipped)).toEqual({ segments: [thigh], pins: false });
    expect(reuseOf(last, changes(flipped))).toEqual({ result: last.result, segments: [thigh] });
    // A flip outside the range is not the range's business.
    expect(changes(flipOverFrames(rig, doc0, thigh, 15, 16).doc)).toEqual({ segments: [], pins: false });
  });

  it('is a pin, after which nothing is reused (a pin can move the joint the solve walks from)', () => {
    const base = framePose(rig, doc0, 4);
    const pinned = pinSolve(rig, base, joint('leftWrist'));
    const doc = setPose(doc0, 4, toEntry(rig, { ...pinned, positions: pinned.solution.pose.positions }, base.entry));
    expect(changes(doc)).toEqual({ segments: [], pins: true });
    expect(reuseOf(last, changes(doc))).toBeNull();
  });

  it('is unknown after a drag, a drawing unposed, or a new skeleton or camera: the last solve says nothing then', () => {
    const base = framePose(rig, doc0, 4);
    const wrist = joint('leftWrist');
    const w = projectPoint(rig.problem.camera, base.positions[wrist])!;
    const r = dragSolve(rig, base, wrist, [w[0] + 10, w[1]]);
    const dragged = setPose(doc0, 4, toEntry(rig, { ...r, positions: r.solution.pose.positions }, base.entry));
    expect(changes(dragged)).toBeNull();
    expect(changes(setPose(doc0, 4, null))).toBeNull();
    expect(changes({ ...doc0, scene: { ...doc0.scene, skeleton: { ...doc0.scene.skeleton } } })).toBeNull();
    expect(changes({ ...doc0, scene: { ...doc0.scene, camera: { ...doc0.scene.camera } } })).toBeNull();
    expect(reuseOf(last, null)).toBeNull();
  });
});
