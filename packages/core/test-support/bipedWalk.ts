import type { Camera } from '../src/camera/camera.ts';
import { add, sub, type WorldPoint } from '../src/math/vec3.ts';
import { BIPED_JOINTS, BIPED_SEGMENTS, type BipedJoint } from '../src/formats/bvh/bipedJoints.ts';
import { bipedTemplate } from '../src/skeleton/templates.ts';

/** QA16's camera for {@link bipedWalk}: perspective, 5 m in front of the figure and a little to its side, 1920x1080. */
export const BIPED_WALK_CAMERA: Camera = { projection: 'perspective', position: [0.5, 1.2, 5], target: [0, 1, 0], up: [0, 1, 0], fovY: 35, width: 1920, height: 1080 };

/** `v` turned by `angle` radians about the unit `axis` (Rodrigues). */
function rotate(axis: WorldPoint, angle: number, v: WorldPoint): WorldPoint {
  const [x, y, z] = axis;
  const c = Math.cos(angle), s = Math.sin(angle), C = 1 - c;
  return [
    (c + x * x * C) * v[0] + (x * y * C - z * s) * v[1] + (x * z * C + y * s) * v[2],
    (y * x * C + z * s) * v[0] + (c + y * y * C) * v[1] + (y * z * C - x * s) * v[2],
    (z * x * C - y * s) * v[0] + (z * y * C + x * s) * v[1] + (c + z * z * C) * v[2],
  ];
}

/**
 * QA16's synthetic walk of the {@link bipedTemplate}: `frames` poses at `fps`, one stride cycle a
 * second, the legs and arms swinging 0.6 rad about the sideways axis, the spine twisting, the
 * whole figure turning slowly about the vertical and bobbing 3 cm. Joint positions in the
 * template's joint order. Fast enough that a limb's third differences at 6-8 drawings a second
 * look like a rough drawing's noise.
 */
export function bipedWalk(frames: number, fps = 24): WorldPoint[][] {
  const skeleton = bipedTemplate();
  const rest = new Map(skeleton.joints.map((j) => [j.name as BipedJoint, j.rest]));
  const parent = new Map(BIPED_SEGMENTS.map(([a, b]) => [b, a]));
  const side: WorldPoint = [1, 0, 0];
  return Array.from({ length: frames }, (_, t) => {
    const ph = (2 * Math.PI * t) / fps;
    const swing: Partial<Record<BipedJoint, [WorldPoint, number]>> = {
      leftHip: [side, 0.6 * Math.sin(ph)],
      rightHip: [side, -0.6 * Math.sin(ph)],
      leftKnee: [side, 0.6 * (0.6 + 0.6 * Math.sin(ph + 1))],
      rightKnee: [side, 0.6 * (0.6 + 0.6 * Math.sin(ph + 1 + Math.PI))],
      leftShoulder: [side, -0.6 * Math.sin(ph)],
      rightShoulder: [side, 0.6 * Math.sin(ph)],
      leftElbow: [side, -0.6 * (0.5 + 0.4 * Math.sin(ph))],
      rightElbow: [side, -0.6 * (0.5 - 0.4 * Math.sin(ph))],
      spine: [[0, 1, 0], 0.2 * Math.sin(ph)],
    };
    const yaw = 0.3 * Math.sin(ph / 4);
    const pos = new Map<BipedJoint, WorldPoint>([['hips', add(rest.get('hips')!, [0, 0.03 * Math.sin(2 * ph), 0])]]);
    // Each joint's chain of rotations, innermost first: its parent's swing, then the parent's chain.
    const chains = new Map<BipedJoint, [WorldPoint, number][]>([['hips', []]]);
    for (const name of BIPED_JOINTS) {
      if (name === 'hips') continue;
      const p = parent.get(name)!;
      const own = swing[p];
      const chain = own ? [own, ...chains.get(p)!] : chains.get(p)!;
      let off = sub(rest.get(name)!, rest.get(p)!);
      for (const [axis, angle] of chain) off = rotate(axis, angle, off);
      pos.set(name, add(pos.get(p)!, rotate([0, 1, 0], yaw, off)));
      chains.set(name, chain);
    }
    return skeleton.joints.map((j) => pos.get(j.name as BipedJoint)!);
  });
}
