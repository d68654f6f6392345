import { z } from 'zod';
import { COORDINATE_LIMIT, coordinateTooLarge } from '../../math/vec3.ts';
import type { LiftMode } from '../../sequence/solveSequence.ts';

/**
 * Zod schemas for the lift interchange format (docs/lift-format.md, a copy of
 * shared/spec/lift-format.md): `flipbook3d.lift/1` in, `flipbook3d.pose3d/1` out. They check shape
 * only; what JSON shape cannot express (joint names that must exist, cameras that must not be
 * degenerate) is checked by {@link parseLift}.
 *
 * Objects are strict: a misspelt optional field (`"pin"` for `"pins"`) would otherwise be
 * silently ignored and change the result.
 */

/** The `format` string of a lift input file. */
export const LIFT_FORMAT = 'flipbook3d.lift/1';
/** The `format` string of a lift output file. */
export const POSE3D_FORMAT = 'flipbook3d.pose3d/1';

/** Every `options.mode` a lift file may ask for, in the order the CLI lists them. */
export const LIFT_MODES: readonly LiftMode[] = ['greedy', 'refine', 'auto'];

// zod v4's number() refuses ±Infinity, which is what JSON.parse makes of an overflowing
// literal such as 1e999, so one schema covers "a number" and "finite".
const finite = z.number();
const coordinate = finite.refine((x) => Math.abs(x) <= COORDINATE_LIMIT, { error: (issue) => coordinateTooLarge(issue.input) });
const shaped = (shape: string) => ({ error: (issue: { input?: unknown }) => expectation(shape, issue.input) });
const pixel = z.tuple([coordinate, coordinate], shaped('[u, v]'));
const vec3 = z.tuple([coordinate, coordinate, coordinate], shaped('[x, y, z]'));
// A direction is normalised before use, so its size does not matter.
const direction = z.tuple([finite, finite, finite], shaped('[x, y, z]'));
const flip = z.enum(['toward', 'away']);

// An image under a pixel a side is a unit mistake, not a picture: at 1e-30 the projection's
// scale overflowed and the solve came back NaN. Zero and negative sizes are the camera check's.
const pixels = finite
  .refine((x) => x <= COORDINATE_LIMIT, { error: (issue) => `expected at most 1e9 pixels, got ${issue.input}` })
  .refine((x) => !(x > 0 && x < 1), { error: (issue) => `expected at least 1 pixel, got ${issue.input}` });

const cameraBase = {
  position: vec3,
  target: vec3,
  up: direction,
  width: pixels,
  height: pixels,
};

/** `camera`: a look-at perspective or orthographic camera. */
export const liftCameraSchema = z.discriminatedUnion(
  'projection',
  [
    // Under a hundredth of a degree, or a view a billionth of a metre high, magnifies a scene's
    // rounding errors past any pixel: no camera a drawing comes from.
    z.strictObject({ projection: z.literal('perspective'), ...cameraBase, fovY: finite.refine((f) => !(f > 0 && f < 0.01), { error: (issue) => `expected at least 0.01 degrees, got ${issue.input}` }) }),
    z.strictObject({ projection: z.literal('orthographic'), ...cameraBase, viewHeight: coordinate.refine((v) => !(v > 0 && v < 1e-9), { error: (issue) => `expected at least 1e-9, got ${issue.input}` }) }),
  ],
  {
    error: (issue) =>
      isPlainObject(issue.input)
        ? expectation('"perspective" or "orthographic"', issue.input.projection)
        : expectation('an object', issue.input),
  },
);

/** `skeleton`: named joints with rest positions and optional plane-locks, and segments by name. */
export const liftSkeletonSchema = z.strictObject({
  joints: z.array(
    z.strictObject({
      name: z.string().min(1),
      rest: vec3,
      lock: z.strictObject({ point: vec3, normal: direction }).optional(),
    }),
  ),
  segments: z.array(z.tuple([z.string(), z.string()], shaped('["a", "b"] (two joint names)'))),
});

/** One entry of `frames`: drawn points, optional 3D pins and optional flips. */
export const liftFrameSchema = z.strictObject({
  points: z.record(z.string(), pixel),
  pins: z.record(z.string(), vec3).optional(),
  flips: z.record(z.string(), flip).optional(),
});

/** A whole `flipbook3d.lift/1` document (shape only). */
export const liftSchema = z.strictObject({
  format: z.literal(LIFT_FORMAT),
  camera: liftCameraSchema,
  skeleton: liftSkeletonSchema,
  frames: z.array(liftFrameSchema),
  options: z.strictObject({ mode: z.enum(LIFT_MODES as [LiftMode, ...LiftMode[]]).optional() }).optional(),
});

/** A `flipbook3d.lift/1` document as it appears in JSON. */
export type LiftFile = z.infer<typeof liftSchema>;

/** One frame of a `flipbook3d.pose3d/1` document. */
export const pose3dFrameSchema = z.strictObject({
  joints: z.record(z.string(), vec3),
  flips: z.record(z.string(), flip),
  residualPx: finite.min(0),
  strained: z.array(z.strictObject({ segment: z.string(), length: finite.min(0) })),
});

/** A whole `flipbook3d.pose3d/1` document (shape only). */
export const pose3dSchema = z.strictObject({
  format: z.literal(POSE3D_FORMAT),
  frames: z.array(pose3dFrameSchema),
});

/** A `flipbook3d.pose3d/1` document as it appears in JSON. */
export type Pose3dFile = z.infer<typeof pose3dSchema>;

/**
 * What was expected and what was found, for error messages: `expected [u, v], got an array of
 * 1`, or `missing, expected a finite number` when the field is absent.
 */
export function expectation(expected: string, input: unknown): string {
  return input === undefined ? `missing, expected ${expected}` : `expected ${expected}, got ${describeValue(input)}`;
}

/**
 * A short description of a JSON value for error messages: `a string ("abc")`, `an array of 3`,
 * `Infinity`, `null`.
 */
export function describeValue(value: unknown): string {
  if (value === undefined) return 'nothing';
  if (value === null) return 'null';
  if (Array.isArray(value)) return `an array of ${value.length}`;
  switch (typeof value) {
    case 'string':
      return `a string (${JSON.stringify(value.length > 24 ? `${value.slice(0, 24)}…` : value)})`;
    case 'number':
      // JSON has no infinities; JSON.parse makes them of literals too large for a double (1e999).
      return Number.isFinite(value) ? String(value) : `${value} (a number too large for a double)`;
    case 'boolean':
      return String(value);
    case 'object':
      return 'an object';
    default:
      return typeof value;
  }
}

function isPlainObject(value: unknown): value is Record<string, unknown> {
  return value !== null && typeof value === 'object' && !Array.isArray(value);
}
