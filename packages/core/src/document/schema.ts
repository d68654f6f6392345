import { z } from 'zod';
import { cameraFieldProblem } from '../camera/camera.ts';
import { COORDINATE_LIMIT, coordinateTooLarge } from '../math/vec3.ts';
import { meshSchema, sceneObjectSchema } from './objectSchema.ts';
import { objectProblems } from './objectProblems.ts';
import { sceneProblems } from './sceneProblems.ts';

/**
 * The project document, current version. What is saved lives here and only here: drawings,
 * frames, layer settings, and the scene — drawing camera, construction grid, skeleton, poses, and
 * the scene objects (costume, props, groups, cameras, lights, 2D elements) with their keyframes.
 * Per-user session state (view zoom, tool, onion-skin settings, selection, viewport orbits) is
 * deliberately absent — see the app's session store.
 *
 * Later features arrive as new sections added by a migration, so every older file stays loadable.
 */
export const DOCUMENT_FORMAT = 'flipbook3d';
/** The version this code writes. Files with a higher version are refused, never mangled. */
export const CURRENT_VERSION = 7;

const finite = z.number().refine(Number.isFinite, { message: 'expected a finite number' });
const vec3 = z.tuple([finite, finite, finite]);
// Where the scene is built from: beyond this the solver's and the exporters' distances overflow
// (a skeleton point at 1e308 opened, then lift stopped on a NaN and export wrote an invalid glTF).
const coordinate = finite.refine((x) => Math.abs(x) <= COORDINATE_LIMIT, { error: (issue) => coordinateTooLarge(issue.input) });
const point = z.tuple([coordinate, coordinate, coordinate]);
const positive = finite.refine((v) => v > 0, { message: 'expected a positive number' });
const positiveInt = z.number().int().positive();

/**
 * One sampled pen position: `[x, y, pressure, t]` — x, y in sheet pixels (the drawing camera's
 * image, origin top-left, +y down), pressure in [0, 1], t in milliseconds since the stroke began.
 * A tuple rather than an object keeps a 1,000-frame project's file and memory small.
 */
export const strokePointSchema = z.tuple([
  finite,
  finite,
  finite.refine((p) => p >= 0 && p <= 1, { message: 'expected a pressure between 0 and 1' }),
  finite.refine((t) => t >= 0, { message: 'expected a time of at least 0 ms' }),
]);

/** A vector pen stroke; its outline is derived (perfect-freehand), never stored. */
export const strokeSchema = z.object({
  id: z.string().min(1),
  /** CSS hex colour `#rrggbb`. */
  color: z.string().regex(/^#[0-9a-f]{6}$/i, { message: 'expected a colour like #1a2b3c' }),
  /** Line width in sheet pixels at half pressure (what a mouse reports); pressure thins or thickens it. */
  size: positive,
  points: z.array(strokePointSchema).min(1, { message: 'a stroke needs at least one point' }),
});

export const celSchema = z.object({ strokes: z.array(strokeSchema) });

/** The drawing layers every frame has, bottom to top. */
export const CEL_LAYERS = ['rough', 'clean'] as const;
export type CelLayerId = (typeof CEL_LAYERS)[number];

export const frameSchema = z.object({
  /** Stable identity for reordering, thumbnails and autosave; unique in the document. */
  id: z.string().min(1),
  /** Exposure: how many frames of screen time this drawing is held (2 = "on twos"). */
  hold: positiveInt,
  layers: z.object({ rough: celSchema, clean: celSchema }),
});

export const layerSettingsSchema = z.object({ visible: z.boolean(), locked: z.boolean() });

/**
 * The reference (rotoscope) layer under the drawings. The media itself (image sequence or
 * video) is linked by name and kept beside the document (in the browser's storage), not inside
 * it, so project files stay small.
 */
export const referenceSchema = z.object({
  kind: z.enum(['images', 'video']),
  name: z.string(),
  /** Reference frame shown on drawing frame 0 (screen time); shifts the footage in time. */
  offset: z.number().int(),
  opacity: finite.refine((o) => o >= 0 && o <= 1, { message: 'expected an opacity between 0 and 1' }),
  visible: z.boolean(),
  /**
   * How the footage meets the sheet (since version 7): `contain` shows it whole at its own aspect
   * ratio, centred, with bars where the sheet's differs; `stretch` fills the sheet, distorting
   * footage of another shape (what every reference did before, kept for those).
   */
  fit: z.enum(['contain', 'stretch']),
});

const cameraBase = {
  position: point,
  target: point,
  up: vec3,
  width: positiveInt,
  height: positiveInt,
};
/**
 * Same shape as core's {@link Camera} (the lift spec's camera), and not degenerate: a camera
 * looking nowhere opened, and then every render threw (the autosave kept it, so the app never
 * started again).
 */
export const cameraSchema = z
  .discriminatedUnion('projection', [
    z.object({ projection: z.literal('perspective'), ...cameraBase, fovY: positive }),
    z.object({ projection: z.literal('orthographic'), ...cameraBase, viewHeight: positive }),
  ])
  .superRefine((camera, ctx) => {
    const problem = cameraFieldProblem(camera);
    if (problem) ctx.addIssue({ code: 'custom', path: problem.field ? [problem.field] : [], message: problem.detail });
  });

const id = z.string().min(1, { message: 'expected a non-empty id' });
const pixel = z.tuple([finite, finite]);
const unitInterval = finite.refine((v) => v >= 0 && v <= 1, { message: 'expected a number from 0 to 1' });

/** A plane a point is confined to (the thesis' plane-lock): through `point`, with a non-zero `normal`. */
export const planeSchema = z.object({
  point,
  normal: vec3.refine((n) => n[0] !== 0 || n[1] !== 0 || n[2] !== 0, { message: 'expected a non-zero normal' }),
});

/**
 * A skeleton point. `id` is its stable identity (poses, segments and costume refer to it) and
 * never changes; `name` is what the animator calls it and may be renamed. `rest` is the as-built
 * position in metres, in the right-handed +Y-up world.
 */
export const skeletonPointSchema = z.object({
  id,
  name: z.string().trim().min(1, { message: 'expected a non-empty name' }),
  rest: point,
  lock: planeSchema.nullable(),
});

/** A rigid segment between points `a` and `b` (point ids); its length is the rest distance. */
export const skeletonSegmentSchema = z.object({ id, a: id, b: id });

/**
 * Segments meeting at point `joint` that move as one rigid body with it (a chest with its neck
 * and collar bones, a hand with its knuckles), as core's `RigidGroup`: the sequence solve
 * chooses their toward/away states together. Each segment is named by its two end points' ids
 * (either order), not by its segment id, so deleting and redrawing a segment between the same
 * points keeps it in the group. What no longer resolves — a deleted point or segment — is
 * dropped when the skeleton is built (`documentSkeleton`), never refused: a group is a hint to
 * the solver, and a skeleton edit must not make the file invalid.
 */
export const rigidGroupSchema = z.object({
  joint: id,
  segments: z.array(z.tuple([id, id])),
});

/**
 * The skeleton as built: a point-and-segment graph (branches, cycles and several parts are all
 * allowed). Core's solver form is derived by `documentSkeleton`. Every segment has a rest length
 * of at least {@link MIN_SEGMENT_LENGTH}; ids and names are unique. `rigidGroups` (since version
 * 6) are the rigid bodies a motion capture showed (empty for a skeleton drawn by hand).
 */
export const skeletonSchema = z.object({
  points: z.array(skeletonPointSchema),
  segments: z.array(skeletonSegmentSchema),
  /** Optional, as no groups: a skeleton built by hand, or with a template, has none. */
  rigidGroups: z.array(rigidGroupSchema).optional(),
});

/**
 * The construction grid: a finite plane the skeleton is drawn on. Its local frame is `origin`
 * plus the world axes rotated by `rotation`, Euler angles in degrees applied in three.js order
 * `'XYZ'` (R = Rx · Ry · Rz). The grid lies in its local XY plane — local +X is its width
 * direction, local +Y its height, local +Z its normal — centred on `origin`, `width` x `height`
 * metres, split into `divisions` cells along each side. Rotation [0, 0, 0] is the world's XY
 * plane, facing the default drawing camera.
 */
export const gridSchema = z.object({
  origin: vec3,
  rotation: vec3,
  width: positive,
  height: positive,
  divisions: z.number().int().min(1, { message: 'expected at least 1 division' }).max(400, { message: 'expected at most 400 divisions' }),
});

/**
 * The skeleton in one drawing frame, keyed by point and segment ids. Filled by posing: `targets`
 * are the drawn 2D positions (sheet pixels) the animator matched each point to, `pins` fixed 3D
 * positions, `flips` each segment's toward/away choice, `key` whether this frame is a keyframe
 * (rather than solved or inbetweened), and `positions` the resulting 3D pose. `flips` holds only
 * the animator's explicit choices (hard constraints for the sequence solve); the state of the
 * other segments follows from `positions`.
 */
export const poseSchema = z.object({
  targets: z.record(z.string(), pixel),
  pins: z.record(z.string(), vec3),
  flips: z.record(z.string(), z.enum(['toward', 'away'])),
  key: z.boolean(),
  positions: z.record(z.string(), vec3),
  /**
   * Inbetweening at this key, 0..1: `easeIn` slows the motion into it, `easeOut` out of it (0 moves
   * through at the spline's own speed, 1 comes to rest). `hold` keeps this pose until the next key.
   * Optional in files (0, 0, false).
   */
  easeIn: unitInterval.default(0),
  easeOut: unitInterval.default(0),
  hold: z.boolean().default(false),
});

/** The 3D scene the drawings are made in. */
export const sceneSchema = z.object({
  /** Screen frames per second for playback and hold-to-scan. */
  fps: finite.refine((f) => f >= 1 && f <= 120, { message: 'expected a frame rate from 1 to 120' }),
  /** The drawing camera: the sheet is exactly its image (`width` x `height` pixels). */
  camera: cameraSchema,
  skeleton: skeletonSchema,
  grid: gridSchema,
  /** Poses by frame id; a frame without an entry has not been posed. */
  poses: z.record(z.string(), poseSchema),
  /** Costume pieces, props, groups, cameras, lights and 2D elements (see objectSchema.ts), parents before or after children. */
  objects: z.array(sceneObjectSchema),
  /** Imported meshes that `mesh` objects show. */
  meshes: z.array(meshSchema),
  /** The camera object the shot is rendered through, or null for the drawing camera. */
  renderCamera: z.string().nullable(),
});

export const documentSchema = z
  .object({
    format: z.literal(DOCUMENT_FORMAT),
    version: z.literal(CURRENT_VERSION),
    name: z.string(),
    scene: sceneSchema,
    layerSettings: z.object({ rough: layerSettingsSchema, clean: layerSettingsSchema }),
    reference: referenceSchema.nullable(),
    frames: z.array(frameSchema).min(1, { message: 'a project needs at least one frame' }),
  })
  .superRefine((doc, ctx) => {
    const seen = new Map<string, number>();
    doc.frames.forEach((f, i) => {
      const first = seen.get(f.id);
      if (first !== undefined) {
        ctx.addIssue({ code: 'custom', path: ['frames', i, 'id'], message: `duplicate frame id "${f.id}" (also frame ${first})` });
      } else seen.set(f.id, i);
    });
    for (const p of sceneProblems(doc.scene, new Set(seen.keys()))) ctx.addIssue({ code: 'custom', path: ['scene', ...p.path], message: p.message });
    const segmentIds = new Set(doc.scene.skeleton.segments.map((s) => s.id));
    for (const p of objectProblems({ ...doc.scene, segmentIds })) ctx.addIssue({ code: 'custom', path: ['scene', ...p.path], message: p.message });
  });

export type StrokePoint = z.infer<typeof strokePointSchema>;
export type Stroke = z.infer<typeof strokeSchema>;
export type Cel = z.infer<typeof celSchema>;
export type Frame = z.infer<typeof frameSchema>;
export type LayerSettings = z.infer<typeof layerSettingsSchema>;
export type Reference = z.infer<typeof referenceSchema>;
export type DocumentCamera = z.infer<typeof cameraSchema>;
export type Scene = z.infer<typeof sceneSchema>;
export type DocumentPlane = z.infer<typeof planeSchema>;
export type SkeletonPoint = z.infer<typeof skeletonPointSchema>;
export type SkeletonSegment = z.infer<typeof skeletonSegmentSchema>;
export type DocumentSkeleton = z.infer<typeof skeletonSchema>;
export type DocumentRigidGroup = z.infer<typeof rigidGroupSchema>;
export type Grid = z.infer<typeof gridSchema>;
export type DocumentPose = z.infer<typeof poseSchema>;
/** A validated project document of the current version. */
export type ProjectDocument = z.infer<typeof documentSchema>;
