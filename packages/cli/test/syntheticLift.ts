import { cameraFrame, projectPoint, type OrthographicCamera, type WorldPoint } from '@flipbook3d/core';

/**
 * Test helper: a synthetic `flipbook3d.lift/1` document of any size. A binary tree of joints
 * (joint i hangs from joint (i - 1) >> 1) turns steadily about the vertical axis, seen from 20°
 * above by an orthographic camera, and every frame draws the exact projection of the turned tree,
 * so a correct solve has zero residual and keeps every length. The root is plane-locked as the
 * depth anchor. The raised camera matters: seen level, a joint at the silhouette of its turn can
 * stand still in 2D for a frame and become a second, contradictory anchor; from above, its image
 * then moves vertically instead.
 */
export function syntheticLiftText(frameCount: number, jointCount: number, mode = 'greedy'): string {
  const joints = Array.from({ length: jointCount }, (_, i) => {
    const depth = Math.floor(Math.log2(i + 1));
    const rest: WorldPoint = [(i % 7) * 0.1 - 0.35, 2 - depth * 0.25, ((i * 37) % 11) * 0.02];
    return i === 0 ? { name: 'j0', rest, lock: { point: [0, 0, 0], normal: [0, 0, 1] } } : { name: `j${i}`, rest };
  });
  const segments = joints.slice(1).map((_, k) => [`j${k >> 1}`, `j${k + 1}`]);
  const e = (20 * Math.PI) / 180;
  const camera: OrthographicCamera = {
    projection: 'orthographic',
    position: [0, 1 + 10 * Math.sin(e), 10 * Math.cos(e)],
    target: [0, 1, 0],
    up: [0, 1, 0],
    viewHeight: 4,
    width: 1000,
    height: 1000,
  };
  const view = cameraFrame(camera);
  // Built as text frame by frame: the point of the large test is that nothing needs one huge tree.
  const parts = [`{"format":"flipbook3d.lift/1","camera":${JSON.stringify(camera)},"skeleton":${JSON.stringify({ joints, segments })},"frames":[`];
  for (let f = 0; f < frameCount; f++) {
    const a = 0.002 * f;
    const points: Record<string, [number, number]> = {};
    for (const { name, rest: [x, y, z] } of joints) {
      points[name] = projectPoint(view, [Math.cos(a) * x + Math.sin(a) * z, y, Math.cos(a) * z - Math.sin(a) * x])!;
    }
    parts.push(`${f ? ',' : ''}{"points":${JSON.stringify(points)}}`);
  }
  parts.push(`],"options":{"mode":${JSON.stringify(mode)}}}`);
  return parts.join('');
}
