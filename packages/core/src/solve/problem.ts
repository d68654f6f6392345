import { cameraFrame, type Camera, type CameraFrame } from '../camera/camera.ts';
import type { PixelPoint, WorldPoint } from '../math/vec3.ts';
import type { Flip, Pose } from '../skeleton/pose.ts';
import { skeletonTopology, type JointId, type SegmentId, type Skeleton, type SkeletonTopology } from '../skeleton/skeleton.ts';

/** Everything about a solve that does not change from frame to frame. */
export interface SolveProblem {
  skeleton: Skeleton;
  topology: SkeletonTopology;
  camera: CameraFrame;
}

/** Builds a {@link SolveProblem}; throws on a degenerate camera (validate user cameras first). */
export function makeProblem(skeleton: Skeleton, camera: Camera): SolveProblem {
  return { skeleton, topology: skeletonTopology(skeleton), camera: cameraFrame(camera) };
}

/** One frame's drawing and the animator's explicit choices for it. */
export interface FrameInput {
  /** Drawn pixel position by joint id; `undefined` where the joint is not drawn this frame. */
  targets: (PixelPoint | undefined)[];
  /** 3D pins for this frame only, by joint id. */
  pins?: (WorldPoint | undefined)[];
  /** Explicit toward/away choices by segment id; they override the inherited state. */
  flips?: (Flip | undefined)[];
  /**
   * Relative importance of each drawn point in the refine pass (default 1). The app raises the
   * dragged node's weight so it follows the cursor while its neighbours give way.
   */
  weights?: number[];
}

/** What a frame inherits from the frame before it (for frame 0: the rest pose and its projection). */
export interface PreviousFrame {
  pose: Pose;
  /** The previous frame's drawn points, to detect points that did not move in 2D. */
  targets: (PixelPoint | undefined)[];
}

/** A segment whose length the solver could not keep, with the length it ended at. */
export interface StrainedSegment {
  segment: SegmentId;
  length: number;
}

/** The solved frame, with the diagnostics every caller (CLI, app) reports. */
export interface FrameSolution {
  pose: Pose;
  /** RMS pixel distance between drawn points and the projections of their joints (0 if none drawn). */
  residualPx: number;
  strained: StrainedSegment[];
  /** Parts with no anchor, whose depth was kept from the previous frame at this joint. */
  depthKeptAt: JointId[];
}
