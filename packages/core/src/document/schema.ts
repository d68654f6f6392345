import { z } from 'zod';

/**
 * The project document, current version. What is saved lives here and only here: drawings,
 * frames, layer settings, the scene's drawing camera. Per-user session state (view zoom, tool,
 * onion-skin settings, selection) is deliberately absent — see the app's session store.
 *
 * Later features (skeleton, poses, costume, keyframes) arrive as new optional sections added by
 * a migration, so every older file stays loadable.
 */
export const DOCUMENT_FORMAT = 'flipbook3d';
/** The version this code writes. Files with a higher version are refused, never mangled. */
export const CURRENT_VERSION = 2;

const finite = z.number().refine(Number.isFinite, { message: 'expected a finite number' });
const vec3 = z.tuple([finite, finite, finite]);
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
});

const cameraBase = {
  position: vec3,
  target: vec3,
  up: vec3,
  width: positiveInt,
  height: positiveInt,
};
/** Same shape as core's {@link Camera} (the lift spec's camera). */
export const cameraSchema = z.discriminatedUnion('projection', [
  z.object({ projection: z.literal('perspective'), ...cameraBase, fovY: positive }),
  z.object({ projection: z.literal('orthographic'), ...cameraBase, viewHeight: positive }),
]);

/** The 3D scene the drawings are made in; later versions add skeleton and poses here. */
export const sceneSchema = z.object({
  /** Screen frames per second for playback and hold-to-scan. */
  fps: finite.refine((f) => f >= 1 && f <= 120, { message: 'expected a frame rate from 1 to 120' }),
  /** The drawing camera: the sheet is exactly its image (`width` x `height` pixels). */
  camera: cameraSchema,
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
  });

export type StrokePoint = z.infer<typeof strokePointSchema>;
export type Stroke = z.infer<typeof strokeSchema>;
export type Cel = z.infer<typeof celSchema>;
export type Frame = z.infer<typeof frameSchema>;
export type LayerSettings = z.infer<typeof layerSettingsSchema>;
export type Reference = z.infer<typeof referenceSchema>;
export type DocumentCamera = z.infer<typeof cameraSchema>;
export type Scene = z.infer<typeof sceneSchema>;
/** A validated project document of the current version. */
export type ProjectDocument = z.infer<typeof documentSchema>;
