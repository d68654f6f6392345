import { cross, direction, normalize, sub, type PixelPoint, type Vec3, type WorldPoint } from '../math/vec3.ts';

/**
 * A look-at camera exactly as `flipbook3d.lift/1` defines it (docs/lift-format.md, a copy of
 * shared/spec/lift-format.md): forward f = normalize(target - position), right r = normalize(f x
 * up), true up u = r x f.
 */
export type Camera = PerspectiveCamera | OrthographicCamera;

interface CameraBase {
  position: WorldPoint;
  target: WorldPoint;
  up: Vec3;
  /** Image width in pixels. */
  width: number;
  /** Image height in pixels. */
  height: number;
}
export interface PerspectiveCamera extends CameraBase {
  projection: 'perspective';
  /** Vertical field of view in degrees. */
  fovY: number;
}
export interface OrthographicCamera extends CameraBase {
  projection: 'orthographic';
  /** World units spanned by the image height. */
  viewHeight: number;
}

/** A viewing ray: `origin + t * direction`, `direction` unit length, t grows away from the camera. */
export interface Ray {
  origin: WorldPoint;
  direction: Vec3;
}

/** The camera's orthonormal frame and pixel scale, precomputed once per camera. */
export interface CameraFrame {
  camera: Camera;
  right: Vec3;
  up: Vec3;
  forward: Vec3;
  /** Perspective: focal length in pixels. Orthographic: pixels per world unit. */
  pixelScale: number;
}

/** Why a camera cannot be used: returned, never thrown, since cameras come from user files. */
export type CameraProblem =
  | 'position-equals-target'
  | 'up-parallel-to-view'
  | 'bad-image-size'
  | 'bad-fov'
  | 'bad-view-height'
  | 'non-finite';

/** Checks a camera for the degenerate cases that would make projection meaningless. */
export function cameraProblem(camera: Camera): CameraProblem | null {
  const nums = [...camera.position, ...camera.target, ...camera.up, camera.width, camera.height];
  nums.push(camera.projection === 'perspective' ? camera.fovY : camera.viewHeight);
  if (!nums.every(Number.isFinite)) return 'non-finite';
  if (!(camera.width > 0 && camera.height > 0)) return 'bad-image-size';
  const d = sub(camera.target, camera.position);
  const dl = Math.hypot(d[0], d[1], d[2]);
  if (!(dl > 0)) return 'position-equals-target';
  const c = cross(d, camera.up);
  const ul = Math.hypot(camera.up[0], camera.up[1], camera.up[2]);
  if (!(Math.hypot(c[0], c[1], c[2]) > 1e-9 * dl * ul)) return 'up-parallel-to-view';
  if (camera.projection === 'perspective') {
    if (!(camera.fovY > 0 && camera.fovY < 180)) return 'bad-fov';
  } else if (!(camera.viewHeight > 0)) return 'bad-view-height';
  return null;
}

/**
 * What is wrong with a degenerate camera, as a file reader reports it: the field at fault (none
 * for a non-finite number, which schemas refuse field by field before this) and why.
 */
export function cameraFieldProblem(camera: Camera): { field: 'width' | 'height' | 'target' | 'up' | 'fovY' | 'viewHeight' | null; detail: string } | null {
  switch (cameraProblem(camera)) {
    case null:
      return null;
    case 'bad-image-size': {
      const field = camera.width > 0 ? 'height' : 'width';
      return { field, detail: `expected a positive number of pixels, got ${camera[field]}` };
    }
    case 'position-equals-target':
      return { field: 'target', detail: 'equals camera.position, so the camera looks nowhere' };
    case 'up-parallel-to-view':
      return { field: 'up', detail: 'is zero or parallel to the viewing direction (target - position)' };
    case 'bad-fov':
      return { field: 'fovY', detail: `expected degrees strictly between 0 and 180, got ${(camera as { fovY: number }).fovY}` };
    case 'bad-view-height':
      return { field: 'viewHeight', detail: `expected a positive number, got ${(camera as { viewHeight: number }).viewHeight}` };
    case 'non-finite':
      return { field: null, detail: 'has a non-finite number' };
  }
}

/**
 * Precomputes a camera's frame. Throws on a degenerate camera: callers at a file boundary
 * check {@link cameraProblem} first and report it as a user error.
 */
export function cameraFrame(camera: Camera): CameraFrame {
  const problem = cameraProblem(camera);
  if (problem) throw new Error(`cameraFrame: degenerate camera (${problem})`);
  const forward = direction(camera.position, camera.target);
  const right = normalize(cross(forward, camera.up));
  const up = cross(right, forward);
  const pixelScale =
    camera.projection === 'perspective'
      ? camera.height / 2 / Math.tan(((camera.fovY / 2) * Math.PI) / 180)
      : camera.height / camera.viewHeight;
  return { camera, right, up, forward, pixelScale };
}

/** Camera-space coordinates [x, y, z] of a world point: x right, y up, z forward (z > 0 in front). */
export function toCameraSpace(frame: CameraFrame, p: WorldPoint): Vec3 {
  return [cameraAxis(frame, p, frame.right), cameraAxis(frame, p, frame.up), cameraAxis(frame, p, frame.forward)];
}

/**
 * A world point's camera-space coordinate along one of the camera's axes, `dot(sub(p, eye),
 * axis)` without the difference's tuple: the solver projects every joint of every frame many
 * times, and those tuples were a tenth of what a solve allocated.
 */
function cameraAxis(frame: CameraFrame, p: WorldPoint, axis: Vec3): number {
  const e = frame.camera.position;
  return (p[0] - e[0]) * axis[0] + (p[1] - e[1]) * axis[1] + (p[2] - e[2]) * axis[2];
}

/** Pixels per scene unit at camera-space depth `z`: the image's scale there (every depth's, orthographic). */
export function pixelsPerUnit(frame: CameraFrame, z: number): number {
  return frame.camera.projection === 'orthographic' ? frame.pixelScale : frame.pixelScale / z;
}

/**
 * Projects a world point to pixels. A perspective point at or behind the camera plane has no
 * image: the result is `null` rather than a mirrored or infinite pixel.
 */
export function projectPoint(frame: CameraFrame, p: WorldPoint): PixelPoint | null {
  const x = cameraAxis(frame, p, frame.right);
  const y = cameraAxis(frame, p, frame.up);
  const { width, height } = frame.camera;
  const s = frame.pixelScale;
  if (frame.camera.projection === 'orthographic') return [width / 2 + s * x, height / 2 - s * y];
  const z = cameraAxis(frame, p, frame.forward);
  if (!(z > 0)) return null;
  return [width / 2 + (s * x) / z, height / 2 - (s * y) / z];
}

/**
 * The viewing ray through a pixel. Perspective rays start at the camera position; orthographic
 * rays start on the camera's plane through `position` and run along the forward axis.
 */
export function pixelRay(frame: CameraFrame, pixel: PixelPoint): Ray {
  const { width, height, position } = frame.camera;
  const s = frame.pixelScale;
  const x = (pixel[0] - width / 2) / s;
  const y = (height / 2 - pixel[1]) / s;
  const { right: r, up: u, forward: f } = frame;
  if (frame.camera.projection === 'orthographic') {
    return {
      origin: [
        position[0] + r[0] * x + u[0] * y,
        position[1] + r[1] * x + u[1] * y,
        position[2] + r[2] * x + u[2] * y,
      ],
      direction: f,
    };
  }
  return {
    origin: position,
    direction: normalize([r[0] * x + u[0] * y + f[0], r[1] * x + u[1] * y + f[1], r[2] * x + u[2] * y + f[2]]),
  };
}

/**
 * The unit viewing direction at a world point: the direction from the eye through it
 * (perspective) or the forward axis (orthographic). Depth along it grows away from the viewer.
 */
export function viewDirectionAt(frame: CameraFrame, p: WorldPoint): Vec3 {
  if (frame.camera.projection === 'orthographic') return frame.forward;
  const d = direction(frame.camera.position, p);
  return d[0] === 0 && d[1] === 0 && d[2] === 0 ? frame.forward : d;
}
