import { z } from 'zod';

/*
 * The document as version 2 wrote it, frozen: the `skeleton-and-poses` migration validates old
 * files against this, so error paths name the file as written. Never edit it to follow the
 * current schema — that is what the migration is for.
 */

const finite = z.number().refine(Number.isFinite, { message: 'expected a finite number' });
const vec3 = z.tuple([finite, finite, finite]);
const positive = finite.refine((v) => v > 0, { message: 'expected a positive number' });
const positiveInt = z.number().int().positive();

const stroke = z.object({
  id: z.string().min(1),
  color: z.string().regex(/^#[0-9a-f]{6}$/i, { message: 'expected a colour like #1a2b3c' }),
  size: positive,
  points: z
    .array(
      z.tuple([
        finite,
        finite,
        finite.refine((p) => p >= 0 && p <= 1, { message: 'expected a pressure between 0 and 1' }),
        finite.refine((t) => t >= 0, { message: 'expected a time of at least 0 ms' }),
      ]),
    )
    .min(1, { message: 'a stroke needs at least one point' }),
});
const cel = z.object({ strokes: z.array(stroke) });
const layerSettings = z.object({ visible: z.boolean(), locked: z.boolean() });
const cameraBase = { position: vec3, target: vec3, up: vec3, width: positiveInt, height: positiveInt };

/** Version 2: cel layers, frame ids and holds, the reference slot, and a scene of fps + drawing camera. */
export const v2Schema = z
  .object({
    format: z.literal('flipbook3d'),
    version: z.literal(2),
    name: z.string(),
    scene: z.object({
      fps: finite.refine((f) => f >= 1 && f <= 120, { message: 'expected a frame rate from 1 to 120' }),
      camera: z.discriminatedUnion('projection', [
        z.object({ projection: z.literal('perspective'), ...cameraBase, fovY: positive }),
        z.object({ projection: z.literal('orthographic'), ...cameraBase, viewHeight: positive }),
      ]),
    }),
    layerSettings: z.object({ rough: layerSettings, clean: layerSettings }),
    reference: z
      .object({
        kind: z.enum(['images', 'video']),
        name: z.string(),
        offset: z.number().int(),
        opacity: finite.refine((o) => o >= 0 && o <= 1, { message: 'expected an opacity between 0 and 1' }),
        visible: z.boolean(),
      })
      .nullable(),
    frames: z
      .array(z.object({ id: z.string().min(1), hold: positiveInt, layers: z.object({ rough: cel, clean: cel }) }))
      .min(1, { message: 'a project needs at least one frame' }),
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

/** A validated version 2 document. */
export type V2Document = z.infer<typeof v2Schema>;
