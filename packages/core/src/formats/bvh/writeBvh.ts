import { quatConjugate, quatIdentity, quatMultiply, quatRotate, quatToEuler, type Degrees, type Quat } from '../../math/quat.ts';
import { distance, length, scale, sub, type Vec3, type WorldPoint } from '../../math/vec3.ts';
import { segmentFrames } from '../../skeleton/segmentFrames.ts';
import type { JointId, Skeleton } from '../../skeleton/skeleton.ts';
import { spanningTree } from '../../skeleton/spanningTree.ts';
import { checkMotion, figureHeight, type JointMotion } from '../checkMotion.ts';
import { BVH_UP_AXES, toBvhAxes, type BvhUpAxis } from './bvhUpAxis.ts';
import { exportJointNames, exportRoot, uniqueToken, type JointNaming } from '../jointNames.ts';

/** Options for {@link writeBvh}; every field has a default in {@link BVH_WRITE_DEFAULTS}. */
export interface BvhWriteOptions {
  /** Root of the hierarchy; default `hips` under the Mixamo naming, else the skeleton's most central joint. */
  root: JointId | undefined;
  /** Joint names: the skeleton's own, or Mixamo names (`mixamorig:Hips`…) for biped points. */
  naming: JointNaming;
  /** File units per scene unit: 100 writes centimetres from metres. */
  unitScale: number;
  /** The file's up axis. `'Z'` maps scene (x, y, z) to file (x, -z, y), a right-handed turn ({@link toBvhAxes}). */
  upAxis: BvhUpAxis;
  /** Digits after the decimal point for offsets, positions and angles. */
  decimals: number;
  /**
   * A joint whose distance from its tree parent departs from the rest length by more than this
   * fraction of the figure height, in any frame, gets position channels (see {@link writeBvh});
   * `Infinity` never adds them.
   */
  stretchTolerance: number;
}

export const BVH_WRITE_DEFAULTS: BvhWriteOptions = {
  root: undefined,
  naming: 'skeleton',
  unitScale: 1,
  upAxis: 'Y',
  decimals: 6,
  stretchTolerance: 1e-6,
};

/** What {@link writeBvh} wrote. */
export interface BvhWriteResult {
  text: string;
  /** Segments left out of the hierarchy to break cycles, as `"a>b"` keys. */
  brokenSegments: string[];
  /** By joint id: the name of that joint's JOINT (or ROOT) in the file. */
  jointNames: string[];
  /** Names of the non-root joints that got position channels because the motion stretches their segment. */
  stretchedJoints: string[];
}

/**
 * The Euler order of every rotation channel. Z·X·Y puts gimbal lock at ±90° of pitch about X,
 * which mocap rarely reaches at the root, where Z·Y·X would lock at a quarter turn of heading.
 */
const ORDER = 'ZXY';
const ROTATION_CHANNELS = 'Zrotation Xrotation Yrotation';

/** A node of the written hierarchy. */
interface BvhNode {
  name: string;
  offset: Vec3;
  /** Whether the node has position channels (a root). */
  moves: boolean;
  /** The node's world rotation in frame `f`. */
  rotation: (f: number) => Quat;
  /** The world point the node sits at in frame `f`, for nodes that move. */
  position: (f: number) => WorldPoint;
  children: BvhNode[];
  endSite: Vec3 | null;
}

/**
 * Writes a point skeleton's motion as BVH.
 *
 * Hierarchy: the {@link spanningTree} (cycles broken, reported in `brokenSegments`). Every joint is
 * a JOINT with its own name; a joint's node sits at that joint and its rotation turns the rest
 * segment to its first child onto the current one. A BVH node has one rotation for all its
 * children, but a point skeleton's children move independently, so every further child `c` of a
 * joint `p` hangs from its own zero-offset node `p>c` whose rotation turns segment p→c. Leaves
 * get an End Site a quarter of their segment beyond them. Rotations are {@link segmentFrames}'
 * twist-minimising frames, so joints do not spin.
 *
 * The ROOT has OFFSET 0 0 0 and six channels (position, then Z X Y rotation); every other JOINT
 * has three (`Zrotation Xrotation Yrotation`, R = Rz·Rx·Ry). Offsets are rest segment vectors
 * (the root's children: rest position minus the root's rest position). A skeleton with several
 * connected parts gets a still ROOT `flipbook_root` at the origin whose part roots have six
 * channels each. Re-reading the file with forward kinematics puts every joint where `motion`
 * put it, to the printed precision.
 *
 * Stretch: rotations alone cannot change a segment's length, and motion that does (a biped
 * taken from a rig with skipped bones, an unsolved drawing) would come back wrong. A joint whose
 * segment length departs from the rest length by more than `stretchTolerance` gets six channels
 * too, with OFFSET 0 0 0 and its whole parent-frame translation in the position channels —
 * readers disagree on whether position channels add to the OFFSET (three.js) or replace it
 * (Blender), and with a zero OFFSET both read the same point. Such joints are listed in
 * `stretchedJoints`; motion that keeps its lengths gets none.
 *
 * @example
 * const { text, brokenSegments } = writeBvh(skeleton, { frames, fps: 24 }, { naming: 'mixamo', unitScale: 100 });
 */
export function writeBvh(skeleton: Skeleton, motion: JointMotion, options: Partial<BvhWriteOptions> = {}): BvhWriteResult {
  const opts = { ...BVH_WRITE_DEFAULTS, ...options };
  checkMotion('writeBvh', skeleton, motion);
  if (skeleton.joints.length === 0) throw new Error('writeBvh: the skeleton has no joints');
  if (!(Number.isFinite(opts.unitScale) && opts.unitScale > 0)) {
    throw new Error(`writeBvh: unitScale must be a positive number, got ${opts.unitScale}`);
  }
  if (!BVH_UP_AXES.includes(opts.upAxis)) throw new Error(`writeBvh: upAxis must be ${BVH_UP_AXES.join(' or ')}, got ${JSON.stringify(opts.upAxis)}`);
  if (!(Number.isInteger(opts.decimals) && opts.decimals >= 0 && opts.decimals <= 15)) {
    throw new Error(`writeBvh: decimals must be an integer 0..15, got ${opts.decimals}`);
  }
  const toFile = (p: WorldPoint): WorldPoint => scale(toBvhAxes(p, opts.upAxis), opts.unitScale);
  const fileSkeleton: Skeleton = {
    joints: skeleton.joints.map((j) => ({ name: j.name, rest: toFile(j.rest) })),
    segments: skeleton.segments,
  };
  const frames = motion.frames.map((pos) => pos.map(toFile));
  const tree = spanningTree(fileSkeleton, exportRoot(skeleton, opts.naming, opts.root));
  const q = segmentFrames(fileSkeleton, tree, frames);
  const rest = fileSkeleton.joints.map((j) => j.rest);

  const taken = new Set<string>();
  const multiPart = tree.roots.length > 1;
  const rootName = multiPart ? uniqueToken('flipbook_root', taken) : '';
  const names = exportJointNames(skeleton, opts.naming, taken);
  const height = figureHeight(fileSkeleton);
  const tail = Math.max(height * 0.05, 1e-3 * opts.unitScale);
  const stretchy = fileSkeleton.joints.map((_, j) => {
    const p = tree.parent[j];
    if (p < 0) return false;
    const restLength = distance(rest[j], rest[p]);
    return frames.some((pos) => Math.abs(distance(pos[j], pos[p]) - restLength) > opts.stretchTolerance * height);
  });

  /** Rotation of joint j's own node: its first child's segment frame, or its own for a leaf. */
  const jointRotation = (j: JointId) => {
    const lead = tree.children[j][0] ?? j;
    return (f: number) => q[f][lead];
  };
  const jointNode = (j: JointId, offset: Vec3, moves: boolean): BvhNode => {
    const kids = tree.children[j];
    const node: BvhNode = {
      name: names[j],
      offset,
      moves,
      rotation: jointRotation(j),
      position: (f) => frames[f][j],
      children: [],
      endSite: null,
    };
    kids.forEach((c, i) => {
      const child = stretchy[c] ? jointNode(c, [0, 0, 0], true) : jointNode(c, sub(rest[c], rest[j]), false);
      if (i === 0) {
        node.children.push(child);
        return;
      }
      node.children.push({
        name: uniqueToken(`${names[j]}>${names[c]}`, taken),
        offset: [0, 0, 0],
        moves: false,
        rotation: (f) => q[f][c],
        position: (f) => frames[f][j],
        children: [child],
        endSite: null,
      });
    });
    if (kids.length === 0) {
      const p = tree.parent[j];
      const seg = p >= 0 ? sub(rest[j], rest[p]) : ([0, 0, 0] as Vec3);
      node.endSite = length(seg) > 0 ? scale(seg, 0.25) : [0, tail, 0];
    }
    return node;
  };

  const root: BvhNode = multiPart
    ? {
        name: rootName,
        offset: [0, 0, 0],
        moves: true,
        rotation: () => quatIdentity(),
        position: () => [0, 0, 0],
        children: tree.roots.map((r) => jointNode(r, [0, 0, 0], true)),
        endSite: null,
      }
    : jointNode(tree.roots[0], [0, 0, 0], true);

  const fmt = (v: number): string => {
    const s = v.toFixed(opts.decimals);
    return Number(s) === 0 ? (0).toFixed(opts.decimals) : s;
  };
  const lines: string[] = ['HIERARCHY'];
  const flat: { node: BvhNode; parent: BvhNode | null }[] = [];
  const writeNode = (node: BvhNode, parent: BvhNode | null, depth: number): void => {
    const pad = '\t'.repeat(depth);
    flat.push({ node, parent });
    lines.push(`${pad}${parent ? 'JOINT' : 'ROOT'} ${node.name}`, `${pad}{`);
    lines.push(`${pad}\tOFFSET ${node.offset.map(fmt).join(' ')}`);
    lines.push(
      node.moves
        ? `${pad}\tCHANNELS 6 Xposition Yposition Zposition ${ROTATION_CHANNELS}`
        : `${pad}\tCHANNELS 3 ${ROTATION_CHANNELS}`,
    );
    for (const c of node.children) writeNode(c, node, depth + 1);
    if (node.endSite) {
      lines.push(`${pad}\tEnd Site`, `${pad}\t{`, `${pad}\t\tOFFSET ${node.endSite.map(fmt).join(' ')}`, `${pad}\t}`);
    }
    lines.push(`${pad}}`);
  };
  writeNode(root, null, 0);

  lines.push('MOTION', `Frames: ${frames.length}`, `Frame Time: ${(1 / motion.fps).toPrecision(10)}`);
  const previous: ([Degrees, Degrees, Degrees] | null)[] = flat.map(() => null);
  for (let f = 0; f < frames.length; f++) {
    const values: string[] = [];
    flat.forEach(({ node, parent }, i) => {
      if (node.moves) {
        // Moving nodes have OFFSET 0, so the channels hold the whole translation in the parent's frame.
        const t = parent
          ? quatRotate(quatConjugate(parent.rotation(f)), sub(node.position(f), parent.position(f)))
          : node.position(f);
        values.push(...t.map(fmt));
      }
      const local = parent ? quatMultiply(quatConjugate(parent.rotation(f)), node.rotation(f)) : node.rotation(f);
      const angles = continuousEuler(quatToEuler(local, ORDER), previous[i]);
      previous[i] = angles;
      values.push(...angles.map(fmt));
    });
    lines.push(values.join(' '));
  }
  return {
    text: lines.join('\n') + '\n',
    brokenSegments: tree.brokenSegments,
    jointNames: names,
    stretchedJoints: names.filter((_, j) => stretchy[j]),
  };
}

/**
 * Of the two Euler triples for the same Z·X·Y rotation — (z, x, y) and (z+180, 180−x, y+180) —
 * each unwrapped by whole turns towards the previous frame's angles, the one nearer to them, so
 * the channels do not jump by 360° from frame to frame.
 */
function continuousEuler(angles: [Degrees, Degrees, Degrees], prev: [Degrees, Degrees, Degrees] | null): [Degrees, Degrees, Degrees] {
  if (!prev) return angles;
  const unwrap = (a: number, ref: number) => a - 360 * Math.round((a - ref) / 360);
  const near = (t: [number, number, number]): [Degrees, Degrees, Degrees] => [
    unwrap(t[0], prev[0]),
    unwrap(t[1], prev[1]),
    unwrap(t[2], prev[2]),
  ];
  const a = near(angles);
  const b = near([angles[0] + 180, 180 - angles[1], angles[2] + 180]);
  const dist = (t: number[]) => Math.abs(t[0] - prev[0]) + Math.abs(t[1] - prev[1]) + Math.abs(t[2] - prev[2]);
  return dist(b) < dist(a) ? b : a;
}
