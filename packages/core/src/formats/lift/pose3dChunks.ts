import { segmentKey, type Skeleton } from '../../skeleton/skeleton.ts';
import type { FrameSolution } from '../../solve/problem.ts';
import { POSE3D_FORMAT } from './liftSchema.ts';

/**
 * The text of a `flipbook3d.pose3d/1` document, produced lazily in chunks of about `chunkChars`
 * characters, so 10,000 frames of 100 joints never exist as one object tree or one string. The
 * chunks concatenate to valid JSON with one frame per line: joints by name in skeleton order,
 * flips keyed `"a>b"` for every segment, then `residualPx` and `strained`.
 *
 * Numbers are written at full precision (shortest round-trip form). A non-finite coordinate
 * would turn into `null`, so it throws instead: the solver promises finite output.
 */
export function* pose3dChunks(skeleton: Skeleton, solutions: Iterable<FrameSolution>, chunkChars = 1 << 16): Generator<string> {
  const write = pose3dFrameWriter(skeleton);
  let chunk = `{"format":${JSON.stringify(POSE3D_FORMAT)},"frames":[`;
  let index = 0;
  for (const solution of solutions) {
    chunk += `${index ? ',' : ''}\n${write(solution, index)}`;
    index++;
    if (chunk.length >= chunkChars) {
      yield chunk;
      chunk = '';
    }
  }
  yield `${chunk}${index ? '\n' : ''}]}\n`;
}

/**
 * A function writing one frame of `flipbook3d.pose3d/1` as a JSON object. Names and keys are
 * quoted once up front since they repeat in every frame.
 */
export function pose3dFrameWriter(skeleton: Skeleton): (solution: FrameSolution, index: number) => string {
  const jointKeys = skeleton.joints.map((j) => `${JSON.stringify(j.name)}:`);
  const segmentKeys = skeleton.segments.map((_, s) => JSON.stringify(segmentKey(skeleton, s)));
  const jointWhat = jointKeys.map((k) => () => `position for joint ${k.slice(0, -1)}`);
  const finite = (x: number, index: number, what: () => string): number => {
    if (!Number.isFinite(x)) throw new Error(`pose3d: frame ${index} has a non-finite ${what()} (${x})`);
    return x;
  };
  return (solution, index) => {
    const { positions, flips } = solution.pose;
    let joints = '';
    for (let j = 0; j < jointKeys.length; j++) {
      const p = positions[j];
      const what = jointWhat[j];
      // Template literals print numbers as Number#toString does, which is also JSON's form.
      joints += `${j ? ',' : ''}${jointKeys[j]}[${finite(p[0], index, what)},${finite(p[1], index, what)},${finite(p[2], index, what)}]`;
    }
    let flipText = '';
    for (let s = 0; s < segmentKeys.length; s++) flipText += `${s ? ',' : ''}${segmentKeys[s]}:"${flips[s]}"`;
    const strained = solution.strained
      .map((x) => `{"segment":${segmentKeys[x.segment]},"length":${finite(x.length, index, () => 'strained length')}}`)
      .join(',');
    return `{"joints":{${joints}},"flips":{${flipText}},"residualPx":${finite(solution.residualPx, index, () => 'residualPx')},"strained":[${strained}]}`;
  };
}
