import { z } from 'zod';

/*
 * Scene objects (document version 4; cel layers since version 5): costume pieces, props, groups,
 * cameras, lights and 2D elements, each with its own keyframe tracks. Kept apart from schema.ts because it is a
 * self-contained section; schema.ts composes it into the scene.
 */

const finite = z.number().refine(Number.isFinite, { message: 'expected a finite number' });
const vec3 = z.tuple([finite, finite, finite]);
const positive = finite.refine((v) => v > 0, { message: 'expected a positive number' });
const unit = finite.refine((v) => v >= 0 && v <= 1, { message: 'expected a number from 0 to 1' });
const signedUnit = finite.refine((v) => v >= -1 && v <= 1, { message: 'expected a number from -1 to 1' });
const id = z.string().min(1, { message: 'expected a non-empty id' });
const colour = z.string().regex(/^#[0-9a-f]{6}$/i, { message: 'expected a colour like #1a2b3c' });

/**
 * The animatable channels and how many numbers each key holds:
 * - `position` metres, `rotation` Euler degrees in three.js order `'XYZ'` (R = Rx · Ry · Rz, the
 *   grid's convention), `scale` factors — all relative to the object's parent;
 * - `visible` 1 or 0 (always held, never blended);
 * - `color` sRGB red, green, blue from 0 to 1 (a light's colour for lights);
 * - `twist` degrees about the limb, added to the automatic twist of a segment-attached object.
 */
export const CHANNELS = { position: 3, rotation: 3, scale: 3, visible: 1, color: 3, twist: 1 } as const;
export type Channel = keyof typeof CHANNELS;
export const CHANNEL_NAMES = Object.keys(CHANNELS) as Channel[];

/**
 * How the curve leaves a key: `step` holds the key's value until the next key, `linear` blends
 * straight, `smooth` follows a Kochanek–Bartels (TCB) spline — Catmull–Rom when tension,
 * continuity and bias are all 0.
 */
export const INTERPOLATIONS = ['step', 'linear', 'smooth'] as const;
export type Interpolation = (typeof INTERPOLATIONS)[number];

/**
 * One key. `time` is in screen frames (fractions allowed). `interpolation`, `easeOut` and the
 * TCB numbers shape the span after this key; `easeIn` shapes the span arriving at it. Eases warp
 * time along a cubic Bézier timing curve (0 = no ease, 1 = comes to rest on the key); tension,
 * continuity and bias shape this key's tangents for `smooth` spans on either side.
 */
export const keySchema = z.object({
  time: finite,
  value: z.array(finite).min(1, { message: 'expected at least one number' }),
  interpolation: z.enum(INTERPOLATIONS),
  easeIn: unit,
  easeOut: unit,
  tension: signedUnit,
  continuity: signedUnit,
  bias: signedUnit,
});

/** Keys in strictly increasing time; an empty track leaves the channel at the object's own value. */
export const trackSchema = z.array(keySchema);

export const tracksSchema = z.object({
  position: trackSchema,
  rotation: trackSchema,
  scale: trackSchema,
  visible: trackSchema,
  color: trackSchema,
  twist: trackSchema,
});

/** Position, Euler rotation (degrees, order `'XYZ'`) and scale, relative to the parent. */
export const transformSchema = z.object({ position: vec3, rotation: vec3, scale: vec3 });

/**
 * What an object hangs from. `null`: the world. `object`: another object (a group or any other),
 * whose world transform it follows on top of its own. `segment`: a skeleton segment — the
 * "segment hookup": the object's transform is given in the rest pose's world space, and each
 * frame the limb's rest-to-current rigid motion (with the automatic twist plus the `twist`
 * channel) carries it along.
 */
export const parentSchema = z
  .discriminatedUnion('kind', [z.object({ kind: z.literal('object'), id }), z.object({ kind: z.literal('segment'), id })])
  .nullable();

/**
 * Surface look: sRGB colour (a light's colour for lights), opacity, and `texture`, a base-colour
 * image as a data URL kept inside the project (imported with a glTF mesh, mapped by its uvs), or null.
 */
export const materialSchema = z.object({ color: colour, opacity: unit, texture: z.string().min(1).nullable() });

/**
 * What the object is. Solids are in their own local frame: sphere, cylinder, capsule and cone
 * are centred on the origin with their axis along +Y (a cone's apex at +Y), like three.js'
 * geometries; `length` is the straight part (a capsule's caps add a radius at each end).
 * Cameras look down local −Z with +Y up; `fovY` (degrees) is used when perspective, `viewHeight`
 * (metres) when orthographic, so switching keeps both. Lights shine down local −Z. 2D objects lie in the local
 * XY plane, facing +Z; with `overlay` they are drawn over the render in the camera's screen
 * space instead (x, y in [−1, 1] with +Y up, sized in screen heights).
 */
export const shapeSchema = z.discriminatedUnion('kind', [
  z.object({ kind: z.literal('sphere'), radius: positive }),
  z.object({ kind: z.literal('cylinder'), radius: positive, length: positive }),
  z.object({ kind: z.literal('capsule'), radius: positive, length: positive }),
  z.object({ kind: z.literal('box'), size: z.tuple([positive, positive, positive]) }),
  z.object({ kind: z.literal('cone'), radius: positive, length: positive }),
  z.object({ kind: z.literal('mesh'), mesh: id }),
  z.object({ kind: z.literal('group') }),
  z.object({ kind: z.literal('camera'), projection: z.enum(['perspective', 'orthographic']), fovY: positive, viewHeight: positive, near: positive, far: positive }),
  z.object({ kind: z.literal('light'), light: z.enum(['directional', 'point', 'ambient']), intensity: finite.refine((v) => v >= 0, { message: 'expected an intensity of at least 0' }), castShadow: z.boolean() }),
  /** `image`: the picture as a data URL, kept inside the project; `width` x `height` metres (or screen heights as an overlay). */
  z.object({ kind: z.literal('image'), image: z.string().min(1), width: positive, height: positive, overlay: z.boolean() }),
  z.object({ kind: z.literal('text'), text: z.string(), size: positive, overlay: z.boolean() }),
  z.object({ kind: z.literal('polygon'), points: z.array(z.tuple([finite, finite])).min(3, { message: 'a polygon needs at least 3 points' }), overlay: z.boolean() }),
  /**
   * `cel` (since version 5): a light-table cel layer — the drawings of one drawing layer, each
   * shown for its exposure as the flipbook plays, on the sheet's rectangle `width` metres wide (or
   * screen heights as an overlay) and as tall as the drawing camera's aspect makes it, centred on
   * the origin. `offset` shifts it in time: on screen frame t it shows the drawing on screen at
   * t − `offset`. The strokes keep their own colours, multiplied by the material colour. (The
   * layer names are schema.ts' CEL_LAYERS, spelled out because schema.ts imports this file.)
   */
  z.object({ kind: z.literal('cel'), layer: z.enum(['rough', 'clean']), width: positive, offset: z.number().int(), overlay: z.boolean() }),
]);

/** A scene object: a plain record with a stable id, a display name and everything above. */
export const sceneObjectSchema = z.object({
  id,
  name: z.string(),
  parent: parentSchema,
  transform: transformSchema,
  material: materialSchema,
  visible: z.boolean(),
  shape: shapeSchema,
  tracks: tracksSchema,
});

/**
 * An imported triangle mesh (OBJ, glTF), shared by `mesh` objects: flat number lists, x, y, z
 * per vertex, u, v per vertex (or null), three vertex indices per triangle.
 */
export const meshSchema = z.object({
  id,
  name: z.string(),
  positions: z.array(finite),
  normals: z.array(finite),
  uvs: z.array(finite).nullable(),
  indices: z.array(z.number().int().nonnegative()),
});

export type Key = z.infer<typeof keySchema>;
export type Track = z.infer<typeof trackSchema>;
export type Tracks = z.infer<typeof tracksSchema>;
export type ObjectTransform = z.infer<typeof transformSchema>;
export type ObjectParent = z.infer<typeof parentSchema>;
export type Material = z.infer<typeof materialSchema>;
export type Shape = z.infer<typeof shapeSchema>;
export type ShapeKind = Shape['kind'];
export type SceneObject = z.infer<typeof sceneObjectSchema>;
export type SceneMesh = z.infer<typeof meshSchema>;

/** Empty tracks: an object that does not move on its own. */
export function emptyTracks(): Tracks {
  return { position: [], rotation: [], scale: [], visible: [], color: [], twist: [] };
}
