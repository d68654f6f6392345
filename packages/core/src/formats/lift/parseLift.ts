import { cameraFieldProblem, type Camera } from '../../camera/camera.ts';
import { distance, type PixelPoint, type Vec3, type WorldPoint } from '../../math/vec3.ts';
import type { Flip } from '../../skeleton/pose.ts';
import type { RigidGroup } from '../../skeleton/rigidGroups.ts';
import { makeSkeleton, type Joint, type JointId, type SegmentId, type Skeleton } from '../../skeleton/skeleton.ts';
import type { FrameInput } from '../../solve/problem.ts';
import type { SkeletonView } from '../../document/documentSkeleton.ts';
import type { ProjectDocument } from '../../document/schema.ts';
import { MIN_SEGMENT_LENGTH } from '../../document/sceneProblems.ts';
import type { LiftMode } from '../../sequence/solveSequence.ts';
import { fieldError, formatPath, issueMessage } from './issueMessage.ts';
import { liftSchema, type LiftFile } from './liftSchema.ts';
import { parseJson, type ParseResult } from './parseJson.ts';

/** A `flipbook3d.lift/1` file converted to the solver's types, ready for `solveSequence`. */
export interface LiftInput {
  skeleton: Skeleton;
  camera: Camera;
  /** One per input frame, indexed by joint and segment id. */
  frames: FrameInput[];
  /** `options.mode`, `auto` when the file does not say. */
  mode: LiftMode;
  /** A project's drawings per second (`auto`'s motion priors); a lift file has none, and `auto`'s default applies. */
  fps?: number;
  /** A project's rigid groups (see {@link liftFromProject}); a lift file has none. */
  rigidGroups?: RigidGroup[];
  /** A project input itself, to write the solved poses back into (see `LiftOutput.project`). */
  project?: { doc: ProjectDocument; view: SkeletonView; indices: number[] };
}

/**
 * Reads the text of a `flipbook3d.lift/1` file. Never throws on bad input: invalid JSON, a shape
 * that does not match the format, an unknown joint, a non-finite number or a degenerate camera
 * come back as one message naming the field, e.g. `frames[3].points.knee: expected [u, v], got
 * an array of 1`.
 *
 * Flip keys must follow the skeleton's own direction: for a segment declared `["knee",
 * "ankle"]` the key is `"knee>ankle"`. The reversed key `"ankle>knee"` is refused with a message
 * saying so, because `toward`/`away` are defined from the key's first joint and the reversed
 * statement is not simply the opposite one under perspective (both ends can be "away" from each
 * other's viewing ray), so it cannot be converted without the solved pose.
 */
export function parseLift(text: string): ParseResult<LiftInput> {
  const json = parseJson(text);
  return json.ok ? liftFromJson(json.value) : json;
}

/** {@link parseLift} for a value already parsed from JSON. */
export function liftFromJson(value: unknown): ParseResult<LiftInput> {
  const checked = liftSchema.safeParse(value, { error: fieldError });
  if (!checked.success) return { ok: false, error: issueMessage(checked.error.issues[0]) };
  // The checked shape holds for `value` itself (the schema has no transforms or defaults). Reading
  // `value` rather than zod's copy sees every key as written: zod's records skip a "__proto__"
  // key, which must come out as an unknown joint instead of vanishing.
  const file = value as LiftFile;
  try {
    const camera = file.camera as Camera;
    checkCamera(camera);
    const skeleton = skeletonOf(file.skeleton);
    const frames = framesOf(file.frames, skeleton);
    return { ok: true, value: { skeleton, camera, frames, mode: file.options?.mode ?? 'auto' } };
  } catch (e) {
    if (e instanceof LiftFieldError) return { ok: false, error: e.message };
    throw e;
  }
}

/** Bad input found after the shape check; caught in {@link liftFromJson}, never escapes. */
class LiftFieldError extends Error {
  constructor(path: readonly PropertyKey[], detail: string) {
    super(`${formatPath(path)}: ${detail}`);
  }
}

function checkCamera(camera: Camera): void {
  const problem = cameraFieldProblem(camera);
  if (problem) throw new LiftFieldError(problem.field ? ['camera', problem.field] : ['camera'], problem.detail);
}

function skeletonOf(spec: LiftFile['skeleton']): Skeleton {
  const byName = new Map<string, number>();
  const joints = spec.joints.map((j, i): Joint => {
    const at = ['skeleton', 'joints', i, 'name'];
    const earlier = byName.get(j.name);
    if (earlier !== undefined) throw new LiftFieldError(at, `duplicate joint name ${JSON.stringify(j.name)} (also skeleton.joints[${earlier}])`);
    if (j.name.includes('>')) throw new LiftFieldError(at, `must not contain ">", which separates the joints of a segment key "a>b"`);
    if (j.name === '__proto__') throw new LiftFieldError(at, '"__proto__" cannot be a joint name');
    byName.set(j.name, i);
    if (!j.lock) return { name: j.name, rest: j.rest };
    return { name: j.name, rest: j.rest, lock: { point: j.lock.point, normal: unitNormal(j.lock.normal, i) } };
  });
  const seen = new Map<string, number>();
  spec.segments.forEach(([a, b], s) => {
    if (!byName.has(a)) throw new LiftFieldError(['skeleton', 'segments', s, 0], `unknown joint ${JSON.stringify(a)}`);
    if (!byName.has(b)) throw new LiftFieldError(['skeleton', 'segments', s, 1], `unknown joint ${JSON.stringify(b)}`);
    if (a === b) throw new LiftFieldError(['skeleton', 'segments', s], `joins ${JSON.stringify(a)} to itself`);
    // Two segments between the same joints would share a flip key (in one direction or the other).
    const pair = a < b ? `${a}>${b}` : `${b}>${a}`;
    const earlier = seen.get(pair);
    if (earlier !== undefined) {
      throw new LiftFieldError(['skeleton', 'segments', s], `joins ${JSON.stringify(a)} and ${JSON.stringify(b)} again (as skeleton.segments[${earlier}] does)`);
    }
    seen.set(pair, s);
    // As a project's skeleton (see skeletonProblems): a segment without length has no direction to solve.
    const length = distance(joints[byName.get(a)!].rest, joints[byName.get(b)!].rest);
    if (!(length >= MIN_SEGMENT_LENGTH)) {
      throw new LiftFieldError(['skeleton', 'segments', s], `joins ${JSON.stringify(a)} and ${JSON.stringify(b)}, whose rest positions are ${length} apart (at least ${MIN_SEGMENT_LENGTH} needed)`);
    }
  });
  return makeSkeleton({ joints, segments: spec.segments });
}

// Scaling by the largest component first keeps the square root finite for normals like [1e200, 0, 0].
function unitNormal(n: Vec3, joint: number): Vec3 {
  const m = Math.max(Math.abs(n[0]), Math.abs(n[1]), Math.abs(n[2]));
  if (m === 0) throw new LiftFieldError(['skeleton', 'joints', joint, 'lock', 'normal'], 'is the zero vector, which defines no plane');
  const x = n[0] / m;
  const y = n[1] / m;
  const z = n[2] / m;
  const l = Math.sqrt(x * x + y * y + z * z);
  return [x / l, y / l, z / l];
}

function framesOf(frames: LiftFile['frames'], skeleton: Skeleton): FrameInput[] {
  const n = skeleton.joints.length;
  const jointId = new Map<string, JointId>(skeleton.joints.map((j, i) => [j.name, i]));
  const segmentId = new Map<string, SegmentId>();
  const reversed = new Map<string, string>();
  skeleton.segments.forEach((seg, s) => {
    const a = skeleton.joints[seg.a].name;
    const b = skeleton.joints[seg.b].name;
    segmentId.set(`${a}>${b}`, s);
    reversed.set(`${b}>${a}`, `${a}>${b}`);
  });
  const joint = (path: PropertyKey[], name: string): JointId => {
    const id = jointId.get(name);
    if (id === undefined) throw new LiftFieldError(path, 'no joint of that name in skeleton.joints');
    return id;
  };
  const segment = (path: PropertyKey[], key: string): SegmentId => {
    const id = segmentId.get(key);
    if (id !== undefined) return id;
    const declared = reversed.get(key);
    if (declared !== undefined) {
      throw new LiftFieldError(path, `the skeleton declares this segment as ${JSON.stringify(declared)}; flips are keyed in that direction`);
    }
    const cut = key.indexOf('>');
    if (cut < 0) throw new LiftFieldError(path, 'expected a segment key "a>b"');
    const [a, b] = [key.slice(0, cut), key.slice(cut + 1)];
    for (const name of [a, b]) if (!jointId.has(name)) throw new LiftFieldError(path, `unknown joint ${JSON.stringify(name)}`);
    throw new LiftFieldError(path, `no segment joins ${JSON.stringify(a)} and ${JSON.stringify(b)}`);
  };

  return frames.map((f, i): FrameInput => {
    const targets = new Array<PixelPoint | undefined>(n).fill(undefined);
    for (const name of Object.keys(f.points)) targets[joint(['frames', i, 'points', name], name)] = f.points[name];
    const frame: FrameInput = { targets };
    if (f.pins) {
      const pins = new Array<WorldPoint | undefined>(n).fill(undefined);
      for (const name of Object.keys(f.pins)) pins[joint(['frames', i, 'pins', name], name)] = f.pins[name];
      frame.pins = pins;
    }
    if (f.flips) {
      const flips = new Array<Flip | undefined>(skeleton.segments.length).fill(undefined);
      for (const key of Object.keys(f.flips)) flips[segment(['frames', i, 'flips', key], key)] = f.flips[key];
      frame.flips = flips;
    }
    return frame;
  });
}
