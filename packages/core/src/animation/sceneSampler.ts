import type { Camera } from '../camera/camera.ts';
import { documentSkeleton, type SkeletonView } from '../document/documentSkeleton.ts';
import type { SceneObject } from '../document/objectSchema.ts';
import type { ProjectDocument, Stroke } from '../document/schema.ts';
import { sceneMotion } from '../document/sceneMotion.ts';
import { drawingAtTime, drawingStart } from '../document/timeline.ts';
import { mat4Compose, mat4Identity, mat4Multiply, mat4TransformPoint, mat4TransformVector, quatFromEulerXYZ, type Mat4 } from '../math/mat4.ts';
import { add, normalize, type Vec3, type WorldPoint } from '../math/vec3.ts';
import { attachmentMatrix, segmentMotion, type SegmentMotion } from '../costume/segmentAttachment.ts';
import { celDrawingAt, celSize } from '../costume/celLayer.ts';
import { sampleTrack } from './sampleTrack.ts';

/** One object at one time. */
export interface SampledObject {
  object: SceneObject;
  /** Relative to the parent (object, segment rest-to-current motion, or world). */
  local: Mat4;
  /** Object space to world space. */
  world: Mat4;
  /** Shown: its own visibility and every ancestor's. */
  visible: boolean;
  /** sRGB red, green, blue, 0..1. */
  color: Vec3;
  /** For a cel layer: what it shows now. Null for every other kind of object. */
  cel: SampledCel | null;
}

/** A cel layer at one time: its drawing, that drawing's strokes on its layer, and where the sheet goes. */
export interface SampledCel {
  /** Index of the drawing shown. */
  drawing: number;
  /** Its strokes on the cel's layer, bottom to top, in sheet pixels. */
  strokes: readonly Stroke[];
  /** The sheet's size in pixels (the drawing camera's image). */
  sheet: { width: number; height: number };
  /** The cel's rectangle in its local frame (see celSize). */
  size: { width: number; height: number };
}

/** The whole scene at one time. */
export interface SampledScene {
  time: number;
  /** The drawing on screen. */
  drawing: number;
  /** Joint positions of the skeleton on screen, by joint index of {@link SceneSampler.skeleton}. */
  pose: WorldPoint[];
  /** Every object, parents before children. */
  objects: SampledObject[];
  byId: Map<string, SampledObject>;
}

/** Samples a document's scene at any screen time; build once per document version. */
export interface SceneSampler {
  skeleton: SkeletonView;
  /** Skeleton positions per drawing, as the exporters use them (see {@link sceneSampler}). */
  drawingPoses: WorldPoint[][];
  /** Segment rest-to-current motion per drawing. */
  motion: SegmentMotion | null;
  /**
   * The scene at screen time `time`. `pose` (joint positions by index of `skeleton`) replaces the
   * drawing's pose for the skeleton and what rides on its segments — the app's playback passes the
   * inbetween at a time between screen frames; without it, the drawing on screen's pose.
   */
  sample(time: number, pose?: WorldPoint[]): SampledScene;
}

/** `#rrggbb` as sRGB components 0..1. */
export function hexToRgb(hex: string): Vec3 {
  const n = parseInt(hex.slice(1), 16);
  return [((n >> 16) & 255) / 255, ((n >> 8) & 255) / 255, (n & 255) / 255];
}

/** sRGB components 0..1 as `#rrggbb` (clamped, rounded). */
export function rgbToHex(rgb: Vec3): string {
  const byte = (c: number) => Math.round(Math.max(0, Math.min(1, c)) * 255).toString(16).padStart(2, '0');
  return `#${byte(rgb[0])}${byte(rgb[1])}${byte(rgb[2])}`;
}

/** The object's transform relative to its parent at `time`: keyed channels override its own values. */
export function localMatrix(o: SceneObject, time: number): Mat4 {
  const p = (sampleTrack(o.tracks.position, time) ?? o.transform.position) as Vec3;
  const r = (sampleTrack(o.tracks.rotation, time) ?? o.transform.rotation) as Vec3;
  const s = (sampleTrack(o.tracks.scale, time) ?? o.transform.scale) as Vec3;
  return mat4Compose(p, quatFromEulerXYZ(r), s);
}

/**
 * Objects ordered parents first. An object whose parent is missing (or in a loop, which a
 * validated document has not) is treated as hanging from the world.
 */
export function objectsInParentOrder(objects: readonly SceneObject[]): SceneObject[] {
  const byId = new Map(objects.map((o) => [o.id, o]));
  const placed = new Set<string>();
  const out: SceneObject[] = [];
  const visit = (o: SceneObject, depth: number) => {
    if (placed.has(o.id)) return;
    const parent = o.parent?.kind === 'object' ? byId.get(o.parent.id) : undefined;
    if (parent && depth < objects.length) visit(parent, depth + 1);
    placed.add(o.id);
    out.push(o);
  };
  for (const o of objects) visit(o, 0);
  return out;
}

/**
 * Prepares sampling: the skeleton on each drawing exactly as the exporters see it
 * ({@link sceneMotion}: its own complete pose, else the nearest posed drawing's; the rest pose
 * when nothing is posed) and every segment's rest-to-current motion over the drawings, so twist
 * is continuous.
 *
 * `sample(time)` then gives every object's world matrix: `world = parentWorld · local(time)`,
 * where an object parent contributes its own world matrix and a segment parent the segment's
 * attachment matrix on the drawing on screen, twisted by the object's `twist` channel (degrees).
 */
export function sceneSampler(doc: ProjectDocument): SceneSampler {
  const view = documentSkeleton(doc.scene.skeleton);
  const rest = view.skeleton.joints.map((j) => j.rest);
  const motionOnScreen = view.pointIds.length ? sceneMotion(doc) : null;
  const drawingPoses = doc.frames.map((_, i) => (motionOnScreen?.ok ? motionOnScreen.value.frames[drawingStart(doc, i)] : rest));
  const motion = view.skeleton.joints.length > 0 ? segmentMotion(view.skeleton, drawingPoses) : null;
  const ordered = objectsInParentOrder(doc.scene.objects);

  const sample = (time: number, pose?: WorldPoint[]): SampledScene => {
    const drawing = drawingAtTime(doc, time);
    // A pose of its own moves on from the drawing's, so its twist continues the drawing's.
    const moved = pose && motion ? segmentMotion(view.skeleton, [drawingPoses[drawing], pose]) : null;
    const byId = new Map<string, SampledObject>();
    const objects: SampledObject[] = [];
    for (const o of ordered) {
      const local = localMatrix(o, time);
      let parentWorld = mat4Identity();
      let parentVisible = true;
      if (o.parent?.kind === 'object') {
        const parent = byId.get(o.parent.id);
        if (parent) {
          parentWorld = parent.world;
          parentVisible = parent.visible;
        }
      } else if (o.parent?.kind === 'segment' && motion) {
        const s = view.segmentOf.get(o.parent.id);
        const twist = sampleTrack(o.tracks.twist, time)?.[0] ?? 0;
        if (s !== undefined) parentWorld = moved ? attachmentMatrix(moved, 1, s, (twist * Math.PI) / 180) : attachmentMatrix(motion, drawing, s, (twist * Math.PI) / 180);
      }
      const shown = (sampleTrack(o.tracks.visible, time)?.[0] ?? (o.visible ? 1 : 0)) >= 0.5;
      const color = (sampleTrack(o.tracks.color, time) ?? hexToRgb(o.material.color)) as Vec3;
      const sampled: SampledObject = { object: o, local, world: mat4Multiply(parentWorld, local), visible: shown && parentVisible, color, cel: null };
      if (o.shape.kind === 'cel') {
        const d = celDrawingAt(doc, o.shape, time);
        const { width, height } = doc.scene.camera;
        sampled.cel = { drawing: d, strokes: doc.frames[d].layers[o.shape.layer].strokes, sheet: { width, height }, size: celSize(doc, o.shape) };
      }
      byId.set(o.id, sampled);
      objects.push(sampled);
    }
    return { time, drawing, pose: pose ?? drawingPoses[drawing] ?? rest, objects, byId };
  };
  return { skeleton: view, drawingPoses, motion, sample };
}

/**
 * The camera the shot is rendered through at a sampled time, in core's look-at form with the
 * drawing camera's image size: the render camera object (looking down its local −Z, +Y up; its
 * scale is ignored) or, when there is none, the drawing camera itself.
 */
export function renderCameraAt(doc: ProjectDocument, scene: SampledScene): Camera {
  const id = doc.scene.renderCamera;
  const cam = id === null ? undefined : scene.byId.get(id);
  const drawing = doc.scene.camera;
  if (!cam || cam.object.shape.kind !== 'camera') return { ...drawing } as Camera;
  const position = mat4TransformPoint(cam.world, [0, 0, 0]);
  const forward = normalize(mat4TransformVector(cam.world, [0, 0, -1]));
  const up = normalize(mat4TransformVector(cam.world, [0, 1, 0]));
  const base = { position, target: add(position, forward), up, width: drawing.width, height: drawing.height };
  const shape = cam.object.shape;
  return shape.projection === 'perspective' ? { ...base, projection: 'perspective', fovY: shape.fovY } : { ...base, projection: 'orthographic', viewHeight: shape.viewHeight };
}
