import { cameraFrame, projectPoint, toCameraSpace, type CameraFrame } from '../camera/camera.ts';
import { figureHeight } from '../formats/checkMotion.ts';
import { seededRandom } from '../math/seededRandom.ts';
import { normalize, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import type { JointId, Skeleton } from '../skeleton/skeleton.ts';
import { strokeChains } from '../skeleton/strokeChains.ts';
import { headLoop, penLine } from './penLine.ts';
import type { DocumentCamera, Frame, Stroke } from './schema.ts';

/** Options for {@link flipbookFromMotion}; defaults in {@link FLIPBOOK_DEFAULTS}. */
export interface FlipbookOptions {
  /** Seed of the hand's wobble and pressure: the same seed draws the same lines. */
  seed: number;
  /** Sideways sway of each line, pixels. */
  wobble: number;
  /** Screen frames each drawing is held (2 = on twos). */
  hold: number;
  /** Frame ids are this prefix and the drawing number, zero-padded: `f00`, `f01`… */
  idPrefix: string;
  /** Ink colour, `#rrggbb`. */
  color: string;
  /** Line width in sheet pixels of the nearer limbs; far limbs get 80% of it. */
  lineWidth: number;
  /** Draw a pencil shadow mark on the floor under the figure, on the rough layer. */
  shadow: boolean;
  /** Height of the floor, scene units; default the lowest point of the whole motion. */
  floorY: number | undefined;
}

/** Defaults for {@link FlipbookOptions}. */
export const FLIPBOOK_DEFAULTS: FlipbookOptions = {
  seed: 19910501,
  wobble: 1.2,
  hold: 1,
  idPrefix: 'f',
  color: '#1d1d24',
  lineWidth: 5.5,
  shadow: true,
  floorY: undefined,
};

/** Options of {@link stickFigureStrokes}. */
export interface StickFigureStyle {
  color: string;
  lineWidth: number;
  wobble: number;
  /** Stroke ids are this prefix and a line number. */
  idPrefix: string;
}

/**
 * The pen strokes of one stick-figure drawing: one wobbly line per chain (see
 * {@link strokeChains}) through the joints' pixels, and a loop for a head (a leaf joint named
 * `head`). A chain is split where a joint has no pixel (behind the camera, or missing);
 * `weight[j]` scales the line width near joint j (1 near, less for the far side).
 */
export function stickFigureStrokes(
  skeleton: Skeleton,
  chains: readonly JointId[][],
  pixels: readonly (PixelPoint | null)[],
  weight: readonly number[],
  random: () => number,
  style: StickFigureStyle,
): Stroke[] {
  const strokes: Stroke[] = [];
  const add = (path: PixelPoint[], size: number, wobble: number) =>
    strokes.push({ id: `${style.idPrefix}${strokes.length}`, color: style.color, size: Math.round(size * 100) / 100, points: penLine(path, random, wobble) });
  for (const chain of chains) {
    let run: JointId[] = [];
    const flush = () => {
      // A lone visible joint of a longer chain is not worth a dot; a lone joint of the skeleton is.
      if (run.length >= 2 || (run.length === 1 && chain.length === 1)) {
        const w = run.reduce((s, j) => s + weight[j], 0) / run.length;
        add(run.map((j) => pixels[j]!), style.lineWidth * w, style.wobble);
      }
      run = [];
    };
    for (const j of chain) {
      if (pixels[j]) run.push(j);
      else flush();
    }
    flush();
  }
  const neighbours = skeleton.joints.map((): JointId[] => []);
  for (const s of skeleton.segments) {
    neighbours[s.a].push(s.b);
    neighbours[s.b].push(s.a);
  }
  skeleton.joints.forEach((joint, j) => {
    const head = pixels[j];
    const neck = neighbours[j].length === 1 ? pixels[neighbours[j][0]] : null;
    if (joint.name.toLowerCase() !== 'head' || !head || !neck) return;
    // The skull sits beyond the head joint (the top of the neck), along the neck's line.
    const radius = Math.hypot(head[0] - neck[0], head[1] - neck[1]) * 1.25;
    const tilt = Math.atan2(head[1] - neck[1], head[0] - neck[0]);
    const centre: PixelPoint = [head[0] + Math.cos(tilt) * radius * 0.85, head[1] + Math.sin(tilt) * radius * 0.85];
    add(headLoop(centre, radius, random), style.lineWidth * 0.9 * weight[j], style.wobble / 3);
  });
  return strokes;
}

/** Zero-padded drawing numbers, at least two digits, wide enough for `count` drawings. */
export function drawingNumber(k: number, count: number): string {
  return String(k).padStart(Math.max(2, String(Math.max(0, count - 1)).length), '0');
}

/**
 * "Make a flipbook from it": one drawing per frame of a 3D motion, the skeleton drawn as a stick
 * figure on the clean layer as the drawing camera sees it — a seeded hand wobble, pressure that
 * swells and fades like a pencil line, lighter lines for limbs on the far side — plus a pencil
 * shadow mark on the floor on the rough layer. `frames[f][j]` is joint j's position in frame f.
 *
 * @example
 * const frames = flipbookFromMotion(skeleton, motion.frames, doc.scene.camera, { hold: 2 });
 */
export function flipbookFromMotion(skeleton: Skeleton, frames: readonly (readonly WorldPoint[])[], camera: DocumentCamera, options: Partial<FlipbookOptions> = {}): Frame[] {
  const o = { ...FLIPBOOK_DEFAULTS, ...options };
  if (!(Number.isInteger(o.hold) && o.hold >= 1)) throw new Error(`flipbookFromMotion: hold must be a whole number of at least 1, got ${o.hold}`);
  frames.forEach((f, i) => {
    if (f.length !== skeleton.joints.length) throw new Error(`flipbookFromMotion: frame ${i} has ${f.length} positions for ${skeleton.joints.length} joints`);
  });
  const view = cameraFrame(camera);
  const random = seededRandom(o.seed);
  const chains = strokeChains(skeleton, frames[0]);
  const height = figureHeight(skeleton) || 1;
  let floorY = o.floorY ?? Infinity;
  if (o.floorY === undefined) for (const f of frames) for (const p of f) floorY = Math.min(floorY, p[1]);
  return frames.map((world, k) => {
    const id = `${o.idPrefix}${drawingNumber(k, frames.length)}`;
    const pixels = world.map((p) => projectPoint(view, p));
    const clean = stickFigureStrokes(skeleton, chains, pixels, farSideWeights(view, world, height), random, {
      color: o.color,
      lineWidth: o.lineWidth,
      wobble: o.wobble,
      idPrefix: `${id}c`,
    });
    const rough = o.shadow ? floorShadow(view, world, floorY, height, random, `${id}r`) : [];
    return { id, hold: o.hold, layers: { rough: { strokes: rough }, clean: { strokes: clean } } };
  });
}

/**
 * Line weight by joint: 1 for joints at or nearer than the figure's mean depth, easing to 0.8
 * for those 5% of the figure's height or more behind it, so the far arm and leg read as behind.
 */
function farSideWeights(view: CameraFrame, world: readonly WorldPoint[], height: number): number[] {
  const depth = world.map((p) => toCameraSpace(view, p)[2]);
  const mean = depth.reduce((s, d) => s + d, 0) / Math.max(1, depth.length);
  return depth.map((d) => 1 - 0.2 * Math.min(1, Math.max(0, (d - mean) / (0.05 * height))));
}

/** A short grey pencil line on the floor under the figure's centre, across the camera's view. */
function floorShadow(view: CameraFrame, world: readonly WorldPoint[], floorY: number, height: number, random: () => number, idPrefix: string): Stroke[] {
  if (world.length === 0 || !Number.isFinite(floorY)) return [];
  const cx = world.reduce((s, p) => s + p[0], 0) / world.length;
  const cz = world.reduce((s, p) => s + p[2], 0) / world.length;
  let across = normalize([view.right[0], 0, view.right[2]]);
  if (across[0] === 0 && across[2] === 0) across = [1, 0, 0];
  const half = 0.2 * height;
  const ends = [-half, half].map((d) => projectPoint(view, [cx + across[0] * d, floorY, cz + across[2] * d]));
  if (!ends[0] || !ends[1]) return [];
  return [{ id: `${idPrefix}0`, color: '#8a8f99', size: 3, points: penLine(ends as PixelPoint[], random, 0.8) }];
}
