import type { Camera } from '../src/camera/camera.ts';

/**
 * The sequence tests' front view: orthographic, from (0, 1, 10) towards (0, 1, 0), 4 units of
 * view high on 1000 × 1000 pixels, so a figure about the origin fills it without perspective.
 */
export const FRONT_ORTHO: Camera = {
  projection: 'orthographic',
  position: [0, 1, 10],
  target: [0, 1, 0],
  up: [0, 1, 0],
  viewHeight: 4,
  width: 1000,
  height: 1000,
};
