import { z } from 'zod';
import { v2Schema, type V2Document } from './frozen/v2Schema.ts';
import { v3Schema, type V3Document } from './frozen/v3Schema.ts';
import { v4Schema, type V4Document } from './frozen/v4Schema.ts';
import { v5Schema, type V5Document } from './frozen/v5Schema.ts';
import { v6Schema, type V6Document } from './frozen/v6Schema.ts';
import { CURRENT_VERSION } from './schema.ts';

/**
 * One named step from document version `from` to `from + 1`. `migrate` receives a document
 * already validated against `schema` (the frozen shape of version `from`) and returns the plain
 * JSON of the next version. Migrations are frozen once released: they never import the
 * current schema's helpers, so later changes cannot alter what an old file becomes.
 */
export interface Migration {
  name: string;
  from: number;
  /** The frozen schema of version `from`, so errors in old files name their own paths. */
  schema: z.ZodType;
  migrate: (doc: never) => unknown;
}

const finite = z.number().refine(Number.isFinite, { message: 'expected a finite number' });

/** Version 1: the single-layer draft format — each frame is one list of strokes. */
const v1Schema = z.object({
  format: z.literal('flipbook3d'),
  version: z.literal(1),
  name: z.string(),
  fps: finite.refine((f) => f >= 1 && f <= 120, { message: 'expected a frame rate from 1 to 120' }),
  width: z.number().int().positive(),
  height: z.number().int().positive(),
  frames: z
    .array(
      z.object({
        strokes: z.array(
          z.object({
            color: z.string().regex(/^#[0-9a-f]{6}$/i, { message: 'expected a colour like #1a2b3c' }),
            size: finite.refine((s) => s > 0, { message: 'expected a positive number' }),
            points: z
              .array(z.tuple([finite, finite, finite.refine((p) => p >= 0 && p <= 1), finite.refine((t) => t >= 0)]))
              .min(1),
          }),
        ),
      }),
    )
    .min(1),
});
type V1 = z.infer<typeof v1Schema>;

/**
 * Version 1 -> 2: cel layers (v1 strokes become the rough layer, the clean layer starts empty),
 * stable ids for frames and strokes, exposure (`hold`), the reference-layer slot, and a `scene`
 * section holding the frame rate and a drawing camera whose image is the old sheet size.
 */
const celLayersAndScene: Migration = {
  name: 'cel-layers-and-scene',
  from: 1,
  schema: v1Schema,
  migrate: (doc: V1) => ({
    format: 'flipbook3d',
    version: 2,
    name: doc.name,
    scene: {
      fps: doc.fps,
      camera: {
        projection: 'perspective',
        position: [0, 1, 6],
        target: [0, 1, 0],
        up: [0, 1, 0],
        fovY: 35,
        width: doc.width,
        height: doc.height,
      },
    },
    layerSettings: { rough: { visible: true, locked: false }, clean: { visible: true, locked: false } },
    reference: null,
    frames: doc.frames.map((f, i) => ({
      id: `f${i}`,
      hold: 1,
      layers: {
        rough: { strokes: f.strokes.map((s, j) => ({ id: `f${i}s${j}`, ...s })) },
        clean: { strokes: [] },
      },
    })),
  }),
};

/**
 * Version 2 -> 3: the scene gains an empty skeleton, the construction grid (2 m x 2 m in the
 * world's XY plane, centred 1 m up, 10 cm cells, facing the default drawing camera — a figure
 * standing at the origin is drawn on it) and an empty set of poses. Everything else is kept as it was.
 */
const skeletonAndPoses: Migration = {
  name: 'skeleton-and-poses',
  from: 2,
  schema: v2Schema,
  migrate: (doc: V2Document) => ({
    ...doc,
    version: 3,
    scene: {
      ...doc.scene,
      skeleton: { points: [], segments: [] },
      grid: { origin: [0, 1, 0], rotation: [0, 0, 0], width: 2, height: 2, divisions: 20 },
      poses: {},
    },
  }),
};

/**
 * Version 3 -> 4: the scene gains objects (costume, props, groups, cameras, lights, 2D elements,
 * each with keyframe tracks), imported meshes, and the render camera — none yet, and the shot is
 * rendered through the drawing camera. Everything else is kept as it was.
 */
const costumeAndAnimation: Migration = {
  name: 'costume-and-animation',
  from: 3,
  schema: v3Schema,
  migrate: (doc: V3Document) => ({
    ...doc,
    version: 4,
    scene: { ...doc.scene, objects: [], meshes: [], renderCamera: null },
  }),
};

/**
 * Version 4 -> 5: scene objects may be cel layers (`shape.kind` `cel`: a drawing layer's
 * drawings, frame by frame, as a keyable 2D object). A version 4 file has none, so it is kept as
 * it was; the version rises so that an older app refuses a file holding one instead of mangling it.
 */
const celLayerObjects: Migration = {
  name: 'cel-layer-objects',
  from: 4,
  schema: v4Schema,
  migrate: (doc: V4Document) => ({ ...doc, version: 5 }),
};

/**
 * Version 5 -> 6: the skeleton may carry rigid groups (`skeleton.rigidGroups`: segments that move
 * as one body, which the sequence solve chooses together; absent means none). A version 5 file
 * never recorded them, so it is kept as it was — solved limb by limb as before, until the capture
 * is imported again; the version rises so that an older app refuses a file holding them rather
 * than dropping them unseen on its next save.
 */
const rigidGroups: Migration = {
  name: 'rigid-groups',
  from: 5,
  schema: v5Schema,
  migrate: (doc: V5Document) => ({ ...doc, version: 6 }),
};

/**
 * Version 6 -> 7: the reference layer says how its footage fits the sheet (`reference.fit`):
 * `contain`, whole at its own aspect ratio, or `stretch`, filling the sheet. Version 6 apps
 * stretched every footage, so a reference keeps `stretch`: the drawings traced over it stay on it.
 */
const referenceFit: Migration = {
  name: 'reference-fit',
  from: 6,
  schema: v6Schema,
  migrate: (doc: V6Document) => ({ ...doc, version: 7, reference: doc.reference && { ...doc.reference, fit: 'stretch' } }),
};

/** Every migration, oldest first: `MIGRATIONS[i]` upgrades version `i + 1`. */
export const MIGRATIONS: readonly Migration[] = [celLayersAndScene, skeletonAndPoses, costumeAndAnimation, celLayerObjects, rigidGroups, referenceFit];

/**
 * Checks that migrations form one unbroken chain from version 1 up to `current`. A broken chain
 * is a programmer error, so it throws; {@link loadDocument} runs it on every load.
 */
export function checkMigrationChain(migrations: readonly Migration[], current: number = CURRENT_VERSION): void {
  migrations.forEach((m, i) => {
    if (m.from !== i + 1) throw new Error(`checkMigrationChain: migration "${m.name}" starts at version ${m.from}, expected ${i + 1}`);
  });
  if (migrations.length !== current - 1) {
    throw new Error(`checkMigrationChain: ${migrations.length} migrations reach version ${migrations.length + 1}, but the current version is ${current}`);
  }
}
