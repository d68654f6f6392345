import { z } from 'zod';

/*
 * The document as version 6 wrote it, frozen: the `reference-fit` migration validates old
 * files against this, so error paths name the file as written. Never edit it to follow the
 * current schema — that is what the migration is for. Like the other frozen schemas it checks
 * the shape of the file only; the cross-references (parents, meshes, segment ids, key order) are
 * checked on the migrated document by the current schema.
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

const id = z.string().min(1, { message: 'expected a non-empty id' });
const pixel = z.tuple([finite, finite]);
const unit = finite.refine((v) => v >= 0 && v <= 1, { message: 'expected a number from 0 to 1' });
const signedUnit = finite.refine((v) => v >= -1 && v <= 1, { message: 'expected a number from -1 to 1' });
const colour = z.string().regex(/^#[0-9a-f]{6}$/i, { message: 'expected a colour like #1a2b3c' });
const plane = z.object({
  point: vec3,
  normal: vec3.refine((n) => n[0] !== 0 || n[1] !== 0 || n[2] !== 0, { message: 'expected a non-zero normal' }),
});

const track = z.array(
  z.object({
    time: finite,
    value: z.array(finite).min(1, { message: 'expected at least one number' }),
    interpolation: z.enum(['step', 'linear', 'smooth']),
    easeIn: unit,
    easeOut: unit,
    tension: signedUnit,
    continuity: signedUnit,
    bias: signedUnit,
  }),
);
const sceneObject = z.object({
  id,
  name: z.string(),
  parent: z.discriminatedUnion('kind', [z.object({ kind: z.literal('object'), id }), z.object({ kind: z.literal('segment'), id })]).nullable(),
  transform: z.object({ position: vec3, rotation: vec3, scale: vec3 }),
  material: z.object({ color: colour, opacity: unit, texture: z.string().min(1).nullable() }),
  visible: z.boolean(),
  shape: z.discriminatedUnion('kind', [
    z.object({ kind: z.literal('sphere'), radius: positive }),
    z.object({ kind: z.literal('cylinder'), radius: positive, length: positive }),
    z.object({ kind: z.literal('capsule'), radius: positive, length: positive }),
    z.object({ kind: z.literal('box'), size: z.tuple([positive, positive, positive]) }),
    z.object({ kind: z.literal('cone'), radius: positive, length: positive }),
    z.object({ kind: z.literal('mesh'), mesh: id }),
    z.object({ kind: z.literal('group') }),
    z.object({ kind: z.literal('camera'), projection: z.enum(['perspective', 'orthographic']), fovY: positive, viewHeight: positive, near: positive, far: positive }),
    z.object({ kind: z.literal('light'), light: z.enum(['directional', 'point', 'ambient']), intensity: finite.refine((v) => v >= 0, { message: 'expected an intensity of at least 0' }), castShadow: z.boolean() }),
    z.object({ kind: z.literal('image'), image: z.string().min(1), width: positive, height: positive, overlay: z.boolean() }),
    z.object({ kind: z.literal('text'), text: z.string(), size: positive, overlay: z.boolean() }),
    z.object({ kind: z.literal('polygon'), points: z.array(z.tuple([finite, finite])).min(3, { message: 'a polygon needs at least 3 points' }), overlay: z.boolean() }),
    z.object({ kind: z.literal('cel'), layer: z.enum(['rough', 'clean']), width: positive, offset: z.number().int(), overlay: z.boolean() }),
  ]),
  tracks: z.object({ position: track, rotation: track, scale: track, visible: track, color: track, twist: track }),
});
const mesh = z.object({
  id,
  name: z.string(),
  positions: z.array(finite),
  normals: z.array(finite),
  uvs: z.array(finite).nullable(),
  indices: z.array(z.number().int().nonnegative()),
});

/** Version 5: version 4 plus cel-layer objects (`shape.kind` `cel`). */
export const v6Schema = z
  .object({
    format: z.literal('flipbook3d'),
    version: z.literal(6),
    name: z.string(),
    scene: z.object({
      fps: finite.refine((f) => f >= 1 && f <= 120, { message: 'expected a frame rate from 1 to 120' }),
      camera: z.discriminatedUnion('projection', [
        z.object({ projection: z.literal('perspective'), ...cameraBase, fovY: positive }),
        z.object({ projection: z.literal('orthographic'), ...cameraBase, viewHeight: positive }),
      ]),
      skeleton: z.object({
        points: z.array(z.object({ id, name: z.string().trim().min(1, { message: 'expected a non-empty name' }), rest: vec3, lock: plane.nullable() })),
        segments: z.array(z.object({ id, a: id, b: id })),
        rigidGroups: z.array(z.object({ joint: id, segments: z.array(z.tuple([id, id])) })).optional(),
      }),
      grid: z.object({
        origin: vec3,
        rotation: vec3,
        width: positive,
        height: positive,
        divisions: z.number().int().min(1, { message: 'expected at least 1 division' }).max(400, { message: 'expected at most 400 divisions' }),
      }),
      poses: z.record(
        z.string(),
        z.object({
          targets: z.record(z.string(), pixel),
          pins: z.record(z.string(), vec3),
          flips: z.record(z.string(), z.enum(['toward', 'away'])),
          key: z.boolean(),
          positions: z.record(z.string(), vec3),
          // Optional in version 6 files too (written by every version 6 app, but not required).
          easeIn: unit.default(0),
          easeOut: unit.default(0),
          hold: z.boolean().default(false),
        }),
      ),
      objects: z.array(sceneObject),
      meshes: z.array(mesh),
      renderCamera: z.string().nullable(),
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

/** A validated version 6 document. */
export type V6Document = z.infer<typeof v6Schema>;
