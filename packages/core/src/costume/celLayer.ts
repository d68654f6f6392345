import { cameraFrame, type Camera } from '../camera/camera.ts';
import { eulerXYZFromQuat } from '../math/mat4.ts';
import { quatFromBasis } from '../math/quat.ts';
import { scale, sub, type Vec3 } from '../math/vec3.ts';
import type { Shape } from '../document/objectSchema.ts';
import type { ProjectDocument } from '../document/schema.ts';
import { drawingAtTime } from '../document/timeline.ts';

/** A cel layer object's shape. */
export type CelShape = Extract<Shape, { kind: 'cel' }>;

/**
 * The drawing a cel layer shows at screen time `time` (screen frames): the one on screen at
 * `time − offset`, so it follows the flipbook's exposures (a drawing held on twos stays two
 * frames). Before the first drawing it shows the first, after the last the last, like the sheet.
 */
export function celDrawingAt(doc: ProjectDocument, shape: CelShape, time: number): number {
  return drawingAtTime(doc, time - shape.offset);
}

/**
 * The cel's rectangle in its local frame: `width` as given, `height` from the drawing camera's
 * aspect, so the sheet is neither squashed nor stretched. Metres in 3D, screen heights as an
 * overlay. The sheet's centre sits at the origin and its top-left corner at (−width/2, +height/2):
 * sheet +v runs down, local +Y up.
 */
export function celSize(doc: ProjectDocument, shape: CelShape): { width: number; height: number } {
  const { width, height } = doc.scene.camera;
  return { width: shape.width, height: (shape.width * height) / width };
}

/**
 * Where a cel goes so that, seen through the drawing camera, it covers the sheet exactly: centred
 * on the camera's target, facing the camera (local +X its right, +Y its true up), as wide as the
 * camera sees at that distance. Each stroke then lies on the viewing ray of the pixel it was drawn
 * at, so the cel starts out as the light table's drawing, now an object in the scene.
 */
export function celOnDrawingPlane(camera: Camera): { position: Vec3; rotation: Vec3; width: number } {
  const frame = cameraFrame(camera);
  const distance = Math.hypot(...sub(camera.target, camera.position));
  const viewHeight = camera.projection === 'perspective' ? 2 * distance * Math.tan((camera.fovY * Math.PI) / 360) : camera.viewHeight;
  const rotation = eulerXYZFromQuat(quatFromBasis(frame.right, frame.up, scale(frame.forward, -1)));
  return { position: [...camera.target], rotation, width: (viewHeight * camera.width) / camera.height };
}
