import type { Camera } from '../src/camera/camera.ts';
import { segmentKey } from '../src/skeleton/skeleton.ts';
import type { FrameInput } from '../src/solve/problem.ts';
import type { MocapTruth } from './mocapDrawings.ts';

/** A `flipbook3d.lift/1` text of a clip's drawings (see drawMocap), the root pinned in every frame as the drawings pin it. */
export function mocapLiftText(truth: MocapTruth, frames: FrameInput[], camera: Camera): string {
  const names = truth.skeleton.joints.map((j) => j.name);
  return JSON.stringify({
    format: 'flipbook3d.lift/1',
    camera,
    skeleton: {
      joints: truth.skeleton.joints.map((j) => ({ name: j.name, rest: j.rest })),
      segments: truth.skeleton.segments.map((_, s) => segmentKey(truth.skeleton, s).split('>')),
    },
    frames: frames.map((f) => ({
      points: Object.fromEntries(f.targets.flatMap((t, j) => (t ? [[names[j], t]] : []))),
      pins: { [names[truth.root]]: f.pins![truth.root] },
    })),
  });
}
