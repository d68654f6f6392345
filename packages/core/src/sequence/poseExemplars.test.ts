import { describe, expect, it } from 'vitest';
import { cameraFrame, projectPoint, viewDirectionAt, type Camera } from '../camera/camera.ts';
import { dot, sub, type WorldPoint } from '../math/vec3.ts';
import { BIPED_JOINTS, BIPED_SEGMENTS } from '../formats/bvh/bipedJoints.ts';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, loadMocapTruth } from '../../test-support/mocapDrawings.ts';
import { heldOutExemplars, mocapExemplars } from '../../test-support/mocapExemplars.ts';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { runAccuracy } from '../../bench/accuracyHarness.ts';
import { bipedExemplars, bipedExemplarsByName } from './bipedExemplars.ts';
import { bipedPriorsByName } from './posePriors.ts';
import { EXEMPLAR_VOTERS, exemplarAwayShares, exemplarsFromPoses, matchExemplars, type ExemplarMatch, type PoseExemplars } from './poseExemplars.ts';

const NB = BIPED_JOINTS.length;
const k = (name: (typeof BIPED_JOINTS)[number]) => BIPED_JOINTS.indexOf(name);
const turn = (p: WorldPoint, angle: number): WorldPoint => [Math.cos(angle) * p[0] + Math.sin(angle) * p[2], p[1], -Math.sin(angle) * p[0] + Math.cos(angle) * p[2]];
const poseOf = (table: PoseExemplars, m: number, mirrored = false): WorldPoint[] =>
  BIPED_JOINTS.map((name, i) => {
    const from = mirrored ? BIPED_JOINTS.indexOf(name.replace(/^left|^right/, (side) => (side === 'left' ? 'right' : 'left')) as typeof name) : i;
    const o = (m * NB + from) * 3;
    return [(mirrored ? -1 : 1) * table.points[o], table.points[o + 1], table.points[o + 2]];
  });

// Three poses a second apart from one walk: one figure, so the table's size is the skeleton's.
const walk = loadMocapTruth(listMocapClips().find((c) => c.file.includes('cmu_02_01_walk_cc'))!, 1, 3, { biped: true });
const ids = BIPED_JOINTS.map((name) => walk.mapping.bipedJoint[name]!);
const table = exemplarsFromPoses(walk.frames.map((pts) => ids.map((id) => pts[id])));
const biped = walk.skeleton;
const camera: Camera = { projection: 'perspective', position: [0.5, 1.2, 5], target: [0, 1, 0], up: [0, 1, 0], fovY: 40, width: 1920, height: 1080 };
const frame = cameraFrame(camera);
const root: WorldPoint = [0.2, 0.95, -0.3];
const drawn = (pose: WorldPoint[], heading: number) => pose.map((q) => sub(turn(q, heading), [-root[0], -root[1], -root[2]]));


describe('exemplarsFromPoses', () => {
  it('moves each pose to its hips and turns its hips line onto +x', () => {
    for (let m = 0; m < table.count; m++) {
      const pose = poseOf(table, m);
      expectVecClose(pose[k('hips')], [0, 0, 0], 1e-7, 'hips');
      expect(Math.abs(pose[k('rightHip')][2] - pose[k('leftHip')][2])).toBeLessThan(1e-6);
      expect(pose[k('rightHip')][0] - pose[k('leftHip')][0]).toBeGreaterThan(0.1);
      // Turning keeps the pose's shape: the knee-to-ankle distance is the capture's.
      const [a, b] = [walk.frames[m][walk.mapping.bipedJoint.leftKnee!], walk.frames[m][walk.mapping.bipedJoint.leftAnkle!]];
      expect(Math.hypot(...sub(pose[k('leftAnkle')], pose[k('leftKnee')]))).toBeCloseTo(Math.hypot(...sub(a, b)), 6);
    }
  });

  it('leaves out poses without hips', () => {
    const pose = poseOf(table, 0);
    expect(exemplarsFromPoses([pose.map((p, i) => (i === k('leftHip') ? undefined : p))]).count).toBe(0);
  });
});

describe('matchExemplars', () => {
  /** A biped whose rest pose is `pose`, and the exemplars of the table for it. */
  const figureOf = (pose: WorldPoint[]) => {
    const figure = makeSkeleton({ joints: BIPED_JOINTS.map((name, i) => ({ name, rest: pose[i] })), segments: BIPED_SEGMENTS.map(([a, b]) => [a, b] as [string, string]) });
    return { rest: pose, prior: { ...bipedExemplarsByName(figure)!, exemplars: table } };
  };
  /** A biped pose's picture, by biped point (the figures' joint ids). */
  const pictureOf = (pose: WorldPoint[]) => pose.map((p) => projectPoint(frame, p)!);
  const placedPoint = (match: ExemplarMatch, i: number) => Array.from(match.placed.subarray(3 * i, 3 * i + 3));

  it('finds the pose drawn, at the heading it was drawn at, set on the root', () => {
    const { rest, prior } = figureOf(poseOf(table, 1));
    const world = drawn(poseOf(table, 1), (70 * Math.PI) / 180);
    const match = matchExemplars(frame, prior, rest, [root], [pictureOf(world)], 30);
    expect(match.matched[0]).toBe(1);
    for (let i = 0; i < NB; i++) expectVecClose(placedPoint(match, i), world[i], 1e-6, BIPED_JOINTS[i]);
  });

  it('finds a pose drawn left for right as the mirror image of the exemplar', () => {
    const { rest, prior } = figureOf(poseOf(table, 2, true));
    const world = drawn(poseOf(table, 2, true), (200 * Math.PI) / 180);
    const match = matchExemplars(frame, prior, rest, [root], [pictureOf(world)], 30);
    for (let i = 0; i < NB; i++) expectVecClose(placedPoint(match, i), world[i], 1e-6, BIPED_JOINTS[i]);
  });

  it("gives each exemplar the figure's limb lengths, keeping its directions", () => {
    // A figure with shins 10% longer than the capture's: the best match is still the pose drawn,
    // its shins as long as the figure's.
    const pose = poseOf(table, 0);
    const longer = pose.map((p): WorldPoint => [p[0], p[1], p[2]]);
    for (const side of ['left', 'right'] as const) {
      const knee = pose[k(`${side}Knee`)], ankle = pose[k(`${side}Ankle`)];
      const shin = sub(ankle, knee);
      for (const j of [k(`${side}Ankle`), k(`${side}Toe`)]) longer[j] = [pose[j][0] + 0.1 * shin[0], pose[j][1] + 0.1 * shin[1], pose[j][2] + 0.1 * shin[2]];
    }
    const { rest, prior } = figureOf(longer);
    const world = drawn(longer, 0);
    const match = matchExemplars(frame, prior, rest, [root], [pictureOf(world)], 30);
    for (let i = 0; i < NB; i++) expectVecClose(placedPoint(match, i), world[i], 1e-6, BIPED_JOINTS[i]);
  });

  it('leaves out a figure that fits no exemplar: one drawn lying down', () => {
    const { rest, prior } = figureOf(poseOf(table, 1));
    const lying = drawn(poseOf(table, 1), 0).map((p): WorldPoint => [p[0], root[1] - (p[2] - root[2]), root[2] + (p[1] - root[1])]);
    const match = matchExemplars(frame, prior, rest, [root], [pictureOf(lying)], 30);
    expect(match.matched[0]).toBe(0);
    expect(match.misfit[0]).toBeGreaterThan(0.45);
    // Standing, the same pose fits but for weak perspective (its points' depths about the root's).
    expect(matchExemplars(frame, prior, rest, [root], [pictureOf(drawn(poseOf(table, 1), 0))], 30).misfit[0]).toBeLessThan(0.05);
  });

  it('matches ten frames a second and leaves frames drawing under four biped points out', () => {
    const { rest, prior } = figureOf(poseOf(table, 0));
    const full = pictureOf(drawn(poseOf(table, 0), 0));
    const few = full.map((p, j) => (j < 3 ? p : undefined));
    const targets = [full, full, full, few, full, full, full, full];
    expect(Array.from(matchExemplars(frame, prior, rest, targets.map(() => root), targets, 30).matched)).toEqual([1, 0, 0, 0, 0, 0, 1, 1]);
    expect(Array.from(matchExemplars(frame, prior, rest, targets.map(() => root), targets.map(() => few), 30).matched)).toEqual([0, 0, 0, 0, 0, 0, 0, 0]);
  });
});

describe('exemplarAwayShares', () => {
  // Frames 0 and 3 matched: at 0, 15 of 20 voters have the left shin away; at 3, 5 do.
  const T = 4;
  const placed = new Float64Array(T * EXEMPLAR_VOTERS * NB * 3);
  const knee: WorldPoint = [0, 0.5, 0];
  const v = viewDirectionAt(frame, knee);
  for (const [t, away] of [[0, 15], [3, 5]]) {
    for (let i = 0; i < EXEMPLAR_VOTERS; i++) {
      const o = (t * EXEMPLAR_VOTERS + i) * NB * 3;
      placed.set(knee, o + 3 * k('leftKnee'));
      const s = i < away ? 0.3 : -0.3;
      placed.set([knee[0] + s * v[0], knee[1] - 0.3 + s * v[1], knee[2] + s * v[2]], o + 3 * k('leftAnkle'));
    }
  }
  const match: ExemplarMatch = { placed, matched: Uint8Array.from([1, 0, 0, 1]), misfit: new Float64Array(T), stride: 3, shares: new Map(), roots: new Float64Array(3 * T) };

  it('is the share of voters with the limb away, linear between matched frames', () => {
    const shares = exemplarAwayShares(frame, match, 'leftKnee', 'leftAnkle');
    expectVecClose(Array.from(shares), [0.75, 0.75 - 1 / 6, 0.75 - 2 / 6, 0.25], 1e-12, 'shares');
    // Away means the ankle deeper than the knee along the view.
    const o = 3 * k('leftAnkle');
    expect(dot(sub([placed[o], placed[o + 1], placed[o + 2]], knee), v)).toBeGreaterThan(0);
  });

  it('leaves frames between matched ones farther apart than the stride without votes', () => {
    const far = exemplarAwayShares(frame, { ...match, stride: 2, shares: new Map() }, 'leftKnee', 'leftAnkle');
    expect([far[0], far[3]]).toEqual([0.75, 0.25]);
    expect(Number.isNaN(far[1]) && Number.isNaN(far[2])).toBe(true);
  });

  it('is NaN where no frame was matched', () => {
    expect(Array.from(exemplarAwayShares(frame, { ...match, matched: new Uint8Array(T), shares: new Map() }, 'leftKnee', 'leftAnkle')).every(Number.isNaN)).toBe(true);
  });
});

describe('the shipped table', () => {
  it('is every shared clip at five poses a second, to the millimetre', () => {
    const shipped = bipedExemplars();
    const fresh = mocapExemplars(listMocapClips());
    expect(shipped.count).toBe(fresh.count);
    let worst = 0;
    for (let i = 0; i < fresh.points.length; i++) {
      if (Number.isNaN(fresh.points[i])) expect(shipped.points[i]).toBeNaN();
      else worst = Math.max(worst, Math.abs(shipped.points[i] - fresh.points[i]));
    }
    expect(worst).toBeLessThanOrEqual(0.0005 + 1e-7);
  });

  it('is offered to a skeleton with the biped names in any case, and only with the hips', () => {
    expect(bipedExemplarsByName(biped)?.joints.leftKnee).toBe(walk.mapping.bipedJoint.leftKnee);
    // Names in another letter case are the biped's too, for the priors as well.
    const shouting = makeSkeleton({ joints: biped.joints.map((j) => ({ ...j, name: j.name.toUpperCase() })), segments: biped.segments.map((sg) => [biped.joints[sg.a].name.toUpperCase(), biped.joints[sg.b].name.toUpperCase()] as [string, string]) });
    expect(bipedExemplarsByName(shouting)?.joints).toEqual(bipedExemplarsByName(biped)?.joints);
    expect(bipedPriorsByName(shouting)).toEqual(bipedPriorsByName(biped));
    const arm = makeSkeleton({ joints: [{ name: 'shoulder', rest: [0, 1, 0] }, { name: 'elbow', rest: [0.3, 1, 0] }], segments: [['shoulder', 'elbow']] });
    expect(bipedExemplarsByName(arm)).toBeNull();
  });
});

describe('auto with exemplars, on a shared clip', () => {
  it('turns a rough drawing of a wide turn the right way round where the limbs alone do not', () => {
    // 5% / 2 px, seen from the side, exemplars from every other performer (the shipped table
    // holds this clip). The measured errors: 153 mm without, 75 with.
    const clip = listMocapClips().find((c) => c.file.includes('cmu_102_01'))!;
    const truth = loadMocapTruth(clip, 30, 150);
    const side = benchmarkCameras(truth).find((c) => c.name === 'side')!.camera;
    const run = (exemplars: boolean) =>
      runAccuracy(truth, side, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 1, { greedy: false, variants: [{ label: 'auto', options: {} }], presses: false, rangePresses: false, freeRoot: false, exemplars })[0].scores;
    expect(heldOutExemplars(clip).count).toBeGreaterThan(500);
    const without = run(false);
    const withThem = run(true);
    expect(without.mpjpe).toBeGreaterThan(0.14);
    expect(withThem.mpjpe).toBeLessThan(0.09);
    expect(withThem.lengthError).toBeLessThan(1e-9);
  });
});
